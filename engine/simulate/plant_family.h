#pragma once
// Exact ZOH discretisations of a planar plant for every load F in [F_lo, F_hi], by polynomial
// interpolation in F through Chebyshev points, in two forms:
//
//   single step   x[k+1] = E x[k] + G w[k]                      [E G]: n x (n + 3)
//   lifted block  of S samples (the simulation's inner loop):
//                 x[k+S] = E^S x[k] + sum_i E^(S-1-i) G w[k+i]                top: n x (n + 3S)
//                 o[k+i] = C E^i x[k] + sum_(l<i) C E^(i-1-l) G w[k+l]        out: 3S x (n + 3S)
//   with w = (u_A, u_B, f_imp) held over each sample and o = C x the three outputs (strains at
//   both gauges, midspan deflection). The controller needs only o[k+i] at each sample, so the
//   full state is advanced once per block: n^2 / S + 6 n multiply-adds per sample instead of
//   n^2 (the same linear maps, re-associated; exact up to rounding).
//
// Why interpolation is accurate: E(F) = expm((A0 + F A1) T) is an entire function of F that
// varies slowly over a ramp's loads (each mode's phase per sample changes by well under a
// radian between 0 and F_end), so its Chebyshev interpolant converges geometrically in the
// number of nodes m. The nodes are Chebyshev points of the second kind (Chebyshev-Lobatto,
// both ends of the interval included), which nest: the m = 2k - 1 points contain the k points,
// so refining m = 5, 9, 17, 33 computes only the new nodes (5, 9, 17 expms in all; why not
// Chebyshev points of the first kind: they do not nest, and 5 -> 9 -> 17 would cost 5 + 8 + 12).
// The size of the last Chebyshev coefficient c_(m-1) (relative to the largest entry of the map)
// estimates the interpolation error from above; m grows until it is <= tolerance (default 1e-7) for every
// map the family hands out (single step and both lifted blocks: E^S varies up to S times
// faster in F than E and decides m; Table 1 on 0-5000 N with S = 10 needs 9 nodes, the single
// step alone 5). Tests compare against direct expm over the interval. A relative error of 1e-7
// in E perturbs the frozen-load loop far less than a 1e-3 N change of load. For the ramp, what
// matters is also how the error varies along F: this interpolant's error is smooth over the
// whole interval and moves no ramp F_max of 300 Monte Carlo samples by more than 0.05 N
// (against tolerance 1e-10). Why not a piecewise re-interpolation at lower degree (faster per
// segment): its errors of only 1e-10 to 1e-8 change from piece to piece and move single samples
// by up to 49 N (README "How exact a ramp F_max is"; tests/evaluation/sample_evaluation_test.cc).
//
// Why it is needed: one exact ZOH map of a 140-state plane is a 143 x 143 matrix exponential
// (numerics/zoh_exponential.h) plus its lifting; a ramp with the load frozen per 5 N segment has ~900
// segments, while evaluating the interpolant costs one pass over the m nodes' maps (shared by
// four segments in the ramp loop: the batched evaluate_lifted). README, Performance, has the
// times.
// Families depend only on the truth model, T, S and the load interval and are shared between
// samples that share them (evaluation/sample_evaluation.h, PlantCache).
//
// Evaluation: barycentric Lagrange formula for Chebyshev points of the second kind
// (Berrut & Trefethen 2004, eq. 5.4), weights w_j = (-1)^j, halved at both ends; a load that
// equals a node returns the node's maps unchanged.

#include <Eigen/Dense>
#include <vector>

#include "engine/simulate/planar_plant.h"

namespace buckle::simulate {

struct LiftedPlant {
  int lift = 1;            // S
  Eigen::MatrixXd top;     // [n x (n + 3S)]
  Eigen::MatrixXd out;     // [3S x (n + 3S)], block lower triangular in the input columns
};

class DiscretePlantFamily {
 public:
  DiscretePlantFamily(const PlanarPlant& plant, double T_s, int lift, double F_lo_N, double F_hi_N,
                      double tolerance = 1e-7);

  // [E G] at load F (clamped to [F_lo, F_hi]); EG is resized to [n x (n + 3)].
  void evaluate(double axial_load_N, Eigen::MatrixXd& EG) const;
  // The lifted block maps at load F (clamped).
  void evaluate_lifted(double axial_load_N, LiftedPlant& block) const;
  // The same at `count` loads in one pass over the nodes' maps (weighted_sums in
  // numerics/weighted_sum.h): each block bit-identical to evaluate_lifted at its load.
  void evaluate_lifted(const double* axial_loads_N, int count, LiftedPlant* blocks) const;

  int nodes() const { return static_cast<int>(loads_.size()); }
  const std::vector<double>& node_loads() const { return loads_; }  // F_hi first, F_lo last
  int lift() const { return lift_; }
  double error_estimate() const { return error_estimate_; }
  int states() const { return states_; }
  double lo() const { return F_lo_; }
  double hi() const { return F_hi_; }

 private:
  struct Node {
    Eigen::MatrixXd single, top, out;
  };
  // Nodes for m points; the nodes of the previous (nested) m are kept, only new ones computed.
  void build(const PlanarPlant& plant, double T, int m);
  std::vector<double> barycentric(double F, int& exact_node) const;
  // out = sum_j c_j (node_j.*map).
  void combine(const std::vector<double>& c, Eigen::MatrixXd Node::*map, Eigen::MatrixXd& out) const;

  int states_ = 0, lift_ = 1;
  double F_lo_ = 0, F_hi_ = 0;
  std::vector<double> loads_, weights_;
  std::vector<Node> nodes_;
  double error_estimate_ = 0;
};

// The lifted maps of one block built directly from [E G] and the output matrix C [3 x n]:
// E^S by binary powering, E^i G and C E^i by doubling (each step one product with the next
// power), the Markov blocks C E^j G from the stacked C E^j.
LiftedPlant lift_plant(const Eigen::MatrixXd& E, const Eigen::MatrixXd& G, const Eigen::MatrixXd& C, int lift);

}  // namespace buckle::simulate
