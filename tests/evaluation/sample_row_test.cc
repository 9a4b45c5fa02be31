// to_sample_row (engine/evaluation/sample_row.h): every per-sample output of the list
// (engine/io/sample_outputs.h) is copied, each with a value of its own; the bookkeeping is
// converted.

#include "engine/evaluation/sample_row.h"

#include <gtest/gtest.h>

#include "tests/support/sample_outputs_values.h"

namespace buckle::study {
namespace {

TEST(SampleRow, CopiesEveryOutputOfTheList) {
  SampleOutcome o = test::distinct_outputs<SampleOutcome>(7);
  o.index = 12;
  o.seed = 99;
  o.parameters = {1.5, -2.0};
  o.ok = false;
  o.message = "CARE failed";
  const io::SampleRow r = to_sample_row(o);
  EXPECT_EQ(test::output_values(r), test::output_values(test::distinct_outputs<io::SampleOutputs>(7)));
  EXPECT_EQ(r.index, 12);
  EXPECT_EQ(r.seed, 99u);
  EXPECT_EQ(r.parameters, o.parameters);
  EXPECT_EQ(r.status, "error");
  EXPECT_EQ(r.message, "CARE failed");
  o.ok = true;
  EXPECT_EQ(to_sample_row(o).status, "ok");
}

}  // namespace
}  // namespace buckle::study
