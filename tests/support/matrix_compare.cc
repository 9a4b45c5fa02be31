#include "tests/support/matrix_compare.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace buckle::test {

::testing::AssertionResult matrices_near(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
                                         double rel_tol, double abs_tol) {
  if (a.rows() != b.rows() || a.cols() != b.cols())
    return ::testing::AssertionFailure() << "size " << a.rows() << "x" << a.cols() << " vs "
                                         << b.rows() << "x" << b.cols();
  const double scale = b.cwiseAbs().maxCoeff();
  const double err = (a - b).cwiseAbs().maxCoeff();
  const double tol = abs_tol + rel_tol * scale;
  if (err <= tol && std::isfinite(err)) return ::testing::AssertionSuccess();
  std::ostringstream s;
  Eigen::IOFormat f(8, 0, ", ", "\n", "[", "]");
  s << "max |actual - expected| = " << err << " > tol = " << tol << "\nactual:\n"
    << a.format(f) << "\nexpected:\n" << b.format(f);
  return ::testing::AssertionFailure() << s.str();
}

double relative_difference(double a, double b) { return std::abs(a - b) / std::abs(b); }

double distance_up_to_sign(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return std::min((a - b).norm(), (a + b).norm()) / b.norm();
}

}  // namespace buckle::test
