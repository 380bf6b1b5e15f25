// Synthetic drives for the SLAM core's tests and benchmark, on the localizer's synthetic
// tools (grid worlds, ray-cast scans, drifting odometry): a yard with a block in the middle
// to drive round, so that a lap comes back to where it started out of sight of it.
#pragma once

#include <cstdint>
#include <vector>

#include "coverage_nav/localizer/testing/synthetic.hpp"
#include "coverage_nav/slam/slam.hpp"

namespace coverage_nav {
namespace slam {
namespace testing {

using localizer::synthetic::GridMap;

/// A 26 x 20 m walled yard with a 14 x 8 m block in its middle and a few boxes and
/// recesses that break its symmetries; origin at the lower-left corner.
GridMap makeRingYard(double resolution);
/// The rectangle round the block, 3 m off the outer walls, from (3, 3) facing +x.
std::vector<Pose2D> ringYardLoop();

struct DriveSetup {
  int laps = 2;
  double speed = 1.0;     ///< m/s (the base's max_vel_x)
  double yaw_rate = 1.0;  ///< rad/s, turning on the spot at the corners
  double dt = 0.02;       ///< s between truth poses
  int scan_every = 5;     ///< a scan every 5 truth poses: 10 Hz
  localizer::synthetic::SensorSetup sensor = defaultSensor();
  uint64_t seed = 1;

  /// cloud_filter's /scan: 360 one-degree bins out to 35 m.
  static localizer::synthetic::SensorSetup defaultSensor() {
    localizer::synthetic::SensorSetup s;
    s.beams = 360;
    return s;
  }
};

struct DriveReport {
  std::vector<Pose2D> truth;       ///< at every dt
  double dt = 0.02;
  std::vector<double> update_ms;   ///< wall time of each addScan that made a keyframe
  std::vector<double> all_ms;      ///< of every addScan
  size_t scans = 0;
  size_t processed = 0;
  double final_odom_error = 0.0;   ///< m, dead reckoning from the true start at the end
};

/// Drives `laps` times round `waypoints` in `map`, feeding every scan to `slam` (whose
/// initial pose should be the first waypoint, the map frame being the world's).
DriveReport runDrive(Slam& slam, const GridMap& map, const std::vector<Pose2D>& waypoints,
                     const DriveSetup& setup);

/// Root mean square position error (m) of the trajectory against the drive's truth.
double trajectoryRmse(const std::vector<TrajectoryPoint>& trajectory, const DriveReport& drive);

/// Share of the grid's occupied cells with a true obstacle within `tolerance` cells.
double occupiedPrecision(const OccupancyGridData& grid, const GridMap& truth, int tolerance);

/// The q-quantile (0..1) of `values` (NaN if empty).
double quantile(std::vector<double> values, double q);

}  // namespace testing
}  // namespace slam
}  // namespace coverage_nav
