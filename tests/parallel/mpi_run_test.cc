// `mpirun -n 2 buckle run / optimize` (MPI build only; skipped otherwise): one file comes out,
// equal to the single-process file (every dataset through the io API, bit for bit, and every
// stored byte but the wall-clock objects); a rank killed with SIGKILL mid-run leaves a file
// that `buckle run --resume`, with or without mpirun, completes to the same file; a robust
// optimisation gives the same history. The MPI jobs are started as parallel_test_support.h
// says (the one place for the launcher's flags).

#include <H5Cpp.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "engine/io/results_file.h"
#include "tests/parallel/parallel_test_support.h"
#include "tests/support/results_compare.h"

extern char** environ;

namespace buckle::test {
namespace {

#ifndef BUCKLE_WITH_MPI
#define SKIP_WITHOUT_MPI() GTEST_SKIP() << "built without MPI (-DBUCKLE_WITH_MPI=ON builds these tests)"
#else
#define SKIP_WITHOUT_MPI() (void)0
#endif

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

TEST(MpiRun, TwoRanksGiveTheSingleProcessFile) {
  SKIP_WITHOUT_MPI();
  TempDir dir;
  for (const auto& [name, evaluate] : {std::pair{"first", kEvaluateFirst}, {"worst", kEvaluateWorst}}) {
    SCOPED_TRACE(name);
    const std::string study = dir.write(std::string(name) + ".toml", cheap_study(16, evaluate));
    const std::string single = dir.file(std::string(name) + "-single.h5");
    const std::string mpi = dir.file(std::string(name) + "-mpi.h5");
    const CommandResult s = buckle("run " + shell_quoted(study) + " -o " + shell_quoted(single) + " --threads 2 --quiet");
    ASSERT_LE(s.exit_code, 1) << s.output;
    const CommandResult m = mpi_buckle(2, "run " + shell_quoted(study) + " -o " + shell_quoted(mpi) + " --threads 1");
    EXPECT_EQ(m.exit_code, s.exit_code) << m.output;
    EXPECT_NE(m.output.find("results: " + mpi), std::string::npos) << m.output;  // rank 0 reports, once
    EXPECT_EQ(m.output.find("results: " + mpi), m.output.rfind("results: " + mpi)) << m.output;
    EXPECT_SAME_RESULTS(single, mpi);
    // --resume of the complete file under mpirun changes nothing.
    const CommandResult again = mpi_buckle(2, "run " + shell_quoted(study) + " -o " + shell_quoted(mpi) + " --resume --quiet");
    EXPECT_EQ(again.exit_code, s.exit_code) << again.output;
    EXPECT_SAME_RESULTS(single, mpi);
  }
  // One rank is one process: the plain path.
  const std::string study = dir.file("first.toml");
  const std::string one = dir.file("one-rank.h5");
  const CommandResult r = mpi_buckle(1, "run " + shell_quoted(study) + " -o " + shell_quoted(one) + " --threads 2 --quiet");
  EXPECT_LE(r.exit_code, 1) << r.output;
  EXPECT_SAME_RESULTS(dir.file("first-single.h5"), one);
  // Bad input on rank 0 (an existing file without --force) is reported once, exit code 2.
  const CommandResult exists = mpi_buckle(2, "run " + shell_quoted(study) + " -o " + shell_quoted(one));
  EXPECT_EQ(exists.exit_code, 2) << exists.output;
  EXPECT_NE(exists.output.find("already exists"), std::string::npos) << exists.output;
}

// ---- a rank killed mid-run ------------------------------------------------------------------

pid_t spawn_shell(const std::string& command) {
  pid_t pid = -1;
  const std::string line = "exec " + command;
  const char* argv[] = {"/bin/sh", "-c", line.c_str(), nullptr};
  if (posix_spawn(&pid, "/bin/sh", nullptr, nullptr, const_cast<char* const*>(argv), environ) != 0) return -1;
  return pid;
}

// The state letter of /proc/PID/stat ('R', 'S', 'T' stopped, ...) and the parent's pid.
bool proc_state(const std::filesystem::path& proc, char* state, long* ppid) {
  std::ifstream stat(proc / "stat");
  std::string text((std::istreambuf_iterator<char>(stat)), std::istreambuf_iterator<char>());
  const size_t close = text.rfind(')');
  return close != std::string::npos && std::sscanf(text.c_str() + close + 1, " %c %ld", state, ppid) == 2;
}

// The pid of the child of `parent` whose environment says OMPI_COMM_WORLD_RANK=rank, or -1.
pid_t rank_pid(pid_t parent, int rank) {
  for (const auto& e : std::filesystem::directory_iterator("/proc")) {
    const std::string name = e.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    char state = 0;
    long ppid = 0;
    if (!proc_state(e.path(), &state, &ppid) || ppid != parent) continue;
    const std::string env = read_text((e.path() / "environ").string());
    if (env.find(std::string("OMPI_COMM_WORLD_RANK=") + std::to_string(rank) + '\0') != std::string::npos)
      return static_cast<pid_t>(std::stol(name));
  }
  return -1;
}

bool stopped(pid_t pid) {
  char state = 0;
  long ppid = 0;
  return proc_state("/proc/" + std::to_string(pid), &state, &ppid) && state == 'T';
}

// Committed rows of a file another process is writing (0 while it cannot be read).
long long committed_rows(const std::string& path) {
  try {
    const io::ResultsFile f = io::ResultsFile::open_existing(path, false);
    long long n = 0;
    for (uint8_t c : f.completed()) n += c;
    return n;
  } catch (const std::exception&) {
    return 0;
  }
}

// Starts `mpirun -n 2 buckle run ...` with the writer's stop hook at `rows` committed rows
// (batch_runner.cc, BUCKLE_TEST_STOP_AFTER_ROWS): rank 0 stops itself there, so the kill falls
// at a row count the test chose, not at a moment of the clock. Then kills rank `victim` with
// SIGKILL (a stopped writer dies as it is; a killed worker takes the job down through mpirun)
// and waits for mpirun to end. Returns the committed rows.
long long run_and_kill(const std::string& args, const std::string& file, long long rows, int victim,
                       const std::string& log) {
  setenv("BUCKLE_TEST_STOP_AFTER_ROWS", std::to_string(rows).c_str(), 1);
  const pid_t mpirun_pid = spawn_shell(mpirun(2) + " " + shell_quoted(buckle_binary()) + " " + args + " > " + shell_quoted(log) + " 2>&1");
  unsetenv("BUCKLE_TEST_STOP_AFTER_ROWS");
  EXPECT_GT(mpirun_pid, 0);
  // The wait is for a state (the writer stopped), with a generous bound against a hang.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(300);
  pid_t writer_pid = -1, victim_pid = -1;
  while (std::chrono::steady_clock::now() < deadline) {
    if (writer_pid < 0) writer_pid = rank_pid(mpirun_pid, 0);
    if (victim_pid < 0) victim_pid = rank_pid(mpirun_pid, victim);
    if (writer_pid > 0 && victim_pid > 0 && stopped(writer_pid)) break;
    int status = 0;
    if (waitpid(mpirun_pid, &status, WNOHANG) == mpirun_pid) {
      ADD_FAILURE() << "mpirun ended before the writer reached " << rows << " rows:\n" << read_text(log);
      return -1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  EXPECT_TRUE(writer_pid > 0 && stopped(writer_pid)) << "the writer of mpirun " << mpirun_pid << " did not stop";
  EXPECT_GT(victim_pid, 0) << "no rank " << victim << " under mpirun " << mpirun_pid;
  if (victim_pid > 0) kill(victim_pid, SIGKILL);
  if (victim != 0 && writer_pid > 0) kill(writer_pid, SIGKILL);  // mpirun would end it too, later
  int status = 0;
  waitpid(mpirun_pid, &status, 0);
  setenv("HDF5_USE_FILE_LOCKING", "FALSE", 1);
  const long long left = committed_rows(file);
  unsetenv("HDF5_USE_FILE_LOCKING");
  EXPECT_FALSE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "mpirun succeeded although a rank was killed";
  return left;
}

// Resume under mpirun takes the plan size from the file on rank 0 and announces it to the other
// ranks with the setup: a Latin hypercube (whose values depend on the sample count) of
// --samples 10 out of 16 resumes without repeating --samples to the single-process file.
TEST(MpiRun, ResumeTakesThePlanSizeFromTheFileOnEveryRank) {
  SKIP_WITHOUT_MPI();
  TempDir dir;
  std::string text = cheap_study(16, kEvaluateFirst);
  text.replace(text.find("\"monte_carlo\""), 13, "\"latin_hypercube\"");
  const std::string study = dir.write("lhs.toml", text);
  const std::string single = dir.file("single.h5"), mpi = dir.file("mpi.h5");
  const CommandResult s = buckle("run " + shell_quoted(study) + " -o " + shell_quoted(single) + " --samples 10 --quiet");
  ASSERT_LE(s.exit_code, 1) << s.output;
  const CommandResult m = mpi_buckle(2, "run " + shell_quoted(study) + " -o " + shell_quoted(mpi) + " --samples 10 --quiet");
  ASSERT_EQ(m.exit_code, s.exit_code) << m.output;
  {  // rows 2.. count as not computed
    H5::H5File h(mpi, H5F_ACC_RDWR);
    H5::DataSet d = h.openDataSet("/samples/completed");
    std::vector<uint8_t> flags(10, 0);
    flags[0] = flags[1] = 1;
    d.write(flags.data(), H5::PredType::NATIVE_UINT8);
  }
  const CommandResult r = mpi_buckle(2, "run " + shell_quoted(study) + " -o " + shell_quoted(mpi) + " --resume --threads 1");
  EXPECT_EQ(r.exit_code, s.exit_code) << r.output;
  EXPECT_NE(r.output.find("2 from the file"), std::string::npos) << r.output;
  EXPECT_SAME_RESULTS(single, mpi);
}

// A sobol_sequence study (sample i: Sobol point i + 1, by index alone) gives the single-process
// file under mpirun, and resumes to it after rows were lost.
TEST(MpiRun, SobolSequenceGivesTheSingleProcessFile) {
  SKIP_WITHOUT_MPI();
  TempDir dir;
  std::string text = cheap_study(12, kEvaluateFirst);
  text.replace(text.find("\"monte_carlo\""), 13, "\"sobol_sequence\"");
  const std::string study = dir.write("sobol.toml", text);
  const std::string single = dir.file("single.h5"), mpi = dir.file("mpi.h5");
  const CommandResult s = buckle("run " + shell_quoted(study) + " -o " + shell_quoted(single) + " --threads 1 --quiet");
  ASSERT_LE(s.exit_code, 1) << s.output;
  const CommandResult m = mpi_buckle(2, "run " + shell_quoted(study) + " -o " + shell_quoted(mpi) + " --threads 1 --quiet");
  ASSERT_EQ(m.exit_code, s.exit_code) << m.output;
  EXPECT_SAME_RESULTS(single, mpi);
  {  // rows 3.. count as not computed
    H5::H5File h(mpi, H5F_ACC_RDWR);
    H5::DataSet d = h.openDataSet("/samples/completed");
    std::vector<uint8_t> flags(12, 0);
    flags[0] = flags[1] = flags[2] = 1;
    d.write(flags.data(), H5::PredType::NATIVE_UINT8);
  }
  const CommandResult r = mpi_buckle(2, "run " + shell_quoted(study) + " -o " + shell_quoted(mpi) + " --resume --threads 1");
  EXPECT_EQ(r.exit_code, s.exit_code) << r.output;
  EXPECT_NE(r.output.find("3 from the file"), std::string::npos) << r.output;
  EXPECT_SAME_RESULTS(single, mpi);
}

// A sobol study (a Saltelli design; each row computed from its plan index) gives the
// single-process file under mpirun, /summary/sobol included, and resumes to it.
TEST(MpiRun, SobolGivesTheSingleProcessFile) {
  SKIP_WITHOUT_MPI();
  TempDir dir;
  std::string text = cheap_study(4, kEvaluateFirst);
  text.replace(text.find("\"monte_carlo\""), 13, "\"sobol\"");
  const std::string study = dir.write("sobol.toml", text);
  const std::string single = dir.file("single.h5"), mpi = dir.file("mpi.h5");
  const CommandResult s = buckle("run " + shell_quoted(study) + " -o " + shell_quoted(single) + " --threads 1 --quiet");
  ASSERT_LE(s.exit_code, 1) << s.output;
  const CommandResult m = mpi_buckle(2, "run " + shell_quoted(study) + " -o " + shell_quoted(mpi) + " --threads 1 --quiet");
  ASSERT_EQ(m.exit_code, s.exit_code) << m.output;
  EXPECT_SAME_RESULTS(single, mpi);
  {  // rows 3.. count as not computed
    H5::H5File h(mpi, H5F_ACC_RDWR);
    H5::DataSet d = h.openDataSet("/samples/completed");
    std::vector<uint8_t> flags(16, 0);
    flags[0] = flags[1] = flags[2] = 1;
    d.write(flags.data(), H5::PredType::NATIVE_UINT8);
  }
  const CommandResult r = mpi_buckle(2, "run " + shell_quoted(study) + " -o " + shell_quoted(mpi) + " --resume --threads 1");
  EXPECT_EQ(r.exit_code, s.exit_code) << r.output;
  EXPECT_NE(r.output.find("3 from the file"), std::string::npos) << r.output;
  EXPECT_SAME_RESULTS(single, mpi);
}

// A nested study (outer f_c x inner Monte Carlo; sample i: inner sample i / 3 at outer point
// i % 3) gives the single-process file, /summary/nested included, under mpirun, and resumes to
// it after rows were lost.
TEST(MpiRun, NestedGivesTheSingleProcessFile) {
  SKIP_WITHOUT_MPI();
  TempDir dir;
  std::string text = cheap_study(4, kEvaluateFirst);
  text.replace(text.find("\"monte_carlo\""), 13, "\"nested\"");
  text.replace(text.find("[[sweep.parameter]]"), 0,
               "[[sweep.outer]]\npath = \"controller.highpass_cutoff_Hz\"\nvalues = [100.0, 200.0, 500.0]\n");
  const std::string study = dir.write("nested.toml", text);
  const std::string single = dir.file("single.h5"), mpi = dir.file("mpi.h5");
  const CommandResult s = buckle("run " + shell_quoted(study) + " -o " + shell_quoted(single) + " --threads 1 --quiet");
  ASSERT_LE(s.exit_code, 1) << s.output;
  const CommandResult m = mpi_buckle(2, "run " + shell_quoted(study) + " -o " + shell_quoted(mpi) + " --threads 1 --quiet");
  ASSERT_EQ(m.exit_code, s.exit_code) << m.output;
  EXPECT_SAME_RESULTS(single, mpi);
  {  // rows 3.. count as not computed
    H5::H5File h(mpi, H5F_ACC_RDWR);
    H5::DataSet d = h.openDataSet("/samples/completed");
    std::vector<uint8_t> flags(12, 0);
    flags[0] = flags[1] = flags[2] = 1;
    d.write(flags.data(), H5::PredType::NATIVE_UINT8);
  }
  const CommandResult r = mpi_buckle(2, "run " + shell_quoted(study) + " -o " + shell_quoted(mpi) + " --resume --threads 1");
  EXPECT_EQ(r.exit_code, s.exit_code) << r.output;
  EXPECT_NE(r.output.find("3 from the file"), std::string::npos) << r.output;
  EXPECT_SAME_RESULTS(single, mpi);
  H5::H5File h(mpi, H5F_ACC_RDONLY);
  EXPECT_TRUE(h.nameExists("/summary/nested"));
}

// A morris study (sample i: step i % (P + 1) of trajectory i / (P + 1), by index alone) gives
// the single-process file, /summary/morris included, under mpirun, and resumes to it.
TEST(MpiRun, MorrisGivesTheSingleProcessFile) {
  SKIP_WITHOUT_MPI();
  TempDir dir;
  std::string text = cheap_study(4, kEvaluateFirst);
  text.replace(text.find("\"monte_carlo\""), 13, "\"morris\"");
  const std::string study = dir.write("morris.toml", text);
  const std::string single = dir.file("single.h5"), mpi = dir.file("mpi.h5");
  const CommandResult s = buckle("run " + shell_quoted(study) + " -o " + shell_quoted(single) + " --threads 1 --quiet");
  ASSERT_LE(s.exit_code, 1) << s.output;
  const CommandResult m = mpi_buckle(2, "run " + shell_quoted(study) + " -o " + shell_quoted(mpi) + " --threads 1 --quiet");
  ASSERT_EQ(m.exit_code, s.exit_code) << m.output;
  EXPECT_SAME_RESULTS(single, mpi);
  {  // rows 3.. count as not computed
    H5::H5File h(mpi, H5F_ACC_RDWR);
    H5::DataSet d = h.openDataSet("/samples/completed");
    std::vector<uint8_t> flags(12, 0);
    flags[0] = flags[1] = flags[2] = 1;
    d.write(flags.data(), H5::PredType::NATIVE_UINT8);
  }
  const CommandResult r = mpi_buckle(2, "run " + shell_quoted(study) + " -o " + shell_quoted(mpi) + " --resume --threads 1");
  EXPECT_EQ(r.exit_code, s.exit_code) << r.output;
  EXPECT_NE(r.output.find("3 from the file"), std::string::npos) << r.output;
  EXPECT_SAME_RESULTS(single, mpi);
}

// A study with a Gaussian copula gives the single-process file under mpirun (its values and
// /summary/copula), and resumes to it after rows were lost.
TEST(MpiRun, CopulaStudyGivesTheSingleProcessFile) {
  SKIP_WITHOUT_MPI();
  TempDir dir;
  const std::string study = dir.write("copula.toml", cheap_copula_study(12, kEvaluateFirst));
  const std::string single = dir.file("single.h5"), mpi = dir.file("mpi.h5");
  const CommandResult s = buckle("run " + shell_quoted(study) + " -o " + shell_quoted(single) + " --threads 1 --quiet");
  ASSERT_LE(s.exit_code, 1) << s.output;
  const CommandResult m = mpi_buckle(2, "run " + shell_quoted(study) + " -o " + shell_quoted(mpi) + " --threads 1 --quiet");
  ASSERT_EQ(m.exit_code, s.exit_code) << m.output;
  EXPECT_SAME_RESULTS(single, mpi);
  ASSERT_TRUE(io::ResultsFile::open_existing(mpi, false).read_summary().copula.has_value());
  {  // rows 3.. count as not computed
    H5::H5File h(mpi, H5F_ACC_RDWR);
    H5::DataSet d = h.openDataSet("/samples/completed");
    std::vector<uint8_t> flags(12, 0);
    flags[0] = flags[1] = flags[2] = 1;
    d.write(flags.data(), H5::PredType::NATIVE_UINT8);
  }
  const CommandResult r = mpi_buckle(2, "run " + shell_quoted(study) + " -o " + shell_quoted(mpi) + " --resume --threads 1");
  EXPECT_EQ(r.exit_code, s.exit_code) << r.output;
  EXPECT_NE(r.output.find("3 from the file"), std::string::npos) << r.output;
  EXPECT_SAME_RESULTS(single, mpi);
}

TEST(MpiRun, KilledRankLeavesAFileThatResumeCompletes) {
  SKIP_WITHOUT_MPI();
  TempDir dir;
  // Enough cheap samples that the first flush (64 rows) comes well before the end.
  constexpr int kSamples = 400;
  const std::string study = dir.write("study.toml", cheap_study(kSamples, kEvaluateFirst));
  const std::string single = dir.file("single.h5");
  const CommandResult s = buckle("run " + shell_quoted(study) + " -o " + shell_quoted(single) + " --threads 2 --quiet");
  ASSERT_LE(s.exit_code, 1) << s.output;

  // A worker rank dies; the file is finished by a plain run.
  {
    const std::string file = dir.file("killed-worker.h5");
    const long long kept = run_and_kill("run " + shell_quoted(study) + " -o " + shell_quoted(file) + " --threads 1 --quiet", file,
                                        64, 1, dir.file("worker.log"));
    EXPECT_GE(kept, 64);
    EXPECT_LT(kept, kSamples) << "the job finished before the kill: make the study longer";
    const CommandResult r = buckle("run " + shell_quoted(study) + " -o " + shell_quoted(file) + " --resume --threads 2");
    EXPECT_EQ(r.exit_code, s.exit_code) << r.output;
    EXPECT_NE(r.output.find(std::to_string(kept) + " from the file"), std::string::npos) << r.output;
    EXPECT_SAME_RESULTS(single, file);
  }
  // Rank 0 (the writer) dies; the file is finished under mpirun.
  {
    const std::string file = dir.file("killed-writer.h5");
    const long long kept = run_and_kill("run " + shell_quoted(study) + " -o " + shell_quoted(file) + " --threads 1 --quiet", file,
                                        64, 0, dir.file("writer.log"));
    EXPECT_GE(kept, 64);
    EXPECT_LT(kept, kSamples) << "the job finished before the kill: make the study longer";
    const CommandResult r = mpi_buckle(2, "run " + shell_quoted(study) + " -o " + shell_quoted(file) + " --resume --threads 1");
    EXPECT_EQ(r.exit_code, s.exit_code) << r.output;
    EXPECT_SAME_RESULTS(single, file);
  }
}

// ---- robust optimisation ----------------------------------------------------------------------

const char* kRobustOptimize = R"([study]
name = "parallel_optimize_test"
seed = 3
[model]
nodes = 7
[load]
start_N = 2000.0
end_N = 3500.0
[optimize]
algorithm = "LN_BOBYQA"
objective = "eigen"
robust = "quantile"
quantile = 0.25
inner_samples = 5
fresh_samples = 3
max_evaluations = 4
seed = 11
[[optimize.variable]]
path = "controller.q.q1_y"
tie = ["controller.q.q1_z"]
low = 1e10
high = 1e14
[[optimize.variable]]
path = "controller.highpass_cutoff_Hz"
low = 50.0
high = 500.0
[sweep]
method = "monte_carlo"
samples = 5
[[sweep.parameter]]
path = "model.support_A.k_r_y"
distribution = "uniform"
tolerance = "± 10 %"
[[sweep.parameter]]
path = "model.support_B.k_r_z"
distribution = "uniform"
tolerance = "± 10 %"
)";

TEST(MpiOptimize, RobustHistoryEqualsTheSingleProcessRun) {
  SKIP_WITHOUT_MPI();
  TempDir dir;
  const std::string study = dir.write("optimize.toml", kRobustOptimize);
  const std::string single = dir.file("single.h5"), mpi = dir.file("mpi.h5");
  const CommandResult s =
      run_command(shell_quoted(buckle_binary()) + " optimize " + shell_quoted(study) + " -o " + shell_quoted(single) + " --threads 2 --quiet --json", false);
  ASSERT_EQ(s.exit_code, 0) << s.output;
  const CommandResult m = run_command(mpirun(2) + " " + shell_quoted(buckle_binary()) + " optimize " + shell_quoted(study) + " -o " +
                                          shell_quoted(mpi) + " --threads 1 --quiet --json", false);
  ASSERT_EQ(m.exit_code, 0) << m.output;
  {
    const io::ResultsFile f = io::ResultsFile::open_existing(single, false);
    ASSERT_EQ(f.optimization_length(), 4);
  }
  EXPECT_SAME_RESULTS(single, mpi);
  // The same report (one JSON document: rank 0 prints) and the same best-design study file.
  nlohmann::json js = nlohmann::json::parse(s.output), jm = nlohmann::json::parse(m.output);
  for (nlohmann::json* j : {&js, &jm}) {
    j->erase("wall_time_s");
    j->erase("output");
    j->erase("best_study");
  }
  EXPECT_EQ(js, jm);
  auto best_text = [&](const std::string& name, const std::string& results) {  // without its own paths
    std::string t = read_text(dir.file(name));
    for (size_t at; (at = t.find(dir.file(name))) != std::string::npos;) t.replace(at, dir.file(name).size(), "BEST");
    for (size_t at; (at = t.find(results)) != std::string::npos;) t.replace(at, results.size(), "RESULTS");
    return t;
  };
  EXPECT_EQ(best_text("single_best.toml", single), best_text("mpi_best.toml", mpi));
}

}  // namespace
}  // namespace buckle::test
