// content_hash / file_content_hash: FNV-1a 64 (known vectors), the same for a file's bytes streamed
// in chunks, and typed errors for what is not a regular file or is too large.

#include "tipforge/core/content_hash.hpp"

#include "test_support.hpp"
#include "tipforge/core/errors.hpp"

#include <sys/stat.h>

#include <gtest/gtest.h>

#include <fstream>
#include <random>

namespace tipforge {
namespace {

TEST(ContentHash, KnownFnv1a64Vectors) {
  // The published FNV-1a 64 test vectors.
  EXPECT_EQ(content_hash(""), "cbf29ce484222325");
  EXPECT_EQ(content_hash("a"), "af63dc4c8601ec8c");
  EXPECT_EQ(content_hash("foobar"), "85944171f73967e8");
}

TEST(ContentHash, FileHashEqualsTheHashOfItsBytesAcrossChunks) {
  const std::filesystem::path dir = testing::fresh_temp_dir();
  std::mt19937 rng(7);
  std::string bytes(3 * (1 << 20) + 12345, '\0');  // more than one 1 MiB chunk
  for (char& c : bytes) c = static_cast<char>(rng() & 0xff);
  { std::ofstream(dir / "a.bin", std::ios::binary) << bytes; }
  EXPECT_EQ(file_content_hash(dir / "a.bin"), content_hash(bytes));
  bytes[bytes.size() / 2] ^= 1;
  { std::ofstream(dir / "b.bin", std::ios::binary) << bytes; }
  EXPECT_NE(file_content_hash(dir / "b.bin"), file_content_hash(dir / "a.bin"));
}

TEST(ContentHash, RefusesWhatIsNotARegularFileOrTooLarge) {
  const std::filesystem::path dir = testing::fresh_temp_dir();
  EXPECT_THROW((void)file_content_hash(dir / "missing"), IoError);
  EXPECT_THROW((void)file_content_hash(dir), IoError);
  ASSERT_EQ(mkfifo((dir / "fifo").c_str(), 0600), 0);
  EXPECT_THROW((void)file_content_hash(dir / "fifo"), IoError);  // never blocks on a FIFO
  { std::ofstream(dir / "big.bin") << std::string(100, 'x'); }
  EXPECT_THROW((void)file_content_hash(dir / "big.bin", 99), IoError);
  EXPECT_NO_THROW((void)file_content_hash(dir / "big.bin", 100));
}

}  // namespace
}  // namespace tipforge
