#include "engine/control/sampled_controller.h"

#include <algorithm>
#include <stdexcept>

namespace buckle::control {
namespace {

// Plane p's two channels of an interleaved [y, z, y, z] vector (eq. 4, 6).
Eigen::Vector2d plane_part(const Eigen::Vector4d& v, int p) { return {v(p), v(p + 2)}; }

}  // namespace

SampledController::SampledController(const ControllerParameters& p, std::shared_ptr<GainSchedule> schedule)
    : schedule_(std::move(schedule)), output_(OutputStage::from(p.actuator)) {}

void SampledController::compile(const LinearController& law) {
  compiled_ = &law;
  for (int p = 0; p < 2; ++p) {
    const PlaneLaw& l = law.planes[p];
    Plane& plane = plane_[p];
    const int n = l.states();
    if (plane.states != n) throw std::logic_error("SampledController: laws of one schedule differ in their states");
    plane.rows.clear();
    plane.terms.clear();
    int state = 0, input = n, slot = n + 2;  // first state of the block, its input, the next free slot
    for (const LinearBlock& b : l.blocks) {
      auto add_row = [&](int target, const Eigen::MatrixXd& M, const Eigen::MatrixXd& N, Eigen::Index r) {
        const int begin = static_cast<int>(plane.terms.size());
        for (Eigen::Index k = 0; k < M.cols(); ++k)
          if (M(r, k) != 0.0) plane.terms.push_back({state + static_cast<int>(k), M(r, k)});
        for (Eigen::Index k = 0; k < N.cols(); ++k)
          if (N(r, k) != 0.0) plane.terms.push_back({input + static_cast<int>(k), N(r, k)});
        plane.rows.push_back({target, begin, static_cast<int>(plane.terms.size())});
      };
      const int outputs = static_cast<int>(b.D.rows());
      for (int r = 0; r < outputs; ++r) add_row(slot + r, b.C, b.D, r);
      for (int r = 0; r < b.states(); ++r) add_row(-1 - (state + r), b.A, b.B, r);  // next state, placed below
      state += b.states();
      input = slot;
      slot += outputs;
    }
    plane.output = input;
    plane.next = slot;
    for (Row& row : plane.rows)
      if (row.target < 0) row.target = plane.next + (-1 - row.target);
    plane.slots.resize(static_cast<std::size_t>(slot + n), 0.0);  // the states (first n) carry over
  }
}

void SampledController::reset(const Eigen::Vector4d& y0, double F) {
  if (!schedule_) return;
  const LinearController& law = schedule_->controller(F);
  for (int p = 0; p < 2; ++p) {
    plane_[p].states = law.planes[p].states();
    plane_[p].slots.assign(plane_[p].states, 0.0);
  }
  compile(law);
  compiled_switch_load_ = schedule_->switch_load(F);
  for (int p = 0; p < 2; ++p) {
    const Eigen::VectorXd x0 = start_state(law.planes[p], plane_part(y0, p));
    std::copy(x0.data(), x0.data() + x0.size(), plane_[p].slots.begin());
  }
}

Eigen::Vector4d SampledController::step(const Eigen::Vector4d& y, double F) {
  if (!schedule_) return Eigen::Vector4d::Zero();
  // The law changes only from one switch step to the next: looked up in the schedule then.
  const double F_s = schedule_->switch_load(F);
  if (F_s != compiled_switch_load_) {
    const LinearController& law = schedule_->controller(F);
    if (&law != compiled_) compile(law);
    compiled_switch_load_ = F_s;
  }
  Eigen::Vector4d u;
  for (int p = 0; p < 2; ++p) {
    Plane& plane = plane_[p];
    double* slot = plane.slots.data();
    slot[plane.states] = y(p);
    slot[plane.states + 1] = y(p + 2);
    const Term* terms = plane.terms.data();
    for (const Row& row : plane.rows) {
      // The sum 0 + t_0 + t_1 + ... in index order; rows of one or two terms (the filter
      // sections') written out, as the same value.
      const Term* t = terms + row.begin;
      const int count = row.end - row.begin;
      double acc;
      if (count == 1) {
        acc = t[0].coefficient * slot[t[0].source];
      } else if (count == 2) {
        acc = t[0].coefficient * slot[t[0].source] + t[1].coefficient * slot[t[1].source];
      } else {
        acc = 0.0;
        for (int k = 0; k < count; ++k) acc += t[k].coefficient * slot[t[k].source];
      }
      slot[row.target] = acc;
    }
    std::copy(slot + plane.next, slot + plane.next + plane.states, slot);
    u(p) = slot[plane.output];
    u(p + 2) = slot[plane.output + 1];
  }
  return output_.apply(u);
}

}  // namespace buckle::control
