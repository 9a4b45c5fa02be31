#include "engine/simulate/plant_family.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "engine/numerics/weighted_sum.h"
#include "engine/numerics/numerical_failure.h"

namespace buckle::simulate {

LiftedPlant lift_plant(const Eigen::MatrixXd& E, const Eigen::MatrixXd& G, const Eigen::MatrixXd& C, int S) {
  const Eigen::Index n = E.rows(), m = G.cols(), p = C.rows();
  // By doubling: with Q = E^(2^k) and the first c = 2^k blocks known, columns E^i G and rows
  // C E^i for i < c, one product
  //   [Q; C E^0..c'-1] [Q, E^0..c'-1 G] = [Q^2, Q E^i G; C E^i Q, (unused)]
  // gives E^(2^(k+1)) and the blocks c..c+c'-1 (c' = min(c, S - c)); E^S is the product of
  // the Q of S's set bits (binary powering; the first factor taken as it is). Four wide
  // products for S = 10 instead of four n^3 products plus 19 thin ones.
  Eigen::MatrixXd columns(n, m * S), rows(p * S, n);  // E^i G side by side, C E^i stacked
  columns.leftCols(m) = G;
  rows.topRows(p) = C;
  Eigen::MatrixXd Q = E, power, next;
  int known = 1;
  for (int e = S; e > 0; e >>= 1) {
    const int more = std::min(known, S - known);
    if (e & 1) power = power.size() == 0 ? Q : Eigen::MatrixXd(power * Q);
    if (e > 1) {
      Eigen::MatrixXd left(n + p * more, n), right(n, n + m * more);
      left << Q, rows.topRows(p * more);
      right << Q, columns.leftCols(m * more);
      next.noalias() = left * right;
      rows.middleRows(p * known, p * more) = next.bottomLeftCorner(p * more, n);
      columns.middleCols(m * known, m * more) = next.topRightCorner(n, m * more);
      Q = next.topLeftCorner(n, n);
    } else if (more > 0) {  // the last bit: no further power needed
      rows.middleRows(p * known, p * more) = rows.topRows(p * more) * Q;
      columns.middleCols(m * known, m * more) = Q * columns.leftCols(m * more);
    }
    known += more;
  }
  LiftedPlant b;
  b.lift = S;
  b.top.setZero(n, n + m * S);
  b.out.setZero(p * S, n + m * S);
  b.top.leftCols(n) = power;
  for (int i = 0; i < S; ++i) b.top.middleCols(n + m * i, m) = columns.middleCols(m * (S - 1 - i), m);
  b.out.leftCols(n) = rows;
  // Markov blocks C E^j G, j = i - 1 - l.
  const Eigen::MatrixXd markov = rows * G;  // [p S x m]: block j = C E^j G
  for (int i = 1; i < S; ++i)
    for (int l = 0; l < i; ++l) b.out.block(p * i, n + m * l, p, m) = markov.middleRows(p * (i - 1 - l), p);
  return b;
}

DiscretePlantFamily::DiscretePlantFamily(const PlanarPlant& plant, double T, int lift, double F_lo,
                                         double F_hi, double tolerance)
    : states_(plant.discrete_states()), lift_(std::max(1, lift)), F_lo_(F_lo), F_hi_(std::max(F_hi, F_lo)) {
  for (int m : {5, 9, 17, 33}) {
    build(plant, T, m);
    if (nodes() < 2) return;
    // Last Chebyshev coefficient of the interpolant through the second-kind points x_j =
    // cos(j pi / (m-1)): c_(m-1) = (1/(m-1)) sum''_j (-1)^j f(x_j) (the double prime halves the
    // two end terms). For a function whose coefficients decay geometrically (E(F) is entire)
    // the interpolation error is about |c_m| < |c_(m-1)|. Relative to the largest entry.
    error_estimate_ = 0;
    for (Eigen::MatrixXd Node::*map : {&Node::single, &Node::top, &Node::out}) {
      const Eigen::MatrixXd& first = nodes_[0].*map;
      Eigen::MatrixXd last = Eigen::MatrixXd::Zero(first.rows(), first.cols());
      double scale = 0;
      for (int j = 0; j < m; ++j) {
        const double end = (j == 0 || j == m - 1) ? 0.5 : 1.0;
        last += ((j % 2 ? -1.0 : 1.0) * end / (m - 1)) * (nodes_[j].*map);
        scale = std::max(scale, (nodes_[j].*map).cwiseAbs().maxCoeff());
      }
      error_estimate_ = std::max(error_estimate_, last.cwiseAbs().maxCoeff() / scale);
    }
    if (error_estimate_ <= tolerance) return;
  }
  throw numerics::NumericalFailure("the plant interpolation in F does not converge (last Chebyshev coefficient " +
                           std::to_string(error_estimate_) + " relative with 33 nodes)");
}

void DiscretePlantFamily::build(const PlanarPlant& plant, double T, int m) {
  if (F_hi_ == F_lo_) m = 1;
  const int n = states_;
  // Previous level (k = (m + 1) / 2 points): its node i is the new node 2 i.
  std::vector<double> old_loads = std::move(loads_);
  std::vector<Node> old_nodes = std::move(nodes_);
  const bool nested = m > 1 && 2 * static_cast<int>(old_loads.size()) - 1 == m;
  loads_.assign(m, 0.0);
  weights_.assign(m, 0.0);
  nodes_.assign(m, Node{});
  for (int j = 0; j < m; ++j) {
    weights_[j] = (j % 2 ? -1.0 : 1.0) * ((j == 0 || j == m - 1) ? 0.5 : 1.0);
    if (nested && j % 2 == 0) {
      loads_[j] = old_loads[j / 2];
      nodes_[j] = std::move(old_nodes[j / 2]);
      continue;
    }
    // x_j = cos(j pi / (m-1)) from F_hi (j = 0) to F_lo (j = m-1); both ends exact.
    loads_[j] = m == 1 ? F_lo_
                : j == 0 ? F_hi_
                : j == m - 1 ? F_lo_
                             : 0.5 * (F_lo_ + F_hi_) + 0.5 * (F_hi_ - F_lo_) * std::cos(j * std::numbers::pi / (m - 1));
    const DiscretePlant d = discretize_exact(plant, loads_[j], T);
    Node& node = nodes_[j];
    node.single.resize(n, n + 3);
    node.single << d.E, d.G;
    LiftedPlant b = lift_plant(d.E, d.G, plant.discrete_outputs(), lift_);
    node.top = std::move(b.top);
    node.out = std::move(b.out);
  }
}

std::vector<double> DiscretePlantFamily::barycentric(double F, int& exact_node) const {
  F = std::clamp(F, F_lo_, F_hi_);
  const size_t m = loads_.size();
  std::vector<double> c(m);
  double sum = 0;
  exact_node = -1;
  for (size_t j = 0; j < m; ++j) {
    const double d = F - loads_[j];
    c[j] = weights_[j] / d;
    // At a node, or so close that w / d overflows (F one denormal away from the node F_lo = 0).
    if (d == 0.0 || !std::isfinite(c[j])) {
      exact_node = static_cast<int>(j);
      return c;
    }
    sum += c[j];
  }
  for (double& v : c) v /= sum;
  return c;
}

void DiscretePlantFamily::combine(const std::vector<double>& c, Eigen::MatrixXd Node::*map,
                                  Eigen::MatrixXd& out) const {
  // One pass over all nodes, AVX where the CPU has it, the same bits on every path
  // (numerics/weighted_sum.h).
  const Eigen::MatrixXd& first = nodes_[0].*map;
  out.resize(first.rows(), first.cols());
  std::vector<const double*> terms(c.size());
  for (size_t j = 0; j < c.size(); ++j) terms[j] = (nodes_[j].*map).data();
  weighted_sum(c.data(), terms.data(), static_cast<int>(c.size()), static_cast<std::size_t>(first.size()),
               out.data());
}

void DiscretePlantFamily::evaluate(double F, Eigen::MatrixXd& EG) const {
  int exact = -1;
  const std::vector<double> c = barycentric(F, exact);
  if (exact >= 0) {
    EG = nodes_[exact].single;
    return;
  }
  combine(c, &Node::single, EG);
}

void DiscretePlantFamily::evaluate_lifted(double F, LiftedPlant& block) const { evaluate_lifted(&F, 1, &block); }

void DiscretePlantFamily::evaluate_lifted(const double* loads, int count, LiftedPlant* blocks) const {
  const int m = nodes();
  std::vector<double> weights;  // [pending x m]
  std::vector<LiftedPlant*> pending;
  for (int k = 0; k < count; ++k) {
    int exact = -1;
    const std::vector<double> c = barycentric(loads[k], exact);
    LiftedPlant& block = blocks[k];
    block.lift = lift_;
    if (exact >= 0) {
      block.top = nodes_[exact].top;
      block.out = nodes_[exact].out;
      continue;
    }
    weights.insert(weights.end(), c.begin(), c.end());
    pending.push_back(&block);
  }
  if (pending.empty()) return;
  for (auto [map, field] : {std::pair{&Node::top, &LiftedPlant::top}, std::pair{&Node::out, &LiftedPlant::out}}) {
    const Eigen::MatrixXd& first = nodes_[0].*map;
    std::vector<const double*> terms(m);
    for (int j = 0; j < m; ++j) terms[j] = (nodes_[j].*map).data();
    std::vector<double*> outs;
    for (LiftedPlant* b : pending) {
      (b->*field).resize(first.rows(), first.cols());
      outs.push_back((b->*field).data());
    }
    weighted_sums(weights.data(), static_cast<int>(pending.size()), terms.data(), m,
                  static_cast<std::size_t>(first.size()), outs.data());
  }
}

}  // namespace buckle::simulate
