#pragma once
// Reproducible random numbers: every sample of a study draws from its own stream, derived from
// (study seed, sample index) only, so a sample's values do not depend on thread count, order
// of completion, sharding or resume.
//
// Generator: SplitMix64 (Steele, Lea & Flood 2014) used counter-based. With mix() its output
// function and golden = 0x9E3779B97F4A7C15, splitmix64(z) = mix(z + golden) is the reference
// generator's first output for seed z; draw k = 1, 2, ... of stream s is splitmix64(s + k golden)
// = mix(s + (k + 1) golden) (the reference sequence of seed s from its second output on), and
// the stream key is s = splitmix64(splitmix64(seed) ^ index). Uniform doubles take the top 53 bits: [0, 1) on the 2^-53 grid.
// Hand-written on purpose: std::*_distribution are implementation-defined, and results files
// must reproduce across compilers and standard libraries.
//
// Stream indices of one study (sample indices stay below SweepDefinition::kMaxSamples = 10^7):
//   i                        sample i's own stream (every method)
//   2^62 + j                 latin_hypercube: the strata permutation of parameter j
//   2^62 + 2^61              sobol: the Saltelli design's scrambling (saltelli_design.h)
//   2^62 + 2^61 + t          morris: trajectory t (morris_design.h)
//   2^62 + 2^61 + 2^60       morris: seeds the bootstrap of mu* (morris_design.h)
//   2^62 + 2^60 + b          sobol: bootstrap replicate b (io/sobol_indices.h)
// and, keyed by a sample's own stream key K = RandomStream(seed, i).key():
//   RandomStream(K, 1)       the sample's gauge noise (evaluation/sample_evaluation.h)
// A study has one method, so the sobol and morris indices that coincide never meet.

#include <cstdint>

namespace buckle::study {

uint64_t splitmix64(uint64_t x);

class RandomStream {
 public:
  RandomStream(uint64_t study_seed, uint64_t sample_index);
  explicit RandomStream(uint64_t key) : key_(key) {}

  uint64_t key() const { return key_; }
  uint64_t next_u64();
  double uniform();       // [0, 1)
  double open_uniform();  // (0, 1): for inverse CDFs

 private:
  uint64_t key_;
  uint64_t counter_ = 0;
};

}  // namespace buckle::study
