#include "engine/simulate/plant_family.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace buckle::simulate {

LiftedPlant lift_plant(const Eigen::MatrixXd& E, const Eigen::MatrixXd& G, const Eigen::MatrixXd& C, int S) {
  const int n = static_cast<int>(E.rows());
  LiftedPlant b;
  b.lift = S;
  b.top.setZero(n, n + 3 * S);
  b.out.setZero(3 * S, n + 3 * S);
  // E^S by binary powering.
  Eigen::MatrixXd power = Eigen::MatrixXd::Identity(n, n), base = E;
  for (int e = S; e > 0; e >>= 1) {
    if (e & 1) power = power * base;
    if (e > 1) base = base * base;
  }
  b.top.leftCols(n) = power;
  // Column blocks E^(S-1-i) G, from i = S-1 (G) downwards.
  Eigen::MatrixXd W = G;
  for (int i = S - 1; i >= 0; --i) {
    b.top.middleCols(n + 3 * i, 3) = W;
    if (i > 0) W = E * W;
  }
  // Row blocks C E^i and the Markov blocks C E^(i-1-l) G.
  Eigen::MatrixXd CE = C;
  std::vector<Eigen::MatrixXd> markov;  // markov[j] = C E^j G
  for (int i = 0; i < S; ++i) {
    b.out.middleRows(3 * i, 3).leftCols(n) = CE;
    markov.push_back(CE * G);
    CE = CE * E;
  }
  for (int i = 1; i < S; ++i)
    for (int l = 0; l < i; ++l) b.out.block(3 * i, n + 3 * l, 3, 3) = markov[i - 1 - l];
  return b;
}

DiscretePlantFamily::DiscretePlantFamily(const PlanarPlant& plant, double T, int lift, double F_lo,
                                         double F_hi, double tolerance)
    : states_(plant.states), lift_(std::max(1, lift)), F_lo_(F_lo), F_hi_(std::max(F_hi, F_lo)) {
  for (int m : {5, 8, 12, 16, 24}) {
    build(plant, T, m);
    if (nodes() < 2) return;
    // The last Chebyshev coefficient c_(m-1) = (2/m) sum_j f(x_j) cos((m-1) theta_j) bounds the
    // interpolation error of a function whose coefficients decay geometrically (E(F) is entire):
    // the error is about |c_m| < |c_(m-1)|. Relative to the largest entry of [E G].
    // Every map the family hands out is checked: the single step and both lifted blocks, whose
    // entries (E^S, C E^i, ...) vary up to S times faster in F than E and need more nodes.
    error_estimate_ = 0;
    for (Eigen::MatrixXd Node::*map : {&Node::single, &Node::top, &Node::out}) {
      const Eigen::MatrixXd& first = nodes_[0].*map;
      Eigen::MatrixXd last = Eigen::MatrixXd::Zero(first.rows(), first.cols());
      double scale = 0;
      for (int j = 0; j < m; ++j) {
        const double theta = (2.0 * j + 1.0) * std::numbers::pi / (2.0 * m);
        last += (2.0 / m) * std::cos((m - 1) * theta) * (nodes_[j].*map);
        scale = std::max(scale, (nodes_[j].*map).cwiseAbs().maxCoeff());
      }
      error_estimate_ = std::max(error_estimate_, last.cwiseAbs().maxCoeff() / scale);
    }
    if (error_estimate_ <= tolerance) return;
  }
  throw std::runtime_error("the plant interpolation in F does not converge (last Chebyshev coefficient " +
                           std::to_string(error_estimate_) + " relative with 24 nodes)");
}

void DiscretePlantFamily::build(const PlanarPlant& plant, double T, int m) {
  loads_.clear();
  weights_.clear();
  nodes_.clear();
  if (F_hi_ == F_lo_) m = 1;
  const int n = states_;
  for (int j = 0; j < m; ++j) {
    const double x = std::cos((2.0 * j + 1.0) * std::numbers::pi / (2.0 * m));
    loads_.push_back(0.5 * (F_lo_ + F_hi_) + 0.5 * (F_hi_ - F_lo_) * x);
    weights_.push_back((j % 2 ? -1.0 : 1.0) * std::sin((2.0 * j + 1.0) * std::numbers::pi / (2.0 * m)));
    const DiscretePlant d = discretize_exact(plant, loads_.back(), T);
    Node node;
    node.single.resize(n, n + 3);
    node.single << d.E, d.G;
    LiftedPlant b = lift_plant(d.E, d.G, plant.C_out, lift_);
    node.top = std::move(b.top);
    node.out = std::move(b.out);
    nodes_.push_back(std::move(node));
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
    if (d == 0.0) {
      exact_node = static_cast<int>(j);
      return c;
    }
    c[j] = weights_[j] / d;
    sum += c[j];
  }
  for (double& v : c) v /= sum;
  return c;
}

void DiscretePlantFamily::evaluate(double F, Eigen::MatrixXd& EG) const {
  int exact = -1;
  const std::vector<double> c = barycentric(F, exact);
  if (exact >= 0) {
    EG = nodes_[exact].single;
    return;
  }
  EG.setZero(states_, states_ + 3);
  for (size_t j = 0; j < c.size(); ++j) EG.noalias() += c[j] * nodes_[j].single;
}

void DiscretePlantFamily::evaluate_lifted(double F, LiftedPlant& block) const {
  int exact = -1;
  const std::vector<double> c = barycentric(F, exact);
  block.lift = lift_;
  if (exact >= 0) {
    block.top = nodes_[exact].top;
    block.out = nodes_[exact].out;
    return;
  }
  block.top.setZero(nodes_[0].top.rows(), nodes_[0].top.cols());
  block.out.setZero(nodes_[0].out.rows(), nodes_[0].out.cols());
  for (size_t j = 0; j < c.size(); ++j) {
    block.top.noalias() += c[j] * nodes_[j].top;
    block.out.noalias() += c[j] * nodes_[j].out;
  }
}

}  // namespace buckle::simulate
