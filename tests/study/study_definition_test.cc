// Tests of engine/study/study_definition, study_parser and toml_reader: parsing [model] (and the tables the
// model summary reads) into the parameter structs, and bad input reported as StudyFileError with
// file, line:column, key and value.

#include "engine/study/study_definition.h"

#include <gtest/gtest.h>

#include <string>

#include "engine/study/study_parser.h"

namespace buckle::study {
namespace {

StudyFileError parse_error(const std::string& text) {
  try {
    parse_study_text(text, "t.toml");
  } catch (const StudyFileError& e) {
    return e;
  }
  ADD_FAILURE() << "no StudyFileError for:\n" << text;
  return StudyFileError("", {}, "", "", "");
}

TEST(StudyDefinition, EmptyFileKeepsThePaperDefaults) {
  const StudyDefinition s = parse_study_text("", "empty.toml");
  const model::BeamColumnParameters defaults;
  EXPECT_EQ(s.model.nodes, defaults.nodes);
  EXPECT_EQ(s.model.beam_length_m, defaults.beam_length_m);
  EXPECT_EQ(s.model.support_B.k_r_z, defaults.support_B.k_r_z);
  EXPECT_EQ(s.imperfection.angle_deg, 234.0);
  EXPECT_EQ(s.file, "empty.toml");
  const StudyDefinition d = default_study();
  EXPECT_EQ(d.model.nodes, 35);
}

// An array in an error message is printed element by element with the shortest exact
// numbers (toml++'s own printer has undefined behaviour for floats below 1: tests/fuzz).
TEST(StudyDefinition, ArrayValuesInMessagesArePrintedExactly) {
  const StudyFileError e = parse_error("[study]\nname = \"t\"\n[model]\nnodes = [0.03, -1e-300, 2, \"x\", [true]]\n");
  EXPECT_EQ(e.key(), "model.nodes");
  EXPECT_EQ(e.value(), "[0.03, -1e-300, 2, \"x\", [true]]");
  EXPECT_EQ(e.position().line, 4);
}

TEST(StudyDefinition, ReadsModelTablesAndRecordsPositions) {
  const std::string text =
      "[study]\n"
      "name = \"t\"\n"
      "[model]\n"
      "nodes = 67\n"
      "beam_length_m = 0.5\n"        // integer or float accepted for numbers
      "gauge_2_position_m = 3e-1\n"
      "[model.support_B]\n"
      "k_r_z = 1000\n"
      "[model.damping]\n"
      "model = \"rayleigh\"\n"
      "allow_negative = true\n"
      "[imperfection]\n"
      "angle_deg = 90\n";
  const StudyDefinition s = parse_study_text(text, "t.toml");
  EXPECT_EQ(s.study.name, "t");
  EXPECT_EQ(s.model.nodes, 67);
  EXPECT_EQ(s.model.beam_length_m, 0.5);
  EXPECT_EQ(s.model.gauge_2_position_m, 0.3);
  EXPECT_EQ(s.model.support_B.k_r_z, 1000.0);
  EXPECT_EQ(s.model.support_A.k_r_z, 192.4);
  EXPECT_EQ(s.model.damping.model, model::DampingModel::rayleigh);
  EXPECT_TRUE(s.model.damping.allow_negative);
  EXPECT_EQ(s.imperfection.angle_deg, 90.0);
  // Positions (1-based line:column of the value) for later messages.
  EXPECT_EQ(s.position_of_path("model.nodes").line, 4);
  EXPECT_EQ(s.position_of_path("model.nodes").column, 9);
  EXPECT_EQ(s.position_of_path("model.support_B.k_r_z").line, 8);
  // A key not in the file falls back to its enclosing table, then to the root (0:0).
  EXPECT_EQ(s.position_of_path("model.support_B.k_l_y").line, 7);
  EXPECT_EQ(s.position_of_path("load.end_N").line, 0);
}

struct Bad {
  const char* name;
  const char* text;
  int line, column;
  const char* key;
  const char* reason_fragment;
};

void PrintTo(const Bad& b, std::ostream* os) { *os << b.name; }

class BadStudyText : public ::testing::TestWithParam<Bad> {};

TEST_P(BadStudyText, IsReportedWithPositionKeyAndReason) {
  const Bad& b = GetParam();
  const StudyFileError e = parse_error(b.text);
  EXPECT_EQ(e.file(), "t.toml");
  EXPECT_EQ(e.position().line, b.line) << e.what();
  EXPECT_EQ(e.position().column, b.column) << e.what();
  EXPECT_EQ(e.key(), b.key) << e.what();
  EXPECT_NE(e.reason().find(b.reason_fragment), std::string::npos) << e.what();
  const std::string where = "t.toml:" + std::to_string(b.line) + ":" + std::to_string(b.column) + ": ";
  EXPECT_EQ(std::string(e.what()).rfind(where, 0), 0u) << e.what();
}

INSTANTIATE_TEST_SUITE_P(
    Cases, BadStudyText,
    ::testing::Values(
        Bad{"unknown_key", "[model]\nbeam_lenght_m = 0.4\n", 2, 1, "model.beam_lenght_m",
            "did you mean 'beam_length_m'"},
        Bad{"unknown_table", "[modle]\nnodes = 35\n", 1, 2, "modle", "did you mean 'model'"},
        Bad{"unknown_nested", "[model.support_A]\nk_l = 1.0\n", 2, 1, "model.support_A.k_l", "unknown key"},
        Bad{"integer_as_string", "[model]\nnodes = \"35\"\n", 2, 9, "model.nodes", "must be an integer"},
        Bad{"integer_as_float", "[model]\nnodes = 35.0\n", 2, 9, "model.nodes", "must be an integer"},
        Bad{"integer_overflow", "[model]\nnodes = 3000000000\n", 2, 9, "model.nodes", "integer range"},
        Bad{"number_as_string", "[model]\nbeam_length_m = \"0.4\"\n", 2, 17, "model.beam_length_m", "must be a number"},
        Bad{"flag_as_integer", "[model.damping]\nallow_negative = 1\n", 2, 18, "model.damping.allow_negative",
            "true or false"},
        Bad{"choice_typo", "[model.damping]\nmodel = \"rayleig\"\n", 2, 9, "model.damping.model",
            "did you mean 'rayleigh'"},
        Bad{"table_expected", "model = 3\n", 1, 9, "model", "must be a table"},
        Bad{"validation_at_key", "[model]\nnodes = 35\nbeam_length_m = -0.4\n", 3, 17, "model.beam_length_m",
            "must be > 0"},
        Bad{"validation_nan", "[model]\nbeam_youngs_modulus_Pa = nan\n", 2, 26, "model.beam_youngs_modulus_Pa",
            "finite"},
        Bad{"validation_inf", "[model.support_B]\nk_l_z = -inf\n", 2, 9, "model.support_B.k_l_z", "finite"},
        // A key the file does not set is reported at its enclosing table: shortening the beam
        // leaves the default gauges outside it.
        Bad{"validation_default_at_table", "[model]\nbeam_length_m = 0.1\n", 1, 1, "model.gauge_1_position_m",
            "on the beam"},
        Bad{"syntax_error", "[model]\nnodes = = 35\n", 2, 9, "", "TOML syntax error"}),
    [](const auto& info) { return std::string(info.param.name); });

TEST(StudyDefinition, MissingFileIsAStudyFileError) {
  try {
    parse_study_file("/nonexistent/dir/study.toml");
    FAIL();
  } catch (const StudyFileError& e) {
    EXPECT_EQ(e.file(), "/nonexistent/dir/study.toml");
    EXPECT_NE(std::string(e.what()).find("cannot open"), std::string::npos);
  }
}

}  // namespace
}  // namespace buckle::study
