#pragma once
// The Saltelli design of a sobol sweep (Sobol sensitivity indices, io/sobol_indices.h).
//
// P parameters, base size N (a power of two). Points x_0 .. x_{N-1} of the 2P-dimensional
// Sobol sequence (boost::random::sobol, Joe-Kuo direction numbers; x_0 = 0, Boost's engine
// starts at x_1, so point k >= 1 is engine.seed(k - 1)), each coordinate a 64-bit integer
// x = sum_{b=1..64} x_b 2^-b, randomised per dimension d by Matousek's (1998) linear matrix
// scrambling and a digital shift:
//   y_d = L_d x_d (+) e_d   over GF(2): digit b of y is e_db + sum_{c <= b} L_d[b][c] x_c mod 2,
// L_d lower triangular with unit diagonal (each output digit depends on the input digits of the
// same and higher weight, so a (t, m, s)-net stays one) and its entries below the diagonal and
// the shift e_d uniform random bits. The bits come from RandomStream(seed, kScrambleStream): per
// dimension d = 0 .. 2P - 1 in order, for each output digit b = 2 .. 64 one 64-bit draw masked
// to the bits above it, then one draw for e_d. A coordinate as u in the open (0, 1):
//   u = (floor(y / 2^11) + 1/2) 2^-53   (the top 53 bits and half a grid step).
// A_k = (u_k,0 .. u_k,P-1) and B_k = (u_k,P .. u_k,2P-1).
//
// Plan order: index i is group k = i / (P + 2), role r = i % (P + 2):
//   r = 0      A_k
//   r = 1      B_k
//   r = 2 + j  AB^(j)_k: A_k with column j taken from B_k
// Every coordinate goes through its parameter's inverse CDF (study/distributions.h). The
// design stores the scrambling (2P x 64 row masks and 2P shifts) and Boost's engine, nothing per
// sample: a row is computed from its point when asked for.

#include <boost/random/sobol.hpp>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace buckle::study {

struct SaltelliDesign {
  // Reserved stream index of the scrambling draws (sampling.h: 2^62 + j are the Latin
  // hypercube's permutations, j < 3667).
  static constexpr uint64_t kScrambleStream = (uint64_t{1} << 62) + (uint64_t{1} << 61);

  SaltelliDesign(std::size_t n_parameters, uint64_t study_seed);

  std::size_t n_parameters() const { return n_parameters_; }
  // u of plan index i for parameter j (see above), in (0, 1).
  double unit(long long i, std::size_t j) const;
  // All P values u of plan index i.
  std::vector<double> unit_row(long long i) const;
  // Coordinate d (0 .. 2P - 1) of scrambled point k as u in (0, 1).
  double point_unit(long long k, std::size_t d) const;
  // The scrambled 64-bit coordinate d of point k (y_d above).
  uint64_t scrambled(long long k, std::size_t d) const;

 private:
  uint64_t raw(long long k, std::size_t d) const;  // x_d of point k, unscrambled
  uint64_t scramble(uint64_t x, std::size_t d) const;
  std::size_t n_parameters_;
  boost::random::sobol engine_;           // 2P dimensions, at x_1
  std::vector<uint64_t> rows_;            // [2P x 64]: row of output digit at bit q, L_d as masks
  std::vector<uint64_t> shifts_;          // [2P]
};

// The dimension d of the 2P-dimensional point that gives parameter j in role r (see above).
std::size_t saltelli_dimension(std::size_t n_parameters, std::size_t role, std::size_t j);

}  // namespace buckle::study
