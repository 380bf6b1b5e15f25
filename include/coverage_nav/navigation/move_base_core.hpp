// The move_base state machine as a plain class: PLANNING -> CONTROLLING -> (CLEARING ->
// PLANNING ...) -> done. The node calls cycle() once per control period and forwards
// what it returns; all sensing, planning and control goes through a NavBackend, so the
// machine is tested with scripted stand-ins.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "coverage_nav/navigation/recovery.hpp"
#include "coverage_nav/navigation/types.hpp"

namespace coverage_nav {
namespace nav {

class NavBackend {
 public:
  enum class PlanResult { Ok, Retry, Invalid };
  enum class ControlResult { Ok, GoalReached, Failed };
  virtual ~NavBackend() = default;
  /** False (with a reason) when sensor data or transforms are out of date. */
  virtual bool current(std::string& why) = 0;
  /** Plans from the robot to `goal` (global frame). Invalid: the goal can never be reached. */
  virtual PlanResult makePlan(const Pose2D& goal, Path2D& plan, std::string& why) = 0;
  virtual void setPlan(const Path2D& plan) = 0;
  virtual ControlResult computeVelocity(Twist2D& cmd) = 0;
  /** Robot pose in the global frame (oscillation check). */
  virtual Pose2D robotPose() = 0;
  virtual RecoveryContext recoveryContext() = 0;
};

/** Parameters, named as move_base names them. */
struct MoveBaseParams {
  double planner_frequency = 1.0;    // Hz, re-plans while controlling (0: only on failure)
  double controller_frequency = 10.0;  // Hz
  double planner_patience = 5.0;     // s without a plan before recovery
  double controller_patience = 3.0;  // s without a valid command before recovery
  double oscillation_timeout = 10.0; // s without moving oscillation_distance (0: off)
  double oscillation_distance = 0.5; // m
  int max_planning_retries = -1;     // -1: only planner_patience counts
  bool recovery_behavior_enabled = true;
};

class MoveBaseCore {
 public:
  enum class State { Idle, Planning, Controlling, Clearing };
  enum class Outcome { None, Succeeded, Aborted, Preempted };
  struct Output {
    bool publish = false;   // send `cmd` this cycle
    Twist2D cmd;
    Outcome outcome = Outcome::None;
    std::string text;       // status text (why it aborted, what it does)
  };

  MoveBaseCore(const MoveBaseParams& p, NavBackend& backend) : params_(p), backend_(backend) {}
  void addRecovery(std::unique_ptr<RecoveryBehavior> r) { recoveries_.push_back(std::move(r)); }

  /** A new goal (global frame) replaces the current one at once, recovery included. */
  void setGoal(const Pose2D& goal, double now);
  /** Stops at once: returns the zero command to publish and the Preempted outcome. */
  Output cancel(const std::string& why);
  /** Ends the goal as aborted (e.g. a goal frame that cannot be transformed). */
  Output abort(const std::string& why);
  /** One control period. */
  Output cycle(double now);

  State state() const { return state_; }
  bool active() const { return state_ != State::Idle; }
  const Pose2D& goal() const { return goal_; }
  const Path2D& plan() const { return plan_; }
  /** Name of the recovery running now ("" when none). */
  std::string recoveryName() const;

 private:
  enum class Trigger { Planning, Control, Oscillation };
  Output stop(Outcome outcome, const std::string& text);
  Output zero(const std::string& text) const;
  Output plan(double now);
  Output control(double now);
  Output clear(double now);
  Output enterClearing(Trigger trigger, double now);
  void checkOscillation(double now);
  void restartTimers(double now);

  MoveBaseParams params_;
  NavBackend& backend_;
  std::vector<std::unique_ptr<RecoveryBehavior>> recoveries_;
  State state_ = State::Idle;
  Pose2D goal_;
  Path2D plan_;
  Trigger trigger_ = Trigger::Planning;
  size_t recovery_index_ = 0;
  bool recovery_started_ = false;
  int planning_retries_ = 0;
  double last_valid_plan_ = 0.0, last_valid_control_ = 0.0, last_oscillation_reset_ = 0.0;
  double next_replan_ = 0.0;
  Pose2D oscillation_pose_;
};

}  // namespace nav
}  // namespace coverage_nav
