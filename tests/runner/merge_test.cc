// `buckle merge` through the binary: the shards of a study (buckle run --shard K/N), merged,
// equal a single run of the whole study (every dataset through the io API, bit for bit, and
// every stored byte but the wall-clock objects); missing, repeated, unfinished and foreign
// parts are refused with exit code 2 and a message that names them.

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "engine/io/check_results.h"
#include "engine/io/results_file.h"
#include "engine/runner/batch_runner.h"
#include "engine/runner/merge.h"
#include "engine/study/study_definition.h"
#include "engine/study/study_parser.h"
#include "tests/parallel/parallel_test_support.h"
#include "tests/support/results_compare.h"
#include "tests/support/sample_outputs_values.h"

namespace buckle::test {
namespace {

// The single run and the 3 shards of a study, run with the binary.
struct Sharded {
  TempDir dir;
  std::string study, single;
  std::string part(int k) const { return dir.file("part-" + std::to_string(k) + ".h5"); }

  Sharded(const std::string& text, int samples) {
    study = dir.write("study.toml", text);
    single = dir.file("single.h5");
    const std::string n = " --samples " + std::to_string(samples);
    const CommandResult r = buckle("run " + shell_quoted(study) + n + " -o " + shell_quoted(single) + " --threads 2 --quiet");
    EXPECT_TRUE(r.exit_code == 0 || r.exit_code == 1) << r.output;
    for (int k = 1; k <= 3; ++k) {
      const CommandResult s = buckle("run " + shell_quoted(study) + n + " --shard " + std::to_string(k) + "/3 -o " +
                                     shell_quoted(part(k)) + " --threads 1 --quiet");
      EXPECT_TRUE(s.exit_code == 0 || s.exit_code == 1) << s.output;
    }
  }
  std::string parts(const std::string& order = "123") const {
    std::string s;
    for (char c : order) {
      s += ' ';  // two appends: GCC 12 warns falsely (-Wrestrict) on " " + std::string
      s += shell_quoted(part(c - '0'));
    }
    return s;
  }
};

void expect_merge_equals_single(const Sharded& s, const std::string& merged, const std::string& order) {
  const CommandResult m = buckle("merge " + shell_quoted(merged) + s.parts(order));
  const io::ResultsFile single = io::ResultsFile::open_existing(s.single, false);
  long long failed = 0;
  for (int64_t p = 0; p < single.layout().n_samples_in_file; ++p) failed += single.read_row(p).status == "error";
  EXPECT_EQ(m.exit_code, failed > 0 ? 1 : 0) << m.output;  // like `buckle run` of the whole study
  ASSERT_TRUE(std::filesystem::exists(merged)) << m.output;
  EXPECT_SAME_RESULTS(s.single, merged);
  EXPECT_TRUE(io::check_results_file(merged).ok());
}

// A morris study's shards hold scattered plan indices (i mod 3); the merged file's
// /summary/morris, bucketed by plan index, is the single run's, and so is every other byte.
TEST(Merge, MorrisShardsEqualTheSingleRun) {
  std::string text = cheap_study(5, kEvaluateFirst);
  text.replace(text.find("\"monte_carlo\""), 13, "\"morris\"");
  Sharded s(text, 15);
  expect_merge_equals_single(s, s.dir.file("merged.h5"), "231");
  const io::ResultsFile f = io::ResultsFile::open_existing(s.dir.file("merged.h5"), false);
  ASSERT_TRUE(f.read_summary().morris);
  EXPECT_EQ(f.read_summary().morris->trajectories, 5);
  // A shard's own summary covers its rows only: fewer effects than the whole study's.
  const io::ResultsFile part = io::ResultsFile::open_existing(s.part(1), false);
  int64_t shard_effects = 0, all_effects = 0;
  for (std::size_t j = 0; j < 2; ++j) {
    shard_effects += part.read_summary().morris->quantities[1].count[j];
    all_effects += f.read_summary().morris->quantities[1].count[j];
  }
  EXPECT_LT(shard_effects, all_effects);
  EXPECT_GT(all_effects, 0);
}

TEST(Merge, ThreeShardsEqualTheSingleRunFirstTraces) {
  Sharded s(cheap_study(13, kEvaluateFirst), 13);
  {
    const io::ResultsFile f = io::ResultsFile::open_existing(s.single, false);
    ASSERT_EQ(f.layout().n_trace_slots, 8);  // 4 traced samples x (passive, controlled)
  }
  expect_merge_equals_single(s, s.dir.file("merged.h5"), "123");
  expect_merge_equals_single(s, s.dir.file("merged-any-order.h5"), "312");

  // An existing output is kept unless --force.
  const CommandResult again = buckle("merge " + shell_quoted(s.dir.file("merged.h5")) + s.parts());
  EXPECT_EQ(again.exit_code, 2) << again.output;
  EXPECT_NE(again.output.find("already exists; use --force"), std::string::npos) << again.output;
  const CommandResult forced = buckle("merge --force " + shell_quoted(s.dir.file("merged.h5")) + s.parts());
  EXPECT_LE(forced.exit_code, 1) << forced.output;
  EXPECT_SAME_RESULTS(s.single, s.dir.file("merged.h5"));
  // ... and never when it is one of the inputs.
  const CommandResult onto = buckle("merge --force " + shell_quoted(s.part(1)) + s.parts());
  EXPECT_EQ(onto.exit_code, 2) << onto.output;
  EXPECT_NE(onto.output.find("is also an input"), std::string::npos) << onto.output;
}

TEST(Merge, ThreeShardsEqualTheSingleRunWorstTraces) {
  Sharded s(cheap_study(14, kEvaluateWorst), 14);
  {
    const io::ResultsFile f = io::ResultsFile::open_existing(s.single, false);
    ASSERT_EQ(f.layout().n_trace_slots, 6);  // 3 worst samples x (passive, controlled)
  }
  expect_merge_equals_single(s, s.dir.file("merged.h5"), "213");
}

// A sobol study's shards hold scattered plan indices, so a shard alone has incomplete Saltelli
// groups only (no indices); the merged file equals the single run, /summary/sobol included.
TEST(Merge, SobolShardsEqualTheSingleRunAndCompleteTheGroups) {
  std::string text = cheap_study(4, kEvaluateFirst);
  text.replace(text.find("\"monte_carlo\""), 13, "\"sobol\"");
  Sharded s(text, 16);  // N (P + 2) = 4 x 4
  {
    const io::ResultsFile part = io::ResultsFile::open_existing(s.part(1), false);
    const io::SummaryData summary = part.read_summary();
    ASSERT_TRUE(summary.sobol.has_value());
    for (const io::SobolQuantity& q : summary.sobol->quantities) {
      EXPECT_EQ(q.groups_used, 0) << q.name;
      EXPECT_EQ(q.groups_dropped, 0) << q.name;
    }
  }
  expect_merge_equals_single(s, s.dir.file("merged.h5"), "231");
  const io::SummaryData merged = io::ResultsFile::open_existing(s.dir.file("merged.h5"), false).read_summary();
  ASSERT_TRUE(merged.sobol.has_value());
  for (const io::SobolQuantity& q : merged.sobol->quantities) EXPECT_EQ(q.groups_used + q.groups_dropped, 4) << q.name;
}

// A study with a Gaussian copula: the shards' rows are the single run's, and the merged file's
// /summary/copula (recomputed over all rows) is the single run's too.
TEST(Merge, CopulaShardsEqualTheSingleRun) {
  Sharded s(cheap_copula_study(13, kEvaluateFirst), 13);
  {
    const io::ResultsFile f = io::ResultsFile::open_existing(s.part(2), false);
    ASSERT_TRUE(f.read_summary().copula.has_value());
    EXPECT_EQ(f.read_summary().copula->n, 4);  // shard 2/3 of 13: samples 1 4 7 10
  }
  expect_merge_equals_single(s, s.dir.file("merged.h5"), "231");
  const io::ResultsFile merged = io::ResultsFile::open_existing(s.dir.file("merged.h5"), false);
  ASSERT_TRUE(merged.read_summary().copula.has_value());
  EXPECT_EQ(merged.read_summary().copula->n, 13);
}

// Every per-sample output of the list (io/sample_outputs.h) goes through merge, each with a
// value of its own in every row: two shards written with the io API, merged in process.
TEST(Merge, EveryOutputOfTheListIsMerged) {
  TempDir dir;
  const int64_t n = 5;
  io::RootInfo root;
  root.study_name = "parallel_test";
  root.study_kind = "monte_carlo";
  root.study_text = cheap_study(static_cast<int>(n), "[evaluate]\nmode = \"both\"\ntraces = 0\n");
  root.evaluate = "both";
  root.n_samples = n;
  root.shard_count = 2;
  std::vector<std::string> parts;
  for (int K = 1; K <= 2; ++K) {
    root.shard_index = K;
    const study::ShardRows shard = study::shard_rows(n, K, 2);
    io::FileLayout layout;
    layout.n_samples_in_file = shard.rows;
    layout.parameter_names = {"model.support_A.k_r_y", "imperfection.force_N"};
    layout.parameter_units = {"N m/rad", "N"};
    layout.sample_index = shard.index;
    parts.push_back(dir.file("part-" + std::to_string(K) + ".h5"));
    io::ResultsFile f = io::ResultsFile::create(parts.back(), layout, root, io::NominalInfo{}, false);
    for (int64_t j = 0; j < shard.rows; ++j) {
      const int64_t i = shard.index.at(j);
      io::SampleRow r = distinct_outputs<io::SampleRow>(static_cast<int>(i));
      r.index = i;
      r.status = "ok";
      r.parameters = {1.0 * static_cast<double>(i), 2.0 * static_cast<double>(i)};
      f.write_row(j, r);
    }
    f.close();
  }
  study::merge_results(dir.file("merged.h5"), parts, {});
  const io::ResultsFile merged = io::ResultsFile::open_existing(dir.file("merged.h5"), false);
  for (int64_t i = 0; i < n; ++i) {
    const io::SampleOutputs expected = distinct_outputs<io::SampleOutputs>(static_cast<int>(i));
    EXPECT_EQ(output_values(merged.read_row(i)), output_values(expected)) << "sample " << i;
  }
  const io::SummaryData summary = merged.read_summary();
  for (const std::string& name : io::summarised_outputs()) EXPECT_EQ(summary.at(name).stats.count, n) << name;
}

TEST(Merge, MissingRepeatedUnfinishedAndForeignPartsAreRefused) {
  Sharded s(cheap_study(10, kEvaluateFirst), 10);
  const std::string out = shell_quoted(s.dir.file("out.h5"));

  CommandResult r = buckle("merge " + out + s.parts("13"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("shard 2/3 missing"), std::string::npos) << r.output;

  std::filesystem::copy_file(s.part(1), s.dir.file("copy-of-1.h5"));
  r = buckle("merge " + out + s.parts("12") + " " + shell_quoted(s.dir.file("copy-of-1.h5")) + s.parts("3"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("shard 1/3 given twice (" + s.part(1) + ", " + s.dir.file("copy-of-1.h5") + ")"),
            std::string::npos)
      << r.output;

  // A shard of the same study with another sample count, and one of another study.
  const std::string other_n = s.dir.file("other-n.h5");
  ASSERT_LE(buckle("run " + shell_quoted(s.study) + " --samples 9 --shard 2/3 -o " + shell_quoted(other_n) + " --quiet").exit_code, 1);
  r = buckle("merge " + out + s.parts("1") + " " + shell_quoted(other_n) + s.parts("3"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find(other_n + ": n_samples 9 differs"), std::string::npos) << r.output;
  const std::string other_study = s.dir.write("other.toml", cheap_study(10, "[evaluate]\nmode = \"eigen\"\n"));
  const std::string foreign = s.dir.file("foreign.h5");
  ASSERT_LE(buckle("run " + shell_quoted(other_study) + " --shard 2/3 -o " + shell_quoted(foreign) + " --quiet").exit_code, 1);
  r = buckle("merge " + out + s.parts("1") + " " + shell_quoted(foreign) + s.parts("3"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find(foreign + ": comes from a different study"), std::string::npos) << r.output;

  // An unfinished shard: the message names the command that finishes it, which then works.
  const std::string unfinished = s.dir.file("part-2-unfinished.h5");
  {
    const study::StudyDefinition def = study::parse_study_file(s.study);
    study::RunOptions o;
    o.output = unfinished;
    o.threads = 1;
    o.quiet = true;
    o.samples = 10;
    o.shard_index = 2;
    o.shard_count = 3;
    o.stop_after = 1;
    const study::RunReport report = study::run_study(def, o);
    ASSERT_TRUE(report.interrupted);
    ASSERT_LT(report.computed, 3);  // shard 2/3 of 10 samples has 3 rows
  }
  r = buckle("merge " + out + s.parts("1") + " " + shell_quoted(unfinished) + s.parts("3"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  const std::string hint = "finish it with buckle run " + s.study + " --shard 2/3 --resume -o " + unfinished;
  EXPECT_NE(r.output.find(unfinished + ": "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(" of 3 rows not completed, " + hint), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(s.dir.file("out.h5")));
  const CommandResult finish = run_command(shell_quoted(buckle_binary()) + hint.substr(std::string("finish it with buckle").size()) + " --quiet");
  ASSERT_LE(finish.exit_code, 1) << finish.output;
  r = buckle("merge " + out + s.parts("1") + " " + shell_quoted(unfinished) + s.parts("3"));
  EXPECT_LE(r.exit_code, 1) << r.output;
  EXPECT_SAME_RESULTS(s.single, s.dir.file("out.h5"));
}

}  // namespace
}  // namespace buckle::test
