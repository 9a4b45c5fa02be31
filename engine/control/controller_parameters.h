#pragma once
// Every choice of the controller (paper §3, §4.2, Fig. 3) as a study parameter ([controller]
// table). The paper fixes the structure (integral LQR on the first two modes per plane, gains
// at 0..3500 N in 500 N steps, switched every 5 N, strain gauges + modal filter + Butterworth
// high-pass differentiator + integrator) but not the numbers that decide F_max (Q, f_c, sample
// rate, actuator dynamics); those defaults are buckle's, chosen from evidence (README).
//
// Units: loads N, frequencies Hz, forces N. Q weights act on mass-normalised modal
// coordinates q [sqrt(kg) m], their rates [sqrt(kg) m/s] and integrals [sqrt(kg) m s]; R on
// the support forces [N]. The cost is J = integral(x^T Q x + u^T R u) dt (eq. 21).

#include <string>
#include <vector>

#include "engine/model/field_visitor.h"

namespace buckle::control {

// The kinds; each has its line in the table of controller_kinds.cc (name and design function)
// and its name in the `kind` choice list of ControllerParameters::visit below.
enum class ControllerKind {
  none,          // passive structure, u = 0
  lqr,           // LQR on the 8 modal states (eq. 14), no integral action
  integral_lqr,  // integral LQR on the 12 augmented states (eq. 19), the paper's controller
  integral_lqg,  // Kalman current estimator + discrete integral LQR on a k-mode model (integral_lqg.h)
};

// Diagonal of Q per named state, for both planes (eq. 17 order q1y q1z q2y q2z, rates, integrals).
// Defaults: largest weights on q_1 and its integral (paper §3.2); the values are buckle's, chosen
// from the F_max study in the README (integral weight 1e16 straightens the imperfect beam in
// ~0.3 s at 1000 N/s and keeps F_max_eigen near 1.16 F_cr).
struct StateWeights {
  double q1_y = 1e12, q1_z = 1e12;
  double q2_y = 1e10, q2_z = 1e10;
  double q1_dot_y = 1.0, q1_dot_z = 1.0;
  double q2_dot_y = 1.0, q2_dot_z = 1.0;
  double integral_q1_y = 1e16, integral_q1_z = 1e16;
  double integral_q2_y = 1e14, integral_q2_z = 1e14;

  template <class V>
  void visit(V& v) {
    const char* u = "1";
    v.number("q1_y", q1_y, u, "weight on q_1y");
    v.number("q1_z", q1_z, u, "weight on q_1z");
    v.number("q2_y", q2_y, u, "weight on q_2y");
    v.number("q2_z", q2_z, u, "weight on q_2z");
    v.number("q1_dot_y", q1_dot_y, u, "weight on dq_1y/dt");
    v.number("q1_dot_z", q1_dot_z, u, "weight on dq_1z/dt");
    v.number("q2_dot_y", q2_dot_y, u, "weight on dq_2y/dt");
    v.number("q2_dot_z", q2_dot_z, u, "weight on dq_2z/dt");
    v.number("integral_q1_y", integral_q1_y, u, "weight on the integral of q_1y");
    v.number("integral_q1_z", integral_q1_z, u, "weight on the integral of q_1z");
    v.number("integral_q2_y", integral_q2_y, u, "weight on the integral of q_2y");
    v.number("integral_q2_z", integral_q2_z, u, "weight on the integral of q_2z");
  }
};

// Diagonal of R for u = [F_ay,A, F_az,A, F_ay,B, F_az,B] (eq. 4); the paper: identity.
struct InputWeights {
  double r_1 = 1.0, r_2 = 1.0, r_3 = 1.0, r_4 = 1.0;

  template <class V>
  void visit(V& v) {
    v.number("r_1", r_1, "1/N^2", "weight on F_ay,A");
    v.number("r_2", r_2, "1/N^2", "weight on F_az,A");
    v.number("r_3", r_3, "1/N^2", "weight on F_ay,B");
    v.number("r_4", r_4, "1/N^2", "weight on F_az,B");
  }
};

// Which gain is in force at the measured axial load F during the ramp (gain_schedule.h).
enum class SwitchingRule {
  interpolate,  // linear interpolation between the neighbouring design loads (default)
  nearest,      // the design load nearest to F
  below,        // the last design load <= F
  recompute,    // a fresh design at every switch step (CARE at F itself)
};

struct ScheduleParameters {
  std::vector<double> design_loads_N = {0, 500, 1000, 1500, 2000, 2500, 3000, 3500};
  double switch_step_N = 5.0;  // the gain is updated when F_x has moved by this much
  SwitchingRule rule = SwitchingRule::interpolate;

  template <class V>
  void visit(V& v) {
    v.number_list("design_loads_N", design_loads_N, "N", "axial loads the gains are designed at");
    v.number("switch_step_N", switch_step_N, "N", "load step between gain updates");
    v.choice("rule", rule,
             {{"interpolate", SwitchingRule::interpolate}, {"nearest", SwitchingRule::nearest},
              {"below", SwitchingRule::below}, {"recompute", SwitchingRule::recompute}},
             "switching rule");
  }
};

// The load F_b of the structure whose modes form the reduced model (eq. 10-12).
enum class BasisMode {
  unloaded,  // F_b = 0: modes of (K_e, M), the paper
  fixed,     // F_b = load_N
  schedule,  // F_b = min(design load, cap_fraction * F_cr of the design model)
};

struct ModalBasisParameters {
  BasisMode mode = BasisMode::unloaded;
  double load_N = 0.0;
  double cap_fraction = 0.95;

  template <class V>
  void visit(V& v) {
    v.choice("mode", mode,
             {{"unloaded", BasisMode::unloaded}, {"fixed", BasisMode::fixed},
              {"schedule", BasisMode::schedule}},
             "modal basis of the reduced model");
    v.number("load_N", load_N, "N", "basis load F_b for mode = fixed");
    v.number("cap_fraction", cap_fraction, "1", "mode = schedule: F_b <= cap_fraction F_cr");
  }
};

// Piezo stack actuators: three per support at 120 degrees (actuators.h).
struct ActuatorParameters {
  double stack_force_limit_N = 0.0;  // 0 = unlimited (the paper: ideal actuators)
  double bandwidth_Hz = 0.0;         // first-order lag of the stacks; 0 = ideal
  double first_stack_angle_deg = 0.0;  // direction of stack 1 from +y towards +z
  // Stroke limit of a stack [m]: the ramp counts the beam as lost (status stroke_limit_reached)
  // when a stack's elongation e_i . (v, w) at its support's extension end exceeds it; 0 = none.
  double stroke_limit_m = 0.0;

  template <class V>
  void visit(V& v) {
    v.number("stack_force_limit_N", stack_force_limit_N, "N", "per-stack force limit, 0 = none");
    v.number("bandwidth_Hz", bandwidth_Hz, "Hz", "first-order stack bandwidth, 0 = ideal");
    v.number("first_stack_angle_deg", first_stack_angle_deg, "degree",
             "direction of stack 1 from +y towards +z");
    v.number("stroke_limit_m", stroke_limit_m, "m", "per-stack stroke limit, 0 = none");
  }
};

// The measurement hardware between the beam and the controller's input (Fig. 3 with what a
// rig adds): an analog anti-aliasing low-pass on each gauge signal before sampling (Butterworth
// of `anti_aliasing_order`, cutoff `anti_aliasing_cutoff_Hz`; order 0 = none, the paper), then
// the ADC: white gauge noise of standard deviation `strain_noise_std` per sample (strain, -)
// and quantisation to `adc_bits` over +-`adc_range_strain` (0 bits = ideal). The filter is
// linear and part of the plant in both the ramp and the frozen-load analysis; noise and
// quantisation act in the ramp only (the frozen-load analysis is linear and says so).
struct SensorParameters {
  int anti_aliasing_order = 0;
  double anti_aliasing_cutoff_Hz = 0.0;
  double strain_noise_std = 0.0;
  int adc_bits = 0;
  double adc_range_strain = 1e-3;

  bool has_anti_aliasing() const { return anti_aliasing_order > 0; }

  template <class V>
  void visit(V& v) {
    v.integer("anti_aliasing_order", anti_aliasing_order, "1", "Butterworth anti-aliasing filter order, 0 = none");
    v.number("anti_aliasing_cutoff_Hz", anti_aliasing_cutoff_Hz, "Hz", "anti-aliasing filter cutoff");
    v.number("strain_noise_std", strain_noise_std, "1", "gauge noise standard deviation per sample (strain)");
    v.integer("adc_bits", adc_bits, "1", "ADC resolution, 0 = ideal");
    v.number("adc_range_strain", adc_range_strain, "1", "ADC full scale +- (strain)");
  }
};

// The integral LQG kind's design ([controller.lqg], integral_lqg.h): modes per plane in the
// design model, the discrete LQR weights (cost per sample, sum_k x^T Q x + u^T R u with R from
// controller.r) and the Kalman filter's noise levels. Units: q [sqrt(kg) m], q' [sqrt(kg) m/s],
// x_i [sqrt(kg) m s], modal forces [N / sqrt(kg)], strain [-].
struct LqgParameters {
  int modes = 4;
  double q1 = 1e8;            // on q_1
  double q_higher = 0.0;      // on q_2 .. q_k
  double q1_dot = 0.0;        // on q_1'
  double q_higher_dot = 0.0;  // on q_2' .. q_k'
  double integral_q1 = 1e12;  // on x_i, the integral of the measured q_1
  double process_noise_std = 1.0;       // modal force per sample, every mode
  double measurement_noise_std = 1e-6;  // per gauge and sample

  template <class V>
  void visit(V& v) {
    v.integer("modes", modes, "1", "integral_lqg: modes per plane in the design model (2..8)");
    v.number("q1", q1, "1", "integral_lqg: weight on q_1 per sample");
    v.number("q_higher", q_higher, "1", "integral_lqg: weight on q_2..q_k per sample");
    v.number("q1_dot", q1_dot, "1", "integral_lqg: weight on dq_1/dt per sample");
    v.number("q_higher_dot", q_higher_dot, "1", "integral_lqg: weight on dq_2/dt..dq_k/dt per sample");
    v.number("integral_q1", integral_q1, "1", "integral_lqg: weight on the integral of the measured q_1");
    v.number("process_noise_std", process_noise_std, "N/kg^0.5",
             "integral_lqg: Kalman process noise, modal force std per sample");
    v.number("measurement_noise_std", measurement_noise_std, "1",
             "integral_lqg: Kalman measurement noise, strain std per gauge and sample");
  }
};

struct ControllerParameters {
  ControllerKind kind = ControllerKind::integral_lqr;
  double sample_rate_Hz = 10000.0;
  double highpass_cutoff_Hz = 200.0;   // f_c of the first-order Butterworth differentiator
  double command_lowpass_Hz = 300.0;   // f_u of a first-order low-pass on the commands, 0 = off
  // The command computed from the measurement of sample k reaches the actuators at
  // (k + computation_delay_samples) T and is held from there (zero-order hold); 0 = the
  // paper's ideal loop. Fractional values are exact (simulate/planar_plant.h, sampled_plant).
  double computation_delay_samples = 0.0;
  StateWeights q;
  InputWeights r;
  ScheduleParameters schedule;
  ModalBasisParameters modal_basis;
  ActuatorParameters actuator;
  SensorParameters sensor;
  LqgParameters lqg;

  // InvalidParameter naming the controller.* key for any inconsistent value.
  void validate() const;

  template <class V>
  void visit(V& v) {
    v.choice("kind", kind,
             {{"none", ControllerKind::none}, {"lqr", ControllerKind::lqr},
              {"integral_lqr", ControllerKind::integral_lqr}, {"integral_lqg", ControllerKind::integral_lqg}},
             "controller");
    v.number("sample_rate_Hz", sample_rate_Hz, "Hz", "controller sample rate");
    v.number("highpass_cutoff_Hz", highpass_cutoff_Hz, "Hz", "Butterworth high-pass cutoff f_c");
    v.number("command_lowpass_Hz", command_lowpass_Hz, "Hz", "command low-pass cutoff f_u, 0 = off");
    v.number("computation_delay_samples", computation_delay_samples, "1",
             "delay from sampling to the command reaching the actuators, in samples");
    v.table("q", [&](auto& s) { q.visit(s); });
    v.table("r", [&](auto& s) { r.visit(s); });
    v.table("schedule", [&](auto& s) { schedule.visit(s); });
    v.table("modal_basis", [&](auto& s) { modal_basis.visit(s); });
    v.table("actuator", [&](auto& s) { actuator.visit(s); });
    v.table("sensor", [&](auto& s) { sensor.visit(s); });
    v.table("lqg", [&](auto& s) { lqg.visit(s); });
  }
};

}  // namespace buckle::control
