#pragma once
// Parameter distributions of Monte Carlo and Latin hypercube sweeps, all by inverse CDF of a
// uniform number u in (0, 1), so that the same code serves plain sampling (u from the sample's
// stream) and LHS (u stratified).
//
//   uniform(low, high)                 x = low + u (high - low)
//   normal(mean, std)                  x = mean + std Phi^-1(u)
//   truncated_normal(mean, std, a, b)  x = mean + std Phi^-1(Phi(alpha) + u (Phi(beta) - Phi(alpha))),
//                                      alpha = (a - mean)/std, beta = (b - mean)/std; an interval
//                                      above the mean (Phi(alpha) >= 1/2) is mirrored:
//                                      x = mean - std Phi^-1(Phi(-beta) + (1 - u)(Phi(-alpha) - Phi(-beta)))
//                                      (same distribution, increasing in u, no cancellation near
//                                      Phi = 1); x is clamped to [a, b] against last-bit rounding
//   lognormal(median, sigma_ln)        x = median exp(sigma_ln Phi^-1(u)); from a relative std
//                                      r (std / mean): sigma_ln = sqrt(ln(1 + r^2)), median = mean / sqrt(1 + r^2)
//
// Phi^-1 is Acklam's rational approximation (relative error < 1.2e-9) refined by one Halley
// step (residual through erfc in the tails, erf near the median; the upper half by symmetry,
// Phi^-1(p) = -Phi^-1(1 - p) with 1 - p exact), which brings it to a few ulp in double
// precision over the whole of (0, 1) (tests/study/distributions_test.cc).

namespace buckle::study {

double normal_cdf(double z);
double normal_quantile(double p);  // Phi^-1, p in (0, 1)

enum class Distribution { uniform, normal, truncated_normal, lognormal };

struct DistributionSpec {
  Distribution kind = Distribution::uniform;
  double low = 0, high = 1;     // uniform bounds; truncation bounds of truncated_normal
  double mean = 0, std = 1;     // normal, truncated_normal
  double median = 1, sigma_ln = 0;  // lognormal
};

double quantile(const DistributionSpec& d, double u);

// Phi(beta) - Phi(alpha) for alpha <= beta, without cancellation when both are far above 0:
// the probability mass of a truncated_normal's interval.
double truncation_mass(double alpha, double beta);

// Mean and standard deviation of the distribution (for tests and --dry-run).
double distribution_mean(const DistributionSpec& d);
double distribution_std(const DistributionSpec& d);

}  // namespace buckle::study
