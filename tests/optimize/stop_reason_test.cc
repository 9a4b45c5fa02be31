// Tests of engine/optimize/stop_reason: the words for each NLopt result, with the study's own
// stop rule values.

#include "engine/optimize/stop_reason.h"

#include <gtest/gtest.h>

namespace buckle::study {
namespace {

TEST(StopReason, EachResultInWords) {
  OptimizeDefinition o;
  o.max_evaluations = 20;
  o.x_tolerance = 1e-3;
  o.max_time_s = 60;
  EXPECT_EQ(stop_reason_text("MAXEVAL_REACHED", 20, o), "stopped after max_evaluations = 20");
  EXPECT_EQ(stop_reason_text("XTOL_REACHED", 13, o), "converged: x_tolerance = 1e-3 reached");
  EXPECT_EQ(stop_reason_text("MAXTIME_REACHED", 5, o), "stopped after max_time_s = 60");
  EXPECT_EQ(stop_reason_text("interrupted", 7, o), "interrupted after 7 evaluations");
  EXPECT_EQ(stop_reason_text("interrupted", 1, o), "interrupted after 1 evaluation");
  EXPECT_EQ(stop_reason_text("ROUNDOFF_LIMITED", 9, o),
            "stopped: rounding errors prevent further progress (NLopt ROUNDOFF_LIMITED)");
  EXPECT_EQ(stop_reason_text("SUCCESS", 9, o), "converged: x_tolerance = 1e-3 reached (NLopt SUCCESS)");
  EXPECT_EQ(stop_reason_text("FTOL_REACHED", 9, o), "converged (NLopt FTOL_REACHED)");
  EXPECT_EQ(stop_reason_text("FORCED_STOP", 9, o), "stopped (NLopt FORCED_STOP)");
  EXPECT_EQ(stop_reason_text("STOPVAL_REACHED", 9, o), "stopped (NLopt STOPVAL_REACHED)");
  o.x_tolerance = 2.5e-5;
  o.max_evaluations = 300;
  o.max_time_s = 1.5;
  EXPECT_EQ(stop_reason_text("XTOL_REACHED", 13, o), "converged: x_tolerance = 2.5e-5 reached");
  EXPECT_EQ(stop_reason_text("MAXEVAL_REACHED", 300, o), "stopped after max_evaluations = 300");
  EXPECT_EQ(stop_reason_text("MAXTIME_REACHED", 5, o), "stopped after max_time_s = 1.5");
  o.x_tolerance = 0;
  EXPECT_EQ(stop_reason_text("SUCCESS", 9, o), "converged (NLopt SUCCESS)");
}

}  // namespace
}  // namespace buckle::study
