// Tests of the plane-by-plane CARE (engine/control/plane_care.h): the partition is found for the
// buckling controller's CARE and refused for any coupling, and the plane-by-plane solution is
// the whole problem's (solve_care on the coupled [24 x 24] Hamiltonian) up to rounding, on the
// paper model at every default design load, with unequal plane weights and an asymmetric plant.

#include "engine/control/plane_care.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <iostream>
#include <string>
#include <vector>

#include "engine/control/integral_lqr.h"
#include "tests/control/control_test_support.h"

namespace buckle::control {
namespace {

using Eigen::MatrixXd;
using test_support::paper_plant;
using test_support::unloaded_reduced;

struct Problem {
  MatrixXd A, B, Q, R;
};

Problem paper_problem(double F, const ControllerParameters& p = {}) {
  const AugmentedSystem s = augment(unloaded_reduced(), F);
  return {s.A, s.B, state_weight_matrix(p.q), input_weight_matrix(p.r)};
}

// max_j ||X_j - Y_j|| / ||Y_j|| over the columns j (entries of a gain span many decades).
double column_relative_difference(const MatrixXd& X, const MatrixXd& Y) {
  double worst = 0.0;
  for (Eigen::Index j = 0; j < Y.cols(); ++j) {
    const double scale = Y.col(j).norm();
    if (scale > 0.0) worst = std::max(worst, (X.col(j) - Y.col(j)).norm() / scale);
  }
  return worst;
}

// max over the entries z of a of min over b of |z - w| / |w|: every pole of a has one in b.
double nearest_relative_distance(const Eigen::VectorXcd& a, const Eigen::VectorXcd& b) {
  double worst = 0.0;
  for (Eigen::Index i = 0; i < a.size(); ++i) {
    double nearest = INFINITY;
    for (Eigen::Index j = 0; j < b.size(); ++j) nearest = std::min(nearest, std::abs(a(i) - b(j)) / std::abs(b(j)));
    worst = std::max(worst, nearest);
  }
  return worst;
}

TEST(PlaneCare, PartitionOfTheControllersCare) {
  const Problem s = paper_problem(2000.0);
  const auto p = plane_partition(s.A, s.B, s.Q, s.R);
  ASSERT_TRUE(p.has_value());
  EXPECT_EQ(p->states[0], (std::vector<Eigen::Index>{0, 2, 4, 6, 8, 10}));
  EXPECT_EQ(p->states[1], (std::vector<Eigen::Index>{1, 3, 5, 7, 9, 11}));
  EXPECT_EQ(p->inputs[0], (std::vector<Eigen::Index>{0, 2}));  // F_y at both supports
  EXPECT_EQ(p->inputs[1], (std::vector<Eigen::Index>{1, 3}));
  for (Eigen::Index i = 0; i < 4; ++i) EXPECT_EQ(i % 2, test_support::plane_of_input(static_cast<int>(i)));
  // kind = lqr: the leading 8 states
  const auto p8 = plane_partition(s.A.topLeftCorner(8, 8), s.B.topRows(8), s.Q.topLeftCorner(8, 8), s.R);
  ASSERT_TRUE(p8.has_value());
  EXPECT_EQ(p8->states[1], (std::vector<Eigen::Index>{1, 3, 5, 7}));
}

// A single non-zero entry between the planes anywhere, an input acting on both planes or on
// none, a plane without input, or an odd state count: no partition, and solve_care_by_plane
// is then exactly solve_care.
TEST(PlaneCare, AnyCouplingIsDetected) {
  const Problem s = paper_problem(2000.0);
  std::vector<std::pair<std::string, Problem>> coupled;
  Problem x = s;
  x.A(3, 2) = 1e-300;
  coupled.push_back({"A z<-y", x});
  x = s;
  x.A(10, 1) = -1.0;
  coupled.push_back({"A y<-z", x});
  x = s;
  x.Q(0, 1) = x.Q(1, 0) = 1e-3;
  coupled.push_back({"Q", x});
  x = s;
  x.R(0, 1) = x.R(1, 0) = 0.1;
  coupled.push_back({"R", x});
  x = s;
  x.B(5, 0) = 1.0;  // F_y1 also acting on a z rate
  coupled.push_back({"B on both planes", x});
  x = s;
  x.B.col(3).setZero();  // an input acting on neither plane
  coupled.push_back({"B on neither plane", x});
  x = s;
  x.B.col(1) = x.B.col(0);
  x.B.col(3) = x.B.col(2);  // every input on y
  coupled.push_back({"no z input", x});
  for (const auto& [what, c] : coupled) {
    SCOPED_TRACE(what);
    EXPECT_FALSE(plane_partition(c.A, c.B, c.Q, c.R).has_value());
    const CareResult whole = solve_care(c.A, c.B, c.Q, c.R);
    const CareResult split = solve_care_by_plane(c.A, c.B, c.Q, c.R);
    EXPECT_EQ(split.status, whole.status);
    EXPECT_EQ(split.message, whole.message);
    EXPECT_TRUE(split.K == whole.K);
  }
  EXPECT_FALSE(plane_partition(s.A.topLeftCorner(11, 11), s.B.topRows(11), s.Q.topLeftCorner(11, 11), s.R));
}

// The plane-by-plane solution is the whole problem's: K and P to 1e-10 (column-relative), both
// residuals at rounding level, the same closed-loop poles (to 1e-9 of their modulus), and
// P, K exactly block diagonal. Default weights, unequal y/z weights, kind = lqr (8 states),
// and an asymmetric plant (the z plane's first modal stiffness 10 % higher, as a stiffness
// tolerance would make it), at every default design load (3500 N is above F_cr,reduced).
TEST(PlaneCare, EqualsTheWholeProblemsSolution) {
  ControllerParameters unequal;
  unequal.q.q1_z = 3e11;
  unequal.q.integral_q1_z = 5e15;
  unequal.r.r_2 = 2.0;
  const ControllerParameters defaults;
  double worst_K = 0.0, worst_P = 0.0, worst_res = 0.0, worst_pole = 0.0;
  for (int variant = 0; variant < 4; ++variant) {
    for (const double F : defaults.schedule.design_loads_N) {
      SCOPED_TRACE("variant " + std::to_string(variant) + ", F = " + std::to_string(F));
      Problem s = paper_problem(F, variant == 1 ? unequal : defaults);
      if (variant == 2) {  // lqr: drop the integrals
        s.A = MatrixXd(s.A.topLeftCorner(8, 8));
        s.B = MatrixXd(s.B.topRows(8));
        s.Q = MatrixXd(s.Q.topLeftCorner(8, 8));
      }
      if (variant == 3) s.A(5, 1) *= 1.1;  // d(q1z_dot)/dt on q1z: z stiffness of mode 1
      ASSERT_TRUE(plane_partition(s.A, s.B, s.Q, s.R).has_value());
      const CareResult whole = solve_care(s.A, s.B, s.Q, s.R);
      const CareResult split = solve_care_by_plane(s.A, s.B, s.Q, s.R);
      ASSERT_EQ(whole.status, CareStatus::ok) << whole.message;
      ASSERT_EQ(split.status, CareStatus::ok) << split.message;
      const double dK = column_relative_difference(split.K, whole.K);
      const double dP = column_relative_difference(split.P, whole.P);
      EXPECT_LT(dK, 1e-10);
      EXPECT_LT(dP, 1e-10);
      EXPECT_LT(split.relative_residual, 1e-13);
      EXPECT_NEAR(split.relative_residual, care_relative_residual(s.A, s.B, s.Q, s.R, split.P), 0.0);
      for (Eigen::Index i = 0; i < split.P.rows(); ++i)
        for (Eigen::Index j = 0; j < split.P.cols(); ++j)
          if ((i + j) % 2 != 0) {
            EXPECT_EQ(split.P(i, j), 0.0);
          }
      for (Eigen::Index i = 0; i < split.K.rows(); ++i)
        for (Eigen::Index j = 0; j < split.K.cols(); ++j)
          if ((i + j) % 2 != 0) {
            EXPECT_EQ(split.K(i, j), 0.0);
          }
      ASSERT_EQ(split.closed_loop_poles.size(), whole.closed_loop_poles.size());
      const double d = std::max(nearest_relative_distance(split.closed_loop_poles, whole.closed_loop_poles),
                                nearest_relative_distance(whole.closed_loop_poles, split.closed_loop_poles));
      EXPECT_LT(d, 1e-9);
      worst_pole = std::max(worst_pole, d);
      EXPECT_LE(split.stability_margin, 1.0);
      EXPECT_GT(split.axis_clearance, CareOptions{}.axis_factor);
      worst_K = std::max(worst_K, dK);
      worst_P = std::max(worst_P, dP);
      worst_res = std::max(worst_res, split.relative_residual);
    }
  }
  std::cout << "[ info ] plane-by-plane vs whole CARE: K " << worst_K << ", P " << worst_P
            << " (column-relative), poles " << worst_pole << ", worst residual " << worst_res << "\n";
}

// With bit-identical plane data (the symmetric paper model, equal weights) the z plane's
// solution is the y plane's, exactly.
TEST(PlaneCare, IdenticalPlanesGiveIdenticalGains) {
  const Problem s = paper_problem(3000.0);
  const auto p = plane_partition(s.A, s.B, s.Q, s.R);
  ASSERT_TRUE(p.has_value());
  bool identical = true;
  for (size_t i = 0; i < 6; ++i)
    for (size_t j = 0; j < 6; ++j)
      identical = identical && s.A(p->states[0][i], p->states[0][j]) == s.A(p->states[1][i], p->states[1][j]);
  const CareResult r = solve_care_by_plane(s.A, s.B, s.Q, s.R);
  ASSERT_EQ(r.status, CareStatus::ok) << r.message;
  std::cout << "[ info ] y and z blocks of A(3000 N) bit-identical: " << (identical ? "yes" : "no") << "\n";
  if (identical) {
    for (Eigen::Index i = 0; i < 4; i += 2)
      for (Eigen::Index j = 0; j < 12; j += 2) EXPECT_EQ(r.K(i, j), r.K(i + 1, j + 1)) << i << "," << j;
  }
}

// A plane that cannot be stabilised fails the whole design, and the message names the plane:
// above F_cr (3500 N) with mode 1 of the z plane unreachable (its rows of B zeroed; mode 2's
// stay, so the inputs still act on the z plane and the problem still decouples).
TEST(PlaneCare, AFailingPlaneIsNamed) {
  Problem s = paper_problem(3500.0);
  s.B.row(4 + 1).setZero();  // d(q1z_dot)/dt
  ASSERT_TRUE(plane_partition(s.A, s.B, s.Q, s.R).has_value());
  const CareResult r = solve_care_by_plane(s.A, s.B, s.Q, s.R);
  EXPECT_EQ(r.status, CareStatus::not_stabilizable);
  EXPECT_EQ(r.message.rfind("z plane: ", 0), 0u) << r.message;
  EXPECT_EQ(r.K.size(), 0);
  EXPECT_EQ(r.P.size(), 0);
  const CareResult whole = solve_care(s.A, s.B, s.Q, s.R);
  EXPECT_EQ(whole.status, CareStatus::not_stabilizable);
}

}  // namespace
}  // namespace buckle::control
