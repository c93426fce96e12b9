#pragma once
/// \file
/// Constants more than one module needs.

namespace tipforge {

/// π to double precision.
constexpr double pi = 3.14159265358979323846;

/// Smallest print resolution (pad grid spacing) accepted anywhere, mm.
constexpr double min_resolution_mm = 0.02;
/// Largest print resolution (pad grid spacing) accepted anywhere, mm.
constexpr double max_resolution_mm = 5.0;

/// The range as messages print it, "[0.02, 5]" (tests check it against the two constants).
constexpr const char* resolution_range_text = "[0.02, 5]";

/// True when `resolution_mm` lies in [min_resolution_mm, max_resolution_mm] (false for NaN).
[[nodiscard]] constexpr bool resolution_in_range(double resolution_mm) {
  return resolution_mm >= min_resolution_mm && resolution_mm <= max_resolution_mm;
}

}  // namespace tipforge
