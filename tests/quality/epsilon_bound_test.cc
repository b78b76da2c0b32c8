// EpsilonUpperBound against Qhull's epsilon on random grasps: the hyperplane through the wrench
// points of the facet nearest O gives epsilon itself, and any hyperplane's normal bounds it from
// above (the ball of radius epsilon about O lies in the wrench space).
#include <gtest/gtest.h>

#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "quality/grasp_quality.h"
#include "quality/grasp_wrench_space.h"
#include "tests/quality/test_grasps.h"

namespace trigrasp::quality {
namespace {

TEST(EpsilonUpperBound, NearestFacetGivesEpsilonAndEveryHyperplaneBoundsIt) {
  std::mt19937_64 rng(77);
  QualityOptions o;  // point contacts with friction, m = 8: 24 or 32 wrench points
  WrenchFrame frame;
  frame.torque_scale = 1.0;
  int checked = 0;
  std::vector<int> previous;
  for (int g = 0; g < 400; ++g) {
    const std::vector<Contact> contacts = testing::RandomSphereGrasp(rng, 3 + g % 2, 0.6);
    std::vector<int> facet;
    const GraspQuality q = EvaluateGraspQuality(contacts, o, frame, &facet);
    if (!(q.epsilon > 0)) {
      EXPECT_TRUE(facet.empty());
      continue;
    }
    EXPECT_GE(facet.size(), 6u);
    ++checked;
    const Eigen::Matrix<double, 6, Eigen::Dynamic> w =
        GraspWrenchPoints(ValidateContacts(contacts, o, frame), o, frame);
    // The same hyperplane from the same six points, by Qhull and by an SVD: wrench coordinates
    // are of order 1 here (unit normals, friction 0.5, torque scale 1), so 1e-12 is far above
    // round-off and far below any difference between facets.
    EXPECT_NEAR(EpsilonUpperBound(w, {facet}), q.epsilon, 1e-12) << "grasp " << g;
    std::uniform_int_distribution<int> column(0, static_cast<int>(w.cols()) - 1);
    std::vector<std::vector<int>> others;
    for (int s = 0; s < 20; ++s) {
      std::vector<int> f(6 + s % 3);
      for (int& k : f) k = column(rng);
      others.push_back(f);
    }
    if (!previous.empty() && previous.back() < w.cols()) others.push_back(previous);
    for (const std::vector<int>& f : others) {
      EXPECT_GE(EpsilonUpperBound(w, {f}), q.epsilon - 1e-12) << "grasp " << g;
    }
    // The least over several sets is the least of each.
    others.push_back(facet);
    EXPECT_NEAR(EpsilonUpperBound(w, others), q.epsilon, 1e-12) << "grasp " << g;
    previous = facet;
  }
  EXPECT_GT(checked, 100);  // random sphere grasps with tilt <= 0.6 rad are mostly force closure
}

TEST(EpsilonUpperBound, RejectsIndicesOutsideTheWrenchesAndSkipsDegenerateSets) {
  QualityOptions o;
  WrenchFrame frame;
  frame.torque_scale = 1.0;
  const std::vector<Contact> contacts = testing::SphereEquator({0, 120, 240}, 1.0);
  const Eigen::Matrix<double, 6, Eigen::Dynamic> w = GraspWrenchPoints(contacts, o, frame);
  ASSERT_EQ(w.cols(), 24);
  try {
    EpsilonUpperBound(w, {{0, 1, 2, 3, 4, 24}});
    FAIL() << "index 24 of 24 wrenches accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("wrench index 24"), std::string::npos) << e.what();
  }
  // A repeated point spans no hyperplane; no set at all bounds nothing.
  EXPECT_EQ(EpsilonUpperBound(w, {{0, 0, 1, 2, 3, 4}}), std::numeric_limits<double>::infinity());
  EXPECT_EQ(EpsilonUpperBound(w, {}), std::numeric_limits<double>::infinity());
}

}  // namespace
}  // namespace trigrasp::quality
