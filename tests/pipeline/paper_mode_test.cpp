// Issue 13 on the bundled example in the paper's parameterisation (fit.parameterisation: paper):
// every member fits its own tip better than the flat tip and better than any other tip.

#include "test_support.hpp"
#include "tipforge/io/job.hpp"
#include "tipforge/pipeline/design_stage.hpp"

#include <gtest/gtest.h>

#include <cstddef>
#include <iostream>

namespace tipforge {
namespace {

TEST(PaperMode, EveryMemberFitsItsOwnTipBetterThanFlatOnTheExample) {
  Job job = load_job(testing::source_dir() / "examples" / "baxter" / "job.yaml");
  job.fit.parameterisation = "paper";
  DesignStageOptions options;
  options.templates_dir = testing::source_dir() / "templates";
  const DesignStageResult run = run_design(job, testing::fresh_temp_dir() / "paper", options);
  const Design& design = run.fit.design;
  ASSERT_EQ(design.tips.size(), 3u);
  for (std::size_t t = 0; t < design.tips.size(); ++t) {
    const DesignedTip& tip = design.tips[t];
    for (const MemberResidual& m : tip.residual) {
      std::cout << "[ info ] paper mode, tip " << tip.name << " member " << m.area << ": RMS " << m.rms_mm
                << " mm, flat " << m.flat_rms_mm << " mm\n";
      // Before the Jacobian bound of docs/design-notes.md ("Paper parameterisation") tip II's
      // cylinder-edge members fitted it at 3.55-3.60 mm against 2.20-2.25 mm flat.
      EXPECT_LT(m.rms_mm, 0.95 * m.flat_rms_mm) << tip.name << " " << m.area;
      ASSERT_EQ(m.rms_mm_by_tip.size(), design.tips.size());
      for (std::size_t o = 0; o < design.tips.size(); ++o) {
        if (o != t) {
          EXPECT_LT(m.rms_mm_by_tip[t], m.rms_mm_by_tip[o]) << tip.name << " " << m.area;
        }
      }
    }
  }
}

}  // namespace
}  // namespace tipforge
