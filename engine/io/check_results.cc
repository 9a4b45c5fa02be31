#include "engine/io/check_results.h"

#include <H5Cpp.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <memory>
#include <numbers>
#include <set>

#include "engine/io/chunked_storage.h"
#include "engine/io/hdf5_access.h"
#include "engine/io/results_file.h"
#include "engine/io/results_records.h"
#include "engine/io/results_schema.h"
#include "engine/io/study_hash.h"

namespace buckle::io {

namespace {

using json = nlohmann::json;

std::string in_quotes(const std::string& s) { return "'" + s + "'"; }

std::string enum_list(const std::vector<std::string>& values) {
  std::string s;
  for (const auto& v : values) s += (s.empty() ? "" : " | ") + in_quotes(v);
  return s;
}

std::string shape_text(const std::vector<std::string>& shape) {
  std::string s = "[";
  for (std::size_t k = 0; k < shape.size(); ++k) s += (k ? ", " : "") + shape[k];
  return s + "]";
}

std::string extents_text(const std::vector<hsize_t>& e) {
  std::string s = "[";
  for (std::size_t k = 0; k < e.size(); ++k) s += (k ? ", " : "") + std::to_string(e[k]);
  return s + "]";
}

class Checker {
 public:
  explicit Checker(const std::string& path) { report_.path = path; }

  CheckReport run() {
    std::error_code ec;
    if (!std::filesystem::exists(report_.path, ec)) return fatal("/", "file does not exist");
    if (H5Fis_hdf5(report_.path.c_str()) <= 0) return fatal("/", "not an HDF5 file");
    try {
      file_.openFile(report_.path, H5F_ACC_RDONLY);
    } catch (const H5::Exception& e) {
      std::string detail = h5::last_error_text();
      detail += h5::open_failure_hint(detail);
      return fatal("/", "cannot open: " + (detail.empty() ? e.getDetailMsg() : detail));
    }
    report_.opened = true;
    if (!check_identity()) return report_;
    for (const SchemaObject& o : schema_->objects) check_object(o);
    check_semantics();
    describe();
    return report_;
  }

 private:
  const ResultsSchema* schema_ = &current_results_schema();  // the file's version once known
  CheckReport report_;
  H5::H5File file_;
  std::map<std::string, int64_t> dims_;
  std::map<std::string, std::string> bound_by_;
  std::vector<std::string> absent_;  // groups whose subtree is skipped
  std::vector<uint8_t> completed_;
  bool have_completed_ = false;
  int64_t history_length_ = -1;

  void problem(const std::string& where, const std::string& what) { report_.problems.push_back(where + ": " + what); }

  CheckReport fatal(const std::string& where, const std::string& what) {
    problem(where, what);
    return report_;
  }

  bool check_identity() {
    const H5::Group root = file_.openGroup("/");
    if (!h5::attribute_exists(root, "schema_name")) {
      problem("/", "attribute 'schema_name' is missing (not a buckle results file?)");
      return false;
    }
    std::string name;
    try {
      name = h5::read_string_attribute(root, "schema_name");
    } catch (const std::exception& e) {
      problem("/", std::string("attribute 'schema_name': ") + e.what());
      return false;
    }
    if (name != schema_->name) {
      problem("/", "schema_name is " + in_quotes(name) + ", not " + in_quotes(schema_->name) + " (not a buckle results file)");
      return false;
    }
    if (!h5::attribute_exists(root, "schema_version")) {
      problem("/", "attribute 'schema_version' is missing");
      return false;
    }
    const H5::Attribute a = root.openAttribute("schema_version");
    if (a.getTypeClass() != H5T_INTEGER) {
      problem("/", "attribute 'schema_version' is " + h5::describe(a.getDataType()) + ", the schema says int64");
      return false;
    }
    const int64_t version = h5::read_int64_attribute(root, "schema_version");
    if (!readable_results_version(version)) {
      problem("/", "schema_version is " + std::to_string(version) + "; this buckle supports schema_version " +
                       std::to_string(kOldestResultsVersion) + " to " + std::to_string(kCurrentResultsVersion));
      return false;
    }
    schema_ = &results_schema(version);
    return true;
  }

  // Binds a dimension or checks it against its binding.
  void bind(const std::string& dim, int64_t value, const std::string& where) {
    auto it = dims_.find(dim);
    if (it == dims_.end()) {
      dims_[dim] = value;
      bound_by_[dim] = where;
    } else if (it->second != value) {
      problem(where, "extent " + std::to_string(value) + " of dimension '" + dim + "' differs from " +
                         std::to_string(it->second) + " (set by " + bound_by_[dim] + ")");
    }
  }

  bool skipped(const std::string& path) const {
    return std::any_of(absent_.begin(), absent_.end(), [&](const std::string& g) {
      return path.compare(0, g.size() + 1, g + "/") == 0;
    });
  }

  void check_object(const SchemaObject& o) {
    if (!o.repeat.empty()) {
      auto it = dims_.find(o.repeat);
      if (it == dims_.end()) return;  // its defining attribute is missing: reported there
      for (int64_t k = 0; k < it->second; ++k) check_instance(o, expand_slot(o.path, slot_name(k, it->second)));
      return;
    }
    check_instance(o, o.path);
  }

  void check_instance(const SchemaObject& o, const std::string& path) {
    if (skipped(path)) return;
    if (!h5::exists(file_, path)) {
      if (o.is_group) absent_.push_back(path);
      if (!o.optional) problem(path, std::string(o.is_group ? "group" : "dataset") + " is missing");
      return;
    }
    try {
      const H5O_type_t type = path == "/" ? H5O_TYPE_GROUP : h5::object_type(file_, path);
      if (o.is_group) {
        if (type != H5O_TYPE_GROUP) {
          problem(path, "is not a group");
          absent_.push_back(path);
          return;
        }
        const H5::Group g = file_.openGroup(path);
        check_attributes(o, g, path);
      } else {
        if (type != H5O_TYPE_DATASET) {
          problem(path, "is not a dataset");
          return;
        }
        const H5::DataSet d = file_.openDataSet(path);
        check_attributes(o, d, path);
        check_dataset(o, d, path);
      }
    } catch (const H5::Exception& e) {
      const std::string detail = h5::last_error_text();
      problem(path, "cannot be read: " + (detail.empty() ? e.getDetailMsg() : detail));
    } catch (const std::exception& e) {
      problem(path, std::string("cannot be read: ") + e.what());
    }
  }

  void check_attributes(const SchemaObject& o, const H5::H5Object& object, const std::string& path) {
    for (const SchemaAttribute& a : o.attributes) {
      const std::string where = path + " attribute '" + a.name + "'";
      if (!h5::attribute_exists(object, a.name)) {
        problem(path, "attribute '" + a.name + "' is missing");
        continue;
      }
      const Dtype d = parse_dtype(a.dtype);
      const H5::Attribute attr = object.openAttribute(a.name);
      const H5::DataType type = attr.getDataType();
      if (!h5::matches(type, d)) {
        problem(path, "attribute '" + a.name + "' is " + h5::describe(type) + ", the schema says " + a.dtype);
        continue;
      }
      if (attr.getSpace().getSimpleExtentType() != H5S_SCALAR) {
        problem(path, "attribute '" + a.name + "' is not a scalar");
        continue;
      }
      if (d.kind == DtypeKind::string) {
        const std::string v = h5::read_string_attribute(object, a.name);
        if (a.value.is_string() && v != a.value.get<std::string>())
          problem(path, "attribute '" + a.name + "' is " + in_quotes(v) + ", the schema requires " +
                            in_quotes(a.value.get<std::string>()));
        if (!a.enum_values.empty() && std::find(a.enum_values.begin(), a.enum_values.end(), v) == a.enum_values.end())
          problem(path, "attribute '" + a.name + "' is " + in_quotes(v) + ", not one of " + enum_list(a.enum_values));
      } else if (d.kind == DtypeKind::int64) {
        const int64_t v = h5::read_int64_attribute(object, a.name);
        if (a.value.is_number_integer() && v != a.value.get<int64_t>())
          problem(path, "attribute '" + a.name + "' is " + std::to_string(v) + ", the schema requires " +
                            std::to_string(a.value.get<int64_t>()));
        if (!a.dimension.empty()) {
          if (v < 0)
            problem(path, "attribute '" + a.name + "' is negative");
          else
            bind(a.dimension, v, where);
        }
        if (path == "/optimization/history" && a.name == "length") history_length_ = v;
      }
    }
  }

  void check_dataset(const SchemaObject& o, const H5::DataSet& d, const std::string& path) {
    // units and description
    if (!h5::attribute_exists(d, "description")) problem(path, "attribute 'description' is missing");
    if (o.has_units) {
      if (!h5::attribute_exists(d, "units")) {
        problem(path, "attribute 'units' is missing (the schema says " + in_quotes(o.units) + ")");
      } else {
        try {
          const std::string units = h5::read_string_attribute(d, "units");
          if (units != o.units) problem(path, "units is " + in_quotes(units) + ", the schema says " + in_quotes(o.units));
        } catch (const std::exception& e) {
          problem(path, std::string("attribute 'units': ") + e.what());
        }
      }
    }
    // dtype
    const Dtype dtype = parse_dtype(o.dtype);
    const H5::DataType type = d.getDataType();
    const bool dtype_ok = h5::matches(type, dtype);
    if (!dtype_ok) problem(path, "dtype is " + h5::describe(type) + ", the schema says " + o.dtype);
    // shape
    const H5::DataSpace space = d.getSpace();
    const bool scalar = space.getSimpleExtentType() == H5S_SCALAR;
    const std::vector<hsize_t> extent = scalar ? std::vector<hsize_t>{} : h5::extents(d);
    if (o.shape.empty() != scalar || extent.size() != o.shape.size()) {
      problem(path, "shape is " + (scalar ? std::string("scalar") : extents_text(extent)) + ", the schema says " +
                        (o.shape.empty() ? std::string("scalar") : shape_text(o.shape)));
      return;
    }
    bool shape_ok = true;
    for (std::size_t k = 0; k < o.shape.size(); ++k) {
      const auto e = static_cast<int64_t>(extent[k]);
      if (is_literal_extent(o.shape[k])) {
        if (e != std::stoll(o.shape[k])) {
          problem(path, "extent " + std::to_string(e) + " of axis " + std::to_string(k) + ", the schema says " +
                            o.shape[k] + " (shape " + shape_text(o.shape) + ")");
          shape_ok = false;
        }
      } else {
        const std::size_t before = report_.problems.size();
        bind(o.shape[k], e, path);
        shape_ok = shape_ok && report_.problems.size() == before;
      }
    }
    if (!stored_data_readable(d, path)) return;
    if (!dtype_ok || !shape_ok) return;
    if (path == "/samples/completed") {
      completed_.assign(extent.empty() ? 0 : extent[0], 0);
      if (!completed_.empty()) d.read(completed_.data(), H5::PredType::NATIVE_UINT8);
      have_completed_ = true;
    }
    if (!o.enum_values.empty()) check_enum(o, d, path, extent);
  }

  // Checks the chunk index and reads every element (so every chunk passes its checksum); false,
  // with the problem, if either fails.
  bool stored_data_readable(const H5::DataSet& d, const std::string& path) {
    if (const std::string index = h5::chunk_index_problem(d); !index.empty()) {
      problem(path, index);
      return false;
    }
    const h5::StoredDataRead r = h5::read_every_element(d);
    if (r.ok) return true;
    const std::string rows = "rows " + std::to_string(r.first_row) + " .. " + std::to_string(r.last_row);
    if (r.checksum_mismatch)
      problem(path, "checksum mismatch (the file is corrupt) in " + rows);
    else
      problem(path, "cannot be read (" + rows + "): " + r.detail);
    return false;
  }

  void check_enum(const SchemaObject& o, const H5::DataSet& d, const std::string& path,
                  const std::vector<hsize_t>& extent) {
    const H5::DataType type = d.getDataType();
    const std::size_t length = type.getSize();
    hsize_t n = 1;
    for (hsize_t e : extent) n *= e;
    std::vector<char> buffer(n * length);
    if (n) d.read(buffer.data(), type);
    const std::vector<std::string> values = h5::unpack(buffer, length);
    int bad = 0;
    for (std::size_t i = 0; i < values.size(); ++i) {
      if (o.written == "row" && (!have_completed_ || i >= completed_.size() || completed_[i] != 1)) continue;
      if (o.written == "evaluation" && static_cast<int64_t>(i) >= history_length_) continue;
      if (std::find(o.enum_values.begin(), o.enum_values.end(), values[i]) != o.enum_values.end()) continue;
      if (++bad <= 5)
        problem(path + "[" + std::to_string(i) + "]", in_quotes(values[i]) + " is not one of " + enum_list(o.enum_values));
    }
    if (bad > 5) problem(path, std::to_string(bad - 5) + " more values outside " + enum_list(o.enum_values));
  }

  // ---- what the schema cannot say ----

  template <class T>
  bool read_all(const std::string& path, const H5::PredType& memory, std::vector<T>& out) {
    if (!h5::exists(file_, path)) return false;
    try {
      const H5::DataSet d = file_.openDataSet(path);
      hsize_t n = 1;
      for (hsize_t e : h5::extents(d)) n *= e;
      out.assign(n, T{});
      if (n) d.read(out.data(), memory);
      return true;
    } catch (const H5::Exception&) {
      return false;
    }
  }

  // /samples/status, an entry per row of /samples/completed; empty if there is no completed
  // column or the status is missing, unreadable, or not a one-dimensional string dataset of that
  // length.
  std::vector<std::string> row_status() {
    if (!have_completed_ || !h5::exists(file_, "/samples/status")) return {};
    try {
      const H5::DataSet d = file_.openDataSet("/samples/status");
      const H5::DataType type = d.getDataType();
      if (!h5::matches(type, Dtype{DtypeKind::string, 0}) || h5::extents(d).size() != 1 ||
          h5::extents(d)[0] != completed_.size())
        return {};
      std::vector<char> buffer(completed_.size() * type.getSize());
      if (!buffer.empty()) d.read(buffer.data(), type);
      return h5::unpack(buffer, type.getSize());
    } catch (const H5::Exception&) {
      return {};
    }
  }

  int64_t root_int(const char* name, int64_t otherwise) {
    try {
      return h5::read_int64_attribute(file_.openGroup("/"), name);
    } catch (...) {
      return otherwise;
    }
  }

  std::string root_string(const char* name) {
    try {
      return h5::read_string_attribute(file_.openGroup("/"), name);
    } catch (...) {
      return "";
    }
  }

  // A scalar fixed-length string dataset's value ("" if absent or not one: check_object reports that).
  std::string scalar_string(const char* path) {
    try {
      if (!h5::exists(file_, path)) return "";
      const H5::DataSet d = file_.openDataSet(path);
      const H5::DataType type = d.getDataType();
      if (!h5::matches(type, Dtype{DtypeKind::string, 0}) || d.getSpace().getSimpleExtentType() != H5S_SCALAR) return "";
      std::vector<char> buffer(type.getSize());
      d.read(buffer.data(), type);
      return h5::unpack(buffer, type.getSize()).at(0);
    } catch (const H5::Exception&) {
      return "";
    }
  }

  void check_semantics() {
    const int64_t n_samples = root_int("n_samples", -1);
    const int64_t K = root_int("shard_index", 1), N = root_int("shard_count", 1);
    if (K < 1 || N < 1 || K > N) problem("/", "shard_index/shard_count = " + std::to_string(K) + "/" +
                                                  std::to_string(N) + " is not K/N with 1 <= K <= N");
    if (n_samples >= 0 && K >= 1 && K <= N && dims_.count("n_rows")) {
      const int64_t expected = shard_index_rule(K, N).rows_below(n_samples);
      if (dims_["n_rows"] != expected)
        problem("/", "n_samples = " + std::to_string(n_samples) + " with shard " + std::to_string(K) + "/" +
                         std::to_string(N) + " means " + std::to_string(expected) + " rows, /samples holds " +
                         std::to_string(dims_["n_rows"]));
    }

    if (have_completed_) {
      int bad = 0;
      for (std::size_t i = 0; i < completed_.size(); ++i)
        if (completed_[i] > 1 && ++bad <= 5)
          problem("/samples/completed[" + std::to_string(i) + "]", "is " + std::to_string(completed_[i]) + ", not 0 or 1");
      std::vector<int64_t> index;
      if (read_all("/samples/index", H5::PredType::NATIVE_INT64, index) && index.size() == completed_.size()) {
        std::set<int64_t> seen;
        for (std::size_t i = 0; i < index.size(); ++i) {
          if (completed_[i] != 1) continue;
          if (index[i] < 0 || (n_samples >= 0 && index[i] >= n_samples))
            problem("/samples/index[" + std::to_string(i) + "]",
                    "completed row has sample index " + std::to_string(index[i]) + " outside 0 .. n_samples-1");
          else if (!seen.insert(index[i]).second)
            problem("/samples/index[" + std::to_string(i) + "]",
                    "sample index " + std::to_string(index[i]) + " appears in more than one completed row");
        }
      }
      const std::vector<std::string> status = row_status();
      for (std::size_t i = 0; i < status.size(); ++i)
        if (completed_[i] == 1 && status[i] == "pending")
          problem("/samples/status[" + std::to_string(i) + "]", "completed row has status 'pending'");
      check_finite_if_ok(status);
    }

    // study_hash
    try {
      if (h5::exists(file_, "/study_text")) {
        const H5::DataSet d = file_.openDataSet("/study_text");
        const H5::DataType type = d.getDataType();
        if (h5::matches(type, Dtype{DtypeKind::string, 0}) && d.getSpace().getSimpleExtentType() == H5S_SCALAR) {
          std::vector<char> buffer(type.getSize());
          d.read(buffer.data(), type);
          const std::string hash = root_string("study_hash");
          const std::vector<std::string> overrides =
              schema_->version >= 2 ? overrides_from_line_text(scalar_string("/study_overrides")) : std::vector<std::string>{};
          if (hash != study_hash(h5::unpack(buffer, type.getSize()).at(0), overrides))
            problem("/", "study_hash " + in_quotes(hash) + " is not the hash of /study_text" +
                             (overrides.empty() ? "" : " and /study_overrides"));
        }
      }
    } catch (const H5::Exception&) {
    }

    // trace slots
    if (dims_.count("n_trace_slots") && dims_.count("trace_capacity")) {
      const int64_t n = dims_["n_trace_slots"], capacity = dims_["trace_capacity"];
      for (int64_t k = 0; k < n; ++k) {
        const std::string path = "/traces/" + slot_name(k, n);
        if (!h5::exists(file_, path)) continue;
        try {
          const H5::Group g = file_.openGroup(path);
          const int64_t length = h5::read_int64_attribute(g, "length");
          if (length < 0 || length > capacity)
            problem(path, "length " + std::to_string(length) + " is outside 0 .. capacity = " + std::to_string(capacity));
          // Used when sample_index, kind and length are all set; a kill while a flush writes the
          // three can leave some of them set (an uncommitted slot, not damage).
          if (length > 0 && h5::read_int64_attribute(g, "sample_index") >= 0 &&
              !h5::read_string_attribute(g, "kind").empty())
            ++traces_used_;
        } catch (...) {  // missing / mistyped attributes are already reported
        }
      }
    }
    check_sobol(n_samples);
    check_morris_summary();
    check_nested_summary();
    if (history_length_ >= 0 && dims_.count("n_optimization_capacity") &&
        history_length_ > dims_["n_optimization_capacity"])
      problem("/optimization/history", "length " + std::to_string(history_length_) + " exceeds the capacity " +
                                           std::to_string(dims_["n_optimization_capacity"]));
    check_copula();
  }

  // A one-dimensional fixed-length string dataset's values (empty if absent or not one).
  std::vector<std::string> strings_of(const std::string& path) {
    try {
      if (!h5::exists(file_, path)) return {};
      const H5::DataSet d = file_.openDataSet(path);
      const H5::DataType type = d.getDataType();
      if (!h5::matches(type, Dtype{DtypeKind::string, 0}) || h5::extents(d).size() != 1) return {};
      std::vector<char> buffer(h5::extents(d)[0] * type.getSize());
      if (!buffer.empty()) d.read(buffer.data(), type);
      return h5::unpack(buffer, type.getSize());
    } catch (const H5::Exception&) {
      return {};
    }
  }

  // /summary/copula where present: its columns name the parameters it says, its matrices are
  // k x k correlation matrices, the normal one R = 2 sin(pi rho_S / 6) of the requested one, a
  // row count that is not negative.
  void check_copula() {
    const std::string g = "/summary/copula";
    if (!h5::exists(file_, g) || !dims_.count("n_copula_parameters")) return;
    const auto k = static_cast<std::size_t>(dims_["n_copula_parameters"]);
    std::vector<int64_t> columns, n;
    std::vector<double> rank, normal, realised;
    // A dataset missing or misshapen is reported by the schema checks and skipped here.
    auto matrix = [&](const char* name, std::vector<double>& m) {
      return read_all(g + "/" + name, H5::PredType::NATIVE_DOUBLE, m) && m.size() == k * k;
    };
    if (!read_all(g + "/columns", H5::PredType::NATIVE_INT64, columns) || columns.size() != k) return;
    const bool have_rank = matrix("rank_correlation", rank), have_normal = matrix("normal_correlation", normal),
               have_realised = matrix("realised_rank_correlation", realised);
    if (k < 2) problem(g, "couples " + std::to_string(k) + " parameters; a copula has at least 2");
    const std::vector<std::string> names = strings_of(g + "/parameter_names"), all = strings_of("/samples/parameter_names");
    std::set<int64_t> seen;
    for (std::size_t a = 0; a < k; ++a) {
      const std::string where = g + "/columns[" + std::to_string(a) + "]";
      if (columns[a] < 0 || columns[a] >= static_cast<int64_t>(all.size()))
        problem(where, "is " + std::to_string(columns[a]) + ", not a column of /samples/parameter_names (0 .. " +
                           std::to_string(static_cast<int64_t>(all.size()) - 1) + ")");
      else if (!seen.insert(columns[a]).second)
        problem(where, "column " + std::to_string(columns[a]) + " appears twice");
      else if (a < names.size() && names[a] != all[static_cast<std::size_t>(columns[a])])
        problem(g + "/parameter_names[" + std::to_string(a) + "]",
                "is " + in_quotes(names[a]) + ", but column " + std::to_string(columns[a]) + " of /samples is " +
                    in_quotes(all[static_cast<std::size_t>(columns[a])]));
    }
    auto entry = [&](const std::string& name, std::size_t a, std::size_t b) {
      return g + "/" + name + "[" + std::to_string(a) + "][" + std::to_string(b) + "]";
    };
    for (std::size_t a = 0; a < k; ++a)
      for (std::size_t b = 0; b < k; ++b) {
        const double r = have_rank ? rank[a * k + b] : 0.0;
        if (have_rank && (!(r >= -1 && r <= 1) || (a == b && r != 1) || r != rank[b * k + a]))
          problem(entry("rank_correlation", a, b), "is " + std::to_string(r) +
                                                       ": a rank correlation matrix is symmetric, with unit diagonal "
                                                       "and entries in [-1, 1]");
        // R from rho_S as the reader computes it; 1e-15 allows another libm's last bit.
        const double expected = a == b ? 1.0 : 2 * std::sin(std::numbers::pi * r / 6);
        if (have_rank && have_normal && !(std::abs(normal[a * k + b] - expected) <= 1e-15))
          problem(entry("normal_correlation", a, b), "is " + std::to_string(normal[a * k + b]) +
                                                         ", not 2 sin(pi rho_S / 6) = " + std::to_string(expected) +
                                                         " of rank_correlation");
        const double x = have_realised ? realised[a * k + b] : kNotEvaluated;
        if (!std::isnan(x) && (!(x >= -1 && x <= 1) || x != realised[b * k + a]))
          problem(entry("realised_rank_correlation", a, b),
                  "is " + std::to_string(x) + ": not a symmetric matrix with entries in [-1, 1]");
      }
    // realised_n is not held to the completed rows: /summary may lag them (conventions.summary).
    if (read_all(g + "/realised_n", H5::PredType::NATIVE_INT64, n) && n.size() == 1 && n[0] < 0)
      problem(g + "/realised_n", "is " + std::to_string(n[0]) + ", a negative row count");
  }

  int64_t traces_used_ = 0;

  // /summary/sobol where present: a sobol study's, its base size N = floor(n_samples / (P + 2))
  // (a --samples run keeps complete groups only), and used + dropped groups <= N.
  void check_sobol(int64_t n_samples) {
    if (!h5::exists(file_, "/summary/sobol")) return;
    if (root_string("study_kind") != "sobol")
      problem("/summary/sobol", "is present in a " + in_quotes(root_string("study_kind")) + " study (sobol only)");
    std::vector<int64_t> base;
    if (!read_all("/summary/sobol/base_size", H5::PredType::NATIVE_INT64, base) || base.size() != 1 ||
        !dims_.count("n_parameters"))
      return;
    const int64_t width = dims_["n_parameters"] + 2;
    if (n_samples >= 0 && base[0] != n_samples / width)
      problem("/summary/sobol/base_size", "is " + std::to_string(base[0]) + "; n_samples = " + std::to_string(n_samples) +
                                              " holds " + std::to_string(n_samples / width) + " groups of P + 2 = " +
                                              std::to_string(width));
    for (const char* name : {"F_max_N", "F_max_eigen_N", "F_adm_passive_N"}) {
      const std::string g = std::string("/summary/sobol/") + name;
      std::vector<int64_t> used, dropped;
      if (!h5::exists(file_, g) || !read_all(g + "/groups_used", H5::PredType::NATIVE_INT64, used) ||
          !read_all(g + "/groups_dropped", H5::PredType::NATIVE_INT64, dropped) || used.size() != 1 ||
          dropped.size() != 1)
        continue;
      if (used[0] < 0 || dropped[0] < 0 || used[0] + dropped[0] > base[0])
        problem(g, "groups_used = " + std::to_string(used[0]) + " and groups_dropped = " + std::to_string(dropped[0]) +
                       " do not fit in base_size = " + std::to_string(base[0]));
    }
  }

  // /summary/nested: its outer points split /summary's rows, so the points' error rows add up
  // to /summary/n_error and their counts of each output to /summary/<output>/count (both are
  // written by the same summary, so they agree however far /summary lags the rows).
  void check_nested_summary() {
    if (!h5::exists(file_, "/summary/nested")) return;
    std::vector<int64_t> point_errors, total_errors;
    if (read_all("/summary/nested/n_error", H5::PredType::NATIVE_INT64, point_errors) &&
        read_all("/summary/n_error", H5::PredType::NATIVE_INT64, total_errors) && total_errors.size() == 1) {
      int64_t sum = 0;
      for (int64_t e : point_errors) sum += e;
      if (sum != total_errors[0])
        problem("/summary/nested/n_error", "adds up to " + std::to_string(sum) + ", /summary/n_error is " +
                                               std::to_string(total_errors[0]));
    }
    for (const char* name : {"F_max_N", "F_max_eigen_N"}) {
      std::vector<int64_t> point_counts, total;
      const std::string g = std::string("/summary/nested/") + name + "/count";
      if (!read_all(g, H5::PredType::NATIVE_INT64, point_counts) ||
          !read_all(std::string("/summary/") + name + "/count", H5::PredType::NATIVE_INT64, total) || total.size() != 1)
        continue;
      int64_t sum = 0;
      for (int64_t c : point_counts) sum += c;
      if (sum != total[0])
        problem(g, "adds up to " + std::to_string(sum) + ", /summary/" + name + "/count is " + std::to_string(total[0]));
    }
  }

  // /summary/morris: present exactly in morris studies; counts within the trajectories, mu_star,
  // sigma >= 0 and interval bounds in order where they are numbers.
  void check_morris_summary() {
    const bool morris = root_string("study_kind") == "morris";
    const bool present = h5::exists(file_, "/summary/morris");
    if (morris != present) {
      problem("/summary/morris", morris ? "is missing in a morris study" : "is present in a study that is not morris");
      return;
    }
    if (!present) return;
    std::vector<int64_t> trajectories;
    if (!read_all("/summary/morris/trajectories", H5::PredType::NATIVE_INT64, trajectories) || trajectories.size() != 1)
      return;  // reported by the layout check
    for (const std::string& name : morris_quantities()) {
      const std::string g = "/summary/morris/" + name;
      std::vector<int64_t> count;
      std::vector<double> mu_star, sigma, ci;
      if (read_all(g + "/count", H5::PredType::NATIVE_INT64, count))
        for (std::size_t j = 0; j < count.size(); ++j)
          if (count[j] < 0 || count[j] > trajectories[0])
            problem(g + "/count[" + std::to_string(j) + "]", "is " + std::to_string(count[j]) + ", outside 0 .. " +
                                                                 std::to_string(trajectories[0]) + " trajectories");
      for (const char* d : {"mu_star", "sigma"}) {
        std::vector<double>& v = std::string(d) == "mu_star" ? mu_star : sigma;
        if (read_all(g + "/" + d, H5::PredType::NATIVE_DOUBLE, v))
          for (std::size_t j = 0; j < v.size(); ++j)
            if (v[j] < 0) problem(g + "/" + d + "[" + std::to_string(j) + "]", "is negative: " + std::to_string(v[j]));
      }
      if (read_all(g + "/mu_star_ci", H5::PredType::NATIVE_DOUBLE, ci))
        for (std::size_t k = 0; k + 1 < ci.size(); k += 2)
          if (ci[k] > ci[k + 1])
            problem(g + "/mu_star_ci[" + std::to_string(k / 2) + "]", "low " + std::to_string(ci[k]) +
                                                                          " is above high " + std::to_string(ci[k + 1]));
    }
  }

  // The schema's finite_if_ok: completed rows with status ok hold finite values of these
  // datasets under the root's evaluate.
  void check_finite_if_ok(const std::vector<std::string>& status) {
    if (status.empty()) return;
    const std::string evaluate = root_string("evaluate");
    for (const SchemaObject& o : schema_->objects) {
      const auto& modes = o.finite_if_ok;
      if (std::find(modes.begin(), modes.end(), evaluate) == modes.end()) continue;
      std::vector<double> values;
      if (!read_all(o.path, H5::PredType::NATIVE_DOUBLE, values) || values.size() != status.size()) continue;
      int bad = 0;
      for (std::size_t i = 0; i < values.size(); ++i)
        if (completed_[i] == 1 && status[i] == "ok" && !std::isfinite(values[i]) && ++bad <= 5)
          problem(o.path + "[" + std::to_string(i) + "]", "is " + std::to_string(values[i]) +
                                                              " in a completed row with status 'ok' (evaluate = " +
                                                              in_quotes(evaluate) + " gives a finite value)");
      if (bad > 5) problem(o.path, std::to_string(bad - 5) + " more non-finite values in completed rows with status 'ok'");
    }
  }

  void describe() {
    int64_t n_completed = 0, n_ok = 0, n_error = 0;
    for (uint8_t c : completed_) n_completed += c == 1;
    const std::vector<std::string> status = row_status();
    for (std::size_t i = 0; i < status.size(); ++i) {
      if (completed_[i] != 1) continue;
      n_ok += status[i] == "ok";
      n_error += status[i] == "error";
    }
    auto dim = [&](const char* d) { return dims_.count(d) ? dims_[d] : int64_t{0}; };
    json& f = report_.facts;
    f["schema_name"] = schema_->name;
    f["schema_version"] = schema_->version;
    f["study_name"] = root_string("study_name");
    f["study_kind"] = root_string("study_kind");
    f["evaluate"] = root_string("evaluate");
    f["shard_index"] = root_int("shard_index", 0);
    f["shard_count"] = root_int("shard_count", 0);
    f["n_samples"] = root_int("n_samples", 0);
    f["n_rows"] = dim("n_rows");
    f["n_completed"] = n_completed;
    f["n_ok"] = n_ok;
    f["n_error"] = n_error;
    f["n_parameters"] = dim("n_parameters");
    f["n_trace_slots"] = dim("n_trace_slots");
    f["trace_slots_used"] = traces_used_;
    f["dimensions"] = dims_;
    report_.summary = schema_->name + " v" + std::to_string(schema_->version) + ", study " +
                      in_quotes(f["study_name"].get<std::string>()) + " (" + f["study_kind"].get<std::string>() +
                      ", evaluate=" + f["evaluate"].get<std::string>() + "), shard " +
                      std::to_string(f["shard_index"].get<int64_t>()) + "/" +
                      std::to_string(f["shard_count"].get<int64_t>()) + ", " + std::to_string(n_completed) + " of " +
                      std::to_string(dim("n_rows")) + " rows completed (" + std::to_string(n_ok) + " ok, " +
                      std::to_string(n_error) + " error), " + std::to_string(dim("n_parameters")) + " parameters, " +
                      std::to_string(traces_used_) + " of " + std::to_string(dim("n_trace_slots")) +
                      " trace slots used";
  }
};

}  // namespace

CheckReport check_results_file(const std::string& path) {
  h5::install_error_capture();  // before the Checker's first HDF5 object
  try {
    return Checker(path).run();
  } catch (const H5::Exception& e) {
    CheckReport r;
    r.path = path;
    const std::string detail = h5::last_error_text();
    r.problems.push_back("/: cannot be read: " + (detail.empty() ? e.getDetailMsg() : detail));
    return r;
  } catch (const std::exception& e) {
    CheckReport r;
    r.path = path;
    r.problems.push_back(std::string("/: cannot be read: ") + e.what());
    return r;
  }
}

std::string first_problem_line(const CheckReport& report) {
  if (report.problems.empty()) return "";
  const std::size_t more = report.problems.size() - 1;
  if (more == 0) return report.problems.front();
  return report.problems.front() + " (and " + std::to_string(more) + " more problem" + (more == 1 ? "" : "s") +
         ": buckle check-results " + report.path + ")";
}

}  // namespace buckle::io
