#pragma once
// out = sum_j c_j a_j over m arrays of `size` doubles: the barycentric evaluation of a plant
// family (plant_family.h), the ramp loop's most memory- and add-intensive step (~9 x 0.23 MB
// per load segment and plane).
//
// The sum is associated in a fixed order, independent of the instruction set:
//   r = (c_0 a_0 + c_1 a_1) + c_2 a_2                       (r = c_0 a_0 if m < 3)
//   r = r + ((c_j a_j + c_j+1 a_j+1) + c_j+2 a_j+2)          for each further group of three
//   r = r + c_j a_j                                          for the one or two left over
// (the order Eigen's `out = c0 N0 + c1 N1 + c2 N2; out += ...` evaluates, which the families
// used before, so every result stays the same to the last bit).
//
// Two code paths, element-wise identical: the baseline x86-64 one (SSE2, what the build
// targets: no -march in the presets) and one compiled for AVX, taken at run time when the CPU
// has AVX. Neither uses FMA (a fused multiply-add rounds once instead of twice and would make
// results depend on the host), and every element is computed by the same sequence of IEEE
// multiplications and additions whatever the vector width; tests/simulate/weighted_sum_test.cc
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

}  // namespace buckle::simulate
