// `buckle run` through the binary (engine/cli/cmd_run.cc): a run killed with SIGKILL (or
// interrupted with SIGINT) at several points and continued with --resume gives the same bytes
// as an uninterrupted run; failed samples make exit code 1; bad input exits 2 with file:line:col,
// key and value and leaves the output untouched; every example study runs scaled down and passes
// check-results; --dry-run and the progress line.
//
// Determinism is checked on the stored bytes of every dataset and attribute
// (tests/support/results_compare.h), except /samples/wall_time_s and the root attribute
// created_utc (wall-clock measurements). Study files are written into a fresh temporary
// directory; the small studies use 7 nodes and short ramps so that a sample takes ~20-40 ms.

#include <H5Cpp.h>
#include <fcntl.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "engine/io/check_results.h"
#include "engine/io/results_file.h"
#include "engine/io/results_schema.h"
#include "engine/io/summary.h"
#include "engine/sampling/sampling.h"
#include "engine/study/study_parser.h"
#include "tests/support/results_compare.h"
#include "tests/support/paths.h"
#include "tests/support/temp_dir.h"

namespace buckle {
namespace {

namespace fs = std::filesystem;
using test::TempDir;


std::string read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// `buckle run ARGS` with stdout and stderr captured separately (stderr through a file).
struct RunResult {
  int exit_code = -1;
  std::string out, err;
};

RunResult buckle_run(const std::string& args, const TempDir& dir) {
  const std::string err_file = dir.file("stderr.txt");
  const test::CommandResult r =
      test::run_command(test::shell_quoted(test::buckle_binary()) + " run " + args + " 2>" + test::shell_quoted(err_file), false);
  RunResult out{r.exit_code, r.output, read_bytes(err_file)};
  fs::remove(err_file);
  return out;
}

int check_results(const std::string& path) {
  return test::run_command(test::shell_quoted(test::buckle_binary()) + " check-results " + test::shell_quoted(path)).exit_code;
}

// A small, cheap Monte Carlo study: about one sample in ten draws a negative rotational
// stiffness (an error row); ramp + frozen-load boundary, traces of the first two samples.
std::string small_study(int samples, int seed = 11) {
  return "[study]\nname = \"run_cli\"\nseed = " + std::to_string(seed) +
         "\n[model]\nnodes = 7\n"
         "[load]\nstart_N = 2000.0\nend_N = 4000.0\nramp_rate_N_per_s = 4000.0\n"
         "[sweep]\nmethod = \"monte_carlo\"\nsamples = " + std::to_string(samples) + "\n"
         "[[sweep.parameter]]\npath = \"model.support_A.k_r_y\"\ndistribution = \"normal\"\nrelative_std = 0.8\n"
         "[[sweep.parameter]]\npath = \"imperfection.force_N\"\ndistribution = \"lognormal\"\nrelative_std = 0.5\n"
         "[evaluate]\nmode = \"both\"\npassive = true\ntraces = 2\n";
}

// ---- kill -9 / Ctrl-C and --resume ------------------------------------------------------------

// Starts `buckle run ARGS` with stderr on a pipe, reads its progress lines ("samples D/T ...",
// one per 10 % without a terminal) and sends `sig` as soon as D >= threshold. Returns the wait
// status and the last count seen. Driving the kill by the child's own progress (not by a timer)
// makes the moment independent of the machine's speed: the batch runner flushes (commits) every
// 64 rows before it reports them, so a kill after a line with D >= 64 leaves committed rows.
struct Interrupted {
  int status = 0;
  long long seen = -1;
  std::string err;  // all of stderr
};

Interrupted run_and_signal(const std::vector<std::string>& args, long long threshold, int sig) {
  int fds[2];
  if (pipe(fds) != 0) throw std::runtime_error("pipe failed");
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) {
    dup2(fds[1], STDERR_FILENO);
    const int null = open("/dev/null", O_WRONLY);
    dup2(null, STDOUT_FILENO);
    close(fds[0]);
    close(fds[1]);
    std::vector<std::string> all = {test::buckle_binary(), "run"};
    all.insert(all.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (std::string& a : all) argv.push_back(a.data());
    argv.push_back(nullptr);
    execv(argv[0], argv.data());
    _exit(127);
  }
  close(fds[1]);
  FILE* in = fdopen(fds[0], "r");
  Interrupted r;
  const std::regex progress(R"(^samples (\d+)/(\d+))");
  char* line = nullptr;
  size_t capacity = 0;
  bool sent = false;
  while (getline(&line, &capacity, in) > 0) {
    r.err += line;
    std::cmatch m;
    if (!sent && std::regex_search(line, m, progress)) {
      r.seen = std::stoll(m[1]);
      if (r.seen >= threshold) {
        kill(pid, sig);
        sent = true;
      }
    }
  }
  free(line);
  fclose(in);
  waitpid(pid, &r.status, 0);
  return r;
}

long long committed_rows(const std::string& path) {
  const io::ResultsFile f = io::ResultsFile::open_existing(path, false);
  long long n = 0;
  for (uint8_t c : f.completed()) n += c;
  return n;
}

TEST(RunCli, KilledOrInterruptedRunsResumeToTheSameBytes) {
  const TempDir dir;
  constexpr long long kSamples = 160;  // flushes at 64 and 128 rows, then at the end
  const std::string study = dir.write("kill.toml", small_study(static_cast<int>(kSamples)));
  const std::string reference = dir.file("reference.h5");
  const RunResult ref = buckle_run(test::shell_quoted(study) + " -o " + test::shell_quoted(reference) + " --threads 2 --quiet", dir);
  ASSERT_EQ(ref.exit_code, 1) << ref.err;  // the study has error rows by design
  ASSERT_EQ(check_results(reference), 0);

  const struct {
    long long threshold;
    int signal;
    long long min_committed;  // rows the kill cannot have lost (flushed before the line)
  } trials[] = {{16, SIGKILL, 0}, {80, SIGKILL, 64}, {130, SIGKILL, 128}, {100, SIGINT, 96}};
  for (const auto& t : trials) {
    SCOPED_TRACE("signal " + std::to_string(t.signal) + " after " + std::to_string(t.threshold) + " samples");
    const std::string path = dir.file("interrupted.h5");
    fs::remove(path);
    const Interrupted r = run_and_signal({study, "-o", path, "--threads", "2"}, t.threshold, t.signal);
    ASSERT_GE(r.seen, t.threshold) << "no progress line reached the threshold";
    if (t.signal == SIGKILL) {
      ASSERT_TRUE(WIFSIGNALED(r.status) && WTERMSIG(r.status) == SIGKILL) << "status " << r.status;
    } else {
      // Ctrl-C: the samples in progress finish, everything is flushed, exit code 130.
      ASSERT_TRUE(WIFEXITED(r.status)) << "status " << r.status;
      EXPECT_EQ(WEXITSTATUS(r.status), 130);
    }
    // The interrupted file is valid as it is, before any resume.
    EXPECT_EQ(check_results(path), 0);
    const long long committed = committed_rows(path);
    std::printf("  signal %d after a progress line of %lld/%lld: %lld rows committed\n", t.signal, r.seen, kSamples,
                committed);
    EXPECT_GE(committed, t.min_committed);
    EXPECT_LT(committed, kSamples);
    if (t.signal == SIGINT) {  // the last line counts the rows the file holds, of its plan
      std::string expected = std::to_string(committed);
      expected.append(" of ").append(std::to_string(kSamples)).append(" rows done, ");
      EXPECT_NE(r.err.find(expected), std::string::npos) << r.err;
    }
    // Resume serially (the reference ran on two threads).
    const RunResult resumed = buckle_run(test::shell_quoted(study) + " -o " + test::shell_quoted(path) + " --resume --threads 1 --quiet", dir);
    EXPECT_EQ(resumed.exit_code, 1) << resumed.err;
    EXPECT_EQ(committed_rows(path), kSamples);
    EXPECT_EQ(test::differences_text(reference, path), "");
  }
}

// ---- exit codes of failed samples ------------------------------------------------------------

// Drawn values can be invalid (a normal stiffness with a relative std of 0.8 draws negatives):
// such samples are error rows naming key and value, the rest are computed (a grid value that is
// invalid alone is refused when the study is read: tests/study/sweep_parser_test.cc).
TEST(RunCli, InvalidSamplesAreErrorRowsAndExitCodeOne) {
  const TempDir dir;
  const std::string study = dir.write(
      "mc.toml",
      "[study]\nseed = 5\n[model]\nnodes = 7\n[load]\nstart_N = 2000.0\nend_N = 2500.0\n[controller]\nkind = \"none\"\n"
      "[evaluate]\nmode = \"eigen\"\n[sweep]\nmethod = \"monte_carlo\"\nsamples = 20\n[[sweep.parameter]]\n"
      "path = \"model.support_A.k_l_y\"\ndistribution = \"normal\"\nrelative_std = 0.8\n");
  const std::string out = dir.file("mc.h5");
  const RunResult r = buckle_run(test::shell_quoted(study) + " -o " + test::shell_quoted(out), dir);
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_EQ(check_results(out), 0);
  const io::ResultsFile f = io::ResultsFile::open_existing(out, false);
  int ok = 0, bad = 0;
  for (int64_t i = 0; i < 20; ++i) {
    const io::SampleRow row = f.read_row(i);
    if (row.status == "ok") {
      ++ok;
      EXPECT_GE(row.parameters[0], 0.0);
    } else {
      ++bad;
      EXPECT_EQ(row.status, "error");
      EXPECT_LT(row.parameters[0], 0.0);
      EXPECT_NE(row.message.find("model.support_A.k_l_y = -"), std::string::npos) << row.message;
    }
  }
  EXPECT_GT(ok, 0);
  EXPECT_GT(bad, 0);
  EXPECT_NE(r.err.find(std::to_string(bad) + " failed"), std::string::npos) << r.err;
}

// ---- bad input -------------------------------------------------------------------------------

struct BadRun {
  const char* name;
  std::string study;  // study text ("" = the valid small study)
  std::string args;   // after STUDY (and -o OUT unless args has its own -o); {FILE} = the study path
  std::vector<std::string> fragments;  // all must appear in the message; {FILE} as above
  bool cli_parse_error = false;  // CLI11's own message: the error line + "Run with --help ..."
};

std::string with_file(std::string s, const std::string& file) {
  for (auto at = s.find("{FILE}"); at != std::string::npos; at = s.find("{FILE}")) s.replace(at, 6, file);
  return s;
}

void PrintTo(const BadRun& b, std::ostream* os) { *os << b.name; }

class BadRunInput : public ::testing::TestWithParam<BadRun> {};

const std::string kMc = "[sweep]\nmethod = \"monte_carlo\"\nsamples = 4\n[[sweep.parameter]]\n";  // entry at line 4
// Two parameters and [sweep.copula] with its parameters (line 11); rank_correlation at line 12.
std::string copula_sweep(const std::string& method, const std::string& rest) {
  return "[sweep]\nmethod = \"" + method + "\"\n" + (method == "grid" ? "" : "samples = 4\n") +
         "[[sweep.parameter]]\npath = \"model.support_A.k_r_y\"\n" +
         (method == "grid" ? "values = [100.0, 200.0]\n" : "tolerance = \"± 5 %\"\n") +
         "[[sweep.parameter]]\npath = \"model.support_B.k_r_y\"\n" +
         (method == "grid" ? "values = [100.0, 200.0]\n" : "tolerance = \"± 5 %\"\n") +
         "[sweep.copula]\nparameters = [\"model.support_A.k_r_y\", \"model.support_B.k_r_y\"]\n" + rest;
}

// Exit 2, one message naming what is wrong, and no output file (nor a temporary one) created.
TEST_P(BadRunInput, ExitsTwoAndCreatesNoFile) {
  const BadRun& b = GetParam();
  const TempDir dir;
  const std::string study = dir.write("t.toml", b.study.empty() ? small_study(4) : b.study);
  const std::string args = with_file(b.args, study);
  const bool own_output = args.rfind("-o ", 0) == 0;
  const RunResult r =
      buckle_run(test::shell_quoted(study) + (own_output ? "" : " -o " + test::shell_quoted(dir.file("out.h5"))) + " " + args, dir);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  for (const std::string& f : b.fragments) {
    const std::string text = with_file(f, study);
    EXPECT_NE(r.err.find(text), std::string::npos) << "missing '" << text << "' in: " << r.err;
  }
  if (b.cli_parse_error) {
    EXPECT_NE(r.err.find("Run with --help for more information."), std::string::npos) << r.err;
  } else {
    EXPECT_EQ(r.err.rfind("buckle: error: ", 0), 0u) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "one line: " << r.err;
  }
  EXPECT_EQ(r.out, "");
  EXPECT_EQ(dir.entries(), std::set<std::string>{"t.toml"});
}

INSTANTIATE_TEST_SUITE_P(
    Cases, BadRunInput,
    ::testing::Values(
        BadRun{"unknown_path", kMc + "path = \"model.support_A.k_r_yy\"\ntolerance = \"± 5 %\"\n", "",
               {"{FILE}:5:8: ", "sweep.parameter[0].path = \"model.support_A.k_r_yy\"",
                "did you mean 'model.support_A.k_r_y'"}},
        BadRun{"not_numeric", kMc + "path = \"controller.kind\"\ntolerance = \"± 5 %\"\n", "",
               {"{FILE}:5:8: ", "sweep.parameter[0].path = \"controller.kind\"", "not a numeric key"}},
        BadRun{"low_above_high", kMc + "path = \"imperfection.force_N\"\nlow = 3.0\nhigh = 1.0\n", "",
               {"{FILE}:4:1: ", "sweep.parameter[0]", "low = 3 > high = 1"}},
        BadRun{"negative_std", kMc + "path = \"imperfection.force_N\"\ndistribution = \"normal\"\nstd = -0.5\n", "",
               {"{FILE}:7:7: ", "sweep.parameter[0].std = -0.5", "must be >= 0"}},
        BadRun{"truncation_without_mass",
               kMc + "path = \"imperfection.force_N\"\ndistribution = \"truncated_normal\"\nstd = 0.1\nlow = 4.0\n"
                     "high = 5.0\n",
               "", {"{FILE}:4:1: ", "sweep.parameter[0]", "no probability mass"}},
        BadRun{"lognormal_nonpositive_nominal",
               kMc + "path = \"imperfection.force_N\"\ndistribution = \"lognormal\"\nstd = 0.5\nnominal = -1.0\n", "",
               {"{FILE}:4:1: ", "sweep.parameter[0]", "positive nominal", "-1"}},
        BadRun{"zero_samples", "[sweep]\nmethod = \"latin_hypercube\"\nsamples = 0\n", "",
               {"{FILE}:3:11: ", "sweep.samples = 0", "must be >= 1"}},
        BadRun{"samples_above_limit", "[sweep]\nmethod = \"monte_carlo\"\nsamples = 20000000\n", "",
               {"{FILE}:3:11: ", "sweep.samples = 20000000", "above the limit of 10000000"}},
        BadRun{"sobol_samples_above_limit", "[sweep]\nmethod = \"sobol_sequence\"\nsamples = 20000000\n", "",
               {"{FILE}:3:11: ", "sweep.samples = 20000000", "above the limit of 10000000"}},
        BadRun{"sobol_too_many_dimensions",
               [] {
                 std::string t = "[sweep]\nmethod = \"sobol_sequence\"\nsamples = 4\n";
                 for (int j = 0; j < 3668; ++j) t += "[[sweep.parameter]]\npath = \"imperfection.force_N\"\n";
                 return t;
               }(),
               "",
               {"{FILE}:4:1: ", "sweep.parameter", "has 3668 entries; a sobol_sequence sweep takes at most 3667"}},
        BadRun{"copula_not_symmetric", copula_sweep("monte_carlo", "rank_correlation = [[1.0, 0.5], [0.4, 1.0]]\n"), "",
               {"{FILE}:12:34: ", "sweep.copula.rank_correlation = 0.4",
                "is not symmetric: entry [1][0] = 0.4, entry [0][1] = 0.5"}},
        BadRun{"copula_wrong_size", copula_sweep("monte_carlo", "rank_correlation = [[1.0]]\n"), "",
               {"{FILE}:12:20: ", "sweep.copula.rank_correlation = [[1]]", "must be a 2 x 2 matrix"}},
        BadRun{"copula_not_positive_definite",
               [] {
                 std::string t = copula_sweep("monte_carlo", "");
                 t.replace(t.find("parameters = ["), 14, "parameters = [\"imperfection.force_N\", ");
                 t.insert(t.find("[sweep.copula]"), "[[sweep.parameter]]\npath = \"imperfection.force_N\"\n"
                                                    "tolerance = \"± 5 %\"\n");
                 return t + "rank_correlation = [[1, 0.9, 0.9], [0.9, 1, -0.9], [0.9, -0.9, 1]]\n";
               }(),
               "",
               {"{FILE}:15:20: ", "sweep.copula.rank_correlation = [[1, 0.9, 0.9], [0.9, 1, -0.9], [0.9, -0.9, 1]]",
                "not positive definite", "smallest eigenvalue -0.815962"}},
        BadRun{"copula_unknown_parameter",
               [] {
                 std::string t = copula_sweep("monte_carlo", "rank_correlation = [[1.0, 0.5], [0.5, 1.0]]\n");
                 t.replace(t.find("\"model.support_B.k_r_y\"]"), 23, "\"model.support_B.k_r_z\"");
                 return t;
               }(),
               "",
               {"{FILE}:11:40: ", "sweep.copula.parameters = \"model.support_B.k_r_z\"",
                "is not a distribution parameter of this sweep"}},
        BadRun{"copula_on_a_grid", copula_sweep("grid", "rank_correlation = [[1.0, 0.5], [0.5, 1.0]]\n"), "",
               {"{FILE}:9:1: ", "sweep.copula: a Gaussian copula makes inputs dependent, but method = \"grid\""}},
        BadRun{"sobol_samples_not_a_power_of_two", "[sweep]\nmethod = \"sobol\"\nsamples = 12\n", "",
               {"{FILE}:3:11: ", "sweep.samples = 12", "must be a power of two >= 2", "form a net"}},
        BadRun{"sobol_samples_one", "[sweep]\nmethod = \"sobol\"\nsamples = 1\n", "",
               {"{FILE}:3:11: ", "sweep.samples = 1", "must be a power of two >= 2"}},
        BadRun{"sobol_bootstrap_negative", "[sweep]\nmethod = \"sobol\"\nsamples = 4\nbootstrap = -1\n", "",
               {"{FILE}:4:13: ", "sweep.bootstrap = -1", "must be 0 (no intervals) .. 100000"}},
        BadRun{"sobol_bootstrap_above_limit", "[sweep]\nmethod = \"sobol\"\nsamples = 4\nbootstrap = 100001\n", "",
               {"{FILE}:4:13: ", "sweep.bootstrap = 100001", "must be 0 (no intervals) .. 100000"}},
        BadRun{"sobol_bootstrap_not_integer", "[sweep]\nmethod = \"sobol\"\nsamples = 4\nbootstrap = 2.5\n", "",
               {"{FILE}:4:13: ", "sweep.bootstrap = 2.5", "must be an integer"}},
        BadRun{"bootstrap_on_monte_carlo", "[sweep]\nmethod = \"monte_carlo\"\nsamples = 4\nbootstrap = 10\n", "",
               {"{FILE}:4:13: ", "sweep.bootstrap = 10", "applies to sobol and morris sweeps only"}},
        BadRun{"sobol_design_too_many_dimensions",
               [] {
                 std::string t = "[sweep]\nmethod = \"sobol\"\nsamples = 4\n";
                 for (int j = 0; j < 1834; ++j) t += "[[sweep.parameter]]\npath = \"imperfection.force_N\"\n";
                 return t;
               }(),
               "",
               {"{FILE}:4:1: ", "sweep.parameter", "has 1834 entries; a sobol sweep takes at most 1833"}},
        BadRun{"grid_without_values",
               "[sweep]\nmethod = \"grid\"\n[[sweep.parameter]]\npath = \"imperfection.force_N\"\n", "",
               {"{FILE}:3:1: ", "sweep.parameter[0]", "exactly one of values, linspace, logspace"}},
        // The output's directory is a regular file (root may write anywhere else).
        BadRun{"unwritable_output", "", "-o '{FILE}/x.h5'", {"cannot create results file '{FILE}/x.h5'"}},
        BadRun{"resume_without_file", "", "--resume", {"--resume needs an existing results file"}},
        BadRun{"samples_zero_option", "", "--samples 0", {"--samples: Value 0 not in range"}, true},
        BadRun{"threads_zero", "", "--threads 0", {"--threads: Value 0 not in range"}, true},
        BadRun{"shard_no_slash", "", "--shard 2", {"--shard", "'2'"}},
        BadRun{"shard_zero", "", "--shard 0/2", {"--shard", "'0/2'"}},
        BadRun{"shard_above", "", "--shard 3/2", {"--shard", "'3/2'"}},
        BadRun{"shard_letters", "", "--shard a/b", {"--shard", "'a/b'"}},
        BadRun{"shard_three_parts", "", "--shard 1/2/3", {"--shard", "'1/2/3'"}}),
    [](const auto& info) { return std::string(info.param.name); });

// Bad arguments against an existing results file: exit 2 and the file byte-identical.
TEST(RunCli, BadRunsAgainstAnExistingFileLeaveItUntouched) {
  const TempDir dir;
  const std::string study = dir.write("a.toml", small_study(4));
  const std::string other = dir.write("b.toml", small_study(4, 12));
  const std::string out = dir.file("a.h5");
  ASSERT_EQ(buckle_run(test::shell_quoted(study) + " -o " + test::shell_quoted(out) + " --quiet", dir).exit_code, 1);
  const std::string before = read_bytes(out);
  ASSERT_FALSE(before.empty());
  const struct {
    std::string args;
    const char* fragment;
  } cases[] = {
      {test::shell_quoted(study) + " -o " + test::shell_quoted(out), "already exists; use --force"},
      {test::shell_quoted(other) + " -o " + test::shell_quoted(out) + " --resume", "was written by a different study"},
      {test::shell_quoted(study) + " -o " + test::shell_quoted(out) + " --resume --samples 3", "holds a plan of 4 samples, this run asks for 3"},
      {test::shell_quoted(study) + " -o " + test::shell_quoted(out) + " --resume --shard 1/2", "is shard 1/1"},
      {test::shell_quoted(study) + " -o " + test::shell_quoted(out) + " --resume --set model.nodes=9",
       "the same study text with other --set overrides: the file has 0, this run 1"},
      {test::shell_quoted(study) + " -o " + test::shell_quoted(out) + " --force --shard 1/x", "--shard"},
  };
  for (const auto& c : cases) {
    const RunResult r = buckle_run(c.args + " --quiet", dir);
    EXPECT_EQ(r.exit_code, 2) << c.args << ": " << r.err;
    EXPECT_NE(r.err.find(c.fragment), std::string::npos) << r.err;
    EXPECT_EQ(read_bytes(out), before) << c.args;
  }
  EXPECT_EQ(dir.entries(), (std::set<std::string>{"a.toml", "b.toml", "a.h5"}));
  // --force replaces it (the file changes: a different study; 0 or 1 failed samples).
  EXPECT_LE(buckle_run(test::shell_quoted(other) + " -o " + test::shell_quoted(out) + " --force --quiet", dir).exit_code, 1);
  EXPECT_NE(read_bytes(out), before);
}

// Clears /samples/completed of rows [first, end): those rows count as not yet computed.
void uncommit_rows(const std::string& path, long long first) {
  H5::H5File h(path, H5F_ACC_RDWR);
  H5::DataSet d = h.openDataSet("/samples/completed");
  hsize_t n = 0;
  d.getSpace().getSimpleExtentDims(&n);
  std::vector<uint8_t> flags(n, 1);
  for (hsize_t k = static_cast<hsize_t>(first); k < n; ++k) flags[k] = 0;
  d.write(flags.data(), H5::PredType::NATIVE_UINT8);
}

// --resume continues the file's own plan: a run of --samples 12 out of 40 resumes without
// repeating --samples (the file stores the plan size), to the bytes of the uninterrupted run.
TEST(RunCli, ResumeTakesThePlanSizeFromTheFile) {
  const TempDir dir;
  const std::string study = dir.write("plan.toml", small_study(40));
  const std::string reference = dir.file("reference.h5"), cut = dir.file("cut.h5");
  ASSERT_LE(buckle_run(test::shell_quoted(study) + " -o " + test::shell_quoted(reference) + " --samples 12 --quiet", dir).exit_code, 1);
  fs::copy_file(reference, cut);
  uncommit_rows(cut, 5);
  ASSERT_EQ(committed_rows(cut), 5);
  const RunResult resumed = buckle_run(test::shell_quoted(study) + " -o " + test::shell_quoted(cut) + " --resume --json", dir);
  ASSERT_LE(resumed.exit_code, 1) << resumed.err;
  const nlohmann::json j = nlohmann::json::parse(resumed.out);
  EXPECT_EQ(j.at("rows"), 12);
  EXPECT_EQ(j.at("computed"), 7);
  EXPECT_EQ(j.at("from_file"), 5);
  EXPECT_EQ(committed_rows(cut), 12);
  EXPECT_EQ(test::differences_text(reference, cut), "");
  // An explicit --samples that differs names both counts.
  const RunResult other = buckle_run(test::shell_quoted(study) + " -o " + test::shell_quoted(cut) + " --resume --samples 13 --quiet", dir);
  EXPECT_EQ(other.exit_code, 2);
  EXPECT_NE(other.err.find("holds a plan of 12 samples, this run asks for 13"), std::string::npos) << other.err;
  // A --samples above a grid's size is capped at it, on resume as in the run.
  const std::string grid = test::source_dir() + "/tests/data/results_v1/grid.toml", grid_out = dir.file("grid.h5");
  ASSERT_EQ(buckle_run(test::shell_quoted(grid) + " -o " + test::shell_quoted(grid_out) + " --samples 100 --quiet", dir).exit_code, 0);
  const RunResult capped =
      buckle_run(test::shell_quoted(grid) + " -o " + test::shell_quoted(grid_out) + " --resume --samples 100", dir);
  EXPECT_EQ(capped.exit_code, 0) << capped.err;
  EXPECT_NE(capped.err.find("complete: nothing left to compute"), std::string::npos) << capped.err;
}

// --set overrides are validated like the file, change the computation, are stored next to
// the study text (the study hash covers them) and must be repeated to resume.
TEST(RunCli, OverridesAreStoredAndResumeNeedsThem) {
  const TempDir dir;
  const std::string study = dir.write("set.toml", small_study(6));
  const std::string plain = dir.file("plain.h5"), set = dir.file("set.h5"), edited_out = dir.file("edited.h5");
  const std::string override_arg = "model.nodes=9";
  ASSERT_LE(buckle_run(test::shell_quoted(study) + " -o " + test::shell_quoted(plain) + " --quiet", dir).exit_code, 1);
  ASSERT_LE(buckle_run(test::shell_quoted(study) + " -o " + test::shell_quoted(set) + " --set " + override_arg + " --quiet", dir)
                .exit_code,
            1);
  EXPECT_EQ(check_results(set), 0);
  // The same as editing the file: every row but the wall time equal.
  std::string text = small_study(6);
  text.replace(text.find("nodes = 7"), 9, "nodes = 9");
  const std::string edited = dir.write("edited.toml", text);
  ASSERT_LE(buckle_run(test::shell_quoted(edited) + " -o " + test::shell_quoted(edited_out) + " --quiet", dir).exit_code, 1);
  {
    const io::ResultsFile a = io::ResultsFile::open_existing(set, false),
                          b = io::ResultsFile::open_existing(edited_out, false),
                          p = io::ResultsFile::open_existing(plain, false);
    EXPECT_EQ(a.root().study_overrides, std::vector<std::string>{override_arg});
    EXPECT_TRUE(b.root().study_overrides.empty());
    EXPECT_EQ(a.root().study_text, small_study(6));
    EXPECT_NE(a.root().study_hash, p.root().study_hash);
    int ok_rows = 0;
    for (int64_t k = 0; k < 6; ++k) {
      const io::SampleRow ra = a.read_row(k), rb = b.read_row(k), rp = p.read_row(k);
      EXPECT_EQ(ra.status, rb.status) << k;
      EXPECT_EQ(ra.message, rb.message) << k;
      if (ra.status != "ok") continue;
      ++ok_rows;
      EXPECT_EQ(ra.F_max_N, rb.F_max_N) << k;
      EXPECT_EQ(ra.F_max_eigen_N, rb.F_max_eigen_N) << k;
      EXPECT_NE(ra.F_max_eigen_N, rp.F_max_eigen_N) << k;  // a finer mesh: another F_cr, another boundary
    }
    EXPECT_GE(ok_rows, 3);
  }
  // Resume: with the same override it continues, without it the file is refused.
  uncommit_rows(set, 3);
  const RunResult without = buckle_run(test::shell_quoted(study) + " -o " + test::shell_quoted(set) + " --resume --quiet", dir);
  EXPECT_EQ(without.exit_code, 2);
  EXPECT_NE(without.err.find("other --set overrides: the file has 1, this run 0"), std::string::npos) << without.err;
  const RunResult with =
      buckle_run(test::shell_quoted(study) + " -o " + test::shell_quoted(set) + " --resume --set " + override_arg + " --quiet", dir);
  EXPECT_LE(with.exit_code, 1) << with.err;
  EXPECT_EQ(committed_rows(set), 6);
}

// Each column says which model its parameter changes (/samples/parameter_applies_to).
TEST(RunCli, TheFileSaysWhatEachParameterAppliesTo) {
  const TempDir dir;
  std::string text = small_study(2);
  text.replace(text.find("relative_std = 0.8\n"), 19, "relative_std = 0.8\napplies_to = \"both\"\n");
  const std::string study = dir.write("applies.toml", text);
  const std::string out = dir.file("applies.h5");
  ASSERT_LE(buckle_run(test::shell_quoted(study) + " -o " + test::shell_quoted(out) + " --quiet", dir).exit_code, 1);
  const io::ResultsFile f = io::ResultsFile::open_existing(out, false);
  EXPECT_EQ(f.layout().parameter_names, (std::vector<std::string>{"model.support_A.k_r_y", "imperfection.force_N"}));
  EXPECT_EQ(f.layout().parameter_applies_to, (std::vector<std::string>{"both", ""}));
}

// A study from standard input ("-") is the same study as the file.
TEST(RunCli, StudyFromStandardInput) {
  const TempDir dir;
  const std::string study = dir.write("stdin.toml", small_study(3));
  const std::string from_file = dir.file("file.h5"), from_stdin = dir.file("stdin.h5");
  ASSERT_LE(buckle_run(test::shell_quoted(study) + " -o " + test::shell_quoted(from_file) + " --quiet", dir).exit_code, 1);
  ASSERT_LE(buckle_run("- -o " + test::shell_quoted(from_stdin) + " --quiet < " + test::shell_quoted(study), dir).exit_code, 1);
  const io::ResultsFile a = io::ResultsFile::open_existing(from_file, false), b = io::ResultsFile::open_existing(from_stdin, false);
  EXPECT_EQ(b.root().study_file, "<stdin>");
  EXPECT_EQ(a.root().study_hash, b.root().study_hash);
  for (int64_t k = 0; k < 3; ++k) EXPECT_EQ(a.read_row(k).F_max_N, b.read_row(k).F_max_N) << k;
}

// ---- files of layout version 1 ----------------------------------------------------------------
//
// tests/data/results_v1/: a 4-point k_r grid (grid.toml) written by buckle 7749719, layout
// version 1, whole and as two shards.

std::string v1_data(const std::string& name) { return test::source_dir() + "/tests/data/results_v1/" + name; }

std::vector<std::string> stored_ramp_outcomes(const std::string& path) {
  H5::H5File h(path, H5F_ACC_RDONLY);
  H5::DataSet d = h.openDataSet("/samples/ramp_outcome");
  const H5::StrType type = d.getStrType();
  hsize_t n = 0;
  d.getSpace().getSimpleExtentDims(&n);
  std::vector<char> buffer(n * type.getSize());
  d.read(buffer.data(), type);
  std::vector<std::string> out;
  for (hsize_t k = 0; k < n; ++k) out.emplace_back(buffer.data() + k * type.getSize(), strnlen(buffer.data() + k * type.getSize(), type.getSize()));
  return out;
}

// A version 1 file is valid, reads in the current names, and resumes in its own version.
TEST(RunCli, AVersion1FileResumesInVersion1) {
  const TempDir dir;
  const std::string original = v1_data("grid.h5");
  ASSERT_EQ(check_results(original), 0);
  const std::vector<std::string> v1_names(4, "failed_deflection");
  ASSERT_EQ(stored_ramp_outcomes(original), v1_names);
  {
    const io::ResultsFile f = io::ResultsFile::open_existing(original, false);
    EXPECT_EQ(f.root().schema_version, 1);
    EXPECT_EQ(f.read_row(0).ramp_outcome, "deflection_limit_reached");
    EXPECT_EQ(f.layout().parameter_applies_to, std::vector<std::string>{""});
  }
  const std::string copy = dir.file("v1.h5");
  fs::copy_file(original, copy);
  uncommit_rows(copy, 2);
  const RunResult resumed =
      buckle_run(test::shell_quoted(v1_data("grid.toml")) + " -o " + test::shell_quoted(copy) + " --resume --quiet", dir);
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_EQ(check_results(copy), 0);
  EXPECT_EQ(stored_ramp_outcomes(copy), v1_names);
  // The same numbers as buckle 7749719 computed; the frozen-load boundary search rounds
  // differently since (a few 1e-13 relative), so its outputs are compared to 1e-11 relative.
  const io::ResultsFile a = io::ResultsFile::open_existing(original, false), b = io::ResultsFile::open_existing(copy, false);
  for (int64_t k = 0; k < 4; ++k) {
    const io::SampleRow ra = a.read_row(k), rb = b.read_row(k);
    EXPECT_EQ(ra.status, "ok");
    EXPECT_EQ(rb.status, "ok");
    EXPECT_EQ(ra.F_max_N, rb.F_max_N) << k;
    EXPECT_EQ(ra.ramp_outcome, rb.ramp_outcome) << k;
    EXPECT_EQ(ra.eigen_outcome, rb.eigen_outcome) << k;
    EXPECT_NEAR(ra.F_max_eigen_N, rb.F_max_eigen_N, 1e-11 * ra.F_max_eigen_N) << k;
    EXPECT_EQ(ra.unstable_mode, rb.unstable_mode) << k;
  }
}

// Merging version 1 shards gives a current file: the current names and the applies_to column
// from the study the shards hold.
TEST(RunCli, MergingVersion1ShardsGivesACurrentFile) {
  const TempDir dir;
  const std::string out = dir.file("merged.h5");
  const test::CommandResult r = test::run_command(
      test::shell_quoted(test::buckle_binary()) + " merge " + test::shell_quoted(out) + " " +
      test::shell_quoted(v1_data("grid_shard_1_of_2.h5")) + " " + test::shell_quoted(v1_data("grid_shard_2_of_2.h5")));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(check_results(out), 0);
  EXPECT_EQ(stored_ramp_outcomes(out), std::vector<std::string>(4, "deflection_limit_reached"));
  const io::ResultsFile merged = io::ResultsFile::open_existing(out, false), whole = io::ResultsFile::open_existing(v1_data("grid.h5"), false);
  EXPECT_EQ(merged.root().schema_version, io::kCurrentResultsVersion);
  EXPECT_EQ(merged.layout().parameter_applies_to, std::vector<std::string>{"both"});
  for (int64_t k = 0; k < 4; ++k) {
    EXPECT_EQ(merged.read_row(k).F_max_N, whole.read_row(k).F_max_N) << k;
    EXPECT_EQ(merged.read_row(k).F_max_eigen_N, whole.read_row(k).F_max_eigen_N) << k;
  }
}

// ---- the example studies ----------------------------------------------------------------------

const char* const kExampleStudies[] = {"beyond_paper", "correlated_supports_mc", "imperfection_grid", "imperfection_mc",
                                       "lqg_delay",              "morris_screening",       "optimize_q",        "optimize_q_robust",
                                       "paper_baseline",         "qr_weights_grid",   "robust_vs_fc",
                                       "sobol_tolerances",       "stiffness_tolerance_mc"};

TEST(ExampleStudies, ListCoversEveryStudyFile) {
  std::set<std::string> files, listed(std::begin(kExampleStudies), std::end(kExampleStudies));
  for (const auto& e : fs::directory_iterator(fs::path(test::source_dir()) / "studies"))
    if (e.path().extension() == ".toml") files.insert(e.path().stem().string());
  EXPECT_EQ(files, listed) << "update kExampleStudies";
}

// A sobol_sequence study runs like a Monte Carlo one: the file passes check-results, records
// study_kind sobol_sequence and the plan's values (sample i: Sobol point i + 1), and is the same
// on one and on two threads.
TEST(RunCli, SobolSequenceStudyIsTheSameOnOneAndTwoThreads) {
  const TempDir dir;
  std::string text = small_study(12);
  text.replace(text.find("\"monte_carlo\""), 13, "\"sobol_sequence\"");
  const std::string study = dir.write("sobol.toml", text);
  const std::string one = dir.file("one.h5"), two = dir.file("two.h5");
  const RunResult a = buckle_run(test::shell_quoted(study) + " -o " + test::shell_quoted(one) + " --threads 1 --quiet", dir);
  const RunResult b = buckle_run(test::shell_quoted(study) + " -o " + test::shell_quoted(two) + " --threads 2 --quiet", dir);
  ASSERT_LE(a.exit_code, 1) << a.err;  // relative_std = 0.8 may give error rows (exit 1)
  EXPECT_EQ(b.exit_code, a.exit_code) << b.err;
  EXPECT_EQ(check_results(one), 0);
  EXPECT_EQ(check_results(two), 0);
  EXPECT_EQ(test::differences_text(one, two), "");
  const io::ResultsFile f = io::ResultsFile::open_existing(one, false);
  EXPECT_EQ(f.root().study_kind, "sobol_sequence");
  const study::StudyDefinition s = study::parse_study_text(text, "sobol.toml");
  const study::SamplePlan plan = study::build_plan(s.sweep, static_cast<uint64_t>(s.study.seed));
  ASSERT_EQ(f.layout().n_samples_in_file, 12);
  for (long long i = 0; i < 12; ++i) EXPECT_EQ(f.read_row(i).parameters, plan.row(i)) << i;
}

// A sobol study (a Saltelli design): the file passes check-results, records study_kind sobol
// and the plan's rows, holds /summary/sobol for the evaluated outputs, and is the same on one
// and two threads and after a resume; `--json` carries the indices; --dry-run explains the plan.
TEST(RunCli, SobolStudyIsTheSameOnOneAndTwoThreadsAndResumed) {
  const TempDir dir;
  std::string text = small_study(4);
  text.replace(text.find("\"monte_carlo\""), 13, "\"sobol\"");
  text.replace(text.find("samples = 4\n"), 12, "samples = 4\nbootstrap = 50\n");
  const std::string study = dir.write("sobol.toml", text);
  const std::string one = dir.file("one.h5"), two = dir.file("two.h5");
  const RunResult a = buckle_run(test::shell_quoted(study) + " -o " + test::shell_quoted(one) + " --threads 1 --quiet --json --no-timing", dir);
  const RunResult b = buckle_run(test::shell_quoted(study) + " -o " + test::shell_quoted(two) + " --threads 2 --quiet", dir);
  ASSERT_LE(a.exit_code, 1) << a.err;
  EXPECT_EQ(b.exit_code, a.exit_code) << b.err;
  EXPECT_EQ(check_results(one), 0);
  EXPECT_EQ(test::differences_text(one, two), "");
  const io::ResultsFile f = io::ResultsFile::open_existing(one, false);
  EXPECT_EQ(f.root().study_kind, "sobol");
  const study::StudyDefinition s = study::parse_study_text(text, "sobol.toml");
  const study::SamplePlan plan = study::build_plan(s.sweep, static_cast<uint64_t>(s.study.seed));
  ASSERT_EQ(f.layout().n_samples_in_file, 16);  // N (P + 2) = 4 x 4
  for (long long i = 0; i < 16; ++i) EXPECT_EQ(f.read_row(i).parameters, plan.row(i)) << i;
  EXPECT_EQ(f.layout().sobol_quantities, (std::vector<std::string>{"F_max_N", "F_max_eigen_N", "F_adm_passive_N"}));
  const io::SummaryData summary = f.read_summary();
  ASSERT_TRUE(summary.sobol.has_value());
  EXPECT_EQ(summary.sobol->base_size, 4);
  EXPECT_EQ(summary.sobol->bootstrap, 50);
  const io::SobolQuantity& q = summary.sobol->quantities.at(1);
  EXPECT_EQ(q.name, "F_max_eigen_N");
  EXPECT_EQ(q.groups_used + q.groups_dropped, 4);
  const nlohmann::json j = nlohmann::json::parse(a.out);
  const nlohmann::json& js = j.at("statistics").at("sobol");
  EXPECT_EQ(js.at("base_size"), 4);
  EXPECT_EQ(js.at("F_max_eigen_N").at("groups_used"), q.groups_used);
  EXPECT_EQ(js.at("F_max_eigen_N").at("first_order").size(), 2u);
  if (q.groups_used >= 2 && std::isfinite(q.total[0])) {
    EXPECT_EQ(js.at("F_max_eigen_N").at("total")[0].get<double>(), q.total[0]);
  }
  {  // rows 5.. count as not computed: resume gives the same file
    H5::H5File h(two, H5F_ACC_RDWR);
    H5::DataSet d = h.openDataSet("/samples/completed");
    std::vector<uint8_t> flags(16, 0);
    for (int k = 0; k < 5; ++k) flags[k] = 1;
    d.write(flags.data(), H5::PredType::NATIVE_UINT8);
  }
  const RunResult r = buckle_run(test::shell_quoted(study) + " -o " + test::shell_quoted(two) + " --resume --threads 2 --quiet", dir);
  EXPECT_EQ(r.exit_code, a.exit_code) << r.err;
  EXPECT_EQ(test::differences_text(one, two), "");
  {  // check-results reads /summary/sobol: more groups than N is refused
    const std::string bad = dir.file("bad.h5");
    fs::copy_file(one, bad);
    H5::H5File h(bad, H5F_ACC_RDWR);
    const int64_t too_many = 5;
    h.openDataSet("/summary/sobol/F_max_N/groups_used").write(&too_many, H5::PredType::NATIVE_INT64);
    h.close();
    EXPECT_EQ(check_results(bad), 2);
  }
  const test::CommandResult show =
      test::run_command(test::shell_quoted(test::buckle_binary()) + " show " + test::shell_quoted(study));
  EXPECT_EQ(show.exit_code, 0) << show.output;
  EXPECT_NE(show.output.find("bootstrap = 50"), std::string::npos) << show.output;
  EXPECT_NE(show.output.find("# Saltelli design: N (P + 2) = 4 x 4 evaluations"), std::string::npos) << show.output;
  const RunResult dry = buckle_run(test::shell_quoted(study) + " --dry-run", dir);
  EXPECT_EQ(dry.exit_code, 0) << dry.err;
  EXPECT_NE(dry.out.find("Saltelli: N = 4 base samples, P = 2 parameters, N (P + 2) = 16 evaluations"), std::string::npos)
      << dry.out;
}

// A nested study (3 outer f_c x 4 inner samples): its plan's values in the file, study_kind
// nested, /summary/nested per outer point; the same file on one and two threads, as two shards
// merged, and resumed after rows were lost; --json carries statistics.nested.
TEST(RunCli, NestedStudyIsTheSameOverThreadsShardsMergeAndResume) {
  const TempDir dir;
  std::string text = small_study(4);
  text.replace(text.find("\"monte_carlo\""), 13, "\"nested\"");
  text.replace(text.find("[[sweep.parameter]]"), 0,
               "[[sweep.outer]]\npath = \"controller.highpass_cutoff_Hz\"\nvalues = [100.0, 200.0, 500.0]\n");
  const std::string study = dir.write("nested.toml", text);
  auto q = [](const std::string& p) { return test::shell_quoted(p); };
  const std::string one = dir.file("one.h5"), two = dir.file("two.h5"), merged = dir.file("merged.h5");
  const RunResult a = buckle_run(q(study) + " -o " + q(one) + " --threads 1 --quiet --json --no-timing", dir);
  ASSERT_LE(a.exit_code, 1) << a.err;  // relative_std = 0.8 may give error rows (exit 1)
  const RunResult b = buckle_run(q(study) + " -o " + q(two) + " --threads 2 --quiet", dir);
  EXPECT_EQ(b.exit_code, a.exit_code) << b.err;
  EXPECT_EQ(check_results(one), 0);
  EXPECT_EQ(test::differences_text(one, two), "");
  for (const char* k : {"1/2", "2/2"}) {
    const RunResult r = buckle_run(q(study) + " -o " + q(dir.file(std::string("part") + k[0] + ".h5")) +
                                       " --shard " + k + " --threads 2 --quiet", dir);
    ASSERT_LE(r.exit_code, 1) << r.err;
  }
  const test::CommandResult m = test::run_command(q(test::buckle_binary()) + " merge " + q(merged) + " " +
                                                  q(dir.file("part1.h5")) + " " + q(dir.file("part2.h5")));
  EXPECT_EQ(m.exit_code, a.exit_code) << m.output;  // 1 where the study has error rows
  EXPECT_EQ(test::differences_text(one, merged), "");
  {  // rows 5.. count as not computed; --resume computes them again
    H5::H5File h(two, H5F_ACC_RDWR);
    H5::DataSet d = h.openDataSet("/samples/completed");
    std::vector<uint8_t> flags(12, 0);
    std::fill(flags.begin(), flags.begin() + 5, 1);
    d.write(flags.data(), H5::PredType::NATIVE_UINT8);
  }
  const RunResult r = buckle_run(q(study) + " -o " + q(two) + " --resume --threads 2 --quiet", dir);
  EXPECT_EQ(r.exit_code, a.exit_code) << r.err;
  EXPECT_EQ(test::differences_text(one, two), "");

  const io::ResultsFile f = io::ResultsFile::open_existing(one, false);
  EXPECT_EQ(f.root().study_kind, "nested");
  EXPECT_EQ(f.layout().parameter_names.front(), "controller.highpass_cutoff_Hz");
  EXPECT_EQ(f.layout().parameter_applies_to, (std::vector<std::string>{"", "truth", ""}));
  const study::StudyDefinition s = study::parse_study_text(text, "nested.toml");
  const study::SamplePlan plan = study::build_plan(s.sweep, static_cast<uint64_t>(s.study.seed));
  ASSERT_EQ(f.layout().n_samples_in_file, 12);
  for (long long i = 0; i < 12; ++i) EXPECT_EQ(f.read_row(i).parameters, plan.row(i)) << i;
  const io::SummaryData summary = f.read_summary();
  ASSERT_TRUE(summary.nested.has_value());
  EXPECT_EQ(summary.nested->outer_values, (std::vector<double>{100, 200, 500}));
  const nlohmann::json j = nlohmann::json::parse(a.out);
  const nlohmann::json& n = j.at("statistics").at("nested");
  EXPECT_EQ(n.at("outer_parameters"), nlohmann::json::array({"controller.highpass_cutoff_Hz"}));
  EXPECT_EQ(n.at("outer_values"), nlohmann::json::parse("[[100.0], [200.0], [500.0]]"));
  for (std::size_t o = 0; o < 3; ++o) {
    int64_t count = 0;  // ok rows of outer point o (plan index % 3) with a finite F_max
    for (long long i = static_cast<long long>(o); i < 12; i += 3) {
      const io::SampleRow row = f.read_row(i);
      count += row.status == "ok" && std::isfinite(row.F_max_N);
    }
    EXPECT_EQ(n.at("F_max_N").at(o).at("count"), count) << o;
    EXPECT_EQ(summary.nested->quantities.front().points.at(o).count, count) << o;
  }
}

// A morris study (samples = r trajectories of P + 1 = 3 rows): the file passes check-results,
// records study_kind morris, the plan's values and /summary/morris; it is the same on one and
// two threads and after a resume; --json carries the measures; --samples keeps the first rows.
TEST(RunCli, MorrisStudyIsTheSameOnThreadsAndResume) {
  const TempDir dir;
  std::string text = small_study(5);
  text.replace(text.find("\"monte_carlo\""), 13, "\"morris\"");
  text.replace(text.find("samples = 5"), 11, "samples = 5\nbootstrap = 100");
  const std::string study = dir.write("morris.toml", text);
  const std::string one = dir.file("one.h5"), two = dir.file("two.h5"), cut = dir.file("cut.h5");
  const RunResult a = buckle_run(test::shell_quoted(study) + " -o " + test::shell_quoted(one) + " --threads 1 --quiet --json", dir);
  const RunResult b = buckle_run(test::shell_quoted(study) + " -o " + test::shell_quoted(two) + " --threads 2 --quiet", dir);
  ASSERT_LE(a.exit_code, 1) << a.err;  // relative_std = 0.8: the lowest level is a negative stiffness
  EXPECT_EQ(b.exit_code, a.exit_code) << b.err;
  EXPECT_EQ(check_results(one), 0);
  EXPECT_EQ(test::differences_text(one, two), "");
  const io::ResultsFile f = io::ResultsFile::open_existing(one, false);
  EXPECT_EQ(f.root().study_kind, "morris");
  const study::StudyDefinition s = study::parse_study_text(text, "morris.toml");
  const study::SamplePlan plan = study::build_plan(s.sweep, static_cast<uint64_t>(s.study.seed));
  ASSERT_EQ(f.layout().n_samples_in_file, 15);
  for (long long i = 0; i < 15; ++i) EXPECT_EQ(f.read_row(i).parameters, plan.row(i)) << i;
  const io::SummaryData sum = f.read_summary();
  ASSERT_TRUE(sum.morris);
  EXPECT_EQ(sum.morris->trajectories, 5);
  EXPECT_EQ(sum.morris->levels, 4);
  EXPECT_EQ(sum.morris->bootstrap, 100);
  // The file's measures are those of its rows.
  std::vector<io::SampleRow> rows;
  for (long long i = 0; i < 15; ++i) rows.push_back(f.read_row(i));
  const io::SummaryData again = io::summarize(rows, 2, f.layout().quantile_levels, plan.design_layout());
  for (std::size_t q = 0; q < 3; ++q) {
    EXPECT_EQ(sum.morris->quantities[q].count, again.morris->quantities[q].count) << q;
    for (std::size_t j = 0; j < 2; ++j) {
      const double x = sum.morris->quantities[q].mu_star[j], y = again.morris->quantities[q].mu_star[j];
      EXPECT_TRUE(x == y || (std::isnan(x) && std::isnan(y))) << q << " " << j;
    }
    EXPECT_GT(sum.morris->quantities[q].count[1], 0) << q;  // mode both + passive: all three evaluated
  }
  const nlohmann::json j = nlohmann::json::parse(a.out);
  const nlohmann::json& m = j.at("statistics").at("morris");
  EXPECT_EQ(m.at("trajectories"), 5);
  ASSERT_EQ(m.at("F_max_eigen_N").size(), 2u);
  EXPECT_EQ(m.at("F_max_eigen_N")[1].at("parameter"), "imperfection.force_N");
  EXPECT_EQ(m.at("F_max_eigen_N")[1].at("count"), sum.morris->quantities[1].count[1]);
  EXPECT_EQ(m.at("F_max_eigen_N")[1].at("mu_star").get<double>(), sum.morris->quantities[1].mu_star[1]);
  EXPECT_EQ(m.at("F_adm_passive_N")[0].at("mu_star_ci").size(), 2u);
  // Resume from 4 committed rows gives the same bytes.
  fs::copy_file(one, cut);
  uncommit_rows(cut, 4);
  const RunResult r = buckle_run(test::shell_quoted(study) + " -o " + test::shell_quoted(cut) + " --resume --quiet", dir);
  EXPECT_EQ(r.exit_code, a.exit_code) << r.err;
  EXPECT_EQ(test::differences_text(one, cut), "");
  // --samples 7: the first 7 rows, 3 trajectories (the last one partial).
  const std::string part = dir.file("part.h5");
  ASSERT_LE(buckle_run(test::shell_quoted(study) + " -o " + test::shell_quoted(part) + " --samples 7 --quiet", dir).exit_code, 1);
  const io::ResultsFile pf = io::ResultsFile::open_existing(part, false);
  ASSERT_EQ(pf.layout().n_samples_in_file, 7);
  for (long long i = 0; i < 7; ++i) EXPECT_EQ(pf.read_row(i).parameters, plan.row(i)) << i;
  EXPECT_EQ(pf.read_summary().morris->trajectories, 3);
  EXPECT_EQ(check_results(part), 0);
  // --dry-run explains the plan.
  const RunResult dry = buckle_run(test::shell_quoted(study) + " --dry-run", dir);
  EXPECT_NE(dry.out.find("morris     5 trajectories r x (P + 1 = 3) = 15 evaluations, P = 2 parameters, 4 levels "
                         "(step Delta = 4/6), 100 bootstrap resamples"),
            std::string::npos)
      << dry.out;
}

// check-results refuses a morris file without /summary/morris and a /summary/morris with counts
// above the trajectories.
TEST(RunCli, CheckResultsValidatesTheMorrisGroup) {
  const TempDir dir;
  std::string text = small_study(2);
  text.replace(text.find("\"monte_carlo\""), 13, "\"morris\"");
  const std::string study = dir.write("morris.toml", text), out = dir.file("m.h5");
  ASSERT_LE(buckle_run(test::shell_quoted(study) + " -o " + test::shell_quoted(out) + " --quiet", dir).exit_code, 1);
  ASSERT_EQ(check_results(out), 0);
  // `buckle simulate -o` of the study writes its one nominal sample as a valid morris file.
  const std::string one = dir.file("one.h5");
  ASSERT_EQ(test::run_command(test::shell_quoted(test::buckle_binary()) + " simulate " + test::shell_quoted(study) +
                              " -o " + test::shell_quoted(one))
                .exit_code,
            0);
  EXPECT_EQ(check_results(one), 0);
  {
    H5::H5File h(out, H5F_ACC_RDWR);
    const std::vector<int64_t> count = {3, 0};
    h.openDataSet("/summary/morris/F_max_N/count").write(count.data(), H5::PredType::NATIVE_INT64);
  }
  const io::CheckReport bad = io::check_results_file(out);
  EXPECT_FALSE(bad.ok());
  EXPECT_NE(io::first_problem_line(bad).find("/summary/morris/F_max_N/count[0]: is 3, outside 0 .. 2 trajectories"),
            std::string::npos)
      << io::first_problem_line(bad);
  {
    H5::H5File h(out, H5F_ACC_RDWR);
    h.unlink("/summary/morris");
  }
  EXPECT_NE(io::first_problem_line(io::check_results_file(out)).find("/summary/morris: is missing in a morris study"),
            std::string::npos);
}

// A study with a Gaussian copula: the file passes check-results, holds the plan's values and
// /summary/copula (the requested and normal matrices, the realised one over the rows, which
// `buckle run --json` repeats), and is the same on one and two threads and after a resume.
std::string copula_study(int samples) {
  std::string text = small_study(samples);
  text.replace(text.find("[evaluate]"), std::string::npos,
               "[[sweep.parameter]]\npath = \"model.support_B.k_r_y\"\ndistribution = \"uniform\"\n"
               "tolerance = \"± 10 %\"\n"
               "[sweep.copula]\nparameters = [\"model.support_B.k_r_y\", \"model.support_A.k_r_y\"]\n"
               "rank_correlation = [[1.0, 0.8], [0.8, 1.0]]\n"
               "[evaluate]\nmode = \"eigen\"\npassive = false\ntraces = 0\n");
  return text;
}

TEST(RunCli, CopulaStudyIsTheSameOnOneAndTwoThreadsAndResumed) {
  const TempDir dir;
  const std::string text = copula_study(16);
  const std::string study = dir.write("copula.toml", text);
  const std::string one = dir.file("one.h5"), two = dir.file("two.h5");
  const RunResult a = buckle_run(test::shell_quoted(study) + " -o " + test::shell_quoted(one) + " --threads 1 --json --no-timing", dir);
  const RunResult b = buckle_run(test::shell_quoted(study) + " -o " + test::shell_quoted(two) + " --threads 2 --quiet", dir);
  ASSERT_LE(a.exit_code, 1) << a.err;  // relative_std = 0.8 may give error rows (exit 1)
  EXPECT_EQ(b.exit_code, a.exit_code) << b.err;
  EXPECT_EQ(check_results(one), 0);
  EXPECT_EQ(test::differences_text(one, two), "");
  const study::StudyDefinition s = study::parse_study_text(text, "copula.toml");
  const study::SamplePlan plan = study::build_plan(s.sweep, static_cast<uint64_t>(s.study.seed));
  const io::ResultsFile f = io::ResultsFile::open_existing(one, false);
  for (long long i = 0; i < 16; ++i) EXPECT_EQ(f.read_row(i).parameters, plan.row(i)) << i;
  const io::SummaryData summary = f.read_summary();
  ASSERT_TRUE(summary.copula.has_value());
  EXPECT_EQ(summary.copula->layout.columns, (std::vector<size_t>{2, 0}));
  EXPECT_EQ(summary.copula->layout, plan.design_layout().copula);
  EXPECT_EQ(summary.copula->n, 16);
  // --json: the file's /summary/copula, under statistics.copula.
  const nlohmann::json j = nlohmann::json::parse(a.out).at("statistics").at("copula");
  EXPECT_EQ(j.at("parameters"), (nlohmann::json{"model.support_B.k_r_y", "model.support_A.k_r_y"}));
  EXPECT_EQ(j.at("rank_correlation"), (nlohmann::json{{1.0, 0.8}, {0.8, 1.0}}));
  EXPECT_EQ(j.at("normal_correlation")[0][1].get<double>(), summary.copula->layout.normal_correlation[1]);
  EXPECT_EQ(j.at("realised_rank_correlation")[1][0].get<double>(), summary.copula->realised_rank_correlation[2]);
  EXPECT_EQ(j.at("realised_n"), 16);
  // --dry-run names the coupled pair.
  const RunResult dry = buckle_run(test::shell_quoted(study) + " --dry-run", dir);
  EXPECT_NE(dry.out.find("copula     model.support_B.k_r_y with model.support_A.k_r_y: rank correlation 0.8 (normal "
                         "0.813473)\n"),
            std::string::npos)
      << dry.out;
  // Resume: rows 5.. count as not computed; the resumed file is the uninterrupted one.
  uncommit_rows(two, 5);
  const RunResult r = buckle_run(test::shell_quoted(study) + " -o " + test::shell_quoted(two) + " --resume --quiet", dir);
  EXPECT_EQ(r.exit_code, a.exit_code) << r.err;
  EXPECT_EQ(test::differences_text(one, two), "");
}

class ExampleStudy : public ::testing::TestWithParam<const char*> {};

// Scaled down with --samples 2 (grids: their first 2 points; a single study: its one sample):
// exit 0 (every sample ok) and a file that passes check-results.
TEST_P(ExampleStudy, RunsScaledDownAndPassesCheckResults) {
  const TempDir dir;
  const std::string study = (fs::path(test::source_dir()) / "studies" / (std::string(GetParam()) + ".toml")).string();
  const std::string out = dir.file("out.h5");
  const RunResult r = buckle_run(test::shell_quoted(study) + " -o " + test::shell_quoted(out) + " --samples 2 --threads 2 --quiet", dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  EXPECT_EQ(check_results(out), 0);
  const io::ResultsFile f = io::ResultsFile::open_existing(out, false);
  const long long rows = f.layout().n_samples_in_file;
  // Studies without a sweep (the paper's case; the nominal optimisation run as a study) have
  // one sample, whatever --samples says.
  const bool single = std::string(GetParam()) == "paper_baseline" || std::string(GetParam()) == "optimize_q" ||
                      std::string(GetParam()) == "lqg_delay" || std::string(GetParam()) == "beyond_paper";
  EXPECT_EQ(rows, single ? 1 : 2);
  for (long long p = 0; p < rows; ++p) EXPECT_EQ(f.read_row(p).status, "ok") << f.read_row(p).message;
  if (std::string(GetParam()) == "paper_baseline") {
    // traces = 1: the single sample keeps its passive and controlled load-deflection traces.
    int used = 0;
    for (int slot = 0; slot < f.layout().n_trace_slots; ++slot) {
      const io::TraceData t = f.read_trace(slot);
      if (t.sample_index != 0) continue;
      ++used;
      EXPECT_GT(t.t_s.size(), 0u) << t.kind;
      EXPECT_EQ(t.t_s.size(), t.v_c_m.size());
    }
    EXPECT_EQ(used, 2);
  }
}

INSTANTIATE_TEST_SUITE_P(Studies, ExampleStudy, ::testing::ValuesIn(kExampleStudies),
                         [](const auto& info) { return std::string(info.param); });

// ---- --dry-run and the progress line ---------------------------------------------------------

TEST(RunCli, DryRunPrintsThePlanAndCreatesNoFile) {
  const TempDir dir;
  const std::string study = dir.write("dry.toml", small_study(14));
  const std::string out = dir.file("never.h5");
  const RunResult r = buckle_run(test::shell_quoted(study) + " -o " + test::shell_quoted(out) + " --dry-run --threads 2", dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* f : {"study      run_cli (", "method     monte_carlo, 14 samples",
                        "evaluate   both + passive ramp, traces of 2 sample(s)",
                        "parameter  model.support_A.k_r_y [N m/rad]: normal mean 192.4, std 153.92 (truth model; "
                        "controller on nominal)",
                        "parameter  imperfection.force_N [N]: lognormal mean 2, std 1", "estimate   ", " on 2 thread(s)"})
    EXPECT_NE(r.out.find(f), std::string::npos) << "missing '" << f << "' in:\n" << r.out;
  EXPECT_NE(r.out.find("output     " + out), std::string::npos) << r.out;
  EXPECT_EQ(dir.entries(), std::set<std::string>{"dry.toml"});
  // The estimate computes one sample: the plan line and --help say so.
  EXPECT_NE(r.out.find("(sample 0 took "), std::string::npos) << r.out;
  const RunResult help = buckle_run("--help", dir);
  EXPECT_NE(help.out.find("timed on one sample, which is computed once"), std::string::npos) << help.out;
  // --samples and --shard change the plan it prints.
  const RunResult s = buckle_run(test::shell_quoted(study) + " -o " + test::shell_quoted(out) + " --dry-run --samples 5 --shard 2/3", dir);
  ASSERT_EQ(s.exit_code, 0) << s.err;
  EXPECT_NE(s.out.find("monte_carlo, 5 samples, shard 2/3: 2"), std::string::npos) << s.out;
  EXPECT_EQ(dir.entries(), std::set<std::string>{"dry.toml"});
}

TEST(RunCli, ProgressLineWithoutATerminalAndQuiet) {
  const TempDir dir;
  const std::string study = dir.write("p.toml", small_study(40));
  // stderr is a file: at most one line per 10 % (11 with the 0 % line) plus the final two.
  const RunResult r = buckle_run(test::shell_quoted(study) + " -o " + test::shell_quoted(dir.file("p.h5")) + " --threads 2", dir);
  EXPECT_EQ(r.exit_code, 1) << r.err;
  int progress = 0, lines = 0;
  const std::regex line(R"(^samples \d+/40 \(\d+ %\), [0-9.]+/s, ETA .*$)");
  std::istringstream in(r.err);
  for (std::string l; std::getline(in, l);) {
    ++lines;
    progress += std::regex_match(l, line);
  }
  EXPECT_GE(progress, 2) << r.err;  // at least the start and 100 %
  EXPECT_LE(progress, 11) << r.err;
  // + "samples done in ...", "results: ..." and the headline of F_max_N and F_max_eigen_N
  EXPECT_EQ(lines, progress + 4) << r.err;
  EXPECT_TRUE(std::regex_search(r.err, std::regex(R"(\nF_max_N: \d+ values, mean [0-9.]+ N, 5 % [0-9.]+ N, )")))
      << r.err;
  EXPECT_TRUE(std::regex_search(r.err, std::regex(R"(\nF_max_eigen_N: \d+ values, mean [0-9.]+ N, )"))) << r.err;
  EXPECT_NE(r.err.find("samples 40/40 (100 %)"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("results: " + dir.file("p.h5") + " (40 samples, "), std::string::npos) << r.err;
  EXPECT_EQ(r.out, "");
  // --json: one object on stdout whose counts and statistics are the file's /summary.
  const RunResult j = buckle_run(test::shell_quoted(study) + " -o " + test::shell_quoted(dir.file("j.h5")) + " --threads 2 --quiet --json", dir);
  EXPECT_EQ(j.exit_code, 1) << j.err;
  const nlohmann::json run = nlohmann::json::parse(j.out);
  const io::SummaryData summary = io::ResultsFile::open_existing(dir.file("j.h5"), false).read_summary();
  EXPECT_EQ(run.at("rows"), 40);
  EXPECT_EQ(run.at("completed"), summary.n_completed);
  EXPECT_EQ(run.at("ok"), summary.n_ok);
  EXPECT_EQ(run.at("failed"), summary.n_error);
  EXPECT_GT(summary.n_error, 0);  // the study has error rows by design
  EXPECT_EQ(run.at("interrupted"), false);
  int defined = 0;  // Spearman coefficients that exist
  for (const char* name : {"F_max_N", "F_max_eigen_N"}) {
    const io::QuantityStats& q = summary.at(name).stats;
    const nlohmann::json& got = run.at("statistics").at(name);
    ASSERT_GT(q.count, 0) << name;
    EXPECT_EQ(got.at("count"), q.count) << name;
    EXPECT_EQ(got.at("mean").get<double>(), q.mean) << name;
    ASSERT_EQ(got.at("quantiles").size(), q.quantiles.size()) << name;
    for (size_t k = 0; k < q.quantiles.size(); ++k) {
      EXPECT_EQ(got.at("quantiles")[k].at("level").get<double>(), q.quantile_levels[k]) << name;
      EXPECT_EQ(got.at("quantiles")[k].at("value").get<double>(), q.quantiles[k]) << name;
    }
    // The Spearman coefficients with the rows they are over and their 95 % intervals.
    const io::SummarisedQuantity& sq = summary.at(name);
    const std::vector<std::string> names = io::ResultsFile::open_existing(dir.file("j.h5"), false).layout().parameter_names;
    ASSERT_EQ(got.at("spearman").size(), names.size()) << name;
    ASSERT_EQ(sq.spearman_ci.size(), names.size()) << name;
    for (size_t j = 0; j < names.size(); ++j) {
      const nlohmann::json& e = got.at("spearman")[j];
      EXPECT_EQ(e.at("parameter"), names[j]) << name;
      EXPECT_EQ(e.at("n"), sq.spearman_n[j]) << name;
      if (e.at("rho").is_null()) {  // a constant column (every ramp held to the end): no interval
        EXPECT_TRUE(std::isnan(sq.spearman[j])) << name;
        EXPECT_TRUE(e.at("interval_95")[0].is_null() && e.at("interval_95")[1].is_null()) << name;
        continue;
      }
      ++defined;
      EXPECT_EQ(e.at("rho").get<double>(), sq.spearman[j]) << name;
      EXPECT_EQ(e.at("interval_95")[0].get<double>(), sq.spearman_ci[j].low) << name;
      EXPECT_EQ(e.at("interval_95")[1].get<double>(), sq.spearman_ci[j].high) << name;
      EXPECT_LT(sq.spearman_ci[j].low, sq.spearman[j]) << name;
      EXPECT_GT(sq.spearman_ci[j].high, sq.spearman[j]) << name;
    }
  }
  EXPECT_GT(defined, 0);
  // Resuming the complete file says so (no rate of 0/s, no ETA "?").
  const RunResult again = buckle_run(test::shell_quoted(study) + " -o " + test::shell_quoted(dir.file("p.h5")) + " --resume", dir);
  EXPECT_EQ(again.exit_code, 1) << again.err;
  EXPECT_NE(again.err.find("samples 40/40 (100 %), complete: nothing left to compute"), std::string::npos) << again.err;
  EXPECT_EQ(again.err.find("ETA ?"), std::string::npos) << again.err;
  // --quiet: nothing at all on stderr (the failed samples are in the file, exit code 1) ...
  const RunResult q = buckle_run(test::shell_quoted(study) + " -o " + test::shell_quoted(dir.file("q.h5")) + " --threads 2 --quiet", dir);
  EXPECT_EQ(q.exit_code, 1);
  EXPECT_EQ(q.err, "");
  EXPECT_EQ(q.out, "");
  // ... except errors.
  const RunResult e = buckle_run(test::shell_quoted(study) + " -o " + test::shell_quoted(dir.file("q.h5")) + " --quiet", dir);
  EXPECT_EQ(e.exit_code, 2);
  EXPECT_NE(e.err.find("already exists"), std::string::npos) << e.err;
}

}  // namespace
}  // namespace buckle
