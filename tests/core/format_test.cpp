#include "tipforge/core/format.hpp"

#include <gtest/gtest.h>

#include <limits>

namespace tipforge {
namespace {

TEST(FormatNumber, SignificantDigitsLikeTheStreamDefault) {
  EXPECT_EQ(format_number(0.1), "0.1");
  EXPECT_EQ(format_number(1e6), "1e+06");
  EXPECT_EQ(format_number(3.14159265, 4), "3.142");
  EXPECT_EQ(format_number(3.14159265, 5), "3.1416");
  EXPECT_EQ(format_number(12.5, 6), "12.5");
  EXPECT_EQ(format_number(-0.000123456, 3), "-0.000123");
}

TEST(FormatNumber, FixedDecimals) {
  EXPECT_EQ(format_number(0.1, 3, NumberStyle::fixed), "0.100");
  EXPECT_EQ(format_number(2.0 / 3.0, 2, NumberStyle::fixed), "0.67");
  EXPECT_EQ(format_number(1234.5, 0, NumberStyle::fixed), "1234");  // round half to even in the stream
}

TEST(FormatNumber, NonFiniteValues) {
  EXPECT_EQ(format_number(std::numeric_limits<double>::infinity()), "inf");
  EXPECT_EQ(format_number(-std::numeric_limits<double>::infinity(), 3, NumberStyle::fixed), "-inf");
  EXPECT_EQ(format_number(std::numeric_limits<double>::quiet_NaN()), "nan");
}

TEST(EscapeMarkup, TheFiveSpecialCharactersAndNothingElse) {
  EXPECT_EQ(escape_markup("a<b & \"c\" > 'd'"), "a&lt;b &amp; &quot;c&quot; &gt; &#39;d&#39;");
  EXPECT_EQ(escape_markup("tip_I.stl \xc3\xa9 #/x~y"), "tip_I.stl \xc3\xa9 #/x~y");
  EXPECT_EQ(escape_markup(""), "");
}

}  // namespace
}  // namespace tipforge
