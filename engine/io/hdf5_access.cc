#include "engine/io/hdf5_access.h"

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cstring>
#include <limits>
#include <regex>
#include <stdexcept>

namespace buckle::io::h5 {

namespace {

// The calling thread's latest error stack, as captured (HDF5 keeps error stacks per thread).
struct CapturedError {
  std::string text;
  bool checksum = false;
};

CapturedError& captured_error() {
  thread_local CapturedError captured;
  return captured;
}

// The file drivers' messages ("file write failed: time = ..., filename = ..., errno = 28,
// error message = 'No space left on device', buf = ..., ...") span lines and list buffers and
// offsets; keep the operation and the system's error.
std::string driver_message(const std::string& desc) {
  static const std::regex system_error(R"(errno = (\d+), error message = '([^']*)')");
  std::smatch m;
  if (!std::regex_search(desc, m, system_error)) return desc;
  const std::string operation = desc.substr(0, std::min(desc.find(':'), desc.find(", errno")));
  return operation + ": " + m[2].str() + " (errno " + m[1].str() + ")";
}

bool mentions_fletcher32(const char* text) {
  if (!text) return false;
  std::string lower(text);
  std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return std::tolower(c); });
  return lower.find("fletcher32") != std::string::npos;
}

herr_t collect_messages(unsigned n, const H5E_error2_t* e, void* data) {
  auto* captured = static_cast<CapturedError*>(data);
  if (mentions_fletcher32(e->func_name) || mentions_fletcher32(e->desc)) captured->checksum = true;
  if (n >= 2 || !e->desc || !*e->desc) return 0;  // the two innermost messages say enough
  if (!captured->text.empty()) captured->text += "; ";
  captured->text += driver_message(e->desc);
  return 0;
}

herr_t capture_error_stack(hid_t stack, void*) {
  CapturedError captured;
  H5Ewalk2(stack, H5E_WALK_UPWARD, collect_messages, &captured);
  captured_error() = captured;
  note_hdf5_error();
  H5Eclear2(stack);  // release the entries' references to HDF5's error messages now
  return 0;
}

}  // namespace

void install_error_capture() {
  thread_local const bool installed = [] {
    H5Eset_auto2(H5E_DEFAULT, capture_error_stack, nullptr);
    return true;
  }();
  (void)installed;
}

std::string last_error_text() { return captured_error().text; }

bool last_error_was_checksum() { return captured_error().checksum; }

namespace {
std::atomic<bool> damaged{false};
}  // namespace

void note_failed_close() { damaged = true; }
void note_hdf5_error() { damaged = true; }
bool library_damaged() { return damaged; }

namespace {
struct NullBuffer : std::streambuf {
  int overflow(int c) override { return c; }
};
}  // namespace

QuietHdf5Destructors::QuietHdf5Destructors() {
  static NullBuffer null;
  saved_ = std::cerr.rdbuf(&null);
}

QuietHdf5Destructors::~QuietHdf5Destructors() { std::cerr.rdbuf(saved_); }

std::string open_failure_hint(const std::string& detail) {
  if (detail.find("unable to lock file") != std::string::npos)
    return " (another process has it open: is a buckle run writing it? a reader may set "
           "HDF5_USE_FILE_LOCKING=FALSE)";
  if (detail.find("truncated file") != std::string::npos)
    return " (the file is shorter than its own header says: cut short by an unfinished copy or a full disk)";
  return "";
}

bool close_file(hid_t id) {
  if (H5Fclose(id) >= 0) return true;
  note_failed_close();
  return false;
}

static H5::StrType string_type(std::size_t length) {
  H5::StrType t(H5::PredType::C_S1, length);
  t.setStrpad(H5T_STR_NULLPAD);
  t.setCset(H5T_CSET_UTF8);
  return t;
}

H5::DataType file_type(const Dtype& d, std::size_t exact_length) {
  switch (d.kind) {
    case DtypeKind::float64: return H5::PredType::IEEE_F64LE;
    case DtypeKind::int64: return H5::PredType::STD_I64LE;
    case DtypeKind::uint64: return H5::PredType::STD_U64LE;
    case DtypeKind::int32: return H5::PredType::STD_I32LE;
    case DtypeKind::uint8: return H5::PredType::STD_U8LE;
    case DtypeKind::string: return string_type(d.length ? d.length : std::max<std::size_t>(exact_length, 1));
  }
  throw std::logic_error("file_type: unknown dtype");
}

H5::DataType memory_type(const Dtype& d, std::size_t exact_length) {
  switch (d.kind) {
    case DtypeKind::float64: return H5::PredType::NATIVE_DOUBLE;
    case DtypeKind::int64: return H5::PredType::NATIVE_INT64;
    case DtypeKind::uint64: return H5::PredType::NATIVE_UINT64;
    case DtypeKind::int32: return H5::PredType::NATIVE_INT32;
    case DtypeKind::uint8: return H5::PredType::NATIVE_UINT8;
    case DtypeKind::string: return file_type(d, exact_length);
  }
  throw std::logic_error("memory_type: unknown dtype");
}

std::string describe(const H5::DataType& type) {
  const hid_t id = type.getId();
  const std::size_t size = H5Tget_size(id);
  switch (H5Tget_class(id)) {
    case H5T_FLOAT: return "float" + std::to_string(8 * size);
    case H5T_INTEGER:
      return std::string(H5Tget_sign(id) == H5T_SGN_NONE ? "uint" : "int") + std::to_string(8 * size);
    case H5T_STRING:
      if (H5Tis_variable_str(id) > 0) return "variable-length string";
      return "string" + std::to_string(size);
    case H5T_COMPOUND: return "compound";
    case H5T_ENUM: return "enum";
    case H5T_VLEN: return "variable-length sequence";
    case H5T_ARRAY: return "array";
    default: return "type class " + std::to_string(static_cast<int>(H5Tget_class(id)));
  }
}

bool matches(const H5::DataType& type, const Dtype& d) {
  const hid_t id = type.getId();
  const H5T_class_t cls = H5Tget_class(id);
  const std::size_t size = H5Tget_size(id);
  const bool is_signed = cls == H5T_INTEGER && H5Tget_sign(id) != H5T_SGN_NONE;
  switch (d.kind) {
    case DtypeKind::float64: return cls == H5T_FLOAT && size == 8;
    case DtypeKind::int64: return cls == H5T_INTEGER && size == 8 && is_signed;
    case DtypeKind::uint64: return cls == H5T_INTEGER && size == 8 && !is_signed;
    case DtypeKind::int32: return cls == H5T_INTEGER && size == 4 && is_signed;
    case DtypeKind::uint8: return cls == H5T_INTEGER && size == 1 && !is_signed;
    case DtypeKind::string:
      if (cls != H5T_STRING || H5Tis_variable_str(id) > 0) return false;
      return d.length == 0 || size == d.length;
  }
  return false;
}

bool exists(const H5::H5File& file, const std::string& path) {
  if (path == "/") return true;
  if (path.empty() || path[0] != '/') return false;
  const hid_t id = file.getId();
  std::size_t at = 0;
  while (at != std::string::npos) {
    at = path.find('/', at + 1);
    const std::string prefix = path.substr(0, at);
    if (H5Lexists(id, prefix.c_str(), H5P_DEFAULT) <= 0) return false;
    if (H5Oexists_by_name(id, prefix.c_str(), H5P_DEFAULT) <= 0) return false;
  }
  return true;
}

H5O_type_t object_type(const H5::H5File& file, const std::string& path) {
  H5O_info_t info;
  if (H5Oget_info_by_name2(file.getId(), path.c_str(), &info, H5O_INFO_ALL, H5P_DEFAULT) < 0)
    throw H5::FileIException("H5Oget_info_by_name2", "cannot read the object header of " + path);
  return info.type;
}

bool attribute_exists(const H5::H5Object& object, const std::string& name) {
  return H5Aexists(object.getId(), name.c_str()) > 0;
}

std::vector<char> pack(const std::vector<std::string>& values, std::size_t length) {
  std::vector<char> buffer(values.size() * length, '\0');
  for (std::size_t k = 0; k < values.size(); ++k) {
    if (values[k].size() > length)
      throw std::invalid_argument("string '" + values[k] + "' is longer than " + std::to_string(length) +
                                  " bytes");
    std::memcpy(buffer.data() + k * length, values[k].data(), values[k].size());
  }
  return buffer;
}

std::vector<std::string> unpack(const std::vector<char>& buffer, std::size_t length) {
  std::vector<std::string> out;
  if (length == 0) return out;
  for (std::size_t at = 0; at + length <= buffer.size(); at += length) {
    const char* p = buffer.data() + at;
    out.emplace_back(p, strnlen(p, length));
  }
  return out;
}

std::vector<hsize_t> extents(const H5::DataSet& dataset) {
  const H5::DataSpace space = dataset.getSpace();
  const int rank = space.getSimpleExtentNdims();
  std::vector<hsize_t> dims(static_cast<std::size_t>(rank));
  if (rank > 0) space.getSimpleExtentDims(dims.data());
  return dims;
}

namespace {

// File and memory spaces for rows [first, first + count).
struct RowSelection {
  H5::DataSpace file;
  H5::DataSpace memory;
  bool empty = false;
};

RowSelection select_rows(const H5::DataSet& dataset, hsize_t first, hsize_t count) {
  RowSelection s{dataset.getSpace(), H5::DataSpace(), false};
  const int rank = s.file.getSimpleExtentNdims();
  if (rank == 0) {
    if (first != 0 || count != 1) throw std::out_of_range("scalar dataset: only row 0 of 1");
    s.memory = H5::DataSpace(H5S_SCALAR);
    return s;
  }
  std::vector<hsize_t> dims(static_cast<std::size_t>(rank));
  s.file.getSimpleExtentDims(dims.data());
  if (first + count > dims[0])
    throw std::out_of_range("rows " + std::to_string(first) + " .. " + std::to_string(first + count) +
                            " exceed the dataset's " + std::to_string(dims[0]) + " rows");
  std::vector<hsize_t> start(dims.size(), 0), block = dims;
  start[0] = first;
  block[0] = count;
  hsize_t elements = 1;
  for (hsize_t b : block) elements *= b;
  if (elements == 0) {
    s.empty = true;
    return s;
  }
  s.file.selectHyperslab(H5S_SELECT_SET, block.data(), start.data());
  s.memory = H5::DataSpace(static_cast<int>(block.size()), block.data());
  return s;
}

}  // namespace

void write_rows(const H5::DataSet& dataset, hsize_t first, hsize_t count, const H5::DataType& memory,
                const void* buffer) {
  RowSelection s = select_rows(dataset, first, count);
  if (s.empty) return;
  dataset.write(buffer, memory, s.memory, s.file);
}

void read_rows(const H5::DataSet& dataset, hsize_t first, hsize_t count, const H5::DataType& memory,
               void* buffer) {
  RowSelection s = select_rows(dataset, first, count);
  if (s.empty) return;
  dataset.read(buffer, memory, s.memory, s.file);
}

void read_column(const H5::DataSet& dataset, hsize_t first, hsize_t count, hsize_t column,
                 const H5::DataType& memory, void* buffer) {
  const std::vector<hsize_t> e = extents(dataset);
  if (e.size() != 2 || first + count > e[0] || column >= e[1])
    throw std::out_of_range("read_column: rows " + std::to_string(first) + " + " + std::to_string(count) +
                            ", column " + std::to_string(column) + " outside the dataset");
  if (count == 0) return;
  H5::DataSpace file = dataset.getSpace();
  const hsize_t start[2] = {first, column}, size[2] = {count, 1};
  file.selectHyperslab(H5S_SELECT_SET, size, start);
  const hsize_t memory_size[1] = {count};
  const H5::DataSpace in_memory(1, memory_size);
  dataset.read(buffer, memory, in_memory, file);
}

void create_attribute(H5::H5Object& object, const std::string& name, const Dtype& d,
                      const nlohmann::json& value) {
  const H5::DataSpace scalar(H5S_SCALAR);
  if (d.kind == DtypeKind::string) {
    const std::string text = value.is_string() ? value.get<std::string>() : std::string();
    const std::size_t length = d.length ? d.length : std::max<std::size_t>(text.size(), 1);
    const H5::DataType type = file_type(d, length);
    H5::Attribute a = object.createAttribute(name, type, scalar);
    const std::vector<char> buffer = pack({text}, length);
    a.write(type, buffer.data());
    return;
  }
  H5::Attribute a = object.createAttribute(name, file_type(d), scalar);
  switch (d.kind) {
    case DtypeKind::float64: {
      const double v = value.is_number() ? value.get<double>() : std::numeric_limits<double>::quiet_NaN();
      a.write(H5::PredType::NATIVE_DOUBLE, &v);
      return;
    }
    case DtypeKind::uint64: {
      const uint64_t v = value.is_number() ? value.get<uint64_t>() : 0;
      a.write(H5::PredType::NATIVE_UINT64, &v);
      return;
    }
    default: {
      const int64_t v = value.is_number() ? value.get<int64_t>() : 0;
      a.write(H5::PredType::NATIVE_INT64, &v);
      return;
    }
  }
}

int64_t read_int64_attribute(const H5::H5Object& object, const std::string& name) {
  const H5::Attribute a = object.openAttribute(name);
  if (a.getTypeClass() != H5T_INTEGER)
    throw std::runtime_error("attribute " + name + " is " + describe(a.getDataType()) + ", not an integer");
  int64_t v = 0;
  a.read(H5::PredType::NATIVE_INT64, &v);
  return v;
}

void write_int64_attribute(const H5::H5Object& object, const std::string& name, int64_t value) {
  const H5::Attribute a = object.openAttribute(name);
  a.write(H5::PredType::NATIVE_INT64, &value);
}

std::string read_string_attribute(const H5::H5Object& object, const std::string& name) {
  const H5::Attribute a = object.openAttribute(name);
  const H5::DataType type = a.getDataType();
  if (!matches(type, Dtype{DtypeKind::string, 0}))
    throw std::runtime_error("attribute " + name + " is " + describe(type) + ", not a fixed-length string");
  const std::size_t length = type.getSize();
  std::vector<char> buffer(length, '\0');
  a.read(type, buffer.data());
  return unpack(buffer, length).at(0);
}

void write_string_attribute(const H5::H5Object& object, const std::string& name, const std::string& value) {
  const H5::Attribute a = object.openAttribute(name);
  const H5::DataType type = a.getDataType();
  const std::vector<char> buffer = pack({value}, type.getSize());
  a.write(type, buffer.data());
}

}  // namespace buckle::io::h5
