#pragma once
// out = sum_j c_j a_j over m arrays of `size` doubles: the barycentric evaluation of a plant
// family (simulate/plant_family.h), the ramp loop's most expensive step (9 lifted maps of 0.23 MB read
// per load segment and plane; a single sum streams them from L3, so several sums over the same
// terms share one pass: weighted_sums).
//
// The sum is associated in a fixed order, independent of the instruction set:
//   r = (c_0 a_0 + c_1 a_1) + c_2 a_2                       (r = c_0 a_0 if m < 3)
//   r = r + ((c_j a_j + c_j+1 a_j+1) + c_j+2 a_j+2)          for each further group of three
//   r = r + c_j a_j                                          for the one or two left over
// (the order in which Eigen evaluates `out = c0 N0 + c1 N1 + c2 N2; out += ...`, so the sum
// has the bits of that Eigen expression).
//
// Two code paths, element-wise identical: the baseline x86-64 one (SSE2, what the build
// targets: no -march in the presets) and one compiled for AVX, taken at run time when the CPU
// has AVX. Neither uses FMA (a fused multiply-add rounds once instead of twice and would make
// results depend on the host), and every element is computed by the same sequence of IEEE
// multiplications and additions whatever the vector width; tests/numerics/weighted_sum_test.cc
// compares the two paths bit for bit.

#include <cstddef>

namespace buckle::simulate {

enum class SumPath { automatic, baseline, avx };

// True if this CPU (and OS) can run the AVX path.
bool avx_available();

// out[i] = sum_j c[j] terms[j][i], i < size; m >= 1. `out` must not overlap any term.
// SumPath::avx on a CPU without AVX throws std::logic_error.
void weighted_sum(const double* c, const double* const* terms, int m, std::size_t size, double* out,
                  SumPath path = SumPath::automatic);

// `count` sums over the same terms at once: outs[k][i] = sum_j c[k m + j] terms[j][i], each
// bit-identical to weighted_sum with the weights c + k m. For m = 9 (a ramp family's usual
// node count) each element of the terms is loaded once for up to four sums, which is what
// limits a single sum (it streams m maps from the cache for every output); other m fall back
// to one weighted_sum per output.
void weighted_sums(const double* c, int count, const double* const* terms, int m, std::size_t size,
                   double* const* outs, SumPath path = SumPath::automatic);

}  // namespace buckle::simulate
