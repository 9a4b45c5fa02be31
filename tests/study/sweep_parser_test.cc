// Tests of engine/study/sweep_parser: tolerance strings, grids (values, linspace, logspace),
// distributions resolved against the study's nominal values, and bad [sweep] input reported as
// StudyFileError with file, line:column, key and value (what tie and applies_to change in a
// sample: tests/evaluation/sample_evaluation_test.cc).

#include "engine/study/study_parser.h"
#include "engine/study/sweep_parser.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "engine/study/study_definition.h"

namespace buckle::study {
namespace {

// ---- parse_tolerance -------------------------------------------------------------------------

TEST(ParseTolerance, AcceptsTheDocumentedForms) {
  const struct {
    const char* text;
    double value;
    bool percent;
  } good[] = {
      {"± 5 %", 5, true},         {"±5%", 5, true},           {"+-5%", 5, true},
      {"+- 5 %", 5, true},        {"+/- 0.3", 0.3, false},    {"+/-0.3", 0.3, false},
      {"nominal ± 2 %", 2, true}, {"nominal +- 1e-3", 1e-3, false}, {"  ± 10 %  ", 10, true},
      {"± 0.5 %", 0.5, true},     {"± 0", 0, false},
  };
  for (const auto& g : good) {
    Tolerance t;
    t.value = -99;
    ASSERT_TRUE(parse_tolerance(g.text, t)) << g.text;
    EXPECT_EQ(t.value, g.value) << g.text;  // strtod of the same digits: exact
    EXPECT_EQ(t.percent, g.percent) << g.text;
  }
}

TEST(ParseTolerance, RefusesMalformedText) {
  for (const char* bad : {"", "5 %", "5", "±", "± %", "± five %", "± 5 %%", "± 5 % more", "± 5 percent",
                          "+ 5 %", "- 5 %", "nominal", "nominal 5 %", "± nan", "± inf %", "±± 5 %",
                          "~ 5 %", "± 5 N"}) {
    Tolerance t;
    EXPECT_FALSE(parse_tolerance(bad, t)) << "'" << bad << "'";
  }
}

// ---- grids and distributions resolved against the nominal study --------------------------------

StudyDefinition parse(const std::string& text) { return parse_study_text(text, "s.toml"); }

TEST(SweepParser, GridValuesLinspaceAndLogspace) {
  const StudyDefinition s = parse(
      "[sweep]\nmethod = \"grid\"\n"
      "[[sweep.parameter]]\npath = \"imperfection.force_N\"\nvalues = [0.5, 1, 2]\n"
      "[[sweep.parameter]]\npath = \"imperfection.angle_deg\"\nlinspace = [0.0, 315.0, 8]\n"
      "[[sweep.parameter]]\npath = \"controller.q.q1_y\"\nlogspace = [1e10, 1e14, 5]\n");
  ASSERT_EQ(s.sweep.method, SweepMethod::grid);
  ASSERT_EQ(s.sweep.parameters.size(), 3u);
  EXPECT_EQ(s.sweep.parameters[0].values, (std::vector<double>{0.5, 1, 2}));
  EXPECT_EQ(s.sweep.parameters[0].unit, "N");
  const std::vector<double>& lin = s.sweep.parameters[1].values;
  ASSERT_EQ(lin.size(), 8u);
  for (int i = 0; i < 8; ++i) EXPECT_NEAR(lin[i], 45.0 * i, 1e-13 * 315) << i;  // start + t (stop - start)
  EXPECT_EQ(lin.front(), 0.0);
  EXPECT_EQ(lin.back(), 315.0);
  const std::vector<double>& lg = s.sweep.parameters[2].values;
  ASSERT_EQ(lg.size(), 5u);
  // exp(log(start) + t (log(stop) - log(start))): a few ulp of exp/log, times the exponent
  // ~32: 1e-13 relative.
  for (int i = 0; i < 5; ++i) EXPECT_NEAR(lg[i], std::pow(10.0, 10 + i), 1e-13 * std::pow(10.0, 10 + i)) << i;
  EXPECT_EQ(s.sweep.sample_count(), 3 * 8 * 5);
  // Beyond the limit the count saturates one above it instead of overflowing.
  SweepDefinition big = s.sweep;
  for (auto& p : big.parameters) p.values.resize(65536);
  big.parameters.push_back(big.parameters.front());
  EXPECT_EQ(big.sample_count(), SweepDefinition::kMaxSamples + 1);
}

TEST(SweepParser, DistributionsAroundTheNominal) {
  const StudyDefinition s = parse(
      "[model.support_B]\nk_r_z = 200.0\n"
      "[sweep]\nmethod = \"monte_carlo\"\nsamples = 10\n"
      "[[sweep.parameter]]\npath = \"model.support_B.k_r_z\"\ntolerance = \"± 5 %\"\n"  // uniform default
      "[[sweep.parameter]]\npath = \"model.support_A.k_r_y\"\ndistribution = \"uniform\"\n"
      "tolerance = \"+/- 0.3\"\n"
      "[[sweep.parameter]]\npath = \"imperfection.force_N\"\ndistribution = \"uniform\"\n"
      "tolerance = \"nominal ± 10 %\"\nnominal = 3.0\n"
      "[[sweep.parameter]]\npath = \"model.support_A.k_p_y\"\ndistribution = \"normal\"\nstd = 1e5\n"
      "[[sweep.parameter]]\npath = \"model.support_A.k_l_y\"\ndistribution = \"truncated_normal\"\n"
      "relative_std = 0.1\nlow = 27e6\n"
      "[[sweep.parameter]]\npath = \"imperfection.angle_deg\"\ndistribution = \"uniform\"\n"
      "low = 0.0\nhigh = 360\n"
      "[[sweep.parameter]]\npath = \"model.support_B.k_l_y\"\ndistribution = \"lognormal\"\n"
      "relative_std = 0.5\n");
  const auto& p = s.sweep.parameters;
  ASSERT_EQ(p.size(), 7u);
  // ± 5 % of the FILE's value (200), not of the paper default: 190 .. 210 (1e-13: two roundings).
  EXPECT_EQ(p[0].distribution.kind, Distribution::uniform);
  EXPECT_NEAR(p[0].distribution.low, 190.0, 1e-13 * 200);
  EXPECT_NEAR(p[0].distribution.high, 210.0, 1e-13 * 200);
  EXPECT_EQ(p[0].nominal, 200.0);
  EXPECT_NEAR(p[1].distribution.low, 192.1, 1e-13 * 192);  // absolute ± 0.3 in N m/rad
  EXPECT_NEAR(p[1].distribution.high, 192.7, 1e-13 * 192);
  EXPECT_NEAR(p[2].distribution.low, 2.7, 1e-13 * 3);      // nominal = 3.0 overrides the study's 2 N
  EXPECT_NEAR(p[2].distribution.high, 3.3, 1e-13 * 3);
  EXPECT_EQ(p[3].distribution.kind, Distribution::normal);
  EXPECT_EQ(p[3].distribution.mean, 22e6);
  EXPECT_EQ(p[3].distribution.std, 1e5);
  EXPECT_EQ(p[4].distribution.kind, Distribution::truncated_normal);
  EXPECT_EQ(p[4].distribution.mean, 30e6);
  EXPECT_NEAR(p[4].distribution.std, 3e6, 1e-13 * 3e6);
  EXPECT_EQ(p[4].distribution.low, 27e6);
  EXPECT_EQ(p[4].distribution.high, INFINITY);  // one-sided truncation
  EXPECT_EQ(p[5].distribution.low, 0.0);
  EXPECT_EQ(p[5].distribution.high, 360.0);
  // Lognormal from mean 30e6 and relative std 0.5 (closed form, 1e-13 relative).
  EXPECT_NEAR(p[6].distribution.sigma_ln, std::sqrt(std::log(1.25)), 1e-13);
  EXPECT_NEAR(p[6].distribution.median, 30e6 / std::sqrt(1.25), 1e-13 * 30e6);
  EXPECT_NEAR(distribution_mean(p[6].distribution), 30e6, 1e-13 * 30e6);
  EXPECT_NEAR(distribution_std(p[6].distribution), 15e6, 1e-13 * 15e6);
  // Descriptions for --dry-run name the range.
  EXPECT_NE(p[0].description.find("190 .. 210"), std::string::npos) << p[0].description;
}

// ---- bad [sweep] input -------------------------------------------------------------------------

struct BadSweep {
  const char* name;
  std::string text;
  int line, column;
  const char* key;
  const char* value;  // "" where the error is about a table
  const char* reason_fragment;
};

void PrintTo(const BadSweep& b, std::ostream* os) { *os << b.name; }

class BadSweepText : public ::testing::TestWithParam<BadSweep> {};

TEST_P(BadSweepText, IsReportedWithPositionKeyValueAndReason) {
  const BadSweep& b = GetParam();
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
    const std::string where = "t.toml:" + std::to_string(b.line) + ":" + std::to_string(b.column) + ": ";
    EXPECT_EQ(std::string(e.what()).rfind(where, 0), 0u) << e.what();
  }
}

// A sobol_sequence sweep is parsed like a monte_carlo one: samples and per-parameter distributions.
TEST(SweepParser, SobolSequenceTakesSamplesAndDistributions) {
  const StudyDefinition s = parse(
      "[sweep]\nmethod = \"sobol_sequence\"\nsamples = 64\n"
      "[[sweep.parameter]]\npath = \"imperfection.force_N\"\ndistribution = \"uniform\"\nlow = 1.0\nhigh = 3.0\n"
      "[[sweep.parameter]]\npath = \"model.support_A.k_p_y\"\ndistribution = \"normal\"\nstd = 1e5\n");
  EXPECT_EQ(s.sweep.method, SweepMethod::sobol_sequence);
  EXPECT_STREQ(to_string(s.sweep.method), "sobol_sequence");
  EXPECT_EQ(s.sweep.sample_count(), 64);
  ASSERT_EQ(s.sweep.parameters.size(), 2u);
  EXPECT_EQ(s.sweep.parameters[0].distribution.kind, Distribution::uniform);
  EXPECT_EQ(s.sweep.parameters[0].distribution.low, 1.0);
  EXPECT_EQ(s.sweep.parameters[0].distribution.high, 3.0);
  EXPECT_EQ(s.sweep.parameters[1].distribution.kind, Distribution::normal);
  EXPECT_EQ(s.sweep.parameters[1].distribution.std, 1e5);
}

// A sobol sweep: samples is the base size N, the plan N (P + 2) rows; distributions as for
// monte_carlo; bootstrap defaults to 1000 and may be set (0: no intervals).
TEST(SweepParser, SobolTakesABaseSizeDistributionsAndBootstrap) {
  const StudyDefinition s = parse(
      "[sweep]\nmethod = \"sobol\"\nsamples = 64\nbootstrap = 0\n"
      "[[sweep.parameter]]\npath = \"imperfection.force_N\"\ndistribution = \"uniform\"\nlow = 1.0\nhigh = 3.0\n"
      "[[sweep.parameter]]\npath = \"model.support_A.k_p_y\"\ndistribution = \"normal\"\nstd = 1e5\n");
  EXPECT_EQ(s.sweep.method, SweepMethod::sobol);
  EXPECT_STREQ(to_string(s.sweep.method), "sobol");
  EXPECT_EQ(s.sweep.samples, 64);
  EXPECT_EQ(s.sweep.sample_count(), 64 * 4);
  EXPECT_EQ(s.sweep.bootstrap, 0);
  ASSERT_EQ(s.sweep.parameters.size(), 2u);
  EXPECT_EQ(s.sweep.parameters[1].distribution.kind, Distribution::normal);
  const StudyDefinition d = parse(
      "[sweep]\nmethod = \"sobol\"\nsamples = 2\n"
      "[[sweep.parameter]]\npath = \"imperfection.force_N\"\ntolerance = \"± 5 %\"\n");
  EXPECT_EQ(d.sweep.bootstrap, 1000);
  EXPECT_EQ(d.sweep.sample_count(), 6);
}

// A nested sweep: [[sweep.outer]] grid entries (values | linspace | logspace, tie, applies_to)
// in SweepDefinition::outer, [[sweep.parameter]] distributions as for monte_carlo, samples = the
// inner samples per outer point; columns() = outer, then inner.
TEST(SweepParser, NestedTakesAnOuterGridAndInnerDistributions) {
  const StudyDefinition s = parse(
      "[sweep]\nmethod = \"nested\"\nsamples = 7\n"
      "[[sweep.outer]]\npath = \"controller.highpass_cutoff_Hz\"\nvalues = [100.0, 200.0, 300.0]\n"
      "[[sweep.outer]]\npath = \"model.support_A.k_r_y\"\nlinspace = [150.0, 250.0, 2]\n"
      "tie = [\"model.support_B.k_r_y\"]\napplies_to = \"both\"\n"
      "[[sweep.parameter]]\npath = \"model.support_A.k_l_y\"\ntolerance = \"± 10 %\"\n"
      "[[sweep.parameter]]\npath = \"imperfection.force_N\"\ndistribution = \"normal\"\nstd = 0.1\n");
  EXPECT_EQ(s.sweep.method, SweepMethod::nested);
  EXPECT_STREQ(to_string(s.sweep.method), "nested");
  EXPECT_EQ(s.sweep.samples, 7);
  EXPECT_EQ(s.sweep.sample_count(), 7 * 3 * 2);
  ASSERT_EQ(s.sweep.outer.size(), 2u);
  EXPECT_EQ(s.sweep.outer[0].path, "controller.highpass_cutoff_Hz");
  EXPECT_EQ(s.sweep.outer[0].values, (std::vector<double>{100.0, 200.0, 300.0}));
  EXPECT_EQ(s.sweep.outer[0].unit, "Hz");
  EXPECT_EQ(s.sweep.outer[1].values, (std::vector<double>{150.0, 250.0}));
  EXPECT_EQ(s.sweep.outer[1].tied, (std::vector<std::string>{"model.support_B.k_r_y"}));
  EXPECT_EQ(s.sweep.outer[1].applies_to, AppliesTo::both);
  ASSERT_EQ(s.sweep.parameters.size(), 2u);
  EXPECT_EQ(s.sweep.parameters[0].distribution.kind, Distribution::uniform);
  EXPECT_EQ(s.sweep.parameters[1].distribution.kind, Distribution::normal);
  EXPECT_EQ(s.sweep.parameters[1].distribution.std, 0.1);
  const std::vector<SweepParameter> c = s.sweep.columns();
  ASSERT_EQ(c.size(), 4u);
  EXPECT_EQ(c[0].path, "controller.highpass_cutoff_Hz");
  EXPECT_EQ(c[1].path, "model.support_A.k_r_y");
  EXPECT_EQ(c[2].path, "model.support_A.k_l_y");
  EXPECT_EQ(c[3].path, "imperfection.force_N");
}

// kMaxSobolDimensions + 1 entries (the count is checked before the entries are read).
std::string too_wide_sobol() {
  std::string t = "[sweep]\nmethod = \"sobol_sequence\"\nsamples = 4\n";
  for (long long j = 0; j <= SweepDefinition::kMaxSobolDimensions; ++j)
    t += "[[sweep.parameter]]\npath = \"imperfection.force_N\"\n";
  return t;
}

const std::string kSobol = "[sweep]\nmethod = \"sobol_sequence\"\nsamples = 10\n[[sweep.parameter]]\n";  // entry at line 4

const std::string kMc = "[sweep]\nmethod = \"monte_carlo\"\nsamples = 10\n[[sweep.parameter]]\n";  // entry at line 4
// A nested sweep with one inner entry (lines 1-5); what follows starts at line 6.
const std::string kNested =
    "[sweep]\nmethod = \"nested\"\nsamples = 10\n[[sweep.parameter]]\npath = \"imperfection.force_N\"\n"
    "tolerance = \"± 5 %\"\n";
const std::string kGrid = "[sweep]\nmethod = \"grid\"\n[[sweep.parameter]]\n";                     // entry at line 3

INSTANTIATE_TEST_SUITE_P(
    Cases, BadSweepText,
    ::testing::Values(
        BadSweep{"unknown_path", kGrid + "path = \"model.support_A.k_r_yy\"\nvalues = [1.0]\n", 4, 8,
                 "sweep.parameter[0].path", "\"model.support_A.k_r_yy\"", "did you mean 'model.support_A.k_r_y'"},
        BadSweep{"not_numeric", kGrid + "path = \"controller.kind\"\nvalues = [1.0]\n", 4, 8,
                 "sweep.parameter[0].path", "\"controller.kind\"", "not a numeric key"},
        BadSweep{"study_key", kGrid + "path = \"study.seed\"\nvalues = [1.0]\n", 4, 8, "sweep.parameter[0].path",
                 "\"study.seed\"", "cannot be swept"},
        BadSweep{"missing_path", kGrid + "values = [1.0]\n", 3, 1, "sweep.parameter[0]", "", "needs `path"},
        BadSweep{"grid_without_values", kGrid + "path = \"imperfection.force_N\"\n", 3, 1, "sweep.parameter[0]",
                 "", "exactly one of values, linspace, logspace"},
        BadSweep{"grid_two_kinds", kGrid + "path = \"imperfection.force_N\"\nvalues = [1.0]\nlinspace = [1, 2, 3]\n",
                 3, 1, "sweep.parameter[0]", "", "exactly one of"},
        BadSweep{"grid_empty_values", kGrid + "path = \"imperfection.force_N\"\nvalues = []\n", 3, 1,
                 "sweep.parameter[0]", "", "exactly one of"},
        BadSweep{"linspace_count", kGrid + "path = \"imperfection.force_N\"\nlinspace = [1, 2, 2.5]\n", 5, 12,
                 "sweep.parameter[0].linspace", "[1, 2, 2.5]", "integer count >= 1"},
        BadSweep{"logspace_count_huge", kGrid + "path = \"imperfection.force_N\"\nlogspace = [1, 2, 5e14]\n", 5, 12,
                 "sweep.parameter[0].logspace", "[1, 2, 5e+14]", "above the limit of 10000000 grid points"},
        BadSweep{"logspace_negative", kGrid + "path = \"imperfection.force_N\"\nlogspace = [-1, 2, 3]\n", 5, 12,
                 "sweep.parameter[0].logspace", "[-1, 2, 3]", "must be > 0"},
        BadSweep{"distribution_in_grid", kGrid + "path = \"imperfection.force_N\"\ndistribution = \"normal\"\n", 5, 16,
                 "sweep.parameter[0].distribution", "\"normal\"", "belongs to monte_carlo"},
        BadSweep{"values_in_mc", kMc + "path = \"imperfection.force_N\"\nvalues = [1.0]\n", 6, 10,
                 "sweep.parameter[0].values", "[1]", "belongs to grid"},
        BadSweep{"uniform_inverted", kMc + "path = \"imperfection.force_N\"\nlow = 3.0\nhigh = 1.0\n", 4, 1,
                 "sweep.parameter[0]", "", "low = 3 > high = 1"},
        BadSweep{"uniform_without_range", kMc + "path = \"imperfection.force_N\"\n", 4, 1, "sweep.parameter[0]", "",
                 "tolerance = "},
        BadSweep{"bad_tolerance", kMc + "path = \"imperfection.force_N\"\ntolerance = \"5 %\"\n", 6, 13,
                 "sweep.parameter[0].tolerance", "\"5 %\"", "must read like"},
        BadSweep{"negative_tolerance", kMc + "path = \"imperfection.force_N\"\ntolerance = \"± -5 %\"\n", 6, 13,
                 "sweep.parameter[0].tolerance", "\"± -5 %\"", "must be >= 0"},
        BadSweep{"negative_std", kMc + "path = \"imperfection.force_N\"\ndistribution = \"normal\"\nstd = -0.1\n", 7,
                 7, "sweep.parameter[0].std", "-0.1", "must be >= 0"},
        BadSweep{"negative_relative_std",
                 kMc + "path = \"imperfection.force_N\"\ndistribution = \"normal\"\nrelative_std = -0.1\n", 7, 16,
                 "sweep.parameter[0].relative_std", "-0.1", "must be >= 0"},
        BadSweep{"std_and_relative_std",
                 kMc + "path = \"imperfection.force_N\"\ndistribution = \"normal\"\nstd = 1.0\nrelative_std = 0.1\n",
                 8, 16, "sweep.parameter[0].relative_std", "0.1", "not both"},
        BadSweep{"normal_without_std", kMc + "path = \"imperfection.force_N\"\ndistribution = \"normal\"\n", 4, 1,
                 "sweep.parameter[0]", "", "needs std or relative_std"},
        BadSweep{"truncation_without_bounds",
                 kMc + "path = \"imperfection.force_N\"\ndistribution = \"truncated_normal\"\nstd = 0.1\n", 4, 1,
                 "sweep.parameter[0]", "", "needs low and/or high"},
        BadSweep{"truncation_inverted",
                 kMc + "path = \"imperfection.force_N\"\ndistribution = \"truncated_normal\"\nstd = 0.1\n"
                       "low = 3.0\nhigh = 2.0\n",
                 4, 1, "sweep.parameter[0]", "", "bounds inverted"},
        BadSweep{"truncation_without_mass",  // 2 N +- 0.1 N truncated to [4, 5]: 20 std away
                 kMc + "path = \"imperfection.force_N\"\ndistribution = \"truncated_normal\"\nstd = 0.1\n"
                       "low = 4.0\nhigh = 5.0\n",
                 4, 1, "sweep.parameter[0]", "", "no probability mass"},
        BadSweep{"truncation_with_zero_std",
                 kMc + "path = \"imperfection.force_N\"\ndistribution = \"truncated_normal\"\nstd = 0.0\nlow = 1.0\n",
                 4, 1, "sweep.parameter[0]", "", "std > 0"},
        BadSweep{"lognormal_zero_nominal",
                 kMc + "path = \"imperfection.angle_deg\"\ndistribution = \"lognormal\"\nrelative_std = 0.1\n"
                       "nominal = 0.0\n",
                 4, 1, "sweep.parameter[0]", "", "positive nominal"},
        BadSweep{"lognormal_negative_mean",
                 kMc + "path = \"imperfection.angle_deg\"\ndistribution = \"lognormal\"\nstd = 0.1\nmean = -3.0\n",
                 4, 1, "sweep.parameter[0]", "", "positive nominal"},
        BadSweep{"distribution_typo", kMc + "path = \"imperfection.force_N\"\ndistribution = \"normall\"\n", 6, 16,
                 "sweep.parameter[0].distribution", "\"normall\"", "did you mean 'normal'"},
        BadSweep{"zero_samples", "[sweep]\nmethod = \"monte_carlo\"\nsamples = 0\n", 3, 11, "sweep.samples", "0",
                 "must be >= 1"},
        BadSweep{"too_many_samples", "[sweep]\nmethod = \"monte_carlo\"\nsamples = 10000001\n", 3, 11,
                 "sweep.samples", "10000001", "above the limit of 10000000"},
        BadSweep{"samples_not_integer", "[sweep]\nmethod = \"monte_carlo\"\nsamples = 10.5\n", 3, 11, "sweep.samples",
                 "10.5", "must be an integer"},
        BadSweep{"mc_without_samples",
                 "[sweep]\nmethod = \"monte_carlo\"\n[[sweep.parameter]]\npath = \"imperfection.force_N\"\n"
                 "tolerance = \"± 5 %\"\n",
                 1, 1, "sweep.samples", "", "need samples"},
        BadSweep{"sobol_too_many_samples", "[sweep]\nmethod = \"sobol_sequence\"\nsamples = 10000001\n", 3, 11,
                 "sweep.samples", "10000001", "above the limit of 10000000"},
        BadSweep{"sobol_without_samples",
                 "[sweep]\nmethod = \"sobol_sequence\"\n[[sweep.parameter]]\npath = \"imperfection.force_N\"\n",
                 1, 1, "sweep.samples", "", "sobol_sequence and sobol sweeps need samples"},
        BadSweep{"sobol_too_many_dimensions", too_wide_sobol(), 4, 1, "sweep.parameter", "",
                 "has 3668 entries; a sobol_sequence sweep takes at most 3667"},
        BadSweep{"sobol_with_grid_values", kSobol + "path = \"imperfection.force_N\"\nvalues = [1.0]\n", 6, 10,
                 "sweep.parameter[0].values", "[1]", "belongs to grid sweeps; monte_carlo / latin_hypercube / sobol_sequence"},
        BadSweep{"sobol_typo", "[sweep]\nmethod = \"sobol_sequense\"\n", 2, 10, "sweep.method", "\"sobol_sequense\"",
                 "did you mean 'sobol_sequence'"},
        BadSweep{"samples_in_grid", "[sweep]\nmethod = \"grid\"\nsamples = 4\n", 3, 11, "sweep.samples", "4",
                 "monte_carlo, latin_hypercube, sobol_sequence and sobol only"},
        BadSweep{"grid_without_parameters", "[sweep]\nmethod = \"grid\"\n", 1, 1, "sweep", "",
                 "without [[sweep.parameter]]"},
        BadSweep{"method_typo", "[sweep]\nmethod = \"gird\"\n", 2, 10, "sweep.method", "\"gird\"",
                 "did you mean 'grid'"},
        BadSweep{"varied_twice",
                 kGrid + "path = \"imperfection.force_N\"\nvalues = [1.0]\n[[sweep.parameter]]\n"
                         "path = \"load.end_N\"\nvalues = [4000.0]\ntie = [\"imperfection.force_N\"]\n",
                 6, 1, "sweep.parameter", "\"imperfection.force_N\"", "varied twice"},
        BadSweep{"tie_unit_mismatch",
                 kGrid + "path = \"model.support_A.k_r_y\"\nvalues = [1.0]\ntie = [\"model.support_A.k_l_y\"]\n", 6, 8,
                 "sweep.parameter[0].tie", "\"model.support_A.k_l_y\"", "has unit N/m"},
        BadSweep{"tie_unknown",
                 kGrid + "path = \"model.support_A.k_r_y\"\nvalues = [1.0]\ntie = [\"model.support_A.k_r_q\"]\n", 6,
                 8, "sweep.parameter[0].tie", "\"model.support_A.k_r_q\"", "unknown study key"},
        BadSweep{"applies_to_outside_model",
                 kGrid + "path = \"imperfection.force_N\"\nvalues = [1.0]\napplies_to = \"both\"\n", 6, 14,
                 "sweep.parameter[0].applies_to", "\"both\"", "only model.* keys"},
        BadSweep{"applies_to_bad", kGrid + "path = \"model.support_A.k_r_y\"\nvalues = [1.0]\napplies_to = \"all\"\n",
                 6, 14, "sweep.parameter[0].applies_to", "\"all\"", "truth, design, both"},
        BadSweep{"unknown_parameter_key", kGrid + "path = \"imperfection.force_N\"\nvalues = [1.0]\nvalue = 3\n", 6,
                 1, "sweep.parameter[0].value", "3", "did you mean 'values'"},
        BadSweep{"grid_above_limit",
                 kGrid + "path = \"imperfection.force_N\"\nlinspace = [1, 2, 1000]\n[[sweep.parameter]]\n"
                         "path = \"imperfection.angle_deg\"\nlinspace = [0, 1, 1000]\n[[sweep.parameter]]\n"
                         "path = \"load.end_N\"\nlinspace = [4000, 5000, 11]\n",
                 1, 1, "sweep", "", "above the limit of 10000000"},
        // 65536^4 = 2^64 wraps to 0 in 64-bit arithmetic ("0 samples"), 2097152^3 = 2^63 to
        // a negative count: the product is checked, not computed.
        // A value outside its key's range is refused at the grid entry, not per sample.
        BadSweep{"grid_value_out_of_range",
                 kGrid + "path = \"model.support_A.k_l_y\"\nvalues = [-10, 0, 100]\n", 5, 10,
                 "sweep.parameter[0].values", "[-10, 0, 100]",
                 "holds -10, which the study refuses: model.support_A.k_l_y = -10: must be >= 0"},
        BadSweep{"grid_tied_value_out_of_range",
                 kGrid + "path = \"model.support_A.k_r_y\"\nlinspace = [-100, 100, 3]\n"
                         "tie = [\"model.support_B.k_r_y\"]\n", 5, 12,
                 "sweep.parameter[0].linspace", "[-100, 100, 3]", "holds -100"},
        // Beyond 1000 values the extremes are checked (the checks on one value are intervals),
        // and integrality of each value of an integer key.
        BadSweep{"long_grid_extreme_out_of_range",
                 kGrid + "path = \"model.support_A.k_l_y\"\nlinspace = [1e6, -10, 2001]\n", 5, 12,
                 "sweep.parameter[0].linspace", "[1e+06, -10, 2001]", "holds -10, which the study refuses"},
        BadSweep{"long_grid_of_an_integer_key",
                 kGrid + "path = \"model.nodes\"\nlinspace = [7, 1007, 2001]\n", 5, 12,
                 "sweep.parameter[0].linspace", "[7, 1007, 2001]", "holds 7.5, not an integer (model.nodes)"},
        BadSweep{"grid_product_beyond_64_bits",
                 kGrid + "path = \"imperfection.force_N\"\nlinspace = [1, 2, 65536]\n[[sweep.parameter]]\n"
                         "path = \"imperfection.angle_deg\"\nlinspace = [0, 1, 65536]\n[[sweep.parameter]]\n"
                         "path = \"load.end_N\"\nlinspace = [4000, 5000, 65536]\n[[sweep.parameter]]\n"
                         "path = \"load.start_N\"\nlinspace = [0, 10, 65536]\n",
                 1, 1, "sweep", "", "the grid has 65536 x 65536 x 65536 x 65536 points, above the limit of 10000000"},
        BadSweep{"grid_product_at_2_to_63",
                 kGrid + "path = \"imperfection.force_N\"\nlinspace = [1, 2, 2097152]\n[[sweep.parameter]]\n"
                         "path = \"imperfection.angle_deg\"\nlinspace = [0, 1, 2097152]\n[[sweep.parameter]]\n"
                         "path = \"load.end_N\"\nlinspace = [4000, 5000, 2097152]\n",
                 1, 1, "sweep", "", "above the limit of 10000000"},
        // nested: [[sweep.outer]] grid entries and [[sweep.parameter]] distributions
        BadSweep{"nested_outer_also_inner",
                 kNested + "[[sweep.outer]]\npath = \"imperfection.force_N\"\nvalues = [1.0, 2.0]\n", 7, 1,
                 "sweep.outer", "\"imperfection.force_N\"", "is also an inner [[sweep.parameter]] key"},
        BadSweep{"nested_outer_tied_to_inner",
                 kNested + "[[sweep.outer]]\npath = \"load.end_N\"\nvalues = [4000.0]\n"
                           "tie = [\"imperfection.force_N\"]\n",
                 7, 1, "sweep.outer", "\"imperfection.force_N\"", "is also an inner [[sweep.parameter]] key"},
        BadSweep{"nested_outer_is_an_inner_tie",
                 "[sweep]\nmethod = \"nested\"\nsamples = 10\n[[sweep.parameter]]\npath = \"model.support_A.k_r_y\"\n"
                 "tolerance = \"± 5 %\"\ntie = [\"model.support_B.k_r_y\"]\n"
                 "[[sweep.outer]]\npath = \"model.support_B.k_r_y\"\nvalues = [150.0]\n",
                 8, 1, "sweep.outer", "\"model.support_B.k_r_y\"", "is also an inner [[sweep.parameter]] key"},
        BadSweep{"nested_outer_twice",
                 kNested + "[[sweep.outer]]\npath = \"load.end_N\"\nvalues = [4000.0]\n"
                           "[[sweep.outer]]\npath = \"load.end_N\"\nvalues = [4500.0]\n",
                 10, 1, "sweep.outer", "\"load.end_N\"", "varied twice"},
        BadSweep{"nested_without_outer", kNested, 1, 1, "sweep.outer", "", "needs [[sweep.outer]] entries"},
        BadSweep{"nested_without_inner",
                 "[sweep]\nmethod = \"nested\"\nsamples = 10\n[[sweep.outer]]\npath = \"load.end_N\"\n"
                 "values = [4000.0]\n",
                 1, 1, "sweep", "", "nested sweep without [[sweep.parameter]] entries"},
        BadSweep{"nested_without_samples",
                 "[sweep]\nmethod = \"nested\"\n[[sweep.outer]]\npath = \"load.end_N\"\nvalues = [4000.0]\n",
                 1, 1, "sweep.samples", "", "nested sweeps need samples"},
        BadSweep{"outer_on_monte_carlo",
                 kMc + "path = \"imperfection.force_N\"\ntolerance = \"± 5 %\"\n"
                       "[[sweep.outer]]\npath = \"load.end_N\"\nvalues = [4000.0]\n",
                 7, 1, "sweep.outer", "[{table}]",
                 "belongs to nested sweeps (method = \"nested\"), not to monte_carlo sweeps"},
        BadSweep{"nested_outer_with_distribution",
                 kNested + "[[sweep.outer]]\npath = \"load.end_N\"\ndistribution = \"normal\"\n", 9, 16,
                 "sweep.outer[0].distribution", "\"normal\"", "a grid takes values, linspace or logspace"},
        BadSweep{"nested_outer_without_values", kNested + "[[sweep.outer]]\npath = \"load.end_N\"\n", 7, 1,
                 "sweep.outer[0]", "", "exactly one of values, linspace, logspace"},
        BadSweep{"nested_outer_value_out_of_range",
                 kNested + "[[sweep.outer]]\npath = \"controller.highpass_cutoff_Hz\"\nvalues = [100.0, -5.0]\n", 9, 10,
                 "sweep.outer[0].values", "[100, -5]", "holds -5, which the study refuses"},
        BadSweep{"nested_outer_linspace_huge",
                 kNested + "[[sweep.outer]]\npath = \"load.end_N\"\nlinspace = [4000, 5000, 5e14]\n", 9, 12,
                 "sweep.outer[0].linspace", "[4000, 5000, 5e+14]", "above the limit of 10000000 grid points"},
        BadSweep{"nested_plan_above_limit",
                 "[sweep]\nmethod = \"nested\"\nsamples = 100000\n[[sweep.parameter]]\npath = \"imperfection.force_N\"\n"
                 "tolerance = \"± 5 %\"\n[[sweep.outer]]\npath = \"load.end_N\"\nlinspace = [4000, 5000, 101]\n",
                 1, 1, "sweep", "", "the nested design has 101 outer points x 100000 inner samples, above the limit"},
        BadSweep{"nested_outer_unknown_key",
                 kNested + "[[sweep.outer]]\npath = \"controller.highpass_cutof_Hz\"\nvalues = [100.0]\n", 8, 8,
                 "sweep.outer[0].path", "\"controller.highpass_cutof_Hz\"", "did you mean 'controller.highpass_cutoff_Hz'"}),
    [](const auto& info) { return std::string(info.param.name); });

// ---- method = "morris" ------------------------------------------------------------------------

// samples = r trajectories, levels = p (default 4), bootstrap (default 1000); the parameters
// take distributions as for monte_carlo; the plan has r (P + 1) samples.
TEST(SweepParser, MorrisTakesTrajectoriesLevelsBootstrapAndDistributions) {
  const StudyDefinition s = parse(
      "[sweep]\nmethod = \"morris\"\nsamples = 7\nlevels = 6\nbootstrap = 250\n"
      "[[sweep.parameter]]\npath = \"imperfection.force_N\"\ndistribution = \"uniform\"\nlow = 1.0\nhigh = 3.0\n"
      "[[sweep.parameter]]\npath = \"model.support_A.k_p_y\"\ndistribution = \"normal\"\nstd = 1e5\n");
  EXPECT_EQ(s.sweep.method, SweepMethod::morris);
  EXPECT_STREQ(to_string(s.sweep.method), "morris");
  EXPECT_EQ(s.sweep.samples, 7);
  EXPECT_EQ(s.sweep.morris_levels, 6);
  EXPECT_EQ(s.sweep.bootstrap, 250);
  EXPECT_EQ(s.sweep.sample_count(), 7 * 3);
  ASSERT_EQ(s.sweep.parameters.size(), 2u);
  EXPECT_EQ(s.sweep.parameters[0].distribution.kind, Distribution::uniform);
  EXPECT_EQ(s.sweep.parameters[1].distribution.kind, Distribution::normal);
  const StudyDefinition d = parse(
      "[sweep]\nmethod = \"morris\"\nsamples = 2\n[[sweep.parameter]]\npath = \"imperfection.force_N\"\n"
      "tolerance = \"± 5 %\"\n");
  EXPECT_EQ(d.sweep.morris_levels, 4);
  EXPECT_EQ(d.sweep.bootstrap, 1000);
  const StudyDefinition none = parse(
      "[sweep]\nmethod = \"morris\"\nsamples = 2\nbootstrap = 0\n[[sweep.parameter]]\npath = \"imperfection.force_N\"\n"
      "tolerance = \"± 5 %\"\n");
  EXPECT_EQ(none.sweep.bootstrap, 0);
}

const std::string kMorrisEntry = "[[sweep.parameter]]\npath = \"imperfection.force_N\"\ntolerance = \"± 5 %\"\n";

// 5e6 trajectories of 2 parameters: 1.5e7 samples.
std::string morris_above_limit() {
  return "[sweep]\nmethod = \"morris\"\nsamples = 5000000\n" + kMorrisEntry +
         "[[sweep.parameter]]\npath = \"imperfection.angle_deg\"\ntolerance = \"± 1\"\n";
}

INSTANTIATE_TEST_SUITE_P(
    Morris, BadSweepText,
    ::testing::Values(
        BadSweep{"morris_odd_levels", "[sweep]\nmethod = \"morris\"\nsamples = 4\nlevels = 5\n" + kMorrisEntry, 4, 10,
                 "sweep.levels", "5", "must be an even integer in 2 .. 1000"},
        BadSweep{"morris_one_level", "[sweep]\nmethod = \"morris\"\nsamples = 4\nlevels = 0\n" + kMorrisEntry, 4, 10,
                 "sweep.levels", "0", "must be an even integer"},
        BadSweep{"morris_levels_not_integer", "[sweep]\nmethod = \"morris\"\nsamples = 4\nlevels = 4.5\n" + kMorrisEntry,
                 4, 10, "sweep.levels", "4.5", "must be an even integer"},
        BadSweep{"levels_on_monte_carlo", "[sweep]\nmethod = \"monte_carlo\"\nsamples = 4\nlevels = 4\n" + kMorrisEntry,
                 4, 10, "sweep.levels", "4", "applies to morris sweeps only"},
        BadSweep{"bootstrap_on_monte_carlo",
                 "[sweep]\nmethod = \"monte_carlo\"\nsamples = 4\nbootstrap = 10\n" + kMorrisEntry, 4, 13,
                 "sweep.bootstrap", "10", "applies to sobol and morris sweeps only"},
        BadSweep{"morris_negative_bootstrap", "[sweep]\nmethod = \"morris\"\nsamples = 4\nbootstrap = -1\n" + kMorrisEntry,
                 4, 13, "sweep.bootstrap", "-1", "must be 0 (no intervals) .. 100000 resamples"},
        BadSweep{"morris_one_trajectory", "[sweep]\nmethod = \"morris\"\nsamples = 1\n" + kMorrisEntry, 3, 11,
                 "sweep.samples", "1", "Morris trajectories r, which must be >= 2"},
        BadSweep{"morris_without_samples", "[sweep]\nmethod = \"morris\"\n" + kMorrisEntry, 1, 1, "sweep.samples", "",
                 "morris sweeps need samples = <trajectories r>, r >= 2"},
        BadSweep{"morris_above_limit", morris_above_limit(), 3, 11, "sweep.samples", "5000000",
                 "gives 5000000 x 3 = r (P + 1) samples, above the limit of 10000000"},
        BadSweep{"morris_with_grid_values",
                 "[sweep]\nmethod = \"morris\"\nsamples = 4\n[[sweep.parameter]]\npath = \"imperfection.force_N\"\n"
                 "values = [1.0]\n",
                 6, 10, "sweep.parameter[0].values", "[1]", "belongs to grid sweeps"},
        BadSweep{"morris_typo", "[sweep]\nmethod = \"moris\"\n", 2, 10, "sweep.method", "\"moris\"",
                 "did you mean 'morris'"}),
    [](const auto& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace buckle::study
