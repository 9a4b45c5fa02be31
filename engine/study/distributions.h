#pragma once
// Parameter distributions of Monte Carlo and Latin hypercube sweeps, all by inverse CDF of a
// uniform number u in (0, 1), so that the same code serves plain sampling (u from the sample's
// stream) and LHS (u stratified).
//
//   uniform(low, high)                 x = low + u (high - low)
//   normal(mean, std)                  x = mean + std Phi^-1(u)
//   truncated_normal(mean, std, a, b)  x = mean + std Phi^-1(Phi(alpha) + u (Phi(beta) - Phi(alpha))),
//                                      alpha = (a - mean)/std, beta = (b - mean)/std
//   lognormal(median, sigma_ln)        x = median exp(sigma_ln Phi^-1(u)); from a relative std
//                                      r (std / mean): sigma_ln = sqrt(ln(1 + r^2)), median = mean / sqrt(1 + r^2)
//
// Phi^-1 is Acklam's rational approximation (relative error < 1.2e-9) refined by one Halley
// step on erfc, which brings it to ~1e-15 in double precision.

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

// Mean and standard deviation of the distribution (for tests and --dry-run).
double distribution_mean(const DistributionSpec& d);
double distribution_std(const DistributionSpec& d);

}  // namespace buckle::study
