// DWA rollouts and their critics, the braking tail of each rollout, and the way out of
// the inflated band when the footprint already touches an obstacle.
#include <algorithm>
#include <cmath>
#include <limits>

#include "coverage_nav/navigation/dwa.hpp"
#include "coverage_nav/navigation/footprint.hpp"

namespace coverage_nav {
namespace nav {
namespace {

constexpr float kUnreached = std::numeric_limits<float>::infinity();
constexpr double kSmoothGoalDistance = 1.0;  // m, see goalDistance()
constexpr double kEscapeHorizon = 1.0;       // s, how far a step-by-step escape is rolled out
constexpr double kEscapeExitHorizon = 3.0;   // s, how long an escape may take to get clear (0.9 m
                                             // at 0.3 m/s: past a tangent point, 0.84 m of side)
constexpr int kEscapeHitSlack = 3;           // lethal cells more than at the start, on the way out
constexpr double kEscapeStep = 0.05;         // s
constexpr double kEscapeSlack = 0.5;         // penalty (~ one cell's full soft cost) per step

}  // namespace

double DwaPlanner::timeCost(double t) const {
  // Seconds to the goal weigh as a tenth of a metre still to go each.
  return params_.goal_distance_bias * 0.1 * t;
}

double DwaPlanner::goalSpeedCap(double d) const {
  // sqrt(a d), not sqrt(2 a d): half the deceleration suffices, the rest covers the lag of
  // the odometry and of the base (one control cycle each).
  return std::sqrt(params_.acc_lim_x * std::max(0.0, d));
}

bool DwaPlanner::brakingTailClear(const Costmap2D& cm, Pose2D s, double v, double w) const {
  const DwaParams& p = params_;
  const double av = std::max(1e-3, p.acc_lim_x), aw = std::max(1e-3, p.acc_lim_theta);
  while (std::abs(v) > 1e-6 || std::abs(w) > 1e-6) {
    // Steps of sim_granularity (linear) or angular_sim_granularity, whichever comes first.
    const double dt = std::max(1e-3, std::min({std::abs(v) > 1e-6 ? p.sim_granularity / std::abs(v) : 1.0,
                                               std::abs(w) > 1e-6 ? p.angular_sim_granularity / std::abs(w) : 1.0,
                                               0.1}));
    const double nv = std::abs(v) <= av * dt ? 0.0 : v - std::copysign(av * dt, v);
    const double nw = std::abs(w) <= aw * dt ? 0.0 : w - std::copysign(aw * dt, w);
    const double mv = 0.5 * (v + nv), mw = 0.5 * (w + nw);
    s.x += mv * std::cos(s.yaw) * dt;
    s.y += mv * std::sin(s.yaw) * dt;
    s.yaw = wrapAngle(s.yaw + mw * dt);
    v = nv;
    w = nw;
    if (collides(cm, s)) return false;
  }
  return true;
}

double DwaPlanner::footprintPenalty(const Costmap2D& cm, const Pose2D& pose, int* lethal) const {
  // Lethal (or unknown) cells under the outline weigh 10 each; lower costs add their share,
  // so that moving away from the obstacle lowers the penalty even inside the band.
  double penalty = 0.0;
  int hits = 0;
  const Polygon fp = placeFootprint(footprint_, pose);
  for (size_t i = 0; i < fp.size(); ++i) {
    int x0, y0, x1, y1;
    cm.worldToMap(fp[i].x, fp[i].y, x0, y0);
    cm.worldToMap(fp[(i + 1) % fp.size()].x, fp[(i + 1) % fp.size()].y, x1, y1);
    walkLine(x0, y0, x1, y1, [&](int x, int y) {
      const uint8_t c = cm.inside(x, y) ? cm.cost(x, y) : kNoInformation;
      hits += c >= kLethal;
      penalty += c >= kLethal ? 10.0 : c / 254.0;
      return true;
    });
  }
  const uint8_t centre = cm.worldCost(pose.x, pose.y);
  if (centre >= kInscribed) penalty += 10.0, ++hits;
  if (lethal) *lethal = hits;
  return penalty;
}

bool DwaPlanner::clearWithMargin(const Costmap2D& cm, const Pose2D& pose) const {
  return cm.worldCost(pose.x, pose.y) < kInscribed &&
         cm.polygonOutlineCost(placeFootprint(escape_footprint_, pose)) < kLethal;
}

bool DwaPlanner::escapeBand(const Costmap2D& cm, const Pose2D& pose, bool touching, bool continuing,
                            Twist2D& cmd) {
  // Straight and gently curved moves, backwards and forwards. A move qualifies if
  //  - it gets the footprint kEscapeMargin clear within kEscapeExitHorizon (or, touching,
  //    just clear, which ranks after) with never more than kEscapeHitSlack lethal cells
  //    under it beyond those at the start: a robot parallel to a wall or a rim cannot turn
  //    off it without one end dipping in (it turns about a point on its axle), and the
  //    raster of an edge makes the count flicker by a cell as it moves; a move through a
  //    thin obstacle (a wall's line of scan hits) never qualifies, as the far edge of the
  //    footprint would cross it; or
  //  - touching, over kEscapeHorizon it never has more lethal cells under it than at the
  //    step before (the soft part of the penalty may wobble by kEscapeSlack) and it ends
  //    with a lower penalty: out of a wall it was pushed into, one step at a time.
  // The first kind wins, soonest out first (a straight one unless a curve is two steps
  // sooner, the last escape's move unless another is four sooner); else the one that
  // lowers the penalty most.
  if (!touching && clearWithMargin(cm, pose)) return false;  // not in the band: boxed in
  const DwaParams& p = params_;
  const double speed = p.min_vel_x < 0.0 ? std::min(-p.min_vel_x, p.max_vel_x) : 0.3 * p.max_vel_x;
  std::vector<double> vs{speed, 0.5 * speed};
  if (p.min_vel_x < 0.0) vs.insert(vs.begin(), {-speed, -0.5 * speed});
  int start_hits = 0;
  const double start = footprintPenalty(cm, pose, &start_hits);
  // No move may take an obstacle deeper inside the footprint than it is now: the outline's
  // slack let a reverse turn sweep the robot's side over obstacle's box corner (a collision).
  const int start_inside = lethalInside(cm, pose);
  const int steps = static_cast<int>(std::lround(kEscapeHorizon / kEscapeStep));
  const int exit_steps = static_cast<int>(std::lround(kEscapeExitHorizon / kEscapeStep));
  double best_key = 1e18, best_pen = start;
  bool found = false;
  for (double v : vs) {
    for (double w : {0.0, 0.3 * p.max_vel_theta, -0.3 * p.max_vel_theta}) {
      Pose2D s = pose;
      double last = start, end_pen = start;
      int last_hits = start_hits, margin_exit = -1, plain_exit = -1;
      bool monotone = touching, within_slack = true;
      bool steady = false;  // monotone over the whole of kEscapeHorizon
      for (int k = 1; k <= exit_steps && (monotone || within_slack) && margin_exit < 0; ++k) {
        s.x += v * std::cos(s.yaw) * kEscapeStep;
        s.y += v * std::sin(s.yaw) * kEscapeStep;
        s.yaw = wrapAngle(s.yaw + w * kEscapeStep);
        int hits = 0;
        const double pen = footprintPenalty(cm, s, &hits);
        if (cm.worldCost(s.x, s.y) >= check_cost_ && lethalInside(cm, s) > start_inside) {
          monotone = within_slack = steady = false;
          margin_exit = plain_exit = -1;
          break;
        }
        within_slack = within_slack && hits <= start_hits + kEscapeHitSlack;
        monotone = monotone && k <= steps && hits <= last_hits && pen <= last + kEscapeSlack;
        if (k <= steps) end_pen = pen;
        if (k == steps) steady = monotone;
        last = pen;
        last_hits = hits;
        if (plain_exit < 0 && touching && !collides(cm, s)) plain_exit = k;
        if (within_slack && clearWithMargin(cm, s)) margin_exit = k;
      }
      double key;
      if (margin_exit > 0)
        key = margin_exit;
      else if (plain_exit > 0 && within_slack)
        key = 1e6 + plain_exit;
      else if ((monotone || steady) && end_pen < start - 1e-9)
        key = 1e9 + end_pen;
      else
        continue;
      if (key < 1e9) {
        if (w != 0.0) key += 1.5;
        if (continuing && v == last_cmd_.v && w == last_cmd_.w) key -= 4.0;
      }
      if (key < best_key || (key == best_key && end_pen < best_pen)) {
        best_key = key;
        best_pen = end_pen;
        cmd = {v, w};
        found = true;
      }
    }
  }
  escaping_ = found;
  return found;
}

double DwaPlanner::gridDistance(const std::vector<float>& grid, const Costmap2D& cm, double x,
                                double y) const {
  int mx, my;
  if (!cm.worldToMap(x, y, mx, my)) return kUnreached;
  return grid[cm.index(mx, my)];
}

double DwaPlanner::goalDistance(const Costmap2D& cm, double x, double y) const {
  const double d = gridDistance(goal_dist_, cm, x, y);
  // Close to the goal the 4-connected cell distance is too coarse to steer by (the robot
  // stalls on a plateau short of it): use the straight-line distance there.
  if (d < kSmoothGoalDistance) return std::min(d, distance(x, y, local_goal_.x, local_goal_.y));
  return d;
}

void DwaPlanner::scoreTrajectory(const Costmap2D& cm, const Pose2D& pose, Trajectory& t) const {
  const DwaParams& p = params_;
  const double dt_lin = std::abs(t.cmd.v) > 1e-6 ? p.sim_granularity / std::abs(t.cmd.v) : 1e9;
  const double dt_ang = std::abs(t.cmd.w) > 1e-6 ? p.angular_sim_granularity / std::abs(t.cmd.w) : 1e9;
  const int steps = std::max(1, static_cast<int>(std::ceil(p.sim_time / std::min(dt_lin, dt_ang))));
  const double dt = p.sim_time / steps;
  t.poses.clear();
  Pose2D s = pose;
  const Pose2D& goal = plan_.back();
  double reach_time = -1.0;
  uint8_t worst = 0;
  for (int k = 0; k < steps; ++k) {
    s.x += t.cmd.v * std::cos(s.yaw) * dt;
    s.y += t.cmd.v * std::sin(s.yaw) * dt;
    s.yaw = wrapAngle(s.yaw + t.cmd.w * dt);
    if (collides(cm, s)) {
      t.cost = -1.0;
      t.poses.clear();  // empty: it collided (see search())
      return;
    }
    worst = std::max(worst, cm.worldCost(s.x, s.y));
    t.poses.push_back(s);
    // A rollout that reaches the goal ends there: otherwise only speeds that just get
    // there at the horizon score well, and the approach slows down endlessly.
    if (distance(s.x, s.y, goal.x, goal.y) < 0.5 * xyTolerance()) {
      reach_time = (k + 1) * dt;
      break;
    }
  }
  // The robot must be able to stop from the rollout's end (braking at the acceleration
  // limits) before touching anything. A rollout that reaches the goal arrives there at no
  // more than the goal speed cap (see computeVelocity), not at its sample speed.
  const double v_end = reach_time >= 0.0 ? std::min(std::abs(t.cmd.v), goalSpeedCap(0.5 * xyTolerance()))
                                         : std::abs(t.cmd.v);
  if (!brakingTailClear(cm, s, t.cmd.v < 0.0 ? -v_end : v_end, t.cmd.w)) {
    t.cost = -1.0;
    t.poses.clear();  // counts as a collision
    return;
  }
  const double path_d = gridDistance(path_dist_, cm, s.x, s.y);
  const double goal_d = goalDistance(cm, s.x, s.y);
  if (path_d == kUnreached || goal_d == kUnreached) {
    t.cost = -1.0;
    return;
  }
  if (reach_time >= 0.0) {
    // Arrived: the point ahead no longer matters, nor how near the goal within the arrival
    // radius (scored, it made slower rollouts that end a few cm nearer win, every cycle
    // again: the robot crawled the last metre); sooner is better.
    t.cost = p.path_distance_bias * path_d + timeCost(reach_time) +
             p.occdist_scale * worst + p.reverse_penalty * std::max(0.0, -t.cmd.v);
    return;
  }
  // A point ahead of the end pose rewards facing along the path and towards the goal.
  // It never looks past the goal, else stopping short of the goal would score as well as
  // reaching it.
  const double ahead = std::min(p.forward_point_distance, distance(s.x, s.y, goal.x, goal.y));
  const double fx = s.x + ahead * std::cos(s.yaw);
  const double fy = s.y + ahead * std::sin(s.yaw);
  const double far = cm.sizeXWorld() + cm.sizeYWorld();
  double align_d = gridDistance(path_dist_, cm, fx, fy);
  double front_d = goalDistance(cm, fx, fy);
  if (align_d == kUnreached) align_d = far;
  if (front_d == kUnreached) front_d = far;
  const double align_scale = near_goal_ ? 0.0 : p.path_distance_bias;
  // It has not arrived within the horizon: that time counts as for an arrival at its end,
  // on top of the distance still to go (without it a rollout ending 7 cm short of the goal
  // beat one reaching it 0.1 s before the horizon: from 1.7 m out the robot slowed to
  // 0.3 m/s and sped up again).
  t.cost = timeCost(p.sim_time) + p.path_distance_bias * path_d + p.goal_distance_bias * goal_d +
           align_scale * align_d + p.goal_distance_bias * front_d + p.occdist_scale * worst +
           p.reverse_penalty * std::max(0.0, -t.cmd.v);
}

}  // namespace nav
}  // namespace coverage_nav
