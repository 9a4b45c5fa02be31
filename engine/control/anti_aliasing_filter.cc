#include "engine/control/anti_aliasing_filter.h"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace buckle::control {

StateSpace butterworth_lowpass(int order, double cutoff_Hz) {
  if (order < 1 || !(cutoff_Hz > 0) || !std::isfinite(cutoff_Hz))
    throw std::invalid_argument("butterworth_lowpass: order >= 1 and cutoff > 0 needed");
  const double w = 2.0 * std::numbers::pi * cutoff_Hz;
  StateSpace s;
  s.A = Eigen::MatrixXd::Zero(order, order);
  s.B = Eigen::MatrixXd::Zero(order, 1);
  s.C = Eigen::MatrixXd::Zero(1, order);
  s.D = Eigen::MatrixXd::Zero(1, 1);
  int at = 0;      // first state of the next section
  int input = -1;  // the state feeding it (-1: the filter's input)
  auto feed = [&](int row, double gain) {
    if (input < 0)
      s.B(row, 0) += gain;
    else
      s.A(row, input) += gain;
  };
  for (int k = 1; k <= order / 2; ++k) {
    const double zeta = std::sin(std::numbers::pi * (2 * k - 1) / (2.0 * order));
    const int x = at, v = at + 1;
    s.A(x, v) = w;
    s.A(v, x) = -w;
    s.A(v, v) = -2.0 * zeta * w;
    feed(v, w);
    input = x;
    at += 2;
  }
  if (order % 2 == 1) {
    s.A(at, at) = -w;
    feed(at, w);
    input = at;
  }
  s.C(0, input) = 1.0;
  return s;
}

std::complex<double> continuous_frequency_response(const StateSpace& s, double f_Hz) {
  const std::complex<double> jw(0.0, 2.0 * std::numbers::pi * f_Hz);
  const int n = s.states();
  const Eigen::MatrixXcd M = jw * Eigen::MatrixXcd::Identity(n, n) - s.A.cast<std::complex<double>>();
  const Eigen::MatrixXcd x = M.partialPivLu().solve(s.B.cast<std::complex<double>>());
  return (s.C.cast<std::complex<double>>() * x + s.D.cast<std::complex<double>>())(0, 0);
}

}  // namespace buckle::control
