#pragma once
// Shared pieces of tests/parallel: a temporary directory, small and cheap study files, running
// the buckle binary, and the one place that says how the tests start MPI jobs.

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include "tests/support/results_compare.h"
#include "tests/support/paths.h"
#include "tests/support/temp_dir.h"

namespace buckle::test {

namespace fs = std::filesystem;


// `buckle ARGS` (stderr merged into the output).
inline CommandResult buckle(const std::string& args) { return run_command(shell_quoted(buckle_binary()) + " " + args); }

// A cheap study (7 nodes, a short fast ramp, ramp + frozen-load boundary, passive and controlled
// traces) whose wide normal spread on a rotational stiffness makes about one sample in ten an
// error row, so failed samples travel through sharding, merging and MPI too. `extra` is
// appended (e.g. an [evaluate] table). The physics is not the point; every code path is.
inline std::string cheap_study(int samples, const std::string& evaluate) {
  return R"([study]
name = "parallel_test"
seed = 5
[model]
nodes = 7
[load]
start_N = 2000.0
end_N = 3000.0
ramp_rate_N_per_s = 4000.0
[sweep]
method = "monte_carlo"
samples = )" + std::to_string(samples) + R"(
[[sweep.parameter]]
path = "model.support_A.k_r_y"
distribution = "normal"
relative_std = 0.8
[[sweep.parameter]]
path = "imperfection.force_N"
distribution = "lognormal"
relative_std = 0.5
)" + evaluate;
}

// cheap_study with a third parameter (k_r_y of support B) coupled to support A's by a Gaussian
// copula (rank correlation 0.8).
inline std::string cheap_copula_study(int samples, const std::string& evaluate) {
  return cheap_study(samples, R"([[sweep.parameter]]
path = "model.support_B.k_r_y"
distribution = "uniform"
tolerance = "± 10 %"
[sweep.copula]
parameters = ["model.support_A.k_r_y", "model.support_B.k_r_y"]
rank_correlation = [[1.0, 0.8], [0.8, 1.0]]
)" + evaluate);
}

inline const char* kEvaluateFirst = R"([evaluate]
mode = "both"
passive = true
traces = 4
)";

inline const char* kEvaluateWorst = R"([evaluate]
mode = "ramp"
passive = true
traces = 3
trace_selection = "worst"
)";

// The two results files are byte-for-byte equal up to the wall-clock measurements.
#define EXPECT_SAME_RESULTS(a, b) \
  EXPECT_EQ(::buckle::test::differences_text(a, b), "") << (a) << " vs " << (b)

// ---- MPI: the one place that says how the tests start a job --------------------------------
//
// Open MPI's mpirun as the Debian package installs it (BUCKLE_MPIEXEC, from CMake's FindMPI),
// with what a CI container needs: --allow-run-as-root (CI runs as root), --oversubscribe (the
// tests may start more ranks than the machine has cores, and ctest runs two tests at once),
// shared memory between the ranks only (--mca btl self,vader; no network needed) without the
// cross-memory-attach single copy that ptrace restrictions in containers break
// (btl_vader_single_copy_mechanism none), and --bind-to none so that a rank's threads are not
// pinned to one core.
inline std::string mpirun(int ranks) {
#ifdef BUCKLE_MPIEXEC
  std::string s = BUCKLE_MPIEXEC;
#else
  std::string s = "mpirun";
#endif
  s += " -n " + std::to_string(ranks) +
       " --oversubscribe --bind-to none --mca btl self,vader --mca btl_vader_single_copy_mechanism none";
  if (geteuid() == 0) s += " --allow-run-as-root";
  return s;
}

// `mpirun -n RANKS buckle ARGS`.
inline CommandResult mpi_buckle(int ranks, const std::string& args) {
  return run_command(mpirun(ranks) + " " + shell_quoted(buckle_binary()) + " " + args);
}

}  // namespace buckle::test
