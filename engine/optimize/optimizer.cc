#include "engine/optimize/optimizer.h"

#include <omp.h>
#include <unistd.h>

#include <algorithm>
#include <bit>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "engine/io/results_file.h"
#include "engine/io/summary.h"
#include "engine/simulate/stability.h"
#include "engine/runner/batch_runner.h"
#include "engine/runner/interrupt.h"
#include "engine/optimize/best_study_text.h"
#include "engine/optimize/optimization_resume.h"
#include "engine/optimize/stop_reason.h"
#include "engine/optimize/nlopt_driver.h"
#include "engine/evaluation/nominal.h"
#include "engine/study/parameter_paths.h"
#include "engine/runner/progress.h"
#include "engine/evaluation/sample_evaluation.h"
#include "engine/evaluation/robust_margins.h"
#include "engine/evaluation/sample_row.h"
#include "engine/sampling/sampling.h"

#ifdef BUCKLE_WITH_MPI
#include <optional>

#include "engine/parallel/mpi_session.h"
#include "engine/parallel/mpi_design_group.h"
#include "engine/parallel/mpi_wire.h"
#endif

namespace buckle::study {
namespace {

using Clock = std::chrono::steady_clock;

double elapsed(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// F_max of one evaluation input by the objective's quantity; the stability search with the
// study's [evaluate] scan step and tolerance (as `buckle run` does); `threads` for its scan (the
// nominal objective: one design at a time; inner samples are parallel already and use 1).
double design_quantity(const EvaluationInput& in, OptimizeObjective objective, const EvaluateParameters& ev,
                       PlantCache& cache, int threads = 1) {
  const auto truth =
      cache.truth(in, objective == OptimizeObjective::ramp ? TruthUse::ramp : TruthUse::frozen_load);
  const auto schedule = cache.schedule(in);  // throws control::DesignFailure
  if (objective == OptimizeObjective::ramp) {
    control::SampledController controller(in.controller, std::make_shared<control::GainSchedule>(*schedule));
    return simulate::simulate_ramp(*truth, &controller, ramp_setup(in)).F_max_N;
  }
  control::GainSchedule own(*schedule);
  if (objective == OptimizeObjective::robust_margins)
    return robust_margins(in, *truth, &own, ev).boundary.value().F_max_robust_N;
  simulate::BoundaryOptions bo;
  bo.F_start_N = in.load.start_N;
  bo.F_end_N = in.load.end_N;
  bo.scan_step_N = ev.eigen_scan_step_N;
  bo.tolerance_N = ev.eigen_tolerance_N;
  bo.threads = threads;
  return simulate::stability_boundary(*truth, &own, in.controller, bo).F_crossing_N;
}

double aggregate(std::vector<double> v, RobustMeasure m, double q) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  switch (m) {
    case RobustMeasure::none:
    case RobustMeasure::mean: {
      double s = 0;
      for (double x : v) s += x;
      return s / static_cast<double>(v.size());
    }
    case RobustMeasure::quantile: return io::quantile_linear(v, q);
    case RobustMeasure::min: return v.front();
  }
  return NAN;
}

// The design objective with its caches: the inner Monte Carlo (drawn once: common random
// numbers) and the truth plants of the inner samples, which do not change between evaluations.
class DesignObjective {
 public:
  DesignObjective(const StudyDefinition& study, int threads)
      : study_(study), threads_(threads),
        cache_(static_cast<size_t>(std::max(4, study.optimize.robust == RobustMeasure::none
                                                   ? 4 : study.optimize.inner_samples + 4))) {
    if (study.optimize.robust != RobustMeasure::none)
      inner_ = build_plan(study.sweep, static_cast<uint64_t>(study.optimize.seed), study.optimize.inner_samples);
  }

  EvaluationRecord operator()(const std::vector<double>& values) {
    const auto t0 = Clock::now();
    EvaluationRecord r;
    r.variables = values;
    const StudyDefinition s = with_design(study_, values);
    const OptimizeDefinition& o = study_.optimize;
    try {
      if (o.robust == RobustMeasure::none) {
        StudyDefinition single = s;
        single.sweep = SweepDefinition{};
        const SamplePlan plan = build_plan(single.sweep, 0);
        r.objective = design_quantity(sample_input(single, plan, 0), o.objective, study_.evaluate, cache_, threads_);
      } else {
        const long long n = inner_.samples;
        std::vector<double> values_i(static_cast<size_t>(n), NAN);
        std::vector<std::string> errors(static_cast<size_t>(n));
#ifdef BUCKLE_WITH_MPI
        if (distributed_) {
          inner_on_ranks(s, values, values_i, errors);
        } else
#endif
        {
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads_)
        for (long long i = 0; i < n; ++i) {
          try {
            values_i[i] = design_quantity(sample_input(s, inner_, i), o.objective, study_.evaluate, cache_);
          } catch (const std::exception& e) {
            errors[i] = e.what();
          }
        }
        }
        // A failed inner sample counts as the start load (the design lost the beam at once).
        for (long long i = 0; i < n; ++i)
          if (!errors[i].empty()) {
            values_i[i] = study_.load.start_N;
            if (r.message.empty()) r.message = "inner sample " + std::to_string(i) + ": " + errors[i];
          }
        r.objective = aggregate(values_i, o.robust, o.quantile);
      }
      if (!std::isfinite(r.objective)) throw std::runtime_error("non-finite objective");
    } catch (const std::exception& e) {
      r.ok = false;
      r.message = e.what();
      r.objective = study_.load.start_N;
    }
    r.F_max_N = r.objective;
    r.time_s = elapsed(t0);
    return r;
  }

#ifdef BUCKLE_WITH_MPI
  // Robust objectives split their inner Monte Carlo over the MPI ranks (parallel/mpi_design_group.h).
  void distribute() { distributed_ = true; }

 private:
  // Rank 0 announces the design; every rank evaluates its share; rank 0 collects the values
  // and errors of all (the other ranks' vectors keep only their own share).
  void inner_on_ranks(const StudyDefinition& s, const std::vector<double>& design, std::vector<double>& values_i,
                      std::vector<std::string>& errors) {
    if (parallel::rank() == 0) mpi::send_design_command(mpi::DesignCommand::evaluate, design);
    const std::vector<long long> mine = mpi::share_of_rank(inner_.samples);
    const long long m = static_cast<long long>(mine.size());
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads_)
    for (long long k = 0; k < m; ++k) {
      const long long i = mine[k];
      try {
        values_i[i] = design_quantity(sample_input(s, inner_, i), study_.optimize.objective, study_.evaluate, cache_);
      } catch (const std::exception& e) {
        errors[i] = e.what();
      }
    }
    parallel::ByteWriter w;
    for (const long long i : mine) {
      w.put<int64_t>(i);
      w.put<double>(values_i[i]);
      w.put_string(errors[i]);
    }
    const std::vector<parallel::Bytes> parts = mpi::gather_bytes(w.take());
    for (size_t r = 1; r < parts.size(); ++r) {
      parallel::ByteReader in(parts[r]);
      while (!in.at_end()) {
        const int64_t i = in.get<int64_t>();
        values_i.at(static_cast<size_t>(i)) = in.get<double>();
        errors.at(static_cast<size_t>(i)) = in.get_string();
      }
    }
  }
  bool distributed_ = false;
#endif

 private:
  const StudyDefinition& study_;
  int threads_;
  PlantCache cache_;
  SamplePlan inner_;
};

// The design as the confirmation runs it: ramp (and eigen for an eigen objective), no passive.
StudyDefinition confirmation_study(const StudyDefinition& study, const std::vector<double>& values) {
  StudyDefinition s = with_design(study, values);
  s.evaluate.mode = study.optimize.objective == OptimizeObjective::ramp ? EvaluateMode::ramp : EvaluateMode::both;
  s.evaluate.passive = false;
  return s;
}

#ifdef BUCKLE_WITH_MPI
// The fresh-sample confirmation of a robust run split over the ranks: rank r evaluates the
// samples i = r, r + P, ...; rank 0 receives every outcome (bit for bit, parallel/mpi_wire.h).
void fresh_on_ranks(const StudyDefinition& s, const SamplePlan& fresh, int threads, std::vector<SampleOutcome>& outcomes) {
  const std::vector<long long> mine = mpi::share_of_rank(fresh.samples);
  const long long m = static_cast<long long>(mine.size());
  PlantCache cache(8);
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
  for (long long k = 0; k < m; ++k) outcomes[mine[k]] = evaluate_sample(s, fresh, mine[k], false, &cache);
  parallel::ByteWriter w;
  for (const long long i : mine) {
    w.put<int64_t>(i);
    encode_outcome(w, outcomes[i]);
  }
  const std::vector<parallel::Bytes> parts = mpi::gather_bytes(w.take());
  for (size_t r = 1; r < parts.size(); ++r) {
    parallel::ByteReader in(parts[r]);
    while (!in.at_end()) {
      const int64_t i = in.get<int64_t>();
      outcomes.at(static_cast<size_t>(i)) = decode_outcome(in);
    }
  }
}

// Ranks > 0 of `mpirun buckle optimize`: evaluate shares until rank 0 says stop.
OptimizeReport serve_design(const StudyDefinition& study, const SamplePlan& fresh, int threads) {
  parallel::wait_for_setup();
  DesignObjective objective(study, threads);
  objective.distribute();
  for (;;) {
    std::vector<double> values;
    const mpi::DesignCommand command = mpi::receive_design_command(values);
    if (command == mpi::DesignCommand::evaluate) {
      objective(values);  // this rank's share; rank 0 keeps the record
    } else if (command == mpi::DesignCommand::confirm) {
      std::vector<SampleOutcome> outcomes(static_cast<size_t>(fresh.samples));
      fresh_on_ranks(confirmation_study(study, values), fresh, threads, outcomes);
    } else {
      break;
    }
  }
  return OptimizeReport{};
}

// Rank 0: tells the other ranks to stop when the optimisation ends (also by an exception).
struct StopDesignGroup {
  ~StopDesignGroup() { mpi::send_design_command(mpi::DesignCommand::stop, {}); }
};
#endif

std::vector<std::string> variable_names(const OptimizeDefinition& o) {
  std::vector<std::string> v;
  for (const auto& x : o.variables) v.push_back(x.path);
  return v;
}

}  // namespace

StudyDefinition with_design(const StudyDefinition& study, const std::vector<double>& values) {
  StudyDefinition s = study;
  auto fields = numeric_fields(s);
  for (size_t j = 0; j < study.optimize.variables.size(); ++j) {
    const OptimizeVariable& v = study.optimize.variables[j];
    fields.at(v.path).set(values[j]);
    for (const auto& t : v.tied) fields.at(t).set(values[j]);
  }
  return s;
}

EvaluationRecord evaluate_design(const StudyDefinition& study, const std::vector<double>& values, int threads) {
  DesignObjective objective(study, threads > 0 ? threads : omp_get_num_procs());
  return objective(values);
}

namespace {

// A test hook: with BUCKLE_TEST_STOP_BEFORE_EVALUATION=K in the environment the process stops
// itself (SIGSTOP) once, when the history holds at least K - 1 evaluations (all flushed) and
// the next evaluation or the confirmation is about to begin, so that a test sends its signals
// at a point it chose instead of racing the clock (tests/faults/test_optimize_interrupt.py).
class StopHook {
 public:
  StopHook() {
    const char* v = std::getenv("BUCKLE_TEST_STOP_BEFORE_EVALUATION");
    if (v && *v) at_ = std::atoll(v);
  }
  void before(long long next_evaluation) {
    if (at_ <= 0 || fired_ || next_evaluation < at_) return;
    fired_ = true;
    std::raise(SIGSTOP);
  }

 private:
  long long at_ = 0;
  bool fired_ = false;
};

// `text` to `path` by a temporary file beside it and a rename, so that the path never holds a
// partly written file (a kill during the write leaves the previous one).
void write_atomically(const std::string& path, const std::string& text) {
  const std::filesystem::path target(path);
  const std::filesystem::path partial =
      target.parent_path() / ("." + target.filename().string() + ".partial-" + std::to_string(getpid()));
  {
    std::ofstream out(partial, std::ios::binary | std::ios::trunc);
    out << text;
    out.close();
    if (!out) throw RunInputError(path + ": cannot write the best study file");
  }
  std::error_code ec;
  std::filesystem::rename(partial, target, ec);
  if (ec) {
    std::filesystem::remove(partial, ec);
    throw RunInputError(path + ": cannot write the best study file (" + ec.message() + ")");
  }
}

// NLopt results after which the search is over (a resume only confirms): all but an interrupt.
bool search_ended(const std::string& result) { return result != "not_ended" && result != "interrupted"; }

EvaluationRecord record_of(const io::OptimizationEntry& e) {
  EvaluationRecord r;
  r.variables = e.variables;
  r.objective = e.objective;
  r.F_max_N = e.F_max_N;
  r.ok = e.status == "ok";
  r.time_s = e.time_s;
  return r;
}

// Whether `r` replaces the best so far (ok beats error, then the larger objective; the first of
// equal ones stays).
bool better(const EvaluationRecord& r, const EvaluationRecord& best) {
  return r.ok && (!best.ok || r.objective > best.objective);
}

}  // namespace

OptimizeReport run_optimization(const StudyDefinition& study, const OptimizeOptions& o) {
  const auto t0 = Clock::now();
  const OptimizeDefinition& opt = study.optimize;
  if (!opt.present) throw RunInputError(study.file + ": has no [optimize] table");
  OptimizeReport report;
  report.output = !o.output.empty() ? o.output : "results/" + study.study.name + "_optimize.h5";
  const int threads = o.threads > 0 ? o.threads : omp_get_num_procs();
  const bool robust = opt.robust != RobustMeasure::none;
  const size_t nv = opt.variables.size();

  // The results file: /optimization (history, best, result) and /samples = confirmation rows.
  SamplePlan fresh;
  if (robust) fresh = build_plan(study.sweep, static_cast<uint64_t>(opt.seed) + 1000003, opt.fresh_samples);
#ifdef BUCKLE_WITH_MPI
  // MPI (parallel/mpi_design_group.h): rank 0 goes on below; the others serve inner samples.
  const bool distributed = parallel::active();
  if (distributed && parallel::rank() != 0) return serve_design(study, fresh, threads);
  std::optional<parallel::SetupGate> gate;  // tells the other ranks whether the file is ready
  if (distributed) gate.emplace();
#else
  const bool distributed = false;
#endif
  const long long rows_per_design = robust ? fresh.samples : 1;
  io::FileLayout layout;
  layout.n_samples_in_file = 2 * rows_per_design;
  layout.parameter_names = variable_names(opt);
  for (const auto& v : opt.variables) layout.parameter_units.push_back(v.unit);
  if (robust)
    for (size_t j = 0; j < fresh.names.size(); ++j) {
      layout.parameter_names.push_back(fresh.names[j]);
      layout.parameter_units.push_back(fresh.units[j]);
    }
  layout.optimization_capacity = opt.max_evaluations;
  layout.optimization_variable_names = variable_names(opt);
  layout.sample_index = {0, 1};
  io::RootInfo root;
  root.buckle_version = o.buckle_version;
  root.git_commit = o.git_commit;
  root.study_name = study.study.name;
  root.study_kind = "optimization";
  root.study_file = study.file;
  root.study_text = study.text;
  root.study_overrides = study.overrides;
  root.seed = opt.seed;
  root.evaluate = opt.objective == OptimizeObjective::ramp ? "ramp" : "eigen";
  root.n_samples = layout.n_samples_in_file;
  {
    const std::filesystem::path parent = std::filesystem::path(report.output).parent_path();
    std::error_code ec;
    if (!parent.empty()) std::filesystem::create_directories(parent, ec);
  }
  io::ResultsFile file = o.resume ? open_optimization_for_resume(study, report.output, layout)
                                  : io::ResultsFile::create(report.output, layout, root, nominal_info(study), o.force);
  std::string stored_result = "not_ended";
  if (o.resume) {
    for (const io::OptimizationEntry& e : read_history(file)) {
      report.history.push_back(record_of(e));
      const EvaluationRecord& r = report.history.back();
      if (report.best < 0 || better(r, report.history[static_cast<size_t>(report.best)]))
        report.best = static_cast<int>(report.history.size() - 1);
    }
    stored_result = file.read_optimization_result();
    report.evaluations_from_file = static_cast<long long>(report.history.size());
  }

  DesignObjective objective(study, threads);
#ifdef BUCKLE_WITH_MPI
  std::optional<StopDesignGroup> stop_group;
  if (distributed) {
    gate->open();
    stop_group.emplace();
    if (robust) objective.distribute();
  }
#endif
  std::vector<double> start(nv);
  for (size_t j = 0; j < nv; ++j) start[j] = opt.variables[j].start;

  // The best design as a study file, rewritten whenever the best changes (so that a kill
  // leaves it) and at the end with the confirmation.
  std::filesystem::path best_path(report.output);
  best_path.replace_filename(best_path.stem().string() + "_best.toml");
  report.best_study = best_path.string();
  const std::string command = "buckle optimize " + study.file + " -o " + report.output;
  auto write_best_study = [&](const std::string& state) {
    const EvaluationRecord& b = report.history[static_cast<size_t>(report.best)];
    std::ostringstream comment;
    char numbers[160];
    std::snprintf(numbers, sizeof numbers, "Objective %.1f N (start %.1f N)", b.objective,
                  report.history.front().objective);
    comment << "Best design of `" << command << "` (" << opt.algorithm << "): " << state << ".\n" << numbers;
    if (std::isfinite(report.F_max_confirmed_N)) {
      std::snprintf(numbers, sizeof numbers, "; confirming ramp F_max %.1f N", report.F_max_confirmed_N);
      comment << numbers;
    }
    comment << ".\nRe-run: buckle stability " << report.best_study << "   or   buckle simulate " << report.best_study;
    write_atomically(report.best_study, study_text_with(study, b.variables, comment.str()));
  };

  install_interrupt_handler();
  StopHook hook;
  Progress progress("evaluations", opt.max_evaluations, o.quiet);
  // Every evaluation is committed to the file (history row, best) as soon as it is made.
  auto record = [&](const EvaluationRecord& r) {
    const int64_t k = static_cast<int64_t>(report.history.size());
    report.history.push_back(r);
    const bool new_best = report.best < 0 || better(r, report.history[static_cast<size_t>(report.best)]);
    if (new_best) report.best = static_cast<int>(k);
    io::OptimizationEntry e;
    e.variables = r.variables;
    e.objective = r.objective;
    e.F_max_N = r.F_max_N;
    e.status = r.ok ? "ok" : "error";
    e.time_s = r.time_s;
    file.write_optimization_entry(k, e);
    const EvaluationRecord& b = report.history[static_cast<size_t>(report.best)];
    io::OptimizationBest best;
    best.variables = b.variables;
    best.F_max_N = b.F_max_N;
    best.objective = b.objective;
    file.write_optimization_best(best);
    file.flush();
    if (new_best) write_best_study("the best of " + std::to_string(k + 1) + " evaluations so far, not confirmed");
    char tail[96];
    std::snprintf(tail, sizeof tail, "best %.1f N = %.3f F_cr", b.objective, b.objective / file.nominal().F_cr_N);
    progress.update(k + 1, tail);
  };

  // The search: NLopt from the study's design, or on --resume from the best design so far.
  const long long done = static_cast<long long>(report.history.size());
  double time_used_s = 0;
  for (const EvaluationRecord& r : report.history) time_used_s += std::isfinite(r.time_s) ? r.time_s : 0;
  std::string result = stored_result;
  if (!search_ended(stored_result)) {
    if (done >= opt.max_evaluations) result = "MAXEVAL_REACHED";
    else if (opt.max_time_s > 0 && time_used_s >= opt.max_time_s) result = "MAXTIME_REACHED";
  }
  if (!search_ended(result)) {
    NloptProblem problem;
    const bool restart = done > 0;
    const bool global = opt.algorithm.rfind("GN_", 0) == 0;
    problem.algorithm = restart && global ? opt.local_algorithm : opt.algorithm;
    problem.local_algorithm = opt.local_algorithm;
    problem.max_evaluations = static_cast<int>(opt.max_evaluations - done);
    problem.max_time_s = opt.max_time_s > 0 ? opt.max_time_s - time_used_s : 0;
    problem.x_tolerance = opt.x_tolerance;
    problem.seed = static_cast<unsigned long>(opt.seed);
    // A design at a bound of a log-scale variable can lie an ulp outside it (10^log10(high)):
    // the restart starts from it clamped to the bounds.
    const std::vector<double>& from = restart ? report.history[static_cast<size_t>(report.best)].variables : start;
    for (size_t j = 0; j < nv; ++j) {
      const OptimizeVariable& v = opt.variables[j];
      problem.variables.push_back(NloptVariable{v.low, v.high, std::clamp(from[j], v.low, v.high), v.log_scale});
    }
    if (restart) report.restarted_with = problem.algorithm;
    try {
      result = maximize(problem, [&](const std::vector<double>& values) {
                 hook.before(static_cast<long long>(report.history.size()) + 1);
                 const EvaluationRecord r = objective(values);
                 record(r);
                 return r.objective;
               }, interrupt_requested).result;
    } catch (const std::invalid_argument& e) {
      std::string m = study.file;
      m += restart && global ? ": optimize.local_algorithm = \"" : ": optimize.algorithm = \"";
      m += problem.algorithm;
      m += "\" cannot run this problem: ";
      m += e.what();
      throw RunInputError(m);
    }
  }
  if (report.history.empty()) throw RunInputError("the optimizer made no evaluation");
  if (result != stored_result) {
    file.write_optimization_result(result);
    file.flush();
  }
  report.nlopt_result = result;
  report.interrupted = result == "interrupted";
  report.start_objective = report.history.front().objective;
  const EvaluationRecord best = report.history[static_cast<size_t>(report.best)];

  // Confirmation (not after an interrupt: --resume does it): ramp simulation of the best (and
  // the start) design on the nominal truth model; robust runs add a fresh Monte Carlo (new
  // seed) for both designs. Rows go to the file as they are computed; on --resume the
  // completed rows of the same design are read back instead of computed again.
  const int64_t quantity_rows = 4 * threads;  // rows computed between two flushes
  auto quantity_of = [&](const io::SampleRow& row) {
    const double v = opt.objective == OptimizeObjective::eigen            ? row.F_max_eigen_N
                     : opt.objective == OptimizeObjective::robust_margins ? row.F_max_robust_N
                                                                          : row.F_max_N;
    return row.status == "ok" && std::isfinite(v) ? v : study.load.start_N;
  };
  auto kept_row = [&](const std::vector<double>& values, long long position, io::SampleRow& row) {
    if (distributed || file.completed(position, 1).at(0) != 1) return false;
    row = file.read_row(position);
    for (size_t j = 0; j < nv; ++j)
      if (std::bit_cast<uint64_t>(row.parameters.at(j)) != std::bit_cast<uint64_t>(values[j])) return false;
    return true;
  };
  auto write_outcome = [&](SampleOutcome so, const std::vector<double>& values, long long position) {
    std::vector<double> params = values;
    params.insert(params.end(), so.parameters.begin(), so.parameters.end());
    so.parameters = params;
    so.index = position;
    const io::SampleRow row = to_sample_row(so);
    file.write_row(position, row);
    return row;
  };
  struct Confirmation {
    double ramp_F_max_N = NAN;
    double statistic = NAN;
    bool complete = false;
  };
  auto confirm = [&](const std::vector<double>& values, long long first_row) {
    Confirmation c;
    if (interrupt_requested()) return c;
    const StudyDefinition s = confirmation_study(study, values);
    StudyDefinition single = s;  // the ramp on the nominal truth model (robust runs too)
    single.sweep = SweepDefinition{};
    io::SampleRow row;
    if (!robust) {
      if (!kept_row(values, first_row, row)) {
        row = write_outcome(evaluate_sample(single, build_plan(single.sweep, 0), 0, false), values, first_row);
        file.flush();
      }
      c.ramp_F_max_N = row.F_max_N;
      c.statistic = quantity_of(row);
      c.complete = true;
      return c;
    }
    c.ramp_F_max_N = evaluate_sample(single, build_plan(single.sweep, 0), 0, false).F_max_N;
    const long long n = fresh.samples;
    std::vector<double> quantity(static_cast<size_t>(n), NAN);
    std::vector<long long> to_compute;
    for (long long i = 0; i < n; ++i) {
      if (kept_row(values, first_row + i, row)) quantity[static_cast<size_t>(i)] = quantity_of(row);
      else to_compute.push_back(i);
    }
#ifdef BUCKLE_WITH_MPI
    if (distributed) {
      std::vector<SampleOutcome> outcomes(static_cast<size_t>(n));
      mpi::send_design_command(mpi::DesignCommand::confirm, values);
      fresh_on_ranks(s, fresh, threads, outcomes);
      for (long long i = 0; i < n; ++i)
        quantity[static_cast<size_t>(i)] = quantity_of(write_outcome(outcomes[static_cast<size_t>(i)], values, first_row + i));
      file.flush();
      to_compute.clear();
    }
#endif
    PlantCache cache(8);
    for (size_t first = 0; first < to_compute.size() && !interrupt_requested(); first += static_cast<size_t>(quantity_rows)) {
      const long long m = static_cast<long long>(std::min(to_compute.size() - first, static_cast<size_t>(quantity_rows)));
      std::vector<SampleOutcome> outcomes(static_cast<size_t>(m));
      std::vector<char> computed(static_cast<size_t>(m), 0);
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
      for (long long k = 0; k < m; ++k) {
        if (interrupt_requested()) continue;
        outcomes[k] = evaluate_sample(s, fresh, to_compute[first + k], false, &cache);
        computed[k] = 1;
      }
      for (long long k = 0; k < m; ++k)
        if (computed[k]) {
          const long long i = to_compute[first + k];
          quantity[static_cast<size_t>(i)] = quantity_of(write_outcome(outcomes[k], values, first_row + i));
        }
      file.flush();
    }
    c.complete = std::none_of(quantity.begin(), quantity.end(), [](double v) { return std::isnan(v); });
    if (c.complete) c.statistic = aggregate(quantity, opt.robust, opt.quantile);
    return c;
  };
  Confirmation start_confirmation, best_confirmation;
  if (!report.interrupted) {
    hook.before(static_cast<long long>(report.history.size()) + 1);
    start_confirmation = confirm(start, 0);
    best_confirmation = confirm(best.variables, rows_per_design);
    report.confirmed = start_confirmation.complete && best_confirmation.complete;
    report.interrupted = !report.confirmed;
  }
  if (report.confirmed) {
    report.start_F_max_ramp_N = start_confirmation.ramp_F_max_N;
    report.F_max_confirmed_N = best_confirmation.ramp_F_max_N;
    report.fresh_start = start_confirmation.statistic;
    report.fresh_best = best_confirmation.statistic;
  }

  io::OptimizationBest b;
  b.variables = best.variables;
  b.F_max_N = best.F_max_N;
  b.objective = best.objective;
  b.F_max_confirmed_N = report.F_max_confirmed_N;
  file.write_optimization_best(b);
  file.flush();
  file.write_summary(io::summarize(io::CommittedRows(file), layout.quantile_levels));
  file.close();

  report.stop_reason = stop_reason_text(result, static_cast<long long>(report.history.size()), opt);
  const std::string evaluations = std::to_string(report.history.size()) + " evaluations, " + report.stop_reason;
  if (report.confirmed)
    write_best_study(evaluations);
  else
    write_best_study(evaluations + "; not confirmed: `" + command + " --resume` continues");
  report.wall_time_s = elapsed(t0);
  progress.finish(report.interrupted && result != "interrupted" ? report.stop_reason + "; confirmation interrupted"
                                                                : report.stop_reason);
  return report;
}

}  // namespace buckle::study
