#include "coverage_nav/navigation/dwa.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <utility>

#include "coverage_nav/navigation/footprint.hpp"
#include "coverage_nav/navigation/keepout.hpp"

namespace coverage_nav {
namespace nav {
namespace {

constexpr float kUnreached = std::numeric_limits<float>::infinity();
constexpr double kClosingInTolerance = 0.3;  // of xy_goal_tolerance, see computeVelocity()
constexpr double kHeadingLookahead = 1.0;    // m along the plan, see pathHeading()
constexpr double kHeadingDone = 0.3;         // rad: a turn to the path heading hands over here

int sign(double v, double eps) { return v > eps ? 1 : (v < -eps ? -1 : 0); }

/** Evenly spaced samples over [lo, hi] (both ends included; one sample when lo == hi). */
std::vector<double> samples(double lo, double hi, int n) {
  std::vector<double> out;
  if (hi - lo < 1e-9 || n <= 1) return {0.5 * (lo + hi)};
  for (int i = 0; i < n; ++i) out.push_back(lo + (hi - lo) * i / (n - 1));
  return out;
}

}  // namespace

// ---------------------------------------------------------------- oscillation guard

void OscillationGuard::update(const Pose2D& pose, double reset_dist, double reset_angle) {
  if (!forbid_v_ && !forbid_w_) return;
  if (distance(pose.x, pose.y, anchor_.x, anchor_.y) > reset_dist ||
      std::abs(wrapAngle(pose.yaw - anchor_.yaw)) > reset_angle)
    reset();
}

void OscillationGuard::record(const Pose2D& pose, const Twist2D& cmd) {
  const int sv = sign(cmd.v, 1e-3), lv = sign(last_.v, 1e-3);
  if (sv != 0 && lv == -sv) forbid_v_ = -sv, anchor_ = pose;
  // Left-right flips only matter while turning in place.
  const int sw = sign(cmd.w, 1e-3), lw = sign(last_.w, 1e-3);
  if (sv == 0 && sw != 0 && lw == -sw) forbid_w_ = -sw, anchor_ = pose;
  last_ = cmd;
}

bool OscillationGuard::allowed(const Twist2D& cmd) const {
  if (forbid_v_ && sign(cmd.v, 1e-3) == forbid_v_) return false;
  if (forbid_w_ && sign(cmd.v, 1e-3) == 0 && sign(cmd.w, 1e-3) == forbid_w_) return false;
  return true;
}

// ---------------------------------------------------------------- grid distance

void gridDistanceField(const Costmap2D& cm, const std::vector<int>& seeds, std::vector<float>& out) {
  const int nx = cm.sizeX(), ny = cm.sizeY();
  out.assign(static_cast<size_t>(nx) * ny, kUnreached);
  std::deque<int> q;
  for (int s : seeds)
    if (out[s] == kUnreached) out[s] = 0.0f, q.push_back(s);
  const float step = static_cast<float>(cm.resolution());
  const auto& d = cm.data();
  while (!q.empty()) {
    const int i = q.front();
    q.pop_front();
    const int x = i % nx, y = i / nx;
    const int nbr[4] = {x > 0 ? i - 1 : -1, x < nx - 1 ? i + 1 : -1, y > 0 ? i - nx : -1,
                        y < ny - 1 ? i + nx : -1};
    for (int n : nbr) {
      if (n < 0 || out[n] != kUnreached || d[n] >= kInscribed) continue;
      out[n] = out[i] + step;
      q.push_back(n);
    }
  }
}

// ---------------------------------------------------------------- planner

void DwaPlanner::setFootprint(const Polygon& footprint, uint8_t check_cost) {
  footprint_ = footprint;
  escape_footprint_ = padFootprint(footprint, kEscapeMargin);
  check_cost_ = check_cost;
}

void DwaPlanner::setPlan(const Path2D& plan) {
  // A re-plan to the same goal keeps the latch (no driving off again while turning there).
  const bool same_goal = !plan_.empty() && !plan.empty() &&
                         distance(plan_.back().x, plan_.back().y, plan.back().x, plan.back().y) < 1e-3 &&
                         std::abs(wrapAngle(plan_.back().yaw - plan.back().yaw)) < 1e-3;
  plan_ = plan;
  if (!same_goal) {
    xy_latched_ = false;
    closing_in_ = false;
    turning_to_heading_ = false;
    osc_.reset();
  }
}

bool DwaPlanner::collides(const Costmap2D& cm, const Pose2D& pose) const {
  const uint8_t centre = cm.worldCost(pose.x, pose.y);
  if (centre >= kInscribed) return true;  // an obstacle within the inscribed circle
  if (centre < check_cost_) return false;
  return cm.polygonOutlineCost(placeFootprint(footprint_, pose)) >= kLethal;
}

int DwaPlanner::lethalInside(const Costmap2D& cm, const Pose2D& pose) const {
  const Polygon inner = placeFootprint(padFootprint(footprint_, -cm.resolution()), pose);
  double x0 = 1e18, y0 = 1e18, x1 = -1e18, y1 = -1e18;
  for (const auto& q : inner) x0 = std::min(x0, q.x), y0 = std::min(y0, q.y), x1 = std::max(x1, q.x), y1 = std::max(y1, q.y);
  int mx0, my0, mx1, my1;
  cm.worldToMap(x0, y0, mx0, my0);
  cm.worldToMap(x1, y1, mx1, my1);
  mx0 = std::max(0, mx0), my0 = std::max(0, my0);
  mx1 = std::min(cm.sizeX() - 1, mx1), my1 = std::min(cm.sizeY() - 1, my1);
  int count = 0;
  for (int my = my0; my <= my1; ++my)
    for (int mx = mx0; mx <= mx1; ++mx) {
      if (cm.cost(mx, my) != kLethal) continue;
      double wx, wy;
      cm.mapToWorld(mx, my, wx, wy);
      count += insidePolygon(inner, wx, wy);
    }
  return count;
}

void DwaPlanner::prepareGrids(const Costmap2D& cm, const Pose2D& pose) {
  // The plan from its point nearest the robot, as far as it stays inside the window.
  size_t nearest = 0;
  double best = 1e18;
  for (size_t i = 0; i < plan_.size(); ++i) {
    const double d = distance(plan_[i].x, plan_[i].y, pose.x, pose.y);
    if (d < best) best = d, nearest = i;
  }
  std::vector<int> path_cells;
  local_goal_ = plan_[nearest];
  for (size_t i = nearest; i < plan_.size(); ++i) {
    int mx, my;
    if (!cm.worldToMap(plan_[i].x, plan_[i].y, mx, my)) break;
    local_goal_ = plan_[i];
    // Plan cells inside a new obstacle are no target: the path around it is.
    if (cm.cost(mx, my) < kInscribed) path_cells.push_back(cm.index(mx, my));
  }
  gridDistanceField(cm, path_cells, path_dist_);
  int gx, gy;
  cm.worldToMap(local_goal_.x, local_goal_.y, gx, gy);
  std::vector<int> goal_cells;
  if (cm.cost(gx, gy) < kInscribed) {
    goal_cells.push_back(cm.index(gx, gy));
  } else {
    // Goal cell blocked: aim at the reachable path cell closest to it.
    double bd = 1e18;
    int bi = -1;
    for (int c : path_cells) {
      double wx, wy;
      cm.mapToWorld(c % cm.sizeX(), c / cm.sizeX(), wx, wy);
      const double d = distance(wx, wy, local_goal_.x, local_goal_.y);
      if (d < bd) bd = d, bi = c;
    }
    if (bi >= 0) goal_cells.push_back(bi);
  }
  gridDistanceField(cm, goal_cells, goal_dist_);
  const Pose2D& g = plan_.back();
  near_goal_ = distance(pose.x, pose.y, g.x, g.y) < params_.forward_point_distance;
}

bool DwaPlanner::search(const Costmap2D& cm, const Pose2D& pose, const Twist2D& vel, double v_cap,
                        Twist2D& cmd) {
  const DwaParams& p = params_;
  // The goal cap may lie below the window: then it is the only forward speed sampled, and
  // the base brakes at its own limit (stepping down one window from a lagging odometry
  // speed brakes too softly: the robot rolls on past the goal).
  const double v_at = rampingSpeed(vel);
  const double v_hi = std::max(p.min_vel_x, std::min(v_cap, v_at + p.acc_lim_x * p.sim_period));
  const double v_lo = std::min(v_hi, std::max(p.min_vel_x, v_at - p.acc_lim_x * p.sim_period));
  const double w_lo = std::max(-p.max_vel_theta, vel.w - p.acc_lim_theta * p.sim_period);
  const double w_hi = std::min(p.max_vel_theta, vel.w + p.acc_lim_theta * p.sim_period);
  std::vector<double> vs = samples(v_lo, v_hi, p.vx_samples);
  if (v_lo < 0.0 && v_hi > 0.0) vs.push_back(0.0);  // rotation in place is always a candidate
  const std::vector<double> ws = samples(w_lo, w_hi, p.vth_samples);
  best_.cost = -1.0;
  evaluated_ = collided_ = unreached_ = 0;
  if (p.reverse_only_when_blocked && v_lo < 0.0 && v_hi >= 0.0) {
    // Backing up is slow (|min_vel_x| << max_vel_x): the myopic critics would still pick
    // it for a goal behind the robot and reverse all the way there. Only where no turn in
    // place is free (a tight spot) do the reverse samples stay.
    // "Free": a quarter turn in place, one way or the other, touches nothing.
    bool turn_free = false;
    const double step = std::max(0.02, p.angular_sim_granularity);
    for (const double dir : {1.0, -1.0}) {
      bool clear = true;
      for (double a = step; a <= M_PI / 2 + 1e-9 && clear; a += step)
        clear = !collides(cm, {pose.x, pose.y, pose.yaw + dir * a});
      turn_free = turn_free || clear;
    }
    if (turn_free) {
      vs.erase(std::remove_if(vs.begin(), vs.end(), [](double v) { return v < -1e-9; }), vs.end());
      if (std::find(vs.begin(), vs.end(), 0.0) == vs.end()) vs.push_back(0.0);
    }
  }
  for (bool guarded : {true, false}) {
    for (double v : vs) {
      for (double w : ws) {
        scratch_.cmd = {v, w};
        if (guarded && !osc_.allowed(scratch_.cmd)) continue;
        scoreTrajectory(cm, pose, scratch_);
        ++evaluated_;
        if (scratch_.cost < 0.0) ++(scratch_.poses.empty() ? collided_ : unreached_);
        if (scratch_.cost >= 0.0 && (best_.cost < 0.0 || scratch_.cost < best_.cost))
          std::swap(best_, scratch_);
      }
    }
    // The guard must never leave the robot standing: then it gives way.
    const bool standing = std::abs(best_.cmd.v) < 1e-3 && std::abs(best_.cmd.w) < 1e-3;
    if (best_.cost >= 0.0 && !standing) break;
    if (guarded) osc_.reset();
  }
  if (best_.cost < 0.0) {
    failure_ = "all " + std::to_string(evaluated_) + " rollouts invalid (" + std::to_string(collided_) +
               " collide, " + std::to_string(unreached_) + " end off the path's reach)";
    if (collides(cm, pose)) failure_ += "; the footprint at the robot already touches an obstacle";
    return false;
  }
  cmd = best_.cmd;
  return true;
}

DwaPlanner::Status DwaPlanner::rotateToGoal(const Costmap2D& cm, const Pose2D& pose,
                                            const Twist2D& vel, Twist2D& cmd) {
  const DwaParams& p = params_;
  const double err = wrapAngle(plan_.back().yaw - pose.yaw);
  const bool stopped = std::abs(vel.v) <= p.trans_stopped_vel && std::abs(vel.w) <= p.rot_stopped_vel;
  if (std::abs(err) <= p.yaw_goal_tolerance) {
    cmd = {};
    return stopped ? Status::GoalReached : Status::Ok;
  }
  if (std::abs(vel.v) > p.trans_stopped_vel) {
    // Brake first, then turn. A zero command, not one step below the measured speed: the
    // odometry lags the base, and stepping down from a lagging speed brakes too softly
    // (the robot rolls on past the goal). The base's own limits shape the stop.
    cmd = {};
    return Status::Ok;
  }
  // Fastest rate that can still stop at the goal yaw, within the acceleration window;
  // the short way round first, the long way when that one is blocked.
  const auto blocked = [&](double w) {
    for (double t = p.sim_period; t <= 3.0 * p.sim_period + 1e-9; t += p.sim_period)
      if (collides(cm, {pose.x, pose.y, pose.yaw + w * t})) return true;
    return false;
  };
  for (const double dir : {err > 0 ? 1.0 : -1.0, err > 0 ? -1.0 : 1.0}) {
    const double left = dir * err > 0 ? std::abs(err) : 2.0 * M_PI - std::abs(err);
    const double w = inPlaceRate(left, dir, vel);
    // Still turning the other way past the goal yaw (an overshoot seen late through the
    // odometry): the window's command would keep it turning away, round the long way; a
    // stop brakes at the base's limit and the next cycles turn back, if that way is free.
    if (dir * err > 0 && w * dir < 1e-6 && !blocked(dir * p.min_in_place_vel_theta)) {
      cmd = {};
      return Status::Ok;
    }
    if (std::abs(w) < 1e-6 || blocked(w)) continue;
    cmd = {0.0, w};
    return Status::Ok;
  }
  cmd = {};
  failure_ = "turning to the goal yaw would collide";
  return Status::NoValidCommand;
}

bool DwaPlanner::pathHeading(const Pose2D& pose, double& heading) const {
  size_t nearest = 0;
  double best = 1e18;
  for (size_t i = 0; i < plan_.size(); ++i) {
    const double d = distance(plan_[i].x, plan_[i].y, pose.x, pose.y);
    if (d < best) best = d, nearest = i;
  }
  size_t j = nearest;
  while (j + 1 < plan_.size() && distance(plan_[j].x, plan_[j].y, pose.x, pose.y) < kHeadingLookahead) ++j;
  if (distance(plan_[j].x, plan_[j].y, pose.x, pose.y) < 0.5 * kHeadingLookahead) return false;
  heading = std::atan2(plan_[j].y - pose.y, plan_[j].x - pose.x);
  return true;
}

double DwaPlanner::rampingSpeed(const Twist2D& vel) const {
  // The speed the dynamic window is centred on: the odometry's, or the last command while
  // the odometry shows the base still ramping up to it. The odometry lags a cycle, so a
  // window around it ramped at half acc_lim_x (the mission's starts took 1.4 s to 0.8 m/s,
  // 0.7 at the limit). At most one cycle's step ahead of the odometry: a base held back
  // (pushing against something) does not let the command run away from it. Forwards only:
  // backing up is slow and short, and done in tight spots where the window is best left
  // where the base is (centred on the command, a reverse out of a corner turned the wrong way).
  const double step = params_.acc_lim_x * params_.sim_period;
  const bool ramping = vel.v >= 0.0 && last_cmd_.v > vel.v;
  return ramping ? std::min(last_cmd_.v, vel.v + step) : vel.v;
}

double DwaPlanner::inPlaceRate(double left, double dir, const Twist2D& vel) const {
  // The fastest rate that still stops `left` rad on (braking at half acc_lim_theta: the
  // other half covers the lag of the odometry and of the base, one cycle each; at the full
  // rate a quarter turn overshot by 0.12 rad and swung back), within one cycle's
  // acceleration of the rate the base is at. That is the last command when the odometry
  // shows the base still ramping up to it: from the odometry's lagging rate the turn
  // ramped at half its acceleration.
  const DwaParams& p = params_;
  double w = std::min(p.max_vel_theta, std::sqrt(p.acc_lim_theta * left));
  w = std::max(w, p.min_in_place_vel_theta) * dir;
  const bool ramping = last_cmd_.w * vel.w >= 0.0 && std::abs(last_cmd_.w) > std::abs(vel.w) &&
                       std::abs(last_cmd_.v) < 1e-6;
  const double at = ramping ? last_cmd_.w : vel.w;
  return std::clamp(w, at - p.acc_lim_theta * p.sim_period, at + p.acc_lim_theta * p.sim_period);
}

bool DwaPlanner::turnInPlace(const Costmap2D& cm, const Pose2D& pose, const Twist2D& vel, double err,
                             Twist2D& cmd) const {
  const DwaParams& p = params_;
  const double w = inPlaceRate(std::abs(err), err > 0 ? 1.0 : -1.0, vel);
  if (std::abs(w) < 1e-6) return false;
  for (double t = p.sim_period; t <= 3.0 * p.sim_period + 1e-9; t += p.sim_period)
    if (collides(cm, {pose.x, pose.y, pose.yaw + w * t})) return false;
  cmd = {0.0, w};
  return true;
}

double DwaPlanner::xyTolerance() const {
  return closing_in_ ? kClosingInTolerance * params_.xy_goal_tolerance : params_.xy_goal_tolerance;
}

DwaPlanner::Status DwaPlanner::computeVelocity(const Costmap2D& cm, const Pose2D& pose,
                                               const Twist2D& vel, Twist2D& cmd) {
  const Status s = controlCycle(cm, pose, vel, cmd);
  last_cmd_ = cmd;
  return s;
}

DwaPlanner::Status DwaPlanner::controlCycle(const Costmap2D& cm, const Pose2D& pose,
                                            const Twist2D& vel, Twist2D& cmd) {
  cmd = {};
  failure_.clear();
  if (plan_.empty()) {
    failure_ = "no plan";
    return Status::NoPlan;
  }
  // Already in the inflated band (an overshoot, a pushed robot): no rollout is valid, so
  // drive out first, along the move that lowers the footprint's cost fastest.
  const bool was_escaping = std::exchange(escaping_, false);
  const bool touching = collides(cm, pose);
  if (touching) {
    if (escapeBand(cm, pose, true, was_escaping, cmd)) return Status::Ok;
    cmd = {};
  }
  const Pose2D& goal = plan_.back();
  const double goal_dist = distance(pose.x, pose.y, goal.x, goal.y);
  const double tol = xyTolerance();
  if (goal_dist <= tol && params_.latch_xy_goal_tolerance) xy_latched_ = true;
  if (xy_latched_ || goal_dist <= tol) {
    const Status s = rotateToGoal(cm, pose, vel, cmd);
    // Blocked both ways short of the goal position (a wall beside a loose tolerance):
    // give up the latch and drive on to the goal position, where the turn is free.
    if (s != Status::NoValidCommand || closing_in_ || goal_dist < kClosingInTolerance * params_.xy_goal_tolerance)
      return s;
    xy_latched_ = false;
    closing_in_ = true;
    failure_.clear();
  }
  osc_.update(pose, params_.oscillation_reset_dist, params_.oscillation_reset_angle);
  // Path far off the heading (a goal behind, a start facing the wrong way): stop and turn
  // in place at full rate, as the ideal run does; the DWA window would only crawl round
  // in arcs (or, symmetric, stand still). Blocked: the DWA search below deals with it.
  double heading;
  if (params_.rotate_to_heading_min_angle > 0.0 && pathHeading(pose, heading)) {
    const double err = wrapAngle(heading - pose.yaw);
    const double limit = turning_to_heading_ ? kHeadingDone : params_.rotate_to_heading_min_angle;
    turning_to_heading_ = std::abs(err) > limit;
    if (turning_to_heading_) {
      if (std::abs(vel.v) > params_.trans_stopped_vel) {  // brake first (see rotateToGoal), then turn
        cmd = {};
        return Status::Ok;
      }
      // Only a turn that is free all the way to the heading (else a tight spot: the DWA
      // search, reverse included, gets out of it).
      bool free = true;
      const double step = std::max(0.02, params_.angular_sim_granularity);
      for (double a = step; a < std::abs(err) + step && free; a += step)
        free = !collides(cm, {pose.x, pose.y, pose.yaw + (err > 0 ? a : -a)});
      if (free && turnInPlace(cm, pose, vel, err, cmd)) return Status::Ok;
      turning_to_heading_ = false;
    }
  }
  prepareGrids(cm, pose);
  // Never faster than a stop at the goal allows: no overshoot, no swing back (#147).
  const double v_cap = std::min(params_.max_vel_x, goalSpeedCap(goal_dist));
  if (!search(cm, pose, vel, v_cap, cmd)) {
    // Clear, but too close to something to turn (a robot parallel to a wall, a few cm off:
    // every arc dips a corner in, while straight on leads nowhere): drive out of the band
    // as from inside it, far enough for the search to find arcs again (touching, the
    // escape above found nothing already).
    if (!touching && escapeBand(cm, pose, false, was_escaping, cmd)) {
      failure_.clear();
      return Status::Ok;
    }
    return Status::NoValidCommand;
  }
  osc_.record(pose, cmd);
  return Status::Ok;
}

}  // namespace nav
}  // namespace coverage_nav
