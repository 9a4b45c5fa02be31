// Tests of engine/optimize/optimizer (run_optimization, evaluate_design, study_text_with) in
// process: the report, the results file and the written best study agree with each other, a
// run is repeatable, the robust objective uses common random numbers, the confirmation is the
// ramp F_max of the best design, and bad [optimize] input is refused with file, key and value.
//
// The studies are small and cheap on purpose (7 nodes, load range 2000 -> 6000 N, two design
// variables, a few evaluations, a robust run with 4 inner and 3 fresh samples): the physics is
// not the point, the bookkeeping is (which NLopt finds the optimum is nlopt_driver_test.cc).
//
// Comparisons are bit for bit where the same computation runs twice (doubles through TOML
// round-trip: toml++ prints the shortest text that parses back to the same double).

#include "engine/optimize/optimizer.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <numeric>
#include <bit>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "engine/evaluation/evaluate.h"
#include "engine/io/check_results.h"
#include "engine/io/results_file.h"
#include "engine/simulate/stability.h"
#include "engine/runner/batch_runner.h"
#include "engine/study/parameter_paths.h"
#include "engine/evaluation/sample_evaluation.h"
#include "engine/sampling/sampling.h"
#include "engine/study/study_definition.h"
#include "engine/study/study_parser.h"
#include "tests/support/paths.h"
#include "tests/support/results_compare.h"
#include "tests/support/temp_dir.h"

namespace buckle::study {
namespace {

using test::TempDir;

uint64_t bits(double x) { return std::bit_cast<uint64_t>(x); }

// Two design variables (both on a log scale: a weight tied over both planes and a cutoff in
// Hz), BOBYQA for 9 evaluations (fewer than it needs to converge: the budget ends the search).
const char* kNominal = R"(
[study]
name = "optimizer_test"
seed = 3
[model]
nodes = 7
[load]
start_N = 2000.0
end_N = 6000.0
ramp_rate_N_per_s = 4000.0
[optimize]
algorithm = "LN_BOBYQA"
objective = "eigen"
max_evaluations = 9
x_tolerance = 1e-4
seed = 5
[[optimize.variable]]
path = "controller.q.q1_y"
tie = ["controller.q.q1_z"]
low = 1e10
high = 1e14
[[optimize.variable]]
path = "controller.highpass_cutoff_Hz"
low = 50.0
high = 500.0
)";

// The same design space, robust: the 25 % quantile over 4 inner samples of two support
// stiffness tolerances; 3 fresh samples confirm.
std::string robust_text(int optimize_seed) {
  std::string s = R"(
[study]
name = "optimizer_robust_test"
seed = 3
[model]
nodes = 7
[load]
start_N = 2000.0
end_N = 6000.0
ramp_rate_N_per_s = 4000.0
[optimize]
algorithm = "LN_COBYLA"
objective = "eigen"
robust = "quantile"
quantile = 0.25
inner_samples = 4
fresh_samples = 3
max_evaluations = 4
seed = )";
  s += std::to_string(optimize_seed);
  s += R"(
[[optimize.variable]]
path = "controller.q.q1_y"
tie = ["controller.q.q1_z"]
low = 1e10
high = 1e14
[[optimize.variable]]
path = "controller.highpass_cutoff_Hz"
low = 50.0
high = 500.0
[sweep]
method = "monte_carlo"
samples = 4
[[sweep.parameter]]
path = "model.support_A.k_r_y"
distribution = "uniform"
tolerance = "± 20 %"
[[sweep.parameter]]
path = "model.support_B.k_l_z"
distribution = "uniform"
tolerance = "± 20 %"
)";
  return s;
}

OptimizeOptions options(const std::string& output) {
  OptimizeOptions o;
  o.output = output;
  o.quiet = true;
  o.threads = 2;
  return o;
}

// The study's own values of its design variables (the starting point).
std::vector<double> start_values(const StudyDefinition& s) {
  std::vector<double> v;
  for (const auto& x : s.optimize.variables) v.push_back(x.start);
  return v;
}

// The nominal single-sample study of a design with the given evaluation mode (no passive run).
StudyDefinition single(StudyDefinition s, EvaluateMode mode) {
  s.sweep = SweepDefinition{};
  s.evaluate.mode = mode;
  s.evaluate.passive = false;
  return s;
}

class Optimizer : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir;
    study_ = new StudyDefinition(parse_study_text(kNominal, dir_->write("optimizer_test.toml", kNominal)));
    first_ = run_optimization(*study_, options(dir_->file("first.h5")));
    second_ = run_optimization(*study_, options(dir_->file("second.h5")));
    robust_study_ = new StudyDefinition(parse_study_text(robust_text(7), "optimizer_robust_test.toml"));
    robust_ = run_optimization(*robust_study_, options(dir_->file("robust.h5")));
  }
  static void TearDownTestSuite() {
    delete robust_study_;
    delete study_;
    delete dir_;
  }
  static TempDir* dir_;
  static StudyDefinition* study_;
  static StudyDefinition* robust_study_;
  static OptimizeReport first_, second_, robust_;
};
TempDir* Optimizer::dir_ = nullptr;
StudyDefinition* Optimizer::study_ = nullptr;
StudyDefinition* Optimizer::robust_study_ = nullptr;
OptimizeReport Optimizer::first_, Optimizer::second_, Optimizer::robust_;

TEST_F(Optimizer, HistoryHasOneRecordPerEvaluation) {
  EXPECT_EQ(first_.nlopt_result, "MAXEVAL_REACHED");
  EXPECT_FALSE(first_.interrupted);
  ASSERT_EQ(first_.history.size(), 9u);
  EXPECT_EQ(robust_.history.size(), 4u);
  // BOBYQA starts at the study's own design (10^log10(x): equal to rounding).
  const std::vector<double> start = start_values(*study_);
  for (size_t j = 0; j < start.size(); ++j)
    EXPECT_NEAR(first_.history[0].variables[j], start[j], std::abs(start[j]) * 1e-14);
  EXPECT_EQ(bits(first_.start_objective), bits(first_.history[0].objective));
  // Every evaluation of this design space is a valid design with a finite objective in range
  // (BOBYQA tries q1 near 1e14, unstable at the start load: the objective is F_start then).
  for (const EvaluationRecord& r : first_.history) {
    EXPECT_TRUE(r.ok) << r.message;
    EXPECT_GE(r.objective, study_->load.start_N);
    EXPECT_LE(r.objective, study_->load.end_N);
    EXPECT_EQ(bits(r.F_max_N), bits(r.objective));  // nominal: F_max is the objective
    EXPECT_GE(r.time_s, 0.0);
  }
}

TEST_F(Optimizer, BestIsTheArgmaxOfTheHistory) {
  for (const OptimizeReport* r : {&first_, &robust_}) {
    ASSERT_FALSE(r->history.empty());
    size_t argmax = 0;
    for (size_t k = 1; k < r->history.size(); ++k)
      if (r->history[k].ok && r->history[k].objective > r->history[argmax].objective) argmax = k;
    EXPECT_EQ(r->best, static_cast<int>(argmax));
    EXPECT_GE(r->history[static_cast<size_t>(r->best)].objective, r->start_objective);
  }
  // The search moved: some evaluation differs from the start (else argmax is trivially 0).
  bool moved = false;
  for (const EvaluationRecord& r : first_.history) moved = moved || r.objective != first_.start_objective;
  EXPECT_TRUE(moved);
}

TEST_F(Optimizer, ResultsFileHistoryAndBestEqualTheReport) {
  for (const OptimizeReport* r : {&first_, &robust_}) {
    const io::ResultsFile f = io::ResultsFile::open_existing(r->output, false);
    ASSERT_EQ(f.optimization_length(), static_cast<int64_t>(r->history.size())) << r->output;
    for (size_t k = 0; k < r->history.size(); ++k) {
      const io::OptimizationEntry e = f.read_optimization_entry(static_cast<int64_t>(k));
      const EvaluationRecord& h = r->history[k];
      ASSERT_EQ(e.variables.size(), h.variables.size());
      for (size_t j = 0; j < h.variables.size(); ++j) EXPECT_EQ(bits(e.variables[j]), bits(h.variables[j])) << k;
      EXPECT_EQ(bits(e.objective), bits(h.objective)) << k;
      EXPECT_EQ(bits(e.F_max_N), bits(h.F_max_N)) << k;
      EXPECT_EQ(e.status, h.ok ? "ok" : "error") << k;
      EXPECT_EQ(bits(e.time_s), bits(h.time_s)) << k;
    }
    const io::OptimizationBest b = f.read_optimization_best();
    const EvaluationRecord& best = r->history[static_cast<size_t>(r->best)];
    ASSERT_EQ(b.variables.size(), best.variables.size());
    for (size_t j = 0; j < b.variables.size(); ++j) EXPECT_EQ(bits(b.variables[j]), bits(best.variables[j]));
    EXPECT_EQ(bits(b.objective), bits(best.objective));
    EXPECT_EQ(bits(b.F_max_N), bits(best.F_max_N));
    EXPECT_EQ(bits(b.F_max_confirmed_N), bits(r->F_max_confirmed_N));
  }
}

TEST_F(Optimizer, WrittenBestStudyReEvaluatesToTheBestObjective) {
  ASSERT_EQ(first_.best_study, dir_->file("first_best.toml"));
  const StudyDefinition best_study = parse_study_file(first_.best_study);
  const EvaluationRecord& best = first_.history[static_cast<size_t>(first_.best)];
  // The file's own design is the best design (the values round-trip through the TOML text),
  // with the tie applied ...
  const std::vector<double> values = start_values(best_study);
  ASSERT_EQ(values.size(), best.variables.size());
  for (size_t j = 0; j < values.size(); ++j) EXPECT_EQ(bits(values[j]), bits(best.variables[j])) << j;
  StudyDefinition probe = best_study;
  EXPECT_EQ(bits(numeric_fields(probe).at("controller.q.q1_z").get()), bits(best.variables[0]));
  // ... and evaluates to the same objective, bit for bit: the same computation on the same
  // doubles (no randomness in a nominal objective; the thread count does not enter it).
  const EvaluationRecord again = evaluate_design(best_study, values, 1);
  EXPECT_TRUE(again.ok) << again.message;
  EXPECT_EQ(bits(again.objective), bits(best.objective)) << again.objective << " vs " << best.objective;
  // The rest of the study is kept: the same model, load and [optimize] table.
  EXPECT_EQ(best_study.model.nodes, 7);
  EXPECT_EQ(best_study.load.end_N, 6000.0);
  EXPECT_EQ(best_study.optimize.algorithm, "LN_BOBYQA");
  EXPECT_EQ(best_study.optimize.max_evaluations, 9);
}

TEST_F(Optimizer, TheSameSeedGivesIdenticalHistoriesAndFiles) {
  ASSERT_EQ(first_.history.size(), second_.history.size());
  for (size_t k = 0; k < first_.history.size(); ++k) {
    const EvaluationRecord &a = first_.history[k], &b = second_.history[k];
    for (size_t j = 0; j < a.variables.size(); ++j) EXPECT_EQ(bits(a.variables[j]), bits(b.variables[j])) << k;
    EXPECT_EQ(bits(a.objective), bits(b.objective)) << k;
    EXPECT_EQ(a.ok, b.ok) << k;
  }
  EXPECT_EQ(first_.best, second_.best);
  EXPECT_EQ(bits(first_.F_max_confirmed_N), bits(second_.F_max_confirmed_N));
  // Every stored byte but the wall-clock times.
  EXPECT_EQ(test::differences_text(first_.output, second_.output), "");
}

TEST_F(Optimizer, ConfirmationIsTheRampFMaxOfTheBestStudy) {
  ASSERT_TRUE(std::isfinite(first_.F_max_confirmed_N));
  ASSERT_TRUE(std::isfinite(first_.start_F_max_ramp_N));
  EXPECT_GT(first_.F_max_confirmed_N, study_->load.start_N);
  EXPECT_LE(first_.F_max_confirmed_N, study_->load.end_N);
  // A ramp run of the written best study (and of the start study) gives the same F_max.
  const StudyDefinition best_study = single(parse_study_file(first_.best_study), EvaluateMode::both);
  const SampleOutcome ramp = evaluate_sample(best_study, build_plan(best_study.sweep, 0), 0, false);
  ASSERT_TRUE(ramp.ok) << ramp.message;
  EXPECT_EQ(bits(ramp.F_max_N), bits(first_.F_max_confirmed_N)) << ramp.F_max_N << " vs " << first_.F_max_confirmed_N;
  const StudyDefinition start_study = single(*study_, EvaluateMode::ramp);
  const SampleOutcome start_ramp = evaluate_sample(start_study, build_plan(start_study.sweep, 0), 0, false);
  EXPECT_EQ(bits(start_ramp.F_max_N), bits(first_.start_F_max_ramp_N));
  // The objective is the interpolated stability crossing: inside the final bracket
  // above the last stable load F_max_eigen (stability.h), at most one tolerance above it.
  ASSERT_EQ(ramp.eigen_outcome, "found");
  const double objective = first_.history[static_cast<size_t>(first_.best)].objective;
  EXPECT_GE(objective, ramp.F_max_eigen_N);
  EXPECT_LE(objective, ramp.F_max_eigen_N + best_study.evaluate.eigen_tolerance_N);
  // The file's confirmation rows: 0 = start, 1 = best design, with the design variables first.
  const io::ResultsFile f = io::ResultsFile::open_existing(first_.output, false);
  const io::SampleRow start_row = f.read_row(0), best_row = f.read_row(1);
  EXPECT_EQ(bits(start_row.F_max_N), bits(first_.start_F_max_ramp_N));
  EXPECT_EQ(bits(best_row.F_max_N), bits(first_.F_max_confirmed_N));
  EXPECT_EQ(bits(best_row.F_max_eigen_N), bits(ramp.F_max_eigen_N));
  EXPECT_EQ(best_row.status, "ok");
  ASSERT_EQ(best_row.parameters.size(), 2u);
  EXPECT_EQ(bits(best_row.parameters[0]), bits(first_.history[static_cast<size_t>(first_.best)].variables[0]));
}

TEST_F(Optimizer, RobustObjectiveUsesCommonRandomNumbers) {
  const std::vector<double> start = start_values(*robust_study_);
  const EvaluationRecord a = evaluate_design(*robust_study_, start, 1);
  const EvaluationRecord b = evaluate_design(*robust_study_, start, 2);
  ASSERT_TRUE(a.ok) << a.message;
  // The same inner samples at every evaluation (and for any thread count): the same value.
  EXPECT_EQ(bits(a.objective), bits(b.objective));
  // ... and the same as inside the run, for the start and for the best design.
  for (const size_t k : {size_t{0}, static_cast<size_t>(robust_.best)}) {
    const EvaluationRecord& h = robust_.history[k];
    EXPECT_EQ(bits(evaluate_design(*robust_study_, h.variables, 2).objective), bits(h.objective)) << k;
  }
  // The inner samples come from optimize.seed: another seed draws other truth models.
  const StudyDefinition other = parse_study_text(robust_text(8), "optimizer_robust_test.toml");
  EXPECT_NE(bits(evaluate_design(other, start, 2).objective), bits(a.objective));
  // The perturbed truth models matter: the quantile is not the nominal objective.
  EXPECT_NE(bits(a.objective), bits(evaluate_design(*study_, start, 1).objective));
}

TEST_F(Optimizer, RobustRunConfirmsOnFreshSamples) {
  EXPECT_TRUE(std::isfinite(robust_.fresh_start));
  EXPECT_TRUE(std::isfinite(robust_.fresh_best));
  EXPECT_TRUE(std::isfinite(robust_.F_max_confirmed_N));
  // F_max_confirmed_N is the ramp on the NOMINAL truth model, not on a fresh sample.
  const StudyDefinition best_study = single(parse_study_file(robust_.best_study), EvaluateMode::ramp);
  const SampleOutcome ramp = evaluate_sample(best_study, build_plan(best_study.sweep, 0), 0, false);
  ASSERT_TRUE(ramp.ok) << ramp.message;
  EXPECT_EQ(bits(ramp.F_max_N), bits(robust_.F_max_confirmed_N)) << ramp.F_max_N << " vs " << robust_.F_max_confirmed_N;
  const StudyDefinition start_study = single(*robust_study_, EvaluateMode::ramp);
  const SampleOutcome start_ramp = evaluate_sample(start_study, build_plan(start_study.sweep, 0), 0, false);
  EXPECT_EQ(bits(start_ramp.F_max_N), bits(robust_.start_F_max_ramp_N));
  const io::ResultsFile f = io::ResultsFile::open_existing(robust_.output, false);
  ASSERT_EQ(f.layout().n_samples_in_file, 6);  // 3 fresh samples for the start, 3 for the best
  // Rows carry the design variables then the drawn tolerances: rows 0-2 the study's own design
  // (exactly: not the first evaluation, which is 10^log10 of it), rows 3-5 the best design,
  // both on the same fresh samples.
  const std::vector<double> start = start_values(*robust_study_);
  const std::vector<double>& best = robust_.history[static_cast<size_t>(robust_.best)].variables;
  for (int64_t i = 0; i < 6; ++i) {
    const io::SampleRow row = f.read_row(i);
    EXPECT_EQ(row.status, "ok") << row.message;
    ASSERT_EQ(row.parameters.size(), 4u);
    const std::vector<double>& design = i < 3 ? start : best;
    for (size_t j = 0; j < 2; ++j) EXPECT_EQ(bits(row.parameters[j]), bits(design[j])) << i;
    const io::SampleRow twin = f.read_row(i < 3 ? i + 3 : i - 3);
    for (size_t j = 2; j < 4; ++j) EXPECT_EQ(bits(row.parameters[j]), bits(twin.parameters[j])) << i;
  }
}

TEST_F(Optimizer, StopReasonInWordsInTheReportAndTheFile) {
  EXPECT_EQ(first_.nlopt_result, "MAXEVAL_REACHED");
  EXPECT_EQ(first_.stop_reason, "stopped after max_evaluations = 9");
  EXPECT_EQ(robust_.stop_reason, "stopped after max_evaluations = 4");
  EXPECT_TRUE(first_.confirmed);
  EXPECT_EQ(io::ResultsFile::open_existing(first_.output, false).read_optimization_result(), "MAXEVAL_REACHED");
}

// A search that converges: a loose x_tolerance ends BOBYQA before its budget.
TEST(OptimizerStop, ConvergedRunSaysSoAndItsResumeOnlyConfirms) {
  TempDir dir;
  std::string text = kNominal;
  text.replace(text.find("max_evaluations = 9"), 19, "max_evaluations = 60");
  text.replace(text.find("x_tolerance = 1e-4"), 18, "x_tolerance = 0.05");
  const StudyDefinition s = parse_study_text(text, dir.write("converging.toml", text));
  const OptimizeReport r = run_optimization(s, options(dir.file("converging.h5")));
  EXPECT_EQ(r.nlopt_result, "SUCCESS");  // BOBYQA's trust region shrank to x_tolerance's radius
  EXPECT_EQ(r.stop_reason, "converged: x_tolerance = 0.05 reached (NLopt SUCCESS)");
  EXPECT_LT(r.history.size(), 60u);
  EXPECT_EQ(io::ResultsFile::open_existing(r.output, false).read_optimization_result(), "SUCCESS");
  // --resume of an ended search evaluates nothing more: the same history, the same file.
  std::filesystem::copy_file(r.output, dir.file("before.h5"));
  OptimizeOptions o = options(r.output);
  o.resume = true;
  const OptimizeReport again = run_optimization(s, o);
  EXPECT_EQ(again.evaluations_from_file, static_cast<long long>(r.history.size()));
  EXPECT_EQ(again.history.size(), r.history.size());
  EXPECT_EQ(again.restarted_with, "");
  EXPECT_EQ(again.stop_reason, r.stop_reason);
  EXPECT_EQ(again.best, r.best);
  EXPECT_EQ(bits(again.F_max_confirmed_N), bits(r.F_max_confirmed_N));
  EXPECT_EQ(test::differences_text(dir.file("before.h5"), r.output), "");
}

TEST_F(Optimizer, ResumeOfAFinishedRunReadsEverythingBack) {
  TempDir dir;
  for (const OptimizeReport* r : {&first_, &robust_}) {
    const StudyDefinition& s = r == &first_ ? *study_ : *robust_study_;
    const std::string copy = dir.file(r == &first_ ? "first.h5" : "robust.h5");
    std::filesystem::copy_file(r->output, copy);
    OptimizeOptions o = options(copy);
    o.resume = true;
    const OptimizeReport again = run_optimization(s, o);
    ASSERT_EQ(again.history.size(), r->history.size());
    EXPECT_EQ(again.evaluations_from_file, static_cast<long long>(r->history.size()));
    for (size_t k = 0; k < r->history.size(); ++k) {
      EXPECT_EQ(bits(again.history[k].objective), bits(r->history[k].objective)) << k;
      EXPECT_EQ(bits(again.history[k].time_s), bits(r->history[k].time_s)) << k;
    }
    EXPECT_EQ(again.best, r->best);
    EXPECT_EQ(bits(again.F_max_confirmed_N), bits(r->F_max_confirmed_N));
    EXPECT_EQ(bits(again.start_F_max_ramp_N), bits(r->start_F_max_ramp_N));
    EXPECT_EQ(bits(again.fresh_best), bits(r->fresh_best));
    // The confirmation rows were read back, not computed again: even their wall times agree.
    EXPECT_EQ(test::stored_differences(r->output, copy, {"/@created_utc"}).size(), 0u) << copy;
  }
}

TEST_F(Optimizer, ResumeRefusesAnotherStudyARunFileAndNoFile) {
  TempDir dir;
  auto refused = [&](const StudyDefinition& s, const std::string& path) -> std::string {
    OptimizeOptions o = options(path);
    o.resume = true;
    try {
      run_optimization(s, o);
    } catch (const RunInputError& e) {
      return e.what();
    }
    return "accepted";
  };
  // Another study (a different value) in the file of this one.
  const std::string copy = dir.file("first.h5");
  std::filesystem::copy_file(first_.output, copy);
  std::string text = kNominal;
  text.replace(text.find("end_N = 6000.0"), 14, "end_N = 5000.0");
  const StudyDefinition other = parse_study_text(text, "other.toml");
  std::string m = refused(other, copy);
  EXPECT_NE(m.find(copy + ": was written by a different study (SHA-256 "), std::string::npos) << m;
  EXPECT_NE(m.find("other.toml "), std::string::npos) << m;
  EXPECT_NE(m.find("--resume needs the same study text"), std::string::npos) << m;
  EXPECT_EQ(test::stored_differences(first_.output, copy, {}).size(), 0u);  // untouched
  // The same study text run by `buckle run`: not an optimization's file.
  RunOptions ro;
  ro.output = dir.file("run.h5");
  ro.quiet = true;
  ro.threads = 2;
  run_study(*robust_study_, ro);
  m = refused(*robust_study_, ro.output);
  EXPECT_NE(m.find("run.h5: is not the results file of `buckle optimize` (study_kind monte_carlo)"), std::string::npos)
      << m;
  // No file.
  m = refused(*study_, dir.file("none.h5"));
  EXPECT_NE(m.find("none.h5: --resume needs the results file of an earlier `buckle optimize`"), std::string::npos) << m;
  EXPECT_FALSE(std::filesystem::exists(dir.file("none.h5")));
  // An optimization file of layout version 1 (tests/data/results_v1, written by buckle
  // 7749719): valid, but without /optimization/result, so not resumed (and left untouched).
  const std::string v1 = test::source_dir() + "/tests/data/results_v1/optimize.h5";
  ASSERT_TRUE(io::check_results_file(v1).ok());
  const std::string v1_copy = dir.file("v1.h5");
  std::filesystem::copy_file(v1, v1_copy);
  m = refused(parse_study_file(test::source_dir() + "/tests/data/results_v1/optimize.toml"), v1_copy);
  EXPECT_NE(m.find("v1.h5: has results layout version 1, which does not record how the search ended"), std::string::npos)
      << m;
  EXPECT_EQ(test::stored_differences(v1, v1_copy, {}).size(), 0u);
}

// A robust objective confirms on fresh samples drawn with another seed; a sobol_sequence sweep
// gives the same points for every seed, so it is refused (a monte_carlo sweep is accepted).
TEST(OptimizerInput, ARobustObjectiveRefusesASobolSequenceSweep) {
  auto with_sweep = [](const std::string& method) {
    std::string text = kNominal;
    text.replace(text.find("max_evaluations = 9"), 19, "max_evaluations = 9\nrobust = \"mean\"");
    return text + "\n[sweep]\nmethod = \"" + method + "\"\nsamples = 8\n[[sweep.parameter]]\n" +
           "path = \"model.support_A.k_r_y\"\ndistribution = \"uniform\"\ntolerance = \"± 5 %\"\n";
  };
  EXPECT_EQ(parse_study_text(with_sweep("monte_carlo"), "mc.toml").optimize.robust, RobustMeasure::mean);
  try {
    parse_study_text(with_sweep("sobol_sequence"), "sobol.toml");
    ADD_FAILURE() << "a robust objective over a sobol_sequence sweep was accepted";
  } catch (const StudyFileError& e) {
    EXPECT_EQ(e.key(), "optimize.robust");
    EXPECT_NE(e.reason().find("which a sobol_sequence sweep (the same points for every seed) cannot give"),
              std::string::npos)
        << e.what();
  }
}

// A sobol sweep is a Saltelli design (groups of rows that differ in one column), not a sample of
// the tolerances' distribution: a robust objective over it is refused.
TEST(OptimizerInput, ARobustObjectiveRefusesASobolSweep) {
  std::string text = kNominal;
  text.replace(text.find("max_evaluations = 9"), 19, "max_evaluations = 9\nrobust = \"mean\"");
  text += "\n[sweep]\nmethod = \"sobol\"\nsamples = 8\n[[sweep.parameter]]\n"
          "path = \"model.support_A.k_r_y\"\ndistribution = \"uniform\"\ntolerance = \"± 5 %\"\n";
  try {
    parse_study_text(text, "sobol.toml");
    ADD_FAILURE() << "a robust objective over a sobol sweep was accepted";
  } catch (const StudyFileError& e) {
    EXPECT_EQ(e.key(), "optimize.robust");
    EXPECT_NE(e.reason().find("a sobol sweep is a Saltelli design"), std::string::npos) << e.what();
  }
}

// A nested sweep has outer design keys besides its tolerances: a robust objective refuses it
// (the same sweep as a monte_carlo one is accepted above).
TEST(OptimizerInput, ARobustObjectiveRefusesANestedSweep) {
  std::string text = kNominal;
  text.replace(text.find("max_evaluations = 9"), 19, "max_evaluations = 9\nrobust = \"mean\"");
  text += "\n[sweep]\nmethod = \"nested\"\nsamples = 8\n[[sweep.outer]]\npath = \"load.end_N\"\n"
          "values = [4000.0, 4500.0]\n[[sweep.parameter]]\npath = \"model.support_A.k_r_y\"\n"
          "distribution = \"uniform\"\ntolerance = \"± 5 %\"\n";
  try {
    parse_study_text(text, "nested.toml");
    ADD_FAILURE() << "a robust objective over a nested sweep was accepted";
  } catch (const StudyFileError& e) {
    EXPECT_EQ(e.key(), "optimize.robust");
    EXPECT_NE(e.reason().find("a nested sweep has outer design keys ([[sweep.outer]])"), std::string::npos) << e.what();
  }
}

// A morris sweep is a screening design on a level grid, not samples of the tolerances: a robust
// objective refuses it.
TEST(OptimizerInput, ARobustObjectiveRefusesAMorrisSweep) {
  std::string text = kNominal;
  text.replace(text.find("max_evaluations = 9"), 19, "max_evaluations = 9\nrobust = \"mean\"");
  text += "\n[sweep]\nmethod = \"morris\"\nsamples = 4\n[[sweep.parameter]]\n"
          "path = \"model.support_A.k_r_y\"\ndistribution = \"uniform\"\ntolerance = \"± 5 %\"\n";
  try {
    parse_study_text(text, "morris.toml");
    ADD_FAILURE() << "a robust objective over a morris sweep was accepted";
  } catch (const StudyFileError& e) {
    EXPECT_EQ(e.key(), "optimize.robust");
    EXPECT_NE(e.reason().find("which a morris sweep (one-at-a-time steps on a level grid) does not give"),
              std::string::npos)
        << e.what();
  }
}

// Bad [optimize] input: StudyFileError naming the file, the key and the value.
struct BadCase {
  const char* name;
  std::string from, to;  // replaced in kNominal
  std::string key, value, reason;
};

TEST(OptimizerInput, BadOptimizeTablesAreRefusedWithFileKeyAndValue) {
  const std::vector<BadCase> cases = {
      {"unknown algorithm", "algorithm = \"LN_BOBYQA\"", "algorithm = \"LN_BOBYQ\"", "optimize.algorithm",
       "\"LN_BOBYQ\"", "did you mean"},
      {"gradient algorithm", "algorithm = \"LN_BOBYQA\"", "algorithm = \"LD_MMA\"", "optimize.algorithm",
       "\"LD_MMA\"", "valid: "},
      {"unknown local algorithm", "algorithm = \"LN_BOBYQA\"",
       "algorithm = \"GN_MLSL_LDS\"\nlocal_algorithm = \"LN_FOO\"", "optimize.local_algorithm", "\"LN_FOO\"",
       "is not a derivative-free NLopt algorithm"},
      {"bounds inverted", "low = 50.0\nhigh = 500.0", "low = 500.0\nhigh = 50.0", "optimize.variable[1].high",
       "50", "bounds inverted"},
      {"log scale, zero bound", "low = 50.0", "low = 0.0", "optimize.variable[1].low", "0", "> 0 on a log scale"},
      {"log scale, negative bound", "low = 1e10", "low = -1.0", "optimize.variable[0].low", "-1",
       "> 0 on a log scale"},
      {"unknown path", "path = \"controller.highpass_cutoff_Hz\"", "path = \"controller.highpas_cutoff_Hz\"",
       "optimize.variable[1].path", "\"controller.highpas_cutoff_Hz\"", "unknown study key"},
      {"unknown tie", "tie = [\"controller.q.q1_z\"]", "tie = [\"controller.q.q9_z\"]", "optimize.variable[0].tie",
       "\"controller.q.q9_z\"", "unknown study key"},
      {"non-numeric path", "path = \"controller.highpass_cutoff_Hz\"", "path = \"evaluate.mode\"",
       "optimize.variable[1].path", "\"evaluate.mode\"", "not a numeric key"},
      {"structure path", "path = \"controller.highpass_cutoff_Hz\"", "path = \"model.beam_radius_m\"",
       "optimize.variable[1].path", "\"model.beam_radius_m\"", "not of the design"},
      {"structure tie", "tie = [\"controller.q.q1_z\"]", "tie = [\"load.end_N\"]", "optimize.variable[0].tie",
       "\"load.end_N\"", "not of the design"},
      {"key optimised twice", "path = \"controller.highpass_cutoff_Hz\"", "path = \"controller.q.q1_z\"",
       "optimize.variable[1].path", "\"controller.q.q1_z\"", "already optimised"},
      {"infinite bound", "high = 500.0", "high = inf", "optimize.variable[1].high", "inf", "must be finite"},
      {"start outside the bounds", "low = 50.0\nhigh = 500.0", "low = 400.0\nhigh = 500.0",
       "optimize.variable[1].path", "\"controller.highpass_cutoff_Hz\"", "outside [low, high]"},
      {"zero budget", "max_evaluations = 9", "max_evaluations = 0", "optimize.max_evaluations", "0",
       "zero budget"},
      {"unknown scale", "low = 50.0", "scale = \"cubic\"\nlow = 50.0", "optimize.variable[1].scale", "\"cubic\"",
       "log or linear"},
  };
  for (const BadCase& c : cases) {
    std::string text = kNominal;
    const size_t at = text.find(c.from);
    ASSERT_NE(at, std::string::npos) << c.name;
    text.replace(at, c.from.size(), c.to);
    try {
      parse_study_text(text, "bad_optimize.toml");
      ADD_FAILURE() << c.name << ": accepted";
    } catch (const StudyFileError& e) {
      const std::string m = e.what();
      EXPECT_EQ(m.rfind("bad_optimize.toml:", 0), 0u) << c.name << ": " << m;
      EXPECT_GT(e.position().line, 0) << c.name << ": " << m;
      EXPECT_EQ(e.key(), c.key) << c.name << ": " << m;
      EXPECT_NE(e.value().find(c.value), std::string::npos) << c.name << ": " << m;
      EXPECT_NE(e.reason().find(c.reason), std::string::npos) << c.name << ": " << m;
    }
  }
}

TEST(OptimizerInput, AStudyWithoutOptimizeTableIsRefusedByTheRun) {
  const StudyDefinition s = parse_study_text("[study]\nname = \"plain\"\n[model]\nnodes = 7\n", "plain.toml");
  TempDir dir;
  try {
    run_optimization(s, options(dir.file("plain.h5")));
    FAIL() << "accepted";
  } catch (const RunInputError& e) {
    EXPECT_NE(std::string(e.what()).find("plain.toml: has no [optimize] table"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(dir.entries().empty());
}

// ---- the objectives against an independent computation ----------------------------------------
//
// Each documented objective (robust = "mean", "min", "quantile"; objective = "ramp", nominal and
// robust) is run by run_optimization for two evaluations, and the objective of each evaluation
// is compared with the statistic computed here, another way, from the same inner samples:
//  - the samples: `buckle run` (run_study) of the evaluated design as a Monte Carlo of the
//    study's [sweep] with seed = optimize.seed and inner_samples samples (the inner plan's
//    definition), mode ramp or eigen, no passive ramp;
//  - objective = "ramp": each sample's value is that run's F_max_N;
//  - objective = "eigen": the objective sees the interpolated crossing F_crossing_N, which the
//    results file does not store; it is computed here per sample from the evaluation functions
//    (sample_input, build_truth, build_schedule, stability_boundary with the study's [evaluate]
//    scan step and tolerance, no plant cache) and must lie in the run's final bracket
//    [F_max_eigen_N, F_max_eigen_N + eigen_tolerance_N];
//  - the statistic: the mean as a long double sum in sample order (the objective sums doubles in
//    sorted order: equal to 1e-12 relative, far above their rounding of ~n 1e-16); the minimum by
//    std::min_element (exact); the quantile by its definition, Hyndman & Fan type 7 (numpy's
//    default 'linear'): the order statistics x_(0) <= ... <= x_(n-1) found by std::nth_element,
//    h = (n - 1) q, Q = (1 - (h - floor h)) x_(floor h) + (h - floor h) x_(floor h + 1) (the
//    objective rounds x_lo + w (x_hi - x_lo): equal to 1e-12 relative).
// The study sets eigen_scan_step_N = 250 and eigen_tolerance_N = 0.05, not the defaults, so
// that an objective that does not follow the study's [evaluate] settings is found out.

struct ObjectiveCase {
  const char* name;
  const char* objective;  // eigen | ramp
  const char* robust;     // none | mean | min | quantile
};

std::string objective_case_text(const ObjectiveCase& c) {
  std::string s = R"(
[study]
name = "objective_test"
seed = 3
[model]
nodes = 7
[load]
start_N = 2000.0
end_N = 6000.0
ramp_rate_N_per_s = 4000.0
[evaluate]
eigen_scan_step_N = 250.0
eigen_tolerance_N = 0.05
[optimize]
algorithm = "LN_COBYLA"
objective = ")";
  s += c.objective;
  s += "\"\nrobust = \"";
  s += c.robust;
  s += R"("
quantile = 0.3
inner_samples = 5
fresh_samples = 2
max_evaluations = 2
seed = 9
[[optimize.variable]]
path = "controller.q.q1_y"
tie = ["controller.q.q1_z"]
low = 1e10
high = 1e14
[[optimize.variable]]
path = "controller.highpass_cutoff_Hz"
low = 50.0
high = 500.0
[sweep]
method = "monte_carlo"
samples = 5
[[sweep.parameter]]
path = "model.support_A.k_r_y"
distribution = "uniform"
tolerance = "± 20 %"
[[sweep.parameter]]
path = "model.support_B.k_l_z"
distribution = "uniform"
tolerance = "± 20 %"
)";
  return s;
}

// `buckle run` of `design` over the inner samples (or the nominal study for robust = "none").
std::vector<io::SampleRow> run_inner_samples(const StudyDefinition& s, const std::vector<double>& design,
                                             const std::string& output) {
  StudyDefinition r = with_design(s, design);
  const bool robust = s.optimize.robust != RobustMeasure::none;
  if (!robust) r.sweep = SweepDefinition{};
  r.study.seed = s.optimize.seed;
  r.evaluate.mode = s.optimize.objective == OptimizeObjective::eigen ? EvaluateMode::eigen : EvaluateMode::ramp;
  r.evaluate.passive = false;
  r.evaluate.traces = 0;
  RunOptions o;
  o.output = output;
  o.threads = 2;
  o.quiet = true;
  if (robust) o.samples = s.optimize.inner_samples;
  run_study(r, o);
  const io::ResultsFile f = io::ResultsFile::open_existing(output, false);
  std::vector<io::SampleRow> rows;
  for (int64_t i = 0; i < f.layout().n_samples_in_file; ++i) rows.push_back(f.read_row(i));
  return rows;
}

// F_crossing_N of inner sample i of `design`, from the evaluation functions.
double crossing_of(const StudyDefinition& s, const std::vector<double>& design, const SamplePlan& plan, long long i) {
  const EvaluationInput in = sample_input(with_design(s, design), plan, i);
  const simulate::TruthPlant truth = build_truth(in, TruthUse::frozen_load);
  const std::shared_ptr<control::GainSchedule> schedule = build_schedule(in);
  simulate::BoundaryOptions bo;
  bo.F_start_N = in.load.start_N;
  bo.F_end_N = in.load.end_N;
  bo.scan_step_N = s.evaluate.eigen_scan_step_N;
  bo.tolerance_N = s.evaluate.eigen_tolerance_N;
  return simulate::stability_boundary(truth, schedule.get(), in.controller, bo).F_crossing_N;
}

double type7_quantile(std::vector<double> x, double q) {
  const double h = static_cast<double>(x.size() - 1) * q;
  const std::size_t lo = static_cast<std::size_t>(std::floor(h));
  std::nth_element(x.begin(), x.begin() + static_cast<std::ptrdiff_t>(lo), x.end());
  const double x_lo = x[lo];
  if (lo + 1 >= x.size()) return x_lo;
  const double x_hi = *std::min_element(x.begin() + static_cast<std::ptrdiff_t>(lo) + 1, x.end());
  const double w = h - static_cast<double>(lo);
  return (1 - w) * x_lo + w * x_hi;
}

class Objectives : public ::testing::TestWithParam<ObjectiveCase> {};

TEST_P(Objectives, EqualTheStatisticOfTheSameInnerSamplesComputedIndependently) {
  const ObjectiveCase& c = GetParam();
  TempDir dir;
  const StudyDefinition s = parse_study_text(objective_case_text(c), dir.write("objective.toml", objective_case_text(c)));
  const OptimizeReport report = run_optimization(s, options(dir.file("objective.h5")));
  ASSERT_EQ(report.history.size(), 2u);
  EXPECT_TRUE(report.confirmed);
  const bool robust = s.optimize.robust != RobustMeasure::none;
  const SamplePlan plan = build_plan(s.sweep, static_cast<uint64_t>(s.optimize.seed), s.optimize.inner_samples);
  for (size_t k = 0; k < report.history.size(); ++k) {
    const EvaluationRecord& h = report.history[k];
    ASSERT_TRUE(h.ok) << h.message;
    const std::vector<io::SampleRow> rows = run_inner_samples(s, h.variables, dir.file("run" + std::to_string(k) + ".h5"));
    ASSERT_EQ(rows.size(), robust ? 5u : 1u);
    std::vector<double> values;
    for (size_t i = 0; i < rows.size(); ++i) {
      ASSERT_EQ(rows[i].status, "ok") << rows[i].message;
      if (s.optimize.objective == OptimizeObjective::ramp) {
        values.push_back(rows[i].F_max_N);
      } else {
        const double x = robust ? crossing_of(s, h.variables, plan, static_cast<long long>(i))
                                : crossing_of(s, h.variables, build_plan(SweepDefinition{}, 0), 0);
        EXPECT_GE(x, rows[i].F_max_eigen_N) << "sample " << i;
        EXPECT_LE(x, rows[i].F_max_eigen_N + s.evaluate.eigen_tolerance_N) << "sample " << i;
        values.push_back(x);
      }
    }
    // The samples differ (the tolerances matter), so that mean, min and quantile differ too.
    if (robust) {
      EXPECT_GT(*std::max_element(values.begin(), values.end()) - *std::min_element(values.begin(), values.end()), 1.0);
    }
    double expected = 0;
    switch (s.optimize.robust) {
      case RobustMeasure::none: expected = values.at(0); break;
      case RobustMeasure::mean: {
        long double sum = 0;
        for (double v : values) sum += v;
        expected = static_cast<double>(sum / static_cast<long double>(values.size()));
        break;
      }
      case RobustMeasure::min: expected = *std::min_element(values.begin(), values.end()); break;
      case RobustMeasure::quantile: expected = type7_quantile(values, s.optimize.quantile); break;
    }
    if (s.optimize.robust == RobustMeasure::min || s.optimize.robust == RobustMeasure::none)
      EXPECT_EQ(bits(h.objective), bits(expected)) << k << ": " << h.objective << " vs " << expected;
    else
      EXPECT_NEAR(h.objective, expected, 1e-12 * std::abs(expected)) << k;
  }
}

INSTANTIATE_TEST_SUITE_P(Optimizer, Objectives,
                         ::testing::Values(ObjectiveCase{"eigen_mean", "eigen", "mean"},
                                           ObjectiveCase{"eigen_min", "eigen", "min"},
                                           ObjectiveCase{"eigen_quantile", "eigen", "quantile"},
                                           ObjectiveCase{"eigen_nominal", "eigen", "none"},
                                           ObjectiveCase{"ramp_nominal", "ramp", "none"},
                                           ObjectiveCase{"ramp_quantile", "ramp", "quantile"}),
                         [](const auto& info) { return std::string(info.param.name); });


// objective = "robust_margins": the objective is F_max_robust of [evaluate.margins], as `buckle
// run` computes it for the same design, and it needs the margins to be set.
TEST(OptimizerInput, RobustMarginsObjectiveIsFmaxRobust) {
  const std::string text =
      "[load]\nend_N = 4000.0\n[evaluate]\nmode = \"eigen\"\npassive = false\neigen_tolerance_N = 4.0\n[evaluate.margins]\n"
      "sensitivity_peak = 4.0\n[optimize]\nobjective = \"robust_margins\"\nmax_evaluations = 2\n"
      "[[optimize.variable]]\npath = \"controller.q.q1_y\"\ntie = [\"controller.q.q1_z\"]\nlow = 1e11\nhigh = 1e13\n";
  const StudyDefinition s = parse_study_text(text, "robust_margins.toml");
  ASSERT_EQ(s.optimize.objective, OptimizeObjective::robust_margins);
  const EvaluationRecord r = evaluate_design(s, {1e12}, 1);
  const SampleOutcome o = evaluate_values(s, {}, false);
  ASSERT_TRUE(o.ok) << o.message;
  EXPECT_EQ(r.objective, o.F_max_robust_N);
  EXPECT_LT(o.F_max_robust_N, o.F_max_eigen_N);  // the peak of 4 is exceeded below the boundary
  try {
    parse_study_text("[optimize]\nobjective = \"robust_margins\"\n[[optimize.variable]]\npath = \"controller.q.q1_y\"\n"
                     "low = 1e11\nhigh = 1e13\n",
                     "no_margins.toml");
    ADD_FAILURE() << "robust_margins without [evaluate.margins] was accepted";
  } catch (const StudyFileError& e) {
    EXPECT_EQ(e.key(), "optimize.objective");
  }
}

}  // namespace
}  // namespace buckle::study
