#include "tipforge/core/format.hpp"

#include <ios>
#include <sstream>

namespace tipforge {

std::string format_number(double value, int digits, NumberStyle style) {
  std::ostringstream s;
  if (style == NumberStyle::fixed) s.setf(std::ios::fixed);
  s.precision(digits);
  s << value;
  return s.str();
}

std::string escape_markup(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&#39;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

}  // namespace tipforge
