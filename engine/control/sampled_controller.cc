#include "engine/control/sampled_controller.h"

#include <algorithm>

namespace buckle::control {
namespace {

// Plane p's two channels of an interleaved [y, z, y, z] vector (eq. 4, 6).
Eigen::Vector2d plane_part(const Eigen::Vector4d& v, int p) { return {v(p), v(p + 2)}; }

// row r of M x + N v, the sum in index order: M's terms, then N's.
double row_sum(const Eigen::MatrixXd& M, const double* x, const Eigen::MatrixXd& N, const double* v, Eigen::Index r) {
  double acc = 0.0;
  for (Eigen::Index k = 0; k < M.cols(); ++k) acc += M(r, k) * x[k];
  for (Eigen::Index k = 0; k < N.cols(); ++k) acc += N(r, k) * v[k];
  return acc;
}

}  // namespace

SampledController::SampledController(const ControllerParameters& p, std::shared_ptr<GainSchedule> schedule)
    : schedule_(std::move(schedule)), output_(OutputStage::from(p.actuator)) {}

void SampledController::reset(const Eigen::Vector4d& y0, double F) {
  if (!schedule_) return;
  const LinearController& law = schedule_->controller(F);
  for (int p = 0; p < 2; ++p) x_[p] = start_state(law.planes[p], plane_part(y0, p));
}

Eigen::Vector4d SampledController::step(const Eigen::Vector4d& y, double F) {
  if (!schedule_) return Eigen::Vector4d::Zero();
  const LinearController& law = schedule_->controller(F);
  Eigen::Vector4d u;
  for (int p = 0; p < 2; ++p) {
    signal_.assign({y(p), y(p + 2)});
    double* x = x_[p].data();
    for (const LinearBlock& b : law.planes[p].blocks) {
      const Eigen::Index n = b.A.rows(), outputs = b.D.rows();
      next_signal_.resize(outputs);  // within capacity after the first samples: no allocation
      next_state_.resize(n);
      for (Eigen::Index r = 0; r < outputs; ++r) next_signal_[r] = row_sum(b.C, x, b.D, signal_.data(), r);
      for (Eigen::Index r = 0; r < n; ++r) next_state_[r] = row_sum(b.A, x, b.B, signal_.data(), r);
      std::copy(next_state_.begin(), next_state_.end(), x);
      x += n;
      signal_.swap(next_signal_);
    }
    u(p) = signal_[0];
    u(p + 2) = signal_[1];
  }
  return output_.apply(u);
}

}  // namespace buckle::control
