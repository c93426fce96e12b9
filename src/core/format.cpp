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

}  // namespace tipforge
