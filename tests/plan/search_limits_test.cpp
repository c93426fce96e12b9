// The search's shared γ limits (GraspContext::shared_limits: a line's γ stops against its centre's
// least colliding grasp and the line's own K best) change how much is summed, never what is found:
// the same least colliding and ranked grasps and the same per-level counts as each line on its own,
// on the Robotiq 2F-85 where every grasp collides (YcbMustardBottle) and where grasps are found
// (YcbGelatinBox), with a curved tip pair and K = 2. Needs ../shared/data (skipped otherwise).
// The pair γ (its terms searched largest first over both tips) is checked against two sequential
// gamma_bounded calls, to the bit.

#include "grasp_context.hpp"
#include "grasp_search.hpp"
#include "plan_internal.hpp"
#include "plan_test_support.hpp"
#include "tipforge/io/mesh_io.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <random>
#include <string>

namespace tipforge {
namespace {

using plan_detail::Candidate;
using plan_detail::GraspSearch;

const MountTemplate& robotiq_mount() {
  static const MountTemplate m =
      load_mount_template(testing::source_dir() / "templates" / "mounts" / "robotiq_2f85.yaml");
  return m;
}

/// A saddle on the 2F-85's pad (22 × 38 mm, 6 mm cuboid) at the default τ spacing.
PlanTip robotiq_saddle() {
  Eigen::Matrix4d h;
  h << 2.0, 0.3, 0.3, 2.0,   //
      0.2, -1.5, -1.5, 0.2,  //
      0.2, -1.5, -1.5, 0.2,  //
      2.0, 0.3, 0.3, 2.0;
  return plan_tip_from_patch("saddle", BezierPatch::from_heights(PadSize{22, 38}, h), 6.0, robotiq_mount());
}

/// plan_grasp's loop over attempts and levels, with or without the shared limits.
struct SearchRun {
  std::vector<SearchLevel> levels;
  plan_detail::SearchTotals totals;
  std::vector<Candidate> ranked;
  std::optional<Candidate> least_colliding;
};

SearchRun run_search(const PlanObject& object, const PlanTip& tip1, const PlanTip& tip2, const GripperSetup& gripper,
                     const PlanOptions& options, bool shared_limits) {
  plan_detail::GraspContext ctx = plan_detail::make_context(object, tip1, tip2, &gripper, options);
  ctx.shared_limits = shared_limits;
  GraspSearch search(ctx);
  search.run();
  SearchRun run;
  for (const Candidate* c : search.best_free(search.kept() * search.centres().size())) run.ranked.push_back(*c);
  if (search.least_colliding() != nullptr) run.least_colliding = *search.least_colliding();
  run.totals = search.totals();
  run.levels = search.take_levels();
  return run;
}

void expect_same_candidate(const Candidate& a, const Candidate& b, const std::string& what) {
  EXPECT_EQ(a.cost, b.cost) << what;
  EXPECT_EQ(a.severity, b.severity) << what;
  EXPECT_EQ(a.level, b.level) << what;
  EXPECT_EQ(a.centre_index, b.centre_index) << what;
  EXPECT_EQ(a.task, b.task) << what;
  EXPECT_EQ(a.theta_index, b.theta_index) << what;
  EXPECT_EQ(a.collision.piece, b.collision.piece) << what;
}

void expect_same_search(const SearchRun& shared, const SearchRun& alone, const std::string& name) {
  ASSERT_EQ(shared.levels.size(), alone.levels.size()) << name;
  for (std::size_t l = 0; l < shared.levels.size(); ++l) {
    const SearchLevel& a = shared.levels[l];
    const SearchLevel& b = alone.levels[l];
    const std::string what = name + " level " + std::to_string(l);
    EXPECT_EQ(a.candidates, b.candidates) << what;
    EXPECT_EQ(a.pruned, b.pruned) << what;
    EXPECT_EQ(a.collision_checks, b.collision_checks) << what;
    EXPECT_EQ(a.collisions, b.collisions) << what;
    EXPECT_EQ(a.outside_range, b.outside_range) << what;
    EXPECT_EQ(a.best_cost_mm2, b.best_cost_mm2) << what;
  }
  EXPECT_EQ(shared.totals.evaluations, alone.totals.evaluations) << name;
  EXPECT_EQ(shared.totals.rejections, alone.totals.rejections) << name;
  ASSERT_EQ(shared.ranked.size(), alone.ranked.size()) << name;
  for (std::size_t k = 0; k < shared.ranked.size(); ++k) {
    expect_same_candidate(shared.ranked[k], alone.ranked[k], name + " ranked " + std::to_string(k));
  }
  ASSERT_EQ(shared.least_colliding.has_value(), alone.least_colliding.has_value()) << name;
  if (shared.least_colliding) expect_same_candidate(*shared.least_colliding, *alone.least_colliding, name);
}

TEST(SearchLimits, SharedLimitsFindWhatEachLineAloneFinds) {
  TIPFORGE_REQUIRE_SHARED_DATA(data);
  const GripperSetup gripper{load_gripper_model(testing::source_dir() / "templates" / "grippers" / "robotiq_2f85.yaml"),
                             {}};
  const PlanTip saddle = robotiq_saddle();
  const PlanTip flat = flat_plan_tip(PadSize{22, 38}, 6.0, robotiq_mount());
  // Without tip bodies every collision is with a gripper piece, ranked by γ.
  const PlanTip bare = [&] {
    PlanTip t = saddle;
    t.name = "bare";
    t.body_box_tip = Eigen::AlignedBox3d();
    return t;
  }();
  PlanOptions options = plan_testing::fast_options(6, 2);
  options.ranked_candidates = 2;
  bool body_colliding = false;
  bool piece_colliding = false;
  bool found = false;
  for (const char* name : {"YcbMustardBottle", "YcbGelatinBox", "YcbTomatoSoupCan"}) {
    const PlanObject object(load_mesh(data / "objects" / (std::string(name) + ".obj"), 1000.0).mesh, name);
    for (const auto& [tip1, tip2] : {std::pair<const PlanTip*, const PlanTip*>{&saddle, &saddle},
                                     std::pair{&saddle, &flat}, std::pair{&bare, &bare}}) {
      const SearchRun shared = run_search(object, *tip1, *tip2, gripper, options, true);
      const SearchRun alone = run_search(object, *tip1, *tip2, gripper, options, false);
      expect_same_search(shared, alone, std::string(name) + " " + tip1->name + "," + tip2->name);
      const bool colliding = shared.ranked.empty() && shared.least_colliding;
      body_colliding = body_colliding || (colliding && shared.least_colliding->severity < 1e6);
      piece_colliding = piece_colliding || (colliding && shared.least_colliding->severity >= 1e6);
      found = found || !shared.ranked.empty();
    }
  }
  // Not vacuous: every kind of search ran.
  EXPECT_TRUE(body_colliding);
  EXPECT_TRUE(piece_colliding);
  EXPECT_TRUE(found);
}

TEST(SearchLimits, PairGammaIsTheSequentialOneToTheBit) {
  const PlanTip saddle = robotiq_saddle();
  const PlanTip flat = flat_plan_tip(PadSize{22, 38}, 6.0, robotiq_mount());
  std::mt19937_64 rng(31);
  std::uniform_real_distribution<double> ux(-9, 9);
  std::uniform_real_distribution<double> uy(-16, 16);
  std::normal_distribution<double> gap(0.0, 1.2);
  const auto area = [&](double tilt) {
    std::vector<Eigen::Vector3d> a;
    for (int k = 0; k < 200; ++k) {
      const double x = ux(rng);
      const double y = uy(rng);
      a.emplace_back(x, y, saddle.height_at(x, y) + tilt * y + gap(rng));
    }
    return a;
  };
  std::size_t accepted = 0;
  std::size_t rejected = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const std::vector<Eigen::Vector3d> a1 = area(0.02 * (trial % 5));
    const std::vector<Eigen::Vector3d> a2 = area(-0.03 * (trial % 3));
    const double o1 = 0.1 * (trial % 4);
    const double o2 = -0.05 * (trial % 3);
    const PlanTip& second = trial % 6 == 5 ? flat : saddle;
    const double cost = plan_detail::gamma(saddle, a1, o1) + plan_detail::gamma(second, a2, o2);
    for (const double f : {0.3, 0.9, 0.999999, 1.000001, 1.5, std::numeric_limits<double>::infinity()}) {
      for (const plan_detail::GammaOrder order :
           {plan_detail::GammaOrder::farthest_first, plan_detail::GammaOrder::index}) {
        const double limit = f * cost;
        const plan_detail::BoundedGamma ga = plan_detail::gamma_bounded(saddle, a1, limit, o1, order);
        double expected = std::numeric_limits<double>::infinity();
        if (ga.exact) {
          const plan_detail::BoundedGamma gb = plan_detail::gamma_bounded(second, a2, limit - ga.value, o2, order);
          if (gb.exact) expected = ga.value + gb.value;
        }
        const double got = plan_detail::pair_gamma_bounded(saddle, a1, o1, second, a2, o2, limit, order);
        EXPECT_EQ(got, expected) << trial << " " << f;
        (expected == std::numeric_limits<double>::infinity() ? rejected : accepted) += 1;
      }
    }
  }
  EXPECT_GT(accepted, 200U);
  EXPECT_GT(rejected, 200U);
}

}  // namespace
}  // namespace tipforge
