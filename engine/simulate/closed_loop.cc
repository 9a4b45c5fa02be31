#include "engine/simulate/closed_loop.h"

#include <chrono>
#include <cmath>
#include <numbers>

namespace buckle::simulate {

const char* to_string(RampStatus s) {
  switch (s) {
    case RampStatus::held: return "held";
    case RampStatus::failed_deflection: return "failed_deflection";
    case RampStatus::failed_nonfinite: return "failed_nonfinite";
  }
  return "?";
}

namespace {

// Plant matrices of the current load segment, per plane (shared if the families are).
class SegmentPlant {
 public:
  SegmentPlant(const TruthPlant& truth, const SimulationParameters& sim) : truth_(truth), sim_(sim) {
    for (int p = 0; p < 2; ++p) EG_[p].resize(truth.states(p), truth.states(p) + 3);
    shared_ = truth.families[0] && truth.families[0] == truth.families[1];
  }

  // Makes the matrices of the segment containing F current (F_start-based segments).
  void update(double F, double F_start, double F_end) {
    const long long seg = static_cast<long long>(std::floor((F - F_start) / sim_.load_segment_N));
    if (seg == segment_) return;
    segment_ = seg;
    const double F_seg = std::min(F_start + (seg + 0.5) * sim_.load_segment_N, F_end);
    for (int p = 0; p < 2; ++p) {
      if (p == 1 && shared_) {
        EG_[1] = EG_[0];
        continue;
      }
      if (sim_.integrator == Integrator::exact) {
        truth_.families[p]->evaluate(F_seg, EG_[p]);
      } else {
        const DiscretePlant d = discretize_exact(truth_.planes[p], F_seg, truth_.step_s);
        EG_[p] << d.E, d.G;
      }
    }
  }

  const Eigen::MatrixXd& EG(int p) const { return EG_[p]; }

 private:
  const TruthPlant& truth_;
  const SimulationParameters& sim_;
  Eigen::MatrixXd EG_[2];
  bool shared_ = false;
  long long segment_ = -1;
};

}  // namespace

RampResult simulate_ramp(const TruthPlant& truth, control::SampledController* controller,
                         const RampSetup& setup, const TraceSink& trace) {
  const auto wall_start = std::chrono::steady_clock::now();
  const LoadRamp& ramp = setup.ramp;
  const SimulationParameters& sim = setup.simulation;
  const double T = setup.sample_period_s;
  const int S = sim.substeps;
  const double theta = setup.imperfection.angle_deg * std::numbers::pi / 180.0;
  const double f_imp[2] = {setup.imperfection.force_N * std::cos(theta),
                           setup.imperfection.force_N * std::sin(theta)};

  Eigen::VectorXd x[2], x_next[2];
  for (int p = 0; p < 2; ++p) {
    x[p] = truth.planes[p].static_state(ramp.start_N, f_imp[p]);
    x_next[p].resize(x[p].size());
  }
  const Eigen::MatrixXd* C[2] = {&truth.planes[0].C_out, &truth.planes[1].C_out};
  auto outputs = [&](Eigen::Vector4d& y, double& v, double& w) {
    const Eigen::Vector3d oy = *C[0] * x[0];
    const Eigen::Vector3d oz = *C[1] * x[1];
    y << oy(0), oz(0), oy(1), oz(1);
    v = oy(2);
    w = oz(2);
  };

  SegmentPlant plant(truth, sim);
  const long long samples = static_cast<long long>(std::ceil(ramp.duration_s() / T - 1e-9));
  const double limit = sim.criterion == FailureCriterion::deflection ? setup.admissible_deflection_m : 1.0;

  RampResult r;
  Eigen::Vector4d y, u = Eigen::Vector4d::Zero();
  double v = 0, w = 0, previous_d = 0, previous_F = ramp.start_N;
  outputs(y, v, w);
  if (controller) controller->reset(y);
  TraceSample sample;
  for (long long k = 0;; ++k) {
    const double t = k * T;
    const double F = std::min(ramp.load_at(t), ramp.end_N);
    if (k > 0) outputs(y, v, w);
    const double d = std::hypot(v, w);
    const bool finite = std::isfinite(d) && y.allFinite();
    r.steps = k;
    r.t_end_s = t;
    auto emit = [&] {
      if (!trace) return;
      sample.t_s = t;
      sample.F_N = F;
      sample.v_c_m = v;
      sample.w_c_m = w;
      sample.u_N = u;
      sample.strain = y;
      trace(sample);
    };
    if (!finite) {
      r.status = RampStatus::failed_nonfinite;
      r.F_max_N = F;
      r.message = "state became non-finite";
      emit();
      break;
    }
    if (d > limit) {
      r.status = RampStatus::failed_deflection;
      r.F_max_N = k == 0 ? F : previous_F + (limit - previous_d) / (d - previous_d) * (F - previous_F);
      emit();
      break;
    }
    r.max_deflection_m = std::max(r.max_deflection_m, d);
    if (k >= samples) {
      r.status = RampStatus::held;
      r.F_max_N = F;
      emit();
      break;
    }
    u = controller ? controller->step(y, F) : Eigen::Vector4d::Zero();
    if (k % sim.decimation == 0) emit();
    for (int s = 0; s < S; ++s) {
      plant.update(std::min(ramp.load_at(t + s * T / S), ramp.end_N), ramp.start_N, ramp.end_N);
      for (int p = 0; p < 2; ++p) {
        const Eigen::MatrixXd& EG = plant.EG(p);
        const int n = static_cast<int>(x[p].size());
        const Eigen::Vector3d in(u(p), u(p + 2), f_imp[p]);  // (u_A, u_B, f_imp) of this plane
        x_next[p].noalias() = EG.leftCols(n) * x[p];
        x_next[p].noalias() += EG.rightCols<3>() * in;
        x[p].swap(x_next[p]);
      }
    }
    previous_d = d;
    previous_F = F;
  }
  r.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return r;
}

}  // namespace buckle::simulate
