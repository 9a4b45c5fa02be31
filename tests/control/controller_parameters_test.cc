// Tests of ControllerParameters::validate() (engine/control/controller_parameters.h): the
// defaults are valid, and every rule refuses with InvalidParameter naming the full key
// (controller.*) and the value. The same rules through the binary, with file:line:column:
// tests/cli/controller_cli_test.cc.

#include "engine/control/controller_parameters.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "engine/model/invalid_parameter.h"

namespace buckle::control {
namespace {

struct Rule {
  std::string name;
  std::function<void(ControllerParameters&)> change;
  std::string key;     // InvalidParameter::field()
  std::string reason;  // fragment of the reason
};

void PrintTo(const Rule& r, std::ostream* os) { *os << r.name; }

const double kNan = std::numeric_limits<double>::quiet_NaN();
const double kInf = std::numeric_limits<double>::infinity();

std::vector<Rule> rules() {
  std::vector<Rule> r = {
      {"sample_rate_zero", [](auto& p) { p.sample_rate_Hz = 0; }, "controller.sample_rate_Hz", "must be > 0"},
      {"sample_rate_nan", [](auto& p) { p.sample_rate_Hz = kNan; }, "controller.sample_rate_Hz",
       "must be finite"},
      {"highpass_zero", [](auto& p) { p.highpass_cutoff_Hz = 0; }, "controller.highpass_cutoff_Hz",
       "must be > 0"},
      {"highpass_at_nyquist", [](auto& p) { p.highpass_cutoff_Hz = 5000; }, "controller.highpass_cutoff_Hz",
       "Nyquist"},
      {"highpass_above_nyquist",
       [](auto& p) {
         p.sample_rate_Hz = 2000;
         p.highpass_cutoff_Hz = 1200;
       },
       "controller.highpass_cutoff_Hz", "Nyquist"},
      {"lowpass_negative", [](auto& p) { p.command_lowpass_Hz = -1; }, "controller.command_lowpass_Hz",
       "must be >= 0"},
      {"lowpass_at_nyquist", [](auto& p) { p.command_lowpass_Hz = 5000; }, "controller.command_lowpass_Hz",
       "Nyquist"},
      {"lowpass_inf", [](auto& p) { p.command_lowpass_Hz = kInf; }, "controller.command_lowpass_Hz",
       "must be finite"},
      {"r_zero", [](auto& p) { p.r.r_1 = 0; }, "controller.r.r_1", "must be > 0"},
      {"r_negative", [](auto& p) { p.r.r_3 = -1; }, "controller.r.r_3", "must be > 0"},
      {"r_nan", [](auto& p) { p.r.r_4 = kNan; }, "controller.r.r_4", "must be finite"},
      {"r_2_negative", [](auto& p) { p.r.r_2 = -0.5; }, "controller.r.r_2", "must be > 0"},
      {"q_inf", [](auto& p) { p.q.q1_y = kInf; }, "controller.q.q1_y", "must be finite"},
      {"schedule_empty", [](auto& p) { p.schedule.design_loads_N.clear(); },
       "controller.schedule.design_loads_N", "at least one"},
      {"schedule_repeated",
       [](auto& p) {
         p.schedule.design_loads_N = {0, 500, 500};
       },
       "controller.schedule.design_loads_N", "strictly increasing"},
      {"schedule_decreasing",
       [](auto& p) {
         p.schedule.design_loads_N = {0, 1000, 500};
       },
       "controller.schedule.design_loads_N", "strictly increasing"},
      {"schedule_negative",
       [](auto& p) {
         p.schedule.design_loads_N = {-100, 0};
       },
       "controller.schedule.design_loads_N", "must be >= 0"},
      {"schedule_nan",
       [](auto& p) {
         p.schedule.design_loads_N = {0, kNan};
       },
       "controller.schedule.design_loads_N", "must be finite"},
      {"switch_step_zero", [](auto& p) { p.schedule.switch_step_N = 0; }, "controller.schedule.switch_step_N",
       "must be > 0"},
      {"switch_step_negative", [](auto& p) { p.schedule.switch_step_N = -5; },
       "controller.schedule.switch_step_N", "must be > 0"},
      {"basis_load_negative", [](auto& p) { p.modal_basis.load_N = -1; }, "controller.modal_basis.load_N",
       "must be >= 0"},
      {"cap_zero", [](auto& p) { p.modal_basis.cap_fraction = 0; }, "controller.modal_basis.cap_fraction",
       "(0, 1)"},
      {"cap_one", [](auto& p) { p.modal_basis.cap_fraction = 1; }, "controller.modal_basis.cap_fraction",
       "(0, 1)"},
      {"cap_negative", [](auto& p) { p.modal_basis.cap_fraction = -0.5; },
       "controller.modal_basis.cap_fraction", "(0, 1)"},
      {"cap_above_one", [](auto& p) { p.modal_basis.cap_fraction = 1.5; },
       "controller.modal_basis.cap_fraction", "(0, 1)"},
      {"cap_nan", [](auto& p) { p.modal_basis.cap_fraction = kNan; }, "controller.modal_basis.cap_fraction",
       "must be finite"},
      {"stack_limit_negative", [](auto& p) { p.actuator.stack_force_limit_N = -1; },
       "controller.actuator.stack_force_limit_N", "must be >= 0"},
      {"bandwidth_negative", [](auto& p) { p.actuator.bandwidth_Hz = -10; },
       "controller.actuator.bandwidth_Hz", "must be >= 0"},
      {"stack_angle_nan", [](auto& p) { p.actuator.first_stack_angle_deg = kNan; },
       "controller.actuator.first_stack_angle_deg", "must be finite"},
  };
  // Every state weight, through the same names the study file uses.
  const std::vector<std::pair<std::string, double StateWeights::*>> q = {
      {"q1_y", &StateWeights::q1_y},
      {"q1_z", &StateWeights::q1_z},
      {"q2_y", &StateWeights::q2_y},
      {"q2_z", &StateWeights::q2_z},
      {"q1_dot_y", &StateWeights::q1_dot_y},
      {"q1_dot_z", &StateWeights::q1_dot_z},
      {"q2_dot_y", &StateWeights::q2_dot_y},
      {"q2_dot_z", &StateWeights::q2_dot_z},
      {"integral_q1_y", &StateWeights::integral_q1_y},
      {"integral_q1_z", &StateWeights::integral_q1_z},
      {"integral_q2_y", &StateWeights::integral_q2_y},
      {"integral_q2_z", &StateWeights::integral_q2_z}};
  for (const auto& [name, member] : q)
    r.push_back({"q_" + name + "_negative", [member](auto& p) { p.q.*member = -1e-3; },
                 "controller.q." + name, "must be >= 0"});
  return r;
}

class ControllerParametersRule : public ::testing::TestWithParam<Rule> {};

TEST_P(ControllerParametersRule, IsRefusedNamingTheKey) {
  const Rule& rule = GetParam();
  ControllerParameters p;
  rule.change(p);
  try {
    p.validate();
    ADD_FAILURE() << "accepted";
  } catch (const InvalidParameter& e) {
    EXPECT_EQ(e.field(), rule.key) << e.what();
    EXPECT_NE(std::string(e.what()).find(rule.key + " = "), std::string::npos) << e.what();
    EXPECT_NE(e.reason().find(rule.reason), std::string::npos) << e.what();
  }
}

INSTANTIATE_TEST_SUITE_P(Rules, ControllerParametersRule, ::testing::ValuesIn(rules()),
                         [](const auto& info) { return info.param.name; });

// The defaults are valid, and so are the boundary values the rules allow: zero state weights,
// a switched-off command filter, cutoffs just below Nyquist, one design load, no actuator
// limit, any stack angle.
TEST(ControllerParameters, DefaultsAndBoundaryValuesAreValid) {
  EXPECT_NO_THROW(ControllerParameters{}.validate());
  ControllerParameters p;
  p.q.q2_dot_z = 0;
  p.q.integral_q2_y = 0;
  p.command_lowpass_Hz = 0;
  p.highpass_cutoff_Hz = 4999.999;
  p.schedule.design_loads_N = {1234.5};
  p.modal_basis.cap_fraction = 0.999;
  p.actuator.stack_force_limit_N = 0;
  p.actuator.first_stack_angle_deg = -725.0;
  EXPECT_NO_THROW(p.validate());
  p.command_lowpass_Hz = 4999.999;
  EXPECT_NO_THROW(p.validate());
}

// The documented defaults (controller_parameters.h): the paper's structure, buckle's numbers.
TEST(ControllerParameters, DefaultsAreTheDocumentedOnes) {
  const ControllerParameters p;
  EXPECT_EQ(p.kind, ControllerKind::integral_lqr);
  EXPECT_EQ(p.schedule.design_loads_N, (std::vector<double>{0, 500, 1000, 1500, 2000, 2500, 3000, 3500}));
  EXPECT_EQ(p.schedule.switch_step_N, 5.0);
  EXPECT_EQ(p.schedule.rule, SwitchingRule::interpolate);
  EXPECT_EQ(p.modal_basis.mode, BasisMode::unloaded);
  EXPECT_EQ(p.r.r_1, 1.0);
  EXPECT_EQ(p.r.r_4, 1.0);
  EXPECT_GT(p.q.q1_y, p.q.q2_y) << "largest weights on the first modes (paper §3.2)";
  EXPECT_GT(p.q.integral_q1_y, p.q.integral_q2_y);
  EXPECT_EQ(p.actuator.stack_force_limit_N, 0.0);
}

}  // namespace
}  // namespace buckle::control
