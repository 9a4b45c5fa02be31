// Tests of engine/optimize/best_study_text (text_with_values, study_text_with): the best study
// file is the original text with only the tuned values replaced. Checked against the exact
// expected text for each way a key can sit in a file (under a [table] header with a trailing
// comment, as an integer literal of a float key, in an inline table, in a table of dotted keys,
// absent with its table present, absent with only a sub-table present, absent with no table at
// all, an integer key), by a round trip through toml++ (every tuned key reads back as the same
// double, bit for bit), and on every example study with an [optimize] table: every comment line
// of the original is there in order and every line that holds no tuned key is byte-identical.

#include "engine/optimize/best_study_text.h"

#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <toml++/toml.h>
#include <vector>

#include "engine/study/study_parser.h"
#include "tests/support/paths.h"

namespace buckle::study {
namespace {

uint64_t bits(double x) { return std::bit_cast<uint64_t>(x); }

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

double read_back(const std::string& text, const std::string& path) {
  const toml::table t = toml::parse(text);
  const auto v = t.at_path(path);
  EXPECT_TRUE(v.is_floating_point()) << path << " in\n" << text;
  return v.value_or(0.0);
}

TEST(BestStudyText, ValuesUnderHeadersAreReplacedInPlaceKeepingTheRestOfTheLine) {
  const std::string text =
      "# tuned keys under headers\n"
      "[controller]\n"
      "kind = \"integral_lqr\"\n"
      "highpass_cutoff_Hz = 200   # f_c: an integer literal of a float key\n"
      "\n"
      "[controller.q]\n"
      "# both planes\n"
      "q1_y   =   1e12    # weight ± 10 %, é\n"
      "q2_y = 1_000_000_000.0\n"
      "integral_q1_y = 1e16\n";
  const std::string out = text_with_values(text, "t.toml",
                                           {{"controller.q.q1_y", 1.4985490547802973e13, false},
                                            {"controller.highpass_cutoff_Hz", 187.25, false},
                                            {"controller.q.q2_y", 1e14, false}});
  EXPECT_EQ(out,
            "# tuned keys under headers\n"
            "[controller]\n"
            "kind = \"integral_lqr\"\n"
            "highpass_cutoff_Hz = 187.25   # f_c: an integer literal of a float key\n"
            "\n"
            "[controller.q]\n"
            "# both planes\n"
            "q1_y   =   1.4985490547802973e13    # weight ± 10 %, é\n"
            "q2_y = 1e14\n"
            "integral_q1_y = 1e16\n");
  EXPECT_EQ(bits(read_back(out, "controller.q.q1_y")), bits(1.4985490547802973e13));
  EXPECT_EQ(bits(read_back(out, "controller.highpass_cutoff_Hz")), bits(187.25));
}

TEST(BestStudyText, AbsentKeysGoIntoTheirTableOrANewTableAtTheEnd) {
  const std::string text =
      "[study]\n"
      "name = \"x\"\n"
      "\n"
      "[controller.q]   # only a sub-table: [controller] itself is not in the file\n"
      "q1_y = 1e12\n"
      "\n"
      "# a comment before the next table stays where it is\n"
      "[load]\n"
      "end_N = 5000.0";  // no newline at the end
  const std::string out = text_with_values(text, "t.toml",
                                           {{"controller.q.q1_y", 2e12, false},
                                            {"controller.q.q1_z", 2e12, false},
                                            {"controller.highpass_cutoff_Hz", 104.5, false},
                                            {"controller.r.r_1", 0.5, false},
                                            {"controller.r.r_2", 3.0, false}});
  EXPECT_EQ(out,
            "[study]\n"
            "name = \"x\"\n"
            "\n"
            "[controller.q]   # only a sub-table: [controller] itself is not in the file\n"
            "q1_y = 2e12\n"
            "q1_z = 2e12\n"
            "\n"
            "# a comment before the next table stays where it is\n"
            "[load]\n"
            "end_N = 5000.0\n"
            "\n"
            "[controller]\n"
            "highpass_cutoff_Hz = 104.5\n"
            "\n"
            "[controller.r]\n"
            "r_1 = 0.5\n"
            "r_2 = 3.0\n");
  EXPECT_EQ(bits(read_back(out, "controller.q.q1_z")), bits(2e12));
  EXPECT_EQ(bits(read_back(out, "controller.r.r_2")), bits(3.0));
}

TEST(BestStudyText, InlineTablesDottedKeysAndTheLastLineOfATable) {
  const std::string text =
      "[controller]\n"
      "actuator = { bandwidth_Hz = 2e3 }   # inline\n"
      "schedule = {}\n"
      "q.q1_y = 1e12\n"
      "q.q2_y = 1e10   # dotted keys make controller.q\n"
      "    # an indented comment\n"
      "[simulation]\n"
      "  decimation = 10\n";
  const std::string out = text_with_values(text, "t.toml",
                                           {{"controller.actuator.bandwidth_Hz", 1500.0, false},
                                            {"controller.actuator.first_stack_angle_deg", 10.0, false},
                                            {"controller.schedule.switch_step_N", 2.5, false},
                                            {"controller.q.integral_q1_y", 3.6e17, false},
                                            {"simulation.decimation", 20.0, true},
                                            {"simulation.load_segment_N", 4.0, false}});
  EXPECT_EQ(out,
            "[controller]\n"
            "actuator = { bandwidth_Hz = 1500.0, first_stack_angle_deg = 10.0 }   # inline\n"
            "schedule = { switch_step_N = 2.5 }\n"
            "q.q1_y = 1e12\n"
            "q.q2_y = 1e10   # dotted keys make controller.q\n"
            "q.integral_q1_y = 3.6e17\n"
            "    # an indented comment\n"
            "[simulation]\n"
            "  decimation = 20\n"
            "  load_segment_N = 4.0\n");
  const toml::table t = toml::parse(out);
  EXPECT_EQ(t.at_path("simulation.decimation").value<int64_t>(), 20);
  EXPECT_EQ(bits(read_back(out, "controller.q.integral_q1_y")), bits(3.6e17));
  EXPECT_EQ(bits(read_back(out, "controller.actuator.first_stack_angle_deg")), bits(10.0));
}

TEST(BestStudyText, AnEmptyHeaderTableAndAFileWithoutTables) {
  EXPECT_EQ(text_with_values("# c\n[controller]\n[load]\nend_N = 1.0\n", "t.toml",
                             {{"controller.highpass_cutoff_Hz", 150.0, false}}),
            "# c\n[controller]\nhighpass_cutoff_Hz = 150.0\n[load]\nend_N = 1.0\n");
  EXPECT_EQ(text_with_values("# only a comment\n", "t.toml", {{"controller.q.q1_y", 1e13, false}}),
            "# only a comment\n\n[controller.q]\nq1_y = 1e13\n");
  EXPECT_EQ(text_with_values("", "t.toml", {{"controller.q.q1_y", 1e13, false}}), "\n[controller.q]\nq1_y = 1e13\n");
}

// Every example study with [optimize], its design variables set to values unlike the start.
TEST(BestStudyText, ExampleStudiesKeepEveryCommentAndUntouchedLine) {
  int studies = 0;
  for (const auto& entry : std::filesystem::directory_iterator(test::source_dir() + "/studies")) {
    if (entry.path().extension() != ".toml") continue;
    const StudyDefinition s = parse_study_file(entry.path().string());
    if (!s.optimize.present) continue;
    ++studies;
    std::vector<double> values;
    std::set<std::string> tuned;
    for (const OptimizeVariable& v : s.optimize.variables) {
      values.push_back(v.low + (v.high - v.low) * 0.3721);
      tuned.insert(v.path);
      tuned.insert(v.tied.begin(), v.tied.end());
    }
    const std::string out = study_text_with(s, values, "line one\nline two");
    SCOPED_TRACE(entry.path().string());
    // The header comment, then the original text.
    ASSERT_EQ(out.rfind("# line one\n# line two\n\n", 0), 0u);
    const std::string body = out.substr(std::string("# line one\n# line two\n\n").size());
    // Round trip: each tuned key (ties too) holds its variable's value, bit for bit, and the
    // file reads as the same study but for the design.
    const StudyDefinition again = parse_study_text(body, entry.path().string());
    for (size_t j = 0; j < s.optimize.variables.size(); ++j) {
      const OptimizeVariable& v = s.optimize.variables[j];
      EXPECT_EQ(bits(read_back(body, v.path)), bits(values[j])) << v.path;
      for (const std::string& t : v.tied) EXPECT_EQ(bits(read_back(body, t)), bits(values[j])) << t;
      EXPECT_EQ(bits(again.optimize.variables[j].start), bits(values[j]));
    }
    // The original lines are a subsequence of the output's: lines holding a tuned key's
    // assignment may differ (only there), every other line is there byte for byte, in order.
    const std::vector<std::string> original = lines_of(s.text), written = lines_of(body);
    const toml::table parsed = toml::parse(s.text);
    std::map<std::size_t, toml::source_region> value_lines;  // lines of the original with a tuned value
    for (const std::string& p : tuned)
      if (const toml::node* n = parsed.at_path(p).node()) value_lines[n->source().begin.line] = n->source();
    std::size_t w = 0, comments = 0;
    for (std::size_t i = 0; i < original.size(); ++i) {
      auto match = [&](const std::string& line) { return line == original[i]; };
      std::function<bool(const std::string&)> same = match;
      if (const auto v = value_lines.find(i + 1); v != value_lines.end()) {
        // The same line but for the value's text (these lines are ASCII: columns are bytes).
        const std::string prefix = original[i].substr(0, v->second.begin.column - 1);
        const std::string suffix = original[i].substr(v->second.end.column - 1);
        same = [prefix, suffix](const std::string& line) {
          return line.size() >= prefix.size() + suffix.size() && line.rfind(prefix, 0) == 0 &&
                 line.compare(line.size() - suffix.size(), suffix.size(), suffix) == 0;
        };
      }
      while (w < written.size() && !same(written[w])) ++w;
      ASSERT_LT(w, written.size()) << "original line " << i + 1 << " missing or out of order: " << original[i];
      if (original[i].find('#') != std::string::npos) ++comments;
      ++w;
    }
    EXPECT_GT(comments, 3u);
    // Numbers as written by hand: no 15-digit integers for 1e14.
    EXPECT_EQ(body.find("00000000"), std::string::npos) << body;
  }
  EXPECT_GE(studies, 2);
}

// A study run with --set overrides: the best study file holds them too (a tuned key wins over
// an override of it), so that the file alone reads as the tuned study.
TEST(BestStudyText, HoldsTheOverridesOfTheStudy) {
  const StudyDefinition s = parse_study_file(
      test::source_dir() + "/studies/optimize_q.toml",
      {"model.nodes=21", "controller.kind=integral_lqr", "model.support_B.k_r_z=250.5", "controller.q.q1_y=5e12"});
  std::vector<double> values;
  for (const OptimizeVariable& v : s.optimize.variables) values.push_back(v.low + (v.high - v.low) * 0.25);
  const std::string out = study_text_with(s, values, "best");
  const StudyDefinition again = parse_study_text(out, "best.toml");
  EXPECT_EQ(again.model.nodes, 21);
  EXPECT_EQ(again.controller.kind, control::ControllerKind::integral_lqr);
  EXPECT_EQ(again.model.support_B.k_r_z, 250.5);
  ASSERT_EQ(s.optimize.variables[0].path, "controller.q.q1_y");  // tuned and overridden: tuned wins
  EXPECT_EQ(bits(read_back(out, "controller.q.q1_y")), bits(values[0]));
  EXPECT_TRUE(again.overrides.empty());
}

TEST(BestStudyText, AKeyThatIsNotANumberIsAnInternalError) {
  EXPECT_THROW(text_with_values("[controller]\nq = 5\n", "t.toml", {{"controller.q.q1_y", 1.0, false}}),
               std::logic_error);
}

}  // namespace
}  // namespace buckle::study
