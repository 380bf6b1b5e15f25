#include "coverage_nav/navigation/move_base_core.hpp"

namespace coverage_nav {
namespace nav {

void MoveBaseCore::restartTimers(double now) {
  last_valid_plan_ = last_valid_control_ = last_oscillation_reset_ = now;
  oscillation_pose_ = backend_.robotPose();
}

void MoveBaseCore::setGoal(const Pose2D& goal, double now) {
  goal_ = goal;
  plan_.clear();
  state_ = State::Planning;
  recovery_index_ = 0;
  recovery_started_ = false;
  planning_retries_ = 0;
  restartTimers(now);
}

MoveBaseCore::Output MoveBaseCore::stop(Outcome outcome, const std::string& text) {
  state_ = State::Idle;
  recovery_started_ = false;
  plan_.clear();
  Output out = zero(text);
  out.outcome = outcome;
  return out;
}

MoveBaseCore::Output MoveBaseCore::zero(const std::string& text) const {
  Output out;
  out.publish = true;
  out.text = text;
  return out;
}

MoveBaseCore::Output MoveBaseCore::cancel(const std::string& why) {
  return stop(Outcome::Preempted, why);
}

MoveBaseCore::Output MoveBaseCore::abort(const std::string& why) {
  return stop(Outcome::Aborted, why);
}

std::string MoveBaseCore::recoveryName() const {
  if (state_ != State::Clearing || recovery_index_ >= recoveries_.size()) return "";
  return recoveries_[recovery_index_]->name();
}

void MoveBaseCore::checkOscillation(double now) {
  const Pose2D p = backend_.robotPose();
  if (distance(p.x, p.y, oscillation_pose_.x, oscillation_pose_.y) >= params_.oscillation_distance) {
    oscillation_pose_ = p;
    last_oscillation_reset_ = now;
    // Real progress: the next trouble starts the recoveries from the first one again.
    if (state_ != State::Clearing) recovery_index_ = 0;
  }
}

MoveBaseCore::Output MoveBaseCore::cycle(double now) {
  if (state_ == State::Idle) return {};
  std::string why;
  if (!backend_.current(why)) {
    // Stale data: stop and wait; the waiting does not count against any patience.
    restartTimers(now);
    return zero(why);
  }
  checkOscillation(now);
  if (params_.oscillation_timeout > 0.0 && state_ == State::Controlling &&
      now - last_oscillation_reset_ > params_.oscillation_timeout)
    return enterClearing(Trigger::Oscillation, now);
  switch (state_) {
    case State::Planning: return plan(now);
    case State::Controlling: return control(now);
    case State::Clearing: return clear(now);
    case State::Idle: break;
  }
  return {};
}

MoveBaseCore::Output MoveBaseCore::plan(double now) {
  std::string why;
  Path2D p;
  switch (backend_.makePlan(goal_, p, why)) {
    case NavBackend::PlanResult::Invalid:
      return stop(Outcome::Aborted, why);
    case NavBackend::PlanResult::Ok:
      plan_ = p;
      backend_.setPlan(plan_);
      state_ = State::Controlling;
      planning_retries_ = 0;
      last_valid_plan_ = now;  // controller patience runs on from the goal or recovery
      next_replan_ = params_.planner_frequency > 0.0 ? now + 1.0 / params_.planner_frequency : 1e300;
      return control(now);
    case NavBackend::PlanResult::Retry:
      break;
  }
  ++planning_retries_;
  const bool out_of_retries =
      params_.max_planning_retries >= 0 && planning_retries_ > params_.max_planning_retries;
  if (out_of_retries || now - last_valid_plan_ > params_.planner_patience)
    return enterClearing(Trigger::Planning, now);
  return zero("planning: " + why);
}

MoveBaseCore::Output MoveBaseCore::control(double now) {
  if (now >= next_replan_) {
    next_replan_ = now + 1.0 / params_.planner_frequency;
    std::string why;
    Path2D p;
    const auto r = backend_.makePlan(goal_, p, why);
    if (r == NavBackend::PlanResult::Invalid) return stop(Outcome::Aborted, why);
    if (r == NavBackend::PlanResult::Ok) {
      plan_ = p;
      backend_.setPlan(plan_);
      last_valid_plan_ = now;
    } else if (now - last_valid_plan_ > params_.planner_patience) {
      return enterClearing(Trigger::Planning, now);
    }
  }
  Twist2D cmd;
  switch (backend_.computeVelocity(cmd)) {
    case NavBackend::ControlResult::GoalReached:
      return stop(Outcome::Succeeded, "goal reached");
    case NavBackend::ControlResult::Ok: {
      last_valid_control_ = now;
      Output out;
      out.publish = true;
      out.cmd = cmd;
      return out;
    }
    case NavBackend::ControlResult::Failed:
      break;
  }
  if (now - last_valid_control_ > params_.controller_patience)
    return enterClearing(Trigger::Control, now);
  // A fresh plan often gets the controller going again (the obstacle may be new).
  state_ = State::Planning;
  return zero("no valid command; re-planning");
}

MoveBaseCore::Output MoveBaseCore::enterClearing(Trigger trigger, double now) {
  if (!params_.recovery_behavior_enabled || recovery_index_ >= recoveries_.size()) {
    const char* what = trigger == Trigger::Planning ? "no valid plan"
                       : trigger == Trigger::Control ? "no valid control command"
                                                     : "the robot kept oscillating";
    return stop(Outcome::Aborted, std::string("aborting: ") + what +
                                      (recoveries_.empty() ? "" : " even after all recovery behaviours"));
  }
  trigger_ = trigger;
  state_ = State::Clearing;
  recovery_started_ = false;
  return clear(now);
}

MoveBaseCore::Output MoveBaseCore::clear(double now) {
  if (recovery_index_ >= recoveries_.size()) return enterClearing(trigger_, now);
  RecoveryBehavior& r = *recoveries_[recovery_index_];
  const RecoveryContext ctx = backend_.recoveryContext();
  if (!recovery_started_) {
    r.start(ctx);
    recovery_started_ = true;
  }
  Twist2D cmd;
  const auto status = r.tick(ctx, cmd);
  if (status == RecoveryBehavior::Status::Running) {
    Output out;
    out.publish = true;
    out.cmd = cmd;
    out.text = "recovery: " + r.name();
    return out;
  }
  // Done or failed: the next trouble runs the next behaviour; plan again now.
  ++recovery_index_;
  recovery_started_ = false;
  state_ = State::Planning;
  restartTimers(now);
  return zero("recovery " + r.name() + (status == RecoveryBehavior::Status::Done ? " done" : " failed"));
}

}  // namespace nav
}  // namespace coverage_nav
