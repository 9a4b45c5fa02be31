// Benchmarks of one Monte Carlo sample of studies/stiffness_tolerance_mc.toml (goal of the
// study engine: the 1000 samples on 2 threads under 60 s): sample 0 of the study's plan, whose drawn
// support stiffnesses make the two planes differ (two exact-ZOH families, load 0 -> 5000 N).
//   BM_McSampleTruthBuild    truth plant of the sample (both planes, their families)
//   BM_McSampleRampLoop      its controlled ramp on the prebuilt truth plant and schedule
//   BM_McSample              evaluate_sample() as the batch runner calls it (a cache that holds
//                            the nominal schedule; samples 0..62 in turn, each its own truth)
// Run through bench/run_benchmarks.sh (repetitions, medians, machine notes).

#include <benchmark/benchmark.h>

#include "bench/bench_main.h"

#include <memory>

#include "engine/control/sampled_controller.h"
#include "engine/simulate/closed_loop.h"
#include "engine/evaluation/evaluate.h"
#include "engine/evaluation/sample_evaluation.h"
#include "engine/sampling/sampling.h"
#include "engine/study/study_definition.h"
#include "engine/study/study_parser.h"

namespace {

using namespace buckle;

void keep(const double& x) { benchmark::DoNotOptimize(x); }

struct McSample {
  study::StudyDefinition study = study::parse_study_file(BUCKLE_STUDIES_DIR "/stiffness_tolerance_mc.toml");
  study::SamplePlan plan = study::build_plan(study.sweep, static_cast<uint64_t>(study.study.seed), 1);
  study::EvaluationInput in = study::sample_input(study, plan, 0);
};

const McSample& mc() {
  static const McSample s;
  return s;
}

void BM_McSampleTruthBuild(benchmark::State& state) {
  int nodes = 0;
  for (auto _ : state) {
    const simulate::TruthPlant truth = study::build_truth(mc().in);
    nodes = truth.families[0]->nodes() + truth.families[1]->nodes();
    benchmark::DoNotOptimize(truth.families[0].get());
  }
  state.counters["family_nodes"] = nodes;
}

void BM_McSampleRampLoop(benchmark::State& state) {
  const simulate::TruthPlant truth = study::build_truth(mc().in);
  const auto schedule = study::build_schedule(mc().in);
  const simulate::RampSetup setup = study::ramp_setup(mc().in);
  simulate::RampResult r;
  for (auto _ : state) {
    control::SampledController controller(mc().in.controller, std::make_shared<control::GainSchedule>(*schedule));
    r = simulate::simulate_ramp(truth, &controller, setup);
    keep(r.F_max_N);
  }
  state.counters["F_max_N"] = r.F_max_N;
  state.counters["samples"] = static_cast<double>(r.steps);
}

void BM_McSample(benchmark::State& state) {
  // As the batch runner does: one cache (the nominal schedule is shared, every truth differs).
  static const study::SamplePlan plan =
      study::build_plan(mc().study.sweep, static_cast<uint64_t>(mc().study.study.seed), 64);
  study::PlantCache cache;
  study::SampleOutcome out = study::evaluate_sample(mc().study, plan, 63, false, &cache);
  long long i = 0;
  for (auto _ : state) {
    out = study::evaluate_sample(mc().study, plan, i++ % 63, false, &cache);
    keep(out.F_max_N);
  }
  state.counters["F_max_N"] = out.F_max_N;
}

}  // namespace

BENCHMARK(BM_McSampleTruthBuild)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_McSampleRampLoop)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_McSample)->Unit(benchmark::kMillisecond);
BUCKLE_BENCHMARK_MAIN()
