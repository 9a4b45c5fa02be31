#include "engine/numerics/random_stream.h"

namespace buckle::study {

namespace {
constexpr uint64_t kGolden = 0x9E3779B97F4A7C15ULL;
}

uint64_t splitmix64(uint64_t z) {
  z += kGolden;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

RandomStream::RandomStream(uint64_t seed, uint64_t index) : key_(splitmix64(splitmix64(seed) ^ index)) {}

uint64_t RandomStream::next_u64() { return splitmix64(key_ + (++counter_) * kGolden); }

double RandomStream::uniform() { return static_cast<double>(next_u64() >> 11) * 0x1.0p-53; }

double RandomStream::open_uniform() {
  for (;;) {
    const double u = uniform();
    if (u > 0.0) return u;
  }
}

}  // namespace buckle::study
