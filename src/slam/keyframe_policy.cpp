#include "coverage_nav/slam/keyframe_policy.hpp"

#include <cmath>

namespace coverage_nav {
namespace slam {

bool KeyframePolicy::due(const Pose2D& odom, double stamp) const {
  if (!started_) return true;
  const Pose2D d = between(last_odom_, odom);
  if (std::hypot(d.x, d.y) >= policy_.linear_update) return true;
  if (std::fabs(d.yaw) >= policy_.angular_update) return true;
  // A clock that went back (a bag restarted) does not count as time elapsed.
  return policy_.temporal_update >= 0.0 && stamp - last_stamp_ > policy_.temporal_update;
}

void KeyframePolicy::accepted(const Pose2D& odom, double stamp) {
  started_ = true;
  last_odom_ = odom;
  last_stamp_ = stamp;
}

}  // namespace slam
}  // namespace coverage_nav
