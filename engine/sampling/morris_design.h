#pragma once
// The Morris (1991) elementary-effects design of `[sweep] method = "morris"`: r random
// one-factor-at-a-time trajectories through a grid of p levels in the unit cube [0, 1]^P.
//
// Levels and step (p even, >= 2):
//   v in {0, 1/(p-1), 2/(p-1), ..., 1},   Delta = p / (2 (p - 1))   (p/2 level intervals)
// Trajectory t (t = 0 .. r-1) is drawn from its own stream RandomStream(study seed,
// kMorrisTrajectoryStream + t), in this order:
//   1. the base point x*: per factor j a level index b_j uniform in {0, .., p/2 - 1}
//      (next_u64() % (p/2)), i.e. x*_j = b_j / (p-1) <= 1 - Delta: room for the step;
//   2. the order of the factors: a Fisher-Yates shuffle of (0, .., P-1), for k = P-1 .. 1 swap
//      k with next_u64() % (k + 1); order[k] is the factor changed at step k -> k + 1;
//   3. the direction of each factor j: d_j = +1 if next_u64() & 1 else -1.
// Its P + 1 points are the rows of Morris's orientation matrix
//   B* = (J x* + (Delta/2) ((2 B - J) D* + J)) P*
// (B: the (P+1) x P strictly lower triangular matrix of ones, J: ones, D* = diag(d),
// P*: the permutation matrix of `order`): factor j = order[k] is at x*_j + Delta for rows
// s > k if d_j = +1 (at x*_j before), and at x*_j for rows s > k if d_j = -1 (at x*_j + Delta
// before). Consecutive rows s, s + 1 differ in factor order[s] only, by d Delta in v; every v
// stays in [0, 1] on the level grid.
//
// Plan index i: trajectory i / (P + 1), step i % (P + 1). Nothing is stored per sample: a
// sample's values are computed from its trajectory's stream when asked (O(P)).
//
// Value of a parameter: the level is the centre of one of p equal-probability bins,
//   u = (v (p - 1) + 1/2) / p,   x = F^-1(u)   (the parameter's inverse CDF, distributions.h),
// so unbounded distributions get finite values; a uniform (low, high) input then changes by
// (high - low) Delta (p - 1) / p in a step.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "engine/io/design_layout.h"

namespace buckle::study {

// Stream index of trajectory 0 (2^62 + 2^61); the Latin hypercube uses 2^62 + j.
inline constexpr uint64_t kMorrisTrajectoryStream = (uint64_t{1} << 62) + (uint64_t{1} << 61);
// The bootstrap of /summary/morris is seeded with RandomStream(study seed,
// kMorrisBootstrapStream).key() (io/morris_effects.h).
inline constexpr uint64_t kMorrisBootstrapStream = kMorrisTrajectoryStream + (uint64_t{1} << 60);

// One trajectory: level indices (0 .. p-1, v = index / (p-1)) of its P + 1 points.
struct MorrisTrajectory {
  std::vector<int> base;              // [P] b_j in 0 .. p/2 - 1
  std::vector<std::size_t> order;     // [P] factor changed at step k -> k + 1
  std::vector<std::size_t> position;  // [P] the step k at which factor j changes (order[k] = j)
  std::vector<int> direction;         // [P] +1 or -1 per factor
  // Level index (0 .. p-1) of factor j at point s (0 .. P) for p = 2 `half` levels.
  int level(std::size_t s, std::size_t j, int half) const {
    const bool after = s > position[j];
    return base[j] + (direction[j] > 0 ? (after ? half : 0) : (after ? 0 : half));
  }
};

struct MorrisDesign {
  std::size_t factors = 0;  // P
  int levels = 4;           // p (even, >= 2)
  uint64_t seed = 0;        // the study seed

  MorrisTrajectory trajectory(long long t) const;
  // v of every factor at plan index i, [P].
  std::vector<double> point(long long i) const;
  // The unit-interval value u = (v (p - 1) + 1/2) / p of every factor at plan index i, [P].
  std::vector<double> unit_point(long long i) const;
  // Steps s -> s + 1 (s = 0 .. P-1) of trajectory t: the factor changed and the sign of the v
  // change (+1: v rises by Delta).
  std::vector<io::MorrisStep> steps(long long t) const;
  double delta() const { return static_cast<double>(levels) / (2.0 * (levels - 1)); }
};

}  // namespace buckle::study
