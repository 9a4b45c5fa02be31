#pragma once
// Parlett-Reinsch power-of-two balancing D^-1 X D (EISPACK balanc without permutations), so
// that Eigen's non-balancing eigenvalue solver is accurate on matrices whose entries span many
// orders of magnitude (the closed-loop matrices of the controller tests: 1 .. 1e7). An
// implementation independent of engine/numerics/dense_eigenvalues' balancing, for oracles.

#include <Eigen/Dense>
#include <cmath>

namespace buckle::test {

inline Eigen::MatrixXd balanced(Eigen::MatrixXd X) {
  for (bool changed = true; changed;) {
    changed = false;
    for (Eigen::Index i = 0; i < X.rows(); ++i) {
      double c = X.col(i).cwiseAbs().sum() - std::abs(X(i, i));
      double r = X.row(i).cwiseAbs().sum() - std::abs(X(i, i));
      if (c == 0.0 || r == 0.0) continue;
      const double s = c + r;
      double f = 1.0;
      while (c < r / 2) c *= 2, r /= 2, f *= 2;
      while (c >= r * 2) c /= 2, r *= 2, f /= 2;
      if (c + r < 0.95 * s) {
        X.col(i) *= f;
        X.row(i) /= f;
        changed = true;
      }
    }
  }
  return X;
}

}  // namespace buckle::test
