// Issue 17: `tipforge plan` options within their documented ranges whose work would hang or
// exhaust memory (--iterations 200 --centres 1000: 11.4 GB; --resolution 0.01: minutes) are
// refused before the search, naming the option and the limit.

#include "plan_test_support.hpp"
#include "tipforge/core/atomic_file.hpp"
#include "tipforge/geometry/shapes.hpp"
#include "tipforge/io/mesh_io.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

#include <sys/wait.h>

#ifdef TIPFORGE_EXECUTABLE
namespace tipforge {
namespace {
namespace fs = std::filesystem;

struct Outcome {
  int exit_code = -1;
  std::string err;
};

Outcome plan_with(const std::string& options) {
  const fs::path dir = testing::fresh_temp_dir();
  write_stl(dir / "cylinder.stl", make_cylinder(16, 90, 48, 2.0));
  const fs::path design = plan_testing::bundled_design().dir / "design.json";
  const std::string command = "cd '" + dir.string() + "' && '" + std::string(TIPFORGE_EXECUTABLE) +
                              "' plan --design '" + design.string() + "' --object cylinder.stl --out out --no-ply " +
                              options + " > stdout.txt 2> stderr.txt";
  const int status = std::system(command.c_str());
  Outcome o;
  o.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  o.err = read_file(dir / "stderr.txt");
  EXPECT_FALSE(fs::exists(dir / "out" / "plan.json")) << "a refused plan wrote plan.json";
  return o;
}

TEST(PlanLimits, SearchWorkBeyondTheBudgetIsRefusedBeforeSearching) {
  for (const char* options :
       {"--iterations 200 --centres 1000", "--iterations 200", "--centres 1000 --iterations 10"}) {
    const Outcome o = plan_with(options);
    EXPECT_EQ(o.exit_code, 2) << options << "\n" << o.err;
    EXPECT_NE(o.err.find("iterations"), std::string::npos) << o.err;
    EXPECT_NE(o.err.find("more than the limit of 2.5e+05"), std::string::npos) << o.err;
  }
}

TEST(PlanLimits, TipResolutionBeyondTheSampleBudgetIsRefused) {
  const Outcome o = plan_with("--resolution 0.01");
  EXPECT_EQ(o.exit_code, 2) << o.err;
  EXPECT_NE(o.err.find("--resolution"), std::string::npos) << o.err;
  EXPECT_NE(o.err.find("limit of 250000"), std::string::npos) << o.err;
}

}  // namespace
}  // namespace tipforge
#endif
