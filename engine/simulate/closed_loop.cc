#include "engine/simulate/closed_loop.h"

#include <chrono>
#include <cmath>
#include <functional>
#include <numbers>
#include <optional>
#include <stdexcept>

#include "engine/control/actuators.h"
#include "engine/control/gauge_readout.h"

#include "engine/simulate/load_segment.h"

namespace buckle::simulate {

const char* to_string(RampStatus s) {
  switch (s) {
    case RampStatus::held: return "held";
    case RampStatus::deflection_limit_reached: return "deflection_limit_reached";
    case RampStatus::stroke_limit_reached: return "stroke_limit_reached";
    case RampStatus::failed_nonfinite: return "failed_nonfinite";
  }
  return "?";
}

namespace {

// Lifted block maps of the ramp's load segments, per plane (shared if the families are).
// With an exact-ZOH family the maps of kBatch consecutive segments are evaluated in one pass
// over the family's nodes (plant_family.h): the same bits as one segment at a time, and the
// nodes' maps are read from the cache once for four segments instead of once for each. Up to
// kBatch - 1 segments past the end of a run are evaluated in vain.
class SegmentPlant {
 public:
  static constexpr int kBatch = 4;

  // load(s) is the frozen load of segment s.
  SegmentPlant(const TruthPlant& truth, const SimulationParameters& sim, std::function<double(long long)> load)
      : truth_(truth), sim_(sim), load_(std::move(load)) {
    shared_ = truth.model->planes_identical;
    batched_ = sim_.integrator == Integrator::exact && truth_.families[0] && truth_.families[1];
  }

  void update(long long segment) {
    if (segment == current_) return;
    current_ = segment;
    if (!batched_) {
      const double F = load_(segment);
      for (int p = 0; p < 2; ++p) {
        if (p == 1 && shared_) continue;  // block(1) is block(0)
        const DiscretePlant d = discretize_exact(truth_.planes[p], F, truth_.step_s);
        blocks_[p][0] = lift_plant(d.E, d.G, truth_.planes[p].discrete_outputs(), truth_.lift);
      }
      slot_ = 0;
      return;
    }
    if (first_ < 0 || segment < first_ || segment >= first_ + kBatch) {
      first_ = segment;
      double loads[kBatch];
      for (int k = 0; k < kBatch; ++k) loads[k] = load_(segment + k);
      for (int p = 0; p < 2; ++p) {
        if (p == 1 && shared_) continue;
        truth_.families[p]->evaluate_lifted(loads, kBatch, blocks_[p]);
      }
    }
    slot_ = static_cast<int>(segment - first_);
  }

  const LiftedPlant& block(int p) const { return blocks_[shared_ ? 0 : p][slot_]; }

 private:
  const TruthPlant& truth_;
  const SimulationParameters& sim_;
  std::function<double(long long)> load_;
  LiftedPlant blocks_[2][kBatch];
  bool shared_ = false, batched_ = false;
  long long current_ = -1, first_ = -1;
  int slot_ = 0;
};

// One variant's state along the ramp: its controller and trace (the variant), per plane the
// block's start state x and inputs w stored together as z = [x; w] (the lifted top map then
// advances the state in one product), the outputs of the block from its start state (base);
// the command u in force; the last sample's deflection and load (for the interpolated F_max).
struct VariantState {
  const RampVariant* variant = nullptr;
  Eigen::VectorXd z[2], base[2], next[2];
  Eigen::Vector4d u = Eigen::Vector4d::Zero();
  std::optional<control::GaugeReadout> readout;  // a controller's ADC, unless ideal
  double previous_d = 0, previous_F = 0, previous_stroke = 0;
  TraceSample sample;
  RampResult result;
  bool done = false;
};

}  // namespace

std::vector<RampResult> simulate_ramps(const TruthPlant& truth, const std::vector<RampVariant>& variants,
                                       const RampSetup& setup) {
  if (variants.empty()) return {};
  const auto wall_start = std::chrono::steady_clock::now();
  const LoadRamp& ramp = setup.ramp;
  const SimulationParameters& sim = setup.simulation;
  const double T = setup.sample_period_s;
  const int S = truth.lift;
  const double theta = setup.imperfection.angle_deg * std::numbers::pi / 180.0;
  const double f_imp[2] = {setup.imperfection.force_N * std::cos(theta),
                           setup.imperfection.force_N * std::sin(theta)};
  const long long samples = static_cast<long long>(std::ceil(ramp.duration_s() / T - 1e-9));
  const double block_load = ramp.ramp_rate_N_per_s * T * S;
  // load_segment.h: at most one period of the first mode and 5 N, unless set explicitly.
  const double segment_N = segment_load_N(
      sim, ramp.ramp_rate_N_per_s, sim.load_segment_N > 0 ? 0.0 : truth.first_mode_Hz);
  const long long blocks_per_segment = simulate::blocks_per_segment(segment_N, block_load);
  const double segment_load = block_load * static_cast<double>(blocks_per_segment);
  const double limit = sim.criterion == FailureCriterion::deflection ? setup.admissible_deflection_m : 1.0;
  const double stroke_limit = setup.actuator.stroke_limit_m;
  const control::StackDirections stacks = control::stack_directions(setup.actuator.first_stack_angle_deg);

  int n[2];
  Eigen::VectorXd x0[2];
  // Outputs per sample and plane: gauges, midspan, and where strokes are tracked the extension ends.
  const int q = truth.planes[0].outputs;
  const bool strokes = q == PlanarPlant::kOutputs;
  if (setup.actuator.stroke_limit_m > 0 && !strokes)
    throw std::invalid_argument("simulate_ramps: a stroke limit needs a truth plant that tracks the strokes "
                                "(LoopHardware::strokes)");
  using Outputs = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, PlanarPlant::kOutputs, 1>;
  Outputs o0[2];
  for (int p = 0; p < 2; ++p) {
    x0[p] = truth.planes[p].discrete_static_state(ramp.start_N, f_imp[p]);
    n[p] = static_cast<int>(x0[p].size());
    o0[p] = truth.planes[p].discrete_outputs() * x0[p];
  }
  std::vector<VariantState> runs(variants.size());
  for (size_t v = 0; v < variants.size(); ++v) {
    VariantState& s = runs[v];
    s.variant = &variants[v];
    s.previous_F = ramp.start_N;
    for (int p = 0; p < 2; ++p) {
      s.z[p].setZero(n[p] + 3 * S);
      s.z[p].head(n[p]) = x0[p];
      s.next[p].resize(n[p]);
    }
    // The beam has been at rest under F_imp for all time: the controller starts from that
    // constant measurement (its start state, linear_controller.h), not from a zero state,
    // which would read the initial strain as a step and kick the beam.
    control::GaugeReadout readout(setup.sensor, setup.noise_key);
    if (s.variant->controller && !readout.ideal()) s.readout.emplace(readout);
    if (s.variant->controller)
      s.variant->controller->reset(Eigen::Vector4d(o0[0](0), o0[1](0), o0[0](1), o0[1](1)), ramp.start_N);
  }
  SegmentPlant plant(truth, sim, [&](long long segment) {
    return std::min(ramp.start_N + (static_cast<double>(segment) + 0.5) * segment_load, ramp.end_N);
  });
  size_t running = runs.size();

  // Samples b S .. b S + S - 1 of one variant: outputs, failure test, commands.
  auto run_block = [&](VariantState& s, long long b) {
    RampResult& r = s.result;
    for (int p = 0; p < 2; ++p) s.base[p].noalias() = plant.block(p).out.leftCols(n[p]) * s.z[p].head(n[p]);
    for (int i = 0; i < S && !s.done; ++i) {
      const long long k = b * S + i;
      const double t = static_cast<double>(k) * T;
      const double F = std::min(ramp.load_at(t), ramp.end_N);
      Outputs o[2];
      for (int p = 0; p < 2; ++p) {
        o[p] = s.base[p].segment(q * i, q);
        // q x 3i: Eigen's own coefficient loop (a BLAS call per sample costs more than it).
        if (i > 0) o[p].noalias() += plant.block(p).out.block(q * i, n[p], q, 3 * i).lazyProduct(s.z[p].segment(n[p], 3 * i));
      }
      const Eigen::Vector4d y(o[0](0), o[1](0), o[0](1), o[1](1));
      const double v = o[0](2), wc = o[1](2);
      const double d = std::hypot(v, wc);
      const double stroke =
          strokes ? std::max(control::stack_strokes(Eigen::Vector2d(o[0](3), o[1](3)), stacks)
                                 .cwiseAbs()
                                 .maxCoeff(),
                             control::stack_strokes(Eigen::Vector2d(o[0](4), o[1](4)), stacks)
                                 .cwiseAbs()
                                 .maxCoeff())
                  : 0.0;
      r.steps = k;
      r.t_end_s = t;
      auto emit = [&] {
        const TraceSink& trace = s.variant->trace;
        if (!trace) return;
        s.sample.t_s = t;
        s.sample.F_N = F;
        s.sample.v_c_m = v;
        s.sample.w_c_m = wc;
        s.sample.u_N = s.u;
        s.sample.strain = y;
        trace(s.sample);
      };
      if (!(std::isfinite(d) && y.allFinite())) {
        r.status = RampStatus::failed_nonfinite;
        r.F_max_N = F;
        r.message = "state became non-finite";
        emit();
        s.done = true;
      } else if (d > limit) {
        r.status = RampStatus::deflection_limit_reached;
        r.F_max_N = k == 0 ? F : s.previous_F + (limit - s.previous_d) / (d - s.previous_d) * (F - s.previous_F);
        r.peak_stroke_m = std::max(r.peak_stroke_m, stroke);
        emit();
        s.done = true;
      } else if (stroke_limit > 0 && stroke > stroke_limit) {
        r.status = RampStatus::stroke_limit_reached;
        r.F_max_N = k == 0 ? F
                           : s.previous_F + (stroke_limit - s.previous_stroke) / (stroke - s.previous_stroke) *
                                                (F - s.previous_F);
        r.max_deflection_m = std::max(r.max_deflection_m, d);
        r.peak_stroke_m = stroke;
        emit();
        s.done = true;
      } else if (k >= samples) {
        r.max_deflection_m = std::max(r.max_deflection_m, d);
        r.peak_stroke_m = std::max(r.peak_stroke_m, stroke);
        r.status = RampStatus::held;
        r.F_max_N = F;
        emit();
        s.done = true;
      } else {
        r.max_deflection_m = std::max(r.max_deflection_m, d);
        r.peak_stroke_m = std::max(r.peak_stroke_m, stroke);
        control::SampledController* controller = s.variant->controller;
        s.u = controller ? controller->step(s.readout ? s.readout->read(y) : y, F) : Eigen::Vector4d::Zero();
        if (controller)
          r.peak_stack_force_N = std::max(
              {r.peak_stack_force_N,
               control::stack_forces(s.u.head<2>(), stacks).cwiseAbs().maxCoeff(),
               control::stack_forces(s.u.tail<2>(), stacks).cwiseAbs().maxCoeff()});
        if (k % sim.decimation == 0) emit();
        for (int p = 0; p < 2; ++p) s.z[p].segment<3>(n[p] + 3 * i) << s.u(p), s.u(p + 2), f_imp[p];
        s.previous_d = d;
        s.previous_F = F;
        s.previous_stroke = stroke;
      }
    }
    if (s.done) {
      r.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
      return;
    }
    for (int p = 0; p < 2; ++p) {
      s.next[p].noalias() = plant.block(p).top * s.z[p];
      s.z[p].head(n[p]) = s.next[p];
    }
  };

  for (long long b = 0; running > 0; ++b) {
    plant.update(b / blocks_per_segment);
    for (VariantState& s : runs) {
      if (s.done) continue;
      run_block(s, b);
      if (s.done) --running;
    }
  }
  std::vector<RampResult> results;
  results.reserve(runs.size());
  for (VariantState& s : runs) {
    if (!strokes) s.result.peak_stroke_m = std::nan("");
    results.push_back(std::move(s.result));
  }
  return results;
}

RampResult simulate_ramp(const TruthPlant& truth, control::SampledController* controller,
                         const RampSetup& setup, const TraceSink& trace) {
  return simulate_ramps(truth, {RampVariant{controller, trace}}, setup).front();
}

}  // namespace buckle::simulate
