// Tests of engine/sampling/nested_design: plan index i <-> (inner sample k = i / n_outer, outer
// point o = i % n_outer) and the outer grid's values in grid order (last key fastest).

#include "engine/sampling/nested_design.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

namespace buckle::study {
namespace {

SweepParameter outer_key(std::vector<double> values) {
  SweepParameter p;
  p.values = std::move(values);
  return p;
}

TEST(NestedDesign, OuterPointsVaryFastest) {
  // 3 outer points: 0 1 2 | 0 1 2 | 0 ...; inner sample 0 0 0 | 1 1 1 | 2 ...
  const long long expected_outer[] = {0, 1, 2, 0, 1, 2, 0, 1, 2, 0};
  const long long expected_inner[] = {0, 0, 0, 1, 1, 1, 2, 2, 2, 3};
  for (long long i = 0; i < 10; ++i) {
    const NestedIndex at = nested_index(i, 3);
    EXPECT_EQ(at.outer, expected_outer[i]) << i;
    EXPECT_EQ(at.inner, expected_inner[i]) << i;
    EXPECT_EQ(nested_plan_index(at, 3), i);
  }
  EXPECT_EQ(nested_index(41, 1).inner, 41);  // one outer point: a plain Monte Carlo order
  EXPECT_EQ(nested_index(41, 1).outer, 0);
  EXPECT_THROW(nested_index(-1, 3), std::out_of_range);
  EXPECT_THROW(nested_index(0, 0), std::out_of_range);
}

TEST(NestedDesign, OuterGridIsInGridOrderWithTheLastKeyFastest) {
  const std::vector<SweepParameter> outer = {outer_key({1, 2}), outer_key({10, 20, 30})};
  EXPECT_EQ(outer_point_count(outer), 6);
  EXPECT_EQ(outer_point_count({}), 1);
  const double a[] = {1, 1, 1, 2, 2, 2}, b[] = {10, 20, 30, 10, 20, 30};
  for (long long o = 0; o < 6; ++o) {
    EXPECT_EQ(outer_value(outer, o, 0), a[o]) << o;
    EXPECT_EQ(outer_value(outer, o, 1), b[o]) << o;
  }
  EXPECT_THROW(outer_value(outer, 6, 0), std::out_of_range);
  EXPECT_THROW(outer_value(outer, 0, 2), std::out_of_range);
}

}  // namespace
}  // namespace buckle::study
