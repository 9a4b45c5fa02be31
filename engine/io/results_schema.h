#pragma once
// The results layout as data: results_schema/results.v<N>.json, compiled into the library
// (engine/io/CMakeLists.txt). The writer (results_file.cc) creates every object from it and
// the checker (check_results.cc) validates files against it, so the file, the checker and the
// JSON that Python/MATLAB readers see cannot drift apart.
//
// Object paths may contain "{slot}": the object repeats for slot = 0 .. dim(repeat)-1, named
// by slot_name(). Shapes are lists of dimension names (the JSON's "dimensions") or
// decimal literals; an empty shape is a scalar.

#include <cstddef>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

namespace buckle::io {

// Element types of the schema's "dtype".
enum class DtypeKind { float64, int64, uint64, int32, uint8, string };
struct Dtype {
  DtypeKind kind = DtypeKind::float64;
  std::size_t length = 0;  // strings: fixed byte length; 0 = the exact length of the value
};
// Parses "float64" | "int64" | "uint64" | "int32" | "uint8" | "string" | "string<N>";
// throws std::invalid_argument otherwise.
Dtype parse_dtype(const std::string& name);

struct SchemaAttribute {
  std::string name;
  std::string dtype;
  std::string description;
  nlohmann::json value;                  // null, or the value every file must have
  nlohmann::json fill;                   // null, or the value written at creation
  std::vector<std::string> enum_values;  // empty: any value
  std::string dimension;                 // non-empty: the attribute's value is this dimension
};

struct SchemaObject {
  std::string path;
  bool is_group = false;
  bool optional = false;                 // may be absent: a group (then so is its subtree), or a
                                         // dataset so marked (the writer creates it always, the
                                         // checker validates it where it exists)
  std::string repeat;                    // dimension that "{slot}" runs over ("" if none; objects
                                         // below a repeated group inherit it)
  std::string description;
  std::vector<SchemaAttribute> attributes;
  // datasets only
  std::string dtype;
  std::vector<std::string> shape;
  bool has_units = false;
  std::string units;
  nlohmann::json fill;                   // null: type default (NaN, 0, "")
  std::vector<std::string> enum_values;
  std::string written;                   // create | create_or_row | row | flush | trace |
                                         // summary | evaluation | best
  // Per-row float64 datasets: the root's evaluate values under which a completed row with
  // status "ok" holds a finite value ("finite_if_ok"; empty: NaN allowed).
  std::vector<std::string> finite_if_ok;
};

struct ResultsSchema {
  std::string name;
  int64_t version = 0;
  std::vector<std::string> dimensions;
  std::vector<SchemaObject> objects;     // parents before children
  // The object with exactly this (unexpanded) path; throws std::out_of_range.
  const SchemaObject& find(const std::string& path) const;
};

// The layout version the writer creates, and the oldest one buckle reads (and resumes in its
// own version). What changed between them: the "versions" convention of the current JSON.
inline constexpr int64_t kCurrentResultsVersion = 2;
inline constexpr int64_t kOldestResultsVersion = 1;
bool readable_results_version(int64_t version);

// The embedded JSON text and its parsed form of a readable version (parsed once; a malformed
// embedded schema is a build defect and throws std::logic_error; another version
// std::out_of_range).
std::string_view results_schema_text(int64_t version);
const ResultsSchema& results_schema(int64_t version);
inline const ResultsSchema& current_results_schema() { return results_schema(kCurrentResultsVersion); }

// Name of trace slot `slot` of n_slots: zero-padded to max(3, digits of n_slots - 1).
std::string slot_name(int64_t slot, int64_t n_slots);
// Replaces "{slot}" in a schema path.
std::string expand_slot(const std::string& path, const std::string& slot);
// True if `shape_entry` is a decimal literal (fixed extent).
bool is_literal_extent(const std::string& shape_entry);

}  // namespace buckle::io
