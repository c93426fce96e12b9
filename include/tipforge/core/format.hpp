#pragma once
/// \file
/// The one number formatter for messages and text outputs (each caller chooses its digits, so
/// outputs written before it existed keep their bytes), and the one escape for HTML and XML text.

#include <string>

namespace tipforge {

/// How format_number counts digits.
enum class NumberStyle {
  significant,  ///< `digits` significant digits, shortest form (std::ostream default: "0.1", "1e+06")
  fixed,        ///< exactly `digits` digits after the decimal point ("0.100")
};

/// `value` as text, like std::ostringstream with precision(digits) (and std::fixed for
/// NumberStyle::fixed). \pre digits ≥ 0
[[nodiscard]] std::string format_number(double value, int digits = 6, NumberStyle style = NumberStyle::significant);

/// `text` safe inside HTML or XML element text and quoted attributes: & < > " ' become
/// &amp; &lt; &gt; &quot; &#39;; every other byte (UTF-8 included) is kept.
[[nodiscard]] std::string escape_markup(const std::string& text);

}  // namespace tipforge
