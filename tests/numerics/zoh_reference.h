#pragma once
// The oracle of the zero-order-hold tests (tests/numerics/zoh_exponential_test.cc and the paper
// plant's in tests/simulate/planar_plant_test.cc): [E G] = top rows of expm([A B; 0 0] T) by Eigen's
// MatrixFunctions in long double (64-bit significand, 11 bits more than double; Higham 2005,
// its own squaring count, no block or row structure), whose own error is ~2^-11 of a double
// computation's, so a comparison measures the double computation's error.

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cstdio>
#include <unsupported/Eigen/MatrixFunctions>

#include "engine/numerics/zoh_exponential.h"

namespace buckle::test {

using MatrixXld = Eigen::Matrix<long double, Eigen::Dynamic, Eigen::Dynamic>;

// [E G] in long double: Eigen's expm of [A B; 0 0] T.
inline Eigen::MatrixXd reference_EG(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, double T) {
  const Eigen::Index n = A.rows(), m = B.cols();
  MatrixXld Z = MatrixXld::Zero(n + m, n + m);
  Z.topLeftCorner(n, n) = A.cast<long double>() * static_cast<long double>(T);
  Z.topRightCorner(n, m) = B.cast<long double>() * static_cast<long double>(T);
  const MatrixXld e = Z.exp();
  return e.topRows(n).cast<double>();
}

// Largest entry error of each block, relative to that block's largest entry.
inline void expect_close(const simulate::ZeroOrderHold& z, const Eigen::MatrixXd& reference, double tolerance,
                         const char* what) {
  const Eigen::Index n = z.E.rows(), m = z.G.cols();
  const Eigen::MatrixXd rE = reference.leftCols(n), rG = reference.rightCols(m);
  const double eE = (z.E - rE).cwiseAbs().maxCoeff() / rE.cwiseAbs().maxCoeff();
  EXPECT_LE(eE, tolerance) << what << ": E";
  double eG = 0;
  if (m > 0 && rG.cwiseAbs().maxCoeff() > 0) {
    eG = (z.G - rG).cwiseAbs().maxCoeff() / rG.cwiseAbs().maxCoeff();
    EXPECT_LE(eG, tolerance) << what << ": G";
  }
  std::printf("%s: relative error E %.2e, G %.2e\n", what, eE, eG);
}

}  // namespace buckle::test
