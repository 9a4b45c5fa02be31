#pragma once
// The 95 % confidence interval of a Spearman rank correlation rho over n pairs (pure math).
//
// Fisher z transform with the standard error Fieller, Hartley & Pearson (1957) give for
// Spearman's coefficient (Biometrika 44, 470-481):
//   z = atanh(rho),  se = sqrt(1.06 / (n - 3)),  [low, high] = [tanh(z - 1.959964 se), tanh(z + 1.959964 se)]
// 1.959964 is the standard normal 97.5 % quantile. n is the count of rows the coefficient is
// over (ok rows where the parameter and the quantity are both finite, summary.h).
// Edge cases: NaN and NaN if n < 4 or rho is NaN; [rho, rho] if |rho| >= 1 (a perfect monotone
// relation: atanh is infinite, the interval has no width).
// The interval excludes 0 ("significant at 5 %") exactly when |rho| > spearman_noise_level(n).

#include <cstdint>

namespace buckle::io {

inline constexpr double kNormalQuantile975 = 1.959964;      // Phi^-1(0.975)
inline constexpr double kSpearmanVarianceFactor = 1.06;     // Fieller, Hartley & Pearson 1957

struct SpearmanInterval {
  double low;   // [1]
  double high;  // [1]
};

// Standard error of atanh(rho) over n pairs: sqrt(1.06 / (n - 3)); NaN if n < 4.
double spearman_z_standard_error(int64_t n);
SpearmanInterval spearman_interval(double rho, int64_t n);
// |rho| below which the interval of n pairs contains 0: tanh(1.959964 sqrt(1.06 / (n - 3)));
// NaN if n < 4.
double spearman_noise_level(int64_t n);

}  // namespace buckle::io
