#include "engine/study/distributions.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace buckle::study {
namespace {

double pdf(double z) { return std::isfinite(z) ? std::exp(-z * z / 2) / std::sqrt(2 * std::numbers::pi) : 0.0; }
double z_pdf(double z) { return std::isfinite(z) ? z * pdf(z) : 0.0; }  // z phi(z) -> 0 at +-inf

}  // namespace

double normal_cdf(double z) { return 0.5 * std::erfc(-z / std::numbers::sqrt2); }

double normal_quantile(double p) {
  // Upper half by symmetry: 1 - p is exact for p in [0.5, 1] (Sterbenz), so the result is the
  // quantile of the double p to full relative accuracy in the upper tail too. (Evaluating
  // Phi(x) - p near p = 1 instead cancels: the refinement then leaves Acklam's 1e-9.)
  if (p > 0.5) return -normal_quantile(1 - p);
  // Acklam (2003) coefficients.
  static const double a[] = {-3.969683028665376e+01, 2.209460984245205e+02, -2.759285104469687e+02,
                             1.383577518672690e+02, -3.066479806614716e+01, 2.506628277459239e+00};
  static const double b[] = {-5.447609879822406e+01, 1.615858368580409e+02, -1.556989798598866e+02,
                             6.680131188771972e+01, -1.328068155288572e+01};
  static const double c[] = {-7.784894002430293e-03, -3.223964580411365e-01, -2.400758277161838e+00,
                             -2.549732539343734e+00, 4.374664141464968e+00, 2.938163982698783e+00};
  static const double d[] = {7.784695709041462e-03, 3.224671290700398e-01, 2.445134137142996e+00,
                             3.754408661907416e+00};
  const double p_low = 0.02425;
  double x, e;
  if (p < p_low) {
    const double q = std::sqrt(-2 * std::log(p));
    x = (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1);
    e = normal_cdf(x) - p;
  } else {
    const double q = p - 0.5, r = q * q;
    x = (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
        (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1);
    // Phi(x) - p as erf(x / sqrt 2) / 2 - (p - 0.5): no cancellation against 0.5 near the
    // median, so small x keep their relative accuracy.
    e = 0.5 * std::erf(x / std::numbers::sqrt2) - q;
  }
  // One Halley step: u = e sqrt(2 pi) exp(x^2 / 2) = e / phi(x).
  const double u = e * std::sqrt(2 * std::numbers::pi) * std::exp(x * x / 2);
  return x - u / (1 + x * u / 2);
}

double quantile(const DistributionSpec& d, double u) {
  switch (d.kind) {
    case Distribution::uniform: return d.low + u * (d.high - d.low);
    case Distribution::normal: return d.mean + d.std * normal_quantile(u);
    case Distribution::truncated_normal: {
      const double alpha = (d.low - d.mean) / d.std, beta = (d.high - d.mean) / d.std;
      double x;
      if (normal_cdf(alpha) < 0.5) {
        const double pa = normal_cdf(alpha), pb = normal_cdf(beta);
        // p < 1: pa + u (pb - pa) <= 1 - (1 - u)(1 - pa) with 1 - u >= 2^-53 and 1 - pa > 1/2,
        // but keep it inside (0, 1) and [pa, pb] against rounding anyway.
        const double p = std::min(std::max(pa + u * (pb - pa), pa), std::min(pb, 1 - 0x1.0p-53));
        x = d.mean + d.std * normal_quantile(p);
      } else {
        // The interval lies above the mean: mirror it into the lower tail, where Phi(-alpha)
        // and Phi(-beta) are small and accurate (Phi(alpha) near 1 would cancel: NaN for u
        // near 1 and values below `low`). 1 - u is exact, so p > 0 for every u < 1.
        const double pa = normal_cdf(-alpha), pb = normal_cdf(-beta);  // pb <= pa <= 1/2
        const double p = std::min(std::max(pb + (1 - u) * (pa - pb), std::max(pb, 0x1.0p-1074)), pa);
        x = d.mean - d.std * normal_quantile(p);
      }
      // Rounding in Phi^-1(Phi(z)) can land an ulp outside the truncation interval.
      return std::min(std::max(x, d.low), d.high);
    }
    case Distribution::lognormal: return d.median * std::exp(d.sigma_ln * normal_quantile(u));
  }
  return NAN;
}

double truncation_mass(double alpha, double beta) {
  // Both tails are computed where Phi is small (no cancellation against 1).
  return alpha >= 0 ? normal_cdf(-alpha) - normal_cdf(-beta) : normal_cdf(beta) - normal_cdf(alpha);
}

double distribution_mean(const DistributionSpec& d) {
  switch (d.kind) {
    case Distribution::uniform: return 0.5 * (d.low + d.high);
    case Distribution::normal: return d.mean;
    case Distribution::truncated_normal: {
      const double a = (d.low - d.mean) / d.std, b = (d.high - d.mean) / d.std;
      const double Z = truncation_mass(a, b);
      return d.mean + d.std * (pdf(a) - pdf(b)) / Z;
    }
    case Distribution::lognormal: return d.median * std::exp(d.sigma_ln * d.sigma_ln / 2);
  }
  return NAN;
}

double distribution_std(const DistributionSpec& d) {
  switch (d.kind) {
    case Distribution::uniform: return (d.high - d.low) / std::sqrt(12.0);
    case Distribution::normal: return d.std;
    case Distribution::truncated_normal: {
      const double a = (d.low - d.mean) / d.std, b = (d.high - d.mean) / d.std;
      const double Z = truncation_mass(a, b);
      const double m = (pdf(a) - pdf(b)) / Z;
      const double v = 1 + (z_pdf(a) - z_pdf(b)) / Z - m * m;
      return d.std * std::sqrt(v);
    }
    case Distribution::lognormal: {
      const double s2 = d.sigma_ln * d.sigma_ln;
      return d.median * std::exp(s2 / 2) * std::sqrt(std::exp(s2) - 1);
    }
  }
  return NAN;
}

}  // namespace buckle::study
