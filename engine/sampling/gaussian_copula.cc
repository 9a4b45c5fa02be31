#include "engine/sampling/gaussian_copula.h"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "engine/study/distributions.h"

namespace buckle::study {

GaussianCopula::GaussianCopula(const CopulaSpec& spec)
    : parameters(spec.columns), rank_correlation(spec.rank_correlation), normal_correlation(spec.normal_correlation) {
  const auto k = static_cast<Eigen::Index>(spec.columns.size());
  if (k < 2 || spec.normal_correlation.size() != static_cast<std::size_t>(k * k) ||
      spec.rank_correlation.size() != static_cast<std::size_t>(k * k))
    throw std::invalid_argument("gaussian copula: needs k >= 2 parameters and a k x k matrix, got k = " +
                                std::to_string(k) + " and " + std::to_string(spec.normal_correlation.size()) +
                                " and " + std::to_string(spec.rank_correlation.size()) + " entries");
  const Eigen::MatrixXd R =
      Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
          spec.normal_correlation.data(), k, k);
  const Eigen::LLT<Eigen::MatrixXd> llt(R);
  if (llt.info() != Eigen::Success)
    throw std::invalid_argument("gaussian copula: the normal correlation matrix is not positive definite");
  cholesky = llt.matrixL();
}

void GaussianCopula::apply(std::vector<double>& u) const {
  const std::size_t k = parameters.size();
  std::vector<double> z(k);
  for (std::size_t a = 0; a < k; ++a) z[a] = normal_quantile(u.at(parameters[a]));
  constexpr double lowest = 0x1.0p-53, highest = 1 - 0x1.0p-53;
  for (std::size_t a = 0; a < k; ++a) {
    double correlated = 0;
    for (std::size_t b = 0; b <= a; ++b)
      correlated += cholesky(static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(b)) * z[b];
    u[parameters[a]] = std::clamp(normal_cdf(correlated), lowest, highest);
  }
}

bool GaussianCopula::has_parameter(std::size_t j) const {
  return std::find(parameters.begin(), parameters.end(), j) != parameters.end();
}

}  // namespace buckle::study
