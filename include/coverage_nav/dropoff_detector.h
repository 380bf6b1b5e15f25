// Drop-offs (negative obstacles) in organized clouds: ground that the sensor's geometry says
// should have been hit, and was not.
//
// Along each column (as TerrainTracer walks it, lowest beam first), after the first ground
// return G the ground ahead is predicted as G's ground continued at its local slope where it
// falls (from the ground returns up to drop_slope_window behind G, at most the climbing
// limit), level where it rises. A beam that
// descends onto that prediction within drop_max_range (its expected ground intersection) must
// return from there or nearer. If it returns from farther, or not at all (then: from its end
// at max_range), the ray passed below the predicted ground by
//     depth = h_pred(r_ray) - h_ray;
// depth >= drop_min_depth means the ground beyond G falls away at least that much: an edge.
// The edge is marked at G (the last ground seen before it; the true edge is between G and the
// expected intersection), one mark per column. Beams that never meet the predicted ground -
// at or above the horizon, the long-range beams beyond drop_max_range, those that look at the
// sky when the robot pitches up - judge nothing: open ground with no return far away is no drop.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Geometry>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "coverage_nav/ground_estimator.h"
#include "coverage_nav/terrain_tracer.h"

namespace coverage_nav {

/// One drop-off mark: where the last ground before the edge lies (target frame).
struct DropEdge {
  Eigen::Vector3f ground;  ///< the last ground return before the edge
  float depth = 0.f;       ///< m, how far the beam beyond it passed below the predicted ground
  float expected_range = 0.f;  ///< m, from the sensor: where that beam should have hit ground
};

class DropoffDetector {
 public:
  explicit DropoffDetector(const TerrainParams& params = TerrainParams());

  /// Finds the edges, one per column at most.
  /// @param cloud  the organized input cloud (sensor frame; NaN or 0 = no return)
  /// @param base   per input point: its target-frame position (read where state != kNoPoint)
  /// @param state  per input point: PointState
  /// @param is_ground  per input point: TerrainTracer::isGround()
  /// @param max_range  m, the lidar's: a beam with no return went at least this far
  void detect(const pcl::PointCloud<pcl::PointXYZ>& cloud, const RangeImageGeometry& geometry,
              const Eigen::Isometry3f& sensor_to_target, const PlaneHeight& plane,
              const std::vector<Eigen::Vector3f>& base, const std::vector<uint8_t>& state,
              const std::vector<uint8_t>& is_ground, float max_range);

  const std::vector<DropEdge>& edges() const { return edges_; }

 private:
  struct GroundSample {
    float r, h;
  };
  float slopeBehind(float r_g, float h_g) const;

  TerrainParams params_;
  float max_slope_ = 0.f;
  std::vector<GroundSample> column_;  // ground returns of the column being walked
  std::vector<DropEdge> edges_;
};

}  // namespace coverage_nav
