#include "engine/numerics/weighted_sum.h"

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

// Up to four sums of nine terms per pass: the nine elements are loaded once and each sum is
// formed with the association of weighted_sum.h (m = 9: two further groups of three). Every
// pointer is its own restrict parameter: with the weights or outputs read through arrays GCC
// 12 did not vectorise the loop (the weights might alias the outputs), and it ran slower than
// one sum at a time.
#define BUCKLE_SUM9(w)                                                                     \
  ((((w)[0] * x0 + (w)[1] * x1) + (w)[2] * x2) + (((w)[3] * x3 + (w)[4] * x4) + (w)[5] * x5)) + \
      (((w)[6] * x6 + (w)[7] * x7) + (w)[8] * x8)
template <int K>
__attribute__((always_inline)) inline void sums9(const double* __restrict w0, const double* __restrict w1,
                                                 const double* __restrict w2, const double* __restrict w3,
                                                 const double* __restrict a0, const double* __restrict a1,
                                                 const double* __restrict a2, const double* __restrict a3,
                                                 const double* __restrict a4, const double* __restrict a5,
                                                 const double* __restrict a6, const double* __restrict a7,
                                                 const double* __restrict a8, std::size_t size, double* __restrict o0,
                                                 double* __restrict o1, double* __restrict o2, double* __restrict o3) {
  for (std::size_t i = 0; i < size; ++i) {
    const double x0 = a0[i], x1 = a1[i], x2 = a2[i], x3 = a3[i], x4 = a4[i], x5 = a5[i], x6 = a6[i], x7 = a7[i],
                 x8 = a8[i];
    o0[i] = BUCKLE_SUM9(w0);
    if constexpr (K > 1) o1[i] = BUCKLE_SUM9(w1);
    if constexpr (K > 2) o2[i] = BUCKLE_SUM9(w2);
    if constexpr (K > 3) o3[i] = BUCKLE_SUM9(w3);
  }
}

template <int K>
__attribute__((always_inline)) inline void sums9(const double* c, const double* const* a, std::size_t size,
                                                 double* const* outs) {
  double* o[4] = {outs[0], outs[0], outs[0], outs[0]};
  for (int k = 1; k < K; ++k) o[k] = outs[k];
  sums9<K>(c, c + 9 * (K > 1), c + 18 * (K > 2), c + 27 * (K > 3), a[0], a[1], a[2], a[3], a[4], a[5], a[6], a[7],
           a[8], size, o[0], o[1], o[2], o[3]);
}
#undef BUCKLE_SUM9

__attribute__((always_inline)) inline void sums9_any(const double* c, int count, const double* const* a,
                                                     std::size_t size, double* const* outs) {
  for (int k = 0; k < count; k += 4) {
    switch (std::min(4, count - k)) {
      case 4: sums9<4>(c + 9 * k, a, size, outs + k); break;
      case 3: sums9<3>(c + 9 * k, a, size, outs + k); break;
      case 2: sums9<2>(c + 9 * k, a, size, outs + k); break;
      default: sums9<1>(c + 9 * k, a, size, outs + k); break;
    }
  }
}

void sums9_baseline(const double* c, int count, const double* const* a, std::size_t size, double* const* outs) {
  sums9_any(c, count, a, size, outs);
}

__attribute__((target("avx,no-fma"))) void sums9_avx(const double* c, int count, const double* const* a,
                                                     std::size_t size, double* const* outs) {
  sums9_any(c, count, a, size, outs);
}

SumPath resolve(SumPath path) {
  if (path == SumPath::automatic) return avx_available() ? SumPath::avx : SumPath::baseline;
  if (path == SumPath::avx && !avx_available()) throw std::logic_error("weighted_sum: this CPU has no AVX");
  return path;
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
  if (resolve(path) == SumPath::avx) {
    sum_avx(c, terms, m, size, out);
  } else {
    sum_baseline(c, terms, m, size, out);
  }
}

void weighted_sums(const double* c, int count, const double* const* terms, int m, std::size_t size,
                   double* const* outs, SumPath path) {
  if (m < 1) throw std::logic_error("weighted_sums needs at least one term");
  path = resolve(path);
  if (m != 9) {
    for (int k = 0; k < count; ++k) weighted_sum(c + static_cast<std::size_t>(m) * k, terms, m, size, outs[k], path);
    return;
  }
  if (path == SumPath::avx) {
    sums9_avx(c, count, terms, size, outs);
  } else {
    sums9_baseline(c, count, terms, size, outs);
  }
}

}  // namespace buckle::simulate
