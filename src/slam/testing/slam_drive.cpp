#include "coverage_nav/slam/testing/slam_drive.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

namespace coverage_nav {
namespace slam {
namespace testing {

using localizer::synthetic::DriftingOdometry;
using localizer::synthetic::driveWaypoints;
using localizer::synthetic::simulateScan;

GridMap makeRingYard(double resolution) {
  const double w = 26.0, h = 20.0, t = 0.2;
  GridMap m;
  m.geometry.resolution = resolution;
  m.geometry.width = static_cast<int>(std::ceil(w / resolution));
  m.geometry.height = static_cast<int>(std::ceil(h / resolution));
  m.occupancy.assign(static_cast<size_t>(m.geometry.width) * m.geometry.height, 0);
  m.fillBox(0, 0, w, t, 100);
  m.fillBox(0, h - t, w, h, 100);
  m.fillBox(0, 0, t, h, 100);
  m.fillBox(w - t, 0, w, h, 100);
  m.fillBox(6.0, 6.0, 20.0, 14.0, 100);  // the block the loop goes round
  m.fillBox(11.0, 6.0, 12.5, 6.8, 0);    // a recess in its south face
  m.fillBox(20.0, 9.0, 20.6, 10.2, 100); // a buttress on its east face
  // Boxes beside (never on) the route, each corridor with its own.
  m.fillBox(9.0, 0.8, 10.0, 1.6, 100);
  m.fillBox(15.0, 4.2, 15.5, 5.0, 100);
  m.fillBox(24.0, 8.0, 25.0, 9.5, 100);
  m.fillBox(12.0, 18.2, 13.4, 19.0, 100);
  m.fillBox(0.8, 11.0, 1.8, 11.6, 100);
  m.fillBox(4.2, 15.0, 4.8, 15.6, 100);
  return m;
}

std::vector<Pose2D> ringYardLoop() {
  return {{3.0, 3.0, 0.0}, {23.0, 3.0, 0.0}, {23.0, 17.0, 0.0}, {3.0, 17.0, 0.0}};
}

DriveReport runDrive(Slam& slam, const GridMap& map, const std::vector<Pose2D>& waypoints,
                     const DriveSetup& setup) {
  std::vector<Pose2D> route;
  for (int lap = 0; lap < setup.laps; ++lap) route.insert(route.end(), waypoints.begin(), waypoints.end());
  route.push_back(waypoints.front());  // close the last lap
  DriveReport report;
  report.dt = setup.dt;
  report.truth = driveWaypoints(route, setup.speed, setup.yaw_rate, setup.dt);
  const auto& s = setup.sensor;
  DriftingOdometry odom(s.odom_scale_error, s.odom_yaw_scale_error, s.odom_trans_noise,
                        s.odom_yaw_noise, setup.seed);
  std::mt19937_64 rng(setup.seed + 1);
  for (size_t i = 0; i < report.truth.size(); ++i) {
    if (i > 0) odom.step(report.truth[i - 1], report.truth[i]);
    if (i % static_cast<size_t>(setup.scan_every) != 0) continue;
    const RangeScan scan = simulateScan(map, report.truth[i], s.beams, s.range_max, s.range_noise, rng);
    const auto t0 = std::chrono::steady_clock::now();
    const AddScanResult r = slam.addScan(odom.pose(), scan, static_cast<double>(i) * setup.dt);
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    ++report.scans;
    report.all_ms.push_back(ms);
    if (r.outcome == ScanOutcome::kProcessed) {
      ++report.processed;
      report.update_ms.push_back(ms);
    }
  }
  const Pose2D dead = compose(report.truth.front(), odom.pose());
  report.final_odom_error = std::hypot(dead.x - report.truth.back().x, dead.y - report.truth.back().y);
  return report;
}

double trajectoryRmse(const std::vector<TrajectoryPoint>& trajectory, const DriveReport& drive) {
  if (trajectory.empty()) return NAN;
  double sum = 0.0;
  for (const TrajectoryPoint& p : trajectory) {
    const size_t i = std::min(drive.truth.size() - 1,
                              static_cast<size_t>(std::lround(p.stamp / drive.dt)));
    const Pose2D& t = drive.truth[i];
    sum += (p.pose.x - t.x) * (p.pose.x - t.x) + (p.pose.y - t.y) * (p.pose.y - t.y);
  }
  return std::sqrt(sum / static_cast<double>(trajectory.size()));
}

double occupiedPrecision(const OccupancyGridData& grid, const GridMap& truth, int tolerance) {
  const localizer::GridGeometry& g = grid.geometry;
  size_t occupied = 0, near_truth = 0;
  for (int iy = 0; iy < g.height; ++iy)
    for (int ix = 0; ix < g.width; ++ix) {
      if (grid.data[g.index(ix, iy)] != 100) continue;
      ++occupied;
      bool hit = false;
      for (int dy = -tolerance; dy <= tolerance && !hit; ++dy)
        for (int dx = -tolerance; dx <= tolerance && !hit; ++dx)
          hit = truth.occupiedAt(g.centreX(ix + dx), g.centreY(iy + dy));
      near_truth += hit;
    }
  return occupied ? static_cast<double>(near_truth) / static_cast<double>(occupied) : 0.0;
}

double quantile(std::vector<double> values, double q) {
  if (values.empty()) return NAN;
  const size_t k = std::min(values.size() - 1,
                            static_cast<size_t>(std::ceil(q * static_cast<double>(values.size()))) -
                                (q > 0.0 ? 1 : 0));
  std::nth_element(values.begin(), values.begin() + k, values.end());
  return values[k];
}

}  // namespace testing
}  // namespace slam
}  // namespace coverage_nav
