#pragma once
// Byte-wise comparison of two buckle results files, for the determinism tests (batch runs,
// merged shards, optimizer runs, the CLI and MPI runs): every dataset and every attribute of
// every object is read with its stored type (no conversion) and compared as raw bytes. Bytes,
// not values: NaN equals NaN only if the bit patterns agree, -0 differs from +0, and
// fixed-length strings compare with their padding.
//
// Excluded by name (the caller passes them): wall-clock measurements such as
// /samples/wall_time_s and the creation time attribute /@created_utc (wall_clock_objects()).

#include <hdf5.h>

#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "engine/io/results_file.h"

namespace buckle::test {

struct StoredObject {
  std::string type;  // HDF5 type class and size, e.g. "float:8" ("vlen" is refused)
  std::vector<unsigned char> bytes;
};

// "/path" for datasets, "/path@attribute" for attributes ("/@name" for the root's).
using StoredContents = std::map<std::string, StoredObject>;

namespace detail {

inline std::string type_text(hid_t type) {
  std::ostringstream s;
  const H5T_class_t c = H5Tget_class(type);
  if (c == H5T_VLEN || (c == H5T_STRING && H5Tis_variable_str(type) > 0)) return "vlen";
  s << static_cast<int>(c) << ":" << H5Tget_size(type);
  return s.str();
}

inline StoredObject read_attribute(hid_t object, const char* name) {
  const hid_t a = H5Aopen(object, name, H5P_DEFAULT);
  if (a < 0) throw std::runtime_error(std::string("cannot open attribute ") + name);
  const hid_t type = H5Aget_type(a), space = H5Aget_space(a);
  StoredObject o;
  o.type = type_text(type);
  const hssize_t n = H5Sget_simple_extent_npoints(space);
  o.bytes.resize(static_cast<size_t>(n) * H5Tget_size(type));
  if (o.type != "vlen" && !o.bytes.empty() && H5Aread(a, type, o.bytes.data()) < 0)
    throw std::runtime_error(std::string("cannot read attribute ") + name);
  H5Sclose(space);
  H5Tclose(type);
  H5Aclose(a);
  return o;
}

struct Walk {
  StoredContents* out;
  std::string prefix;  // object path of the current attribute iteration
};

inline herr_t on_attribute(hid_t object, const char* name, const H5A_info_t*, void* data) {
  Walk* w = static_cast<Walk*>(data);
  (*w->out)[w->prefix + "@" + name] = read_attribute(object, name);
  return 0;
}

inline void read_attributes(hid_t object, const std::string& path, StoredContents& out) {
  Walk w{&out, path == "/" ? "/" : path};
  hsize_t index = 0;
  if (H5Aiterate2(object, H5_INDEX_NAME, H5_ITER_INC, &index, on_attribute, &w) < 0)
    throw std::runtime_error("cannot iterate the attributes of " + path);
}

inline herr_t on_link(hid_t group, const char* name, const H5L_info_t*, void* data) {
  StoredContents& out = *static_cast<StoredContents*>(data);
  const std::string path = std::string("/") + name;
  const hid_t obj = H5Oopen(group, name, H5P_DEFAULT);
  if (obj < 0) return -1;
  if (H5Iget_type(obj) == H5I_DATASET) {
    const hid_t type = H5Dget_type(obj), space = H5Dget_space(obj);
    StoredObject o;
    o.type = type_text(type);
    const hssize_t n = H5Sget_simple_extent_npoints(space);
    o.bytes.resize(static_cast<size_t>(n) * H5Tget_size(type));
    if (o.type != "vlen" && !o.bytes.empty() &&
        H5Dread(obj, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, o.bytes.data()) < 0)
      return -1;
    // The dataset's shape is part of its content.
    std::vector<hsize_t> dims(static_cast<size_t>(std::max(0, H5Sget_simple_extent_ndims(space))));
    if (!dims.empty()) H5Sget_simple_extent_dims(space, dims.data(), nullptr);
    for (hsize_t d : dims) {
      o.type += 'x';  // two appends: GCC 12 warns falsely (-Wrestrict) on "x" + std::string
      o.type += std::to_string(d);
    }
    out[path] = std::move(o);
    H5Sclose(space);
    H5Tclose(type);
  } else {
    out[path] = StoredObject{"group", {}};
  }
  read_attributes(obj, path, out);
  H5Oclose(obj);
  return 0;
}

}  // namespace detail

// Every dataset (raw bytes, with type and shape) and attribute of the file.
inline StoredContents read_stored_contents(const std::string& path) {
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (file < 0) throw std::runtime_error("cannot open " + path);
  StoredContents out;
  detail::read_attributes(file, "/", out);
  const herr_t status = H5Lvisit(file, H5_INDEX_NAME, H5_ITER_INC, detail::on_link, &out);
  H5Fclose(file);
  if (status < 0) throw std::runtime_error("cannot walk " + path);
  return out;
}

// The differences between two files (empty if identical up to `excluded`), one line each.
inline std::vector<std::string> stored_differences(const std::string& a, const std::string& b,
                                                   const std::set<std::string>& excluded) {
  const StoredContents x = read_stored_contents(a), y = read_stored_contents(b);
  std::vector<std::string> diffs;
  for (const auto& [name, o] : x) {
    if (excluded.count(name)) continue;
    const auto it = y.find(name);
    if (it == y.end()) diffs.push_back(name + ": only in " + a);
    else if (o.type == "vlen" || it->second.type == "vlen") diffs.push_back(name + ": variable-length type");
    else if (o.type != it->second.type) diffs.push_back(name + ": type " + o.type + " vs " + it->second.type);
    else if (o.bytes != it->second.bytes) diffs.push_back(name + ": bytes differ");
  }
  for (const auto& [name, o] : y)
    if (!excluded.count(name) && !x.count(name)) diffs.push_back(name + ": only in " + b);
  return diffs;
}

// What the determinism tests exclude: the wall-clock measurements (per sample, per optimisation
// evaluation) and the creation time.
inline const std::set<std::string>& wall_clock_objects() {
  static const std::set<std::string> s = {"/samples/wall_time_s", "/optimization/history/time_s",
                                          "/@created_utc"};
  return s;
}

// stored_differences(a, b, wall_clock_objects()) as text, one line per difference ("" if equal).
inline std::string differences_text(const std::string& a, const std::string& b) {
  std::string s;
  for (const std::string& d : stored_differences(a, b, wall_clock_objects())) s += d + "\n";
  return s;
}

}  // namespace buckle::test
