#pragma once
// The lifted block maps of a plant family (plant_family.h) evaluated along a ramp, piece by
// piece: the ramp loop's memory-bound step (closed_loop.cc), made cheaper.
//
// The family's interpolant p(F) of the lifted maps is a polynomial of degree m - 1 in F over
// [F_lo, F_hi] (m = 9 nodes for the paper's ramps), and evaluating it costs one pass over all m
// nodes' maps (m matrix axpys) per load segment. On a piece [a, b] of the interval, p is
// replaced by its interpolant of a lower degree d through the piece's d + 1 Chebyshev-Lobatto
// points (both ends among them, so the maps are continuous from piece to piece), held as
// Chebyshev coefficients of the piece,
//   p_d(F) = sum_(l=0)^d C_l T_l(y),   y = (2 F - a - b) / (b - a),   C_l = sum_j tau_lj N_j
// (N_j the nodes' maps; tau from the family's barycentric weights at those points and the
// discrete cosine transform there). As p is smooth, its Chebyshev coefficients on a short piece
// fall off roughly like (piece width / interval width)^l times those on the whole interval, so d
// is small: each segment costs d + 1 axpys, each piece (d + 1) m once when the ramp enters it.
//
// Error bound: with g_k the relative size of the whole interval's coefficients G_k
// (DiscretePlantFamily::lifted_coefficient_bounds) and A_lk the coefficient of T_l(y) in
// T_k(x(y)), x the family's variable, p's coefficients on the piece are sum_k A_lk G_k, so
//   max|C_l(p)| <= b_l = sum_k |A_lk| g_k (relative),   |p - p_d| <= 2 sum_(l>d) b_l
// (Chebyshev-Lobatto interpolation of a polynomial: the dropped coefficients plus their aliases,
// |T_l| <= 1). d is the least degree whose bound is <= min(error_estimate, tolerance -
// error_estimate) of the family: the pieces add at most the family's own estimated
// interpolation error, and the sum stays within its tolerance of the exact maps. (The bound is
// within ~2x of the true coefficient sizes for the paper's families.)
//
// Why not the rest of the tolerance: the controlled ramp's F_max is sensitive to map errors
// that vary on the time scale of the oscillation that grows past the stability boundary (the
// default design: ~20-30 Hz, growing ~100-fold in 50 ms before the deflection limit, the limit
// met at one of its peaks). With a budget of tolerance - error_estimate (~1e-7, errors ~2e-8
// changing over each 160-320 N piece, i.e. 0.16-0.32 s at 1000 N/s) the default design's ramp
// F_max moved by up to 22 N (one period of that oscillation) between piece widths and segment
// lengths; with the budget above, by <= 0.07 N for 128-segment pieces (tests/simulate/
// closed_loop_test.cc, SegmentAndInterpolationConvergence). Errors that vary slowly in F, like
// the family's own, are harmless: 5 nodes (error ~1e-4) moved F_max by 0.5 N.
//
// Pieces form a fixed grid from F_lo (piece i = [F_lo + i w, F_lo + (i+1) w], the last one
// ending at F_hi), so the maps at a load depend only on the family, w and the load, never on
// which loads were asked for before: deterministic for any order of evaluation.
//
// Not thread-safe (one per ramp); the family it reads is shared and read-only.

#include <Eigen/Dense>
#include <vector>

#include "engine/simulate/plant_family.h"

namespace buckle::simulate {

class LiftedPieces {
 public:
  // piece_width_N > 0; a width >= F_hi - F_lo gives a single piece.
  LiftedPieces(const DiscretePlantFamily& family, double piece_width_N);

  // The lifted maps at load F (clamped to the family's interval); expands F's piece on entry.
  void evaluate(double axial_load_N, LiftedPlant& block);

  int pieces() const { return pieces_; }
  int degree() const { return degree_; }                  // d of the piece expanded last
  double error_bound() const { return bound_; }      // its |p - p_d| bound, relative
  int expansions() const { return expansions_; }          // pieces expanded so far
  double piece_lo(int i) const;
  double piece_hi(int i) const;

 private:
  void expand(int piece);

  const DiscretePlantFamily& family_;
  double width_ = 0;
  int pieces_ = 1, current_ = -1, degree_ = 0, expansions_ = 0;
  double bound_ = 0;
  std::vector<Eigen::MatrixXd> top_, out_;  // C_0 .. C_d of the current piece
  std::vector<double> T_;                   // T_l(y) scratch
};

}  // namespace buckle::simulate
