// LaserScan binning of a flat obstacle cloud, as pointcloud_to_laserscan does it: the nearest
// point of each angular bin, range limits, and empty bins set to +inf (use_inf) or to
// range_max + inf_epsilon.
#pragma once

#include <vector>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

namespace coverage_nav {

/// Scan geometry; names and meaning as in pointcloud_to_laserscan.
struct ScanParams {
  double angle_min = -M_PI;              ///< rad, first bin's angle
  double angle_max = M_PI;               ///< rad, last angle covered
  double angle_increment = M_PI / 180.;  ///< rad, bin width (1 deg: >= the lidar's column spacing)
  double range_min = 0.3;                ///< m, nearer points are ignored
  double range_max = 35.0;               ///< m, farther points are ignored
  bool use_inf = true;                   ///< empty bins: +inf (true) or range_max + inf_epsilon
  double inf_epsilon = 1.0;              ///< m, added to range_max when use_inf is false

  /// Number of bins, ceil((angle_max - angle_min) / angle_increment) as the reference node.
  int size() const;
  /// The value of an empty bin.
  float emptyRange() const;
};

/// The bin of a bearing (rad, in the scan's frame), or -1 outside the scan: bin i is the
/// beam at angle_min + i * angle_increment, as a LaserScan's consumers read it, and covers
/// the half-increment either side of it (a bin covering [a_i, a_i + increment) but read at
/// a_i shifted every return by half a bin: 0.5 deg for our 1 deg bins). A scan that covers
/// the whole circle wraps round (a bearing just under +pi is the beam at -pi).
int bearingBin(const ScanParams& params, int n, double bearing);

/// Bins the points' (x, y) around the origin; z is ignored. A point whose range lies in
/// [range_min, range_max] goes to bearingBin(its bearing).
/// @param ranges  out: size() ranges in m
void binScan(const pcl::PointCloud<pcl::PointXYZ>& points, const ScanParams& params, std::vector<float>& ranges);

/// Sets the bins of ``points`` (returns too near the robot to be measured: in its body's
/// padding) to -inf, REP-117's "detection too close": no range to mark, and, unlike an
/// empty bin's +inf, no free ray to clear either (the costmap keeps what it saw there).
void markTooClose(const pcl::PointCloud<pcl::PointXYZ>& points, const ScanParams& params, std::vector<float>& ranges);

}  // namespace coverage_nav
