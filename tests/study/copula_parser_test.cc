// Tests of engine/study/copula_parser: [sweep.copula] read into SweepDefinition::copula (the
// parameters' positions, the requested matrix and R = 2 sin(pi rho_S / 6)), and every refusal
// (names, shapes, symmetry, diagonal, range, positive definiteness, methods) as a
// StudyFileError with file, line:column, key and value.

#include "engine/study/copula_parser.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "engine/study/study_definition.h"
#include "engine/study/study_parser.h"

namespace buckle::study {
namespace {

// Three parameters, k_r_y of A tied to k_r_z of A; [sweep.copula] at line 14.
std::string study(const std::string& method, const std::string& copula) {
  return "[sweep]\nmethod = \"" + method + "\"\nsamples = 10\n"                                  // 1-3
         "[[sweep.parameter]]\npath = \"model.support_A.k_r_y\"\ntie = [\"model.support_A.k_r_z\"]\n"  // 4-6
         "relative_std = 0.1\ndistribution = \"normal\"\n"                                         // 7-8
         "[[sweep.parameter]]\npath = \"imperfection.force_N\"\ntolerance = \"± 5 %\"\n"            // 9-11
         "[[sweep.parameter]]\npath = \"model.support_B.k_r_y\"\n"                                 // 12-13
         "[sweep.copula]\n" + copula;                                                              // 14
}
std::string mc(const std::string& copula) {
  // model.support_B.k_r_y needs its distribution: insert it before the copula table.
  std::string t = study("monte_carlo", copula);
  t.insert(t.find("[sweep.copula]"), "tolerance = \"± 5 %\"\n");  // line 14; the table moves to 15
  return t;
}
const std::string kNames = "parameters = [\"model.support_B.k_r_y\", \"model.support_A.k_r_y\"]\n";  // line 16

TEST(CopulaParser, FillsTheColumnsTheRequestedAndTheNormalMatrix) {
  for (const char* method : {"monte_carlo", "latin_hypercube", "sobol_sequence"}) {
    SCOPED_TRACE(method);
    std::string text = mc(kNames + "rank_correlation = [[1, 0.8], [0.8, 1.0]]\n");
    text.replace(text.find("\"monte_carlo\""), 13, std::string("\"") + method + "\"");
    const StudyDefinition s = parse_study_text(text, "t.toml");
    ASSERT_TRUE(s.sweep.copula.has_value());
    const CopulaSpec& c = *s.sweep.copula;
    EXPECT_EQ(c.columns, (std::vector<std::size_t>{2, 0}));  // in the order of `parameters`
    EXPECT_EQ(c.rank_correlation, (std::vector<double>{1, 0.8, 0.8, 1}));
    const double R = 2 * std::sin(std::numbers::pi * 0.8 / 6);
    EXPECT_NEAR(R, 0.8134732861516003, 1e-15);  // the closed form's value
    EXPECT_EQ(c.normal_correlation, (std::vector<double>{1, R, R, 1}));
    EXPECT_EQ(c.position.line, 15);
  }
  // Without the table: no copula.
  std::string without = mc("");
  without.erase(without.find("[sweep.copula]"));
  EXPECT_FALSE(parse_study_text(without, "t.toml").sweep.copula.has_value());
}

// A nested design's copula couples its inner parameters; an outer key is not one (the nested
// parser fills `outer`; here it is given directly). sobol and morris refuse the table.
TEST(CopulaParser, NamesOuterKeysAndRefusesSobolAndMorris) {
  const toml::table t = toml::parse("parameters = [\"a\", \"f\"]\nrank_correlation = [[1, 0.5], [0.5, 1]]\n");
  SweepDefinition sweep;
  sweep.method = SweepMethod::nested;
  sweep.parameters.resize(2);
  sweep.parameters[0].path = "a";
  sweep.parameters[1].path = "b";
  sweep.outer.resize(1);
  sweep.outer[0].path = "f";
  PositionMap positions;
  try {
    parse_copula(&t, sweep, "n.toml", positions);
    FAIL() << "an outer key accepted";
  } catch (const StudyFileError& e) {
    EXPECT_EQ(e.key(), "sweep.copula.parameters");
    EXPECT_EQ(e.value(), "\"f\"");
    EXPECT_NE(e.reason().find("outer key of the nested design"), std::string::npos) << e.what();
  }
  const toml::table inner = toml::parse("parameters = [\"b\", \"a\"]\nrank_correlation = [[1, 0.5], [0.5, 1]]\n");
  const std::optional<CopulaSpec> c = parse_copula(&inner, sweep, "n.toml", positions);
  ASSERT_TRUE(c.has_value());
  EXPECT_EQ(c->columns, (std::vector<std::size_t>{1, 0}));
  for (const auto& [method, words] : {std::pair{SweepMethod::sobol, "Sobol indices assume independent inputs"},
                                      std::pair{SweepMethod::morris, "Morris elementary effects assume independent"}}) {
    sweep.method = method;
    try {
      parse_copula(&inner, sweep, "n.toml", positions);
      FAIL() << to_string(method) << " took a copula";
    } catch (const StudyFileError& e) {
      EXPECT_EQ(e.key(), "sweep.copula");
      EXPECT_NE(e.reason().find(words), std::string::npos) << e.what();
      EXPECT_EQ(std::string(e.what()).rfind("n.toml:1:1: sweep.copula: a Gaussian copula makes inputs dependent", 0), 0u)
          << e.what();
    }
  }
}

struct BadCopula {
  const char* name;
  std::string text;
  int line, column;
  const char* key;
  const char* value;
  const char* reason_fragment;
};
void PrintTo(const BadCopula& b, std::ostream* os) { *os << b.name; }
class BadCopulaText : public ::testing::TestWithParam<BadCopula> {};

TEST_P(BadCopulaText, IsReportedWithPositionKeyValueAndReason) {
  const BadCopula& b = GetParam();
  try {
    parse_study_text(b.text, "t.toml");
    FAIL() << "no StudyFileError for:\n" << b.text;
  } catch (const StudyFileError& e) {
    EXPECT_EQ(e.file(), "t.toml");
    EXPECT_EQ(e.position().line, b.line) << e.what();
    EXPECT_EQ(e.position().column, b.column) << e.what();
    EXPECT_EQ(e.key(), b.key) << e.what();
    EXPECT_EQ(e.value(), b.value) << e.what();
    EXPECT_NE(e.reason().find(b.reason_fragment), std::string::npos) << e.what();
  }
}

const std::string kMatrix = "rank_correlation = [[1.0, 0.8], [0.8, 1.0]]\n";
const std::string kThree =
    "parameters = [\"model.support_A.k_r_y\", \"imperfection.force_N\", \"model.support_B.k_r_y\"]\n";

INSTANTIATE_TEST_SUITE_P(
    Cases, BadCopulaText,
    ::testing::Values(
        BadCopula{"not_symmetric", mc(kNames + "rank_correlation = [[1.0, 0.8], [0.7, 1.0]]\n"), 17, 34,
                  "sweep.copula.rank_correlation", "0.7",
                  "is not symmetric: entry [1][0] = 0.7, entry [0][1] = 0.8"},
        // rho_S 0.9, 0.9, -0.9: R = [[1, a, a], [a, 1, -a], [a, -a, 1]], a = 2 sin(0.15 pi), has
        // the eigenvector (1, -1, -1) with eigenvalue 1 - 2 a = -0.815962 (closed form).
        BadCopula{"not_positive_definite",
                  mc(kThree + "rank_correlation = [[1, 0.9, 0.9], [0.9, 1, -0.9], [0.9, -0.9, 1]]\n"), 17, 20,
                  "sweep.copula.rank_correlation", "[[1, 0.9, 0.9], [0.9, 1, -0.9], [0.9, -0.9, 1]]",
                  "not positive definite as a Gaussian copula: its normal correlation matrix R_ab = 2 sin(pi rho_ab "
                  "/ 6) has the smallest eigenvalue -0.815962"},
        BadCopula{"too_few_rows", mc(kThree + kMatrix), 17, 20, "sweep.copula.rank_correlation",
                  "[[1, 0.8], [0.8, 1]]", "must be a 3 x 3 matrix (an array of 3 rows, one per parameter), not 2 rows"},
        BadCopula{"short_row", mc(kNames + "rank_correlation = [[1.0, 0.8], [0.8]]\n"), 17, 33,
                  "sweep.copula.rank_correlation", "[0.8]", "row 1 must hold 2 numbers (a 2 x 2 matrix), not 1"},
        BadCopula{"flat_matrix", mc(kNames + "rank_correlation = [1.0, 0.8]\n"), 17, 21,
                  "sweep.copula.rank_correlation", "1", "row 0 must hold 2 numbers"},
        BadCopula{"not_a_matrix", mc(kNames + "rank_correlation = 0.8\n"), 17, 20, "sweep.copula.rank_correlation",
                  "0.8", "not a single value"},
        BadCopula{"not_a_number", mc(kNames + "rank_correlation = [[1.0, \"0.8\"], [0.8, 1.0]]\n"), 17, 27,
                  "sweep.copula.rank_correlation", "\"0.8\"", "entry [0][1] must be a number"},
        BadCopula{"outside_range", mc(kNames + "rank_correlation = [[1.0, 1.5], [1.5, 1.0]]\n"), 17, 27,
                  "sweep.copula.rank_correlation", "1.5", "entry [0][1] is outside [-1, 1]"},
        BadCopula{"nan_entry", mc(kNames + "rank_correlation = [[1.0, nan], [nan, 1.0]]\n"), 17, 27,
                  "sweep.copula.rank_correlation", "nan", "entry [0][1] is outside [-1, 1]"},
        BadCopula{"diagonal", mc(kNames + "rank_correlation = [[0.9, 0.5], [0.5, 1.0]]\n"), 17, 22,
                  "sweep.copula.rank_correlation", "0.9", "diagonal entry [0][0] must be 1"},
        BadCopula{"perfect", mc(kNames + "rank_correlation = [[1.0, -1.0], [-1.0, 1.0]]\n"), 17, 27,
                  "sweep.copula.rank_correlation", "-1", "entry [0][1] is -1: perfect rank correlation"},
        BadCopula{"unknown_parameter",
                  mc("parameters = [\"model.support_B.k_r_y\", \"model.support_A.k_r_q\"]\n" + kMatrix), 16, 40,
                  "sweep.copula.parameters", "\"model.support_A.k_r_q\"",
                  "is not a distribution parameter of this sweep (the path of a [[sweep.parameter]] entry) (did you "
                  "mean 'model.support_A.k_r_y'?)"},
        BadCopula{"not_swept", mc("parameters = [\"model.support_B.k_r_y\", \"load.end_N\"]\n" + kMatrix), 16, 40,
                  "sweep.copula.parameters", "\"load.end_N\"", "is not a distribution parameter of this sweep"},
        BadCopula{"tied_key", mc("parameters = [\"model.support_B.k_r_y\", \"model.support_A.k_r_z\"]\n" + kMatrix),
                  16, 40, "sweep.copula.parameters", "\"model.support_A.k_r_z\"",
                  "is tied to model.support_A.k_r_y (tie = [...]); name the parameter's path"},
        BadCopula{"listed_twice",
                  mc("parameters = [\"model.support_B.k_r_y\", \"model.support_B.k_r_y\"]\n" + kMatrix), 16, 40,
                  "sweep.copula.parameters", "\"model.support_B.k_r_y\"", "is listed twice"},
        BadCopula{"one_parameter", mc("parameters = [\"model.support_B.k_r_y\"]\nrank_correlation = [[1.0]]\n"), 16,
                  14, "sweep.copula.parameters", "[\"model.support_B.k_r_y\"]", "names 1 parameter(s); a copula "
                  "couples at least 2"},
        BadCopula{"parameters_not_strings", mc("parameters = [1, 2]\n" + kMatrix), 16, 15, "sweep.copula.parameters",
                  "1", "must contain sweep parameter paths"},
        BadCopula{"parameters_missing", mc(kMatrix), 15, 1, "sweep.copula.parameters", "", "is missing"},
        BadCopula{"matrix_missing", mc(kNames), 15, 1, "sweep.copula.rank_correlation", "",
                  "is missing: the 2 x 2 matrix of Spearman rank correlations"},
        BadCopula{"unknown_key", mc(kNames + kMatrix + "rank_corelation = 1\n"), 18, 1,
                  "sweep.copula.rank_corelation", "1", "did you mean 'rank_correlation'"},
        BadCopula{"not_a_table", "[sweep]\nmethod = \"monte_carlo\"\nsamples = 3\ncopula = 4\n"
                                 "[[sweep.parameter]]\npath = \"imperfection.force_N\"\ntolerance = \"± 5 %\"\n",
                  4, 10, "sweep.copula", "4", "must be a table"},
        BadCopula{"grid", "[sweep]\nmethod = \"grid\"\n[[sweep.parameter]]\npath = \"imperfection.force_N\"\n"
                          "values = [1.0, 2.0]\n[sweep.copula]\n" + kNames + kMatrix,
                  6, 1, "sweep.copula", "", "method = \"grid\" takes its parameters' values as listed"},
        BadCopula{"single", "[sweep]\n[sweep.copula]\n" + kNames + kMatrix, 2, 1, "sweep.copula", "",
                  "method = \"single\" has no sweep parameters"}),
    [](const auto& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace buckle::study
