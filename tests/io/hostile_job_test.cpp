// Regression tests of issue 17 for job files: a FIFO or device as the job, a YAML anchor aliased
// until the job is hundreds of megabytes, and grasp counts whose contact-area matrix would run for
// hours. Each job is generated here.

#include "expect_error.hpp"
#include "tipforge/core/atomic_file.hpp"
#include "tipforge/core/errors.hpp"
#include "tipforge/io/job.hpp"

#include "test_support.hpp"

#include <gtest/gtest.h>

#include <string>

#include <sys/stat.h>

namespace tipforge {
namespace {
namespace fs = std::filesystem;

template <typename E>
void expect_error(const fs::path& job, std::initializer_list<std::string> needles) {
  EXPECT_TRUE(testing::throws_naming<E>([&] { (void)load_job(job); }, "the expected error type", needles)) << job;
}

TEST(HostileJob, FifoOrDeviceAsTheJobFailsAtOnce) {
  const fs::path dir = testing::fresh_temp_dir();
  ASSERT_EQ(::mkfifo((dir / "job.yaml").c_str(), 0600), 0);
  expect_error<IoError>(dir / "job.yaml", {"job.yaml", "not a regular file"});  // would block in open()
  expect_error<IoError>("/dev/zero", {"/dev/zero", "not a regular file"});      // would read until bad_alloc
  EXPECT_THROW_NAMING((void)read_file(dir / "job.yaml"), IoError, "job.yaml", "not a regular file");
}

TEST(HostileJob, OversizedJobFileIsRefusedBeforeReading) {
  const fs::path job = testing::fresh_temp_dir() / "job.yaml";
  write_text_file_atomically(job, "tipforge_job: 1\n# " + std::string(5u << 20, 'x') + "\nobjects: [{shape: box}]\n");
  expect_error<IoError>(job, {"job.yaml", "more than the limit of 4194304 bytes"});
}

TEST(HostileJob, AliasedAnchorExpandingPastTheLimitIsRefused) {
  const fs::path job = testing::fresh_temp_dir() / "job.yaml";
  // One 1 MB label aliased 400 times: 1 MB on disk, 400 MB once expanded.
  std::string text = "tipforge_job: 1\nobjects:\n  - shape: box\n    grasps:\n";
  text += "      - {c1: [-20, 0, 0], c2: [20, 0, 0], t: [0, 0, 1], label: &big " + std::string(1u << 20, 'a') + "}\n";
  for (int i = 0; i < 400; ++i) text += "      - {c1: [-20, 0, 0], c2: [20, 0, 0], t: [0, 0, 1], label: *big}\n";
  write_text_file_atomically(job, text);
  expect_error<InvalidInput>(job, {"job.yaml", "expanded", "16 MiB"});
}

TEST(HostileJob, GraspCountsAreBoundedByTheLimit) {
  const fs::path dir = testing::fresh_temp_dir();
  write_text_file_atomically(dir / "auto.yaml", "tipforge_job: 1\nobjects:\n  - shape: box\n    auto: 100000\n");
  expect_error<InvalidInput>(dir / "auto.yaml", {"auto.yaml:4", "objects[0].auto", "1 … 250"});

  // 2,001 explicit grasps.
  std::string text = "tipforge_job: 1\nobjects:\n  - shape: box\n    grasps:\n";
  for (int i = 0; i < 2001; ++i) text += "      - {c1: [-20, 0, 0], c2: [20, 0, 0], t: [0, 0, 1]}\n";
  write_text_file_atomically(dir / "many.yaml", text);
  expect_error<InvalidInput>(dir / "many.yaml", {"many.yaml:3", "objects[0]", "more than 250 example grasps"});

  // Within the limit per object, over it in all.
  write_text_file_atomically(dir / "sum.yaml",
                             "tipforge_job: 1\nobjects:\n  - {shape: box, auto: 200}\n  - {shape: sphere, auto: 60}\n");
  expect_error<InvalidInput>(dir / "sum.yaml", {"sum.yaml:4", "objects[1]", "250"});
  write_text_file_atomically(dir / "ok.yaml",
                             "tipforge_job: 1\nobjects:\n  - {shape: box, auto: 200}\n  - {shape: sphere, auto: 50}\n");
  EXPECT_EQ(load_job(dir / "ok.yaml").objects.size(), 2u);
}

}  // namespace
}  // namespace tipforge
