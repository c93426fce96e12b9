#include "tipforge/core/executable.hpp"

#include "test_support.hpp"
#include "tipforge/core/atomic_file.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>

namespace tipforge {
namespace {
namespace fs = std::filesystem;

/// Sets PATH for one test and puts the old value back.
class ScopedPath {
 public:
  explicit ScopedPath(const std::string& value) {
    if (const char* old = std::getenv("PATH")) old_ = std::string(old);
    setenv("PATH", value.c_str(), 1);
  }
  ScopedPath(const ScopedPath&) = delete;
  ScopedPath& operator=(const ScopedPath&) = delete;
  ~ScopedPath() {
    if (old_) {
      setenv("PATH", old_->c_str(), 1);
    } else {
      unsetenv("PATH");
    }
  }

 private:
  std::optional<std::string> old_;
};

TEST(FindExecutable, TakesTheFirstExecutableFileOnPathAndSkipsTheRest) {
  const fs::path dir = testing::fresh_temp_dir();
  const fs::path plain = dir / "plain";
  const fs::path runnable = dir / "runnable";
  const fs::path folder = dir / "folder";
  for (const fs::path& d : {plain, runnable, folder / "tool"}) fs::create_directories(d);
  write_text_file_atomically(plain / "tool", "not executable\n");
  write_text_file_atomically(runnable / "tool", "#!/bin/sh\n");
  fs::permissions(runnable / "tool", fs::perms::owner_all);
  fs::permissions(plain / "tool", fs::perms::owner_read | fs::perms::owner_write);

  // A folder called "tool" and a file without execute permission come first and are skipped.
  const ScopedPath path(folder.string() + "::" + plain.string() + ":" + runnable.string());
  EXPECT_EQ(find_executable("tool"), runnable / "tool");
  EXPECT_TRUE(find_executable("no-such-tool-here").empty());
}

}  // namespace
}  // namespace tipforge
