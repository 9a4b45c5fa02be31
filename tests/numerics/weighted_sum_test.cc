// Tests of engine/numerics/weighted_sum: out = sum_j c_j a_j in the association stated in the
// header, the same bits on the baseline and the AVX path.
//
// Oracles: a scalar loop written out here with the header's association (bit for bit: the
// families' results must not depend on the path, the chunking or how many sums are formed in
// one pass); the same sum in long
// double (to rounding, a check that the association is a sum at all); the Eigen expression of
// the same sum (bit for bit: the header's association is the one Eigen evaluates).

#include "engine/numerics/weighted_sum.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstring>
#include <random>
#include <stdexcept>
#include <vector>

namespace buckle::simulate {
namespace {

// The header's association, one element at a time.
double reference(const std::vector<double>& c, const std::vector<std::vector<double>>& a, std::size_t i) {
  const int m = static_cast<int>(c.size());
  double r;
  int j;
  if (m >= 3) {
    r = (c[0] * a[0][i] + c[1] * a[1][i]) + c[2] * a[2][i];
    j = 3;
  } else {
    r = c[0] * a[0][i];
    j = 1;
  }
  for (; j + 3 <= m; j += 3) r = r + ((c[j] * a[j][i] + c[j + 1] * a[j + 1][i]) + c[j + 2] * a[j + 2][i]);
  for (; j < m; ++j) r = r + c[j] * a[j][i];
  return r;
}

struct Case {
  std::vector<double> c;
  std::vector<std::vector<double>> a;
  std::vector<const double*> terms;
};

// Barycentric-like weights (mixed signs, sum 1) and entries over many binades, so that
// a different association or a fused multiply-add would change low bits somewhere.
Case make_case(int m, std::size_t size, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Case k;
  double sum = 0;
  for (int j = 0; j < m; ++j) {
    k.c.push_back(u(rng) * std::ldexp(1.0, j % 5));
    sum += k.c.back();
  }
  for (double& v : k.c) v /= sum;
  k.a.assign(m, std::vector<double>(size));
  for (auto& col : k.a)
    for (double& v : col) v = u(rng) * std::ldexp(1.0, static_cast<int>(rng() % 40) - 20);
  for (auto& col : k.a) k.terms.push_back(col.data());
  return k;
}

std::vector<SumPath> paths() {
  std::vector<SumPath> p{SumPath::baseline, SumPath::automatic};
  if (avx_available()) p.push_back(SumPath::avx);
  return p;
}

TEST(WeightedSum, EveryPathGivesTheStatedAssociationBitForBit) {
  // m = 1, 2 (no group of three), 5 and 9 and 17 (the family's node counts), sizes that are not
  // multiples of the vector width or of the 512-element chunk, and a lifted map's 170 x 170.
  for (int m : {1, 2, 3, 4, 5, 9, 17}) {
    for (std::size_t size : {std::size_t{1}, std::size_t{7}, std::size_t{513}, std::size_t{1031}, std::size_t{28900}}) {
      const Case k = make_case(m, size, 1000u * m + size);
      for (SumPath path : paths()) {
        std::vector<double> out(size, NAN);
        weighted_sum(k.c.data(), k.terms.data(), m, size, out.data(), path);
        for (std::size_t i = 0; i < size; ++i) {
          const double want = reference(k.c, k.a, i);
          ASSERT_EQ(std::memcmp(&out[i], &want, sizeof(double)), 0)
              << "m = " << m << ", size = " << size << ", path " << static_cast<int>(path) << ", element " << i
              << ": " << out[i] << " vs " << want;
        }
      }
    }
  }
}

TEST(WeightedSum, IsTheSumToRounding) {
  const int m = 9;
  const std::size_t size = 2000;
  const Case k = make_case(m, size, 7u);
  std::vector<double> out(size);
  weighted_sum(k.c.data(), k.terms.data(), m, size, out.data());
  for (std::size_t i = 0; i < size; ++i) {
    long double exact = 0, magnitude = 0;
    for (int j = 0; j < m; ++j) {
      exact += static_cast<long double>(k.c[j]) * k.a[j][i];
      magnitude += std::fabs(static_cast<long double>(k.c[j]) * k.a[j][i]);
    }
    // m - 1 additions and one multiplication per term: |error| <= m eps sum |c_j a_j|.
    EXPECT_LE(std::fabs(static_cast<long double>(out[i]) - exact), m * 0x1p-53L * magnitude) << "element " << i;
  }
}

TEST(WeightedSum, MatchesTheEigenExpressionTheFamiliesUsedBefore) {
  // engine/simulate/plant_family.cc combined nine nodes as out = c0 N0 + c1 N1 + c2 N2; out += (three more)
  // twice. The new kernel must reproduce it bit for bit, so that no F_max changed with it.
  const int m = 9, rows = 30, cols = 170;
  const Case k = make_case(m, rows * cols, 11u);
  std::vector<Eigen::Map<const Eigen::MatrixXd>> N;
  for (int j = 0; j < m; ++j) N.emplace_back(k.a[j].data(), rows, cols);
  const std::vector<double>& c = k.c;
  Eigen::MatrixXd before = c[0] * N[0] + c[1] * N[1] + c[2] * N[2];
  before.noalias() += c[3] * N[3] + c[4] * N[4] + c[5] * N[5];
  before.noalias() += c[6] * N[6] + c[7] * N[7] + c[8] * N[8];
  for (SumPath path : paths()) {
    Eigen::MatrixXd now(rows, cols);
    weighted_sum(c.data(), k.terms.data(), m, rows * cols, now.data(), path);
    EXPECT_EQ(std::memcmp(now.data(), before.data(), sizeof(double) * rows * cols), 0) << static_cast<int>(path);
  }
}

TEST(WeightedSum, SeveralSumsAtOnceAreEachTheSingleSumBitForBit) {
  // weighted_sums loads each element once for up to four sums (m = 9) and falls back to one
  // weighted_sum per output otherwise; counts 1..9 cover full and partial groups of four.
  for (int m : {5, 9, 17}) {
    const std::size_t size = 1031;
    const Case k = make_case(m, size, 77u * m);
    for (int count = 1; count <= 9; ++count) {
      std::vector<double> c;
      for (int s = 0; s < count; ++s)
        for (int j = 0; j < m; ++j) c.push_back(k.c[j] * (1.0 + 0.1 * s) - 0.01 * s * j);
      for (SumPath path : paths()) {
        std::vector<std::vector<double>> outs(count, std::vector<double>(size, NAN));
        std::vector<double*> out_ptrs;
        for (auto& o : outs) out_ptrs.push_back(o.data());
        weighted_sums(c.data(), count, k.terms.data(), m, size, out_ptrs.data(), path);
        for (int s = 0; s < count; ++s) {
          std::vector<double> one(size);
          weighted_sum(c.data() + s * m, k.terms.data(), m, size, one.data(), SumPath::baseline);
          EXPECT_EQ(std::memcmp(one.data(), outs[s].data(), sizeof(double) * size), 0)
              << "m = " << m << ", count = " << count << ", sum " << s << ", path " << static_cast<int>(path);
        }
      }
    }
  }
}

TEST(WeightedSum, RefusesNoTermsAndAnAvxPathTheCpuLacks) {
  double out = 0;
  EXPECT_THROW(weighted_sum(nullptr, nullptr, 0, 1, &out), std::logic_error);
  if (!avx_available()) {
    const double c = 1, a = 2;
    const double* terms[] = {&a};
    EXPECT_THROW(weighted_sum(&c, terms, 1, 1, &out, SumPath::avx), std::logic_error);
  }
}

}  // namespace
}  // namespace buckle::simulate
