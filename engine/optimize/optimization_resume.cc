#include "engine/optimize/optimization_resume.h"

#include <filesystem>

#include "engine/io/check_results.h"
#include "engine/io/study_hash.h"
#include "engine/runner/batch_runner.h"

namespace buckle::study {
namespace {

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

}  // namespace

io::ResultsFile open_optimization_for_resume(const StudyDefinition& study, const std::string& path,
                                             const io::FileLayout& expected) {
  if (!std::filesystem::exists(path))
    throw RunInputError(path + ": --resume needs the results file of an earlier `buckle optimize` (none there)");
  const io::CheckReport check = io::check_results_file(path);
  if (!check.ok()) {
    if (!check.opened) (void)io::ResultsFile::open_existing(path, true);  // its own words (locked, not HDF5)
    throw RunInputError(path + ": cannot resume, not a valid results file: " + io::first_problem_line(check));
  }
  io::ResultsFile f = io::ResultsFile::open_existing(path, true);
  const io::RootInfo& root = f.root();
  if (root.study_kind != "optimization")
    throw RunInputError(path + ": is not the results file of `buckle optimize` (study_kind " + root.study_kind +
                        "); --resume continues an optimization in its own file");
  if (root.schema_version < 2)
    throw RunInputError(path + ": has results layout version " + std::to_string(root.schema_version) +
                        ", which does not record how the search ended; --resume continues files of version 2 "
                        "(start a new optimization, or keep the file as it is)");
  const std::string hash = io::study_hash(study.text, study.overrides);
  if (root.study_hash != hash)
    throw RunInputError(path + ": was written by a different study (SHA-256 " + root.study_hash.substr(0, 12) +
                        "..., " + study.file + (study.overrides.empty() ? "" : " with its --set overrides") + " " +
                        hash.substr(0, 12) +
                        "...); --resume needs the same study text and --set overrides. Run without --resume (with "
                        "--force to overwrite) or use the original study file");
  const io::FileLayout& l = f.layout();
  if (l.optimization_variable_names != expected.optimization_variable_names ||
      l.optimization_capacity != expected.optimization_capacity ||
      l.n_samples_in_file != expected.n_samples_in_file)
    throw RunInputError(path + ": its layout does not fit the study (design variables " +
                        joined(l.optimization_variable_names) + ", " + std::to_string(l.optimization_capacity) +
                        " evaluations, " + std::to_string(l.n_samples_in_file) + " confirmation rows; the study: " +
                        joined(expected.optimization_variable_names) + ", " +
                        std::to_string(expected.optimization_capacity) + ", " +
                        std::to_string(expected.n_samples_in_file) + ")");
  return f;
}

std::vector<io::OptimizationEntry> read_history(const io::ResultsFile& file) {
  std::vector<io::OptimizationEntry> history;
  for (int64_t k = 0; k < file.optimization_length(); ++k) history.push_back(file.read_optimization_entry(k));
  return history;
}

}  // namespace buckle::study
