#pragma once
// Internal helpers over the HDF5 C++ API (H5Cpp.h) for results_file.cc and check_results.cc:
// the HDF5 types of the schema's dtypes, fixed-length NUL-padded strings, row-wise hyperslab
// I/O, existence tests that never throw, and readable HDF5 error text.
//
// Threads: Debian builds HDF5 with --enable-threadsafe (libhdf5.settings: "Threadsafety: yes"),
// which serialises the library's calls but keeps an error stack, and its handler, per thread.
// buckle still makes the HDF5 calls on one results file from one thread at a time
// (results_file.h); the error capture below is installed per thread.

#include <H5Cpp.h>

#include <cstddef>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "engine/io/results_schema.h"

namespace buckle::io::h5 {

// Installs (once per thread) an HDF5 error handler that prints nothing, keeps the text of the
// latest error stack for last_error_text() and then clears the stack. Call in every thread
// before its first HDF5 call: HDF5's default handler prints the whole stack ("HDF5-DIAG: Error
// detected in HDF5 ...", ~20 lines) to stderr, and a stack left holding entries when its
// thread ends keeps error messages referenced, so that the library's exit handler cannot close
// them ("HDF5: infinite loop closing library").
void install_error_capture();
// The innermost messages of the calling thread's latest HDF5 error stack, e.g. "unable to lock
// file, errno = 11, error message = 'Resource temporarily unavailable'" ("" if none was
// captured).
std::string last_error_text();
// Whether that stack came from the Fletcher32 filter refusing a chunk whose stored checksum
// does not match its data (chunked_storage.h).
bool last_error_was_checksum();

// A file close that fails (a full disk while HDF5 flushes its metadata) leaves HDF5 1.10's
// file table holding a half-destroyed file, and the library's exit handler (H5close, run by
// the C++ API's static destructor) then crashes on it (fixed upstream in 1.14). Every failed
// close is recorded here; the CLI then ends the process without running the library's exit
// handlers (`library_damaged`), after its own message.
// The same after any HDF5 error (the error capture records each; a valid file causes none):
// reading a damaged file, HDF5 1.10.8 can leak memory inside the library on its error paths
// (seen for a flipped byte in an object header's size and in a chunked layout's chunk extent),
// and its exit handler then loops over the leftovers and prints "HDF5: infinite loop closing
// library". Every file buckle opened is closed by then.
void note_failed_close();
void note_hdf5_error();
bool library_damaged();
// What a failed H5Fopen's error text (last_error_text) suggests to the user: another process's
// lock, a truncated file; "" otherwise. Starts with a space.
std::string open_failure_hint(const std::string& detail);
// H5Fclose(id), recording a failure; true on success.
bool close_file(hid_t id);

// While alive, std::cerr drops what is written to it: the HDF5 C++ API's destructors print
// "DataSet::~DataSet - H5Dclose failed" there when a close fails after a write error, and
// buckle reports that failure itself, once. Only around HDF5 calls (one thread at a time).
class QuietHdf5Destructors {
 public:
  QuietHdf5Destructors();
  ~QuietHdf5Destructors();
  QuietHdf5Destructors(const QuietHdf5Destructors&) = delete;
  QuietHdf5Destructors& operator=(const QuietHdf5Destructors&) = delete;

 private:
  std::streambuf* saved_;
};

// File / memory type of a schema dtype; strings get `exact_length` bytes if dtype.length is 0.
H5::DataType file_type(const Dtype& dtype, std::size_t exact_length = 1);
H5::DataType memory_type(const Dtype& dtype, std::size_t exact_length = 1);
// Schema-style name of a stored type: "float64", "int32", "string32", "variable-length
// string", "float32", "compound", ...
std::string describe(const H5::DataType& type);
// True if `type` is what `dtype` asks for (a "string" dtype accepts any fixed length).
bool matches(const H5::DataType& type, const Dtype& dtype);

// Whether the object at an absolute path exists (checks every component; never throws).
bool exists(const H5::H5File& file, const std::string& path);
// The type of the object at an absolute path (group, dataset, ...); throws H5::Exception if its
// header cannot be read whole. Reads all of the object info, as a reader walking the file does
// (h5py's visititems): a damaged header message that opening the object does not need (its
// attribute or header bookkeeping) still fails here.
H5O_type_t object_type(const H5::H5File& file, const std::string& path);
bool attribute_exists(const H5::H5Object& object, const std::string& name);

// Fixed-length strings: `count` NUL-padded fields of `length` bytes (strings longer than
// `length` are an error here: callers cut or refuse first).
std::vector<char> pack(const std::vector<std::string>& values, std::size_t length);
std::vector<std::string> unpack(const std::vector<char>& buffer, std::size_t length);

// Extents of a dataset (empty for a scalar).
std::vector<hsize_t> extents(const H5::DataSet& dataset);

// Rows [first, first + count) along dimension 0, all of the other dimensions; `count` may be 0.
// For a scalar dataset first must be 0 and count 1.
void write_rows(const H5::DataSet& dataset, hsize_t first, hsize_t count, const H5::DataType& memory,
                const void* buffer);
void read_rows(const H5::DataSet& dataset, hsize_t first, hsize_t count, const H5::DataType& memory,
               void* buffer);
// Rows [first, first + count) of column `column` of a two-dimensional dataset; `count` may be 0.
void read_column(const H5::DataSet& dataset, hsize_t first, hsize_t count, hsize_t column,
                 const H5::DataType& memory, void* buffer);

// Attributes (scalar). create_attribute writes `value` (a JSON number or string) at creation;
// string attributes of dtype "string" get the exact length of the value.
void create_attribute(H5::H5Object& object, const std::string& name, const Dtype& dtype,
                      const nlohmann::json& value);
int64_t read_int64_attribute(const H5::H5Object& object, const std::string& name);
void write_int64_attribute(const H5::H5Object& object, const std::string& name, int64_t value);
// Reads a fixed-length string attribute; throws std::runtime_error if the
// attribute holds a variable-length or non-string type.
std::string read_string_attribute(const H5::H5Object& object, const std::string& name);
// Overwrites a fixed-length string attribute in place (value must fit its length).
void write_string_attribute(const H5::H5Object& object, const std::string& name, const std::string& value);

}  // namespace buckle::io::h5
