#include "engine/simulate/plant_family.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace buckle::simulate {
namespace {

Eigen::MatrixXd stacked(const DiscretePlant& d) {
  Eigen::MatrixXd EG(d.E.rows(), d.E.cols() + d.G.cols());
  EG << d.E, d.G;
  return EG;
}

}  // namespace

DiscretePlantFamily::DiscretePlantFamily(const PlanarPlant& plant, double T, double F_lo,
                                         double F_hi, double tolerance)
    : states_(plant.states), F_lo_(F_lo), F_hi_(std::max(F_hi, F_lo)) {
  for (int m = 6;; m *= 2) {
    build(plant, T, m);
    error_estimate_ = check(plant, T);
    if (error_estimate_ <= tolerance) return;
    if (m >= 48)
      throw std::runtime_error("plant discretisation family does not converge (error " +
                               std::to_string(error_estimate_) + ")");
  }
}

void DiscretePlantFamily::build(const PlanarPlant& plant, double T, int m) {
  loads_.clear();
  weights_.clear();
  values_.clear();
  if (F_hi_ == F_lo_) m = 1;
  for (int j = 0; j < m; ++j) {
    const double x = std::cos((2.0 * j + 1.0) * std::numbers::pi / (2.0 * m));
    loads_.push_back(0.5 * (F_lo_ + F_hi_) + 0.5 * (F_hi_ - F_lo_) * x);
    weights_.push_back((j % 2 ? -1.0 : 1.0) * std::sin((2.0 * j + 1.0) * std::numbers::pi / (2.0 * m)));
    values_.push_back(stacked(discretize_exact(plant, loads_.back(), T)));
  }
}

double DiscretePlantFamily::check(const PlanarPlant& plant, double T) const {
  if (loads_.size() < 2) return 0.0;
  // Test load: the upper end, where the Chebyshev interpolation error peaks and where the
  // plant is closest to (or beyond) buckling. One extra expm; tests check the whole interval.
  double worst = 0;
  Eigen::MatrixXd EG(states_, states_ + 3);
  for (double F : {F_hi_}) {
    evaluate(F, EG);
    const Eigen::MatrixXd exact = stacked(discretize_exact(plant, F, T));
    worst = std::max(worst, (EG - exact).cwiseAbs().maxCoeff() / exact.cwiseAbs().maxCoeff());
  }
  return worst;
}

void DiscretePlantFamily::evaluate(double F, Eigen::MatrixXd& EG) const {
  F = std::clamp(F, F_lo_, F_hi_);
  const size_t m = loads_.size();
  double denominator = 0;
  std::vector<double> c(m);
  for (size_t j = 0; j < m; ++j) {
    const double d = F - loads_[j];
    if (d == 0.0) {
      EG = values_[j];
      return;
    }
    c[j] = weights_[j] / d;
    denominator += c[j];
  }
  EG.setZero();
  for (size_t j = 0; j < m; ++j) EG.noalias() += (c[j] / denominator) * values_[j];
}

}  // namespace buckle::simulate
