// Gain-schedule design cost (engine/control/gain_schedule.h) on the paper model (Table 1,
// N = 35) with the default controller: the whole default schedule (8 design loads), and the
// "recompute every 5 N up to 3500 N" schedule of 701 designs (paper §4.2 switches every 5 N).
// Goal: 701 CAREs of size 12 under 100 ms on one core.
//   build/bin/schedule_bench --benchmark_repetitions=10 --benchmark_report_aggregates_only=true
// or bench/run_benchmarks.sh. The design model is built once, outside the timed loops (as the
// engine does per sample); every design point computes its modal basis, reduction, modal
// filter and CARE, as design_point() does.

#include <benchmark/benchmark.h>

#include "bench/bench_main.h"

#include <memory>
#include <stdexcept>

#include "engine/control/gain_schedule.h"
#include "engine/control/integral_lqr.h"
#include "engine/model/structural_model.h"

namespace {

using namespace buckle;

std::shared_ptr<const control::DesignPlant> paper_plant() {
  static const auto plant = std::make_shared<const control::DesignPlant>(
      model::build_structural_model(model::BeamColumnParameters{}));
  return plant;
}

constexpr int kRecomputeLoads = 701;  // 0, 5, ..., 3500 N

// The default schedule: 8 design points (0 .. 3500 N in 500 N steps).
void BM_DefaultSchedule8(benchmark::State& state) {
  const auto plant = paper_plant();
  const control::ControllerParameters p;
  for (auto _ : state) {
    control::GainSchedule s(plant, p);
    benchmark::DoNotOptimize(s.points().back().strain_gain.data());
  }
  state.counters["designs"] = static_cast<double>(p.schedule.design_loads_N.size());
}
BENCHMARK(BM_DefaultSchedule8)->Unit(benchmark::kMillisecond);

// One design point (modal basis + reduction + modal filter + 12 x 12 CARE).
void BM_DesignPoint(benchmark::State& state) {
  const auto plant = paper_plant();
  const control::ControllerParameters p;
  for (auto _ : state) {
    control::SchedulePoint pt = control::design_point(*plant, p, 2000.0);
    benchmark::DoNotOptimize(pt.strain_gain.data());
  }
}
BENCHMARK(BM_DesignPoint)->Unit(benchmark::kMicrosecond);

// Recompute every 5 N: design_point() at 0, 5, ..., 3500 N (701 designs, 701 CAREs).
void BM_Recompute701DesignPoints(benchmark::State& state) {
  const auto plant = paper_plant();
  const control::ControllerParameters p;
  for (auto _ : state) {
    for (int k = 0; k < kRecomputeLoads; ++k) {
      control::SchedulePoint pt = control::design_point(*plant, p, 5.0 * k);
      benchmark::DoNotOptimize(pt.strain_gain.data());
    }
  }
  state.counters["designs"] = kRecomputeLoads;
}
BENCHMARK(BM_Recompute701DesignPoints)->Unit(benchmark::kMillisecond);

// The same through the schedule as the simulation uses it: rule = recompute, controller() at
// 0, 5, ..., 3500 N on a fresh schedule (empty cache; its 8 design points included).
void BM_Recompute701Schedule(benchmark::State& state) {
  const auto plant = paper_plant();
  control::ControllerParameters p;
  p.schedule.rule = control::SwitchingRule::recompute;
  for (auto _ : state) {
    control::GainSchedule s(plant, p);
    for (int k = 0; k < kRecomputeLoads; ++k) benchmark::DoNotOptimize(s.controller(5.0 * k).planes[0].blocks.data());
  }
}
BENCHMARK(BM_Recompute701Schedule)->Unit(benchmark::kMillisecond);

// The 701 CAREs alone: design_lqr() (augment + CARE) on one reduced model (the unloaded basis
// does not depend on the load), i.e. without recomputing the modal basis per load.
void BM_Care701OnReducedModel(benchmark::State& state) {
  const auto plant = paper_plant();
  const control::ControllerParameters p;
  const control::ReducedModel r = control::reduce(*plant, control::compute_modal_basis(*plant, 0.0));
  for (auto _ : state) {
    for (int k = 0; k < kRecomputeLoads; ++k) {
      control::LqrDesign d = control::design_lqr(r, 5.0 * k, p);
      if (!d.ok()) throw std::runtime_error(d.care.message);
      benchmark::DoNotOptimize(d.K.data());
    }
  }
  state.counters["CAREs"] = kRecomputeLoads;
}
BENCHMARK(BM_Care701OnReducedModel)->Unit(benchmark::kMillisecond);

// The modal basis alone (two sparse shift-invert Lanczos solves, one per plane), which every
// design point recomputes.
void BM_ModalBasis(benchmark::State& state) {
  const auto plant = paper_plant();
  for (auto _ : state) {
    control::ModalBasis b = control::compute_modal_basis(*plant, 0.0);
    benchmark::DoNotOptimize(b.Phi.data());
  }
}
BENCHMARK(BM_ModalBasis)->Unit(benchmark::kMicrosecond);

}  // namespace

BUCKLE_BENCHMARK_MAIN()
