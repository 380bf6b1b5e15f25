// Virtual walls (ROS-free): the borders of the coverage area raycast into a laser scan and a
// flat cloud, so that the robot never leaves the area while it dodges an obstacle.
//
// Each beam of the scan is intersected with every edge of the polygon (edges are walls seen
// from both sides, so a robot outside the area still sees them); the bounded range is the
// nearer of the measured and the virtual one. The flat cloud gets points sampled along the
// parts of the edges that are within range and not hidden behind a nearer return.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "coverage_nav/scan_binner.h"

namespace coverage_nav {

using Polygon2 = std::vector<Eigen::Vector2d>;

/// Robot pose in the polygon's frame (the scan is planar: only x, y, yaw matter).
struct Pose2 {
  double x = 0.0, y = 0.0, yaw = 0.0;
};

/// Checks a polygon: >= 3 distinct finite vertices, non-zero area, no two edges crossing.
/// A repeated closing vertex (first == last) is dropped from `poly`.
/// @param why  out: the reason when it is refused
/// @return true when usable
bool validatePolygon(Polygon2& poly, std::string& why);

/// Distance along the ray from `origin` in direction `dir` (unit) to the nearest edge, or
/// +inf when it hits none.
double rayPolygonDistance(const Polygon2& poly, const Eigen::Vector2d& origin, const Eigen::Vector2d& dir);

class VirtualBoundary {
 public:
  /// @param poly  a polygon that passed validatePolygon
  void setPolygon(const Polygon2& poly) { poly_ = poly; }
  /// Bounded scans put the wall this far beyond the edge (m, >= 0; the node's default 0).
  /// The obstacle layer marks the cell a wall point falls in; in the local costmap (odom)
  /// the edge falls anywhere in a cell, and the cell holding it reaches up to a cell inside
  /// the area: at 0 the robot's padded side crawled along it (12 stalls in 10 simple runs),
  /// at 0.025 (half a cell) none in 3, but the footprint went 0.119 m (circuit, CI) and
  /// 0.107 m (obstacle) outside, over the missions' 0.1 m bound.
  void setWallOffset(double offset) { offset_ = offset > 0.0 ? offset : 0.0; }
  const Polygon2& polygon() const { return poly_; }
  bool hasPolygon() const { return poly_.size() >= 3; }

  /// Bounds a scan in place: ranges[i] = min(measured, virtual + wall offset) for virtual
  /// ranges within [range_min, range_max]; a wall nearer than range_min reads range_min.
  /// @param ranges  the scan's ranges (size = params.size()), m
  void boundScan(const ScanParams& params, const Pose2& robot, std::vector<float>& ranges) const;

  /// Virtual points (robot frame, z = 0) every `spacing` metres along the edges, within
  /// range_max of the robot and not behind a nearer return of the bounded scan.
  /// @param bounded  ranges from boundScan (for the occlusion test)
  void wallPoints(const ScanParams& params, const Pose2& robot, const std::vector<float>& bounded, double spacing,
                  pcl::PointCloud<pcl::PointXYZ>& out) const;

 private:
  Polygon2 poly_;
  double offset_ = 0.0;
};

}  // namespace coverage_nav
