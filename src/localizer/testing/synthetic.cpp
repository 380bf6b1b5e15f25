#include "coverage_nav/localizer/testing/synthetic.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

namespace coverage_nav {
namespace localizer {
namespace synthetic {

bool GridMap::occupiedAt(double x, double y) const {
  const int ix = geometry.cellX(x), iy = geometry.cellY(y);
  return geometry.contains(ix, iy) && occupancy[geometry.index(ix, iy)] >= kOccupiedAtLeast;
}

void GridMap::fillBox(double x0, double y0, double x1, double y1, int8_t value) {
  const GridGeometry& g = geometry;
  for (int iy = std::max(0, g.cellY(y0)); iy <= std::min(g.height - 1, g.cellY(y1)); ++iy)
    for (int ix = std::max(0, g.cellX(x0)); ix <= std::min(g.width - 1, g.cellX(x1)); ++ix)
      occupancy[g.index(ix, iy)] = value;
}

namespace {

GridMap emptyGrid(double width, double height, double resolution) {
  GridMap m;
  m.geometry.resolution = resolution;
  m.geometry.width = static_cast<int>(std::ceil(width / resolution));
  m.geometry.height = static_cast<int>(std::ceil(height / resolution));
  m.occupancy.assign(static_cast<size_t>(m.geometry.width) * m.geometry.height, 0);
  return m;
}

void addWalls(GridMap& m, double width, double height, double t) {
  m.fillBox(0, 0, width, t, 100);
  m.fillBox(0, height - t, width, height, 100);
  m.fillBox(0, 0, t, height, 100);
  m.fillBox(width - t, 0, width, height, 100);
}

}  // namespace

GridMap makeRoom(double width, double height, double resolution) {
  GridMap m = emptyGrid(width, height, resolution);
  addWalls(m, width, height, 0.2);
  // Boxes of different sizes at scattered places break the room's symmetries.
  m.fillBox(0.25 * width, 0.30 * height, 0.25 * width + 1.0, 0.30 * height + 0.6, 100);
  m.fillBox(0.65 * width, 0.70 * height, 0.65 * width + 0.5, 0.70 * height + 1.4, 100);
  m.fillBox(0.75 * width, 0.20 * height, 0.75 * width + 0.4, 0.20 * height + 0.4, 100);
  m.fillBox(0.20 * width, 0.75 * height, 0.20 * width + 0.3, 0.75 * height + 0.3, 100);
  return m;
}

GridMap makeCorridor(double length, double width, double resolution) {
  GridMap m = emptyGrid(length, width + 2.0, resolution);
  const double y0 = 1.0, y1 = 1.0 + width;
  m.fillBox(0, 0, length, y0, 100);
  m.fillBox(0, y1, length, width + 2.0, 100);
  m.fillBox(0, 0, 0.3, width + 2.0, 100);
  m.fillBox(length - 0.3, 0, length, width + 2.0, 100);
  // Recesses at irregular spacing are the only features along the corridor.
  for (double x : {0.13, 0.31, 0.52, 0.58, 0.83}) {
    m.fillBox(x * length, y1, x * length + 1.0, y1 + 0.5, 0);
  }
  m.fillBox(0.42 * length, y0 - 0.6, 0.42 * length + 1.5, y0, 0);
  return m;
}

RangeScan simulateScan(const GridMap& map, const Pose2D& sensor, int beams, double range_max,
                       double noise_sigma, std::mt19937_64& rng) {
  RangeScan scan;
  scan.angle_min = -M_PI;
  scan.angle_increment = 2.0 * M_PI / beams;
  scan.range_min = 0.1;
  scan.range_max = range_max;
  std::normal_distribution<double> noise(0.0, noise_sigma);
  const double step = 0.25 * map.geometry.resolution;  // fine steps: sub-cell hit points
  for (int i = 0; i < beams; ++i) {
    const double a = sensor.yaw + scan.angle_min + i * scan.angle_increment;
    const double c = std::cos(a), s = std::sin(a);
    double r = scan.range_min;
    while (r < range_max && !map.occupiedAt(sensor.x + r * c, sensor.y + r * s)) r += step;
    scan.ranges.push_back(r < range_max ? static_cast<float>(r + noise(rng))
                                        : static_cast<float>(range_max + 1.0));
  }
  return scan;
}

DriftingOdometry::DriftingOdometry(double scale_error, double yaw_scale_error,
                                   double trans_noise, double yaw_noise, uint64_t seed)
    : scale_(1.0 + scale_error),
      yaw_scale_(1.0 + yaw_scale_error),
      trans_noise_(trans_noise),
      yaw_noise_(yaw_noise),
      rng_(seed) {}

const Pose2D& DriftingOdometry::step(const Pose2D& from, const Pose2D& to) {
  const Pose2D rel = between(from, to);
  const double dist = std::hypot(rel.x, rel.y);
  std::normal_distribution<double> n01(0.0, 1.0);
  // Random walks grow with the square root of the motion, biases with the motion.
  const double k = scale_ + trans_noise_ * n01(rng_) / std::sqrt(std::max(dist, 1e-9));
  const double dyaw = rel.yaw * yaw_scale_ +
                      yaw_noise_ * std::sqrt(std::fabs(rel.yaw)) * n01(rng_);
  pose_ = compose(pose_, Pose2D{rel.x * k, rel.y * k, dyaw});
  return pose_;
}

std::vector<Pose2D> driveWaypoints(const std::vector<Pose2D>& waypoints, double speed,
                                   double yaw_rate, double dt) {
  std::vector<Pose2D> out;
  if (waypoints.empty()) return out;
  Pose2D p = waypoints.front();
  out.push_back(p);
  for (size_t w = 1; w <= waypoints.size(); ++w) {
    const Pose2D& goal = waypoints[w % waypoints.size()];
    const double heading = std::atan2(goal.y - p.y, goal.x - p.x);
    while (std::fabs(angleDiff(heading, p.yaw)) > 1e-9) {
      const double turn = std::clamp(angleDiff(heading, p.yaw), -yaw_rate * dt, yaw_rate * dt);
      p.yaw = normalizeAngle(p.yaw + turn);
      out.push_back(p);
    }
    double left = std::hypot(goal.x - p.x, goal.y - p.y);
    while (left > 1e-9) {
      const double d = std::min(left, speed * dt);
      p.x += d * std::cos(p.yaw);
      p.y += d * std::sin(p.yaw);
      left -= d;
      out.push_back(p);
    }
  }
  return out;
}

DriveLog replayDrive(Localizer& localizer, const GridMap& map, const Drive& drive,
                     const SensorSetup& sensor, uint64_t seed, const ScanObserver& observer) {
  DriftingOdometry odom(sensor.odom_scale_error, sensor.odom_yaw_scale_error,
                        sensor.odom_trans_noise, sensor.odom_yaw_noise, seed);
  std::mt19937_64 rng(seed + 1);
  const Pose2D start = drive.truth.front();
  size_t next_teleport = 0;
  DriveLog log;
  for (size_t i = 0; i < drive.truth.size(); ++i) {
    const bool carried = next_teleport < drive.teleports.size() && drive.teleports[next_teleport] == i;
    if (carried) ++next_teleport;
    if (i > 0 && !carried) odom.step(drive.truth[i - 1], drive.truth[i]);
    if (i % drive.scan_every != 0) continue;
    const RangeScan scan = simulateScan(map, drive.truth[i], sensor.beams, sensor.range_max,
                                        sensor.range_noise, rng);
    const auto t0 = std::chrono::steady_clock::now();
    if (localizer.processScan(odom.pose(), scan))
      log.update_ms.push_back(
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    const Pose2D& truth = drive.truth[i];
    const Pose2D est = compose(localizer.mapToOdom(), odom.pose());
    const Pose2D dead = compose(start, odom.pose());
    const bool known = localizer.hasEstimate();
    log.t.push_back(i * drive.dt);
    log.pos_error.push_back(known ? std::hypot(est.x - truth.x, est.y - truth.y) : NAN);
    log.yaw_error.push_back(known ? std::fabs(angleDiff(est.yaw, truth.yaw)) : NAN);
    log.odom_error.push_back(std::hypot(dead.x - truth.x, dead.y - truth.y));
    if (observer) observer(log.t.back(), truth, localizer);
  }
  return log;
}

}  // namespace synthetic
}  // namespace localizer
}  // namespace coverage_nav
