#pragma once
// Dependent sweep parameters through a Gaussian copula (the Nataf transform): [sweep.copula]
// names k >= 2 distribution parameters and their requested Spearman rank correlation matrix
// rho_S (k x k, sweep_definition.h CopulaSpec); every other parameter stays independent and
// every marginal stays the distribution its [[sweep.parameter]] entry gives.
//
// The copula's matrix. For a pair (Z_a, Z_b) of standard normals with correlation r, the ranks
// of any increasing functions of them have Spearman correlation (6 / pi) asin(r / 2)
// (Pearson 1907; Kruskal 1958), so the requested rho_S is met exactly (in the limit of many
// samples) by
//     R_ab = 2 sin(pi rho_S,ab / 6),
// which the parser computes and checks to be symmetric positive definite; L is its Cholesky
// factor, R = L L^T (lower triangular, positive diagonal; Eigen's LLT).
//
// One sample. The method gives the sample's independent uniforms u_j in (0, 1), one per
// parameter j (monte_carlo: draw j of the sample's stream; latin_hypercube: its stratum point;
// sobol_sequence: coordinate j of its Sobol point; sampling.h). For the copula's parameters
// c_1 .. c_k (in the order of `parameters`):
//     z_a  = Phi^-1(u_{c_a})                 independent standard normals
//     z'_a = sum_{b <= a} L_ab z_b           correlated: cov(z') = L L^T = R
//     u'_{c_a} = Phi(z'_a)                   uniform marginals, Gaussian copula with matrix R
// and each parameter's value is its inverse CDF at u' (distributions.h), F_j^-1(u'_j); the
// other columns keep u_j. Phi and Phi^-1 are normal_cdf / normal_quantile of distributions.h.
// u' is kept in [2^-53, 1 - 2^-53], the range of a sample stream's open uniforms: Phi rounds to
// 0 or 1 only beyond 8.2 standard deviations (probability 2e-16), where an unbounded
// distribution's inverse CDF would be infinite.
// The sum runs in index order b = 1 .. a, so a sample's values do not depend on the thread,
// shard or MPI rank that computes them.
//
// What it does to the methods. monte_carlo and sobol_sequence: each sample transformed alone.
// latin_hypercube: the strata of the copula's parameters are not kept (u' of a column is no
// longer one point per stratum; its marginal is still exact), the other columns keep theirs.
// The realised rank correlation of n samples scatters around rho_S with a standard error of
// about (1 - rho_S^2) sqrt(1.06 / n) (the Fisher z interval of io/spearman_interval.h: 0.008
// for rho_S = 0.8 and n = 2000); the results file records it (/summary/copula).

#include <cstddef>
#include <vector>

#include <Eigen/Dense>

#include "engine/study/sweep_definition.h"

namespace buckle::study {

struct GaussianCopula {
  std::vector<std::size_t> parameters;    // c_1 .. c_k: positions in the plan's parameters
  std::vector<double> rank_correlation;    // rho_S [k x k] row-major, as requested
  std::vector<double> normal_correlation;  // R [k x k] row-major
  Eigen::MatrixXd cholesky;                // L [k x k], lower triangular, L L^T = R

  // From a parsed spec (normal_correlation must be positive definite: the parser checked it;
  // throws std::invalid_argument otherwise).
  explicit GaussianCopula(const CopulaSpec& spec);

  // u: the sample's independent uniforms, one per parameter of the plan (each in (0, 1)); on
  // return the copula's entries hold u' (above), the others are unchanged.
  void apply(std::vector<double>& u) const;
  // True if parameter j is one of the copula's.
  bool has_parameter(std::size_t j) const;
};

}  // namespace buckle::study
