// The SLAM core's one entry point (ROS-free): feed it odometry-stamped scans; it keeps the
// keyframes, their pose graph and loop closures, and answers with the map->odom correction,
// the pose, the optimised trajectory and, on demand, the occupancy grid.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "coverage_nav/slam/slam_params.hpp"

namespace coverage_nav {
namespace slam {

enum class ScanOutcome {
  kProcessed,  ///< became a keyframe
  kNotDue,     ///< usable, but the robot has not moved enough (pose follows odometry)
  kRefused,    ///< unusable (see reason); nothing changed
};

struct AddScanResult {
  ScanOutcome outcome = ScanOutcome::kRefused;
  std::string reason;         ///< why a scan was refused
  bool matched = false;       ///< the sequential match was trusted (else odometry was)
  double response = 0.0;      ///< of the sequential match
  bool loop_closed = false;   ///< a loop edge was added (and survived the optimisation)
};

/// What the occupancy mapper needs, copied out so that it can run beside addScan.
struct MapSnapshot {
  std::vector<MapKeyframe> keyframes;
  MapperParams params;
};

class Slam {
 public:
  /// `params` must pass validateParams (the node refuses to start otherwise).
  explicit Slam(const SlamParams& params);

  /// One scan with base_link's odometry pose at its stamp (s).
  AddScanResult addScan(const Pose2D& odom_pose, const RangeScan& scan, double stamp);

  bool initialized() const { return !keyframes_.empty(); }
  /// The correction map->odom (the initial pose until the first keyframe).
  Pose2D mapToOdom() const { return map_to_odom_; }
  /// base_link in the map at the last scan (keyframe or not).
  Pose2D pose() const { return compose(map_to_odom_, last_odom_); }
  /// Covariance of the last keyframe's pose (map frame), from its scan match.
  Matrix3 poseCovariance() const { return pose_covariance_; }

  std::vector<TrajectoryPoint> trajectory() const;
  size_t keyframeCount() const { return keyframes_.size(); }
  size_t loopClosureCount() const { return graph_.activeLoopEdges(); }
  const PoseGraph& graph() const { return graph_; }
  /// Grows whenever a keyframe is added or the poses change (a map is due).
  uint64_t revision() const { return revision_; }

  MapSnapshot mapSnapshot() const;
  OccupancyGridData occupancyGrid() const;

 private:
  struct Keyframe {
    double stamp = 0.0;
    Pose2D odom;
    double path = 0.0;  // m of odometry travel since the first keyframe
    std::shared_ptr<const PreparedScan> scan;
  };

  Pose2D matchSequential(const PreparedScan& scan, const Pose2D& prior, AddScanResult& result,
                         Matrix3& covariance);
  void addKeyframe(const Keyframe& keyframe, const Pose2D& pose, const Matrix3& covariance);
  bool closeLoop(const PreparedScan& scan);
  std::vector<const std::vector<Point2>*> keyframePoints() const;

  SlamParams params_;
  KeyframePolicy policy_;
  PoseGraph graph_;
  std::vector<Keyframe> keyframes_;
  Pose2D map_to_odom_;
  Pose2D last_odom_;
  Matrix3 pose_covariance_ = Matrix3::Identity() * 1e-4;
  uint64_t revision_ = 0;
  double last_closure_path_ = -1.0;  // odometry path at the last accepted closure; < 0: none
  ScanMatcher submap_matcher_, loop_matcher_;  // workspaces, rebuilt per keyframe
};

/// Covariance of odometry over a relative motion (the fallback edge's), in its start frame.
Matrix3 odometryCovariance(const Pose2D& motion);

}  // namespace slam
}  // namespace coverage_nav
