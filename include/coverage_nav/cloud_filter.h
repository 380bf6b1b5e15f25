// Point-cloud filter core (ROS-free): a 3-D lidar cloud in, the obstacle points out.
//
// Stages, in the order they run (each is a plain function or class, tested on its own):
//   1. validity: NaN / zero-range points dropped, range band [min_range, max_range] from the
//      sensor origin;
//   2. outlier removal on the range image (an organized cloud keeps the sensor's rows and
//      columns): a return with no neighbour pixel at a similar range is isolated (dust,
//      spurious returns). Unorganized clouds fall back to a voxel-neighbourhood count;
//   3. transform into the target frame (base_link) and CropBox removal of the robot's body;
//   4. local ground estimation (GroundEstimator: a RANSAC plane with slope tolerance plus a
//      grid of local minima of the residual; in organized clouds, returns on vertical
//      structures - two beams of a column one above the other - do not vote); in organized
//      clouds the local ground follows the terrain (TerrainTracer: per column, outward from
//      the robot, ground rises no faster than max_terrain_slope), then the band
//      [min_obstacle_height, max_obstacle_height] above the local ground;
//   4b. organized clouds: drop-offs (DropoffDetector: ground the beams should have hit and
//      did not) become obstacle returns at the edge, in the band and so in /scan;
//   5. VoxelGrid: one real point per voxel, the one nearest the robot (keeps scans exact);
//   6. the flat cloud (z = 0), de-duplicated on a 2-D grid of the same size.
// The custom stages replace PCL's filters of the same name because those (kd-tree radius
// search, sort-based VoxelGrid) do not fit the latency budget of 3 ms per 32x512 cloud.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "coverage_nav/dropoff_detector.h"
#include "coverage_nav/ground_estimator.h"
#include "coverage_nav/terrain_tracer.h"
#include "coverage_nav/voxel_hash.h"

namespace coverage_nav {

using Cloud = pcl::PointCloud<pcl::PointXYZ>;

/// All parameters of the filter; defaults equal config/cloud_filter.yaml (a test checks it).
struct CloudFilterParams {
  // validity and range band, measured from the sensor origin
  double min_range = 0.3;   ///< m, closer returns are dropped
  double max_range = 35.0;  ///< m, farther returns are dropped
  // outlier removal
  bool outlier_removal = true;
  int outlier_min_neighbors = 1;          ///< 1, neighbours needed to keep a return
  double outlier_range_tolerance = 0.2;   ///< m, absolute part of "a similar range"
  double outlier_range_ratio = 0.05;      ///< 1, relative part (of the range)
  double outlier_radius = 0.3;            ///< m, neighbourhood for unorganized clouds
  double outlier_max_range = 10.0;        ///< m, unorganized: farther points are not tested
  // robot body (CropBox in the target frame)
  double body_min_x = -0.40, body_max_x = 0.40;  ///< m, footprint bounds
  double body_min_y = -0.42, body_max_y = 0.42;  ///< m
  double body_min_z = -0.30, body_max_z = 0.60;  ///< m, below the wheels up to the sensor
  double footprint_padding = 0.10;               ///< m, added on x and y
  // height band above the local ground
  double min_obstacle_height = 0.15;  ///< m
  double max_obstacle_height = 2.0;   ///< m
  GroundParams ground;
  TerrainParams terrain;  ///< organized clouds: terrain-following ground and drop-offs
  // down-sampling
  double voxel_size = 0.05;  ///< m, edge of the VoxelGrid cube and of the 2-D grid
};

/// Each stage's output, filled only when asked for (debug topics).
struct FilterStages {
  Cloud valid;      ///< sensor frame: finite, in the range band, not isolated
  Cloud cropped;    ///< target frame: body removed
  Cloud ground;     ///< target frame: below min_obstacle_height above the local ground
  Cloud obstacles;  ///< target frame: in the height band, before the VoxelGrid
};

/// Sizes after each stage of the last call (for logs and tests).
struct FilterCounts {
  std::size_t input = 0, valid = 0, cropped = 0, obstacles = 0, voxels = 0, flat = 0;
  std::size_t drop_edges = 0;  ///< columns with a drop-off mark
};

/// Drops invalid points: non-finite, zero, outside [min_range, max_range]. Keeps the layout.
/// @return a mask, 1 where the point is valid.
std::vector<uint8_t> validMask(const Cloud& cloud, double min_range, double max_range);
/// The same into a reused buffer.
void validMask(const Cloud& cloud, double min_range, double max_range, std::vector<uint8_t>& mask);

/// Clears (sets to 0) the mask of isolated returns. Organized clouds (height > 1) compare
/// each return with its 8 neighbour pixels (columns wrap around 360 degrees); unorganized
/// ones count points in the 3x3x3 voxels of size outlier_radius around each point.
void removeIsolated(const Cloud& cloud, const CloudFilterParams& p, std::vector<uint8_t>& mask);

/// True if a target-frame point lies in the robot's body box (with footprint_padding).
bool inBody(const CloudFilterParams& p, float x, float y, float z);
/// True if it lies in the padding only: in the padded box, outside the bare footprint box.
/// Such a return is an obstacle touching the robot (or a part of it that sticks out).
bool inBodyPadding(const CloudFilterParams& p, float x, float y, float z);

class CloudFilter {
 public:
  explicit CloudFilter(const CloudFilterParams& params = CloudFilterParams());

  /// Runs every stage.
  /// @param sensor_cloud  points in the sensor frame (organized or not; NaN = no return)
  /// @param sensor_to_target  pose of the sensor in the target frame (base_link)
  /// @param obstacles  out: 3-D obstacle points in the target frame, one per voxel
  /// @param flat  out: the same on z = 0, one per 2-D cell
  /// @param stages  out, optional: each stage's cloud
  void filter(const Cloud& sensor_cloud, const Eigen::Isometry3f& sensor_to_target,
              Cloud& obstacles, Cloud& flat, FilterStages* stages = nullptr);

  const CloudFilterParams& params() const { return params_; }
  const GroundEstimator& ground() const { return ground_; }
  const FilterCounts& counts() const { return counts_; }
  /// The last call's drop-off marks (empty for unorganized clouds: no "no return" there).
  const std::vector<DropEdge>& dropEdges() const { return drops_.edges(); }
  /// The last call's obstacle returns in the height band (target frame), before the
  /// VoxelGrid: what /scan is binned from. Binned from `flat`, one point per 5 cm cell,
  /// bins nearer than ~3 m (1 deg < 5 cm) lost their return to a neighbour and read "free":
  /// the ray cleared the costmap through the obstacle (a box's corner vanished).
  const Cloud& band() const { return band_; }
  /// The last call's returns in the body box's padding and in the height band (target
  /// frame): removed as the robot's own, yet too real to clear through. Their bins read
  /// "too close" (markTooClose): read as empty (+inf), the costmap cleared the ray
  /// through them, and move_base drove the robot's corner into obstacle's box.
  const Cloud& nearBand() const { return near_band_; }
  /// Why `sensor_cloud`, the last call's input, blinds the sensor: "" when a return of it
  /// passed the validity stages (finite, in the range band, not isolated). A cloud with no
  /// such return (empty, all NaN or zero, all too near: a covered lidar) says nothing of
  /// the scene, yet binned it is a /scan of +inf in every bin, and with inf_is_valid the
  /// costmap clears every ray through real obstacles. Nothing must be published for it.
  std::string blindness(const Cloud& sensor_cloud) const;

 private:
  void transformAndCrop(const Cloud& in, const Eigen::Isometry3f& sensor_to_target, const std::vector<uint8_t>& mask,
                        FilterStages* stages);
  const std::vector<uint8_t>& verticalMask(const Cloud& in, const std::vector<uint8_t>& mask);
  void traceTerrain(const Cloud& in, const Eigen::Isometry3f& sensor_to_target);
  float heightOfCropped(std::size_t k) const;
  void addDropEdges();

  CloudFilterParams params_;
  GroundEstimator ground_;
  RangeImageGeometry geometry_;
  TerrainTracer tracer_;
  DropoffDetector drops_;
  bool traced_ = false;  // the last cloud was organized: heights from tracer_
  VoxelHash voxels_;
  FilterCounts counts_;
  // Reused between calls to avoid allocations.
  Cloud cropped_;                     // target frame, body removed
  std::vector<uint8_t> candidates_;   // per cropped_ point: may be ground
  std::vector<uint32_t> source_;      // per cropped_ point: its input index
  std::vector<uint8_t> state_;        // per input point: PointState
  std::vector<float> plane_height_, range_;  // per input point: above the plane, horizontal
  std::vector<Eigen::Vector3f> base_;  // per input point: target-frame position
  std::vector<uint8_t> mask_, vertical_;  // per input point: valid, on a vertical structure
  Cloud band_;                            // in the height band, before the VoxelGrid
  Cloud padding_, near_band_;             // in the body's padding: all, in the height band
};

}  // namespace coverage_nav
