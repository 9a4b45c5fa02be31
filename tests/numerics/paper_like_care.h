#pragma once
// The paper-like 12-state integral-LQR design problem shared by tests/numerics/care_test.cc and
// bench/care_bench.cc, identical to paper_like() in tests/control/octave/care_reference.m:
// modal coordinates [q1y q1z q2y q2z] at 200 / 557 Hz, modal damping 2 zeta omega
// (zeta = 0.015 / 0.0045), geometric stiffness with the first mode buckling at 3206 N, 4
// integral states; Q = diag(1e10 1e10 1e8 1e8, 1 1 1 1, 1e12 1e12 1e10 1e10), R = I.

#include <Eigen/Dense>
#include <cmath>

namespace buckle::control::test_support {

struct CareProblem {
  Eigen::MatrixXd A, B, Q, R;  // A [12 x 12], B [12 x 4], Q [12 x 12], R [4 x 4]
};

// At axial load F_N [N].
inline CareProblem paper_like_care(double F_N) {
  using Eigen::MatrixXd;
  using Eigen::VectorXd;
  const double w1s = 1.586e6, w2s = 1.227e7;
  const double d1 = 2 * 0.015 * std::sqrt(w1s), d2 = 2 * 0.0045 * std::sqrt(w2s);
  const double kg1 = w1s / 3206, kg2 = w2s / 12000, c = 40;
  MatrixXd Kg(4, 4);
  Kg << kg1, 0, c, 0, 0, kg1, 0, c, c, 0, kg2, 0, 0, c, 0, kg2;
  const VectorXd omega_squared = (VectorXd(4) << w1s, w1s, w2s, w2s).finished();
  const VectorXd damping = (VectorXd(4) << d1, d1, d2, d2).finished();
  CareProblem s;
  s.A = MatrixXd::Zero(12, 12);
  s.A.block(0, 4, 4, 4).setIdentity();
  s.A.block(4, 0, 4, 4) = -MatrixXd(omega_squared.asDiagonal()) + F_N * Kg;
  s.A.block(4, 4, 4, 4) = -MatrixXd(damping.asDiagonal());
  s.A.block(8, 0, 4, 4).setIdentity();
  MatrixXd Bq(4, 4);
  Bq << 0.14, -0.12, 0, 0, 0, 0, 0.13, -0.11, 0.06, 0.09, 0, 0, 0, 0, 0.08, 0.07;
  s.B = MatrixXd::Zero(12, 4);
  s.B.block(4, 0, 4, 4) = Bq;
  s.Q = MatrixXd::Zero(12, 12);
  s.Q.diagonal() << 1e10, 1e10, 1e8, 1e8, 1, 1, 1, 1, 1e12, 1e12, 1e10, 1e10;
  s.R = MatrixXd::Identity(4, 4);
  return s;
}

}  // namespace buckle::control::test_support
