// Local ground estimation for outdoor clouds, where the ground is not the plane z = 0 of
// base_link (slopes, the robot pitching and rolling).
//
// Two steps:
//   1. RANSAC plane z = a x + b y + c through the lowest point of each grid cell, with a
//      slope tolerance (tilt <= max_ground_slope) and the plane passing near the robot's
//      wheels (|c| <= ground_origin_tolerance): the robot stands on the ground. Least
//      squares on the inliers refines it.
//   2. A grid of local minima of the residual z - plane(x, y): each cell takes the median
//      of the ground-like (<= ground_local_tolerance) cell minima of its 3x3 neighbourhood,
//      which follows terrain that bends away from the plane; a neighbourhood without any
//      saw no ground (only the side of an obstacle) and falls back on the plane.
// Height above the ground of a point = (z - plane(x, y) - residual(cell)) cos(tilt) - offset:
// along the plane's normal; the offset (the median height of the points near the ground)
// removes the low bias of minima.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

namespace coverage_nav {

struct GroundParams {
  double ground_cell_size = 0.5;         ///< m, edge of a grid cell
  double ground_grid_range = 20.0;       ///< m, half-size of the grid; beyond: plane only
  double ground_fit_range = 15.0;        ///< m, cells farther away do not vote for the plane
  double max_ground_slope = 25.0;        ///< deg, steepest plane accepted
  double ground_origin_tolerance = 0.3;  ///< m, |plane height under the robot| accepted
  double ground_fit_threshold = 0.1;     ///< m, RANSAC inlier distance (vertical)
  int ground_ransac_iterations = 40;     ///< 1
  double ground_local_tolerance = 0.25;  ///< m, largest residual still taken as ground
  double ground_max_step = 0.1;          ///< m, organized clouds: a taller step between
                                         ///< vertical neighbours marks a vertical structure
  double ground_max_step_angle = 60.0;   ///< deg, ... if also steeper than this
};

/// A plane z = a x + b y + c in the target frame.
struct GroundPlane {
  double a = 0.0, b = 0.0, c = 0.0;
  int inliers = 0;  ///< cells that supported it (0: the default plane z = 0)
  double height(double x, double y) const { return a * x + b * y + c; }
};

/// Height above the fitted plane, along its normal, less the noise offset: linear in x, y, z.
struct PlaneHeight {
  float a = 0.f, b = 0.f, c = 0.f, normal_z = 1.f, offset = 0.f;  ///< plane z = a x + b y + c
  float operator()(const Eigen::Vector3f& p) const { return (p.z() - a * p.x() - b * p.y() - c) * normal_z - offset; }
};

class GroundEstimator {
 public:
  explicit GroundEstimator(const GroundParams& params = GroundParams());

  /// Estimates the ground from points in the target frame (robot's body already removed).
  /// @param candidates  optional, per point: 0 where the point belongs to a vertical
  ///   structure (the foot of a wall is not ground, even where no ground is seen beside it)
  void estimate(const pcl::PointCloud<pcl::PointXYZ>& points, const std::vector<uint8_t>* candidates = nullptr);

  /// Height of a point above the estimated local ground (m), along the plane's normal.
  float heightAbove(float x, float y, float z) const;

  const GroundPlane& plane() const { return plane_; }
  /// heightAbove() without the local residual grid: the reference of TerrainTracer.
  PlaneHeight planeHeight() const;

 private:
  int cellIndex(float x, float y) const;  // -1 outside the grid
  void fitPlane();
  void smoothResiduals();
  void removeNoiseBias(const pcl::PointCloud<pcl::PointXYZ>& points, const std::vector<uint8_t>* candidates);

  GroundParams params_;
  int n_ = 0;  // cells per side
  float inv_cell_ = 0.f;
  float half_ = 0.f;
  GroundPlane plane_;
  std::vector<float> min_z_;        // lowest z per cell (for the plane vote)
  std::vector<float> min_x_, min_y_;  // where that lowest point lies
  std::vector<float> residual_;     // per-cell raw lowest residual, then its smoothed value
  std::vector<float> scratch_;
  std::vector<int> occupied_;       // cells that hold points
  float offset_ = 0.f;              // m, median height of the ground points (noise bias)
  float normal_z_ = 1.f;            // z of the plane's unit normal (cos of its tilt)
  std::vector<float> heights_;      // scratch for that median
};

}  // namespace coverage_nav
