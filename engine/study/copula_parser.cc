#include "engine/study/copula_parser.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "engine/study/suggestion.h"

namespace buckle::study {
namespace {

std::string fmt(double x) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.6g", x);
  return buffer;
}

// "[a][b]", appended piece by piece: GCC 12 warns falsely (-Wrestrict) on "[" + std::string.
std::string entry(std::size_t a, std::size_t b) {
  std::string s = "[";
  s += std::to_string(a);
  s += "][";
  s += std::to_string(b);
  s += ']';
  return s;
}

// Why a method takes no copula ("" if it takes one).
std::string refusal(SweepMethod m) {
  switch (m) {
    case SweepMethod::monte_carlo:
    case SweepMethod::latin_hypercube:
    case SweepMethod::sobol_sequence:
    case SweepMethod::nested: return "";
    case SweepMethod::single: return "method = \"single\" has no sweep parameters to make dependent";
    case SweepMethod::grid:
      return "method = \"grid\" takes its parameters' values as listed, not from distributions; a copula needs "
             "monte_carlo, latin_hypercube, sobol_sequence or nested";
    case SweepMethod::sobol:
      return "method = \"sobol\": Sobol indices assume independent inputs (a copula would make them meaningless); "
             "use monte_carlo, latin_hypercube or sobol_sequence for dependent inputs";
    case SweepMethod::morris:
      return "method = \"morris\": Morris elementary effects assume independent inputs (a copula would bend the "
             "trajectories); use monte_carlo, latin_hypercube or sobol_sequence for dependent inputs";
  }
  return "is not supported for this method";
}

class CopulaReader {
 public:
  CopulaReader(const toml::table& t, const SweepDefinition& sweep, const std::string& file, PositionMap& positions)
      : table_(t), sweep_(sweep), file_(file), reader_(&t, "sweep.copula.", file, positions) {}

  CopulaSpec read() {
    CopulaSpec c;
    c.position = position_of(table_);
    read_parameters(c);
    read_matrix(c);
    reader_.finish();
    return c;
  }

 private:
  [[noreturn]] void missing(const char* key, const std::string& reason) const {
    throw StudyFileError(file_, position_of(table_), std::string("sweep.copula.") + key, "", reason);
  }

  void read_parameters(CopulaSpec& c) {
    const toml::node* node = reader_.take("parameters");
    if (!node)
      missing("parameters", "is missing: name the dependent sweep parameters by their path, e.g. parameters = "
                            "[\"model.support_A.k_r_y\", \"model.support_B.k_r_y\"]");
    const toml::array* a = node->as_array();
    if (!a) reader_.fail(*node, "parameters", "must be an array of sweep parameter paths (strings)");
    std::vector<std::string> distribution_paths;
    for (const SweepParameter& p : sweep_.parameters) distribution_paths.push_back(p.path);
    for (const toml::node& e : *a) {
      const auto path = e.value<std::string>();
      if (!path || !e.is_string()) reader_.fail(e, "parameters", "must contain sweep parameter paths (strings)");
      const auto at = std::find(distribution_paths.begin(), distribution_paths.end(), *path);
      if (at == distribution_paths.end()) refuse_name(e, *path, distribution_paths);
      const auto j = static_cast<std::size_t>(at - distribution_paths.begin());
      if (std::find(c.columns.begin(), c.columns.end(), j) != c.columns.end())
        reader_.fail(e, "parameters", "is listed twice (each parameter once)");
      c.columns.push_back(j);
    }
    if (c.columns.size() < 2)
      reader_.fail(*node, "parameters", "names " + std::to_string(c.columns.size()) +
                                            " parameter(s); a copula couples at least 2");
  }

  [[noreturn]] void refuse_name(const toml::node& e, const std::string& path, const std::vector<std::string>& paths) {
    for (const SweepParameter& p : sweep_.outer)
      if (p.path == path || std::find(p.tied.begin(), p.tied.end(), path) != p.tied.end())
        reader_.fail(e, "parameters", "is an outer key of the nested design (grid values), not a distribution "
                                      "parameter; a copula couples the inner parameters");
    for (const SweepParameter& p : sweep_.parameters)
      if (std::find(p.tied.begin(), p.tied.end(), path) != p.tied.end())
        reader_.fail(e, "parameters", "is tied to " + p.path + " (tie = [...]); name the parameter's path, \"" +
                                          p.path + "\"");
    reader_.fail(e, "parameters", "is not a distribution parameter of this sweep (the path of a [[sweep.parameter]]"
                                  " entry)" + did_you_mean(path, paths));
  }

  // The value of a matrix entry (a TOML integer or float).
  double number(const toml::node& e, std::size_t a, std::size_t b) {
    if (const auto* d = e.as_floating_point()) return d->get();
    if (const auto* i = e.as_integer()) return static_cast<double>(i->get());
    reader_.fail(e, "rank_correlation", "entry " + entry(a, b) + " must be a number");
  }

  void read_matrix(CopulaSpec& c) {
    const std::size_t k = c.columns.size();
    const toml::node* node = reader_.take("rank_correlation");
    const std::string shape = std::to_string(k) + " x " + std::to_string(k);
    if (!node)
      missing("rank_correlation", "is missing: the " + shape + " matrix of Spearman rank correlations of the " +
                                      std::to_string(k) + " parameters, e.g. [[1.0, 0.8], [0.8, 1.0]] for 2");
    const toml::array* rows = node->as_array();
    if (!rows || rows->size() != k)
      reader_.fail(*node, "rank_correlation", "must be a " + shape + " matrix (an array of " + std::to_string(k) +
                                                  " rows, one per parameter), not " +
                                                  (rows ? std::to_string(rows->size()) + " rows" : "a single value"));
    std::vector<const toml::node*> nodes(k * k);
    c.rank_correlation.assign(k * k, 0.0);
    for (std::size_t a = 0; a < k; ++a) {
      const toml::node& row_node = *rows->get(a);
      const toml::array* row = row_node.as_array();
      if (!row || row->size() != k)
        reader_.fail(row_node, "rank_correlation", "row " + std::to_string(a) + " must hold " + std::to_string(k) +
                                                       " numbers (a " + shape + " matrix), not " +
                                                       (row ? std::to_string(row->size()) : std::string("a single value")));
      for (std::size_t b = 0; b < k; ++b) {
        const toml::node& e = *row->get(b);
        const double v = number(e, a, b);
        if (!(v >= -1 && v <= 1))
          reader_.fail(e, "rank_correlation", "entry " + entry(a, b) + " is outside [-1, 1]");
        if (a == b && v != 1)
          reader_.fail(e, "rank_correlation", "diagonal entry " + entry(a, a) +
                                                  " must be 1 (a parameter's rank correlation with itself)");
        if (a != b && std::abs(v) == 1)
          reader_.fail(e, "rank_correlation", "entry " + entry(a, b) + " is " + fmt(v) +
                                                  ": perfect rank correlation makes the copula degenerate; use "
                                                  "|rho| < 1 (or tie = [...] for keys that take one value)");
        nodes[a * k + b] = &e;
        c.rank_correlation[a * k + b] = v;
      }
    }
    for (std::size_t a = 0; a < k; ++a)
      for (std::size_t b = 0; b < a; ++b)
        if (c.rank_correlation[a * k + b] != c.rank_correlation[b * k + a])
          reader_.fail(*nodes[a * k + b], "rank_correlation",
                       "is not symmetric: entry " + entry(a, b) + " = " + fmt(c.rank_correlation[a * k + b]) +
                           ", entry " + entry(b, a) + " = " + fmt(c.rank_correlation[b * k + a]));
    c.normal_correlation.assign(k * k, 0.0);
    Eigen::MatrixXd R(static_cast<Eigen::Index>(k), static_cast<Eigen::Index>(k));
    for (std::size_t a = 0; a < k; ++a)
      for (std::size_t b = 0; b < k; ++b) {
        const double r = a == b ? 1.0 : 2 * std::sin(std::numbers::pi * c.rank_correlation[a * k + b] / 6);
        c.normal_correlation[a * k + b] = r;
        R(static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(b)) = r;
      }
    if (Eigen::LLT<Eigen::MatrixXd>(R).info() != Eigen::Success) {
      const double smallest = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(R, Eigen::EigenvaluesOnly).eigenvalues()(0);
      reader_.fail(*node, "rank_correlation",
                   "is not positive definite as a Gaussian copula: its normal correlation matrix R_ab = 2 sin(pi "
                   "rho_ab / 6) has the smallest eigenvalue " + fmt(smallest) +
                       " (these rank correlations contradict each other)");
    }
  }

  const toml::table& table_;
  const SweepDefinition& sweep_;
  std::string file_;
  TomlReader reader_;
};

}  // namespace

std::optional<CopulaSpec> parse_copula(const toml::node* node, const SweepDefinition& sweep, const std::string& file,
                                       PositionMap& positions) {
  if (!node) return std::nullopt;
  const toml::table* t = node->as_table();
  if (!t)
    throw StudyFileError(file, position_of(*node), "sweep.copula", node_text(*node),
                         "must be a table: [sweep.copula] with parameters = [...] and rank_correlation = [[...]]");
  if (const std::string why = refusal(sweep.method); !why.empty())
    throw StudyFileError(file, position_of(*node), "sweep.copula", "", "a Gaussian copula makes inputs dependent, but " + why);
  return CopulaReader(*t, sweep, file, positions).read();
}

}  // namespace buckle::study
