// Tests of engine/study/suggestion: Levenshtein distance and the "did you mean" choice.

#include "engine/study/suggestion.h"

#include <gtest/gtest.h>

namespace buckle::study {
namespace {

TEST(Suggestion, EditDistanceClosedForms) {
  // Textbook values: kitten -> sitting = 3 (two substitutions, one insertion); distance to the
  // empty string = length; identity 0; symmetric; a transposition costs 2 (no Damerau rule).
  EXPECT_EQ(edit_distance("kitten", "sitting"), 3);
  EXPECT_EQ(edit_distance("sitting", "kitten"), 3);
  EXPECT_EQ(edit_distance("", "abc"), 3);
  EXPECT_EQ(edit_distance("abc", ""), 3);
  EXPECT_EQ(edit_distance("", ""), 0);
  EXPECT_EQ(edit_distance("beam_length_m", "beam_length_m"), 0);
  EXPECT_EQ(edit_distance("beam_lenght_m", "beam_length_m"), 2);
  EXPECT_EQ(edit_distance("flaw", "lawn"), 2);
}

TEST(Suggestion, ClosestMatchWithinTheTypoThreshold) {
  const std::vector<std::string> keys = {"nodes", "beam_length_m", "beam_radius_m", "gauge_1_position_m",
                                         "gauge_2_position_m", "support_A"};
  EXPECT_EQ(closest_match("beam_lenght_m", keys), "beam_length_m");
  EXPECT_EQ(closest_match("node", keys), "nodes");
  EXPECT_EQ(closest_match("gauge_3_position_m", keys), "gauge_1_position_m");  // first of the ties
  EXPECT_EQ(closest_match("support_a", keys), "support_A");
  // Threshold max(2, |word| / 3): "xyz" is 3 edits from everything short -> no suggestion.
  EXPECT_EQ(closest_match("xyz", keys), "");
  EXPECT_EQ(closest_match("completely_unrelated_key", keys), "");
  EXPECT_EQ(closest_match("nodes", {}), "");
  EXPECT_EQ(did_you_mean("beam_lenght_m", keys), " (did you mean 'beam_length_m'?)");
  EXPECT_EQ(did_you_mean("xyz", keys), "");
}

}  // namespace
}  // namespace buckle::study
