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
  const PlaneLaw &y = law.planes[0], &z = law.planes[1];
  const int n = y.states();
  if (slots_.empty()) states_ = n;  // stepped without a reset: from the zero state
  if (n != states_ || z.states() != n || y.blocks.size() != z.blocks.size())
    throw std::logic_error("SampledController: the laws of one schedule and of both planes must have the same blocks");
  rows_.clear();
  terms_.clear();
  int state = 0, input = n, slot = n + 2;  // first state of the block, its input, the next free slot
  std::vector<Row> state_rows;
  for (size_t j = 0; j < y.blocks.size(); ++j) {
    const LinearBlock &a = y.blocks[j], &b = z.blocks[j];
    if (a.A.rows() != b.A.rows() || a.D.rows() != b.D.rows() || a.D.cols() != b.D.cols())
      throw std::logic_error("SampledController: the planes' laws must have the same block sizes");
    auto add_row = [&](int target, const Eigen::MatrixXd& My, const Eigen::MatrixXd& Ny, const Eigen::MatrixXd& Mz,
                       const Eigen::MatrixXd& Nz, Eigen::Index r) {
      const int begin = static_cast<int>(terms_.size());
      for (Eigen::Index k = 0; k < My.cols(); ++k)
        if (My(r, k) != 0.0 || Mz(r, k) != 0.0)
          terms_.push_back({state + static_cast<int>(k), Eigen::Array2d(My(r, k), Mz(r, k))});
      for (Eigen::Index k = 0; k < Ny.cols(); ++k)
        if (Ny(r, k) != 0.0 || Nz(r, k) != 0.0)
          terms_.push_back({input + static_cast<int>(k), Eigen::Array2d(Ny(r, k), Nz(r, k))});
      rows_.push_back({target, begin, static_cast<int>(terms_.size())});
    };
    const int outputs = static_cast<int>(a.D.rows());
    for (int r = 0; r < outputs; ++r) add_row(slot + r, a.C, a.D, b.C, b.D, r);
    // Next states, placed after every output slot (target fixed below).
    for (int r = 0; r < a.states(); ++r) add_row(-1 - (state + r), a.A, a.B, b.A, b.B, r);
    state += a.states();
    input = slot;
    slot += outputs;
  }
  output_slot_ = input;
  next_slot_ = slot;
  for (Row& row : rows_)
    if (row.target < 0) row.target = next_slot_ + (-1 - row.target);
  slots_.resize(static_cast<std::size_t>(slot + n), Eigen::Array2d::Zero());  // the states carry over
}

void SampledController::reset(const Eigen::Vector4d& y0, double F) {
  if (!schedule_) return;
  const LinearController& law = schedule_->controller(F);
  states_ = law.planes[0].states();
  slots_.assign(static_cast<std::size_t>(states_), Eigen::Array2d::Zero());
  compile(law);
  compiled_switch_load_ = schedule_->switch_load(F);
  for (int p = 0; p < 2; ++p) {
    const Eigen::VectorXd x0 = start_state(law.planes[p], plane_part(y0, p));
    for (int i = 0; i < states_; ++i) slots_[i](p) = x0(i);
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
  Eigen::Array2d* slot = slots_.data();
  slot[states_] = Eigen::Array2d(y(0), y(1));       // gauge 1 of the y and z planes
  slot[states_ + 1] = Eigen::Array2d(y(2), y(3));   // gauge 2
  const Term* terms = terms_.data();
  for (const Row& row : rows_) {
    // The sum 0 + t_0 + t_1 + ... in index order, per plane; rows of one or two terms (the
    // filter sections') written out, as the same value.
    const Term* t = terms + row.begin;
    const int count = row.end - row.begin;
    Eigen::Array2d acc;
    if (count == 1) {
      acc = t[0].coefficient * slot[t[0].source];
    } else if (count == 2) {
      acc = t[0].coefficient * slot[t[0].source] + t[1].coefficient * slot[t[1].source];
    } else {
      acc = Eigen::Array2d::Zero();
      for (int k = 0; k < count; ++k) acc += t[k].coefficient * slot[t[k].source];
    }
    slot[row.target] = acc;
  }
  std::copy(slot + next_slot_, slot + next_slot_ + states_, slot);
  const Eigen::Array2d &u_A = slot[output_slot_], &u_B = slot[output_slot_ + 1];
  return output_.apply(Eigen::Vector4d(u_A(0), u_A(1), u_B(0), u_B(1)));
}

}  // namespace buckle::control
