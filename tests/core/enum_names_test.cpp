#include "tipforge/core/enum_names.hpp"

#include "expect_error.hpp"

#include <gtest/gtest.h>

#include <array>

namespace tipforge {
namespace {

enum class Colour { red, green, blue };

constexpr std::array<EnumName<Colour>, 3> enum_names(Colour) {
  return {{{Colour::red, "red"}, {Colour::green, "green"}, {Colour::blue, "blue"}}};
}

TEST(FromString, KnownSpellings) {
  EXPECT_EQ(from_string<Colour>("red", "colour"), Colour::red);
  EXPECT_EQ(from_string<Colour>("blue", "colour"), Colour::blue);
}

TEST(FromString, UnknownValueNamesFieldChoicesAndSuggestion) {
  EXPECT_THROW_NAMING((void)from_string<Colour>("gren", "job.yaml:3: paint.colour"), InvalidInput,
                      "job.yaml:3: paint.colour", "expected one of red, green, blue", "got 'gren'",
                      "did you mean 'green'?");
  const std::string far = testing::error_message<InvalidInput>([] { (void)from_string<Colour>("purple", "--colour"); });
  EXPECT_EQ(far, "--colour: expected one of red, green, blue, got 'purple'");
}

TEST(FromString, CaseSensitive) {
  EXPECT_THROW_NAMING((void)from_string<Colour>("Red", "colour"), InvalidInput, "did you mean 'red'?");
}

TEST(EnumName, RoundTripsAndListsChoices) {
  for (const Colour c : {Colour::red, Colour::green, Colour::blue}) {
    EXPECT_EQ(from_string<Colour>(enum_name(c), "colour"), c);
  }
  EXPECT_EQ(enum_name(static_cast<Colour>(7)), "?");
  EXPECT_EQ(enum_choices<Colour>(), (std::vector<std::string>{"red", "green", "blue"}));
}

}  // namespace
}  // namespace tipforge
