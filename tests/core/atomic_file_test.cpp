#include "tipforge/core/atomic_file.hpp"

#include "expect_error.hpp"
#include "test_support.hpp"
#include "tipforge/core/errors.hpp"

#include <gtest/gtest.h>

#include <ostream>

namespace tipforge {
namespace {

TEST(AtomicFile, WritesAndReadsBack) {
  const auto dir = testing::fresh_temp_dir();
  write_text_file_atomically(dir / "sub" / "a.txt", "hello");
  EXPECT_EQ(read_file(dir / "sub" / "a.txt"), "hello");
}

TEST(AtomicFile, FailedWriterKeepsOldFileAndLeavesNoTemporary) {
  const auto dir = testing::fresh_temp_dir();
  write_text_file_atomically(dir / "a.txt", "good");
  EXPECT_THROW(write_file_atomically(dir / "a.txt",
                                     [](std::ostream& out) {
                                       out << "partial";
                                       throw SolverError("boom");
                                     }),
               SolverError);
  EXPECT_EQ(read_file(dir / "a.txt"), "good");
  std::size_t files = 0;
  for ([[maybe_unused]] const auto& entry : std::filesystem::directory_iterator(dir)) ++files;
  EXPECT_EQ(files, 1u);
}

TEST(AtomicFile, ReadErrorsNameThePath) {
  const auto dir = testing::fresh_temp_dir();
  try {
    (void)read_file(dir / "missing.txt");
    FAIL();
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("missing.txt"), std::string::npos);
    EXPECT_EQ(e.exit_code(), 2);
  }
  EXPECT_THROW_NAMING((void)read_file(dir), IoError, dir.string(), "is a folder, expected a file");
}

}  // namespace
}  // namespace tipforge
