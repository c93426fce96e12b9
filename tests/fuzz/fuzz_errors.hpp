#pragma once
// What every fuzz target accepts as the outcome of an input: it loads, or it throws one of
// tipforge's typed errors (a clear message for bad input). Anything else escaping (std::bad_alloc,
// std::out_of_range, a crash) is a finding.

#include "tipforge/core/errors.hpp"

namespace tipforge::fuzz {

/// Runs `read` and swallows tipforge's own errors only.
template <typename F>
int expect_typed_errors(F&& read) {
  try {
    read();
  } catch (const Error&) {
  }
  return 0;
}

}  // namespace tipforge::fuzz
