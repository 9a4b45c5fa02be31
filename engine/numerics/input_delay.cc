#include "engine/numerics/input_delay.h"

#include <cmath>
#include <stdexcept>

namespace buckle::numerics {
namespace {

void check(double d) {
  if (!std::isfinite(d) || d < 0) throw std::invalid_argument("computation delay must be finite and >= 0");
}

}  // namespace

double delay_fraction(double d) {
  check(d);
  return d - std::floor(d);
}

int delay_buffers(double d) {
  check(d);
  return static_cast<int>(std::floor(d)) + (delay_fraction(d) > 0 ? 1 : 0);
}

DelayedHold delay_inputs(const Eigen::MatrixXd& E, const Eigen::MatrixXd& G, const Eigen::MatrixXd& G_late,
                         int q, double d) {
  const int n = static_cast<int>(E.rows());
  const int inputs = static_cast<int>(G.cols());
  const int b = delay_buffers(d);
  const int m = static_cast<int>(std::floor(d));
  const bool fraction = delay_fraction(d) > 0;
  if (E.cols() != n || G.rows() != n || q < 0 || q > inputs ||
      (fraction && (G_late.rows() != n || G_late.cols() != inputs)))
    throw std::invalid_argument("delay_inputs: sizes do not fit");
  DelayedHold h;
  if (b == 0 || q == 0) {
    h.E = E;
    h.G = G;
    return h;
  }
  const int N = n + b * q;
  h.E = Eigen::MatrixXd::Zero(N, N);
  h.G = Eigen::MatrixXd::Zero(N, inputs);
  h.E.topLeftCorner(n, n) = E;
  // The undelayed inputs act through G as before.
  h.G.topRightCorner(n, inputs - q) = G.rightCols(inputs - q);
  // u_(k-m): the hold's value after the switch.
  const Eigen::MatrixXd late = fraction ? Eigen::MatrixXd(G_late.leftCols(q)) : Eigen::MatrixXd(G.leftCols(q));
  if (m == 0)
    h.G.topLeftCorner(n, q) = late;
  else
    h.E.block(0, n + (m - 1) * q, n, q) = late;
  // u_(k-m-1): before the switch, the rest of the period.
  if (fraction) h.E.block(0, n + m * q, n, q) = G.leftCols(q) - G_late.leftCols(q);
  // The buffers: p_1+ = u_k, p_j+ = p_(j-1).
  h.G.block(n, 0, q, q).setIdentity();
  for (int j = 1; j < b; ++j) h.E.block(n + j * q, n + (j - 1) * q, q, q).setIdentity();
  return h;
}

Eigen::MatrixXd delayed_outputs(const Eigen::MatrixXd& C, int q, double d) {
  Eigen::MatrixXd out = Eigen::MatrixXd::Zero(C.rows(), C.cols() + delay_buffers(d) * q);
  out.leftCols(C.cols()) = C;
  return out;
}

}  // namespace buckle::numerics
