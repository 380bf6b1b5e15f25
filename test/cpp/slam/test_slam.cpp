// The Slam facade on a simulated drive: twice round the ring yard with drifting odometry,
// the map frame being the world's (the initial pose is the true start).
#include <gtest/gtest.h>

#include <cmath>

#include "coverage_nav/slam/testing/slam_drive.hpp"

using namespace coverage_nav::slam;
using namespace coverage_nav::slam::testing;

namespace {

struct Drive : ::testing::Test {
  static void SetUpTestSuite() {
    world = new GridMap(makeRingYard(0.05));
    SlamParams params;
    params.initial_pose = ringYardLoop().front();
    slam = new Slam(params);
    report = new DriveReport(runDrive(*slam, *world, ringYardLoop(), DriveSetup{}));
  }
  static void TearDownTestSuite() {
    delete report;
    delete slam;
    delete world;
  }
  static GridMap* world;
  static Slam* slam;
  static DriveReport* report;
};

GridMap* Drive::world = nullptr;
Slam* Drive::slam = nullptr;
DriveReport* Drive::report = nullptr;

}  // namespace

TEST_F(Drive, TrajectoryStaysWithinFiveCentimetresWhereOdometryDriftsMetres) {
  ASSERT_GT(report->final_odom_error, 1.0);  // the drive is hard enough to need SLAM
  const std::vector<TrajectoryPoint> t = slam->trajectory();
  ASSERT_EQ(t.size(), slam->keyframeCount());
  EXPECT_LE(trajectoryRmse(t, *report), 0.05);
  for (size_t k = 1; k < t.size(); ++k) EXPECT_GT(t[k].stamp, t[k - 1].stamp);
}

TEST_F(Drive, ClosesLoopsOnTheSecondLap) {
  EXPECT_GE(slam->loopClosureCount(), 1u);
  EXPECT_EQ(slam->loopClosureCount(), slam->graph().activeLoopEdges());
}

TEST_F(Drive, OccupiedCellsLieOnTheTrueWalls) {
  const OccupancyGridData grid = slam->occupancyGrid();
  EXPECT_GE(occupiedPrecision(grid, *world, 1), 0.9);
  // The grid grew from the default -10..10 m square to the 26 x 20 m yard.
  EXPECT_LE(grid.geometry.origin_x, -10.0 + 1e-9);
  EXPECT_GE(grid.geometry.origin_x + grid.geometry.width * grid.geometry.resolution, 25.8);
  EXPECT_GE(grid.geometry.origin_y + grid.geometry.height * grid.geometry.resolution, 19.8);
}

TEST_F(Drive, PoseIsTheCorrectionAppliedToOdometry) {
  const std::vector<TrajectoryPoint> t = slam->trajectory();
  const Pose2D& last = t.back().pose;
  const Pose2D& truth = report->truth[std::lround(t.back().stamp / report->dt)];
  EXPECT_LT(std::hypot(last.x - truth.x, last.y - truth.y), 0.1);
  // The drive ends at a keyframe or a little after it along the odometry.
  EXPECT_LT(std::hypot(slam->pose().x - report->truth.back().x,
                       slam->pose().y - report->truth.back().y), 0.1);
  EXPECT_TRUE(slam->mapToOdom().isFinite());
}
