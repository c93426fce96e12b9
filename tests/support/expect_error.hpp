#pragma once
// Checks that a statement throws a given error type AND that its message names what the header
// promises (field, file, expected value): EXPECT_THROW only checks the type.
//
//   EXPECT_THROW_NAMING((void)sample_surface(mesh, options), InvalidInput, "blue_noise_oversampling");
//   EXPECT_THROW_NAMING(read_job(path), InvalidInput, "job.yaml", "fingertip.width_mm");

#include <gtest/gtest.h>

#include <exception>
#include <string>
#include <typeinfo>
#include <vector>

namespace tipforge::testing {

/// Success when `run()` throws an `Error` (or a type derived from it) whose what() contains every
/// one of `fragments` (case-sensitive); otherwise a failure saying what happened instead.
template <class Error, class Run>
::testing::AssertionResult throws_naming(const Run& run, const char* error_name,
                                         const std::vector<std::string>& fragments) {
  try {
    run();
  } catch (const Error& error) {
    const std::string message = error.what();
    for (const std::string& fragment : fragments) {
      if (message.find(fragment) == std::string::npos) {
        return ::testing::AssertionFailure()
               << "threw " << error_name << " \"" << message << "\", which does not name \"" << fragment << "\"";
      }
    }
    return ::testing::AssertionSuccess();
  } catch (const std::exception& other) {
    return ::testing::AssertionFailure() << "expected " << error_name << ", threw " << typeid(other).name() << " \""
                                         << other.what() << "\"";
  } catch (...) {
    return ::testing::AssertionFailure() << "expected " << error_name << ", threw a non-std exception";
  }
  return ::testing::AssertionFailure() << "expected " << error_name << ", nothing was thrown";
}

/// The message of the `Error` that `run()` throws, for checks beyond substrings; ADD_FAILURE and
/// "" when it throws nothing or another type.
template <class Error, class Run>
std::string error_message(const Run& run) {
  try {
    run();
  } catch (const Error& error) {
    return error.what();
  } catch (const std::exception& other) {
    ADD_FAILURE() << "threw another type: " << typeid(other).name() << " \"" << other.what() << "\"";
    return "";
  }
  ADD_FAILURE() << "nothing was thrown";
  return "";
}

}  // namespace tipforge::testing

/// EXPECT_THROW(statement, error_type) that also checks the message contains each fragment.
#define EXPECT_THROW_NAMING(statement, error_type, ...)                                                         \
  EXPECT_TRUE((::tipforge::testing::throws_naming<error_type>([&] { statement; }, #error_type, {__VA_ARGS__}))) \
      << "in: " #statement
/// ASSERT_ form of EXPECT_THROW_NAMING.
#define ASSERT_THROW_NAMING(statement, error_type, ...)                                                         \
  ASSERT_TRUE((::tipforge::testing::throws_naming<error_type>([&] { statement; }, #error_type, {__VA_ARGS__}))) \
      << "in: " #statement
