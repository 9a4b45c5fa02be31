#pragma once
// Shared pieces of the io tests: a temporary directory, a small but complete layout (every
// optional part present), rows whose every field derives from one number (so a torn row is
// detectable), and file helpers.

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "engine/io/results_file.h"

namespace buckle::io::test {

namespace fs = std::filesystem;

class TempDir {
 public:
  TempDir() {
    std::string pattern = (fs::temp_directory_path() / "buckle_io_test_XXXXXX").string();
    if (!mkdtemp(pattern.data())) throw std::runtime_error("mkdtemp failed");
    path_ = pattern;
  }
  ~TempDir() {
    std::error_code ec;
    fs::permissions(path_, fs::perms::owner_all, fs::perm_options::add, ec);
    fs::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  std::string file(const std::string& name) const { return (path_ / name).string(); }
  const fs::path& path() const { return path_; }
  // Names in the directory (to see that no temporary file was left behind).
  std::vector<std::string> entries() const {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(path_)) names.push_back(e.path().filename().string());
    return names;
  }

 private:
  fs::path path_;
};

inline std::string read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

inline FileLayout test_layout(int64_t rows = 6) {
  FileLayout l;
  l.n_samples_in_file = rows;
  l.parameter_names = {"model.support_A.k_r_y", "controller.q.q1", "simulation.ramp_rate_N_per_s"};
  l.parameter_units = {"N m", "1", "N/s"};
  l.n_trace_slots = 3;
  l.trace_capacity = 8;
  l.quantile_levels = {0.05, 0.25, 0.5, 0.75, 0.95};
  l.optimization_capacity = 5;
  l.optimization_variable_names = {"controller.q.q1", "controller.r.r1"};
  return l;
}

inline RootInfo test_root(int64_t n_samples = 10) {
  RootInfo r;
  r.buckle_version = "0.1.0";
  r.git_commit = "abcdef123456";
  r.study_name = "io_test";
  r.study_kind = "monte_carlo";
  r.study_file = "studies/io_test.toml";
  r.study_text = "# io test\n[study]\nname = \"io_test\"\nkind = \"monte_carlo\"\n";
  r.seed = -42;  // int64: negative seeds round-trip too
  r.evaluate = "both";
  r.shard_index = 2;
  r.shard_count = 3;
  r.n_samples = n_samples;
  return r;
}

// test_root() for a file of `rows` rows that check-results accepts (n_rows = the shard's rows
// of n_samples): shard 2/3 of a study of 3 * rows samples holds exactly `rows` rows.
inline RootInfo shard_root(int64_t rows) { return test_root(3 * rows); }

inline NominalInfo test_nominal() {
  NominalInfo n;
  n.F_cr_N = 3206.25;
  n.F_cr_reduced_N = 3190.5;
  n.F_adm_static_N = 2858.125;
  n.admissible_deflection_m = 5e-4;
  n.natural_frequencies_Hz = {21.5, 21.6, 84.1, 84.3, 190.0, 191.0};
  n.buckling_loads_N = {3206.25, 3210.0, 12800.0};
  n.damping_ratios = {0.01, 0.011, 0.02, 0.021, 0.03, 0.031};
  GainScheduleInfo& g = n.gain_schedule;
  g.design_loads_N = {0, 500, 1000};
  g.basis_load_N = {0, 0, 1000};
  g.care_relative_residual = {1e-14, 2e-14, 3e-13};
  for (int d = 0; d < 3; ++d) {
    std::array<double, 48> K{};
    for (int k = 0; k < 48; ++k) K[static_cast<std::size_t>(k)] = 1000.0 * d + k + 0.25;
    g.K.push_back(K);
  }
  return n;
}

// A row whose every field derives from v (integer), so that a reader can tell a whole row
// from a torn one: row_is_consistent(row) recovers v and checks every field.
inline SampleRow row_from(int64_t index, int64_t v) {
  SampleRow r;
  r.index = index;
  r.seed = static_cast<uint64_t>(v) * 7919u + 0xFFFF'FFFF'0000'0000ull;  // beyond int64 range
  const double x = static_cast<double>(v);
  r.parameters = {x + 0.5, -x, x * 1e-3};
  r.status = v % 5 == 4 ? "error" : "ok";
  r.message = r.status == "error" ? "sample " + std::to_string(v) + " failed" : "";
  r.F_max_N = 3000 + x;
  r.F_max_over_F_cr = (3000 + x) / 3206.25;
  r.F_max_eigen_N = v % 3 == 0 ? kNotEvaluated : 3100 + x;
  r.F_adm_passive_N = 2800 + x;
  r.F_cr_N = 3206.25 + x;
  r.F_cr_reduced_N = 3190 + x;
  r.ramp_outcome = r.status == "error" ? "failed_nonfinite" : "held";
  r.eigen_outcome = v % 3 == 0 ? "" : "found";
  r.unstable_frequency_Hz = 20 + x;
  r.unstable_growth_rate_per_s = 0.1 * x;
  r.unstable_mode = static_cast<int>(v % 4) + 1;
  r.F_max_robust_N = v % 3 == 0 ? kNotEvaluated : 3000 + x;
  r.robust_ceiling_N = v % 3 == 0 ? kNotEvaluated : 5100 + x;
  r.wall_time_s = 0.01 * x;
  return r;
}

inline bool same_double(double a, double b) { return (std::isnan(a) && std::isnan(b)) || a == b; }

// Returns "" if every field of `r` is what row_from(r.index, v) gives for one v, else the field.
inline std::string row_inconsistency(const SampleRow& r) {
  if (r.parameters.size() != 3) return "parameters size";
  const double x = r.parameters[0] - 0.5;
  const auto v = static_cast<int64_t>(x);
  if (static_cast<double>(v) != x) return "parameters[0] not integral";
  const SampleRow e = row_from(r.index, v);
  if (r.seed != e.seed) return "seed";
  for (int j = 0; j < 3; ++j)
    if (!same_double(r.parameters[static_cast<std::size_t>(j)], e.parameters[static_cast<std::size_t>(j)]))
      return "parameters";
  if (r.status != e.status) return "status";
  if (r.message != e.message) return "message";
  if (!same_double(r.F_max_N, e.F_max_N)) return "F_max_N";
  if (!same_double(r.F_max_over_F_cr, e.F_max_over_F_cr)) return "F_max_over_F_cr";
  if (!same_double(r.F_max_eigen_N, e.F_max_eigen_N)) return "F_max_eigen_N";
  if (!same_double(r.F_adm_passive_N, e.F_adm_passive_N)) return "F_adm_passive_N";
  if (!same_double(r.F_cr_N, e.F_cr_N)) return "F_cr_N";
  if (!same_double(r.F_cr_reduced_N, e.F_cr_reduced_N)) return "F_cr_reduced_N";
  if (r.ramp_outcome != e.ramp_outcome) return "ramp_outcome";
  if (r.eigen_outcome != e.eigen_outcome) return "eigen_outcome";
  if (!same_double(r.unstable_frequency_Hz, e.unstable_frequency_Hz)) return "unstable_frequency_Hz";
  if (!same_double(r.unstable_growth_rate_per_s, e.unstable_growth_rate_per_s)) return "unstable_growth_rate_per_s";
  if (r.unstable_mode != e.unstable_mode) return "unstable_mode";
  if (!same_double(r.F_max_robust_N, e.F_max_robust_N)) return "F_max_robust_N";
  if (!same_double(r.robust_ceiling_N, e.robust_ceiling_N)) return "robust_ceiling_N";
  if (!same_double(r.wall_time_s, e.wall_time_s)) return "wall_time_s";
  return "";
}

// A trace of `rows` rows whose values derive from v.
inline TraceData trace_from(int64_t sample_index, int64_t v, std::size_t rows, const std::string& kind = "controlled") {
  TraceData t;
  t.sample_index = sample_index;
  t.kind = kind;
  for (std::size_t k = 0; k < rows; ++k) {
    const double x = static_cast<double>(v) + 1e-3 * static_cast<double>(k);
    t.t_s.push_back(x);
    t.F_x_N.push_back(10 * x);
    t.v_c_m.push_back(1e-4 * x);
    t.w_c_m.push_back(-1e-4 * x);
    t.u_N.push_back({x, x + 1, x + 2, x + 3});
    t.strain.push_back({1e-6 * x, 2e-6 * x, 3e-6 * x, 4e-6 * x});
  }
  return t;
}

inline void expect_same_trace(const TraceData& a, const TraceData& b) {
  EXPECT_EQ(a.sample_index, b.sample_index);
  EXPECT_EQ(a.kind, b.kind);
  EXPECT_EQ(a.t_s, b.t_s);
  EXPECT_EQ(a.F_x_N, b.F_x_N);
  EXPECT_EQ(a.v_c_m, b.v_c_m);
  EXPECT_EQ(a.w_c_m, b.w_c_m);
  EXPECT_EQ(a.u_N, b.u_N);
  EXPECT_EQ(a.strain, b.strain);
}

}  // namespace buckle::io::test
