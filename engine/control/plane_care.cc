#include "engine/control/plane_care.h"

#include <algorithm>
#include <string>

namespace buckle::control {

namespace {

using Indices = std::vector<Eigen::Index>;

// True if X(rows, cols) has no non-zero entry.
bool block_is_zero(const Eigen::Ref<const Eigen::MatrixXd>& X, const Indices& rows, const Indices& cols) {
  for (const Eigen::Index i : rows)
    for (const Eigen::Index j : cols)
      if (X(i, j) != 0.0) return false;
  return true;
}

Eigen::MatrixXd block(const Eigen::Ref<const Eigen::MatrixXd>& X, const Indices& rows, const Indices& cols) {
  Eigen::MatrixXd b(static_cast<Eigen::Index>(rows.size()), static_cast<Eigen::Index>(cols.size()));
  for (Eigen::Index i = 0; i < b.rows(); ++i)
    for (Eigen::Index j = 0; j < b.cols(); ++j) b(i, j) = X(rows[i], cols[j]);
  return b;
}

void scatter(Eigen::MatrixXd& X, const Indices& rows, const Indices& cols, const Eigen::MatrixXd& b) {
  for (Eigen::Index i = 0; i < b.rows(); ++i)
    for (Eigen::Index j = 0; j < b.cols(); ++j) X(rows[i], cols[j]) = b(i, j);
}

struct PlaneData {
  Eigen::MatrixXd A, B, Q, R;
  bool operator==(const PlaneData& o) const { return A == o.A && B == o.B && Q == o.Q && R == o.R; }
};

PlaneData plane_data(const Eigen::Ref<const Eigen::MatrixXd>& A, const Eigen::Ref<const Eigen::MatrixXd>& B,
                     const Eigen::Ref<const Eigen::MatrixXd>& Q, const Eigen::Ref<const Eigen::MatrixXd>& R,
                     const PlanePartition& p, int plane) {
  const Indices& s = p.states[plane];
  const Indices& u = p.inputs[plane];
  return {block(A, s, s), block(B, s, u), block(Q, s, s), block(R, u, u)};
}

constexpr const char* kPlaneName[2] = {"y", "z"};

}  // namespace

std::optional<PlanePartition> plane_partition(const Eigen::Ref<const Eigen::MatrixXd>& A,
                                              const Eigen::Ref<const Eigen::MatrixXd>& B,
                                              const Eigen::Ref<const Eigen::MatrixXd>& Q,
                                              const Eigen::Ref<const Eigen::MatrixXd>& R) {
  const Eigen::Index n = A.rows(), m = B.cols();
  if (n == 0 || n % 2 != 0 || A.cols() != n || B.rows() != n || Q.rows() != n || Q.cols() != n ||
      R.rows() != m || R.cols() != m)
    return std::nullopt;
  PlanePartition p;
  for (Eigen::Index i = 0; i < n; ++i) p.states[i % 2].push_back(i);
  for (Eigen::Index j = 0; j < m; ++j) {
    const bool acts_on[2] = {!block_is_zero(B, p.states[0], {j}), !block_is_zero(B, p.states[1], {j})};
    if (acts_on[0] == acts_on[1]) return std::nullopt;  // on both planes, or on neither
    p.inputs[acts_on[0] ? 0 : 1].push_back(j);
  }
  if (p.inputs[0].empty() || p.inputs[1].empty()) return std::nullopt;
  for (int a = 0; a < 2; ++a) {
    const int b = 1 - a;
    if (!block_is_zero(A, p.states[a], p.states[b]) || !block_is_zero(Q, p.states[a], p.states[b]) ||
        !block_is_zero(R, p.inputs[a], p.inputs[b]))
      return std::nullopt;
  }
  return p;
}

CareResult solve_care_by_plane(const Eigen::Ref<const Eigen::MatrixXd>& A,
                               const Eigen::Ref<const Eigen::MatrixXd>& B,
                               const Eigen::Ref<const Eigen::MatrixXd>& Q,
                               const Eigen::Ref<const Eigen::MatrixXd>& R, const CareOptions& options) {
  const std::optional<PlanePartition> partition = plane_partition(A, B, Q, R);
  if (!partition) return solve_care(A, B, Q, R, options);
  const PlanePartition& p = *partition;

  const PlaneData data[2] = {plane_data(A, B, Q, R, p, 0), plane_data(A, B, Q, R, p, 1)};
  CareResult plane[2];
  for (int k = 0; k < 2; ++k) {
    if (k == 1 && data[1] == data[0]) {
      plane[1] = plane[0];  // bit-identical data: the same (deterministic) solution
    } else {
      plane[k] = solve_care(data[k].A, data[k].B, data[k].Q, data[k].R, options);
    }
    if (plane[k].status != CareStatus::ok) {
      CareResult failed = std::move(plane[k]);
      failed.message = std::string(kPlaneName[k]) + " plane: " + failed.message;
      return failed;
    }
  }

  CareResult r;
  r.status = CareStatus::ok;
  const Eigen::Index n = A.rows(), m = B.cols();
  r.P = Eigen::MatrixXd::Zero(n, n);
  r.K = Eigen::MatrixXd::Zero(m, n);
  r.closed_loop_poles.resize(n);
  Eigen::Index pole = 0;
  for (int k = 0; k < 2; ++k) {
    scatter(r.P, p.states[k], p.states[k], plane[k].P);
    scatter(r.K, p.inputs[k], p.states[k], plane[k].K);
    r.closed_loop_poles.segment(pole, plane[k].closed_loop_poles.size()) = plane[k].closed_loop_poles;
    pole += plane[k].closed_loop_poles.size();
  }
  r.relative_residual = care_relative_residual(A, B, Q, R, r.P);
  r.schur_residual = std::max(plane[0].schur_residual, plane[1].schur_residual);
  r.condition_estimate = std::max(plane[0].condition_estimate, plane[1].condition_estimate);
  r.asymmetry = std::max(plane[0].asymmetry, plane[1].asymmetry);
  r.newton_steps = std::max(plane[0].newton_steps, plane[1].newton_steps);
  r.stability_margin = std::min(plane[0].stability_margin, plane[1].stability_margin);
  r.axis_clearance = std::min(plane[0].axis_clearance, plane[1].axis_clearance);
  return r;
}

}  // namespace buckle::control
