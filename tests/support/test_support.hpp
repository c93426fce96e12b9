#pragma once
// Helpers shared by the tests: the source tree, the shared reference meshes (skip when absent) and
// a fresh temporary folder per test.

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>

namespace tipforge::testing {

/// The project's source tree.
inline std::filesystem::path source_dir() {
  return TIPFORGE_SOURCE_DIR;
}

/// ../shared/data next to the project (or $TIPFORGE_SHARED_DATA); empty when absent.
inline std::filesystem::path shared_data_dir() {
  if (const char* env = std::getenv("TIPFORGE_SHARED_DATA")) return env;
  const std::filesystem::path dir = TIPFORGE_SHARED_DATA_DIR;
  return std::filesystem::is_directory(dir) ? dir : std::filesystem::path();
}

/// A new empty folder for the running test, under the build tree.
inline std::filesystem::path fresh_temp_dir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::filesystem::path base = std::getenv("TIPFORGE_TEST_TMP")
                                   ? std::getenv("TIPFORGE_TEST_TMP")
                                   : std::filesystem::temp_directory_path() / "tipforge-tests";
  const std::filesystem::path dir = base / (std::string(info->test_suite_name()) + "." + info->name());
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace tipforge::testing

/// Skips the current test with a message when ../shared/data is absent; sets `var` to the folder.
#define TIPFORGE_REQUIRE_SHARED_DATA(var)                                   \
  const std::filesystem::path var = ::tipforge::testing::shared_data_dir(); \
  if ((var).empty()) GTEST_SKIP() << "../shared/data is absent: reference meshes not available, test skipped"
