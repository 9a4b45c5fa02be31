#pragma once
// An empty results file with stiffness_tolerance_mc.toml's layout (14 parameters, no traces),
// for the benchmarks of the writer and of /summary (writer_bench.cc, summary_memory.cc), which
// fill it with synthetic rows instead of computed samples.

#include <cstdint>
#include <string>

#include "engine/io/results_file.h"

namespace buckle::bench {

inline constexpr int kSyntheticParameters = 14;

// `rows` rows for a Monte Carlo study `name` evaluated as `evaluate` (ramp | eigen | both);
// replaces an existing file.
inline io::ResultsFile create_synthetic_file(const std::string& path, int64_t rows, const std::string& name,
                                             const std::string& evaluate) {
  io::FileLayout l;
  l.n_samples_in_file = rows;
  for (int j = 0; j < kSyntheticParameters; ++j) {
    l.parameter_names.push_back("model.parameter_" + std::to_string(j));
    l.parameter_units.push_back("1");
  }
  io::RootInfo root;
  root.study_name = name;
  root.study_kind = "monte_carlo";
  root.study_text = "# " + name + "\n";
  root.evaluate = evaluate;
  root.n_samples = rows;
  io::NominalInfo nominal;
  nominal.F_cr_N = 3206.2;
  return io::ResultsFile::create(path, l, root, nominal, true);
}

}  // namespace buckle::bench
