#include "engine/simulate/lifted_pieces.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace buckle::simulate {

LiftedPieces::LiftedPieces(const DiscretePlantFamily& family, double width) : family_(family), width_(width) {
  if (!(width > 0) || !std::isfinite(width)) throw std::invalid_argument("LiftedPieces: piece width must be > 0");
  const double span = family.hi() - family.lo();
  pieces_ = std::max(1, static_cast<int>(std::ceil(span / width - 1e-9)));
}

double LiftedPieces::piece_lo(int i) const { return family_.lo() + i * width_; }

double LiftedPieces::piece_hi(int i) const {
  return i == pieces_ - 1 ? family_.hi() : std::min(family_.hi(), family_.lo() + (i + 1) * width_);
}

void LiftedPieces::expand(int piece) {
  current_ = piece;
  ++expansions_;
  const int m = family_.nodes();
  const double lo = family_.lo(), hi = family_.hi();
  const double a = piece_lo(piece), b = piece_hi(piece);
  const double c = 0.5 * (a + b), h = 0.5 * (b - a);
  const Eigen::MatrixXd D = lobatto_coefficient_matrix(m);
  // T_k of the family's variable x at the piece's m Lobatto points F_q (for A = D [T_k(x_q)]).
  auto lobatto_load = [&](int q, int count) {  // q-th of `count` Lobatto points, from b down to a
    const double F = q == 0 ? b : q == count - 1 ? a : c + h * std::cos(q * std::numbers::pi / (count - 1));
    return std::clamp(F, lo, hi);
  };
  Eigen::MatrixXd Tx(m, m);
  for (int q = 0; q < m; ++q) {
    const double x = std::clamp((2.0 * lobatto_load(q, m) - lo - hi) / (hi - lo), -1.0, 1.0);
    Tx(q, 0) = 1.0;
    if (m > 1) Tx(q, 1) = x;
    for (int k = 2; k < m; ++k) Tx(q, k) = 2.0 * x * Tx(q, k - 1) - Tx(q, k - 2);
  }
  const Eigen::MatrixXd A = D * Tx;  // A(l, k): coefficient of T_l(y) in T_k(x)
  const std::vector<double>& g = family_.lifted_coefficient_bounds();
  std::vector<double> bound(m, 0.0);
  for (int l = 0; l < m; ++l)
    for (int k = 0; k < m; ++k) bound[l] += std::abs(A(l, k)) * g[k];
  // Least d whose interpolant's error bound, 2 sum_(l>d) bound_l (aliasing), is <= budget.
  const double budget =
      std::max(0.0, std::min(family_.error_estimate(), family_.tolerance() - family_.error_estimate()));
  int d = m - 1;
  double tail = 0;
  while (d > 0 && 2.0 * (tail + bound[d]) <= budget) tail += bound[d--];
  degree_ = d;
  bound_ = 2.0 * tail;
  // Degree-d interpolant through p at the piece's d + 1 Lobatto points (both ends among them,
  // so the maps are continuous from piece to piece): C_l = sum_q D'_lq p(F_q), p(F_q) = sum_j
  // beta_qj N_j.
  const Eigen::MatrixXd Dd = lobatto_coefficient_matrix(d + 1);
  Eigen::MatrixXd beta_d(d + 1, m);
  for (int q = 0; q <= d; ++q) {
    const std::vector<double> w = family_.interpolation_weights(lobatto_load(q, d + 1));
    for (int j = 0; j < m; ++j) beta_d(q, j) = w[j];
  }
  const Eigen::MatrixXd tau = Dd * beta_d;  // C_l = sum_j tau(l, j) N_j
  std::vector<const Eigen::MatrixXd*> tops(m), outs(m);
  for (int j = 0; j < m; ++j) tops[j] = &family_.node_top(j), outs[j] = &family_.node_out(j);
  top_.resize(d + 1);
  out_.resize(d + 1);
  std::vector<double> row(m);
  for (int l = 0; l <= d; ++l) {
    for (int j = 0; j < m; ++j) row[j] = tau(l, j);
    weighted_sum(row, tops, top_[l]);
    weighted_sum(row, outs, out_[l]);
  }
}

void LiftedPieces::evaluate(double F, LiftedPlant& block) {
  if (family_.nodes() < 2) {
    family_.evaluate_lifted(F, block);
    return;
  }
  F = std::clamp(F, family_.lo(), family_.hi());
  const int piece = std::clamp(static_cast<int>(std::floor((F - family_.lo()) / width_)), 0, pieces_ - 1);
  if (piece != current_) expand(piece);
  const double a = piece_lo(piece), b = piece_hi(piece);
  const double y = b > a ? std::clamp((2.0 * F - a - b) / (b - a), -1.0, 1.0) : 0.0;
  T_.resize(degree_ + 1);
  for (int l = 0; l <= degree_; ++l) T_[l] = l == 0 ? 1.0 : l == 1 ? y : 2.0 * y * T_[l - 1] - T_[l - 2];
  std::vector<const Eigen::MatrixXd*> tops(degree_ + 1), outs(degree_ + 1);
  for (int l = 0; l <= degree_; ++l) tops[l] = &top_[l], outs[l] = &out_[l];
  block.lift = family_.lift();
  weighted_sum(T_, tops, block.top);
  weighted_sum(T_, outs, block.out);
}

}  // namespace buckle::simulate
