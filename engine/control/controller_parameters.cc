#include "engine/control/controller_parameters.h"

#include <cmath>
#include <string>

#include "engine/model/invalid_parameter.h"

namespace buckle::control {
namespace {

void finite(const std::string& key, double x) {
  if (!std::isfinite(x)) throw InvalidParameter(key, format_value(x), "must be finite");
}
void non_negative(const std::string& key, double x) {
  finite(key, x);
  if (x < 0) throw InvalidParameter(key, format_value(x), "must be >= 0");
}
void positive(const std::string& key, double x) {
  finite(key, x);
  if (x <= 0) throw InvalidParameter(key, format_value(x), "must be > 0");
}

// Collects every number of a weights table with its key, through the same field list.
struct WeightChecker {
  std::string prefix;
  bool strictly_positive;
  void number(std::string_view key, double& x, std::string_view, std::string_view) {
    const std::string k = prefix + std::string(key);
    strictly_positive ? positive(k, x) : non_negative(k, x);
  }
};

}  // namespace

void ControllerParameters::validate() const {
  positive("controller.sample_rate_Hz", sample_rate_Hz);
  const double nyquist = sample_rate_Hz / 2.0;
  positive("controller.highpass_cutoff_Hz", highpass_cutoff_Hz);
  if (highpass_cutoff_Hz >= nyquist)
    throw InvalidParameter("controller.highpass_cutoff_Hz", format_value(highpass_cutoff_Hz),
                           "must be below the Nyquist frequency sample_rate_Hz / 2 = " +
                               format_value(nyquist) + " Hz");
  non_negative("controller.command_lowpass_Hz", command_lowpass_Hz);
  if (command_lowpass_Hz >= nyquist)
    throw InvalidParameter("controller.command_lowpass_Hz", format_value(command_lowpass_Hz),
                           "must be below the Nyquist frequency sample_rate_Hz / 2 = " +
                               format_value(nyquist) + " Hz (0 switches the filter off)");
  WeightChecker qc{"controller.q.", false};
  StateWeights q_copy = q;  // visit() takes mutable references
  q_copy.visit(qc);
  WeightChecker rc{"controller.r.", true};
  InputWeights r_copy = r;
  r_copy.visit(rc);

  const auto& loads = schedule.design_loads_N;
  if (loads.empty())
    throw InvalidParameter("controller.schedule.design_loads_N", "[]", "needs at least one load");
  for (size_t i = 0; i < loads.size(); ++i) {
    non_negative("controller.schedule.design_loads_N", loads[i]);
    if (i > 0 && loads[i] <= loads[i - 1])
      throw InvalidParameter("controller.schedule.design_loads_N", format_value(loads[i]),
                             "must be strictly increasing (after " + format_value(loads[i - 1]) + ")");
  }
  positive("controller.schedule.switch_step_N", schedule.switch_step_N);
  non_negative("controller.modal_basis.load_N", modal_basis.load_N);
  finite("controller.modal_basis.cap_fraction", modal_basis.cap_fraction);
  if (modal_basis.cap_fraction <= 0 || modal_basis.cap_fraction >= 1)
    throw InvalidParameter("controller.modal_basis.cap_fraction", format_value(modal_basis.cap_fraction),
                           "must be in (0, 1): the basis load must stay below F_cr");
  non_negative("controller.actuator.stack_force_limit_N", actuator.stack_force_limit_N);
  non_negative("controller.actuator.bandwidth_Hz", actuator.bandwidth_Hz);
  finite("controller.actuator.first_stack_angle_deg", actuator.first_stack_angle_deg);
  non_negative("controller.actuator.stroke_limit_m", actuator.stroke_limit_m);
  non_negative("controller.computation_delay_samples", computation_delay_samples);
  if (computation_delay_samples > 64)
    throw InvalidParameter("controller.computation_delay_samples", format_value(computation_delay_samples),
                           "must be at most 64 samples");
  if (sensor.anti_aliasing_order < 0 || sensor.anti_aliasing_order > 8)
    throw InvalidParameter("controller.sensor.anti_aliasing_order", std::to_string(sensor.anti_aliasing_order),
                           "must be 0 (none) to 8");
  non_negative("controller.sensor.anti_aliasing_cutoff_Hz", sensor.anti_aliasing_cutoff_Hz);
  if (sensor.has_anti_aliasing() && !(sensor.anti_aliasing_cutoff_Hz > 0))
    throw InvalidParameter("controller.sensor.anti_aliasing_cutoff_Hz", format_value(sensor.anti_aliasing_cutoff_Hz),
                           "must be > 0 when anti_aliasing_order > 0");
  non_negative("controller.sensor.strain_noise_std", sensor.strain_noise_std);
  if (sensor.adc_bits < 0 || sensor.adc_bits > 32)
    throw InvalidParameter("controller.sensor.adc_bits", std::to_string(sensor.adc_bits), "must be 0 (ideal) to 32");
  positive("controller.sensor.adc_range_strain", sensor.adc_range_strain);
  if (lqg.modes < 2 || lqg.modes > 8)
    throw InvalidParameter("controller.lqg.modes", std::to_string(lqg.modes), "must be 2 to 8");
  non_negative("controller.lqg.q1", lqg.q1);
  non_negative("controller.lqg.q_higher", lqg.q_higher);
  non_negative("controller.lqg.q1_dot", lqg.q1_dot);
  non_negative("controller.lqg.q_higher_dot", lqg.q_higher_dot);
  non_negative("controller.lqg.integral_q1", lqg.integral_q1);
  positive("controller.lqg.process_noise_std", lqg.process_noise_std);
  positive("controller.lqg.measurement_noise_std", lqg.measurement_noise_std);
}

}  // namespace buckle::control
