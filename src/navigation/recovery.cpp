#include "coverage_nav/navigation/recovery.hpp"

#include <algorithm>
#include <cmath>

namespace coverage_nav {
namespace nav {

RecoveryBehavior::Status ClearCostmapRecovery::tick(const RecoveryContext& ctx, Twist2D& cmd) {
  cmd = {};
  if (ctx.clear_costmaps) ctx.clear_costmaps(reset_distance_);
  return Status::Done;
}

void RotateRecovery::start(const RecoveryContext& ctx) {
  turned_ = 0.0;
  elapsed_ = 0.0;
  last_yaw_ = ctx.pose.yaw;
}

RecoveryBehavior::Status RotateRecovery::tick(const RecoveryContext& ctx, Twist2D& cmd) {
  cmd = {};
  turned_ += std::abs(wrapAngle(ctx.pose.yaw - last_yaw_));
  last_yaw_ = ctx.pose.yaw;
  const double left = 2.0 * M_PI - turned_;
  if (left <= 0.05) return Status::Done;
  elapsed_ += ctx.dt;
  if (elapsed_ > 2.0 * (2.0 * M_PI / max_w_ + max_w_ / acc_) + 1.0) return Status::Failed;
  // Slow down so that the turn ends where it should, never faster than the limits.
  double w = std::min(max_w_, std::sqrt(2.0 * acc_ * left));
  w = std::min(w, ctx.vel.w + acc_ * ctx.dt);
  w = std::max(w, 0.1);
  for (int k = 1; k <= 3; ++k) {
    const Pose2D ahead{ctx.pose.x, ctx.pose.y, ctx.pose.yaw + w * ctx.dt * k};
    if (ctx.blocked && ctx.blocked(ahead)) return Status::Failed;
  }
  cmd.w = w;
  return Status::Running;
}

RecoveryBehavior::Status BackUpRecovery::tick(const RecoveryContext& ctx, Twist2D& cmd) {
  cmd = {};
  const double done = distance(ctx.pose.x, ctx.pose.y, start_.x, start_.y);
  if (done >= distance_) return Status::Done;
  elapsed_ += ctx.dt;
  if (elapsed_ > 2.0 * distance_ / speed_ + 1.0) return done > 0.05 ? Status::Done : Status::Failed;
  // Look one step plus the braking distance behind the robot.
  const double look = speed_ * ctx.dt + speed_ * speed_ / 2.0 + 0.05;
  const Pose2D behind{ctx.pose.x - look * std::cos(ctx.pose.yaw),
                      ctx.pose.y - look * std::sin(ctx.pose.yaw), ctx.pose.yaw};
  if (ctx.blocked && ctx.blocked(behind)) return done > 0.05 ? Status::Done : Status::Failed;
  cmd.v = -speed_;
  return Status::Running;
}

}  // namespace nav
}  // namespace coverage_nav
