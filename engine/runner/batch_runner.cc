#include "engine/runner/batch_runner.h"

#include <omp.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <deque>
#include <exception>
#include <filesystem>
#include <mutex>
#include <sstream>
#include <thread>

#include "engine/control/controller_kinds.h"
#include "engine/io/check_results.h"
#include "engine/io/results_file.h"
#include "engine/io/study_hash.h"
#include "engine/io/summary.h"
#include "engine/runner/interrupt.h"
#include "engine/evaluation/nominal.h"
#include "engine/runner/progress.h"
#include "engine/runner/row_ranges.h"
#include "engine/evaluation/sample_evaluation.h"
#include "engine/evaluation/sample_row.h"
#include "engine/sampling/sampling.h"
#include "engine/runner/trace_selection.h"

#ifdef BUCKLE_WITH_MPI
#include "engine/parallel/mpi_session.h"
#include "engine/parallel/mpi_sample_pool.h"
#endif

namespace buckle::study {
namespace {

const char* evaluate_name(EvaluateMode m) {
  switch (m) {
    case EvaluateMode::ramp: return "ramp";
    case EvaluateMode::eigen: return "eigen";
    case EvaluateMode::both: return "both";
  }
  return "?";
}

io::TraceData to_trace(const Trace& t, int64_t index) {
  io::TraceData d;
  d.sample_index = index;
  d.kind = t.kind;
  d.t_s = t.t_s;
  d.F_x_N = t.F_x_N;
  d.v_c_m = t.v_c_m;
  d.w_c_m = t.w_c_m;
  d.u_N = t.u_N;
  d.strain = t.strain;
  return d;
}

struct TracePlan {
  int per_sample = 0;       // trace slots per traced sample (passive and/or controlled)
  int samples = 0;          // how many samples keep traces
  int64_t capacity = 0;     // rows per slot
};

// Traced samples: selection "first" = the samples with plan index < traces (so that the shards
// of a run trace exactly what a single run traces; positions 0.. of the file as indices are
// ascending), "worst" = up to `traces` samples of this file chosen after the sweep.
TracePlan trace_plan(const StudyDefinition& s, const ShardRows& shard) {
  TracePlan t;
  t.per_sample = traces_per_sample(s);
  if (t.per_sample == 0) return t;
  const int64_t traces = s.evaluate.traces;
  if (s.evaluate.trace_selection == TraceSelection::first) {
    // Rows p with index first + p step < traces (ascending in p).
    const int64_t first = shard.index.first, step = shard.index.step;
    const int64_t below = traces <= first ? 0 : (traces - first + step - 1) / step;
    t.samples = static_cast<int>(std::min(shard.rows, below));
  } else {
    t.samples = static_cast<int>(std::min(traces, shard.rows));
  }
  const double samples = s.load.duration_s() * s.controller.sample_rate_Hz;
  t.capacity = static_cast<int64_t>(std::ceil(samples / s.simulation.decimation)) + 3;
  return t;
}

// The slot of trace `k` (0-based among a sample's traces, passive first) of traced sample j.
int slot_of(const TracePlan& t, int j, int k) { return j * t.per_sample + k; }

// Opens the file to resume and checks that it belongs to this study and shard: the same study
// text and --set overrides, the same shard and, where --samples is given, the same plan size
// (without --samples the file's own plan size is used, root().n_samples).
io::ResultsFile open_for_resume(const StudyDefinition& study, const std::string& path, const RunOptions& o) {
  if (!std::filesystem::exists(path))
    throw RunInputError(path + ": --resume needs an existing results file (none there)");
  // Nothing of the file is trusted before it passes check-results' checks. A file that cannot
  // be opened at all (not HDF5, locked by another writer) is refused by open_existing, in its
  // words.
  const io::CheckReport check = io::check_results_file(path);
  if (!check.ok()) {
    if (!check.opened) (void)io::ResultsFile::open_existing(path, true);
    throw RunInputError(path + ": cannot resume, not a valid results file: " + io::first_problem_line(check));
  }
  io::ResultsFile f = io::ResultsFile::open_existing(path, true);
  const io::RootInfo& root = f.root();
  const std::string hash = io::study_hash(study.text, study.overrides);
  if (root.study_hash != hash) {
    const bool same_text = io::sha256_hex(study.text) == io::sha256_hex(root.study_text);
    throw RunInputError(
        path + ": was written by a different study (" +
        (same_text ? "the same study text with other --set overrides: the file has " +
                         std::to_string(root.study_overrides.size()) + ", this run " +
                         std::to_string(study.overrides.size())
                   : "SHA-256 " + root.study_hash.substr(0, 12) + "..., this study " + hash.substr(0, 12) + "...") +
        "); resume needs the same study text and --set overrides. Run without --resume (with --force to "
        "overwrite) or use the original study file");
  }
  if (o.samples > 0 && root.n_samples != plan_size(study.sweep, o.samples))
    throw RunInputError(path + ": holds a plan of " + std::to_string(root.n_samples) + " samples, this run asks for " +
                        std::to_string(plan_size(study.sweep, o.samples)) +
                        " (leave --samples out to resume the file's plan)");
  if (root.shard_index != o.shard_index || root.shard_count != o.shard_count)
    throw RunInputError(path + ": is shard " + std::to_string(root.shard_index) + "/" +
                        std::to_string(root.shard_count) + ", this run asks for shard " +
                        std::to_string(o.shard_index) + "/" + std::to_string(o.shard_count));
  return f;
}

std::string stem(const std::string& path) { return std::filesystem::path(path).stem().string(); }

#ifdef BUCKLE_WITH_MPI
// Ranks > 0 of an MPI run (parallel/mpi_sample_pool.h): wait until rank 0 has the file ready, then
// evaluate the samples it hands out. They touch no file.
// The plan size comes with the setup announcement: on resume rank 0 reads it from the file.
RunReport serve_run(const StudyDefinition& study, const RunOptions& o, RunReport report) {
  const long long samples = parallel::wait_for_setup();
  const SamplePlan plan = build_plan(study.sweep, static_cast<uint64_t>(study.study.seed), samples);
  install_interrupt_handler();
  const int threads = o.threads > 0 ? o.threads : omp_get_num_procs();
  PlantCache cache;
  mpi::serve_samples(
      threads, [&](int64_t i, bool keep) { return evaluate_sample(study, plan, i, keep, &cache); },
      interrupt_requested);
  report.samples_in_file = 0;
  return report;
}
#endif

io::ResultsFile create_results_file(const StudyDefinition& study, const SamplePlan& plan, const ShardRows& shard,
                                    const TracePlan& traces, const RunOptions& o, const std::string& path) {
  io::FileLayout layout;
  layout.n_samples_in_file = shard.rows;
  layout.parameter_names = plan.names;
  layout.parameter_units = plan.units;
  for (const SweepParameter& p : study.sweep.columns()) layout.parameter_applies_to.push_back(applies_to_column(p));
  layout.n_trace_slots = traces.samples * traces.per_sample;
  layout.trace_capacity = traces.capacity;
  layout.sample_index = shard.index;
  if (study.sweep.method == SweepMethod::sobol) layout.sobol_quantities = sobol_quantities(study);
  if (const io::DesignLayout design = plan.design_layout(); design.kind == io::DesignKind::nested) {
    layout.nested_outer_points = design.outer_points;
    layout.nested_outer_parameters = static_cast<int64_t>(design.n_outer_parameters);
  }
  layout.morris_summary = plan.method == SweepMethod::morris;
  layout.copula = plan.design_layout().copula;  // /summary/copula
  io::RootInfo root;
  root.buckle_version = o.buckle_version;
  root.git_commit = o.git_commit;
  root.study_name = study.study.name;
  root.study_kind = to_string(study.sweep.method);
  root.study_file = study.file == "(defaults)" ? "" : study.file;
  root.study_text = study.text;
  root.study_overrides = study.overrides;
  root.seed = study.study.seed;
  root.evaluate = evaluate_name(study.evaluate.mode);
  root.shard_index = o.shard_index;
  root.shard_count = o.shard_count;
  root.n_samples = plan.samples;
  const io::NominalInfo nominal = nominal_info(study);
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  if (!parent.empty() && !std::filesystem::exists(parent)) {
    std::error_code ec;
    std::filesystem::create_directories(parent, ec);  // results/ by default; errors surface in create()
  }
  return io::ResultsFile::create(path, layout, root, nominal, o.force);
}

}  // namespace

std::vector<std::string> sobol_quantities(const StudyDefinition& study) {
  const EvaluateParameters& ev = study.evaluate;
  const bool ramp = ev.mode != EvaluateMode::eigen;
  std::vector<std::string> q;
  if (ramp) q.push_back("F_max_N");
  if (ev.mode != EvaluateMode::ramp) q.push_back("F_max_eigen_N");
  if (ramp && (ev.passive || !control::has_controller(study.controller))) q.push_back("F_adm_passive_N");
  return q;
}

std::string default_output_path(const StudyDefinition& s) {
  if (!s.study.output.empty()) return s.study.output;
  const std::string base = s.file.empty() || s.file == "(defaults)" ? s.study.name : stem(s.file);
  return "results/" + base + ".h5";
}

// A test hook: with BUCKLE_TEST_STOP_AFTER_ROWS=N in the environment the writer stops its own
// process (SIGSTOP) once, after the first flush that has committed at least N rows, so that a
// fault test (tests/faults, tests/parallel/mpi_run_test.cc) kills it at a row count it chose
// instead of racing the clock. 0: not set.
long long stop_after_rows_hook() {
  const char* v = std::getenv("BUCKLE_TEST_STOP_AFTER_ROWS");
  return v ? std::max(0LL, std::atoll(v)) : 0;
}

bool summary_due(double since_last, double last_cost) {
  return last_cost < 0 || since_last * kSummaryShare >= last_cost;
}

ShardRows shard_rows(long long samples, int K, int N) {
  ShardRows s;
  s.index = io::shard_index_rule(K, N);
  s.rows = s.index.rows_below(samples);  // plan indices K-1, K-1+N, ... below samples
  return s;
}

RunReport run_study(const StudyDefinition& study, const RunOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  RunReport report;
  report.output = o.output.empty() ? default_output_path(study) : o.output;
#ifdef BUCKLE_WITH_MPI
  // MPI (parallel/mpi_sample_pool.h): rank 0 runs this function with the file, the writer and its own
  // threads, and hands samples to the other ranks; they only evaluate (serve_run).
  const bool distributed = parallel::active();
  if (distributed && parallel::rank() != 0) return serve_run(study, o, report);
  std::optional<parallel::SetupGate> gate;  // tells the other ranks whether the file is ready
  if (distributed) gate.emplace();
#endif

  // Resume: the file's plan (its sample count), else the study's (--samples: its first N).
  std::optional<io::ResultsFile> file;
  if (o.resume) file.emplace(open_for_resume(study, report.output, o));
  const long long plan_samples = file ? file->root().n_samples : o.samples;
  const SamplePlan plan = build_plan(study.sweep, static_cast<uint64_t>(study.study.seed), plan_samples);
  const ShardRows shard = shard_rows(plan.samples, o.shard_index, o.shard_count);
  const int64_t rows = shard.rows;
  report.samples_in_file = static_cast<long long>(rows);
  const TracePlan traces = trace_plan(study, shard);
  const bool worst = study.evaluate.trace_selection == TraceSelection::worst;
  if (file && file->layout().n_samples_in_file != rows)
    throw RunInputError(report.output + ": has " + std::to_string(file->layout().n_samples_in_file) +
                        " rows, its plan of " + std::to_string(plan.samples) + " samples gives " +
                        std::to_string(rows));
  if (!file) file.emplace(create_results_file(study, plan, shard, traces, o, report.output));

  // Rows already committed (resume) are not recomputed; the rest, as ranges, read in blocks.
  RowRanges pending;
  for (int64_t first = 0; first < rows; first += io::kBlockRows) {
    const std::vector<uint8_t> completed = file->completed(first, std::min(io::kBlockRows, rows - first));
    for (std::size_t k = 0; k < completed.size(); ++k) {
      if (completed[k])
        ++report.already_done;
      else
        pending.append(first + static_cast<int64_t>(k));
    }
  }
  // /summary covers the committed rows; the writer computes it after a flush.
  io::DesignLayout design = plan.design_layout();
  design.quantities = file->layout().sobol_quantities;
  auto summary = [&] { return io::summarize(io::CommittedRows(*file), file->layout().quantile_levels, design); };
  io::SummaryData final_summary;

  install_interrupt_handler();
  const int threads = o.threads > 0 ? o.threads : omp_get_num_procs();
  Progress progress("samples", static_cast<long long>(rows), o.quiet);
  PlantCache cache;
#ifdef BUCKLE_WITH_MPI
  std::optional<mpi::SampleCoordinator> coordinator;  // its destructor releases the other ranks
  if (distributed) {
    gate->open(plan.samples);
    coordinator.emplace(threads, [&](int64_t i, bool keep) { return evaluate_sample(study, plan, i, keep, &cache); });
  }
#endif

  std::mutex mutex;
  std::condition_variable ready;
  std::deque<std::pair<int64_t, SampleOutcome>> queue;
  bool producers_done = false;
  std::atomic<bool> stop{false};
  std::exception_ptr writer_error;
  long long written = report.already_done;

  const long long stop_hook = stop_after_rows_hook();
  std::thread writer([&] {
    try {
      bool hook_fired = false;
      auto last_flush = std::chrono::steady_clock::now();
      auto last_summary = last_flush;
      double summary_seconds = -1;  // none written yet
      int since_flush = 0;
      for (;;) {
        std::deque<std::pair<int64_t, SampleOutcome>> batch;
        {
          std::unique_lock<std::mutex> lock(mutex);
          ready.wait(lock, [&] { return !queue.empty() || producers_done; });
          if (queue.empty() && producers_done) break;
          batch.swap(queue);
        }
        for (auto& [p, outcome] : batch) {
          io::SampleRow row = to_sample_row(outcome);
          file->write_row(p, row);
          if (!worst && p < traces.samples)
            for (size_t k = 0; k < outcome.traces.size() && static_cast<int>(k) < traces.per_sample; ++k)
              file->write_trace(slot_of(traces, static_cast<int>(p), static_cast<int>(k)),
                                to_trace(outcome.traces[k], outcome.index));
          ++since_flush;
          ++written;
          ++report.computed;
          if (o.stop_after > 0 && report.computed >= o.stop_after) stop = true;
        }
        const auto now = std::chrono::steady_clock::now();
        const double since = std::chrono::duration<double>(now - last_flush).count();
        if (since_flush >= o.flush_rows || since >= o.flush_seconds) {
          file->flush();
          if (summary_due(std::chrono::duration<double>(now - last_summary).count(), summary_seconds)) {
            file->write_summary(summary());
            last_summary = std::chrono::steady_clock::now();
            summary_seconds = std::chrono::duration<double>(last_summary - now).count();
            file->flush();
          }
          since_flush = 0;
          last_flush = std::chrono::steady_clock::now();
          if (stop_hook > 0 && !hook_fired && written >= stop_hook) {
            hook_fired = true;
            std::raise(SIGSTOP);
          }
        }
        progress.update(written);
      }
      file->flush();
      final_summary = summary();
      file->write_summary(final_summary);
      file->flush();
    } catch (...) {
      writer_error = std::current_exception();
      stop = true;
    }
  });

  progress.update(written);
  const long long n_pending = pending.size();
#ifdef BUCKLE_WITH_MPI
  if (coordinator) {
    const long long left = coordinator->run(
        n_pending,
        [&](int64_t j) {
          const int64_t p = pending.at(j);
          return mpi::WorkItem{shard.index.at(p), !worst && p < traces.samples, p};
        },
        [&](const mpi::WorkItem& w, SampleOutcome&& outcome) {
          {
            std::lock_guard<std::mutex> lock(mutex);
            queue.emplace_back(w.slot, std::move(outcome));
          }
          ready.notify_one();
        },
        [&] { return stop.load(std::memory_order_relaxed) || interrupt_requested(); });
    if (left > 0) stop = true;  // samples left pending (stop, or a rank interrupted): resume
  } else
#endif
  {
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
  for (long long j = 0; j < n_pending; ++j) {
    if (stop.load(std::memory_order_relaxed) || interrupt_requested()) continue;
    const int64_t p = pending.at(j);
    const bool keep = !worst && p < traces.samples;
    SampleOutcome outcome = evaluate_sample(study, plan, shard.index.at(p), keep, &cache);
    {
      std::lock_guard<std::mutex> lock(mutex);
      queue.emplace_back(p, std::move(outcome));
    }
    ready.notify_one();
  }
  }
  {
    std::lock_guard<std::mutex> lock(mutex);
    producers_done = true;
  }
  ready.notify_one();
  writer.join();
  if (writer_error) std::rethrow_exception(writer_error);
  report.interrupted = interrupt_requested() || stop.load();

  const bool all_done = written == rows;
  if (worst && all_done && traces.samples > 0) {
    // The worst rows (trace_selection.h): simulate them again with traces.
    const std::vector<int64_t> order = worst_rows(io::CommittedRows(*file), traces.samples);
    std::vector<SampleOutcome> traced(order.size());
#ifdef BUCKLE_WITH_MPI
    if (coordinator) {
      std::vector<mpi::WorkItem> items;
      for (size_t j = 0; j < order.size(); ++j) items.push_back({shard.index.at(order[j]), true, static_cast<int64_t>(j)});
      coordinator->run(
          items, [&](const mpi::WorkItem& w, SampleOutcome&& outcome) { traced[w.slot] = std::move(outcome); },
          [] { return false; });
    } else
#endif
    {
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
    for (long long j = 0; j < static_cast<long long>(order.size()); ++j)
      traced[j] = evaluate_sample(study, plan, shard.index.at(order[j]), true, &cache);
    }
    for (size_t j = 0; j < traced.size(); ++j)
      for (size_t k = 0; k < traced[j].traces.size() && static_cast<int>(k) < traces.per_sample; ++k)
        file->write_trace(slot_of(traces, static_cast<int>(j), static_cast<int>(k)),
                          to_trace(traced[j].traces[k], traced[j].index));
    file->flush();
  }
  report.failed = final_summary.n_error;
  report.summary = final_summary;
  report.parameter_names = file->layout().parameter_names;
  file->close();
  report.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::ostringstream tail;
  tail << report.computed << " computed";
  if (report.already_done) tail << ", " << report.already_done << " from the file";
  if (report.failed) tail << ", " << report.failed << " failed";
  if (report.interrupted) tail << ", interrupted";
  progress.finish(tail.str());
  return report;
}

void write_single_result(const StudyDefinition& study, const SampleOutcome& outcome, const RunOptions& o) {
  const SamplePlan plan = build_plan(study.sweep, static_cast<uint64_t>(study.study.seed), 1);
  const ShardRows one{1, {outcome.index, 1}};
  TracePlan traces = trace_plan(study, one);
  traces.samples = outcome.traces.empty() ? 0 : 1;
  traces.per_sample = static_cast<int>(outcome.traces.size());
  io::ResultsFile file = create_results_file(study, plan, one, traces, o,
                                             o.output.empty() ? default_output_path(study) : o.output);
  const io::SampleRow row = to_sample_row(outcome);
  file.write_row(0, row);
  for (size_t k = 0; k < outcome.traces.size(); ++k)
    file.write_trace(static_cast<int>(k), to_trace(outcome.traces[k], outcome.index));
  file.write_summary(io::summarize({row}, plan.names.size(), file.layout().quantile_levels, plan.design_layout()));
  file.close();
}

std::string describe_plan(const StudyDefinition& study, const RunOptions& o, bool time_one_sample) {
  const SamplePlan plan = build_plan(study.sweep, static_cast<uint64_t>(study.study.seed), o.samples);
  const ShardRows shard = shard_rows(plan.samples, o.shard_index, o.shard_count);
  std::ostringstream s;
  s << "study      " << study.study.name << " (" << study.file << ")\n";
  s << "method     " << to_string(study.sweep.method) << ", " << plan.samples << " samples";
  if (const io::DesignLayout design = plan.design_layout(); design.kind == io::DesignKind::nested)
    s << " (" << design.outer_points << " outer points x " << design.groups
      << (plan.samples % design.outer_points ? " or " + std::to_string(design.groups + 1) : std::string())
      << " inner samples)";
  if (o.shard_count > 1) s << ", shard " << o.shard_index << "/" << o.shard_count << ": " << shard.rows;
  if (study.sweep.method == SweepMethod::morris) {
    const long long per = static_cast<long long>(study.sweep.parameters.size()) + 1;
    s << "\nmorris     " << study.sweep.samples << " trajectories r x (P + 1 = " << per
      << ") = " << study.sweep.samples * per << " evaluations, P = " << per - 1 << " parameters, "
      << study.sweep.morris_levels << " levels (step Delta = " << study.sweep.morris_levels << "/"
      << 2 * (study.sweep.morris_levels - 1) << "), " << study.sweep.bootstrap << " bootstrap resamples";
    if (plan.samples < study.sweep.samples * per)
      s << "; --samples " << plan.samples << ": " << plan.samples / per << " whole trajectories";
  }
  s << "\nevaluate   " << evaluate_name(study.evaluate.mode) << (study.evaluate.passive ? " + passive ramp" : "")
    << ", traces of " << study.evaluate.traces << " sample(s)\n";
  s << "output     " << (o.output.empty() ? default_output_path(study) : o.output) << "\n";
  for (const SweepParameter& p : study.sweep.outer) {
    s << "outer      " << p.path << " [" << p.unit << "]: " << p.description;
    for (const auto& t : p.tied) s << ", tied: " << t;
    s << "\n";
  }
  for (const SweepParameter& p : study.sweep.parameters) {
    s << "parameter  " << p.path << " [" << p.unit << "]: " << p.description;
    if (p.path.rfind("model.", 0) == 0)
      s << (p.applies_to == AppliesTo::truth ? " (truth model; controller on nominal)"
            : p.applies_to == AppliesTo::design ? " (design model only)" : " (truth and design)");
    for (const auto& t : p.tied) s << ", tied: " << t;
    s << "\n";
  }
  if (study.sweep.method == SweepMethod::sobol) {
    const io::DesignLayout d = plan.design_layout();
    s << "design     Saltelli: N = " << d.groups << " base samples, P = " << d.n_parameters << " parameters, N (P + 2) = "
      << d.groups * static_cast<long long>(d.n_parameters + 2) << " evaluations (groups A, B, AB^(1..P)); "
      << "Sobol indices of";
    for (const std::string& q : sobol_quantities(study)) s << " " << q;
    s << ", " << study.sweep.bootstrap << " bootstrap resamples\n";
  }
  if (const auto& c = study.sweep.copula) {  // one line per coupled pair
    const size_t k = c->columns.size();
    for (size_t a = 0; a < k; ++a)
      for (size_t b = a + 1; b < k; ++b)
        s << "copula     " << study.sweep.parameters[c->columns[a]].path << " with "
          << study.sweep.parameters[c->columns[b]].path << ": rank correlation " << c->rank_correlation[a * k + b]
          << " (normal " << c->normal_correlation[a * k + b] << ")\n";
  }
  if (time_one_sample && shard.rows > 0) {
    const auto t0 = std::chrono::steady_clock::now();
    const SampleOutcome one = evaluate_sample(study, plan, shard.index.first, false);
    const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const int threads = o.threads > 0 ? o.threads : omp_get_num_procs();
    s << "estimate   " << format_duration(t * static_cast<double>(shard.rows) / threads) << " on " << threads
      << " thread(s) (sample " << shard.index.first << " took " << format_duration(t)
      << (one.ok ? "" : ", and failed: " + one.message) << "; samples that lose the beam early are faster)\n";
  }
  return s.str();
}

}  // namespace buckle::study
