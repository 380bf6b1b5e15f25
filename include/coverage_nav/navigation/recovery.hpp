// Recovery behaviours, run one control cycle at a time so that a cancel or a new goal can
// cut them short at the next cycle (the original move_base blocks inside them).
#pragma once

#include <functional>
#include <memory>
#include <string>

#include "coverage_nav/navigation/types.hpp"

namespace coverage_nav {
namespace nav {

/** What a recovery sees each cycle; the move_base backend fills it in. */
struct RecoveryContext {
  Pose2D pose;   // robot pose in the local costmap frame
  Twist2D vel;   // measured velocity
  double dt = 0.1;  // s, control period
  /** True when the footprint at a pose (local frame) touches a lethal cell. */
  std::function<bool(const Pose2D&)> blocked;
  /** Clears obstacle layers beyond `reset_distance` (square side, m) around the robot. */
  std::function<void(double)> clear_costmaps;
};

class RecoveryBehavior {
 public:
  enum class Status { Running, Done, Failed };
  virtual ~RecoveryBehavior() = default;
  virtual std::string name() const = 0;
  virtual void start(const RecoveryContext& ctx) = 0;
  /** One cycle; `cmd` is what to send while Running (zero otherwise). */
  virtual Status tick(const RecoveryContext& ctx, Twist2D& cmd) = 0;
};

/** clear_costmap_recovery: forgets obstacles farther than reset_distance, in one cycle. */
class ClearCostmapRecovery : public RecoveryBehavior {
 public:
  ClearCostmapRecovery(std::string name, double reset_distance)
      : name_(std::move(name)), reset_distance_(reset_distance) {}
  std::string name() const override { return name_; }
  void start(const RecoveryContext&) override {}
  Status tick(const RecoveryContext& ctx, Twist2D& cmd) override;

 private:
  std::string name_;
  double reset_distance_;
};

/**
 * rotate_recovery: one full turn in place (lets the sensors see all around). Gives up when
 * the turn takes twice as long as it should (a base that does not turn).
 */
class RotateRecovery : public RecoveryBehavior {
 public:
  RotateRecovery(std::string name, double max_vel_theta, double acc_lim_theta)
      : name_(std::move(name)), max_w_(max_vel_theta), acc_(acc_lim_theta) {}
  std::string name() const override { return name_; }
  void start(const RecoveryContext& ctx) override;
  Status tick(const RecoveryContext& ctx, Twist2D& cmd) override;

 private:
  std::string name_;
  double max_w_, acc_;
  double turned_ = 0.0, last_yaw_ = 0.0, elapsed_ = 0.0;
};

/** Backs straight up `distance` metres at `speed` (> 0) while nothing is behind; time-limited too. */
class BackUpRecovery : public RecoveryBehavior {
 public:
  BackUpRecovery(std::string name, double distance, double speed)
      : name_(std::move(name)), distance_(distance), speed_(speed) {}
  std::string name() const override { return name_; }
  void start(const RecoveryContext& ctx) override {
    start_ = ctx.pose;
    elapsed_ = 0.0;
  }
  Status tick(const RecoveryContext& ctx, Twist2D& cmd) override;

 private:
  std::string name_;
  double distance_, speed_;
  Pose2D start_;
  double elapsed_ = 0.0;
};

}  // namespace nav
}  // namespace coverage_nav
