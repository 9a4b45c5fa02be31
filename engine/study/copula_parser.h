#pragma once
// Reads [sweep.copula], the Gaussian copula that makes some distribution parameters of a sweep
// dependent (sampling/gaussian_copula.h says how the samples get it):
//
//   [sweep.copula]
//   parameters = ["model.support_A.k_r_y", "model.support_B.k_r_y"]   # sweep parameters (path)
//   rank_correlation = [[1.0, 0.8], [0.8, 1.0]]                        # requested Spearman rho_S
//
// parameters: k >= 2 distinct `path`s of the sweep's [[sweep.parameter]] entries (a nested
// design's inner ones); rank_correlation: a k x k matrix in the order of `parameters`, symmetric,
// with unit diagonal, entries in [-1, 1] and |rho_S| < 1 off the diagonal. The copula's normal
// correlation matrix R_ab = 2 sin(pi rho_S,ab / 6) (the Spearman correlation of a Gaussian
// copula with correlation r is (6 / pi) asin(r / 2)) must be positive definite (Eigen's LLT).
// Methods: monte_carlo, latin_hypercube, sobol_sequence and nested; refused with single and grid
// (no distributions) and with sobol and morris (their indices and effects assume independent
// inputs). Every refusal is a StudyFileError naming the file, line:column, the key
// (sweep.copula, sweep.copula.parameters, sweep.copula.rank_correlation) and its value.

#include <optional>
#include <string>
#include <toml++/toml.h>

#include "engine/study/sweep_definition.h"
#include "engine/study/toml_reader.h"

namespace buckle::study {

// `node`: the value of [sweep] `copula` (null: no copula). `sweep`: the method and the
// parameters read so far. Fills CopulaSpec::columns with positions in sweep.parameters.
std::optional<CopulaSpec> parse_copula(const toml::node* node, const SweepDefinition& sweep, const std::string& file,
                                       PositionMap& positions);

}  // namespace buckle::study
