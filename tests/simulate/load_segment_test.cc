// Tests of engine/simulate/load_segment: the automatic load segment of the ramp (at most one
// period of the first mode, at most 5 N) and what it is for, a slow passive ramp that meets the
// static load at 0.5 mm without the segment being tuned.
//
// Oracles: the dense generalized eigenproblem of each plane (modal_analysis.h,
// plane_modes_dense) for f_1; the definition min(5 N, rate / f_1) and round-to-blocks; the static
// load at 0.5 mm, F_adm_static (buckling.h), which a slow ramp approaches (convergence_test.cc:
// the dynamic lag is rate d_1 / k_1, 0.002 N at 10 N/s).

#include "engine/simulate/load_segment.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "engine/model/buckling.h"
#include "engine/model/invalid_parameter.h"
#include "engine/model/modal_analysis.h"
#include "tests/simulate/simulate_test_support.h"

namespace buckle::simulate {
namespace {

using test_support::paper_model;
using test_support::passive_case;
using test_support::RampCase;
using test_support::run_ramp;

double dense_first_mode_Hz(const model::PlaneModel& plane) {
  return model::plane_modes_dense(plane).omega_rad_per_s(0) / (2 * std::numbers::pi);
}

TEST(LoadSegment, FirstModeFrequencyIsTheHigherOfThePlanesLowestFrequencies) {
  // Paper model: both planes 200.4 Hz (buckle model). With a stiffer rotational spring in the
  // x-z bending plane (k_r_y of both supports x 10) the y and z planes differ, and f_1 must be
  // the higher one (the first mode's shorter period), not the lower one.
  const double paper = first_mode_frequency_Hz(*paper_model());
  EXPECT_NEAR(paper, dense_first_mode_Hz(paper_model()->planes[0]), 1e-9 * paper);
  EXPECT_NEAR(paper, 200.4, 0.05);
  model::BeamColumnParameters p = test_support::paper_parameters();
  p.support_A.k_r_y *= 10;
  p.support_B.k_r_y *= 10;
  const model::StructuralModel stiff = model::build_structural_model(p);
  const double f_y = dense_first_mode_Hz(stiff.planes[0]), f_z = dense_first_mode_Hz(stiff.planes[1]);
  std::printf("f_1: paper %.3f Hz; k_r_y x 10: planes %.3f and %.3f Hz\n", paper, f_y, f_z);
  ASSERT_GT(std::abs(f_y - f_z), 1.0);
  const double higher = std::max(f_y, f_z);
  EXPECT_NEAR(first_mode_frequency_Hz(stiff), higher, 1e-9 * higher);
}

TEST(LoadSegment, AutomaticSegmentIsOnePeriodOfTheFirstModeAtMostFiveNewtons) {
  SimulationParameters automatic;  // default: load_segment_N = 0
  EXPECT_EQ(automatic.load_segment_N, 0.0);
  EXPECT_DOUBLE_EQ(segment_load_N(automatic, 10, 200), 0.05);
  EXPECT_DOUBLE_EQ(segment_load_N(automatic, 1000, 250), 4.0);
  EXPECT_DOUBLE_EQ(segment_load_N(automatic, 1000, 200), 5.0);
  EXPECT_DOUBLE_EQ(segment_load_N(automatic, 1000, 100), 5.0);   // the 5 N bound
  EXPECT_DOUBLE_EQ(segment_load_N(automatic, 1e5, 200), 5.0);
  SimulationParameters fixed;
  fixed.load_segment_N = 2.5;  // explicit: whatever the rate and the structure
  EXPECT_EQ(segment_load_N(fixed, 10, 200), 2.5);
  EXPECT_EQ(segment_load_N(fixed, 1e4, 200), 2.5);
  // Whole blocks, at least one: the paper case at 1000 N/s (1 N blocks) keeps 5 blocks, at
  // 10 N/s (0.01 N blocks) 5 ms = 5 blocks of 1 ms.
  const double f_1 = first_mode_frequency_Hz(*paper_model());
  EXPECT_EQ(blocks_per_segment(segment_load_N(automatic, 1000, f_1), 1000 * 1e-4 * 10), 5);
  EXPECT_EQ(blocks_per_segment(segment_load_N(automatic, 10, f_1), 10 * 1e-4 * 10), 5);
  EXPECT_EQ(blocks_per_segment(0.3, 1.0), 1);
  EXPECT_EQ(blocks_per_segment(2.6, 1.0), 3);
  EXPECT_EQ(blocks_per_segment(2.4, 1.0), 2);
}

TEST(LoadSegment, AutomaticSegmentMayBeZeroButNotNegative) {
  SimulationParameters s;
  EXPECT_NO_THROW(s.validate());
  s.load_segment_N = -1;
  try {
    s.validate();
    FAIL() << "a negative segment was accepted";
  } catch (const InvalidParameter& e) {
    EXPECT_NE(std::string(e.what()).find("simulation.load_segment_N"), std::string::npos) << e.what();
  }
}

// The passive paper case from static equilibrium at `start` at `rate` with the [simulation]
// settings `simulation`: F at 0.5 mm.
double passive_F(double start, double rate, const SimulationParameters& simulation) {
  RampCase c = passive_case();
  c.load = {start, 2950, rate};
  c.simulation = simulation;
  const RampResult r = run_ramp(c).result;
  EXPECT_EQ(r.status, RampStatus::deflection_limit_reached);
  return r.F_max_N;
}

TEST(LoadSegment, SlowPassiveRampMeetsTheStaticLoadWithDefaultSettings) {
  // A slow ramp (10 and 100 N/s) must meet 0.5 mm within 0.05 % of the static load (2859.80 N;
  // the dynamic lag is 0.002 and 0.02 N) with the default segment. Fixed 5 N segments, the
  // former default, are off by -4.75 N (-0.17 %) at 10 N/s and -4.3 N at 100 N/s: the beam follows
  // each 0.5 s (50 ms) load step and overshoots it. Started from static equilibrium at 2700 N
  // (the ramp is quasi-static there, so the state is the static one: 16 s of ramp, not 286 s;
  // measured from 0 N with the CLI: 2859.797 N at 10 N/s, the same as from 2700 N).
  const double F_static = model::admissible_static_load(paper_model()->fe, model::ImperfectionParameters{}).F_N;
  for (double rate : {10.0, 100.0}) {
    SCOPED_TRACE(rate);
    SimulationParameters fixed;
    fixed.load_segment_N = 5;
    const double automatic = passive_F(2700, rate, SimulationParameters{}), fixed_5 = passive_F(2700, rate, fixed);
    std::printf("%5.0f N/s: F at 0.5 mm default settings %.4f N (%+.4f %%), fixed 5 N segments %.4f N (%+.4f %%); static %.4f N\n",
                rate, automatic, 100 * (automatic / F_static - 1), fixed_5, 100 * (fixed_5 / F_static - 1), F_static);
    EXPECT_NEAR(automatic, F_static, 5e-4 * F_static);
    EXPECT_GT(std::abs(fixed_5 - F_static), 5e-4 * F_static);  // the former default does not
  }
}

}  // namespace
}  // namespace buckle::simulate
