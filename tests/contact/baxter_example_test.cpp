// The Baxter example (examples/baxter/job.yaml): 12 contact areas of the six training shapes must
// cluster into K = 3 primitives by the elbow, one per label (edge, corner, curved), as in the
// paper's Fig. 6. Checked for the job's seed and for other sampling seeds.

#include "tipforge/cluster/clustering.hpp"
#include "tipforge/cluster/elbow.hpp"
#include "tipforge/contact/contacts.hpp"
#include "tipforge/contact/difference.hpp"
#include "tipforge/io/job.hpp"

#include "test_support.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <map>
#include <set>
#include <sstream>
#include <string>

namespace tipforge {
namespace {

struct ExampleOutcome {
  ContactSet contacts;
  Eigen::MatrixXd difference;
  ClusteringSweep sweep;
  ElbowResult elbow;
};

ExampleOutcome run_example(const Job& job) {
  ExampleOutcome out;
  out.contacts = extract_contact_areas(load_objects(job), contact_options_from_job(job));
  out.difference = difference_matrix(out.contacts.areas);
  ClusteringOptions options;
  options.seed = job.seed;
  const int k_max = std::min(job.cluster.k_max, static_cast<int>(out.contacts.areas.size()));
  out.sweep = cluster_all_k(out.difference, k_max, options);
  out.elbow = select_elbow_k(out.sweep.w);
  return out;
}

std::string describe_curve(const ExampleOutcome& out) {
  std::ostringstream s;
  s << "W(K):";
  for (double w : out.sweep.w) s << ' ' << w;
  s << "; elbow distances:";
  for (double d : out.elbow.distance) s << ' ' << d;
  s << "; K = " << out.elbow.k << " (" << out.elbow.reason << ")";
  return s.str();
}

/// Each label's areas share one class and the labels' classes differ.
void expect_labels_separated(const ExampleOutcome& out, int k) {
  const std::vector<int>& assignment = out.sweep.results.at(static_cast<std::size_t>(k - 1)).assignment;
  std::map<std::string, std::set<int>> classes_of_label;
  for (std::size_t a = 0; a < out.contacts.areas.size(); ++a) {
    classes_of_label[out.contacts.areas[a].label].insert(assignment[a]);
  }
  ASSERT_EQ(classes_of_label.size(), 3U);
  std::set<int> used;
  for (const auto& [label, classes] : classes_of_label) {
    EXPECT_EQ(classes.size(), 1U) << "label '" << label << "' is split over classes";
    used.insert(*classes.begin());
  }
  EXPECT_EQ(used.size(), 3U) << "two labels share a class";
}

Job baxter_job() {
  return load_job(testing::source_dir() / "examples" / "baxter" / "job.yaml");
}

TEST(BaxterExample, TwelveLabelledAreas) {
  const Job job = baxter_job();
  ASSERT_EQ(job.objects.size(), 6U);
  const ContactSet contacts = extract_contact_areas(load_objects(job), contact_options_from_job(job));
  ASSERT_EQ(contacts.areas.size(), 12U);
  std::map<std::string, int> per_label;
  for (const ContactArea& area : contacts.areas) {
    ++per_label[area.label];
    EXPECT_GE(area.size(), static_cast<std::size_t>(job.grasping.min_area_points)) << area.describe();
  }
  EXPECT_EQ(per_label["edge"], 4);
  EXPECT_EQ(per_label["corner"], 4);
  EXPECT_EQ(per_label["curved"], 4);
  // The grasps are symmetric: the two areas of a grasp are (nearly) the same surface or mirror images.
  const Eigen::MatrixXd d = difference_matrix(contacts.areas);
  for (Eigen::Index g = 0; g < 6; ++g) EXPECT_LT(d(2 * g, 2 * g + 1), 0.5) << contacts.areas[2 * g].describe();
}

TEST(BaxterExample, ElbowChoosesThreePrimitivesOnePerLabel) {
  const Job job = baxter_job();
  const ExampleOutcome out = run_example(job);
  std::printf("baxter example, seed %llu: %s\n", static_cast<unsigned long long>(job.seed),
              describe_curve(out).c_str());
  ::testing::Test::RecordProperty("w_curve", describe_curve(out));
  EXPECT_EQ(out.elbow.k, 3) << describe_curve(out);
  EXPECT_TRUE(out.sweep.all_optimal);
  expect_labels_separated(out, 3);
  // A margin, not a coin toss: K = 3 is clearly farther from the chord than K = 2 and K = 4.
  ASSERT_GE(out.elbow.distance.size(), 4U);
  EXPECT_GT(out.elbow.distance[2], 1.1 * out.elbow.distance[1]) << describe_curve(out);
  EXPECT_GT(out.elbow.distance[2], 1.1 * out.elbow.distance[3]) << describe_curve(out);
}

TEST(BaxterExample, RobustToTheSamplingSeed) {
  Job job = baxter_job();
  for (const std::uint64_t seed : {2ULL, 3ULL, 11ULL}) {
    job.seed = seed;
    const ExampleOutcome out = run_example(job);
    EXPECT_EQ(out.elbow.k, 3) << "seed " << seed << ": " << describe_curve(out);
    expect_labels_separated(out, 3);
  }
}

}  // namespace
}  // namespace tipforge
