// buckle run STUDY [-o FILE.h5] [--threads N] [--resume] [--shard K/N] [--dry-run] [--samples N]
//            [--force] [--quiet] [--json]: every sample of the study into one results file, then
//            its headline (count, mean, quantiles of F_max and F_max_eigen, and what a sobol,
//            morris, nested or copula design adds: run_headline.h).

#include <algorithm>
#include <array>
#include <cstdio>
#include <regex>
#include <string>
#include <vector>

#include "buckle_version.h"
#include "engine/cli/cli_common.h"
#include "engine/cli/commands.h"
#include "engine/cli/run_headline.h"
#include "engine/cli/study_arguments.h"
#include "engine/parallel/mpi_session.h"
#include "engine/runner/batch_runner.h"
#include "engine/study/study_parser.h"

namespace buckle::cli {
namespace {

struct RunCommandOptions {
  StudyArguments study;
  std::string shard = "1/1";
  bool dry_run = false;
  bool json = false;
  bool no_timing = false;
  study::RunOptions run;
};

// The Spearman correlations of a summarised output, one object per parameter: `parameter`,
// `rho`, and where the summary has them `n` and `interval_95` [low, high] (null where NaN).
nlohmann::json spearman_json(const io::SummarisedQuantity& q, const std::vector<std::string>& names) {
  nlohmann::json list = nlohmann::json::array();
  for (size_t j = 0; j < q.spearman.size(); ++j) {
    nlohmann::json e = {{"parameter", j < names.size() ? names[j] : ""}, {"rho", number_or_null(q.spearman[j])}};
    if (j < q.spearman_n.size()) e["n"] = q.spearman_n[j];
    if (j < q.spearman_ci.size())
      e["interval_95"] = {number_or_null(q.spearman_ci[j].low), number_or_null(q.spearman_ci[j].high)};
    list.push_back(e);
  }
  return list;
}

// /summary/sobol as JSON, the file's names: per output first_order, total, first_order_ci,
// total_ci (per parameter, in column order; null for NaN), groups_used, groups_dropped.
nlohmann::json sobol_json(const io::SobolData& d, const std::vector<std::string>& names) {
  nlohmann::json out = {{"base_size", d.base_size}, {"bootstrap", d.bootstrap}, {"parameters", names}};
  auto list = [](const std::vector<double>& v) {
    nlohmann::json a = nlohmann::json::array();
    for (double x : v) a.push_back(number_or_null(x));
    return a;
  };
  auto pairs = [](const std::vector<std::array<double, 2>>& v) {
    nlohmann::json a = nlohmann::json::array();
    for (const auto& p : v) a.push_back({number_or_null(p[0]), number_or_null(p[1])});
    return a;
  };
  for (const io::SobolQuantity& q : d.quantities)
    out[q.name] = {{"first_order", list(q.first_order)},       {"total", list(q.total)},
                   {"first_order_ci", pairs(q.first_order_ci)}, {"total_ci", pairs(q.total_ci)},
                   {"groups_used", q.groups_used},              {"groups_dropped", q.groups_dropped}};
  return out;
}

// count, mean, std, min, max and quantiles [{level, value}] of one set of statistics.
nlohmann::json stats_json(const io::QuantityStats& st) {
  nlohmann::json quantiles = nlohmann::json::array();
  for (size_t k = 0; k < st.quantiles.size(); ++k)
    quantiles.push_back({{"level", st.quantile_levels[k]}, {"value", number_or_null(st.quantiles[k])}});
  return {{"count", st.count},        {"mean", number_or_null(st.mean)}, {"std", number_or_null(st.std)},
          {"min", number_or_null(st.min)}, {"max", number_or_null(st.max)}, {"quantiles", quantiles}};
}

// /summary/nested as JSON: the outer keys, each outer point's values and n_error, and per
// summarised output one statistics object per outer point.
nlohmann::json nested_json(const io::NestedSummary& n, const std::vector<std::string>& names) {
  nlohmann::json j;
  j["outer_parameters"] =
      std::vector<std::string>(names.begin(), names.begin() + static_cast<std::ptrdiff_t>(n.n_outer_parameters));
  nlohmann::json values = nlohmann::json::array();
  for (size_t o = 0; o < n.points(); ++o)
    values.push_back(std::vector<double>(n.outer_values.begin() + static_cast<std::ptrdiff_t>(o * n.n_outer_parameters),
                                         n.outer_values.begin() + static_cast<std::ptrdiff_t>((o + 1) * n.n_outer_parameters)));
  j["outer_values"] = values;
  j["n_error"] = n.n_error;
  for (const io::NestedQuantity& q : n.quantities) {
    nlohmann::json points = nlohmann::json::array();
    for (const io::QuantityStats& st : q.points) points.push_back(stats_json(st));
    j[q.name] = points;
  }
  return j;
}

// /summary/morris as JSON: levels, trajectories, bootstrap, and per output that was evaluated
// (some effect counted) one object per parameter: `parameter`, `mu`, `mu_star`, `sigma`, `count`,
// `mu_star_ci` [low, high] (null where NaN).
nlohmann::json morris_json(const io::MorrisSummary& m, const std::vector<std::string>& names) {
  nlohmann::json j = {{"levels", m.levels}, {"trajectories", m.trajectories}, {"bootstrap", m.bootstrap}};
  for (const io::MorrisQuantity& q : m.quantities) {
    if (std::none_of(q.count.begin(), q.count.end(), [](int64_t c) { return c > 0; })) continue;
    nlohmann::json list = nlohmann::json::array();
    for (size_t k = 0; k < q.mu.size(); ++k)
      list.push_back({{"parameter", k < names.size() ? names[k] : ""},
                      {"mu", number_or_null(q.mu[k])},
                      {"mu_star", number_or_null(q.mu_star[k])},
                      {"sigma", number_or_null(q.sigma[k])},
                      {"count", q.count[k]},
                      {"mu_star_ci", {number_or_null(q.mu_star_ci[k][0]), number_or_null(q.mu_star_ci[k][1])}}});
    j[q.name] = list;
  }
  return j;
}

// /summary/copula as JSON: the copula's parameters (names), its requested and normal matrices
// and the realised rank correlation over `realised_n` rows, each matrix a list of rows (null
// where NaN).
nlohmann::json copula_json(const io::CopulaSummary& c, const std::vector<std::string>& names) {
  const size_t k = c.layout.columns.size();
  auto matrix = [k](const std::vector<double>& m) {
    nlohmann::json rows = nlohmann::json::array();
    for (size_t a = 0; a < k; ++a) {
      nlohmann::json row = nlohmann::json::array();
      for (size_t b = 0; b < k; ++b) row.push_back(number_or_null(m.at(a * k + b)));
      rows.push_back(row);
    }
    return rows;
  };
  nlohmann::json parameters = nlohmann::json::array();
  for (size_t j : c.layout.columns) parameters.push_back(j < names.size() ? names[j] : "");
  return {{"parameters", parameters},
          {"rank_correlation", matrix(c.layout.rank_correlation)},
          {"normal_correlation", matrix(c.layout.normal_correlation)},
          {"realised_rank_correlation", matrix(c.realised_rank_correlation)},
          {"realised_n", c.n}};
}

// The run as one JSON object (--json): the file, its row counts and the statistics of every
// summarised output (null where there is no value); a nested design's per outer point too.
nlohmann::json run_json(const study::RunReport& r) {
  nlohmann::json stats = nlohmann::json::object();
  for (const io::SummarisedQuantity& q : r.summary.quantities) {
    stats[q.name] = stats_json(q.stats);
    stats[q.name]["spearman"] = spearman_json(q, r.parameter_names);
  }
  if (r.summary.sobol) stats["sobol"] = sobol_json(*r.summary.sobol, r.parameter_names);
  if (r.summary.nested) stats["nested"] = nested_json(*r.summary.nested, r.parameter_names);
  if (r.summary.morris) stats["morris"] = morris_json(*r.summary.morris, r.parameter_names);
  if (r.summary.copula) stats["copula"] = copula_json(*r.summary.copula, r.parameter_names);
  return {{"output", r.output},
          {"rows", r.samples_in_file},
          {"completed", r.summary.n_completed},
          {"ok", r.summary.n_ok},
          {"failed", r.summary.n_error},
          {"computed", r.computed},
          {"from_file", r.already_done},
          {"interrupted", r.interrupted},
          {"wall_time_s", r.wall_time_s},
          {"statistics", stats}};
}

void parse_shard(const std::string& text, study::RunOptions& o) {
  std::smatch m;
  if (!std::regex_match(text, m, std::regex(R"((\d+)/(\d+))")))
    throw CLI::ValidationError("--shard", "must be K/N with 1 <= K <= N, got '" + text + "'");
  const long K = std::stol(m[1]), N = std::stol(m[2]);
  if (K < 1 || N < 1 || K > N || N > 100000)
    throw CLI::ValidationError("--shard", "must be K/N with 1 <= K <= N, got '" + text + "'");
  o.shard_index = static_cast<int>(K);
  o.shard_count = static_cast<int>(N);
}

int run(RunCommandOptions& o) {
  parse_shard(o.shard, o.run);
  o.run.buckle_version = BUCKLE_VERSION;
  o.run.git_commit = BUCKLE_GIT_COMMIT;
  const study::StudyDefinition s = load_study(o.study);
  return study::with_study_positions(s, [&] {
    if (o.dry_run) {
      if (parallel::rank() != 0) return int{kSuccess};  // under mpirun: rank 0 prints the plan
      std::printf("%s", study::describe_plan(s, o.run, true).c_str());
      return int{kSuccess};
    }
    const study::RunReport r = study::run_study(s, o.run);
    if (parallel::rank() != 0) return int{kSuccess};  // MPI: rank 0 reports (main agrees the code)
    if (!o.run.quiet) {
      if (r.interrupted)  // the rows the file holds now, of its plan
        std::fprintf(stderr, "results: %s (%lld of %lld rows done, %lld failed); interrupted: continue with --resume\n",
                     r.output.c_str(), r.already_done + r.computed, r.samples_in_file, r.failed);
      else
        std::fprintf(stderr, "results: %s (%lld samples, %lld failed)\n", r.output.c_str(), r.samples_in_file,
                     r.failed);
      std::fprintf(stderr, "%s", run_headline(r.summary, r.parameter_names).c_str());
    }
    if (o.json) print_json(run_json(r), !o.no_timing);
    if (r.interrupted) return int{kInterrupted};
    return r.failed > 0 ? int{kSomeSamplesFailed} : int{kSuccess};
  });
}

}  // namespace

Handler add_run_command(CLI::App& app) {
  auto o = std::make_shared<RunCommandOptions>();
  CLI::App* cmd = app.add_subcommand(
      "run",
      "Run every sample of a study (sweep, Monte Carlo, ...) into one HDF5 results file.\n"
      "Exit code 0: all samples ok; 1: some samples failed (the file says which and why);\n"
      "2: bad input; 130: interrupted (the file is valid, continue with --resume).\n"
      "Example: buckle run studies/imperfection_grid.toml -o results/grid.h5 --threads 2");
  add_study_arguments(cmd, o->study, true, "study file (TOML)");
  cmd->add_option("-o,--output", o->run.output, "results file (default: [study] output, else results/<study>.h5)")->check(non_empty_path());
  cmd->add_option("--threads", o->run.threads, "worker threads (default: all cores)")->check(CLI::Range(1, 1024));
  cmd->add_flag("--resume", o->run.resume, "continue an interrupted run in the same file");
  cmd->add_option("--shard", o->shard, "run only shard K of N (samples i with i mod N = K-1), e.g. 2/8; a shard without samples (3/3 of 2) gives a valid file of 0 rows");
  cmd->add_flag("--dry-run", o->dry_run, "print the plan and a time estimate (timed on one sample, which is computed once), write no file");
  cmd->add_option("--samples", o->run.samples, "override the sample count (grid: the first N points)")
      ->check(CLI::Range(1LL, 10'000'000LL));
  cmd->add_flag("--force", o->run.force, "overwrite an existing results file");
  cmd->add_flag("--quiet", o->run.quiet, "no progress line");
  cmd->add_flag("--json", o->json, "print the run's counts and statistics as one JSON object on stdout");
  cmd->add_flag("--no-timing", o->no_timing, kNoTimingHelp);
  return [o] { return run(*o); };
}

}  // namespace buckle::cli
