#pragma once
/// \file
/// Enums for every choice in input, read with one from_string that rejects unknown values.
///
/// An enum takes part by declaring, in its own namespace next to it, a function found by
/// argument-dependent lookup that lists every value with its spelling in files and flags:
/// \code
///   enum class ThinWallPolicy { shift, fail };
///   constexpr std::array<EnumName<ThinWallPolicy>, 2> enum_names(ThinWallPolicy) {
///     return {{{ThinWallPolicy::shift, "shift"}, {ThinWallPolicy::fail, "fail"}}};
///   }
///   ThinWallPolicy p = from_string<ThinWallPolicy>("shfit", "solid.thin_wall");  // throws
/// \endcode

#include "tipforge/core/errors.hpp"
#include "tipforge/core/text_match.hpp"

#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace tipforge {

/// One value of an enum and its spelling.
template <class E>
struct EnumName {
  E value;                ///< the enumerator
  std::string_view name;  ///< its spelling in job files, stage files and flags
};

/// Every spelling of enum E, in declaration order.
template <class E, class = std::enable_if_t<std::is_enum_v<E>>>
[[nodiscard]] std::vector<std::string> enum_choices() {
  std::vector<std::string> out;
  for (const auto& entry : enum_names(E{})) out.emplace_back(entry.name);
  return out;
}

/// The spelling of `value`; "?" for a value outside the list (a cast of an unnamed number).
template <class E, class = std::enable_if_t<std::is_enum_v<E>>>
[[nodiscard]] std::string_view enum_name(E value) {
  for (const auto& entry : enum_names(E{})) {
    if (entry.value == value) return entry.name;
  }
  return "?";
}

/// The value of E spelled `text` (exact, case-sensitive).
/// \param field what is being read, for the message, e.g. "job.yaml:12: solid.thin_wall" or "--search"
/// \throws InvalidInput "<field>: expected one of a, b, got 'x'; did you mean 'a'?" for any other text
template <class E, class = std::enable_if_t<std::is_enum_v<E>>>
[[nodiscard]] E from_string(std::string_view text, const std::string& field) {
  for (const auto& entry : enum_names(E{})) {
    if (entry.name == text) return entry.value;
  }
  const std::vector<std::string> choices = enum_choices<E>();
  const std::string word(text);
  throw InvalidInput(field + ": expected one of " + join_words(choices) + ", got '" + word + "'" +
                     suggestion(word, choices));
}

}  // namespace tipforge
