// Tests of engine/study/sample_evaluation: one sample of a study as the batch runner evaluates it.
//
// Oracle: the same sample with the plant interpolation 1000x tighter (family_tolerance 1e-10,
// 17 nodes instead of 9), i.e. maps ~1e-11 instead of ~1e-8 from the exact ones.

#include "engine/study/sample_evaluation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "engine/study/study_definition.h"
#include "engine/study/study_parser.h"
#include "tests/support/paths.h"

namespace buckle::study {
namespace {

TEST(SampleEvaluation, FragileMonteCarloRampsAreConvergedInThePlantAccuracy) {
  // Past the stability boundary the default design's loop grows an oscillation until the
  // deflection limit, and where that limit is met at one of its peaks the ramp F_max is
  // sensitive to perturbations of the plant maps that vary along the ramp: a piecewise
  // lower-degree re-interpolation of the family with errors of ~1e-10 to 1e-8 (tried, reverted)
  // moved these four stiffness_tolerance_mc samples by 39-49 N (11-23 N with a 10x smaller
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
    ASSERT_EQ(a.ramp_outcome, "failed_deflection") << a.message;
    ASSERT_EQ(b.ramp_outcome, "failed_deflection") << b.message;
    const double F_default = a.F_max_N, F_tight = b.F_max_N;
    std::printf("sample %lld: F_max %.4f N (tolerance 1e-7), %.4f N (1e-10)\n", i, F_default, F_tight);
    EXPECT_NEAR(F_default, F_tight, 0.5) << "sample " << i;
    EXPECT_GT(F_tight, 4100.0) << "sample " << i;  // past the boundary (~3700 N), as measured
  }
}

}  // namespace
}  // namespace buckle::study
