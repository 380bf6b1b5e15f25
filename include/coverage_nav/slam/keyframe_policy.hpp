// When a scan becomes a keyframe, with gmapping's rule: the robot moved linearUpdate or
// turned angularUpdate (odometry) since the last one, or temporalUpdate seconds went by.
// Scans in between only move the pose estimate along the odometry.
#pragma once

#include "coverage_nav/slam/types.hpp"

namespace coverage_nav {
namespace slam {

struct UpdatePolicy {
  double linear_update = 0.25;    ///< m (linearUpdate)
  double angular_update = 0.2;    ///< rad (angularUpdate)
  double temporal_update = -1.0;  ///< s (temporalUpdate); < 0: no time-based keyframes
};

class KeyframePolicy {
 public:
  explicit KeyframePolicy(const UpdatePolicy& policy = {}) : policy_(policy) {}

  /// True for the first scan and whenever the rule above holds.
  bool due(const Pose2D& odom, double stamp) const;
  /// Records that a scan at `odom`, `stamp` became a keyframe.
  void accepted(const Pose2D& odom, double stamp);

 private:
  UpdatePolicy policy_;
  bool started_ = false;
  Pose2D last_odom_;
  double last_stamp_ = 0.0;
};

}  // namespace slam
}  // namespace coverage_nav
