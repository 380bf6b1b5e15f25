// Unusable settings are refused by the name the node reads them under.
#include <gtest/gtest.h>

#include <cmath>

#include "coverage_nav/slam/slam_params.hpp"

using namespace coverage_nav::slam;

namespace {

bool names(const std::vector<std::string>& errors, const std::string& name) {
  for (const std::string& e : errors)
    if (e.rfind(name, 0) == 0) return true;
  return false;
}

}  // namespace

TEST(SlamParams, DefaultsAreValid) { EXPECT_TRUE(validateParams(SlamParams{}).empty()); }

TEST(SlamParams, BadValuesAreNamed) {
  SlamParams p;
  p.map.resolution = -0.05;
  p.update.linear_update = NAN;
  p.map.xmin = 5.0;
  p.map.xmax = -5.0;
  p.map.occ_thresh = 1.5;
  p.loop.minimum_response = -0.1;
  p.initial_pose.yaw = INFINITY;
  p.range.max_range = 10.0;
  p.range.max_usable_range = 20.0;
  const std::vector<std::string> e = validateParams(p);
  EXPECT_TRUE(names(e, "delta must be"));
  EXPECT_TRUE(names(e, "linearUpdate must be"));
  EXPECT_TRUE(names(e, "xmin (5) must be < xmax (-5)"));
  EXPECT_TRUE(names(e, "occ_thresh"));
  EXPECT_TRUE(names(e, "loop_match_minimum_response_fine"));
  EXPECT_TRUE(names(e, "initial_pose_a"));
  EXPECT_TRUE(names(e, "maxUrange must be <= maxRange"));
  EXPECT_EQ(e.size(), 7u);
}

TEST(SlamParams, TemporalUpdateMayBeNegativeButNotNaN) {
  SlamParams p;
  p.update.temporal_update = -1.0;
  EXPECT_TRUE(validateParams(p).empty());
  p.update.temporal_update = NAN;
  EXPECT_TRUE(names(validateParams(p), "temporalUpdate"));
}
