// Bad input never crashes and never makes a keyframe: unusable layouts and blind scans are
// refused with a reason; NaN / -inf beams are skipped and +inf beams only clear space.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "coverage_nav/localizer/testing/synthetic.hpp"
#include "coverage_nav/slam/slam.hpp"

using namespace coverage_nav::slam;
using coverage_nav::localizer::synthetic::makeRoom;
using coverage_nav::localizer::synthetic::simulateScan;

namespace {

const float kInf = std::numeric_limits<float>::infinity();

RangeScan goodScan() {
  std::mt19937_64 rng(5);
  return simulateScan(makeRoom(12.0, 10.0, 0.05), Pose2D{4.0, 3.0, 0.2}, 360, 35.0, 0.01, rng);
}

}  // namespace

TEST(ScanLayout, AcceptsOurFullCircleScansAndRefusesMismatches) {
  // cloud_filter: angle_min -pi, angle_max pi, 1 degree, 360 beams (no repeated closing beam).
  EXPECT_EQ(checkScanLayout(-M_PI, M_PI, 2 * M_PI / 360, 360, 0), "");
  EXPECT_EQ(checkScanLayout(-M_PI, M_PI - 2 * M_PI / 360, 2 * M_PI / 360, 360, 360), "");
  EXPECT_NE(checkScanLayout(-M_PI, M_PI, 2 * M_PI / 360, 200, 0).find("size mismatch"), std::string::npos);
  EXPECT_NE(checkScanLayout(-M_PI, M_PI, 2 * M_PI / 360, 360, 10).find("intensities"), std::string::npos);
  EXPECT_EQ(checkScanLayout(-M_PI, M_PI, 0.0, 360, 0), "angle_increment is 0");
  EXPECT_NE(checkScanLayout(NAN, M_PI, 0.01, 360, 0), "");
  EXPECT_NE(checkScanLayout(-M_PI, M_PI, 1e-12, 360, 0), "");
  EXPECT_EQ(checkScanLayout(-M_PI, M_PI, 2 * M_PI / 360, 0, 0), "no ranges");
}

TEST(BadScans, UnusableScansAreRefusedAndAddNoKeyframe) {
  Slam slam(SlamParams{});
  std::vector<RangeScan> bad;
  RangeScan s = goodScan();
  s.angle_increment = 0.0;
  bad.push_back(s);
  s = goodScan();
  s.angle_increment = NAN;
  bad.push_back(s);
  s = goodScan();
  s.ranges.clear();
  bad.push_back(s);
  s = goodScan();
  for (float& r : s.ranges) r = NAN;  // no finite return at all
  bad.push_back(s);
  s = goodScan();
  for (float& r : s.ranges) r = kInf;  // nothing in range: blind, not "all free"
  bad.push_back(s);
  s = goodScan();
  for (float& r : s.ranges) r = -kInf;
  bad.push_back(s);
  s = goodScan();
  s.range_max = NAN;
  bad.push_back(s);
  s = goodScan();
  s.sensor_pose.yaw = NAN;
  bad.push_back(s);
  for (const RangeScan& scan : bad) {
    const AddScanResult r = slam.addScan(Pose2D{}, scan, 0.0);
    EXPECT_EQ(r.outcome, ScanOutcome::kRefused);
    EXPECT_FALSE(r.reason.empty());
  }
  EXPECT_FALSE(slam.initialized());
  EXPECT_EQ(slam.keyframeCount(), 0u);
  // Nor are odometry poses or stamps that are not numbers.
  EXPECT_EQ(slam.addScan(Pose2D{NAN, 0.0, 0.0}, goodScan(), 0.0).outcome, ScanOutcome::kRefused);
  EXPECT_EQ(slam.addScan(Pose2D{}, goodScan(), NAN).outcome, ScanOutcome::kRefused);
  EXPECT_EQ(slam.keyframeCount(), 0u);
}

TEST(BadScans, ScansWithSomeBadBeamsAreUsedWithoutThem) {
  RangeScan s = goodScan();
  for (size_t i = 0; i < s.ranges.size(); i += 3) s.ranges[i] = NAN;
  for (size_t i = 1; i < s.ranges.size(); i += 7) s.ranges[i] = -kInf;
  for (size_t i = 2; i < s.ranges.size(); i += 11) s.ranges[i] = kInf;
  PreparedScan prepared;
  ASSERT_EQ(prepareScan(s, RangeLimits{}, prepared), "");
  for (const Point2& p : prepared.points) EXPECT_TRUE(std::isfinite(p.x) && std::isfinite(p.y));
  size_t clear_only = 0;
  for (const MapBeam& b : prepared.beams) clear_only += !b.hit;
  EXPECT_EQ(clear_only, 33u);  // the +inf beams (set last, so all 33 of them stay +inf)
  Slam slam(SlamParams{});
  EXPECT_EQ(slam.addScan(Pose2D{}, s, 0.0).outcome, ScanOutcome::kProcessed);
  EXPECT_EQ(slam.keyframeCount(), 1u);
}

TEST(BadScans, FarHitsOnlyClearSpaceUpToMaxUrange) {
  RangeScan s;
  s.angle_min = 0.0;
  s.angle_increment = 0.1;
  s.range_min = 0.3;
  s.range_max = 35.0;
  s.ranges = {5.0f, 25.0f, 40.0f, kInf, 0.1f};
  RangeLimits limits;
  limits.max_usable_range = 20.0;
  PreparedScan p;
  ASSERT_EQ(prepareScan(s, limits, p), "");
  ASSERT_EQ(p.points.size(), 1u);  // only the 5 m hit is matched
  ASSERT_EQ(p.beams.size(), 4u);   // the 0.1 m reading is too close to say anything
  EXPECT_TRUE(p.beams[0].hit);
  for (int i = 1; i < 4; ++i) {
    EXPECT_FALSE(p.beams[i].hit);
    EXPECT_NEAR(std::hypot(p.beams[i].x, p.beams[i].y), 20.0, 1e-4);
  }
  limits.max_range = 10.0;  // maxRange below the scan's own: 25 m reads as no return
  ASSERT_EQ(prepareScan(s, limits, p), "");
  EXPECT_NEAR(std::hypot(p.beams[1].x, p.beams[1].y), 10.0, 1e-4);
}

TEST(BadScans, ShortRunsOfNoReturnBetweenHitsClearOnlyToTheHits) {
  RangeScan s;
  s.angle_min = -M_PI;
  s.angle_increment = 2 * M_PI / 360;
  s.range_min = 0.3;
  s.range_max = 35.0;
  s.ranges.assign(360, 3.0f);
  s.ranges[10] = kInf;                          // a one-bin dropout in a wall 3 m away
  s.ranges[20] = s.ranges[21] = s.ranges[22] = kInf;
  s.ranges[22] = 2.5f;                          // ... two bins, the nearer side 2.5 m
  for (int i = 100; i < 110; ++i) s.ranges[i] = kInf;  // a real opening: 10 bins
  s.ranges[359] = s.ranges[0] = kInf;           // a dropout across the wrap of a full circle
  PreparedScan p;
  ASSERT_EQ(prepareScan(s, RangeLimits{}, p), "");
  auto reach = [&](size_t beam) {
    // Beams are kept in order; all 360 say something here.
    return std::hypot(p.beams[beam].x, p.beams[beam].y);
  };
  ASSERT_EQ(p.beams.size(), 360u);
  EXPECT_NEAR(reach(10), 3.0, 1e-4);
  EXPECT_NEAR(reach(20), 2.5, 1e-4);
  EXPECT_NEAR(reach(21), 2.5, 1e-4);
  EXPECT_NEAR(reach(0), 3.0, 1e-4);
  EXPECT_NEAR(reach(359), 3.0, 1e-4);
  for (int i = 100; i < 110; ++i) EXPECT_NEAR(reach(i), 20.0, 1e-4);  // maxUrange
  for (int i : {0, 10, 20, 21, 100, 359}) EXPECT_FALSE(p.beams[i].hit);
}

TEST(ScanPreparation, HitsOnAWallSeenAtGrazingAnglesWeighLess) {
  // A straight wall 2 m to the left (y = 2), scanned in 1-degree bins over 180 degrees.
  RangeScan s;
  s.angle_min = 0.01;
  s.angle_increment = M_PI / 180.0;
  s.range_min = 0.3;
  s.range_max = 35.0;
  for (int i = 0; i < 178; ++i) {
    const double a = s.angle_min + i * s.angle_increment;
    s.ranges.push_back(static_cast<float>(std::min(2.0 / std::sin(a), 30.0)));
  }
  RangeLimits limits;
  limits.max_usable_range = 30.0;
  limits.max_bearing_offset = 0.025;
  PreparedScan p;
  ASSERT_EQ(prepareScan(s, limits, p), "");
  // Square on: the bearing error moves the point along the wall only.
  EXPECT_FLOAT_EQ(p.beams[89].weight, 1.0f);
  // At 20 m along the wall, half a degree of bearing is ~17 cm across it.
  const size_t grazing = 5;  // ~5.5 degrees: range ~21 m
  ASSERT_TRUE(p.beams[grazing].hit);
  EXPECT_LT(p.beams[grazing].weight, 0.25f);
  EXPECT_GT(p.beams[grazing].weight, 0.0f);
  limits.max_bearing_offset = 0.0;  // off: every hit weighs 1
  ASSERT_EQ(prepareScan(s, limits, p), "");
  for (const MapBeam& b : p.beams) EXPECT_FLOAT_EQ(b.weight, b.hit ? 1.0f : 0.0f);
}
