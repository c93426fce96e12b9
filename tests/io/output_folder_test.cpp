// Tests of tipforge/io/output_folder.hpp (issue 17): an unusable --out fails at once, a second
// run cannot write into a claimed folder, earlier outputs and dead temporaries are cleared while
// the user's own files stay, and names and paths read from stage files cannot leave the folder.

#include "tipforge/io/output_folder.hpp"
#include "expect_error.hpp"

#include "test_support.hpp"
#include "tipforge/core/atomic_file.hpp"
#include "tipforge/core/errors.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include <sys/wait.h>
#include <unistd.h>

namespace tipforge {
namespace {
namespace fs = std::filesystem;

void touch(const fs::path& path) {
  write_text_file_atomically(path, "x");
}

bool contains(const std::vector<std::string>& list, const std::string& item) {
  return std::find(list.begin(), list.end(), item) != list.end();
}

TEST(OutputFolder, AFileAsTheFolderFailsBeforeAnyWork) {
  const fs::path dir = testing::fresh_temp_dir();
  touch(dir / "taken");
  EXPECT_THROW_NAMING(OutputFolder(dir / "taken", OutputScope::whole_run), IoError, "taken", "is not a folder");
  EXPECT_THROW_NAMING(OutputFolder(dir / "taken" / "below", OutputScope::whole_run), IoError, "taken/below",
                      "cannot create the output folder");
  const OutputFolder fresh(dir / "new" / "nested", OutputScope::whole_run);
  EXPECT_TRUE(fs::is_directory(dir / "new" / "nested"));
}

TEST(OutputFolder, ASecondClaimIsRefusedUntilTheFirstEnds) {
  const fs::path dir = testing::fresh_temp_dir() / "out";
  {
    const OutputFolder first(dir, OutputScope::whole_run);
    try {
      const OutputFolder second(dir, OutputScope::whole_run);
      ADD_FAILURE() << "second claim succeeded";
    } catch (const IoError& e) {
      EXPECT_NE(std::string(e.what()).find("another tipforge run"), std::string::npos) << e.what();
    }
  }
  EXPECT_NO_THROW(OutputFolder(dir, OutputScope::whole_run));
}

TEST(OutputFolder, EarlierOutputsOfTheScopeAndDeadTemporariesAreRemoved) {
  const fs::path dir = testing::fresh_temp_dir() / "out";
  for (const char* name :
       {"clusters.json", "design.json", "solids.json", "elbow.svg", "tip_I.stl", "tip_III.3mf", "areas/area_00.ply",
        "residuals/residuals.json", "report/index.html", "notes.txt", "my_tip_I.stl"}) {
    touch(dir / name);
  }
  // A temporary of a process that has ended, and one of this (live) process.
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  ASSERT_GT(child, 0);
  ::waitpid(child, nullptr, 0);
  const std::string dead = ".design.json.tmp-" + std::to_string(child) + "-0";
  const std::string live = ".design.json.tmp-" + std::to_string(::getpid()) + "-7";
  touch(dir / dead);
  touch(dir / "areas" / ("." + std::string("area_01.ply.tmp-") + std::to_string(child) + "-3"));
  touch(dir / live);

  {
    const OutputFolder solid(dir, OutputScope::from_solid);
    EXPECT_TRUE(contains(solid.removed(), "tip_I.stl"));
    EXPECT_TRUE(contains(solid.removed(), "solids.json"));
    EXPECT_TRUE(contains(solid.removed(), dead));
  }
  EXPECT_TRUE(fs::exists(dir / "design.json"));
  EXPECT_FALSE(fs::exists(dir / "tip_III.3mf"));
  EXPECT_FALSE(fs::exists(dir / "report"));
  EXPECT_FALSE(fs::exists(dir / dead));
  EXPECT_FALSE(fs::exists(dir / "areas" / (".area_01.ply.tmp-" + std::to_string(child) + "-3")));
  EXPECT_TRUE(fs::exists(dir / live));

  { const OutputFolder fit(dir, OutputScope::from_fit); }
  EXPECT_FALSE(fs::exists(dir / "design.json"));
  EXPECT_FALSE(fs::exists(dir / "residuals"));
  EXPECT_TRUE(fs::exists(dir / "clusters.json"));

  { const OutputFolder run(dir, OutputScope::whole_run); }
  EXPECT_FALSE(fs::exists(dir / "clusters.json"));
  EXPECT_FALSE(fs::exists(dir / "areas"));
  EXPECT_FALSE(fs::exists(dir / "elbow.svg"));
  // The user's own files stay.
  EXPECT_TRUE(fs::exists(dir / "notes.txt"));
  EXPECT_TRUE(fs::exists(dir / "my_tip_I.stl"));
}

TEST(OutputFolder, NamesFromStageFilesCannotBecomePaths) {
  EXPECT_NO_THROW(check_file_name_part("III", "design.json: tips[2].name"));
  EXPECT_NO_THROW(check_file_name_part("area_07", "clusters.json: areas[7].id"));
  for (const char* bad : {"", "x/../../../escaped", "..", "a..b", ".hidden", "a/b", "a\\b", "tip I", "\xc3\xa9"}) {
    EXPECT_THROW_NAMING(check_file_name_part(bad, "design.json: tips[0].name"), InvalidInput,
                        "design.json: tips[0].name: '" + std::string(bad) + "'")
        << bad;
  }
  EXPECT_THROW_NAMING(check_file_name_part(std::string(65, 'a'), "w"), InvalidInput, "w: '",
                      "longer than 64 characters");
  try {
    check_file_name_part("flat", "design.json: tips[1].name", {"flat"});
    ADD_FAILURE() << "reserved name accepted";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("design.json: tips[1].name: 'flat' is reserved"), std::string::npos)
        << e.what();
  }
}

TEST(OutputFolder, PathsInsideTheFolderOnly) {
  const fs::path dir = "/tmp/out";
  EXPECT_EQ(path_inside(dir, "areas/area_00.ply", "f"), dir / "areas/area_00.ply");
  EXPECT_EQ(path_inside(dir, "areas/./x/../area_00.ply", "f"), dir / "areas/area_00.ply");
  for (const char* bad : {"../escaped.ply", "areas/../../x.ply", "/etc/passwd", "", "."}) {
    EXPECT_THROW_NAMING((void)path_inside(dir, bad, "clusters.json: areas[0].file"), InvalidInput,
                        "clusters.json: areas[0].file: '" + std::string(bad) + "' leaves the folder")
        << bad;
  }
}

}  // namespace
}  // namespace tipforge
