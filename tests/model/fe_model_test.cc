// Tests of engine/model/fe_model: assembly of M, K_e, K_g, B_0, b_imp, C_0 (paper eq. 2-6,
// Fig. 2b) and the per-plane extraction, whose pencils the sparse eigensolver (engine/numerics/sparse_eigen.h)
// and its dense reference solve alike.
//
// Oracles: closed-form energies of rigid-body fields (total mass, spring stiffness), exact
// spring placement, the sign convention of eq. (3), exactness of the cubic Hermite
// interpolation for quadratic and cubic deflections (C_0), and dense linear algebra (symmetry,
// definiteness, rank).

#include "engine/model/fe_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <ostream>
#include <string>

#include "engine/model/invalid_parameter.h"
#include "engine/numerics/sparse_eigen.h"
#include "tests/model/model_test_cases.h"
#include "tests/support/matrix_compare.h"

namespace buckle::model {
namespace {

using test::kEps;
using test::paper_parameters;

// A field given per node as (u, du/dx) in one plane, written into the full DOF vector with the
// convention of eq. (3)/Fig. 2a: y plane (v, phi_z = dv/dx), z plane (w, phi_y = -dw/dx).
template <class U, class DU>
Eigen::VectorXd plane_field(const FeModel& m, Plane plane, U u, DU du) {
  Eigen::VectorXd r = Eigen::VectorXd::Zero(m.dofs);
  for (int k = 0; k < m.nodes; ++k) {
    const double x = m.node_x_m[k];
    if (plane == Plane::y) {
      r(dof_index(k, Dof::v)) = u(x);
      r(dof_index(k, Dof::phi_z)) = du(x);
    } else {
      r(dof_index(k, Dof::w)) = u(x);
      r(dof_index(k, Dof::phi_y)) = -du(x);
    }
  }
  return r;
}

double quadratic_form(const SparseMatrix& A, const Eigen::VectorXd& r) { return r.dot(A * r); }

// Round-off bound of a dot product of n terms: |fl(c.r) - c.r| <= n eps sum |c_j r_j|
// (Higham, Accuracy and Stability, eq. 3.5), doubled for the rounding of c itself.
double dot_tolerance(const Eigen::RowVectorXd& c, const Eigen::VectorXd& r) {
  const double n = static_cast<double>((c.array() != 0).count());
  return 2 * n * kEps * (c.cwiseAbs() * r.cwiseAbs())(0);
}

// Distinct spring values for every support, direction and kind, so that a spring placed on the
// wrong node, plane or DOF changes a result.
BeamColumnParameters distinct_springs() {
  BeamColumnParameters p = paper_parameters();
  p.support_A = {11e6, 13e6, 170.0, 210.0, 17e6, 19e6};  // k_l_y, k_l_z, k_r_y, k_r_z, k_p_y, k_p_z
  p.support_B = {23e6, 29e6, 150.0, 250.0, 31e6, 37e6};
  return p;
}

TEST(FeModel, NodeLayoutOfFigure2b) {
  // N = 35: node 1 at -l_ext, nodes 2..34 on the beam (32 elements of 12.5 mm), node 34 at l_b,
  // node 35 at l_b + l_ext; central node n_c = 18 (index 17) at l_b / 2 = 0.2 m. The
  // coordinates are sums of at most a few roundings: 4 eps relative to l_b.
  const FeModel m = assemble_fe_model(paper_parameters());
  const double tol = 4 * kEps * 0.4;
  EXPECT_EQ(m.nodes, 35);
  EXPECT_EQ(m.dofs, 140);
  EXPECT_EQ(m.central_node, 17);
  EXPECT_NEAR(m.beam_element_length_m, 0.0125, tol);
  ASSERT_EQ(m.node_x_m.size(), 35u);
  EXPECT_NEAR(m.node_x_m[0], -7.5e-3, tol);
  EXPECT_NEAR(m.node_x_m[1], 0.0, tol);
  EXPECT_NEAR(m.node_x_m[17], 0.2, tol);
  EXPECT_NEAR(m.node_x_m[33], 0.4, tol);
  EXPECT_NEAR(m.node_x_m[34], 0.4075, tol);
  for (int k = 1; k < 33; ++k) EXPECT_NEAR(m.node_x_m[k + 1] - m.node_x_m[k], 0.0125, tol);
  EXPECT_EQ(m.M.rows(), 140);
  EXPECT_EQ(m.K_e.rows(), 140);
  EXPECT_EQ(m.K_g.rows(), 140);
}

TEST(FeModel, RigidBodyKineticEnergiesGiveTotalMassAndInertia) {
  // Consistent mass integrates rho A u^2 exactly for the linear fields u = 1 and u = x, so
  //   r^T M r = rho_b A_b l_b + 2 rho_e A_e l_e                          (translation)
  //   r^T M r = int rho A x^2 dx over [-l_e, l_b + l_e]                  (rotation about x = 0)
  // in both planes. ~100 summed terms of one sign: 1e-13 relative.
  const BeamColumnParameters p = paper_parameters();
  const FeModel m = assemble_fe_model(p);
  const double pi = std::numbers::pi, lb = p.beam_length_m, le = p.extension_length_m;
  const double mb = p.beam_density_kg_per_m3 * pi * std::pow(p.beam_radius_m, 2);
  const double me = p.extension_density_kg_per_m3 * pi * std::pow(p.extension_radius_m, 2);
  const double mass = mb * lb + 2 * me * le;
  const double inertia =
      me * std::pow(le, 3) / 3 + mb * std::pow(lb, 3) / 3 + me * (std::pow(lb + le, 3) - std::pow(lb, 3)) / 3;
  for (Plane plane : {Plane::y, Plane::z}) {
    const auto one = [](double) { return 1.0; };
    const auto zero = [](double) { return 0.0; };
    const auto x = [](double x) { return x; };
    EXPECT_NEAR(quadratic_form(m.M, plane_field(m, plane, one, zero)), mass, 1e-13 * mass);
    EXPECT_NEAR(quadratic_form(m.M, plane_field(m, plane, x, one)), inertia, 1e-13 * inertia);
  }
  // Paper numbers for orientation: beam 56.1 g, each extension 6.6 g.
  EXPECT_NEAR(mb * lb, 0.05607, 1e-5);
  EXPECT_NEAR(me * le, 0.006624, 1e-6);
}

TEST(FeModel, RigidBodyStrainEnergiesAreTheSpringEnergies) {
  // The elements annihilate rigid-body fields, so only the springs store energy:
  //   translation u = 1:  sum of the lateral springs of the plane (k_p and k_l, A and B)
  //   rotation u = x:     k_p,A l_e^2 + k_l,A 0^2 + k_l,B l_b^2 + k_p,B (l_b + l_e)^2 + k_r,A + k_r,B
  // with plane y using k_*_y and the rotational springs on phi_z (k_r_z), plane z k_*_z and
  // k_r_y. Round-off: element contributions cancel terms up to ~6e9 N/m (extension) x 0.17 m^2,
  // i.e. ~1e-6 absolute against ~1e7: tolerance 1e-12 relative.
  const BeamColumnParameters p = distinct_springs();
  const FeModel m = assemble_fe_model(p);
  const double lb = p.beam_length_m, le = p.extension_length_m;
  const auto one = [](double) { return 1.0; };
  const auto zero = [](double) { return 0.0; };
  const auto x = [](double x) { return x; };
  const auto& A = p.support_A;
  const auto& B = p.support_B;
  const double ty = A.k_p_y + A.k_l_y + B.k_l_y + B.k_p_y;
  const double tz = A.k_p_z + A.k_l_z + B.k_l_z + B.k_p_z;
  const double ry = A.k_p_y * le * le + B.k_l_y * lb * lb + B.k_p_y * (lb + le) * (lb + le) + A.k_r_z + B.k_r_z;
  const double rz = A.k_p_z * le * le + B.k_l_z * lb * lb + B.k_p_z * (lb + le) * (lb + le) + A.k_r_y + B.k_r_y;
  EXPECT_NEAR(quadratic_form(m.K_e, plane_field(m, Plane::y, one, zero)), ty, 1e-12 * ty);
  EXPECT_NEAR(quadratic_form(m.K_e, plane_field(m, Plane::z, one, zero)), tz, 1e-12 * tz);
  EXPECT_NEAR(quadratic_form(m.K_e, plane_field(m, Plane::y, x, one)), ry, 1e-12 * ry);
  EXPECT_NEAR(quadratic_form(m.K_e, plane_field(m, Plane::z, x, one)), rz, 1e-12 * rz);
}

TEST(FeModel, SpringsSitOnTheirNodesAndDofs) {
  // K_e(distinct springs) - K_e(paper springs) must be the diagonal matrix of the spring
  // differences at exactly: node 1 (index 0) and N (index N-1): k_p on v (y) and w (z); node 2
  // (index 1) and N-1 (index N-2): k_l on v, w and k_r_y on phi_y, k_r_z on phi_z.
  // Element entries (up to ~6e9) cancel in the difference: absolute tolerance 4 eps max|K_e|
  // (~5e-6, far below the smallest difference, 22.4 N m/rad).
  const BeamColumnParameters p = distinct_springs(), q = paper_parameters();
  const FeModel a = assemble_fe_model(p), b = assemble_fe_model(q);
  const int N = p.nodes;
  Eigen::MatrixXd expected = Eigen::MatrixXd::Zero(a.dofs, a.dofs);
  auto put = [&](int node, Dof d, double kp, double kq) { expected(dof_index(node, d), dof_index(node, d)) = kp - kq; };
  for (auto [node_p, node_l, sp, sq] : {std::tuple{0, 1, &p.support_A, &q.support_A},
                                        std::tuple{N - 1, N - 2, &p.support_B, &q.support_B}}) {
    put(node_p, Dof::v, sp->k_p_y, sq->k_p_y);
    put(node_p, Dof::w, sp->k_p_z, sq->k_p_z);
    put(node_l, Dof::v, sp->k_l_y, sq->k_l_y);
    put(node_l, Dof::w, sp->k_l_z, sq->k_l_z);
    put(node_l, Dof::phi_y, sp->k_r_y, sq->k_r_y);
    put(node_l, Dof::phi_z, sp->k_r_z, sq->k_r_z);
  }
  const Eigen::MatrixXd Ka(a.K_e), Kb(b.K_e);
  EXPECT_MATRIX_NEAR(Ka - Kb, expected, 0.0, 4 * kEps * Ka.cwiseAbs().maxCoeff());
  // Springs do not enter M or K_g.
  EXPECT_MATRIX_NEAR(Eigen::MatrixXd(a.M), Eigen::MatrixXd(b.M), 0.0, 0.0);
  EXPECT_MATRIX_NEAR(Eigen::MatrixXd(a.K_g), Eigen::MatrixXd(b.K_g), 0.0, 0.0);
}

TEST(FeModel, GeometricStiffnessOnlyOnTheBeamElements) {
  // F_x enters at support B and is reacted at support A, so the extensions carry no K_g: every
  // entry of K_g touching node 1 or N is exactly zero, and the rigid rotation u = x has
  // r^T K_g r = int_0^l_b (u')^2 = l_b (not l_b + 2 l_e). Rigid translation: K_g r = 0 exactly
  // (6/5 - 6/5 cancels). 1e-13 relative for the ~30-term quadratic form.
  const BeamColumnParameters p = paper_parameters();
  const FeModel m = assemble_fe_model(p);
  const Eigen::MatrixXd G(m.K_g);
  for (int node : {0, p.nodes - 1})
    for (int d = 0; d < 4; ++d) {
      EXPECT_EQ(G.row(4 * node + d).cwiseAbs().maxCoeff(), 0.0);
      EXPECT_EQ(G.col(4 * node + d).cwiseAbs().maxCoeff(), 0.0);
    }
  const auto one = [](double) { return 1.0; };
  const auto zero = [](double) { return 0.0; };
  const auto x = [](double x) { return x; };
  for (Plane plane : {Plane::y, Plane::z}) {
    EXPECT_NEAR(quadratic_form(m.K_g, plane_field(m, plane, x, one)), p.beam_length_m, 1e-13);
    EXPECT_EQ((m.K_g * plane_field(m, plane, one, zero)).cwiseAbs().maxCoeff(), 0.0);
  }
  // K_g is positive semi-definite with nullity exactly 10: the 8 DOFs of nodes 1 and N plus the
  // rigid translation of the beam in each plane (K_g,el annihilates translation only).
  // Eigenvalues below 1e-12 max|lambda| count as zero (round-off of the dense solver is
  // ~eps max|lambda|; the smallest non-zero eigenvalue is ~1e-5 of the largest).
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(G);
  const Eigen::VectorXd lambda = es.eigenvalues();
  const double big = lambda.cwiseAbs().maxCoeff();
  EXPECT_GE(lambda.minCoeff(), -1e-12 * big);
  EXPECT_EQ((lambda.array().abs() < 1e-12 * big).count(), 10);
}

TEST(FeModel, MassAndElasticStiffnessAreSymmetricPositiveDefinite) {
  // Symmetric to round-off (4 eps of the largest entry: symmetric element entries are summed
  // in the same order), and positive definite: dense Cholesky succeeds and the smallest
  // eigenvalue exceeds 1e3 eps max|lambda|, i.e. it is not a round-off artefact (dense
  // symmetric eigenvalue error <= ~eps max|lambda|).
  const FeModel m = assemble_fe_model(paper_parameters());
  for (const SparseMatrix* S : {&m.M, &m.K_e}) {
    const Eigen::MatrixXd A(*S);
    EXPECT_MATRIX_NEAR(A, Eigen::MatrixXd(A.transpose()), 0.0, 4 * kEps * A.cwiseAbs().maxCoeff());
    EXPECT_EQ(Eigen::LLT<Eigen::MatrixXd>(A).info(), Eigen::Success);
    const Eigen::VectorXd lambda = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(A).eigenvalues();
    EXPECT_GT(lambda.minCoeff(), 1e3 * kEps * lambda.maxCoeff())
        << "min " << lambda.minCoeff() << ", max " << lambda.maxCoeff();
  }
  const Eigen::MatrixXd G(m.K_g);
  EXPECT_MATRIX_NEAR(G, Eigen::MatrixXd(G.transpose()), 0.0, 4 * kEps * G.cwiseAbs().maxCoeff());
}

TEST(FeModel, PlanesAreUncoupledAndMirrorEachOther) {
  // No entry of M, K_e, K_g couples a y DOF (v, phi_z) with a z DOF (w, phi_y): exactly zero.
  // And with the mapping v -> w, phi_z -> -phi_y, the z-plane block equals the y-plane block
  // exactly for the symmetric supports of the paper (sign flips are exact).
  const FeModel m = assemble_fe_model(paper_parameters());
  const int N = m.nodes;
  Eigen::MatrixXd Py = Eigen::MatrixXd::Zero(m.dofs, 2 * N), Pz = Py;
  for (int k = 0; k < N; ++k) {
    Py(dof_index(k, Dof::v), 2 * k) = 1;
    Py(dof_index(k, Dof::phi_z), 2 * k + 1) = 1;
    Pz(dof_index(k, Dof::w), 2 * k) = 1;
    Pz(dof_index(k, Dof::phi_y), 2 * k + 1) = -1;
  }
  for (const SparseMatrix* S : {&m.M, &m.K_e, &m.K_g}) {
    const Eigen::MatrixXd A(*S);
    EXPECT_EQ((Py.transpose() * A * Pz).cwiseAbs().maxCoeff(), 0.0);
    EXPECT_MATRIX_NEAR(Eigen::MatrixXd(Pz.transpose() * A * Pz), Eigen::MatrixXd(Py.transpose() * A * Py), 0.0, 0.0);
  }
}

TEST(FeModel, InputMatrixAndImperfectionVectorHitTheRightDofs) {
  // B_0 (eq. 4): u = [F_ay,A, F_az,A, F_ay,B, F_az,B] acts on v_1, w_1, v_N, w_N (node indices 0
  // and N-1), unit entries, nothing else. b_imp: unit force at the central node n_c = 18
  // (index 17, x = 0.2 m) along +y resp. +z.
  const FeModel m = assemble_fe_model(paper_parameters());
  const int N = m.nodes;
  Eigen::MatrixXd B = Eigen::MatrixXd::Zero(m.dofs, 4);
  B(dof_index(0, Dof::v), 0) = 1;
  B(dof_index(0, Dof::w), 1) = 1;
  B(dof_index(N - 1, Dof::v), 2) = 1;
  B(dof_index(N - 1, Dof::w), 3) = 1;
  EXPECT_MATRIX_NEAR(m.B_0, B, 0.0, 0.0);
  Eigen::VectorXd by = Eigen::VectorXd::Zero(m.dofs), bz = by;
  by(4 * 17 + 0) = 1;  // v_18
  bz(4 * 17 + 1) = 1;  // w_18
  EXPECT_MATRIX_NEAR(m.b_imp_y, by, 0.0, 0.0);
  EXPECT_MATRIX_NEAR(m.b_imp_z, bz, 0.0, 0.0);
  // F_imp = 2 N at 234 deg from +y towards +z: (F cos, F sin) on (v_18, w_18).
  const Eigen::VectorXd f = m.imperfection_load({2.0, 234.0});
  const double th = 234.0 * std::numbers::pi / 180.0;
  Eigen::VectorXd expected = Eigen::VectorXd::Zero(m.dofs);
  expected(4 * 17 + 0) = 2 * std::cos(th);
  expected(4 * 17 + 1) = 2 * std::sin(th);
  EXPECT_MATRIX_NEAR(f, expected, 4 * kEps, 0.0);
  EXPECT_LT(f(4 * 17 + 0), 0.0);  // 234 deg lies in the third quadrant
  EXPECT_LT(f(4 * 17 + 1), 0.0);
}

// eps at the four gauge rows for a deflection given per plane.
void expect_strains(const FeModel& m, const Eigen::VectorXd& r, const Eigen::Vector4d& expected) {
  for (int row = 0; row < 4; ++row) {
    const double tol = dot_tolerance(m.C_0.row(row), r);
    EXPECT_NEAR(m.C_0.row(row).dot(r), expected(row), tol) << "C_0 row " << row;
  }
}

TEST(FeModel, StrainOutputIsExactForPureBending) {
  // v(x) = a x^2 / 2 has constant curvature a; Hermite cubics reproduce it exactly, so
  // eps_y = -r_b v'' = -r_b a at both gauges, eps_z = 0. Same for w with phi_y = -w' = -a x.
  // Tolerance: the dot-product round-off bound (dot_tolerance, ~1e-14 of r_b a here).
  const BeamColumnParameters p = paper_parameters();
  const FeModel m = assemble_fe_model(p);
  const double a = 0.7, rb = p.beam_radius_m;
  const auto u = [a](double x) { return a * x * x / 2; };
  const auto du = [a](double x) { return a * x; };
  expect_strains(m, plane_field(m, Plane::y, u, du), {-rb * a, 0, -rb * a, 0});
  expect_strains(m, plane_field(m, Plane::z, u, du), {0, -rb * a, 0, -rb * a});
  // The z plane's sign convention matters: with phi_y = +w' the strain would be wrong.
  Eigen::VectorXd wrong = plane_field(m, Plane::z, u, du);
  for (int k = 0; k < m.nodes; ++k) wrong(dof_index(k, Dof::phi_y)) *= -1;
  EXPECT_GT(std::abs(m.C_0.row(1).dot(wrong) + rb * a), 0.1 * rb * a);
}

TEST(FeModel, StrainOutputIsExactForLinearCurvatureAtAnyGaugePosition) {
  // v(x) = b x^3 / 6 (curvature b x) is also reproduced exactly, so eps_y = -r_b b x_s locates
  // the gauge: between nodes (paper, 148 and 252 mm), exactly on nodes (150 and 250 mm:
  // the mean of both neighbouring elements is taken there) and in the first and last beam
  // element (1 mm, 399 mm). Tolerance: dot-product round-off bound.
  for (auto [x1, x2] : {std::pair{0.148, 0.252}, std::pair{0.150, 0.250}, std::pair{0.001, 0.399}}) {
    BeamColumnParameters p = paper_parameters();
    p.gauge_1_position_m = x1;
    p.gauge_2_position_m = x2;
    const FeModel m = assemble_fe_model(p);
    const double b = 3.0, rb = p.beam_radius_m;
    const auto u = [b](double x) { return b * x * x * x / 6; };
    const auto du = [b](double x) { return b * x * x / 2; };
    expect_strains(m, plane_field(m, Plane::y, u, du), {-rb * b * x1, 0, -rb * b * x2, 0});
    expect_strains(m, plane_field(m, Plane::z, u, du), {0, -rb * b * x1, 0, -rb * b * x2});
  }
}

TEST(FeModel, StrainOutputUsesOnlyTheNodesAroundEachGauge) {
  // x_s1 = 148 mm lies in beam element 11 (x in [137.5, 150] mm) between node indices 12 and
  // 13; x_s2 = 252 mm in element 20 between node indices 21 and 22. Row 0 (eps_y at x_s1) may
  // only touch v and phi_z of nodes 12 and 13; row 1 (eps_z) only w and phi_y of them.
  const FeModel m = assemble_fe_model(paper_parameters());
  auto allowed = [](int row, int dof) {
    const int node = dof / 4, d = dof % 4;
    const bool node_ok = row < 2 ? (node == 12 || node == 13) : (node == 21 || node == 22);
    const bool dof_ok = row % 2 == 0 ? (d == 0 || d == 3) : (d == 1 || d == 2);
    return node_ok && dof_ok;
  };
  for (int row = 0; row < 4; ++row)
    for (int j = 0; j < m.dofs; ++j) {
      if (allowed(row, j))
        EXPECT_NE(m.C_0(row, j), 0.0) << row << "," << j;
      else
        EXPECT_EQ(m.C_0(row, j), 0.0) << row << "," << j;
    }
}

TEST(FeModel, PlaneExtractionFollowsItsDocumentedMapping) {
  // extract_plane documents r_full(dofs[k]) = sign[k] r_plane(k). With the 4N x 2N matrix P of
  // that mapping, the plane matrices must be P^T A P, B = P^T B_0 (columns of the plane),
  // C = C_0 (rows of the plane) P, b_imp = P^T b_imp. Entries are copies times +-1: exact.
  // Checked on the distinct-spring model, where the planes differ.
  const FeModel m = assemble_fe_model(distinct_springs());
  for (Plane plane : {Plane::y, Plane::z}) {
    const PlaneModel pm = extract_plane(m, plane);
    ASSERT_EQ(static_cast<int>(pm.dofs.size()), 2 * m.nodes);
    ASSERT_EQ(pm.sign.size(), pm.dofs.size());
    Eigen::MatrixXd P = Eigen::MatrixXd::Zero(m.dofs, 2 * m.nodes);
    for (int k = 0; k < 2 * m.nodes; ++k) P(pm.dofs[k], k) = pm.sign[k];
    // The mapping itself: lateral DOF first, then the rotation of the plane, node by node.
    const Dof lateral = plane == Plane::y ? Dof::v : Dof::w;
    const Dof rotation = plane == Plane::y ? Dof::phi_z : Dof::phi_y;
    for (int k = 0; k < m.nodes; ++k) {
      EXPECT_EQ(pm.dofs[2 * k], dof_index(k, lateral));
      EXPECT_EQ(pm.dofs[2 * k + 1], dof_index(k, rotation));
    }
    EXPECT_EQ(pm.dofs[pm.central_lateral], dof_index(m.central_node, lateral));
    EXPECT_MATRIX_NEAR(Eigen::MatrixXd(pm.M), Eigen::MatrixXd(P.transpose() * Eigen::MatrixXd(m.M) * P), 0.0, 0.0);
    EXPECT_MATRIX_NEAR(Eigen::MatrixXd(pm.K_e), Eigen::MatrixXd(P.transpose() * Eigen::MatrixXd(m.K_e) * P), 0.0, 0.0);
    EXPECT_MATRIX_NEAR(Eigen::MatrixXd(pm.K_g), Eigen::MatrixXd(P.transpose() * Eigen::MatrixXd(m.K_g) * P), 0.0, 0.0);
    const int c = plane == Plane::y ? 0 : 1;
    Eigen::MatrixXd B0(m.dofs, 2), C0(2, m.dofs);
    B0 << m.B_0.col(c), m.B_0.col(c + 2);
    C0 << m.C_0.row(c), m.C_0.row(c + 2);
    EXPECT_MATRIX_NEAR(pm.B, Eigen::MatrixXd(P.transpose() * B0), 0.0, 0.0);
    EXPECT_MATRIX_NEAR(pm.C, Eigen::MatrixXd(C0 * P), 0.0, 0.0);
    const Eigen::VectorXd& b = plane == Plane::y ? m.b_imp_y : m.b_imp_z;
    EXPECT_MATRIX_NEAR(pm.b_imp, Eigen::VectorXd(P.transpose() * b), 0.0, 0.0);
  }
}

TEST(FeModel, SymmetricSupportsGiveIdenticalPlaneModels) {
  // With the paper's symmetric supports both planes must produce the same planar equations
  // (the round beam has no preferred direction); entries are exact copies.
  const FeModel m = assemble_fe_model(paper_parameters());
  const PlaneModel y = extract_plane(m, Plane::y), z = extract_plane(m, Plane::z);
  EXPECT_MATRIX_NEAR(Eigen::MatrixXd(y.M), Eigen::MatrixXd(z.M), 0.0, 0.0);
  EXPECT_MATRIX_NEAR(Eigen::MatrixXd(y.K_e), Eigen::MatrixXd(z.K_e), 0.0, 0.0);
  EXPECT_MATRIX_NEAR(Eigen::MatrixXd(y.K_g), Eigen::MatrixXd(z.K_g), 0.0, 0.0);
  EXPECT_MATRIX_NEAR(y.B, z.B, 0.0, 0.0);
  EXPECT_MATRIX_NEAR(y.C, z.C, 0.0, 0.0);
  EXPECT_MATRIX_NEAR(y.b_imp, z.b_imp, 0.0, 0.0);
}

TEST(FeModel, AssemblyValidatesItsParameters) {
  BeamColumnParameters p = paper_parameters();
  p.beam_length_m = -0.4;
  try {
    assemble_fe_model(p);
    FAIL() << "expected InvalidParameter";
  } catch (const InvalidParameter& e) {
    EXPECT_EQ(e.field(), "model.beam_length_m");
  }
}

// ---- the plane pencils (K_e, M) and (K_e, K_g) of the paper model -----------------------------
// What sparse_eigen is for: its Lanczos solver and the dense reference agree on them.

struct PencilCase {
  const char* name;
  bool buckling;  // K_e x = F K_g x, else K_e x = omega^2 M x
  int count;
};

void PrintTo(const PencilCase& c, std::ostream* os) { *os << c.name; }

class SparseVsDense : public ::testing::TestWithParam<PencilCase> {};

TEST_P(SparseVsDense, AgreeOnThePaperModel) {
  // Plane y of the paper model (N = 35, 70 DOFs), where every eigenvalue is simple.
  // Values: Lanczos 1e-12 relative; dense error ~ eps lambda_j / lambda_1 (the dense solver
  // works on mu = 1/lambda, absolute error eps mu_max) ~ 1e-14 for the lowest 6: 1e-10 relative.
  // Vectors up to sign: sin(angle) <= residual / relative gap, gaps >= 50 % here: 1e-8.
  // Both are B-normalised (1e-12; the dense vectors pass through one triangular solve).
  const PencilCase c = GetParam();
  const FeModel m = assemble_fe_model(test::paper_parameters());
  const PlaneModel plane = extract_plane(m, Plane::y);
  const SparseMatrix& B = c.buckling ? plane.K_g : plane.M;
  const GeneralizedEigenpairs s = lowest_generalized_eigenpairs(plane.K_e, B, c.count);
  const GeneralizedEigenpairs d =
      lowest_generalized_eigenpairs_dense(Eigen::MatrixXd(plane.K_e), Eigen::MatrixXd(B), c.count);
  ASSERT_EQ(s.values.size(), c.count);
  ASSERT_EQ(d.values.size(), c.count);
  const Eigen::MatrixXd Bd(B), Kd(plane.K_e);
  for (int j = 0; j < c.count; ++j) {
    EXPECT_NEAR(s.values(j), d.values(j), 1e-10 * d.values(j)) << c.name << " " << j;
    if (j > 0) {
      EXPECT_GT(s.values(j), s.values(j - 1) * 1.5) << "simple, well separated";
    }
    EXPECT_LT(test::distance_up_to_sign(s.vectors.col(j), d.vectors.col(j)), 1e-8) << c.name << " " << j;
    // The sign convention makes both solvers return the same vector, not just up to sign.
    EXPECT_LT((s.vectors.col(j) - d.vectors.col(j)).cwiseAbs().maxCoeff() / d.vectors.col(j).cwiseAbs().maxCoeff(), 1e-8)
        << c.name << " " << j;
    for (const GeneralizedEigenpairs* e : {&s, &d}) {
      const Eigen::VectorXd x = e->vectors.col(j);
      EXPECT_NEAR(x.dot(Bd * x), 1.0, 1e-12);
      // Same sign convention (engine/numerics/sparse_eigen.h): sum_i (i + 1) x_i > 0.
      EXPECT_GT((Eigen::VectorXd::LinSpaced(x.size(), 1.0, static_cast<double>(x.size()))).dot(x), 0.0);
      // Residual relative to ||K x||: 1e-10 (as in buckling_test).
      EXPECT_LT((Kd * x - e->values(j) * Bd * x).norm() / (Kd * x).norm(), 1e-10);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Pencils, SparseVsDense,
                         ::testing::Values(PencilCase{"modes", false, 6}, PencilCase{"buckling", true, 4}),
                         [](const auto& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace buckle::model
