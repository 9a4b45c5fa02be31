// Tests of engine/model/model_summary: the numbers `buckle model` reports are the ones the
// individual analyses compute (consistency, not new physics), and a refused Rayleigh fit
// surfaces as InvalidParameter.

#include "engine/model/model_summary.h"

#include <gtest/gtest.h>

#include <numbers>

#include "engine/model/buckling.h"
#include "engine/model/invalid_parameter.h"
#include "engine/model/modal_analysis.h"
#include "tests/model/model_test_cases.h"

namespace buckle::model {
namespace {

TEST(ModelSummary, ReportsTheAnalysesResults) {
  // Same computations as the direct calls, so equal to round-off of identical code paths
  // (exact), except where the summary merges planes (sorting only).
  const FeModel fe = assemble_fe_model(test::paper_parameters());
  const ImperfectionParameters imp;
  const ModelSummary s = summarize_model(fe, imp);
  EXPECT_EQ(s.nodes, 35);
  EXPECT_EQ(s.dofs, 140);
  const Eigen::VectorXd loads = buckling_loads_N(fe, 3);
  ASSERT_EQ(s.buckling_loads_N.size(), 3u);
  for (int j = 0; j < 3; ++j) EXPECT_EQ(s.buckling_loads_N[j], loads(j));
  EXPECT_EQ(s.F_cr_N, loads(0));
  const Eigen::VectorXd f = natural_frequencies_Hz(fe, 6);
  ASSERT_EQ(s.modes.size(), 6u);
  for (int j = 0; j < 6; ++j) {
    // Lanczos tolerance 1e-12 relative (the summary and natural_frequencies_Hz run separately
    // but deterministically on identical matrices).
    EXPECT_NEAR(s.modes[j].frequency_Hz, f(j), 1e-12 * f(j));
    EXPECT_EQ(s.modes[j].plane_mode, j / 2 + 1);
    if (j > 0) {
      EXPECT_GE(s.modes[j].frequency_Hz, s.modes[j - 1].frequency_Hz);
    }
  }
  // Modal damping (default): zeta_1, zeta_1, zeta_2, zeta_2, zeta_higher, zeta_higher.
  const DampingParameters& d = fe.parameters.damping;
  const double expected[6] = {d.zeta_1, d.zeta_1, d.zeta_2, d.zeta_2, d.zeta_higher, d.zeta_higher};
  for (int j = 0; j < 6; ++j) EXPECT_EQ(s.modes[j].damping_ratio, expected[j]) << j;
  EXPECT_EQ(s.damping_model, DampingModel::modal);
  // The Rayleigh check is reported even for the modal model (what the paper's fit would do).
  EXPECT_EQ(s.rayleigh.negative_modes, 67);
  const AdmissibleLoad a = admissible_static_load(fe, imp);
  EXPECT_EQ(s.F_adm_static_N, a.F_N);
  EXPECT_TRUE(s.F_adm_reached);
  EXPECT_EQ(s.admissible_deflection_m, 0.5e-3);
}

TEST(ModelSummary, RefusedRayleighFitThrowsAndAllowedOneReportsItsRatios) {
  BeamColumnParameters p = test::paper_parameters();
  p.damping.model = DampingModel::rayleigh;
  const ImperfectionParameters imp;
  try {
    summarize_model(assemble_fe_model(p), imp);
    FAIL() << "expected the Rayleigh refusal";
  } catch (const InvalidParameter& e) {
    EXPECT_EQ(e.field(), "model.damping.model");
  }
  p.damping.allow_negative = true;
  const ModelSummary s = summarize_model(assemble_fe_model(p), imp);
  EXPECT_EQ(s.damping_model, DampingModel::rayleigh);
  for (const ModeEntry& m : s.modes) {
    const double z = s.rayleigh.fit.ratio(2 * std::numbers::pi * m.frequency_Hz);
    EXPECT_NEAR(m.damping_ratio, z, 1e-12 * std::abs(z));
  }
  // The fitted first and second modes get 1.5 % and 0.45 % (1e-10: frequencies via Lanczos).
  EXPECT_NEAR(s.modes[0].damping_ratio, 0.015, 1e-10);
  EXPECT_NEAR(s.modes[2].damping_ratio, 0.0045, 1e-10);
}

}  // namespace
}  // namespace buckle::model
