#include "engine/simulate/weighted_sum.h"

#include <algorithm>
#include <stdexcept>

namespace buckle::simulate {

namespace {

// One pass over the terms in chunks that stay in L1: each group of terms is added to the
// chunk of `out` in turn, so every element sees the association of weighted_sum.h and every
// input element is read once. Inlined into both code paths below and compiled for each.
__attribute__((always_inline)) inline void sum_chunks(const double* c, const double* const* a, int m,
                                                      std::size_t size, double* __restrict out) {
  constexpr std::size_t chunk = 512;  // 4 KB of out
  for (std::size_t i0 = 0; i0 < size; i0 += chunk) {
    const std::size_t len = std::min(chunk, size - i0);
    double* __restrict r = out + i0;
    int j = 0;
    if (m >= 3) {
      const double *__restrict a0 = a[0] + i0, *__restrict a1 = a[1] + i0, *__restrict a2 = a[2] + i0;
      const double c0 = c[0], c1 = c[1], c2 = c[2];
      for (std::size_t i = 0; i < len; ++i) r[i] = (c0 * a0[i] + c1 * a1[i]) + c2 * a2[i];
      j = 3;
    } else {
      const double* __restrict a0 = a[0] + i0;
      const double c0 = c[0];
      for (std::size_t i = 0; i < len; ++i) r[i] = c0 * a0[i];
      j = 1;
    }
    for (; j + 3 <= m; j += 3) {
      const double *__restrict a0 = a[j] + i0, *__restrict a1 = a[j + 1] + i0, *__restrict a2 = a[j + 2] + i0;
      const double c0 = c[j], c1 = c[j + 1], c2 = c[j + 2];
      for (std::size_t i = 0; i < len; ++i) r[i] = r[i] + ((c0 * a0[i] + c1 * a1[i]) + c2 * a2[i]);
    }
    for (; j < m; ++j) {
      const double* __restrict a0 = a[j] + i0;
      const double c0 = c[j];
      for (std::size_t i = 0; i < len; ++i) r[i] = r[i] + c0 * a0[i];
    }
  }
}

void sum_baseline(const double* c, const double* const* a, int m, std::size_t size, double* out) {
  sum_chunks(c, a, m, size, out);
}

// AVX without FMA: 4-wide multiplications and additions, each rounded as in the baseline.
__attribute__((target("avx,no-fma"))) void sum_avx(const double* c, const double* const* a, int m,
                                                   std::size_t size, double* out) {
  sum_chunks(c, a, m, size, out);
}

}  // namespace

bool avx_available() {
  // libgcc's check includes the OS's support (XSAVE enabled for the 256-bit registers).
  static const bool has = [] {
    __builtin_cpu_init();  // in case this runs before libgcc's own initialisation
    return __builtin_cpu_supports("avx") != 0;
  }();
  return has;
}

void weighted_sum(const double* c, const double* const* terms, int m, std::size_t size, double* out,
                  SumPath path) {
  if (m < 1) throw std::logic_error("weighted_sum needs at least one term");
  if (path == SumPath::automatic) path = avx_available() ? SumPath::avx : SumPath::baseline;
  if (path == SumPath::avx) {
    if (!avx_available()) throw std::logic_error("weighted_sum: this CPU has no AVX");
    sum_avx(c, terms, m, size, out);
  } else {
    sum_baseline(c, terms, m, size, out);
  }
}

}  // namespace buckle::simulate
