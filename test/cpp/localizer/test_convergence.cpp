// The whole localizer on synthetic drives: tracking accuracy against drifting odometry,
// global localization and kidnap recovery, with ray-cast scans on synthetic maps.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "coverage_nav/localizer/localizer.hpp"
#include "coverage_nav/localizer/testing/synthetic.hpp"

using namespace coverage_nav::localizer;
using namespace coverage_nav::localizer::synthetic;

namespace {

LocalizerParams testParams() {
  LocalizerParams p;
  p.seed = 42;
  return p;
}

Localizer makeLocalizer(const GridMap& map, const LocalizerParams& params = testParams()) {
  Localizer loc(params);
  loc.setMap(map.geometry, map.occupancy);
  return loc;
}

double mean(const std::vector<double>& v, size_t from = 0) {
  double s = 0;
  for (size_t i = from; i < v.size(); ++i) s += v[i];
  return s / std::max<size_t>(1, v.size() - from);
}

// Loop through a room with sharp turns, twice: the odometry's yaw bias builds up.
Drive roomDrive() {
  const std::vector<Pose2D> wp = {{1.5, 1.5, 0}, {10.0, 1.5, 0}, {10.0, 8.0, 0}, {6.0, 4.5, 0},
                                  {1.5, 8.0, 0}};
  Drive d;
  d.truth = driveWaypoints(wp, 1.0, 1.0, d.dt);
  const std::vector<Pose2D> again(d.truth.begin() + 1, d.truth.end());
  d.truth.insert(d.truth.end(), again.begin(), again.end());
  return d;
}

// First scan index at or after `t0` from which the error stays within bounds.
double settledAfter(const DriveLog& log, double t0, double max_pos, double max_yaw) {
  double settled = INFINITY;
  for (size_t i = log.t.size(); i-- > 0 && log.t[i] >= t0;) {
    if (!(log.pos_error[i] <= max_pos && log.yaw_error[i] <= max_yaw)) break;
    settled = log.t[i];
  }
  return settled - t0;
}

}  // namespace

TEST(LocalizerConvergence, TracksARoomDriveMuchBetterThanOdometry) {
  const GridMap map = makeRoom(12.0, 10.0, 0.05);
  const Drive drive = roomDrive();
  Localizer loc = makeLocalizer(map);
  loc.setPose(drive.truth.front(), Eigen::Vector3d(0.01, 0.01, 0.003).asDiagonal());
  const DriveLog log = replayDrive(loc, map, drive, SensorSetup{}, 7);
  const double max_err = *std::max_element(log.pos_error.begin(), log.pos_error.end());
  EXPECT_LE(mean(log.pos_error), 0.05);
  EXPECT_LE(mean(log.yaw_error) * 180 / M_PI, 1.0);
  EXPECT_LE(max_err, 0.20);
  EXPECT_GE(log.odom_error.back(), 5.0 * log.pos_error.back());
  EXPECT_GT(log.odom_error.back(), 0.3);  // the drive is long enough for odometry to drift
}

TEST(LocalizerConvergence, TracksAlongACorridorWithFewFeatures) {
  const GridMap map = makeCorridor(30.0, 3.0, 0.05);
  Drive drive;
  drive.truth = driveWaypoints({{1.0, 2.5, 0}, {28.5, 2.5, 0}}, 1.0, 1.0, drive.dt);
  Localizer loc = makeLocalizer(map);
  loc.setPose(drive.truth.front(), Eigen::Vector3d(0.01, 0.01, 0.003).asDiagonal());
  const DriveLog log = replayDrive(loc, map, drive, SensorSetup{}, 8);
  EXPECT_LE(mean(log.pos_error), 0.08);
  EXPECT_LE(*std::max_element(log.pos_error.begin(), log.pos_error.end()), 0.30);
}

TEST(LocalizerConvergence, GlobalLocalizationConvergesWhileDriving) {
  const GridMap map = makeRoom(12.0, 10.0, 0.05);
  const Drive drive = roomDrive();
  LocalizerParams params = testParams();
  params.filter.max_particles = 8000;
  Localizer loc = makeLocalizer(map, params);
  ASSERT_TRUE(loc.globalLocalization());
  const DriveLog log = replayDrive(loc, map, drive, SensorSetup{}, 9);
  EXPECT_LE(settledAfter(log, 0.0, 0.25, 0.25), 30.0);
}

// 20 x 16 m, point-symmetric about its centre but for one thin wall near the right side
// (as maps/circuit): a uniform spread settles on the true pose or its mirror image by
// chance, and the mirror must be given up once the thin wall comes into view.
GridMap makeNearSymmetricHall() {
  GridMap m = makeRoom(20.0, 16.0, 0.05);
  m.occupancy.assign(m.occupancy.size(), 0);
  m.fillBox(0, 0, 20, 0.2, 100);
  m.fillBox(0, 15.8, 20, 16, 100);
  m.fillBox(0, 0, 0.2, 16, 100);
  m.fillBox(19.8, 0, 20, 16, 100);
  m.fillBox(8.0, 6.0, 12.0, 10.0, 100);   // central block
  m.fillBox(0.2, 12.5, 2.5, 15.8, 100);   // corner blocks, point mirrors of each other
  m.fillBox(17.5, 0.2, 19.8, 3.5, 100);
  m.fillBox(18.0, 8.5, 18.2, 14.0, 100);  // the thin wall: the only asymmetry
  return m;
}

TEST(LocalizerConvergence, GlobalLocalizationGivesUpTheMirrorModeOfANearSymmetricHall) {
  const GridMap map = makeNearSymmetricHall();
  Drive drive;
  drive.truth = driveWaypoints({{4.0, 2.5, 0}, {4.0, 13.5, 0}, {16.0, 13.5, 0}, {16.0, 2.5, 0}},
                               1.0, 1.0, drive.dt);
  drive.truth.resize(static_cast<size_t>(45.0 / drive.dt));
  // Seeds whose spread settles on the mirror first (measured: settled after 27.2, 13.3 and
  // 23.9 s; the thin wall comes into view at about 19 s).
  for (uint64_t seed : {2, 3, 4}) {
    LocalizerParams params = testParams();
    params.seed = seed;
    Localizer loc = makeLocalizer(map, params);
    ASSERT_TRUE(loc.globalLocalization());
    const DriveLog log = replayDrive(loc, map, drive, SensorSetup{}, seed);
    EXPECT_LE(settledAfter(log, 0.0, 0.25, 0.25), 30.0) << "seed " << seed;
  }
}

TEST(LocalizerConvergence, RecoversFromAKidnap) {
  const GridMap map = makeRoom(12.0, 10.0, 0.05);
  Drive drive = roomDrive();
  // At 20 s the robot is carried to the point-mirrored pose; odometry does not see it.
  const size_t at = static_cast<size_t>(20.0 / drive.dt);
  for (size_t i = at; i < drive.truth.size(); ++i) {
    const Pose2D p = drive.truth[i];
    drive.truth[i] = Pose2D{12.0 - p.x, 10.0 - p.y, normalizeAngle(p.yaw + M_PI)};
  }
  drive.teleports.push_back(at);
  Localizer loc = makeLocalizer(map);
  loc.setPose(drive.truth.front(), Eigen::Vector3d(0.01, 0.01, 0.003).asDiagonal());
  const DriveLog log = replayDrive(loc, map, drive, SensorSetup{}, 10);
  EXPECT_GT(*std::max_element(log.pos_error.begin(), log.pos_error.end()), 1.0);  // was lost
  EXPECT_LE(settledAfter(log, 20.0, 0.25, 0.25), 30.0);
}

TEST(LocalizerConvergence, SameSeedSameRun) {
  const GridMap map = makeRoom(12.0, 10.0, 0.05);
  Drive drive = roomDrive();
  drive.truth.resize(1000);
  auto run = [&] {
    Localizer loc = makeLocalizer(map);
    loc.setPose(drive.truth.front(), Eigen::Vector3d(0.01, 0.01, 0.003).asDiagonal());
    return replayDrive(loc, map, drive, SensorSetup{}, 3).pos_error;
  };
  EXPECT_EQ(run(), run());
}

TEST(LocalizerBadInput, NeverReportsNaN) {
  const GridMap map = makeRoom(12.0, 10.0, 0.05);
  Localizer loc = makeLocalizer(map);
  RangeScan scan;
  scan.range_max = 30.0;
  scan.ranges.assign(100, NAN);
  EXPECT_FALSE(loc.processScan(Pose2D{}, scan));  // not initialised
  loc.setPose(Pose2D{3, 3, 0}, Eigen::Matrix3d::Identity() * 0.01);
  EXPECT_FALSE(loc.processScan(Pose2D{NAN, 0, 0}, scan));
  EXPECT_TRUE(loc.processScan(Pose2D{}, scan));  // no usable beam: motion only
  EXPECT_TRUE(loc.estimate().mean.isFinite());
  EXPECT_TRUE(loc.mapToOdom().isFinite());
  Localizer no_map(testParams());
  EXPECT_FALSE(no_map.globalLocalization());
}
