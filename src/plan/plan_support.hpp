#pragma once
// Private to the plan module: core's shared helpers (docs/contributing.md, "Shared helpers in
// core") as the plan files use them.

#include "tipforge/core/constants.hpp"
#include "tipforge/core/format.hpp"
#include "tipforge/core/parallel.hpp"
#include "tipforge/core/random.hpp"
#include "tipforge/core/stopwatch.hpp"

#include <limits>
#include <string>

namespace tipforge::plan_detail {

constexpr double inf = std::numeric_limits<double>::infinity();  ///< +∞

/// `v` in the planner's messages: 4 significant digits.
inline std::string num(double v) {
  return format_number(v, 4);
}

}  // namespace tipforge::plan_detail
