#include "tipforge/core/text_match.hpp"

#include <gtest/gtest.h>

namespace tipforge {
namespace {

TEST(EditDistance, CountsInsertionsDeletionsSubstitutionsAndTranspositions) {
  EXPECT_EQ(edit_distance("", ""), 0U);
  EXPECT_EQ(edit_distance("width", "width"), 0U);
  EXPECT_EQ(edit_distance("width", "widht"), 1U);  // adjacent transposition
  EXPECT_EQ(edit_distance("width", "wdth"), 1U);
  EXPECT_EQ(edit_distance("width", "widths"), 1U);
  EXPECT_EQ(edit_distance("width", "wadth"), 1U);
  EXPECT_EQ(edit_distance("kitten", "sitting"), 3U);
  EXPECT_EQ(edit_distance("", "abc"), 3U);
}

TEST(Suggestion, ClosestCandidateWithinTheLimit) {
  EXPECT_EQ(suggestion("widht", {"length", "width"}), "; did you mean 'width'?");
  EXPECT_EQ(suggestion("zzzzzz", {"length", "width"}), "");
  EXPECT_EQ(suggestion("x", {}), "");
}

TEST(JoinWords, CommaSeparated) {
  EXPECT_EQ(join_words({}), "");
  EXPECT_EQ(join_words({"a"}), "a");
  EXPECT_EQ(join_words({"a", "b", "c"}), "a, b, c");
}

}  // namespace
}  // namespace tipforge
