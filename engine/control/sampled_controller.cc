#include "engine/control/sampled_controller.h"

#include <algorithm>
#include <stdexcept>

namespace buckle::control {
namespace {

// Rows [target, end) of N terms each (consecutive from t): slot[row target] = the row's sum,
// 0 + t_0 + ... + t_N-1 in index order (for N <= 2 without the exact leading 0). Advances
// target and t past them.
template <int N, class Term>
void sum_rows(Eigen::Array2d* slot, const int*& target, const int* end, const Term*& t) {
  for (; target != end; ++target, t += N) {
    Eigen::Array2d acc = t[0].coefficient * slot[t[0].source];
    if constexpr (N > 2) acc = Eigen::Array2d::Zero() + acc;
    for (int k = 1; k < N; ++k) acc += t[k].coefficient * slot[t[k].source];
    slot[*target] = acc;
  }
}

// Plane p's two channels of an interleaved [y, z, y, z] vector (eq. 4, 6).
Eigen::Vector2d plane_part(const Eigen::Vector4d& v, int p) { return {v(p), v(p + 2)}; }

}  // namespace

SampledController::SampledController(const ControllerParameters& p, std::shared_ptr<GainSchedule> schedule)
    : schedule_(std::move(schedule)), output_(OutputStage::from(p.actuator)) {}

void SampledController::compile(const ScheduledLaw& law) {
  compiled_ = law;
  const LinearController& a = *law.a;
  const LinearController& b = law.b ? *law.b : a;
  const int n = a.planes[0].states();
  if (slots_.empty()) states_ = n;  // stepped without a reset: from the zero state
  for (const LinearController* c : {&a, &b})
    for (const PlaneLaw& plane : c->planes)
      if (plane.states() != states_ || plane.blocks.size() != a.planes[0].blocks.size())
        throw std::logic_error(
            "SampledController: the laws of one schedule and of both planes must have the same blocks");
  // Rows as collected (block order), each with its block's index: the rows of one block read
  // only the states and the block's input, written by the blocks before it, so within a block
  // they may run in any order.
  struct Collected {
    int level, target, begin, end;
  };
  std::vector<Collected> rows;
  std::vector<Term> terms;
  std::vector<Blend> blends;
  int state = 0, input = n, slot = n + 2;  // first state of the block, its input, the next free slot
  for (size_t j = 0; j < a.planes[0].blocks.size(); ++j) {
    // The block in the y and z planes of law a and law b.
    const LinearBlock* blocks[2][2] = {{&a.planes[0].blocks[j], &a.planes[1].blocks[j]},
                                       {&b.planes[0].blocks[j], &b.planes[1].blocks[j]}};
    const LinearBlock& first = *blocks[0][0];
    for (const auto& pair : blocks)
      for (const LinearBlock* x : pair)
        if (x->A.rows() != first.A.rows() || x->D.rows() != first.D.rows() || x->D.cols() != first.D.cols())
          throw std::logic_error("SampledController: the planes' laws must have the same block sizes");
    const bool mix[2] = {law.b && !same_block(*blocks[0][0], *blocks[1][0]),
                         law.b && !same_block(*blocks[0][1], *blocks[1][1])};
    // Row r of [M N] (M over the block's states, N over its input) into `target`.
    auto add_row = [&](int target, Eigen::MatrixXd LinearBlock::*M, Eigen::MatrixXd LinearBlock::*N, Eigen::Index r) {
      const int begin = static_cast<int>(terms.size());
      auto add = [&](Eigen::MatrixXd LinearBlock::*X, int source0) {
        for (Eigen::Index k = 0; k < (first.*X).cols(); ++k) {
          const Eigen::Array2d ca((blocks[0][0]->*X)(r, k), (blocks[0][1]->*X)(r, k));
          const Eigen::Array2d cb((blocks[1][0]->*X)(r, k), (blocks[1][1]->*X)(r, k));
          if ((ca == 0.0).all() && (cb == 0.0).all()) continue;
          if (mix[0] || mix[1]) blends.push_back({static_cast<int>(terms.size()), ca, cb, {mix[0], mix[1]}});
          terms.push_back({source0 + static_cast<int>(k), ca});
        }
      };
      add(M, state);
      add(N, input);
      rows.push_back({static_cast<int>(j), target, begin, static_cast<int>(terms.size())});
    };
    const int outputs = static_cast<int>(first.D.rows());
    for (int r = 0; r < outputs; ++r) add_row(slot + r, &LinearBlock::C, &LinearBlock::D, r);
    // Next states, placed after every output slot (target fixed below).
    for (int r = 0; r < first.states(); ++r) add_row(-1 - (state + r), &LinearBlock::A, &LinearBlock::B, r);
    state += first.states();
    input = slot;
    slot += outputs;
  }
  output_slot_ = input;
  next_slot_ = slot;
  for (Collected& row : rows)
    if (row.target < 0) row.target = next_slot_ + (-1 - row.target);
  // Per block, the rows grouped by their number of terms (one kernel per group in `step`), the
  // terms laid out in that order.
  std::stable_sort(rows.begin(), rows.end(), [](const Collected& x, const Collected& y) {
    return x.level != y.level ? x.level < y.level : x.end - x.begin < y.end - y.begin;
  });
  std::vector<int> moved_to(terms.size());
  targets_.clear();
  terms_.clear();
  groups_.clear();
  for (size_t i = 0; i < rows.size(); ++i) {
    const Collected& row = rows[i];
    const int count = row.end - row.begin;
    if (i == 0 || row.level != rows[i - 1].level || count != rows[i - 1].end - rows[i - 1].begin)
      groups_.push_back({count, static_cast<int>(i), static_cast<int>(i)});
    ++groups_.back().end;
    targets_.push_back(row.target);
    for (int k = row.begin; k < row.end; ++k) {
      moved_to[static_cast<std::size_t>(k)] = static_cast<int>(terms_.size());
      terms_.push_back(terms[static_cast<std::size_t>(k)]);
    }
  }
  blends_ = std::move(blends);
  for (Blend& x : blends_) x.term = moved_to[static_cast<std::size_t>(x.term)];
  slots_.resize(static_cast<std::size_t>(slot + n), Eigen::Array2d::Zero());  // the states carry over
  blend(law.w);
}

void SampledController::blend(double w) {
  compiled_.w = w;
  for (const Blend& x : blends_) {
    const Eigen::Array2d m = (1.0 - w) * x.a + w * x.b;
    Eigen::Array2d& c = terms_[static_cast<std::size_t>(x.term)].coefficient;
    for (int p = 0; p < 2; ++p) c(p) = x.mix[p] ? m(p) : x.a(p);
  }
}

void SampledController::switch_to(double F) {
  const ScheduledLaw law = schedule_->scheduled_law(F);
  if (law.a != compiled_.a || law.b != compiled_.b)
    compile(law);
  else if (law.w != compiled_.w)
    blend(law.w);
  compiled_switch_load_ = law.load_N;
}

void SampledController::reset(const Eigen::Vector4d& y0, double F) {
  if (!schedule_) return;
  const LinearController& law = schedule_->controller(F);
  states_ = law.planes[0].states();
  slots_.assign(static_cast<std::size_t>(states_), Eigen::Array2d::Zero());
  compiled_ = {};
  switch_to(F);
  for (int p = 0; p < 2; ++p) {
    const Eigen::VectorXd x0 = start_state(law.planes[p], plane_part(y0, p));
    for (int i = 0; i < states_; ++i) slots_[i](p) = x0(i);
  }
}

Eigen::Vector4d SampledController::step(const Eigen::Vector4d& y, double F) {
  if (!schedule_) return Eigen::Vector4d::Zero();
  // The law changes only from one switch step to the next: looked up in the schedule then.
  if (schedule_->switch_load(F) != compiled_switch_load_) switch_to(F);
  Eigen::Array2d* slot = slots_.data();
  slot[states_] = Eigen::Array2d(y(0), y(1));       // gauge 1 of the y and z planes
  slot[states_ + 1] = Eigen::Array2d(y(2), y(3));   // gauge 2
  // Each row's sum 0 + t_0 + t_1 + ... in index order, per plane (rows of one or two terms,
  // the filter sections', as t_0 and t_0 + t_1: the same value).
  const Term* t = terms_.data();
  const int* target = targets_.data();
  for (const Group& g : groups_) {
    const int* const end = targets_.data() + g.end;
    switch (g.count) {
      case 1: sum_rows<1>(slot, target, end, t); break;
      case 2: sum_rows<2>(slot, target, end, t); break;
      case 3: sum_rows<3>(slot, target, end, t); break;
      case 4: sum_rows<4>(slot, target, end, t); break;
      case 6: sum_rows<6>(slot, target, end, t); break;
      default:
        for (; target != end; ++target, t += g.count) {
          Eigen::Array2d acc = Eigen::Array2d::Zero();
          for (int k = 0; k < g.count; ++k) acc += t[k].coefficient * slot[t[k].source];
          slot[*target] = acc;
        }
    }
  }
  std::copy(slot + next_slot_, slot + next_slot_ + states_, slot);
  const Eigen::Array2d &u_A = slot[output_slot_], &u_B = slot[output_slot_ + 1];
  return output_.apply(Eigen::Vector4d(u_A(0), u_A(1), u_B(0), u_B(1)));
}

}  // namespace buckle::control
