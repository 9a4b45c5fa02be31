// Tests of engine/evaluation/sample_evaluation: one sample of a study as the batch runner evaluates it,
// and the truth/design split of its inputs (sample_input: tie, applies_to).
//
// Oracle of the convergence test: the same sample with the plant interpolation 1000x tighter
// (family_tolerance 1e-10, 17 nodes instead of 9), i.e. maps ~1e-11 instead of ~1e-8 from the
// exact ones.

#include "engine/evaluation/sample_evaluation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "engine/model/invalid_parameter.h"
#include "engine/sampling/sampling.h"
#include "engine/study/study_definition.h"
#include "engine/study/study_parser.h"
#include "tests/support/paths.h"

namespace buckle::study {
namespace {

TEST(SampleEvaluation, FragileMonteCarloRampsAreConvergedInThePlantAccuracy) {
  // Past the stability boundary the default design's loop grows an oscillation until the
  // deflection limit, and where that limit is met at one of its peaks the ramp F_max is
  // sensitive to perturbations of the plant maps that vary along the ramp: a piecewise
  // lower-degree re-interpolation of the family with errors of ~1e-10 to 1e-8 (ebe0dd6, README
  // Performance: why not) moved these four stiffness_tolerance_mc samples by 39-49 N (11-23 N with a 10x smaller
  // error bound), about one period of that oscillation, while the family's own smooth errors
  // move them by < 0.05 N (300 samples: max 0.05 N). Any faster plant evaluation must keep
  // these four within 0.5 N of the tight family. Evaluated as the batch runner does.
  StudyDefinition s = parse_study_file(test::source_dir() + "/studies/stiffness_tolerance_mc.toml");
  const SamplePlan plan = build_plan(s.sweep, static_cast<uint64_t>(s.study.seed), 300);
  StudyDefinition tight = s;
  tight.simulation.family_tolerance = 1e-10;
  for (long long i : {286, 288, 42, 72}) {
    const SampleOutcome a = evaluate_sample(s, plan, i, false);
    const SampleOutcome b = evaluate_sample(tight, plan, i, false);
    ASSERT_EQ(a.ramp_outcome, "deflection_limit_reached") << a.message;
    ASSERT_EQ(b.ramp_outcome, "deflection_limit_reached") << b.message;
    const double F_default = a.F_max_N, F_tight = b.F_max_N;
    std::printf("sample %lld: F_max %.4f N (tolerance 1e-7), %.4f N (1e-10)\n", i, F_default, F_tight);
    EXPECT_NEAR(F_default, F_tight, 0.5) << "sample " << i;
    EXPECT_EQ(a.F_max_over_F_cr, a.F_max_N / a.F_cr_N) << "sample " << i;  // the /samples output
    EXPECT_GT(F_tight, 4100.0) << "sample " << i;  // past the boundary (~3700 N), as measured
  }
}

// Regression pin of the controller's law in the ramp: the first three samples of
// stiffness_tolerance_mc as `buckle run studies/stiffness_tolerance_mc.toml --samples 200`
// wrote them at 7749719 (the filter chain stepped channel by channel, before the controller
// became a value; the 200 rows of that run and of the current code are bit-identical). Stepping
// the law differently rounds differently, and these ramps end in a divergence that amplifies
// rounding (a dense state-space step moved them by up to 3e-6 relative): 1e-12 relative, so
// that only a change of the arithmetic fails it.
TEST(SampleEvaluation, MonteCarloRampsAsTheFilterChainGaveThem) {
  const StudyDefinition s = parse_study_file(test::source_dir() + "/studies/stiffness_tolerance_mc.toml");
  const SamplePlan plan = build_plan(s.sweep, static_cast<uint64_t>(s.study.seed), 200);
  const double pinned[3] = {4037.384419461204, 3886.581541482299, 4092.957258995205};
  for (long long i = 0; i < 3; ++i) {
    const SampleOutcome a = evaluate_sample(s, plan, i, false);
    ASSERT_EQ(a.ramp_outcome, "deflection_limit_reached") << a.message;
    EXPECT_NEAR(a.F_max_N, pinned[i], 1e-12 * pinned[i]) << "sample " << i;
  }
}

// ---- tie and applies_to: what a sample changes ------------------------------------------------

StudyDefinition parse(const std::string& text) { return parse_study_text(text, "s.toml"); }

EvaluationInput first_sample(const StudyDefinition& s) {
  const SamplePlan plan = build_plan(s.sweep, static_cast<uint64_t>(s.study.seed));
  return sample_input(s, plan, 0);
}

std::string one_value_grid(const std::string& path, double value, const std::string& extra = "") {
  return "[sweep]\nmethod = \"grid\"\n[[sweep.parameter]]\npath = \"" + path + "\"\nvalues = [" +
         std::to_string(value) + "]\n" + extra;
}

TEST(TruthDesignSplit, TieGivesEveryTiedPathTheSameValue) {
  const StudyDefinition s = parse(one_value_grid(
      "model.support_A.k_r_y", 150.0, "tie = [\"model.support_A.k_r_z\", \"model.support_B.k_r_y\"]\n"));
  const EvaluationInput in = first_sample(s);
  EXPECT_EQ(in.truth.support_A.k_r_y, 150.0);
  EXPECT_EQ(in.truth.support_A.k_r_z, 150.0);
  EXPECT_EQ(in.truth.support_B.k_r_y, 150.0);
  EXPECT_EQ(in.truth.support_B.k_r_z, 192.4);  // not tied: nominal
  // Tied keys are not extra columns.
  EXPECT_EQ(build_plan(s.sweep, 1).names, std::vector<std::string>{"model.support_A.k_r_y"});
}

TEST(TruthDesignSplit, AppliesToSelectsTruthDesignOrBoth) {
  const model::BeamColumnParameters nominal;
  {  // default: truth only, the controller stays designed on the nominal model
    const EvaluationInput in = first_sample(parse(one_value_grid("model.support_A.k_p_y", 25e6)));
    EXPECT_EQ(in.truth.support_A.k_p_y, 25e6);
    EXPECT_EQ(in.design.support_A.k_p_y, nominal.support_A.k_p_y);
  }
  {
    const EvaluationInput in =
        first_sample(parse(one_value_grid("model.support_A.k_p_y", 25e6, "applies_to = \"truth\"\n")));
    EXPECT_EQ(in.truth.support_A.k_p_y, 25e6);
    EXPECT_EQ(in.design.support_A.k_p_y, nominal.support_A.k_p_y);
  }
  {
    const EvaluationInput in =
        first_sample(parse(one_value_grid("model.support_A.k_p_y", 25e6, "applies_to = \"design\"\n")));
    EXPECT_EQ(in.truth.support_A.k_p_y, nominal.support_A.k_p_y);
    EXPECT_EQ(in.design.support_A.k_p_y, 25e6);
  }
  {
    const EvaluationInput in = first_sample(parse(one_value_grid(
        "model.support_A.k_p_y", 25e6, "applies_to = \"both\"\ntie = [\"model.support_A.k_p_z\"]\n")));
    EXPECT_EQ(in.truth.support_A.k_p_y, 25e6);
    EXPECT_EQ(in.design.support_A.k_p_y, 25e6);
    EXPECT_EQ(in.truth.support_A.k_p_z, 25e6);  // ties follow applies_to
    EXPECT_EQ(in.design.support_A.k_p_z, 25e6);
  }
  {  // everything else of the truth and design models stays the file's
    const EvaluationInput in = first_sample(parse("[model]\nbeam_radius_m = 4.1e-3\n" +
                                                  one_value_grid("model.support_A.k_p_y", 25e6)));
    EXPECT_EQ(in.truth.beam_radius_m, 4.1e-3);
    EXPECT_EQ(in.design.beam_radius_m, 4.1e-3);
  }
}

TEST(TruthDesignSplit, KeysOutsideTheModelApplyToTheirEvaluation) {
  const StudyDefinition s = parse(
      "[sweep]\nmethod = \"grid\"\n"
      "[[sweep.parameter]]\npath = \"imperfection.force_N\"\nvalues = [4.5]\n"
      "[[sweep.parameter]]\npath = \"load.end_N\"\nvalues = [4200.0]\n"
      "[[sweep.parameter]]\npath = \"controller.q.q1_y\"\nvalues = [3e11]\n"
      "[[sweep.parameter]]\npath = \"controller.sample_rate_Hz\"\nvalues = [8000.0]\n"
      "[[sweep.parameter]]\npath = \"simulation.decimation\"\nvalues = [7]\n");
  const EvaluationInput in = first_sample(s);
  EXPECT_EQ(in.imperfection.force_N, 4.5);
  EXPECT_EQ(in.load.end_N, 4200.0);
  EXPECT_EQ(in.controller.q.q1_y, 3e11);
  EXPECT_EQ(in.controller.sample_rate_Hz, 8000.0);
  EXPECT_EQ(in.simulation.decimation, 7);
  const model::BeamColumnParameters nominal;
  EXPECT_EQ(in.truth.support_A.k_r_y, nominal.support_A.k_r_y);
}

TEST(TruthDesignSplit, InvalidSampleValuesThrowInvalidParameterNamingTheKey) {
  // A sample value the model refuses (negative stiffness) and a non-integral value of an integer
  // key: sample_input throws (evaluate_sample turns it into an error row). The parser refuses
  // such grid values; they are set after parsing here, as a Monte Carlo draw or a combination of
  // axes reaches the same check.
  auto with_value = [](const std::string& path, double valid, double value) {
    StudyDefinition s = parse(one_value_grid(path, valid));
    s.sweep.parameters.at(0).values = {value};
    return s;
  };
  {
    const StudyDefinition s = with_value("model.support_A.k_r_y", 100.0, -5.0);
    try {
      first_sample(s);
      FAIL() << "no InvalidParameter";
    } catch (const InvalidParameter& e) {
      EXPECT_EQ(e.field(), "model.support_A.k_r_y");
      EXPECT_NE(e.reason().find(">= 0"), std::string::npos) << e.what();
    }
  }
  {
    const StudyDefinition s = with_value("model.nodes", 35.0, 36.5);
    try {
      first_sample(s);
      FAIL() << "no InvalidParameter";
    } catch (const InvalidParameter& e) {
      EXPECT_EQ(e.field(), "model.nodes");
      EXPECT_NE(e.reason().find("integer"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace buckle::study
