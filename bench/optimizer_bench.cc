// Benchmarks of engine/optimize/optimizer: the cost of one objective evaluation of
// `buckle optimize` for the paper default design (model N = 35, controller defaults), with the
// design space of studies/optimize_q.toml (q1, q2, integral q1 tied over both planes, f_c;
// load range 0 -> 5000 N, eigen objective: frozen-load stability boundary, scan 500 N +
// narrowing to 0.5 N (stability.h), interpolated crossing).
//   BM_NominalEigenObjective    evaluate_design() of the start design: builds the truth plant
//                               (exact-ZOH family), the gain schedule, then the boundary; one core
//   BM_RobustEigenObjective8    the same with robust = "quantile" over 8 inner samples of the
//                               stiffness tolerances of optimize_q_robust.toml (8 truth plants,
//                               one schedule), inner samples over 2 threads; wall time
//                               (bench/run_benchmarks.sh pins the process to one core: there
//                               the two threads share it, about the one-thread time)
//   BM_TruthPlantBuild          the truth plant alone (nominal), for reading the numbers above
// evaluate_design() starts from empty caches, so it times an evaluation with every plant
// built. Inside run_optimization the truth plants do not change between evaluations and are
// cached (the design changes only the schedule): an evaluation there costs about
// BM_NominalEigenObjective - BM_TruthPlantBuild (nominal), respectively the robust time less 8
// truth-plant builds spread over the threads.
// Run through bench/run_benchmarks.sh or with --benchmark_repetitions=5 (medians).

#include <benchmark/benchmark.h>

#include "bench/bench_main.h"

#include <string>
#include <vector>

#include "engine/evaluation/evaluate.h"
#include "engine/optimize/optimizer.h"
#include "engine/evaluation/sample_evaluation.h"
#include "engine/sampling/sampling.h"
#include "engine/study/study_definition.h"
#include "engine/study/study_parser.h"

namespace {

using namespace buckle;

// benchmark 1.7.1 (Debian) miscompiles DoNotOptimize(T&) for doubles with GCC 12 at -O3 (see
// simulate_bench.cc): only the const& overload is used.
void keep(const double& x) { benchmark::DoNotOptimize(x); }

const char* kDesignSpace = R"(
[load]
end_N = 5000.0

[[optimize.variable]]
path = "controller.q.q1_y"
tie = ["controller.q.q1_z"]
low = 1e10
high = 1e14

[[optimize.variable]]
path = "controller.q.q2_y"
tie = ["controller.q.q2_z"]
low = 1e8
high = 1e12

[[optimize.variable]]
path = "controller.q.integral_q1_y"
tie = ["controller.q.integral_q1_z"]
low = 1e13
high = 1e18

[[optimize.variable]]
path = "controller.highpass_cutoff_Hz"
low = 50.0
high = 500.0
)";

const char* kTolerances = R"(
[sweep]
method = "monte_carlo"
samples = 8
[[sweep.parameter]]
path = "model.support_A.k_r_y"
distribution = "uniform"
tolerance = "± 10 %"
[[sweep.parameter]]
path = "model.support_A.k_r_z"
distribution = "uniform"
tolerance = "± 10 %"
[[sweep.parameter]]
path = "model.support_B.k_r_y"
distribution = "uniform"
tolerance = "± 10 %"
[[sweep.parameter]]
path = "model.support_B.k_r_z"
distribution = "uniform"
tolerance = "± 10 %"
[[sweep.parameter]]
path = "model.beam_youngs_modulus_Pa"
distribution = "truncated_normal"
relative_std = 0.01
low = 73.0e9
high = 78.6e9
)";

study::StudyDefinition nominal_study() {
  std::string text = "[study]\nname = \"bench_nominal\"\n[optimize]\nalgorithm = \"LN_BOBYQA\"\nobjective = \"eigen\"\n";
  text += kDesignSpace;
  return study::parse_study_text(text, "bench_nominal.toml");
}

study::StudyDefinition robust_study() {
  std::string text =
      "[study]\nname = \"bench_robust\"\n[optimize]\nalgorithm = \"LN_BOBYQA\"\nobjective = \"eigen\"\n"
      "robust = \"quantile\"\nquantile = 0.05\ninner_samples = 8\nseed = 11\n";
  text += kDesignSpace;
  text += kTolerances;
  return study::parse_study_text(text, "bench_robust.toml");
}

std::vector<double> start(const study::StudyDefinition& s) {
  std::vector<double> v;
  for (const auto& x : s.optimize.variables) v.push_back(x.start);
  return v;
}

// One evaluate_design of the study's start design per iteration, on `threads` threads.
void run_objective(benchmark::State& state, const study::StudyDefinition& s, int threads) {
  const std::vector<double> x = start(s);
  study::EvaluationRecord r;
  for (auto _ : state) {
    r = study::evaluate_design(s, x, threads);
    keep(r.objective);
  }
  if (!r.ok) state.SkipWithError(r.message.c_str());
  state.counters["objective_N"] = r.objective;
}

void BM_NominalEigenObjective(benchmark::State& state) { run_objective(state, nominal_study(), 1); }

void BM_RobustEigenObjective8(benchmark::State& state) { run_objective(state, robust_study(), 2); }

void BM_TruthPlantBuild(benchmark::State& state) {
  study::StudyDefinition s = nominal_study();
  const study::SamplePlan plan = study::build_plan(s.sweep, 0);
  const study::EvaluationInput in = study::sample_input(s, plan, 0);
  for (auto _ : state) {
    const simulate::TruthPlant truth = study::build_truth(in);
    benchmark::DoNotOptimize(&truth);
  }
}

BENCHMARK(BM_NominalEigenObjective)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RobustEigenObjective8)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_TruthPlantBuild)->Unit(benchmark::kMillisecond);

}  // namespace

BUCKLE_BENCHMARK_MAIN()
