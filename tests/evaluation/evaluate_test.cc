// Tests of engine/evaluation/evaluate: the truth plant an evaluation builds for its use.
//
// Oracles: the ramp's truth plant (9 nodes, lifted maps) against the frozen-load one (lift 1):
// the same stability boundary to far below its 0.5 N tolerance, since both families are within
// 1e-7 of the exact maps (plant_family.h); the cache's keys and objects.

#include "engine/evaluation/evaluate.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "engine/simulate/stability.h"
#include "engine/evaluation/sample_evaluation.h"

namespace buckle::study {
namespace {

EvaluationInput paper_input() {
  EvaluationInput in;  // paper model and controller defaults
  in.load.start_N = 0;
  in.load.end_N = 4000;
  in.load.ramp_rate_N_per_s = 1000;
  return in;
}

simulate::StabilityBoundary boundary(const EvaluationInput& in, const simulate::TruthPlant& truth) {
  control::GainSchedule schedule(*build_schedule(in));
  simulate::BoundaryOptions bo;
  bo.F_start_N = in.load.start_N;
  bo.F_end_N = in.load.end_N;
  return simulate::stability_boundary(truth, &schedule, in.controller, bo);
}

TEST(Evaluate, FrozenLoadTruthHasNoLiftAndFewerNodes) {
  // The ramp's plant is lifted over 10 samples (1 N blocks of a 5 N segment at 1000 N/s,
  // 10 kHz), and its lifted maps need 9 nodes; the frozen-load plant only the single step,
  // 5 nodes (plant_family.h: "the single step alone 5").
  const EvaluationInput in = paper_input();
  EXPECT_EQ(truth_lift(in, TruthUse::ramp), 10);
  EXPECT_EQ(truth_lift(in, TruthUse::frozen_load), 1);
  const simulate::TruthPlant ramp = build_truth(in, TruthUse::ramp);
  const simulate::TruthPlant frozen = build_truth(in, TruthUse::frozen_load);
  EXPECT_EQ(ramp.lift, 10);
  EXPECT_EQ(frozen.lift, 1);
  EXPECT_EQ(ramp.families[0]->nodes(), 9);
  EXPECT_EQ(frozen.families[0]->nodes(), 5);
  EXPECT_LE(frozen.families[0]->error_estimate(), in.simulation.family_tolerance);
}

TEST(Evaluate, FrozenLoadTruthGivesTheSameStabilityBoundary) {
  // Both families are within 1e-7 of the exact single-step maps; a relative perturbation of
  // 1e-7 moves a frozen-load boundary by millinewtons (closed_loop_test.cc, the family against
  // direct expm). Required: the crossing (F_crossing_N, interpolated in the final bracket)
  // within 0.01 N, the same unstable mode. F_max_eigen itself is the stable end of a bracket
  // narrowed to 0.5 N, whose trial loads follow from the spectra: the two searches may stop at
  // different ends within that tolerance (at 206e4f9, whose narrowing took other trial loads:
  // 3709.966 vs 3710.081 N around a crossing at 3710.165 N in both; at 7749719 both stop at
  // 3709.841 N), so it must agree within the tolerance and lie below the crossing.
  const EvaluationInput in = paper_input();
  const simulate::StabilityBoundary a = boundary(in, build_truth(in, TruthUse::ramp));
  const simulate::StabilityBoundary b = boundary(in, build_truth(in, TruthUse::frozen_load));
  std::printf("F_max_eigen: ramp plant %.6f N, frozen-load plant %.6f N; crossing %.6f / %.6f N\n",
              a.F_max_eigen_N, b.F_max_eigen_N, a.F_crossing_N, b.F_crossing_N);
  EXPECT_EQ(a.status, simulate::BoundaryStatus::found);
  EXPECT_EQ(b.status, a.status);
  EXPECT_NEAR(b.F_crossing_N, a.F_crossing_N, 0.01);
  const double tolerance = simulate::BoundaryOptions{}.tolerance_N;
  EXPECT_NEAR(b.F_max_eigen_N, a.F_max_eigen_N, tolerance);
  for (const simulate::StabilityBoundary* x : {&a, &b}) {
    EXPECT_LE(x->F_max_eigen_N, x->F_crossing_N);
    EXPECT_LE(x->F_crossing_N, x->F_max_eigen_N + tolerance);
  }
  EXPECT_EQ(b.mode.structural_mode, a.mode.structural_mode);
  EXPECT_NEAR(b.mode.frequency_Hz, a.mode.frequency_Hz, 1e-3 * a.mode.frequency_Hz);
}

TEST(Evaluate, TheCacheKeepsThePlantsOfBothUsesApart) {
  // An eigen-only plant must never be handed to a ramp (it has lift 1): different keys,
  // different objects, each with its own lift; the same use twice is the same object.
  const EvaluationInput in = paper_input();
  EXPECT_NE(truth_key(in, TruthUse::ramp), truth_key(in, TruthUse::frozen_load));
  PlantCache cache;
  const auto frozen = cache.truth(in, TruthUse::frozen_load);
  const auto ramp = cache.truth(in, TruthUse::ramp);
  EXPECT_NE(frozen.get(), ramp.get());
  EXPECT_EQ(frozen->lift, 1);
  EXPECT_EQ(ramp->lift, 10);
  EXPECT_EQ(cache.truth(in, TruthUse::frozen_load).get(), frozen.get());
  EXPECT_EQ(cache.truth(in).get(), ramp.get());  // the default use is the ramp
}

}  // namespace
}  // namespace buckle::study
