// ResultsFile: round trip of every field, refusals (overwrite, unwritable path, bad layout),
// atomic creation, the commit protocol (completed only after flush, un-commit before rewrite),
// resume, and the second-writer lock. Processes that "crash" are forked children that leave
// with _exit() without flushing or closing.

#include "engine/io/results_file.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <H5Cpp.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <numbers>
#include <regex>

#include "engine/io/check_results.h"
#include "engine/io/hdf5_access.h"
#include "engine/io/results_schema.h"
#include "engine/io/study_hash.h"
#include "engine/io/summary.h"
#include "tests/io/results_fixtures.h"
#include "tests/support/paths.h"

namespace buckle::io::test {
namespace {

using Reason = ResultsFileError::Reason;

// Runs `body` in a forked child; returns its exit code (or 128 + signal). The child leaves with
// _exit(); a body that simulates a crash calls _exit itself while its ResultsFile is open, so
// that no destructor, flush or close runs.
int in_child(const std::function<int()>& body) {
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) {
    int code = 99;
    try {
      code = body();
    } catch (...) {
      code = 98;
    }
    _exit(code);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

// Expects `f` to throw ResultsFileError with `reason` and a message containing every `parts`.
void expect_error(const std::function<void()>& f, Reason reason, const std::vector<std::string>& parts) {
  try {
    f();
    ADD_FAILURE() << "no ResultsFileError thrown";
  } catch (const ResultsFileError& e) {
    EXPECT_EQ(static_cast<int>(e.reason()), static_cast<int>(reason)) << e.what();
    for (const auto& p : parts) EXPECT_NE(std::string(e.what()).find(p), std::string::npos) << e.what() << "\nmissing: " << p;
  }
}

void expect_same_row(const SampleRow& a, const SampleRow& b) {
  EXPECT_EQ(a.index, b.index);
  EXPECT_EQ(a.seed, b.seed);
  ASSERT_EQ(a.parameters.size(), b.parameters.size());
  for (std::size_t j = 0; j < a.parameters.size(); ++j) EXPECT_TRUE(same_double(a.parameters[j], b.parameters[j]));
  EXPECT_EQ(a.status, b.status);
  EXPECT_EQ(a.message, b.message);
  EXPECT_TRUE(same_double(a.F_max_N, b.F_max_N));
  EXPECT_TRUE(same_double(a.F_max_over_F_cr, b.F_max_over_F_cr));
  EXPECT_TRUE(same_double(a.F_max_eigen_N, b.F_max_eigen_N));
  EXPECT_TRUE(same_double(a.F_adm_passive_N, b.F_adm_passive_N));
  EXPECT_TRUE(same_double(a.F_cr_N, b.F_cr_N));
  EXPECT_TRUE(same_double(a.F_cr_reduced_N, b.F_cr_reduced_N));
  EXPECT_EQ(a.ramp_outcome, b.ramp_outcome);
  EXPECT_EQ(a.eigen_outcome, b.eigen_outcome);
  EXPECT_TRUE(same_double(a.unstable_frequency_Hz, b.unstable_frequency_Hz));
  EXPECT_TRUE(same_double(a.unstable_growth_rate_per_s, b.unstable_growth_rate_per_s));
  EXPECT_EQ(a.unstable_mode, b.unstable_mode);
  EXPECT_TRUE(same_double(a.wall_time_s, b.wall_time_s));
}

TEST(ResultsFile, RoundTripsEveryField) {
  TempDir dir;
  const std::string path = dir.file("r.h5");
  FileLayout layout = test_layout(6);
  layout.sample_index = {1, 2};  // samples 1 3 5 7 9 11: shard 2/2 of 12
  RootInfo root = test_root(12);
  root.shard_count = 2;
  const NominalInfo nominal = test_nominal();

  std::vector<SampleRow> rows;
  for (int64_t k = 0; k < 6; ++k) rows.push_back(row_from(1 + 2 * k, k));
  rows[2].message = std::string(300, 'x');  // cut to 256 bytes ending in "..."
  const TraceData long_trace = trace_from(3, 2, 12);  // more rows than capacity 8
  const TraceData passive = trace_from(1, 5, 4, "passive");
  SummaryData summary;
  summary.n_completed = 6;
  summary.n_ok = 5;
  summary.n_error = 1;
  summary.at("F_max_N").stats = {5, 3001.5, 2.25, 3000, 3004, layout.quantile_levels,
                                 {3000.2, 3001, 3002, 3003, 3003.8}};
  summary.at("F_max_eigen_N").stats = {0, kNotEvaluated, kNotEvaluated, kNotEvaluated, kNotEvaluated,
                                       layout.quantile_levels, std::vector<double>(5, kNotEvaluated)};
  summary.at("F_max_N").spearman = {1.0, -1.0, kNotEvaluated};
  summary.at("F_max_eigen_N").spearman = {0.5, -0.5, 0.25};
  summary.at("F_max_N").spearman_n = {5, 5, 3};
  summary.at("F_max_N").spearman_ci = {{1.0, 1.0}, {-1.0, -1.0}, {kNotEvaluated, kNotEvaluated}};
  summary.at("F_max_eigen_N").spearman_n = {0, 1, 2};
  summary.at("F_max_eigen_N").spearman_ci = {{0.125, 0.75}, {-0.75, -0.125}, {-0.5, 0.625}};
  const OptimizationEntry e0{{1.5, 2.5}, -3100, 3100, "ok", 1.25};
  const OptimizationEntry e1{{1.75, 2.25}, kNotEvaluated, kNotEvaluated, "error", 0.5};
  const OptimizationBest best{{1.5, 2.5}, 3100, 3099.5, -3100};
  {
    ResultsFile f = ResultsFile::create(path, layout, root, nominal, false);
    for (int64_t k = 0; k < 6; ++k) f.write_row(k, rows[static_cast<std::size_t>(k)]);
    f.write_trace(0, long_trace);
    f.write_trace(2, passive);
    f.write_summary(summary);
    f.write_optimization_entry(0, e0);
    f.write_optimization_entry(1, e1);
    f.write_optimization_best(best);
    f.write_optimization_result("XTOL_REACHED");
    f.close();
  }
  const ResultsFile f = ResultsFile::open_existing(path, false);
  // root
  const RootInfo& r = f.root();
  EXPECT_EQ(r.buckle_version, root.buckle_version);
  EXPECT_EQ(r.git_commit, root.git_commit);
  EXPECT_TRUE(std::regex_match(r.created_utc, std::regex(R"(\d{4}-\d\d-\d\dT\d\d:\d\d:\d\dZ)"))) << r.created_utc;
  EXPECT_EQ(r.study_name, root.study_name);
  EXPECT_EQ(r.study_kind, root.study_kind);
  EXPECT_EQ(r.study_file, root.study_file);
  EXPECT_EQ(r.study_text, root.study_text);
  EXPECT_EQ(r.study_hash, sha256_hex(root.study_text));
  EXPECT_EQ(r.seed, root.seed);
  EXPECT_EQ(r.evaluate, root.evaluate);
  EXPECT_EQ(r.shard_index, 2);
  EXPECT_EQ(r.shard_count, 2);
  EXPECT_EQ(r.n_samples, 12);
  // layout
  EXPECT_EQ(f.layout().n_samples_in_file, 6);
  EXPECT_EQ(f.layout().parameter_names, layout.parameter_names);
  EXPECT_EQ(f.layout().parameter_units, layout.parameter_units);
  EXPECT_EQ(f.layout().n_trace_slots, 3);
  EXPECT_EQ(f.layout().trace_capacity, 8);
  EXPECT_EQ(f.layout().quantile_levels, layout.quantile_levels);
  EXPECT_EQ(f.layout().optimization_capacity, 5);
  EXPECT_EQ(f.layout().optimization_variable_names, layout.optimization_variable_names);
  EXPECT_EQ(f.sample_indices(), (std::vector<int64_t>{1, 3, 5, 7, 9, 11}));
  EXPECT_FALSE(f.layout().sample_index.given());  // not read back: sample_indices() reads the rows'
  // nominal
  const NominalInfo& n = f.nominal();
  EXPECT_EQ(n.F_cr_N, nominal.F_cr_N);
  EXPECT_EQ(n.F_cr_reduced_N, nominal.F_cr_reduced_N);
  EXPECT_EQ(n.F_adm_static_N, nominal.F_adm_static_N);
  EXPECT_EQ(n.admissible_deflection_m, nominal.admissible_deflection_m);
  EXPECT_EQ(n.natural_frequencies_Hz, nominal.natural_frequencies_Hz);
  EXPECT_EQ(n.buckling_loads_N, nominal.buckling_loads_N);
  EXPECT_EQ(n.damping_ratios, nominal.damping_ratios);
  EXPECT_EQ(n.gain_schedule.design_loads_N, nominal.gain_schedule.design_loads_N);
  EXPECT_EQ(n.gain_schedule.basis_load_N, nominal.gain_schedule.basis_load_N);
  EXPECT_EQ(n.gain_schedule.K, nominal.gain_schedule.K);
  EXPECT_EQ(n.gain_schedule.care_relative_residual, nominal.gain_schedule.care_relative_residual);
  // rows
  EXPECT_EQ(f.completed(), std::vector<uint8_t>(6, 1));
  for (int64_t k = 0; k < 6; ++k) {
    SampleRow expected = rows[static_cast<std::size_t>(k)];
    if (k == 2) expected.message = std::string(253, 'x') + "...";
    expect_same_row(f.read_row(k), expected);
  }
  // traces
  TraceData cut = long_trace;
  for (auto* v : {&cut.t_s, &cut.F_x_N, &cut.v_c_m, &cut.w_c_m}) v->resize(8);
  cut.u_N.resize(8);
  cut.strain.resize(8);
  expect_same_trace(f.read_trace(0), cut);
  expect_same_trace(f.read_trace(2), passive);
  const TraceData unused = f.read_trace(1);
  EXPECT_EQ(unused.sample_index, -1);
  EXPECT_EQ(unused.kind, "");
  EXPECT_TRUE(unused.t_s.empty());
  // summary
  const SummaryData s = f.read_summary();
  EXPECT_EQ(s.n_completed, 6);
  EXPECT_EQ(s.n_ok, 5);
  EXPECT_EQ(s.n_error, 1);
  EXPECT_EQ(s.at("F_max_N").stats.count, 5);
  EXPECT_EQ(s.at("F_max_N").stats.mean, 3001.5);
  EXPECT_EQ(s.at("F_max_N").stats.std, 2.25);
  EXPECT_EQ(s.at("F_max_N").stats.min, 3000);
  EXPECT_EQ(s.at("F_max_N").stats.max, 3004);
  EXPECT_EQ(s.at("F_max_N").stats.quantile_levels, layout.quantile_levels);
  EXPECT_EQ(s.at("F_max_N").stats.quantiles, summary.at("F_max_N").stats.quantiles);
  EXPECT_EQ(s.at("F_max_eigen_N").stats.count, 0);
  EXPECT_TRUE(std::isnan(s.at("F_max_eigen_N").stats.mean));
  EXPECT_TRUE(std::isnan(s.at("F_max_eigen_N").stats.quantiles[2]));
  EXPECT_EQ(s.at("F_max_N").spearman[0], 1.0);
  EXPECT_EQ(s.at("F_max_N").spearman[1], -1.0);
  EXPECT_TRUE(std::isnan(s.at("F_max_N").spearman[2]));
  EXPECT_EQ(s.at("F_max_eigen_N").spearman, summary.at("F_max_eigen_N").spearman);
  EXPECT_EQ(s.at("F_max_N").spearman_n, summary.at("F_max_N").spearman_n);
  EXPECT_EQ(s.at("F_max_eigen_N").spearman_n, summary.at("F_max_eigen_N").spearman_n);
  ASSERT_EQ(s.at("F_max_N").spearman_ci.size(), 3u);
  EXPECT_EQ(s.at("F_max_N").spearman_ci[1].low, -1.0);
  EXPECT_EQ(s.at("F_max_N").spearman_ci[1].high, -1.0);
  EXPECT_TRUE(std::isnan(s.at("F_max_N").spearman_ci[2].low));
  ASSERT_EQ(s.at("F_max_eigen_N").spearman_ci.size(), 3u);
  for (std::size_t j = 0; j < 3; ++j) {  // stored as rows (low, high) of [n_parameters, 2]
    EXPECT_EQ(s.at("F_max_eigen_N").spearman_ci[j].low, summary.at("F_max_eigen_N").spearman_ci[j].low) << j;
    EXPECT_EQ(s.at("F_max_eigen_N").spearman_ci[j].high, summary.at("F_max_eigen_N").spearman_ci[j].high) << j;
  }
  {
    H5::H5File h(path, H5F_ACC_RDONLY);
    const H5::DataSet ci = h.openDataSet("/summary/spearman_F_max_eigen_ci");
    hsize_t dims[2] = {0, 0};
    ASSERT_EQ(ci.getSpace().getSimpleExtentDims(dims), 2);
    EXPECT_EQ(dims[0], 3u);
    EXPECT_EQ(dims[1], 2u);
    double raw[6];
    ci.read(raw, H5::PredType::NATIVE_DOUBLE);
    EXPECT_EQ(raw[2], -0.75);
    EXPECT_EQ(raw[3], -0.125);
  }
  // optimization
  EXPECT_EQ(f.optimization_length(), 2);
  const OptimizationEntry r0 = f.read_optimization_entry(0), r1 = f.read_optimization_entry(1);
  EXPECT_EQ(r0.variables, e0.variables);
  EXPECT_EQ(r0.objective, e0.objective);
  EXPECT_EQ(r0.F_max_N, e0.F_max_N);
  EXPECT_EQ(r0.status, "ok");
  EXPECT_EQ(r0.time_s, e0.time_s);
  EXPECT_TRUE(std::isnan(r1.objective));
  EXPECT_EQ(r1.status, "error");
  EXPECT_EQ(f.read_optimization_entry(2).status, "pending");  // fill value
  const OptimizationBest b = f.read_optimization_best();
  EXPECT_EQ(b.variables, best.variables);
  EXPECT_EQ(b.F_max_N, best.F_max_N);
  EXPECT_EQ(b.F_max_confirmed_N, best.F_max_confirmed_N);
  EXPECT_EQ(b.objective, best.objective);
  EXPECT_EQ(f.read_optimization_result(), "XTOL_REACHED");

  const CheckReport report = check_results_file(path);
  EXPECT_TRUE(report.ok()) << ::testing::PrintToString(report.problems);
}

TEST(ResultsFile, FreshFileHoldsFillValues) {
  TempDir dir;
  const std::string path = dir.file("fresh.h5");
  ResultsFile::create(path, test_layout(4), shard_root(4), test_nominal(), false).close();
  const ResultsFile f = ResultsFile::open_existing(path, false);
  EXPECT_EQ(f.completed(), std::vector<uint8_t>(4, 0));
  EXPECT_EQ(f.sample_indices(), std::vector<int64_t>(4, -1));
  const SampleRow r = f.read_row(3);
  EXPECT_EQ(r.index, -1);
  EXPECT_EQ(r.status, "pending");
  EXPECT_EQ(r.message, "");
  EXPECT_TRUE(std::isnan(r.F_max_N));
  EXPECT_TRUE(std::isnan(r.parameters[1]));
  EXPECT_EQ(r.unstable_mode, 0);
  EXPECT_EQ(f.read_summary().n_completed, 0);
  EXPECT_EQ(f.optimization_length(), 0);
  EXPECT_EQ(f.read_optimization_result(), "not_ended");  // fill value
  EXPECT_TRUE(check_results_file(path).ok());
}

// A version 2 file written before /summary/spearman_*_n and _ci were added: valid, its summary
// reads without them, and rewriting its summary (a resume) keeps its layout.
// A version 1 file (tests/data/results_v1, written by buckle 7749719) has no Spearman counts and
// intervals; its summary is rewritten without them, and the file stays valid.
TEST(ResultsFile, AVersion1FileKeepsItsSummaryLayout) {
  TempDir dir;
  const std::string path = dir.file("v1.h5");
  std::filesystem::copy_file(buckle::test::source_dir() + "/tests/data/results_v1/grid.h5", path);
  const std::vector<std::string> added = {"/summary/spearman_F_max_n", "/summary/spearman_F_max_ci",
                                          "/summary/spearman_F_max_eigen_n", "/summary/spearman_F_max_eigen_ci"};
  {
    ResultsFile f = ResultsFile::open_existing(path, true);
    const SummaryData before = f.read_summary();
    EXPECT_TRUE(before.at("F_max_N").spearman_n.empty());
    EXPECT_TRUE(before.at("F_max_N").spearman_ci.empty());
    EXPECT_EQ(before.at("F_max_N").spearman.size(), 1u);
    f.write_summary(summarize(CommittedRows(f), f.layout().quantile_levels));
    f.close();
  }
  H5::H5File h(path, H5F_ACC_RDONLY);
  for (const std::string& p : added) EXPECT_FALSE(h5::exists(h, p)) << p;
  EXPECT_TRUE(check_results_file(path).ok());
}

// A version 2 file must have them.
TEST(ResultsFile, AVersion2FileWithoutSpearmanIntervalsIsInvalid) {
  TempDir dir;
  const std::string path = dir.file("v2.h5");
  ResultsFile::create(path, test_layout(4), shard_root(4), test_nominal(), false).close();
  H5::H5File(path, H5F_ACC_RDWR).unlink("/summary/spearman_F_max_ci");
  const CheckReport r = check_results_file(path);
  EXPECT_EQ(r.problems, std::vector<std::string>{"/summary/spearman_F_max_ci: dataset is missing"});
}

// A single run of a passive study: no parameters, no trace slots, no gain schedule, no
// optimization; zero-sized datasets must work.
TEST(ResultsFile, ZeroSizedLayout) {
  TempDir dir;
  const std::string path = dir.file("single.h5");
  FileLayout layout;
  layout.n_samples_in_file = 1;
  layout.quantile_levels = {};
  RootInfo root = test_root(1);
  root.study_kind = "single";
  root.shard_index = root.shard_count = 1;
  root.study_text = "";
  NominalInfo nominal = test_nominal();
  nominal.gain_schedule = {};
  nominal.F_cr_reduced_N = kNotEvaluated;
  {
    ResultsFile f = ResultsFile::create(path, layout, root, nominal, false);
    SampleRow row;
    row.index = 0;
    row.status = "ok";
    row.F_max_N = 2858;
    row.F_cr_N = 3206.25;
    row.F_max_over_F_cr = 2858 / 3206.25;
    row.ramp_outcome = "deflection_limit_reached";
    f.write_row(0, row);
    SummaryData s;
    s.n_completed = s.n_ok = 1;
    f.write_summary(s);
    EXPECT_THROW(f.write_trace(0, trace_from(0, 0, 1)), ResultsFileError);
    EXPECT_THROW(f.write_optimization_entry(0, {}), ResultsFileError);
  }
  const ResultsFile f = ResultsFile::open_existing(path, false);
  EXPECT_EQ(f.completed(), std::vector<uint8_t>{1});
  EXPECT_EQ(f.read_row(0).F_max_N, 2858);
  EXPECT_TRUE(f.read_row(0).parameters.empty());
  EXPECT_EQ(f.root().study_text, "");
  EXPECT_EQ(f.root().study_hash, "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_TRUE(f.nominal().gain_schedule.K.empty());
  EXPECT_EQ(f.layout().optimization_capacity, 0);
  const CheckReport report = check_results_file(path);
  EXPECT_TRUE(report.ok()) << ::testing::PrintToString(report.problems);
}

// read_rows reads a block one dataset at a time: each row of it equals the row written there
// (committed or not), at any offset and for an empty block.
TEST(ResultsFile, ReadsBlocksOfRows) {
  TempDir dir;
  const std::string path = dir.file("block.h5");
  std::vector<SampleRow> written;
  {
    ResultsFile f = ResultsFile::create(path, test_layout(7), shard_root(7), test_nominal(), false);
    for (int64_t k = 0; k < 7; ++k) {
      if (k == 5) continue;  // row 5 is never written: fill values
      written.push_back(row_from(3 * k + 1, 10 + k));
      written.back().message = "row " + std::to_string(k) + ", with \"quotes\"";
      f.write_row(k, written.back());
    }
    f.close();
  }
  const ResultsFile f = ResultsFile::open_existing(path, false);
  const std::vector<SampleRow> all = f.read_rows(0, 7);
  ASSERT_EQ(all.size(), 7u);
  for (int64_t k = 0, w = 0; k < 7; ++k) {
    const SampleRow& got = all[static_cast<std::size_t>(k)];
    if (k == 5) {
      EXPECT_EQ(got.status, "pending");
      EXPECT_EQ(got.index, -1);
      EXPECT_TRUE(std::isnan(got.F_max_N));
      continue;
    }
    expect_same_row(got, written[static_cast<std::size_t>(w++)]);
  }
  const std::vector<SampleRow> middle = f.read_rows(2, 3);
  ASSERT_EQ(middle.size(), 3u);
  for (std::size_t k = 0; k < 3; ++k) expect_same_row(middle[k], f.read_row(2 + static_cast<int64_t>(k)));
  EXPECT_TRUE(f.read_rows(7, 0).empty());
  expect_error([&] { (void)f.read_rows(5, 3); }, Reason::invalid_record, {"rows 5 + 3", "outside 0 .. 7"});
  expect_error([&] { (void)f.read_rows(-1, 1); }, Reason::invalid_record, {"outside"});
}

TEST(ResultsFile, RefusesToOverwriteWithoutForceAndLeavesTheFileUntouched) {
  TempDir dir;
  const std::string path = dir.file("r.h5");
  ResultsFile::create(path, test_layout(), test_root(), test_nominal(), false).close();
  const std::string before = read_bytes(path);
  RootInfo other = test_root();
  other.study_name = "other";
  expect_error([&] { ResultsFile::create(path, test_layout(), other, test_nominal(), false); }, Reason::exists,
               {path, "already exists", "use --force"});
  EXPECT_EQ(read_bytes(path), before);
  // Not only results files: any existing file is left alone.
  const std::string text = dir.file("notes.txt");
  std::ofstream(text) << "keep me\n";
  expect_error([&] { ResultsFile::create(text, test_layout(), other, test_nominal(), false); }, Reason::exists,
               {"use --force"});
  EXPECT_EQ(read_bytes(text), "keep me\n");
  EXPECT_EQ(dir.entries().size(), 2u);  // no temporary file left
}

TEST(ResultsFile, ForceReplacesTheFile) {
  TempDir dir;
  const std::string path = dir.file("r.h5");
  std::ofstream(path) << "old contents\n";
  RootInfo root = test_root();
  root.study_name = "replacement";
  ResultsFile::create(path, test_layout(), root, test_nominal(), true).close();
  EXPECT_EQ(ResultsFile::open_existing(path, false).root().study_name, "replacement");
  EXPECT_EQ(dir.entries().size(), 1u);
}

TEST(ResultsFile, RefusesAnUnwritablePathWithAClearMessage) {
  TempDir dir;
  expect_error([&] { ResultsFile::create(dir.file("missing/r.h5"), test_layout(), test_root(), test_nominal(), false); },
               Reason::cannot_create, {"missing/r.h5", "directory", "does not exist"});
  const std::string plain = dir.file("plain");
  std::ofstream(plain) << "x";
  expect_error([&] { ResultsFile::create(plain + "/r.h5", test_layout(), test_root(), test_nominal(), false); },
               Reason::cannot_create, {"plain/r.h5", "does not exist"});
  // A directory the process may not write to. root ignores permission bits, so use /proc there.
  std::string readonly = "/proc/buckle_io_test.h5";
  if (geteuid() != 0) {
    fs::create_directory(dir.file("ro"));
    fs::permissions(dir.file("ro"), fs::perms::owner_read | fs::perms::owner_exec);
    readonly = dir.file("ro/r.h5");
  }
  expect_error([&] { ResultsFile::create(readonly, test_layout(), test_root(), test_nominal(), false); },
               Reason::cannot_create, {readonly, "cannot create results file"});
  EXPECT_FALSE(fs::exists(readonly));
  expect_error([&] { ResultsFile::create(dir.path().string(), test_layout(), test_root(), test_nominal(), true); },
               Reason::cannot_create, {"it is a directory"});
}

TEST(ResultsFile, ABadLayoutCreatesNothing) {
  TempDir dir;
  const std::string path = dir.file("r.h5");
  FileLayout layout = test_layout();
  layout.parameter_units.pop_back();
  expect_error([&] { ResultsFile::create(path, layout, test_root(), test_nominal(), false); }, Reason::invalid_record,
               {path, "parameter_units has 2 entries for 3 parameter_names"});
  RootInfo root = test_root();
  root.study_kind = "sweep";
  expect_error([&] { ResultsFile::create(path, test_layout(), root, test_nominal(), false); }, Reason::invalid_record,
               {"study_kind = 'sweep'", "'latin_hypercube'"});
  root = test_root();
  root.shard_index = 4;
  expect_error([&] { ResultsFile::create(path, test_layout(), root, test_nominal(), false); }, Reason::invalid_record,
               {"shard 4/3"});
  layout = test_layout();
  layout.parameter_names[1] = std::string(kNameLength + 1, 'p');
  expect_error([&] { ResultsFile::create(path, layout, test_root(), test_nominal(), false); }, Reason::invalid_record,
               {"must have 1 to 128 bytes"});
  layout = test_layout(4);
  layout.sample_index = {1, 3};  // samples 1 4 7 10: 10 is outside 0 .. 9
  expect_error([&] { ResultsFile::create(path, layout, test_root(), test_nominal(), false); }, Reason::invalid_record,
               {"sample index 10 of the last row is outside 0 .. n_samples-1 = 9"});
  layout.sample_index = {1, 0};
  expect_error([&] { ResultsFile::create(path, layout, test_root(), test_nominal(), false); }, Reason::invalid_record,
               {"layout.sample_index.step = 0 must be >= 1"});
  layout = test_layout();
  layout.parameter_applies_to = {"truth", "both"};
  expect_error([&] { ResultsFile::create(path, layout, test_root(), test_nominal(), false); }, Reason::invalid_record,
               {"parameter_applies_to has 2 entries for 3 parameter_names"});
  layout.parameter_applies_to = {"truth", "both", "model"};
  expect_error([&] { ResultsFile::create(path, layout, test_root(), test_nominal(), false); }, Reason::invalid_record,
               {"parameter_applies_to 'model' is not one of 'truth' | 'design' | 'both' | ''"});
  root = test_root();
  root.study_overrides = {"model.nodes=9\nmodel.nodes=11"};
  expect_error([&] { ResultsFile::create(path, test_layout(), root, test_nominal(), false); }, Reason::invalid_record,
               {"holds a line break"});
  EXPECT_TRUE(dir.entries().empty());
}

// Layout version 2's additions: the overrides next to the study text (the hash covers them),
// what each parameter applies to; the file says its version.
TEST(ResultsFile, StoresOverridesAndAppliesTo) {
  TempDir dir;
  const std::string path = dir.file("r.h5");
  FileLayout layout = test_layout();
  layout.parameter_applies_to = {"truth", "", "both"};
  RootInfo root = test_root();
  root.study_overrides = {"model.nodes=9", "controller.kind=lqr"};
  ResultsFile::create(path, layout, root, test_nominal(), false).close();
  const ResultsFile f = ResultsFile::open_existing(path, false);
  EXPECT_EQ(f.root().schema_version, kCurrentResultsVersion);
  EXPECT_EQ(f.root().study_overrides, root.study_overrides);
  EXPECT_EQ(f.root().study_hash, study_hash(root.study_text, root.study_overrides));
  EXPECT_NE(f.root().study_hash, sha256_hex(root.study_text));
  EXPECT_EQ(f.layout().parameter_applies_to, layout.parameter_applies_to);
  // Not given: "" for every column.
  const std::string plain = dir.file("plain.h5");
  ResultsFile::create(plain, test_layout(), test_root(), test_nominal(), false).close();
  const ResultsFile g = ResultsFile::open_existing(plain, false);
  EXPECT_EQ(g.layout().parameter_applies_to, std::vector<std::string>(3, ""));
  EXPECT_TRUE(g.root().study_overrides.empty());
  EXPECT_EQ(g.root().study_hash, sha256_hex(test_root().study_text));
}

// Creation that fails half-way (here: the file size limit is hit while the pre-allocated
// datasets are written) leaves neither a file at the path nor the temporary file.
TEST(ResultsFile, CreationFailingHalfWayLeavesNoFile) {
  TempDir dir;
  const std::string path = dir.file("big.h5");
  const int code = in_child([&] {
    signal(SIGXFSZ, SIG_IGN);  // write() then fails with EFBIG instead of killing the process
    const rlimit limit{256 * 1024, 256 * 1024};
    setrlimit(RLIMIT_FSIZE, &limit);
    try {
      ResultsFile::create(path, test_layout(20000), test_root(20000), test_nominal(), false);
      return 1;  // should not fit into 256 KiB
    } catch (const ResultsFileError& e) {
      if (e.reason() != Reason::cannot_create) return 2;
      if (std::string(e.what()).find(path) == std::string::npos) return 3;
    }
    return 0;
  });
  EXPECT_EQ(code, 0);
  EXPECT_FALSE(fs::exists(path));
  EXPECT_TRUE(dir.entries().empty()) << ::testing::PrintToString(dir.entries());
}

TEST(ResultsFile, RowsCountOnlyOnceFlushed) {
  TempDir dir;
  const std::string path = dir.file("r.h5");
  ResultsFile::create(path, test_layout(6), shard_root(6), test_nominal(), false).close();
  const int code = in_child([&] {
    ResultsFile f = ResultsFile::open_existing(path, true);
    f.write_row(0, row_from(0, 0));
    f.write_row(1, row_from(1, 1));
    f.flush();
    if (f.completed() != std::vector<uint8_t>{1, 1, 0, 0, 0, 0}) return 1;
    f.write_row(2, row_from(2, 2));  // written, never flushed
    f.write_trace(0, trace_from(2, 2, 5));
    f.write_optimization_entry(0, {{1, 2}, 1, 2, "ok", 3});
    _exit(0);  // the "crash": no flush, no close
  });
  ASSERT_EQ(code, 0);
  const ResultsFile f = ResultsFile::open_existing(path, false);
  EXPECT_EQ(f.completed(), (std::vector<uint8_t>{1, 1, 0, 0, 0, 0}));
  EXPECT_EQ(row_inconsistency(f.read_row(0)), "");
  EXPECT_EQ(row_inconsistency(f.read_row(1)), "");
  EXPECT_EQ(f.read_trace(0).sample_index, -1);  // slot header is set by flush only
  EXPECT_EQ(f.optimization_length(), 0);
  EXPECT_TRUE(check_results_file(path).ok());
}

TEST(ResultsFile, ResumeRewritesTheRemainingRows) {
  TempDir dir;
  const std::string path = dir.file("r.h5");
  FileLayout layout = test_layout(6);
  layout.sample_index = {0, 2};  // samples 0 2 4 6 8 10
  ResultsFile::create(path, layout, test_root(12), test_nominal(), false).close();
  ASSERT_EQ(in_child([&]() -> int {
              ResultsFile f = ResultsFile::open_existing(path, true);
              for (int64_t k : {0, 3, 4}) f.write_row(k, row_from(f.sample_indices()[static_cast<std::size_t>(k)], k));
              f.flush();
              f.write_row(1, row_from(2, 1));
              _exit(0);
            }),
            0);
  {
    ResultsFile f = ResultsFile::open_existing(path, true);
    const std::vector<uint8_t> done = f.completed();
    EXPECT_EQ(done, (std::vector<uint8_t>{1, 0, 0, 1, 1, 0}));
    for (int64_t k = 0; k < 6; ++k)
      if (!done[static_cast<std::size_t>(k)]) f.write_row(k, row_from(f.sample_indices()[static_cast<std::size_t>(k)], 100 + k));
    // Resume must not mix up samples: a row of another sample is refused.
    expect_error([&] { f.write_row(2, row_from(5, 0)); }, Reason::invalid_record, {"row 2 belongs to sample 4, not 5"});
    f.close();
  }
  const ResultsFile f = ResultsFile::open_existing(path, false);
  EXPECT_EQ(f.completed(), std::vector<uint8_t>(6, 1));
  for (int64_t k = 0; k < 6; ++k) {
    const SampleRow r = f.read_row(k);
    EXPECT_EQ(row_inconsistency(r), "") << k;
    EXPECT_EQ(r.index, 2 * k);
    EXPECT_EQ(r.parameters[0] - 0.5, (k == 0 || k == 3 || k == 4) ? k : 100 + k);
  }
}

// Rewriting a committed row clears its flag (flushed) before the new data goes in, so a crash
// during the rewrite never leaves a torn row marked completed; the same for a trace slot.
TEST(ResultsFile, RewritingACommittedRowUncommitsItFirst) {
  TempDir dir;
  const std::string path = dir.file("r.h5");
  ResultsFile::create(path, test_layout(3), test_root(), test_nominal(), false).close();
  ASSERT_EQ(in_child([&]() -> int {
              ResultsFile f = ResultsFile::open_existing(path, true);
              f.write_row(1, row_from(1, 1));
              f.write_trace(1, trace_from(1, 1, 3));
              f.flush();
              f.write_row(1, row_from(1, 2));
              f.write_trace(1, trace_from(1, 2, 3));
              _exit(0);
            }),
            0);
  const ResultsFile f = ResultsFile::open_existing(path, false);
  EXPECT_EQ(f.completed(), (std::vector<uint8_t>{0, 0, 0}));
  EXPECT_EQ(f.read_trace(1).sample_index, -1);
  EXPECT_EQ(f.read_trace(1).t_s.size(), 0u);
}

TEST(ResultsFile, RefusesRecordsThatDoNotFit) {
  TempDir dir;
  ResultsFile f = ResultsFile::create(dir.file("r.h5"), test_layout(3), test_root(), test_nominal(), false);
  SampleRow r = row_from(0, 0);
  expect_error([&] { f.write_row(3, r); }, Reason::invalid_record, {"row 3 is outside 0 .. 2"});
  r.parameters.pop_back();
  expect_error([&] { f.write_row(0, r); }, Reason::invalid_record, {"has 2 parameters, the file 3"});
  r = row_from(0, 0);
  r.status = "done";
  expect_error([&] { f.write_row(0, r); }, Reason::invalid_record, {"/samples/status = 'done'"});
  r = row_from(0, 0);
  r.status = "pending";
  expect_error([&] { f.write_row(0, r); }, Reason::invalid_record, {"not 'pending'"});
  r = row_from(0, 0);
  r.eigen_outcome = "stable";
  expect_error([&] { f.write_row(0, r); }, Reason::invalid_record, {"/samples/eigen_outcome = 'stable'"});
  r = row_from(10, 0);
  expect_error([&] { f.write_row(0, r); }, Reason::invalid_record, {"sample index 10 is outside"});
  TraceData t = trace_from(0, 0, 3);
  t.strain.pop_back();
  expect_error([&] { f.write_trace(0, t); }, Reason::invalid_record, {"same length"});
  expect_error([&] { f.write_trace(3, trace_from(0, 0, 1)); }, Reason::invalid_record, {"trace slot 3"});
  expect_error([&] { f.write_trace(0, trace_from(0, 0, 1, "open_loop")); }, Reason::invalid_record, {"open_loop"});
  SummaryData s;
  expect_error([&] { f.write_summary(s); }, Reason::invalid_record, {"spearman"});
  f.write_optimization_entry(0, {{1, 2}, 1, 2, "ok", 3});
  f.flush();
  expect_error([&] { f.write_optimization_entry(0, {{1, 2}, 1, 2, "ok", 3}); }, Reason::invalid_record,
               {"already committed"});
  expect_error([&] { f.write_optimization_entry(1, {{1}, 1, 2, "ok", 3}); }, Reason::invalid_record, {"1 variables"});
  expect_error([&] { f.write_optimization_result("FORCED_STOP"); }, Reason::invalid_record,
               {"optimization result 'FORCED_STOP' is not one of", "interrupted"});
}

TEST(ResultsFile, OpenExistingRefusesWhatIsNotAResultsFile) {
  TempDir dir;
  expect_error([&] { ResultsFile::open_existing(dir.file("none.h5"), false); }, Reason::cannot_open,
               {"none.h5", "does not exist"});
  const std::string text = dir.file("t.h5");
  std::ofstream(text) << "not hdf5\n";
  expect_error([&] { ResultsFile::open_existing(text, false); }, Reason::cannot_open, {"is not an HDF5 file"});
  const std::string other = dir.file("other.h5");
  H5::H5File(other, H5F_ACC_TRUNC).close();
  expect_error([&] { ResultsFile::open_existing(other, true); }, Reason::not_results_file,
               {"not a buckle results file"});
  const std::string v3 = dir.file("v3.h5");
  ResultsFile::create(v3, test_layout(), test_root(), test_nominal(), false).close();
  {
    H5::H5File h(v3, H5F_ACC_RDWR);
    const int64_t version = 3;
    h.openGroup("/").openAttribute("schema_version").write(H5::PredType::NATIVE_INT64, &version);
  }
  expect_error([&] { ResultsFile::open_existing(v3, false); }, Reason::unsupported_version,
               {"schema_version 3", "reads versions 1 to 2"});
}

// HDF5's file lock keeps a second process from writing a file that is being written.
TEST(ResultsFile, ASecondWriterIsRefused) {
  if (const char* locking = std::getenv("HDF5_USE_FILE_LOCKING"); locking && std::string(locking) == "FALSE")
    GTEST_SKIP() << "HDF5_USE_FILE_LOCKING=FALSE: no file lock to test";
  TempDir dir;
  const std::string path = dir.file("r.h5");
  ResultsFile::create(path, test_layout(), test_root(), test_nominal(), false).close();
  int ready[2], release[2];
  ASSERT_EQ(pipe(ready), 0);
  ASSERT_EQ(pipe(release), 0);
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    ResultsFile f = ResultsFile::open_existing(path, true);
    char c = 1;
    if (write(ready[1], &c, 1) != 1) _exit(1);
    if (read(release[0], &c, 1) != 1) _exit(1);
    _exit(0);
  }
  char c = 0;
  ASSERT_EQ(read(ready[0], &c, 1), 1);
  expect_error([&] { ResultsFile::open_existing(path, true); }, Reason::cannot_open,
               {path, "for writing", "lock"});
  ASSERT_EQ(write(release[1], &c, 1), 1);
  int status = 0;
  waitpid(pid, &status, 0);
  for (int fd : {ready[0], ready[1], release[0], release[1]}) close(fd);
  EXPECT_NO_THROW(ResultsFile::open_existing(path, true));  // the lock died with its process
}

TEST(ResultsFile, TruncatesMessagesAtACharacterBoundary) {
  EXPECT_EQ(truncate_message("short", 256), "short");
  EXPECT_EQ(truncate_message(std::string(256, 'a'), 256), std::string(256, 'a'));
  EXPECT_EQ(truncate_message(std::string(257, 'a'), 256), std::string(253, 'a') + "...");
  // "é" is 2 bytes (C3 A9): cutting after byte 6 would split the third one.
  const std::string accents = "\xC3\xA9\xC3\xA9\xC3\xA9\xC3\xA9\xC3\xA9";  // 10 bytes
  EXPECT_EQ(truncate_message(accents, 8), "\xC3\xA9\xC3\xA9...");
  EXPECT_EQ(truncate_message(accents, 9), "\xC3\xA9\xC3\xA9\xC3\xA9...");
}

// /summary/copula: written at creation from layout.copula (names from the columns), the
// realised matrix and n by write_summary, read back by open_existing and read_summary; a file
// without a copula has no such group. check-results accepts the file.
CopulaLayout test_copula() {
  CopulaLayout c;
  c.columns = {2, 0};
  c.rank_correlation = {1, 0.8, 0.8, 1};
  c.normal_correlation = {1, 2 * std::sin(std::numbers::pi * 0.8 / 6), 2 * std::sin(std::numbers::pi * 0.8 / 6), 1};
  return c;
}

TEST(ResultsFile, RoundTripsTheCopula) {
  TempDir dir;
  const std::string path = dir.file("c.h5");
  FileLayout layout = test_layout(4);
  layout.copula = test_copula();
  {
    ResultsFile f = ResultsFile::create(path, layout, shard_root(4), test_nominal(), false);
    EXPECT_EQ(f.layout().copula, layout.copula);
    const SummaryData fresh = f.read_summary();  // before the first summary: fill values
    ASSERT_TRUE(fresh.copula.has_value());
    EXPECT_EQ(fresh.copula->n, 0);
    for (double v : fresh.copula->realised_rank_correlation) EXPECT_TRUE(std::isnan(v));
    f.write_row(0, row_from(0, 0));
    f.write_row(1, row_from(1, 1));
    f.flush();
    DesignLayout design;
    design.copula = layout.copula;
    SummaryData s = summarize(CommittedRows(f), layout.quantile_levels, design);
    ASSERT_TRUE(s.copula.has_value());
    EXPECT_EQ(s.copula->realised_rank_correlation, (std::vector<double>{1, 1, 1, 1}));  // x 1e-3 and x + 0.5 grow together
    s.copula->realised_rank_correlation = {1, 0.25, 0.25, 1};
    f.write_summary(s);
    f.close();
  }
  const ResultsFile f = ResultsFile::open_existing(path, false);
  EXPECT_EQ(f.layout().copula, layout.copula);
  const SummaryData s = f.read_summary();
  ASSERT_TRUE(s.copula.has_value());
  EXPECT_EQ(s.copula->layout, layout.copula);
  EXPECT_EQ(s.copula->realised_rank_correlation, (std::vector<double>{1, 0.25, 0.25, 1}));
  EXPECT_EQ(s.copula->n, 2);
  H5::H5File h(path, H5F_ACC_RDONLY);
  std::vector<char> names(2 * 128);
  const H5::DataSet d = h.openDataSet("/summary/copula/parameter_names");
  d.read(names.data(), d.getDataType());
  EXPECT_EQ(h5::unpack(names, 128), (std::vector<std::string>{"simulation.ramp_rate_N_per_s", "model.support_A.k_r_y"}));
  EXPECT_TRUE(check_results_file(path).ok()) << ::testing::PrintToString(check_results_file(path).problems);
}

TEST(ResultsFile, ACopulaMustFitTheFile) {
  TempDir dir;
  const std::string plain = dir.file("plain.h5");
  {
    ResultsFile f = ResultsFile::create(plain, test_layout(4), shard_root(4), test_nominal(), false);
    EXPECT_FALSE(f.layout().copula.present());
    EXPECT_FALSE(f.read_summary().copula.has_value());
    SummaryData s = f.read_summary();
    s.copula = CopulaSummary{test_copula(), {1, 0, 0, 1}, 0};
    expect_error([&] { f.write_summary(s); }, Reason::invalid_record, {"has a copula, the file no /summary/copula"});
  }
  {
    H5::H5File h(plain, H5F_ACC_RDONLY);
    EXPECT_FALSE(h5::exists(h, "/summary/copula"));
  }
  FileLayout layout = test_layout(4);
  layout.copula = test_copula();
  ResultsFile f = ResultsFile::create(dir.file("c.h5"), layout, shard_root(4), test_nominal(), false);
  SummaryData s = f.read_summary();
  s.copula->layout.rank_correlation[1] = s.copula->layout.rank_correlation[2] = 0.7;
  expect_error([&] { f.write_summary(s); }, Reason::invalid_record, {"the copula differs from the file's"});
  s.copula->layout = layout.copula;
  s.copula->realised_rank_correlation.pop_back();
  expect_error([&] { f.write_summary(s); }, Reason::invalid_record, {"needs k x k entries"});
  for (const std::vector<std::size_t>& columns : {std::vector<std::size_t>{0}, {0, 0}, {1, 3}}) {
    layout.copula.columns = columns;
    expect_error([&] { ResultsFile::create(dir.file("bad.h5"), layout, shard_root(4), test_nominal(), false); },
                 Reason::invalid_record, {"layout.copula.columns must be at least 2 distinct positions in 0 .. 3 - 1"});
  }
  layout.copula = test_copula();
  layout.copula.normal_correlation.pop_back();
  expect_error([&] { ResultsFile::create(dir.file("bad.h5"), layout, shard_root(4), test_nominal(), false); },
               Reason::invalid_record, {"need 4 entries (2 x 2)"});
}

}  // namespace
}  // namespace buckle::io::test
