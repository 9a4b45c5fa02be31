#pragma once
// Sobol sensitivity indices from a Saltelli design (pure math, no HDF5; the design is
// sampling/saltelli_design.h, the rows are gathered by io/sobol_summary.h).
//
// Input: over n groups k, f_A[k], f_B[k] and f_AB^(j)[k] (j = 0 .. P-1): the output at A_k, B_k
// and at A_k with column j from B_k. The estimators are those of OpenTURNS 1.20
// (SaltelliSensitivityAlgorithm for the first order, JansenSensitivityAlgorithm for the
// total order), so that both give the same numbers on the same samples:
//   y = f - mu, mu = the mean of all n (P + 2) outputs (OpenTURNS centres its output design)
//   V = sum_k (f_A[k] - mean f_A)^2 / (n - 1)                  (the variance of f_A)
//   first order  (Saltelli 2010)  S_j  = [ sum_k y_AB^(j)[k] y_B[k] / (n - 1) - mean(y_A) mean(y_B) ] / V
//   total        (Jansen 1999)    ST_j = [ sum_k (f_AB^(j)[k] - f_A[k])^2 / (2 n - 1) ] / V
// (OpenTURNS divides Jansen's sum by 2n - 1, not 2n.) NaN where n < 2 or V = 0.
//
// Intervals: percentile bootstrap over the groups. Replicate b = 0 .. B-1 draws n group
// positions with replacement from RandomStream(seed, kSobolBootstrapStream + b) (numerics/random_stream.h) (draw t: the
// position next_u64() mod n), recomputes both estimators on the resampled groups, and the 95 %
// interval is the 2.5 % and 97.5 % quantiles (linear interpolation between order statistics,
// numpy 'linear') of the finite replicates; NaN if B = 0 or no replicate is finite.
// Deterministic: the same inputs and seed give the same bits.

#include <array>
#include <cstdint>
#include <vector>

namespace buckle::io {

struct SobolEstimate {
  std::vector<double> first_order;  // [P]
  std::vector<double> total;        // [P]
};

struct SobolIntervals {
  SobolEstimate estimate;
  std::vector<std::array<double, 2>> first_order_ci;  // [P] (low, high)
  std::vector<std::array<double, 2>> total_ci;        // [P]
};

// Reserved stream index of the bootstrap replicates (2^62 + 2^60 + b; sampling/ reserves
// 2^62 + j for Latin hypercube permutations and 2^62 + 2^61 for the Saltelli scrambling).
inline constexpr uint64_t kSobolBootstrapStream = (uint64_t{1} << 62) + (uint64_t{1} << 60);

// f_AB[j][k]. Throws std::invalid_argument if the arrays differ in length.
SobolEstimate sobol_indices(const std::vector<double>& f_A, const std::vector<double>& f_B,
                            const std::vector<std::vector<double>>& f_AB);

// The estimate and its bootstrap intervals (bootstrap resamples, 0: NaN intervals).
SobolIntervals sobol_indices_with_intervals(const std::vector<double>& f_A, const std::vector<double>& f_B,
                                            const std::vector<std::vector<double>>& f_AB, int64_t bootstrap,
                                            uint64_t seed);

}  // namespace buckle::io
