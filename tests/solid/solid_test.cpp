#include "tipforge/solid/solid.hpp"

#include "test_support.hpp"
#include "tipforge/core/errors.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>

namespace tipforge {
namespace {

MountTemplate baxter() {
  return load_mount_template(testing::source_dir() / "templates/mounts/baxter_electric.yaml");
}

void expect_valid(const SolidResult& r) {
  for (const auto& c : r.validation) EXPECT_TRUE(c.passed) << c.name << ": " << c.detail;
  EXPECT_TRUE(r.valid);
}

TEST(Solid, FlatTip) {
  const MountTemplate mount = baxter();
  const auto start = std::chrono::steady_clock::now();
  const SolidResult r = build_fingertip_solid({[](double, double) { return 0.0; }, 15, 20}, mount);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::cout << "flat tip: " << r.triangles << " triangles, " << r.volume_mm3 << " mm3 (estimate "
            << r.expected_volume_mm3 << "), " << seconds << " s\n";
  for (const auto& c : r.validation) std::cout << "  " << c.name << " " << c.passed << " " << c.detail << "\n";
  expect_valid(r);
}

}  // namespace
}  // namespace tipforge
