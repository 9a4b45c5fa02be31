#include "engine/runner/merge.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <optional>
#include <sstream>

#include "engine/io/check_results.h"
#include "engine/io/results_file.h"
#include "engine/io/summary.h"
#include "engine/sampling/sampling.h"
#include "engine/study/study_definition.h"
#include "engine/study/study_parser.h"
#include "engine/runner/trace_selection.h"

namespace buckle::study {
namespace {

namespace fs = std::filesystem;

std::string shard_name(int64_t k, int64_t n) { return std::to_string(k) + "/" + std::to_string(n); }

std::string joined(const std::vector<std::string>& v, const std::string& sep) {
  std::string s;
  for (size_t k = 0; k < v.size(); ++k) s += (k ? sep : "") + v[k];
  return s;
}

std::string bracketed(const std::vector<std::string>& v) {
  std::string s = "[";
  s += joined(v, ", ");
  s += "]";
  return s;
}

std::string quoted_if_needed(const std::string& s) {
  return s.find_first_of(" \t'\"$") == std::string::npos ? s : "'" + s + "'";
}

struct Part {
  std::string path;
  io::ResultsFile file;
};

}  // namespace

MergeReport merge_results(const std::string& output, const std::vector<std::string>& inputs, const MergeOptions& o) {
  MergeReport report;
  report.output = output;
  if (inputs.empty()) throw MergeInputError("buckle merge needs at least one input file");
  std::error_code ec;
  for (const std::string& in : inputs)
    if (fs::exists(output, ec) && fs::equivalent(output, in, ec))
      throw MergeInputError(output + ": is also an input; write the merged file elsewhere");
  if (fs::exists(fs::symlink_status(output, ec)) && !o.force)
    throw MergeInputError(output + ": already exists; use --force to overwrite it");

  // Nothing of a part is trusted before it passes check-results' checks; a file that cannot be
  // opened at all (missing, not HDF5) is refused by open_existing, in its words.
  std::vector<std::string> invalid;
  for (const std::string& in : inputs) {
    const io::CheckReport check = io::check_results_file(in);
    if (check.ok()) continue;
    if (!check.opened) (void)io::ResultsFile::open_existing(in, false);
    invalid.push_back(in + ": not a valid results file: " + io::first_problem_line(check));
  }
  if (!invalid.empty()) throw MergeInputError(joined(invalid, "; "));
  std::vector<Part> parts;
  for (const std::string& in : inputs) parts.push_back(Part{in, io::ResultsFile::open_existing(in, false)});
  report.parts = static_cast<int>(parts.size());

  // ---- the same study ----
  std::vector<std::string> problems;
  const io::RootInfo& ref = parts.front().file.root();
  const io::FileLayout& ref_layout = parts.front().file.layout();
  const std::string& ref_path = parts.front().path;
  for (const Part& p : parts) {
    const io::RootInfo& r = p.file.root();
    const io::FileLayout& l = p.file.layout();
    if (r.study_kind == "optimization" || l.optimization_capacity > 0)
      problems.push_back(p.path + ": is an optimization results file; only the shards of buckle run are merged");
    if (&p == &parts.front()) continue;
    auto differs = [&](const std::string& what, const std::string& mine, const std::string& theirs) {
      problems.push_back(p.path + ": " + what + " " + mine + " differs from " + ref_path + "'s " + theirs);
    };
    if (r.study_hash != ref.study_hash)
      problems.push_back(p.path + ": comes from a different study than " + ref_path + " (study_hash " +
                         r.study_hash.substr(0, 12) + "... vs " + ref.study_hash.substr(0, 12) + "...)");
    if (r.n_samples != ref.n_samples)
      differs("n_samples", std::to_string(r.n_samples), std::to_string(ref.n_samples) + " (--samples must match)");
    if (r.shard_count != ref.shard_count)
      differs("shard count", shard_name(r.shard_index, r.shard_count), shard_name(ref.shard_index, ref.shard_count));
    if (r.evaluate != ref.evaluate) differs("evaluate", "'" + r.evaluate + "'", "'" + ref.evaluate + "'");
    if (l.parameter_names != ref_layout.parameter_names || l.parameter_units != ref_layout.parameter_units)
      differs("parameter list", bracketed(l.parameter_names), bracketed(ref_layout.parameter_names));
    if (l.trace_capacity != ref_layout.trace_capacity || l.quantile_levels != ref_layout.quantile_levels)
      problems.push_back(p.path + ": trace capacity or quantile levels differ from " + ref_path);
  }
  if (!problems.empty()) throw MergeInputError(joined(problems, "; "));

  // ---- every shard once ----
  const int64_t N = ref.shard_count, n = ref.n_samples;
  std::map<int64_t, std::vector<size_t>> by_shard;
  for (size_t k = 0; k < parts.size(); ++k) by_shard[parts[k].file.root().shard_index].push_back(k);
  for (const auto& [K, which] : by_shard)
    if (which.size() > 1) {
      std::vector<std::string> names;
      for (size_t k : which) names.push_back(parts[k].path);
      problems.push_back("shard " + shard_name(K, N) + " given " +
                         (which.size() == 2 ? std::string("twice") : std::to_string(which.size()) + " times") + " (" +
                         joined(names, ", ") + ")");
    }
  for (int64_t K = 1; K <= N; ++K)
    if (!by_shard.count(K)) problems.push_back("shard " + shard_name(K, N) + " missing");
  if (!problems.empty()) throw MergeInputError(joined(problems, "; "));

  // The study as run (for the trace rule and the resume hint).
  std::optional<StudyDefinition> study_opt;
  try {
    study_opt.emplace(parse_study_text(ref.study_text,
                                       ref.study_file.empty() ? "(study text of " + ref_path + ")" : ref.study_file,
                                       ref.study_overrides));
  } catch (const std::exception& e) {
    throw MergeInputError(ref_path + ": cannot read the study text it holds: " + e.what());
  }
  const StudyDefinition& study = *study_opt;
  const long long default_samples = build_plan(study.sweep, static_cast<uint64_t>(study.study.seed)).samples;
  const int traces = study.evaluate.traces;
  const bool worst = study.evaluate.trace_selection == TraceSelection::worst;
  const int per_sample = traces_per_sample(study);

  // ---- each part: its shard's samples, all completed ----
  std::vector<io::SampleRow> rows(static_cast<size_t>(n));
  std::vector<int> owner(static_cast<size_t>(n), -1);  // part of each sample
  for (size_t k = 0; k < parts.size(); ++k) {
    const Part& p = parts[k];
    const io::RootInfo& r = p.file.root();
    const ShardRows expected = shard_rows(n, static_cast<int>(r.shard_index), static_cast<int>(N));
    const std::vector<int64_t> stored = p.file.sample_indices();
    if (static_cast<int64_t>(stored.size()) != expected.rows) {
      problems.push_back(p.path + ": has " + std::to_string(stored.size()) + " rows, shard " +
                         shard_name(r.shard_index, N) + " of " + std::to_string(n) + " samples has " +
                         std::to_string(expected.rows));
      continue;
    }
    for (size_t j = 0; j < stored.size(); ++j)
      if (stored[j] != expected.index.at(static_cast<int64_t>(j))) {
        problems.push_back(p.path + ": row " + std::to_string(j) + " holds sample " + std::to_string(stored[j]) +
                           ", shard " + shard_name(r.shard_index, N) + " has sample " +
                           std::to_string(expected.index.at(static_cast<int64_t>(j))) + " there");
        break;
      }
    const std::vector<uint8_t> completed = p.file.completed();
    const long long missing = std::count(completed.begin(), completed.end(), uint8_t{0});
    if (missing > 0) {
      std::ostringstream hint;
      hint << "buckle run " << quoted_if_needed(r.study_file.empty() ? "STUDY" : r.study_file) << " --shard "
           << shard_name(r.shard_index, N) << (n != default_samples ? " --samples " + std::to_string(n) : "")
           << " --resume -o " << quoted_if_needed(p.path);
      problems.push_back(p.path + ": " + std::to_string(missing) + " of " + std::to_string(completed.size()) +
                         " rows not completed, finish it with " + hint.str());
      continue;
    }
    for (int64_t j = 0; j < expected.rows; ++j) {
      const auto i = static_cast<size_t>(expected.index.at(j));
      rows[i] = p.file.read_row(j);
      owner[i] = static_cast<int>(k);
    }
  }
  if (!problems.empty()) throw MergeInputError(joined(problems, "; "));

  // ---- traces: the slots a single run fills ----
  const int traced_samples = per_sample > 0 ? static_cast<int>(std::min<int64_t>(traces, n)) : 0;
  // sample index -> (offset within its slot group, trace) from the part that holds it
  std::map<int64_t, std::vector<std::pair<int, io::TraceData>>> found;
  for (const Part& p : parts) {
    const io::FileLayout& l = p.file.layout();
    const std::vector<int64_t> idx = p.file.sample_indices();
    const long long expect_samples =
        worst ? std::min<long long>(traces, static_cast<long long>(idx.size()))
              : std::count_if(idx.begin(), idx.end(), [&](int64_t i) { return i < traces; });
    if (l.n_trace_slots != expect_samples * per_sample) {
      problems.push_back(p.path + ": has " + std::to_string(l.n_trace_slots) + " trace slots, this buckle expects " +
                         std::to_string(expect_samples * per_sample) + " (written by a different buckle version?)");
      continue;
    }
    int used = 0;
    for (int slot = 0; slot < l.n_trace_slots; ++slot) {
      io::TraceData t = p.file.read_trace(slot);
      if (t.sample_index < 0) continue;
      ++used;
      found[t.sample_index].emplace_back(slot % per_sample, std::move(t));
    }
    if (worst && used == 0 && expect_samples > 0) {
      bool any_ok = false;
      for (size_t j = 0; j < idx.size(); ++j) any_ok = any_ok || rows[static_cast<size_t>(idx[j])].status == "ok";
      if (any_ok)
        problems.push_back(p.path + ": its worst samples were not traced (the run stopped after the sweep); finish it "
                           "with buckle run " + quoted_if_needed(p.file.root().study_file) + " --shard " +
                           shard_name(p.file.root().shard_index, N) +
                           (n != default_samples ? " --samples " + std::to_string(n) : "") + " --resume -o " +
                           quoted_if_needed(p.path));
    }
  }
  if (!problems.empty()) throw MergeInputError(joined(problems, "; "));
  std::vector<int64_t> chosen;  // slot group j -> sample index
  if (traced_samples > 0) {
    if (worst) {
      chosen = worst_rows(rows, traces);
    } else {
      for (int64_t i = 0; i < traced_samples; ++i) chosen.push_back(i);
    }
  }
  for (int64_t i : chosen)
    if (worst && !found.count(i))
      problems.push_back(parts[static_cast<size_t>(owner[static_cast<size_t>(i)])].path + ": sample " +
                         std::to_string(i) + " is among the " + std::to_string(traces) +
                         " worst of the study but has no trace in its shard");
  if (!problems.empty()) throw MergeInputError(joined(problems, "; "));

  // ---- write ----
  const Part& first = parts[by_shard.at(1).front()];
  io::RootInfo root = first.file.root();
  for (const Part& p : parts)
    if (p.file.root().buckle_version != root.buckle_version || p.file.root().git_commit != root.git_commit) {
      report.warnings.push_back(p.path + " was written by buckle " + p.file.root().buckle_version + " (" +
                                p.file.root().git_commit + "), " + first.path + " by " + root.buckle_version + " (" +
                                root.git_commit + "); the merged file names the latter");
    }
  root.shard_index = 1;
  root.shard_count = 1;
  root.created_utc.clear();
  root.study_hash.clear();  // create() computes it from the same text
  io::FileLayout layout;
  layout.n_samples_in_file = n;
  layout.parameter_names = ref_layout.parameter_names;
  layout.parameter_units = ref_layout.parameter_units;
  for (const SweepParameter& p : study.sweep.columns()) layout.parameter_applies_to.push_back(applies_to_column(p));
  layout.n_trace_slots = traced_samples * per_sample;
  layout.trace_capacity = ref_layout.trace_capacity;
  layout.quantile_levels = ref_layout.quantile_levels;
  layout.nested_outer_points = ref_layout.nested_outer_points;
  layout.nested_outer_parameters = ref_layout.nested_outer_parameters;
  layout.morris_summary = ref_layout.morris_summary;
  layout.sample_index = {0, 1};
  layout.sobol_quantities = ref_layout.sobol_quantities;
  layout.copula = ref_layout.copula;

  const fs::path target(output);
  std::string temp_name = ".";
  temp_name += target.filename().string();
  temp_name += ".merging-";
  temp_name += std::to_string(::getpid());
  const fs::path temp = target.parent_path() / temp_name;
  fs::remove(temp, ec);
  try {
    io::ResultsFile out = io::ResultsFile::create(temp.string(), layout, root, first.file.nominal(), false);
    for (int64_t i = 0; i < n; ++i) {
      out.write_row(i, rows[static_cast<size_t>(i)]);
      if (rows[static_cast<size_t>(i)].status == "error") ++report.failed;
    }
    for (size_t j = 0; j < chosen.size(); ++j) {
      const auto it = found.find(chosen[j]);
      if (it == found.end()) continue;  // a "first" sample that failed before it had traces
      for (const auto& [offset, trace] : it->second) {
        out.write_trace(static_cast<int>(j) * per_sample + offset, trace);
        ++report.trace_slots_used;
      }
    }
    io::DesignLayout design = build_plan(study.sweep, static_cast<uint64_t>(study.study.seed), n).design_layout();
    design.quantities = layout.sobol_quantities;
    out.write_summary(io::summarize(rows, layout.parameter_names.size(), layout.quantile_levels, design));
    out.close();
  } catch (...) {
    fs::remove(temp, ec);
    throw;
  }
  fs::rename(temp, target, ec);
  if (ec) {
    fs::remove(temp, ec);
    throw MergeInputError(output + ": cannot move the merged file into place: " + ec.message());
  }
  report.samples = n;
  report.study_name = root.study_name;
  return report;
}

}  // namespace buckle::study
