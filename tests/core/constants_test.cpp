#include "tipforge/core/constants.hpp"

#include "tipforge/core/format.hpp"
#include "tipforge/core/pad_size.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

namespace tipforge {
namespace {

TEST(Constants, Pi) {
  EXPECT_DOUBLE_EQ(pi, std::acos(-1.0));
  EXPECT_DOUBLE_EQ(std::sin(pi / 2), 1.0);
}

TEST(Constants, ResolutionRange) {
  EXPECT_TRUE(resolution_in_range(0.02));
  EXPECT_TRUE(resolution_in_range(0.2));
  EXPECT_TRUE(resolution_in_range(5.0));
  EXPECT_FALSE(resolution_in_range(0.0199));
  EXPECT_FALSE(resolution_in_range(5.0001));
  EXPECT_FALSE(resolution_in_range(std::numeric_limits<double>::quiet_NaN()));
  EXPECT_EQ(std::string(resolution_range_text),
            "[" + format_number(min_resolution_mm) + ", " + format_number(max_resolution_mm) + "]");
}

TEST(PadSize, DefaultsAreTheJobFingertipDefaults) {
  const PadSize pad;
  EXPECT_DOUBLE_EQ(pad.width_mm, 15.0);
  EXPECT_DOUBLE_EQ(pad.length_mm, 20.0);
}

}  // namespace
}  // namespace tipforge
