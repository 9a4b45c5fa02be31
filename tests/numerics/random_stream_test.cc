// Tests of engine/sampling/random_stream: SplitMix64 against its published reference outputs, the
// counter-based streams built on it, and the uniform doubles.
//
// Reference values (independent of this code base): Rosetta Code, "Pseudo-random
// numbers/Splitmix64" (the task text gives the first five outputs of the reference generator,
// Vigna's splitmix64.c, for seed 1234567, and the counts of floor(5 next_float()) over 100000
// draws for seed 987654321); the first output for seed 0 (0xe220a8397b1dcdaf) is the value quoted
// by several independent implementations. All of them were also reproduced once with a separate
// Python implementation of splitmix64.c (arbitrary-precision integers masked to 64 bits), which
// agrees with the published numbers.

#include "engine/numerics/random_stream.h"

#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <set>

namespace buckle::study {
namespace {

constexpr uint64_t kGolden = 0x9E3779B97F4A7C15ULL;

// The reference generator is stateful: x += golden; return mix(x). buckle's splitmix64(z) is
// mix(z + golden), so output k (0-based) of the reference generator seeded with s is
// splitmix64(s + k * golden).
TEST(SplitMix64, MatchesThePublishedReferenceOutputsForSeed1234567) {
  const std::array<uint64_t, 5> expected = {6457827717110365317ULL, 3203168211198807973ULL,
                                            9817491932198370423ULL, 4593380528125082431ULL,
                                            16408922859458223821ULL};
  for (uint64_t k = 0; k < expected.size(); ++k)
    EXPECT_EQ(splitmix64(1234567ULL + k * kGolden), expected[k]) << "output " << k;
}

TEST(SplitMix64, FirstOutputForSeedZero) { EXPECT_EQ(splitmix64(0), 0xe220a8397b1dcdafULL); }

// A stream's draws are the reference generator seeded with the stream key, starting at its
// second output (header: draw k = 1, 2, ... of stream s is splitmix64(s + k golden)).
TEST(RandomStream, DrawsAreTheReferenceSequenceOfTheKey) {
  RandomStream s(uint64_t{1234567});
  EXPECT_EQ(s.key(), 1234567u);
  EXPECT_EQ(s.next_u64(), 3203168211198807973ULL);
  EXPECT_EQ(s.next_u64(), 9817491932198370423ULL);
  EXPECT_EQ(s.next_u64(), 4593380528125082431ULL);
  EXPECT_EQ(s.next_u64(), 16408922859458223821ULL);
}

// Rosetta Code's second task: seed 987654321, floor(5 u) over 100000 draws. The reference
// next_float is next_int / 2^64, buckle's uniform() the top 53 bits times 2^-53; both give the
// the same floor(5 u) unless a draw sits within 2^-53 of a multiple of 1/5 (the one-off Python
// run gives the published counts both ways). The stream draws start at reference output 1, so
// the first reference output is taken with splitmix64() directly.
TEST(RandomStream, UniformCountsMatchTheRosettaReference) {
  std::array<int, 5> counts{};
  const auto to_unit = [](uint64_t x) { return static_cast<double>(x >> 11) * 0x1.0p-53; };
  ++counts[static_cast<size_t>(5 * to_unit(splitmix64(987654321ULL)))];
  RandomStream s(uint64_t{987654321});
  for (int i = 1; i < 100000; ++i) ++counts[static_cast<size_t>(5 * s.uniform())];
  EXPECT_EQ(counts, (std::array<int, 5>{20027, 19892, 20073, 19978, 20030}));
}

TEST(RandomStream, UniformIsInTheHalfOpenUnitIntervalOnThe53BitGrid) {
  RandomStream s(7, 3);
  double lo = 1, hi = 0;
  for (int i = 0; i < 200000; ++i) {
    const double u = s.uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    // On the 2^-53 grid: u * 2^53 is an integer (exact in double).
    ASSERT_EQ(u * 0x1.0p53, static_cast<double>(static_cast<uint64_t>(u * 0x1.0p53)));
    lo = std::min(lo, u);
    hi = std::max(hi, u);
  }
  // 2e5 uniform draws: P(min > 1e-4) = (1 - 1e-4)^2e5 = e^-20, so these cannot fail by chance.
  EXPECT_LT(lo, 1e-4);
  EXPECT_GT(hi, 1 - 1e-4);
  RandomStream t(7, 3);
  for (int i = 0; i < 1000; ++i) {
    const double u = t.open_uniform();
    ASSERT_GT(u, 0.0);
    ASSERT_LT(u, 1.0);
  }
}

TEST(RandomStream, KeyIsDerivedFromSeedAndIndexOnly) {
  // key = splitmix64(splitmix64(seed) ^ index) (random_stream.h).
  EXPECT_EQ(RandomStream(42, 5).key(), splitmix64(splitmix64(42) ^ 5));
  EXPECT_EQ(RandomStream(0, 0).key(), splitmix64(0xe220a8397b1dcdafULL));
  // Two streams with the same (seed, index) are the same sequence.
  RandomStream a(42, 5), b(42, 5);
  for (int i = 0; i < 100; ++i) ASSERT_EQ(a.next_u64(), b.next_u64());
}

TEST(RandomStream, StreamsOfDifferentSeedOrIndexDiffer) {
  // 50 x 200 (seed, index) pairs: all keys and all first draws distinct (a collision of two
  // 64-bit values among 1e4 has probability ~ 1e8 / 2^65 ~ 3e-12), and neighbouring streams
  // share no draw among their first 100.
  std::set<uint64_t> keys, first;
  for (uint64_t seed = 1; seed <= 50; ++seed)
    for (uint64_t index = 0; index < 200; ++index) {
      RandomStream s(seed, index);
      keys.insert(s.key());
      first.insert(s.next_u64());
    }
  EXPECT_EQ(keys.size(), 50u * 200u);
  EXPECT_EQ(first.size(), 50u * 200u);
  std::set<uint64_t> draws;
  for (uint64_t index = 0; index < 3; ++index) {
    RandomStream s(1, index);
    for (int k = 0; k < 100; ++k) draws.insert(s.next_u64());
  }
  EXPECT_EQ(draws.size(), 300u);
}

}  // namespace
}  // namespace buckle::study
