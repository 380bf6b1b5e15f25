// Terrain-following local ground for organized clouds: one ground profile per azimuth sector
// (a column of the range image), traced from the robot outward.
//
// Along a column the beams, taken from the lowest elevation up, sweep the ground outward. A
// return is ground when it rises from the last ground return of its column by no more than
// the climbing limit allows over the horizontal distance between them:
//     h - h_g <= tan(max_terrain_slope) * max(r - r_g, 0) + terrain_step_tolerance,
// with h the height above the fitted plane (GroundEstimator) and r the horizontal range; any
// fall is ground too (the lower level beyond an edge is ground; the DropoffDetector judges the
// edge). This is the ray-wise slope test of ring/sector ground segmentation (e.g. the
// "ray ground filter" of outdoor lidar stacks), with the plane as reference so that the
// robot's own pitch and roll do not count as slope. Behind an obstacle (a return at least
// min_obstacle_height above the ground) the slope allowance stops at the obstacle's range: the
// ground there is in its shadow. A return that climbs faster - a face, a
// berm, a box top - keeps the ground of the last ground returns under it: its height is
// measured from the lowest of those within 1 m before it (the face's foot). Returns on vertical structures (CloudFilter's vertical mask) are never
// ground: a far wall seen over an unseen gap would otherwise pass the slope test.
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

namespace coverage_nav {

struct TerrainParams {
  double max_terrain_slope = 15.0;       ///< deg, steepest terrain traced as ground
  double terrain_step_tolerance = 0.05;  ///< m, rise allowed on top of the slope (range noise)
  double drop_min_depth = 0.3;           ///< m, missing ground this far below is a drop-off
  double drop_max_range = 10.0;          ///< m, beams expected to hit ground farther are not judged
  double drop_slope_window = 1.5;        ///< m, ground behind the edge that gives its slope
};

/// Beam geometry of an organized cloud, read from its own returns (sensor frame): where a
/// pixel without a return was looking. Each row is one beam's cone about a common axis: its
/// directions d satisfy d . axis = cos_half. The axis is z in the sensor's own frame; a cloud
/// rotated after the fact (as the tilt tests make them) has it tilted, so it is read from the
/// data: the normal of the plane through a row's unit directions (smallest eigenvector),
/// averaged over the rows whose returns go round the circle.
struct RangeImageGeometry {
  Eigen::Vector3f axis = Eigen::Vector3f::UnitZ();
  std::vector<float> cos_half;   ///< per row: d . axis (sin of the elevation); NaN: no return
  std::vector<float> azimuth;    ///< per column, rad; NaN when the column has no return
  std::vector<int> rows_up;      ///< rows with a known cone, lowest beam first
  /// Reads it from `cloud`; `valid` marks the returns to use (finite, in the range band).
  void read(const pcl::PointCloud<pcl::PointXYZ>& cloud, const std::vector<uint8_t>& valid);
  /// Unit direction of the pixel (row, column) in the sensor frame.
  Eigen::Vector3f direction(int row, int column) const;

 private:
  void readAxis(int rows);
  std::vector<Eigen::Vector3f> samples_;  // per row, kSamplesPerRow slots: unit directions
  std::vector<int> counts_;               // per row: samples taken
};

/// Per point of an organized cloud: its state in the filter (what the tracer may use).
enum PointState : uint8_t { kNoPoint = 0, kCandidate = 1, kVertical = 2, kBody = 3 };

class TerrainTracer {
 public:
  /// @param min_obstacle_height  m, a face this high casts a shadow (see trace())
  explicit TerrainTracer(const TerrainParams& params = TerrainParams(), double min_obstacle_height = 0.15);

  /// Traces every column. `height` holds, per input point, its height above the plane and
  /// `range` its horizontal range in the target frame (both read only where state is
  /// kCandidate or kVertical). Fills ground() and isGround().
  void trace(const RangeImageGeometry& geometry, int width, const std::vector<uint8_t>& state,
             const std::vector<float>& height, const std::vector<float>& range);

  /// Per input point: the height above the plane of the ground under it.
  const std::vector<float>& ground() const { return ground_; }
  /// Per input point: 1 where the point is itself a ground return.
  const std::vector<uint8_t>& isGround() const { return is_ground_; }
  const TerrainParams& params() const { return params_; }

 private:
  TerrainParams params_;
  float max_rise_per_m_ = 0.f;
  float min_obstacle_height_ = 0.f;
  float footBelow(float r) const;
  std::vector<std::pair<float, float>> recent_;  // ground returns (r, h) of the column walked
  std::vector<float> ground_;
  std::vector<uint8_t> is_ground_;
};

}  // namespace coverage_nav
