// Synthetic worlds for the localizer's tests and benchmark: grid maps drawn from boxes,
// a ray-casting range finder, drifting skid-steer odometry and a waypoint drive.
// Independent of the project's Python simulator so the C++ core tests stand alone.
#pragma once

#include <cstdint>
#include <functional>
#include <random>
#include <vector>

#include "coverage_nav/localizer/map/likelihood_field.hpp"
#include "coverage_nav/localizer/pose2d.hpp"
#include "coverage_nav/localizer/localizer.hpp"
#include "coverage_nav/localizer/sensors/laser_model.hpp"

namespace coverage_nav {
namespace localizer {
namespace synthetic {

struct GridMap {
  GridGeometry geometry;
  std::vector<int8_t> occupancy;  ///< ROS values: 0 free, 100 occupied

  bool occupiedAt(double x, double y) const;
  /// Fills the axis-aligned box [x0, x1] × [y0, y1] (m) with `value`.
  void fillBox(double x0, double y0, double x1, double y1, int8_t value);
};

/// A walled room of width × height metres (origin at its lower-left corner), wall
/// thickness 0.2 m, with a few asymmetric boxes inside so that no pose is ambiguous.
GridMap makeRoom(double width, double height, double resolution);

/// A long corridor (length × width m) with a few door recesses: a weak-geometry case.
GridMap makeCorridor(double length, double width, double resolution);

/// Ray-cast scan from `sensor_in_map`; `beams` readings over 360°, Gaussian range noise.
/// Misses read range_max + 1 (dropped by the model as "no return").
RangeScan simulateScan(const GridMap& map, const Pose2D& sensor_in_map, int beams,
                       double range_max, double noise_sigma, std::mt19937_64& rng);

/// Odometry that integrates the true motion with a scale bias, a yaw bias (skid-steer
/// slip) and random walk, as a wheel-odometry source would.
class DriftingOdometry {
 public:
  DriftingOdometry(double scale_error, double yaw_scale_error, double trans_noise,
                   double yaw_noise, uint64_t seed);
  /// Advances by the true motion between two ground-truth poses; returns the odom pose.
  const Pose2D& step(const Pose2D& truth_from, const Pose2D& truth_to);
  const Pose2D& pose() const { return pose_; }

 private:
  double scale_, yaw_scale_, trans_noise_, yaw_noise_;
  std::mt19937_64 rng_;
  Pose2D pose_;
};

/// Ground-truth poses at `dt` along a closed loop of waypoints: turn in place toward the
/// next waypoint at `yaw_rate`, then drive straight at `speed`.
std::vector<Pose2D> driveWaypoints(const std::vector<Pose2D>& waypoints, double speed,
                                   double yaw_rate, double dt);

/// What the synthetic robot carries (defaults: config/sim.yaml's noise, a 512-column lidar).
struct SensorSetup {
  int beams = 512;
  double range_max = 35.0;          ///< m
  double range_noise = 0.015;       ///< m, 1 sigma
  double odom_scale_error = 0.01;   ///< odometry reads (1 + e) x the distance driven
  double odom_yaw_scale_error = 0.03;
  double odom_trans_noise = 0.005;  ///< m/sqrt(m)
  double odom_yaw_noise = 0.005;    ///< rad/sqrt(rad)
};

/// A drive: ground truth at a fixed step, a scan every `scan_every` steps, and steps at
/// which the robot is carried off (teleported) without its odometry noticing.
struct Drive {
  std::vector<Pose2D> truth;
  double dt = 0.02;                 ///< s between truth poses
  int scan_every = 5;               ///< 10 Hz scans at dt = 0.02
  std::vector<size_t> teleports;    ///< indices into truth where odometry does not move
};

/// Per scan: time, localizer and odometry errors against the truth, update time.
struct DriveLog {
  std::vector<double> t;            ///< s
  std::vector<double> pos_error;    ///< m (NaN until the localizer has an estimate)
  std::vector<double> yaw_error;    ///< rad
  std::vector<double> odom_error;   ///< m, odometry anchored at the true start pose
  std::vector<double> update_ms;    ///< wall time of each filter update that ran
};

/// Called after each scan with its time (s) and the true pose (e.g. to trace the belief).
using ScanObserver = std::function<void(double t, const Pose2D& truth, const Localizer&)>;

/// Runs the localizer over a drive in `map`; the localizer must already be initialised.
DriveLog replayDrive(Localizer& localizer, const GridMap& map, const Drive& drive,
                     const SensorSetup& sensor, uint64_t seed,
                     const ScanObserver& observer = {});

}  // namespace synthetic
}  // namespace localizer
}  // namespace coverage_nav
