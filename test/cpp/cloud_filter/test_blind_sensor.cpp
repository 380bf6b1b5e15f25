// A cloud without a valid return (empty, all NaN or zero, all too near, all isolated) is a
// blind sensor: CloudFilter::blindness() names why, and is "" for any cloud that saw
// something, an open field of bare ground included (its all-empty scan is the truth).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include <Eigen/Geometry>

#include "coverage_nav/cloud_filter.h"

using namespace coverage_nav;

namespace {

const float kNan = std::numeric_limits<float>::quiet_NaN();
const float kInf = std::numeric_limits<float>::infinity();

Cloud organized(int width, int height, const pcl::PointXYZ& p) {
  Cloud c;
  c.points.assign(static_cast<std::size_t>(width) * height, p);
  c.width = width;
  c.height = height;
  return c;
}

// What the filter says of `cloud` after filtering it (sensor 0.5 m above base_link).
std::string blindnessOf(const Cloud& cloud, CloudFilterParams p = CloudFilterParams()) {
  CloudFilter filter(p);
  Eigen::Isometry3f mount = Eigen::Isometry3f::Identity();
  mount.translation() = Eigen::Vector3f(0.f, 0.f, 0.5f);
  Cloud obstacles, flat;
  filter.filter(cloud, mount, obstacles, flat);
  return filter.blindness(cloud);
}

bool says(const std::string& text, const std::string& word) { return text.find(word) != std::string::npos; }

}  // namespace

TEST(BlindSensor, EmptyCloudsAreBlindWithTheirShapeNamed) {
  const std::string none = blindnessOf(Cloud());
  EXPECT_TRUE(says(none, "empty cloud (0 x 0 points)")) << none;
  const std::string one_by_zero = blindnessOf(organized(1, 0, pcl::PointXYZ()));
  EXPECT_TRUE(says(one_by_zero, "empty cloud (1 x 0 points)")) << one_by_zero;
}

TEST(BlindSensor, AllNanInfiniteOrZeroReturnsAreBlind) {
  for (const pcl::PointXYZ& p : {pcl::PointXYZ(kNan, kNan, kNan), pcl::PointXYZ(kInf, 0.f, 0.f),
                                 pcl::PointXYZ(0.f, 0.f, 0.f), pcl::PointXYZ(1.f, kNan, 0.f)}) {
    const std::string why = blindnessOf(organized(512, 32, p));
    EXPECT_TRUE(says(why, "no finite return in 16384 points")) << why;
  }
}

TEST(BlindSensor, ACoveredLidarWithEveryReturnTooNearIsBlind) {
  const std::string why = blindnessOf(organized(512, 32, pcl::PointXYZ(0.05f, 0.f, 0.f)));
  EXPECT_TRUE(says(why, "none of 16384 finite returns within the range band [0.30, 35.00] m")) << why;
}

TEST(BlindSensor, OnlyIsolatedReturnsAreBlindWhenOutliersAreRemoved) {
  Cloud c = organized(512, 32, pcl::PointXYZ(kNan, kNan, kNan));
  c.points[100] = pcl::PointXYZ(2.f, 0.f, 0.f);  // one dust return
  const std::string why = blindnessOf(c);
  EXPECT_TRUE(says(why, "all 1 returns in the range band are isolated")) << why;
  CloudFilterParams keep_all;
  keep_all.outlier_removal = false;
  EXPECT_EQ(blindnessOf(c, keep_all), "");  // then the return is a measurement
}

TEST(BlindSensor, BareGroundAndARealSceneAreNotBlind) {
  // 8 beams onto flat ground 0.5 m below the sensor, 2-4 m out: no obstacle, a true empty scan.
  Cloud ground;
  for (int r = 0; r < 8; ++r)
    for (int k = 0; k < 64; ++k) {
      const float a = float(2.0 * M_PI * k / 64), d = 2.f + 0.25f * r;
      ground.push_back(pcl::PointXYZ(d * std::cos(a), d * std::sin(a), -0.5f));
    }
  ground.width = 64;
  ground.height = 8;
  EXPECT_EQ(blindnessOf(ground), "");
  // Half NaN (no return above the horizon) is a normal lidar cloud.
  Cloud half = ground;
  for (std::size_t i = 0; i < half.size(); i += 2) half.points[i] = pcl::PointXYZ(kNan, kNan, kNan);
  CloudFilterParams p;
  p.outlier_removal = false;
  EXPECT_EQ(blindnessOf(half, p), "");
}
