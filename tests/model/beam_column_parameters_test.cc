// Tests of engine/model/beam_column_parameters: defaults equal to the paper's Table 1, and
// validate() naming the offending field for every non-physical value.

#include "engine/model/beam_column_parameters.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <string>

#include "engine/model/invalid_parameter.h"

namespace buckle::model {
namespace {

TEST(BeamColumnParameters, DefaultsAreTable1) {
  // Table 1 of the paper, verbatim. Exact equality: the same decimal literal is correctly
  // rounded to the same double however it is written (400.0e-3 == 0.4).
  const BeamColumnParameters p;
  EXPECT_EQ(p.beam_length_m, 0.4);
  EXPECT_EQ(p.beam_radius_m, 0.004);
  EXPECT_EQ(p.beam_density_kg_per_m3, 2789.0);
  EXPECT_EQ(p.beam_youngs_modulus_Pa, 75.8e9);
  EXPECT_EQ(p.extension_length_m, 0.0075);
  EXPECT_EQ(p.extension_radius_m, 0.006);
  EXPECT_EQ(p.extension_density_kg_per_m3, 7810.0);
  EXPECT_EQ(p.extension_youngs_modulus_Pa, 210.0e9);
  for (const SupportParameters* s : {&p.support_A, &p.support_B}) {
    EXPECT_EQ(s->k_r_y, 192.4);
    EXPECT_EQ(s->k_r_z, 192.4);
    EXPECT_EQ(s->k_l_y, 30.0e6);
    EXPECT_EQ(s->k_l_z, 30.0e6);
    EXPECT_EQ(s->k_p_y, 22.0e6);
    EXPECT_EQ(s->k_p_z, 22.0e6);
  }
  EXPECT_EQ(p.gauge_1_position_m, 0.148);
  EXPECT_EQ(p.gauge_2_position_m, 0.252);
  EXPECT_EQ(p.damping.zeta_1, 0.015);
  EXPECT_EQ(p.damping.zeta_2, 0.0045);
  // Paper §3.1 / §4.2: N = 35 nodes, admissible deflection 0.5 mm, F_imp = 2 N at 234 deg.
  EXPECT_EQ(p.nodes, 35);
  EXPECT_EQ(p.admissible_deflection_m, 0.5e-3);
  const ImperfectionParameters imp;
  EXPECT_EQ(imp.force_N, 2.0);
  EXPECT_EQ(imp.angle_deg, 234.0);
  EXPECT_NO_THROW(p.validate());
  EXPECT_NO_THROW(imp.validate());
}

struct BadCase {
  const char* name;
  std::function<void(BeamColumnParameters&)> change;
  const char* field;
  const char* reason_fragment;
};

void PrintTo(const BadCase& c, std::ostream* os) { *os << c.name; }

class InvalidBeamColumnParameters : public ::testing::TestWithParam<BadCase> {};

TEST_P(InvalidBeamColumnParameters, AreRefusedNamingTheField) {
  const BadCase& c = GetParam();
  BeamColumnParameters p;
  c.change(p);
  try {
    p.validate();
    FAIL() << c.name << ": expected InvalidParameter";
  } catch (const InvalidParameter& e) {
    EXPECT_EQ(e.field(), c.field) << e.what();
    EXPECT_NE(e.reason().find(c.reason_fragment), std::string::npos) << e.what();
    // The message carries field and value.
    EXPECT_EQ(std::string(e.what()).rfind(std::string(c.field) + " = " + e.value(), 0), 0u) << e.what();
  }
}

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

INSTANTIATE_TEST_SUITE_P(
    Fields, InvalidBeamColumnParameters,
    ::testing::Values(
        BadCase{"nodes_below_minimum", [](auto& p) { p.nodes = 5; }, "model.nodes", "between 7 and 4001"},
        BadCase{"nodes_negative", [](auto& p) { p.nodes = -35; }, "model.nodes", "between"},
        BadCase{"nodes_above_maximum", [](auto& p) { p.nodes = 4003; }, "model.nodes", "between"},
        BadCase{"nodes_huge", [](auto& p) { p.nodes = 2000000000; }, "model.nodes", "between"},
        BadCase{"nodes_even", [](auto& p) { p.nodes = 36; }, "model.nodes", "must be odd"},
        BadCase{"nodes_six_is_below_minimum", [](auto& p) { p.nodes = 6; }, "model.nodes", "between 7 and 4001"},
        BadCase{"length_zero", [](auto& p) { p.beam_length_m = 0; }, "model.beam_length_m", "> 0"},
        BadCase{"length_negative", [](auto& p) { p.beam_length_m = -0.4; }, "model.beam_length_m", "> 0"},
        BadCase{"length_inf", [](auto& p) { p.beam_length_m = kInf; }, "model.beam_length_m", "finite"},
        BadCase{"radius_nan", [](auto& p) { p.beam_radius_m = kNaN; }, "model.beam_radius_m", "finite"},
        BadCase{"density_zero", [](auto& p) { p.beam_density_kg_per_m3 = 0; }, "model.beam_density_kg_per_m3", "> 0"},
        BadCase{"modulus_negative", [](auto& p) { p.beam_youngs_modulus_Pa = -1; }, "model.beam_youngs_modulus_Pa", "> 0"},
        BadCase{"ext_length_zero", [](auto& p) { p.extension_length_m = 0; }, "model.extension_length_m", "> 0"},
        BadCase{"ext_radius_neg", [](auto& p) { p.extension_radius_m = -6e-3; }, "model.extension_radius_m", "> 0"},
        BadCase{"ext_density_inf", [](auto& p) { p.extension_density_kg_per_m3 = -kInf; }, "model.extension_density_kg_per_m3", "finite"},
        BadCase{"ext_modulus_zero", [](auto& p) { p.extension_youngs_modulus_Pa = 0; }, "model.extension_youngs_modulus_Pa", "> 0"},
        BadCase{"k_l_negative", [](auto& p) { p.support_A.k_l_y = -1; }, "model.support_A.k_l_y", ">= 0"},
        BadCase{"k_r_negative", [](auto& p) { p.support_B.k_r_z = -192.4; }, "model.support_B.k_r_z", ">= 0"},
        BadCase{"k_p_nan", [](auto& p) { p.support_B.k_p_z = kNaN; }, "model.support_B.k_p_z", "finite"},
        BadCase{"gauge_outside", [](auto& p) { p.gauge_1_position_m = 0.5; }, "model.gauge_1_position_m", "on the beam"},
        BadCase{"gauge_at_support", [](auto& p) { p.gauge_2_position_m = 0.0; }, "model.gauge_2_position_m", "on the beam"},
        BadCase{"gauge_at_end", [](auto& p) { p.gauge_2_position_m = 0.4; }, "model.gauge_2_position_m", "on the beam"},
        BadCase{"gauge_negative", [](auto& p) { p.gauge_1_position_m = -0.1; }, "model.gauge_1_position_m", "on the beam"},
        BadCase{"gauge_nan", [](auto& p) { p.gauge_1_position_m = kNaN; }, "model.gauge_1_position_m", "finite"},
        BadCase{"gauges_equal", [](auto& p) { p.gauge_1_position_m = p.gauge_2_position_m = 0.2; }, "model.gauge_2_position_m", "differ"},
        BadCase{"gauge_beyond_short_beam", [](auto& p) { p.beam_length_m = 0.1; }, "model.gauge_1_position_m", "on the beam"},
        BadCase{"zeta_negative", [](auto& p) { p.damping.zeta_1 = -0.01; }, "model.damping.zeta_1", "[0, 1)"},
        BadCase{"zeta_one", [](auto& p) { p.damping.zeta_2 = 1.0; }, "model.damping.zeta_2", "[0, 1)"},
        BadCase{"zeta_nan", [](auto& p) { p.damping.zeta_higher = kNaN; }, "model.damping.zeta_higher", "finite"},
        BadCase{"admissible_zero", [](auto& p) { p.admissible_deflection_m = 0; }, "model.admissible_deflection_m", "> 0"},
        BadCase{"free_in_y",
                [](auto& p) { p.support_A.k_l_y = p.support_A.k_p_y = p.support_B.k_l_y = p.support_B.k_p_y = 0; },
                "model.support_A.k_l_y", "free"},
        BadCase{"free_rotation_in_z",
                [](auto& p) {
                  p.support_A.k_l_z = p.support_A.k_p_z = p.support_B.k_p_z = 0;
                  p.support_A.k_r_y = p.support_B.k_r_y = 0;
                },
                "model.support_A.k_r_y", "free"}),
    [](const auto& info) { return std::string(info.param.name); });

TEST(BeamColumnParameters, SwitchedOffSpringsAreAllowedWhileTheStructureIsHeld) {
  // k = 0 is allowed (the pinned and clamped test cases rely on it) as long as each plane keeps
  // two lateral springs, or one lateral and one rotational spring (K_e positive definite).
  BeamColumnParameters p;
  for (SupportParameters* s : {&p.support_A, &p.support_B}) s->k_p_y = s->k_p_z = s->k_r_y = s->k_r_z = 0;
  EXPECT_NO_THROW(p.validate());  // pins: two lateral springs per plane
  BeamColumnParameters q;
  q.support_A.k_l_y = q.support_A.k_p_y = q.support_B.k_p_y = 0;  // one lateral + rotational springs
  EXPECT_NO_THROW(q.validate());
  q.nodes = 7;  // smallest odd node count: 4 beam elements, central node at midspan
  EXPECT_NO_THROW(q.validate());
  q.nodes = BeamColumnParameters::kMaxNodes;
  EXPECT_NO_THROW(q.validate());
}

TEST(ImperfectionParameters, Validation) {
  ImperfectionParameters imp;
  imp.force_N = 0.0;
  EXPECT_NO_THROW(imp.validate());
  imp.angle_deg = -720.5;  // any finite angle
  EXPECT_NO_THROW(imp.validate());
  imp.force_N = -2.0;
  try {
    imp.validate();
    FAIL();
  } catch (const InvalidParameter& e) {
    EXPECT_EQ(e.field(), "imperfection.force_N");
  }
  imp.force_N = 2.0;
  imp.angle_deg = std::numeric_limits<double>::infinity();
  try {
    imp.validate();
    FAIL();
  } catch (const InvalidParameter& e) {
    EXPECT_EQ(e.field(), "imperfection.angle_deg");
  }
}

TEST(InvalidParameter, FormatsValuesInShortestRoundTripForm) {
  EXPECT_EQ(format_value(0.1), "0.1");
  EXPECT_EQ(format_value(-4e-3), "-0.004");
  EXPECT_EQ(format_value(30e6), "3e+07");  // std::to_chars picks the shorter scientific form
  EXPECT_EQ(std::stod(format_value(0.1 + 0.2)), 0.1 + 0.2);
  EXPECT_EQ(format_value(std::numeric_limits<double>::infinity()), "inf");
}

}  // namespace
}  // namespace buckle::model
