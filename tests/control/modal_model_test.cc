// Tests of the reduced modal model (engine/control/modal_model.h, paper eq. 9-15): the modal
// matrix Phi (order, mass normalisation, sign convention), the reduced matrices against an
// independent dense eigen-decomposition of the FE planes, the reduced critical load against a
// closed-form 2 x 2 computation, and the refusal of a basis load at or above F_cr.

#include "engine/control/modal_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <numbers>
#include <vector>

#include "engine/control/controller_parameters.h"
#include "engine/control/gain_schedule.h"
#include "engine/model/invalid_parameter.h"
#include "engine/model/modal_analysis.h"
#include "tests/control/control_test_support.h"
#include "tests/support/matrix_compare.h"

namespace buckle::control {
namespace {

using Eigen::MatrixXd;
using model::Dof;
using model::Plane;
using test_support::paper_plant;

// Largest |off-diagonal| of a square matrix.
double max_off_diagonal(const MatrixXd& X) {
  MatrixXd Y = X;
  Y.diagonal().setZero();
  return Y.cwiseAbs().maxCoeff();
}

// Reference omega_j^2 (j = 1, 2) of (K_e - F K_g, M) for one plane, independent of the sparse
// shift-invert Lanczos solver behind compute_modal_basis(): the eigenvectors of the dense
// solver of engine/model (Eigen's GeneralizedSelfAdjointEigenSolver on the full pencil) and
// their Rayleigh quotients. Not the dense eigenvalues themselves: the model is stiff
// (omega_max = 1.5e7 rad/s), and a dense solver's eigenvalues carry an absolute error of order
// eps omega_max^2 = 0.05 1/s^2 (observed 2e-4, i.e. 1.3e-10 relative on omega_1^2), while the
// Rayleigh quotient of its vector is accurate to the square of the vector's error
// (~(eps omega_max^2 / gap)^2) plus the rounding of the quotient itself (~1e-13 relative).
Eigen::Vector2d dense_omega_squared(const model::PlaneModel& plane, double F) {
  const model::PlaneModes m = model::plane_modes_dense(plane, F);
  const MatrixXd K = MatrixXd(plane.K_e) - F * MatrixXd(plane.K_g), M(plane.M);
  Eigen::Vector2d w2;
  for (int j = 0; j < 2; ++j) {
    const Eigen::VectorXd v = m.shapes.col(j);
    w2(j) = v.dot(K * v) / v.dot(M * v);
  }
  return w2;
}

// Phi^T M Phi = I: the diagonal to rounding (each column is divided by sqrt(phi^T M phi)), the
// zeros between mode 1 and mode 2 of a plane to 1e-10: that is the M-orthogonality of two
// computed eigenvectors, as good as the Lanczos solver's convergence (observed 1e-12 at
// F_b = 0, 6e-12 at F_b = 3100 N). Cross-plane entries exactly zero (no shared DOF).
void expect_mass_normalised(const MatrixXd& Phi, const MatrixXd& M) {
  const MatrixXd MtM = Phi.transpose() * M * Phi;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) {
      if (i == j) {
        EXPECT_NEAR(MtM(i, i), 1.0, 1e-14) << i;
      } else if (test_support::plane_of_state(i) != test_support::plane_of_state(j)) {
        EXPECT_EQ(MtM(i, j), 0.0) << i << "," << j;
      } else {
        EXPECT_NEAR(MtM(i, j), 0.0, 1e-10) << i << "," << j;
      }
    }
  MatrixXd off = MtM - MatrixXd::Identity(4, 4);
  std::cout << "[ info ] |Phi^T M Phi - I|_max = " << off.cwiseAbs().maxCoeff() << "\n";
}

// ---- Phi ----------------------------------------------------------------------------------

// Phi is [4N x 4] with columns (q1y, q1z, q2y, q2z) of eq. (11): y columns live on (v, phi_z)
// only and z columns on (w, phi_y) only (exactly zero elsewhere: the planes share no DOF),
// columns 0/1 are the first and 2/3 the second bending mode of their plane (checked through the
// Rayleigh quotient, which must equal the dense FE omega^2), and Phi^T M Phi = I.
TEST(ModalModel, PhiHasEq11OrderAndIsMassNormalised) {
  const DesignPlant& plant = *paper_plant();
  const ModalBasis basis = compute_modal_basis(plant, 0.0);
  const model::FeModel& fe = plant.fe;
  ASSERT_EQ(basis.Phi.rows(), 4 * fe.nodes);
  ASSERT_EQ(basis.Phi.cols(), 4);
  EXPECT_EQ(modal_index(0, Plane::y), 0);
  EXPECT_EQ(modal_index(0, Plane::z), 1);
  EXPECT_EQ(modal_index(1, Plane::y), 2);
  EXPECT_EQ(modal_index(1, Plane::z), 3);
  for (int c = 0; c < 4; ++c) {
    const bool y = test_support::plane_of_state(c) == 0;
    double own = 0.0;
    for (int node = 0; node < fe.nodes; ++node) {
      for (Dof d : {Dof::v, Dof::w, Dof::phi_y, Dof::phi_z}) {
        const bool y_dof = d == Dof::v || d == Dof::phi_z;
        const double x = basis.Phi(model::dof_index(node, d), c);
        if (y_dof != y) {
          EXPECT_EQ(x, 0.0) << "column " << c << " has an entry on the other plane, node " << node;
        } else {
          own = std::max(own, std::abs(x));
        }
      }
    }
    EXPECT_GT(own, 0.0) << "column " << c;
  }
  // Mode order: Rayleigh quotients phi^T K_e phi (phi^T M phi = 1) are omega_1^2, omega_2^2 of
  // the plane, to 1e-10 relative against the dense reference (observed ~1e-13; the modes are a
  // factor 7.7 apart in omega^2, so this pins the order).
  const MatrixXd Ke(fe.K_e), M(fe.M);
  const Eigen::Vector2d w2 = dense_omega_squared(plant.planes[0], 0.0);
  for (int c = 0; c < 4; ++c) {
    const double rq = basis.Phi.col(c).dot(Ke * basis.Phi.col(c));
    EXPECT_NEAR(rq, w2(c / 2), 1e-10 * w2(c / 2)) << "column " << c;
  }
  expect_mass_normalised(basis.Phi, M);
}

// Sign convention of modal_model.h: the lateral displacements of mode j on the beam nodes
// correlate positively with sin(j pi x / l_b). Recomputed here from Phi; and its consequences:
// mode 1 bows towards +y (+z) at midspan, mode 2 is positive at the quarter point next to A.
// The z plane has the same shapes (w = v, phi_y = -phi_z) bit for bit, since the symmetric
// model's plane matrices are bit-identical (StructuralModel::planes_identical).
TEST(ModalModel, SignConventionAndIdenticalPlanes) {
  const DesignPlant& plant = *paper_plant();
  const model::FeModel& fe = plant.fe;
  const double l_b = fe.parameters.beam_length_m;
  for (const double F_b : {0.0, 2500.0}) {
    SCOPED_TRACE("F_b = " + std::to_string(F_b));
    const ModalBasis basis = compute_modal_basis(plant, F_b);
    EXPECT_EQ(basis.load_N, F_b);
    for (Plane p : {Plane::y, Plane::z}) {
      const Dof lateral = p == Plane::y ? Dof::v : Dof::w;
      for (int j = 0; j < 2; ++j) {
        const int c = modal_index(j, p);
        double correlation = 0.0, norm = 0.0;
        for (int node = 1; node <= fe.nodes - 2; ++node) {
          const double s = std::sin((j + 1) * std::numbers::pi * fe.node_x_m[node] / l_b);
          correlation += basis.Phi(model::dof_index(node, lateral), c) * s;
          norm += std::abs(basis.Phi(model::dof_index(node, lateral), c) * s);
        }
        // Not just positive: the shapes are close to the sines (the correlation is most of
        // its upper bound sum |phi s|), so the sign cannot flip by rounding.
        EXPECT_GT(correlation, 0.9 * norm) << "mode " << j + 1 << ", plane " << static_cast<int>(p);
      }
      EXPECT_GT(basis.Phi(model::dof_index(fe.central_node, lateral), modal_index(0, p)), 0.0);
      const int quarter = 1 + (fe.nodes - 3) / 4;  // beam node at x = l_b / 4
      ASSERT_NEAR(fe.node_x_m[quarter], l_b / 4, 1e-12);
      EXPECT_GT(basis.Phi(model::dof_index(quarter, lateral), modal_index(1, p)), 0.0);
    }
    ASSERT_TRUE(plant.planes_identical);
    for (int j = 0; j < 2; ++j)
      for (int node = 0; node < fe.nodes; ++node) {
        EXPECT_EQ(basis.Phi(model::dof_index(node, Dof::w), modal_index(j, Plane::z)),
                  basis.Phi(model::dof_index(node, Dof::v), modal_index(j, Plane::y)));
        EXPECT_EQ(basis.Phi(model::dof_index(node, Dof::phi_y), modal_index(j, Plane::z)),
                  -basis.Phi(model::dof_index(node, Dof::phi_z), modal_index(j, Plane::y)));
      }
  }
}

// ---- reduced matrices ---------------------------------------------------------------------

// Unloaded basis: K~_e = diag(omega_1^2, omega_1^2, omega_2^2, omega_2^2) with the FE model's
// natural frequencies (dense reference above), to 1e-10 relative on the diagonal (observed
// ~1e-13) and 1e-10 of omega_2^2 off the diagonal (K-orthogonality of two computed
// eigenvectors, as for M; observed 6e-13). Every cross-plane entry of K~_e, K~_g, D~, B~ and C~ is
// exactly zero, and the y and z blocks are identical bit for bit.
TEST(ModalModel, UnloadedBasisReproducesTheFeFrequencies) {
  const DesignPlant& plant = *paper_plant();
  const ReducedModel r = reduce(plant, compute_modal_basis(plant, 0.0));
  EXPECT_EQ(r.basis_load_N, 0.0);
  const Eigen::Vector2d w2 = dense_omega_squared(plant.planes[0], 0.0);
  const Eigen::Vector2d w2z = dense_omega_squared(plant.planes[1], 0.0);
  EXPECT_EQ(w2, w2z) << "symmetric model: identical planes";
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(r.K_e(i, i), w2(i / 2), 1e-10 * w2(i / 2)) << i;
  EXPECT_LT(max_off_diagonal(r.K_e), 1e-10 * w2(1));
  std::cout << "[ info ] K~_e: omega_1 = " << std::sqrt(r.K_e(0, 0)) / (2 * std::numbers::pi)
            << " Hz, omega_2 = " << std::sqrt(r.K_e(2, 2)) / (2 * std::numbers::pi)
            << " Hz; max off-diagonal / omega_2^2 = " << max_off_diagonal(r.K_e) / w2(1) << "\n";
  // The same through the eigenvalues of the 4 x 4 matrix (what the reduced A(0) sees).
  Eigen::SelfAdjointEigenSolver<Matrix4> es(r.K_e);
  const Eigen::Vector4d expected(w2(0), w2(0), w2(1), w2(1));
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(es.eigenvalues()(i), expected(i), 1e-10 * expected(i));
  for (const Matrix4* X : {&r.K_e, &r.K_g, &r.D, &r.B_force, &r.C_strain}) {
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j) {
        if (test_support::plane_of_state(i) != test_support::plane_of_state(j)) {
          EXPECT_EQ((*X)(i, j), 0.0) << "cross-plane entry " << i << "," << j;
        }
        // y block (even indices) equals z block (odd indices).
        if (i % 2 == 0 && j % 2 == 0) {
          EXPECT_EQ((*X)(i, j), (*X)(i + 1, j + 1)) << i << "," << j;
        }
      }
  }
  EXPECT_GT(r.K_g(0, 0), 0.0);
  EXPECT_GT(r.D(0, 0), 0.0);
}

// A loaded basis diagonalises the loaded stiffness: K~_e - F_b K~_g = diag(omega_j(F_b)^2)
// with the loaded FE eigenvalues (dense solver), same tolerances as above, and Phi stays
// mass-normalised.
TEST(ModalModel, LoadedBasisDiagonalisesTheLoadedStiffness) {
  const DesignPlant& plant = *paper_plant();
  for (const double F_b : {1000.0, 2500.0, 3100.0}) {
    SCOPED_TRACE("F_b = " + std::to_string(F_b));
    const ModalBasis basis = compute_modal_basis(plant, F_b);
    const ReducedModel r = reduce(plant, basis);
    EXPECT_EQ(r.basis_load_N, F_b);
    const Matrix4 K = r.K_e - F_b * r.K_g;
    const Eigen::Vector2d w2 = dense_omega_squared(plant.planes[0], F_b);
    for (int i = 0; i < 4; ++i) EXPECT_NEAR(K(i, i), w2(i / 2), 1e-10 * w2(i / 2)) << i;
    EXPECT_LT(max_off_diagonal(K), 1e-10 * w2(1));
    // ... and the load term is a sizeable part of it (the test would be vacuous otherwise).
    EXPECT_GT(std::abs(r.K_e(0, 0) - w2(0)), 1e-3 * w2(0));
    expect_mass_normalised(basis.Phi, MatrixXd(plant.fe.M));
  }
}

// A_m, B_m, C_m of eq. (14) from the reduced matrices, and B~ = Phi^T B_0, C~ = C_0 Phi
// recomputed from the full FE matrices (reduce() works per plane in canonical coordinates, so
// this checks the plane mapping too; different summation order: 1e-13 of the largest entry).
TEST(ModalModel, StateSpaceMatricesOfEq14) {
  const DesignPlant& plant = *paper_plant();
  const ModalBasis basis = compute_modal_basis(plant, 0.0);
  const ReducedModel r = reduce(plant, basis);
  EXPECT_MATRIX_NEAR(MatrixXd(r.B_force), MatrixXd(basis.Phi.transpose() * plant.fe.B_0), 1e-13, 0.0);
  EXPECT_MATRIX_NEAR(MatrixXd(r.C_strain), MatrixXd(plant.fe.C_0 * basis.Phi), 1e-13, 0.0);
  const double F = 1234.5;
  const Matrix8 A = r.A(F);
  EXPECT_TRUE((A.topLeftCorner<4, 4>().isZero(0.0)));
  EXPECT_TRUE((A.topRightCorner<4, 4>() == Matrix4::Identity()));
  EXPECT_TRUE((A.bottomLeftCorner<4, 4>() == Matrix4(-(r.K_e - F * r.K_g))));
  EXPECT_TRUE((A.bottomRightCorner<4, 4>() == Matrix4(-r.D)));
  const Matrix84 B = r.B();
  EXPECT_TRUE((B.topRows<4>().isZero(0.0)));
  EXPECT_TRUE((B.bottomRows<4>() == r.B_force));
  const Matrix48 C = r.C();
  EXPECT_TRUE((C.leftCols<4>() == r.C_strain));
  EXPECT_TRUE((C.rightCols<4>().isZero(0.0)));
}

// ---- reduced critical load ----------------------------------------------------------------

// Smallest positive root lambda of det(ke - lambda kg) = 0 for 2 x 2 symmetric ke, kg:
//   det(kg) lambda^2 - (ke11 kg22 + ke22 kg11 - 2 ke12 kg12) lambda + det(ke) = 0.
double smallest_pencil_root(const Eigen::Matrix2d& ke, const Eigen::Matrix2d& kg) {
  const double a = kg.determinant();
  const double b = -(ke(0, 0) * kg(1, 1) + ke(1, 1) * kg(0, 0) - 2 * ke(0, 1) * kg(0, 1));
  const double c = ke.determinant();
  const double disc = std::sqrt(b * b - 4 * a * c);
  // Roots 2c / (-b +- disc) (the form without cancellation for b < 0); both positive here.
  return std::min(2 * c / (-b + disc), 2 * c / (-b - disc));
}

// F_cr,reduced of the unloaded basis (paper model, N = 35): 3291.5114 N, 2.7 % above the FE
// model's F_cr = 3206.2 N (a two-mode Rayleigh-Ritz value is an upper bound). Both are
// regression pins: `buckle model --json` prints F_cr_reduced_N = 3291.5114284217 and F_cr_N =
// 3206.2122449494 at 7749719 (the README states 3291.5 N and 3206.2 N). The tolerance
// 5e-4 N (1.5e-7 relative) is the precision of the quoted number; numerical noise (eigensolver
// ~1e-13, and the Ritz value is stationary in the basis) is orders below it, so only a change
// of the model moves it. Independently: the 2 x 2 Ritz problem of one plane from the dense
// FE eigenvectors, solved in closed form, to 1e-9 relative (two eigensolvers for the basis;
// the Ritz value's error is quadratic in theirs).
TEST(ModalModel, ReducedCriticalLoadOfTheUnloadedBasis) {
  const DesignPlant& plant = *paper_plant();
  const ReducedModel r = reduce(plant, compute_modal_basis(plant, 0.0));
  EXPECT_NEAR(r.F_cr_reduced_N, 3291.5114, 5e-4);
  EXPECT_NEAR(plant.F_cr_N, 3206.2122, 5e-4);
  EXPECT_GT(r.F_cr_reduced_N, plant.F_cr_N);
  const model::PlaneModel& plane = plant.planes[0];
  const MatrixXd S = model::plane_modes_dense(plane, 0.0).shapes.leftCols(2);
  const Eigen::Matrix2d ke = S.transpose() * MatrixXd(plane.K_e) * S;
  const Eigen::Matrix2d kg = S.transpose() * MatrixXd(plane.K_g) * S;
  const double independent = smallest_pencil_root(0.5 * (ke + ke.transpose()), 0.5 * (kg + kg.transpose()));
  EXPECT_NEAR(r.F_cr_reduced_N, independent, 1e-9 * independent);
  // Modes 1 and 2 are symmetric / antisymmetric about midspan, so K~_g couples them only at
  // round-off and F_cr,reduced is the first mode's own ratio omega_1^2 / kg_11.
  EXPECT_NEAR(r.F_cr_reduced_N, r.K_e(0, 0) / r.K_g(0, 0), 1e-9 * r.F_cr_reduced_N);
  std::cout.precision(10);
  std::cout << "[ info ] F_cr = " << plant.F_cr_N << " N, F_cr_reduced(F_b = 0) = " << r.F_cr_reduced_N
            << " N, 2 x 2 closed form " << independent << " N\n";
}

// A loaded basis moves F_cr,reduced down towards F_cr: strictly decreasing in F_b, never below
// F_cr (Ritz upper bound; 1e-9 relative for rounding), and within 1e-6 of F_cr at
// F_b = 3200 N (observed 1.5e-7: the first loaded mode converges to the buckling mode).
TEST(ModalModel, ReducedCriticalLoadDecreasesTowardsFcrWithTheBasisLoad) {
  const DesignPlant& plant = *paper_plant();
  const std::vector<double> loads = {0, 1000, 2000, 2500, 3000, 3150, 3200};
  double previous = INFINITY;
  for (const double F_b : loads) {
    const double F = reduce(plant, compute_modal_basis(plant, F_b)).F_cr_reduced_N;
    std::cout << "[ info ] F_b = " << F_b << " N: F_cr_reduced = " << F << " N\n";
    EXPECT_LT(F, previous) << "F_b = " << F_b;
    EXPECT_GE(F, plant.F_cr_N * (1 - 1e-9)) << "F_b = " << F_b;
    previous = F;
  }
  EXPECT_LT(previous - plant.F_cr_N, 1e-6 * plant.F_cr_N);
}

// F_b >= F_cr (or not a number) has no modes of (K_e - F_b K_g, M) to reduce on: refused with
// InvalidParameter on controller.modal_basis.load_N, also through design_point with a fixed
// basis; mode = schedule caps F_b at cap_fraction F_cr and never gets there.
TEST(ModalModel, BasisLoadAtOrAboveFcrIsRefused) {
  const DesignPlant& plant = *paper_plant();
  for (const double F_b : {plant.F_cr_N, plant.F_cr_N + 1e-9, 1.5 * plant.F_cr_N, 1e9, double(NAN)}) {
    SCOPED_TRACE("F_b = " + std::to_string(F_b));
    try {
      compute_modal_basis(plant, F_b);
      ADD_FAILURE() << "no exception";
    } catch (const InvalidParameter& e) {
      EXPECT_EQ(e.field(), "controller.modal_basis.load_N");
      EXPECT_NE(std::string(e.what()).find("F_cr"), std::string::npos) << e.what();
    }
  }
  EXPECT_NO_THROW(compute_modal_basis(plant, 0.999 * plant.F_cr_N));
  ControllerParameters p;
  p.modal_basis.mode = BasisMode::fixed;
  p.modal_basis.load_N = 3300.0;
  EXPECT_THROW(design_point(plant, p, 1000.0), InvalidParameter);
  p.modal_basis.mode = BasisMode::schedule;
  EXPECT_EQ(basis_load_for(p.modal_basis, 3500.0, plant.F_cr_N), 0.95 * plant.F_cr_N);
  EXPECT_EQ(basis_load_for(p.modal_basis, 1000.0, plant.F_cr_N), 1000.0);
  p.modal_basis.mode = BasisMode::unloaded;
  EXPECT_EQ(basis_load_for(p.modal_basis, 3500.0, plant.F_cr_N), 0.0);
}

}  // namespace
}  // namespace buckle::control
