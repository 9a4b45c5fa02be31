#pragma once
// Validation of a results file against the compiled-in schema of its version
// (results_schema/results.v<N>.json), behind `buckle check-results FILE.h5`.
//
// Checks: the file opens as HDF5; every element of every dataset can be read (so every chunk
// passes its Fletcher32 checksum, chunked_storage.h); root schema_name = "buckle-results" and a supported
// schema_version (1 or 2, results_schema.h; otherwise only that is reported); every required group, dataset and
// attribute exists (an absent optional group skips its subtree; an absent group's children are
// not reported again); dtypes (fixed-length strings of the stated length, no variable-length
// types); shapes against the symbolic dimensions, consistently across the whole file (the first
// object that fixes a dimension binds it; the /traces attributes n_slots and capacity bind
// theirs); units attributes equal to the schema's and a description on every dataset; fixed
// attribute values; enum strings (per-sample datasets: completed rows only; optimization history:
// the first `length` rows; attributes: always). Plus the semantics the schema cannot say:
// completed is 0/1, a completed row is not "pending" and has a unique index in 0 .. n_samples-1,
// a completed row with status "ok" holds finite values where the schema's finite_if_ok says so
// (F_max_N when the ramp was evaluated, ...), n_rows = the rows of shard K/N of n_samples
// (shard_index_rule(K, N).rows_below(n_samples); n_samples for a whole study), 1 <= shard_index
// <= shard_count, study_hash = io::study_hash of /study_text and /study_overrides, trace and history lengths within
// capacity, used trace slots have a sample index and a kind. Objects the schema does not list
// are ignored.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace buckle::io {

struct CheckReport {
  std::string path;
  // One line per problem, each naming the HDF5 path: "/samples/F_max_N: units is 'kN', the
  // schema says 'N'". Empty if the file is valid.
  std::vector<std::string> problems;
  bool ok() const { return problems.empty(); }
  // False if the file could not be opened as HDF5 at all (missing, not HDF5, locked by a
  // writer); the one problem then says why.
  bool opened = false;
  // One line describing the file (empty if it could not be read at all), e.g.
  // "buckle-results v1, study 'grid_demo' (grid, evaluate=ramp), shard 1/1, 10 of 10 rows
  // completed (9 ok, 1 error), 3 parameters, 2 of 4 trace slots used"
  std::string summary;
  nlohmann::json facts;  // the same as JSON (dimensions, counts)
};

// Never throws for a bad file: every failure is a problem in the report.
CheckReport check_results_file(const std::string& path);

// The problems of a report in one line, for a refusal: the first, and how to see the rest, e.g.
// "/samples/completed[3]: is 7, not 0 or 1 (and 2 more problems: buckle check-results r.h5)".
std::string first_problem_line(const CheckReport& report);

}  // namespace buckle::io
