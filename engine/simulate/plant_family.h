#pragma once
// Exact ZOH discretisations [E(F) G(F)] of a planar plant for every load F in [F_lo, F_hi],
// by polynomial interpolation in F through Chebyshev points.
//
// Why this is accurate: E(F) = expm((A0 + F A1) T) is an entire function of F, and over the
// loads of a ramp it varies slowly (each mode's phase per sample changes by well under a radian
// between 0 and F_end), so its Chebyshev interpolant converges geometrically in the number of
// nodes m. The family is built with m = 6 nodes and checked against direct expm at F_hi (where
// the interpolation error of Chebyshev points peaks); m is doubled until the relative error max|dEG| / max|EG| is below `tolerance`
// (default 1e-10). For Table 1 on 0-4000 N, m = 6 reaches the ~5e-11 floor of expm itself.
//
// Why it is needed: one expm of the 140-state plane costs ~10 ms; a ramp with the load frozen
// per 5 N segment has 800 segments, while evaluating the interpolant costs m axpys of
// [n x (n+3)] (~30 us). Plants that only depend on the truth model, T and the load interval
// can be shared between samples (see simulate/plant_cache.h).
//
// Evaluation: barycentric Lagrange formula for Chebyshev points of the first kind
// (Berrut & Trefethen 2004), weights w_j = (-1)^j sin((2j+1) pi / (2m)).

#include <Eigen/Dense>
#include <vector>

#include "engine/simulate/planar_plant.h"

namespace buckle::simulate {

class DiscretePlantFamily {
 public:
  DiscretePlantFamily(const PlanarPlant& plant, double T_s, double F_lo_N, double F_hi_N,
                      double tolerance = 1e-10);

  // [E G] at load F (clamped to [F_lo, F_hi]); EG must be sized [n x (n + 3)].
  void evaluate(double axial_load_N, Eigen::MatrixXd& EG) const;

  int nodes() const { return static_cast<int>(loads_.size()); }
  double error_estimate() const { return error_estimate_; }
  int states() const { return states_; }
  double lo() const { return F_lo_; }
  double hi() const { return F_hi_; }

 private:
  void build(const PlanarPlant& plant, double T, int m);
  double check(const PlanarPlant& plant, double T) const;

  int states_ = 0;
  double F_lo_ = 0, F_hi_ = 0;
  std::vector<double> loads_;
  std::vector<double> weights_;
  std::vector<Eigen::MatrixXd> values_;  // [E G] at each node
  double error_estimate_ = 0;
};

}  // namespace buckle::simulate
