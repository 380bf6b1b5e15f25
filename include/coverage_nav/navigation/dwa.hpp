// Dynamic Window Approach local planner for a non-holonomic base (after Fox, Burgard and
// Thrun 1997, with the critics of ROS dwa_local_planner): velocity samples (v, w) inside
// the window the acceleration limits allow in one control period, reverse included down
// to min_vel_x; each sample rolled out at constant velocity for sim_time and scored by
// distance to the plan and the local goal (at the end point and at a point ahead of it),
// obstacle cost, an oscillation guard and a reverse penalty. Braking: the forward speed is
// capped so that the robot can stop at the goal (the cap may lie below the dynamic window:
// the base brakes at its own limit); every rollout must be able to brake to a stop from its
// end without touching anything; a footprint already in the inflated band is driven out
// along the move that lowers its cost fastest.
#pragma once

#include <string>
#include <vector>

#include "coverage_nav/navigation/costmap.hpp"

namespace coverage_nav {
namespace nav {

// m: a way out of the inflated band ends with the footprint this far clear of lethal cells,
// where gentle arcs (radius > ~1.3 m for a 0.84 m long footprint) no longer dip a corner in.
constexpr double kEscapeMargin = 0.05;

/** Parameters, named as dwa_local_planner names them (reverse_penalty and
 * reverse_only_when_blocked are ours). */
struct DwaParams {
  double max_vel_x = 1.0;        // m/s
  double min_vel_x = -0.3;       // m/s, negative: reverse allowed down to this speed
  double max_vel_theta = 1.0;    // rad/s
  double min_in_place_vel_theta = 0.2;  // rad/s, slowest useful rotation in place
  double acc_lim_x = 1.0;        // m/s^2
  double acc_lim_theta = 2.0;    // rad/s^2
  double sim_time = 1.7;         // s, rollout horizon
  double sim_granularity = 0.025;        // m between rollout points
  double angular_sim_granularity = 0.1;  // rad between rollout points
  int vx_samples = 6;
  int vth_samples = 20;
  double sim_period = 0.1;       // s, one control cycle (1 / controller_frequency)
  double path_distance_bias = 32.0;
  double goal_distance_bias = 24.0;
  double occdist_scale = 0.01;
  double forward_point_distance = 0.325;  // m
  double reverse_penalty = 20.0;          // cost per m/s of reverse speed
  bool reverse_only_when_blocked = true;  // reverse samples only where no turn in place is free
  double rotate_to_heading_min_angle = 1.0;  // rad, turn in place first when the path is off by more (0: off)
  double oscillation_reset_dist = 0.05;   // m
  double oscillation_reset_angle = 0.2;   // rad
  double xy_goal_tolerance = 0.15;        // m
  double yaw_goal_tolerance = 0.1;        // rad
  bool latch_xy_goal_tolerance = true;
  double trans_stopped_vel = 0.1;         // m/s
  double rot_stopped_vel = 0.1;           // rad/s
};

/** One scored rollout. */
struct Trajectory {
  Twist2D cmd;
  double cost = -1.0;  // < 0: invalid (collision or off the reachable grid)
  std::vector<Pose2D> poses;
};

/**
 * Stops the robot from flipping between forward and reverse, or left and right in place,
 * until it has moved oscillation_reset_dist or turned oscillation_reset_angle.
 */
class OscillationGuard {
 public:
  void reset() { forbid_v_ = forbid_w_ = 0; }
  void update(const Pose2D& pose, double reset_dist, double reset_angle);
  void record(const Pose2D& pose, const Twist2D& cmd);
  bool allowed(const Twist2D& cmd) const;

 private:
  int forbid_v_ = 0, forbid_w_ = 0;  // sign no longer allowed (0: none)
  Twist2D last_;
  Pose2D anchor_;
};

class DwaPlanner {
 public:
  enum class Status { Ok, GoalReached, NoValidCommand, NoPlan };

  explicit DwaPlanner(const DwaParams& p = {}) : params_(p) {}
  void setParams(const DwaParams& p) { params_ = p; }
  const DwaParams& params() const { return params_; }
  /**
   * @param footprint robot outline in base_link
   * @param check_cost centre cost from which the full outline must be checked: the
   *        inflation cost at the circumscribed radius (0 when inflation is smaller)
   */
  void setFootprint(const Polygon& footprint, uint8_t check_cost);

  /** New global plan, already in the costmap's frame; resets the goal latch. */
  void setPlan(const Path2D& plan);
  /** Same plan, moved (frame correction): keeps the goal latch and oscillation state. */
  void updatePlan(const Path2D& plan) { plan_ = plan; }
  /**
   * One control cycle.
   * @param cm local costmap (its frame: the plan's and the pose's)
   * @param pose robot pose, @param vel measured velocity (odometry)
   * @param cmd out: the command to send
   */
  Status computeVelocity(const Costmap2D& cm, const Pose2D& pose, const Twist2D& vel,
                         Twist2D& cmd);
  /** The best rollout of the last DWA search (for inspection and tests). */
  const Trajectory& best() const { return best_; }
  int evaluated() const { return evaluated_; }
  /** Why the last computeVelocity() found no command ("" after a success). */
  const std::string& failure() const { return failure_; }
  /** True when a footprint at `pose` hits a lethal or unknown cell. */
  bool collides(const Costmap2D& cm, const Pose2D& pose) const;
  /**
   * Lethal cells deep inside the footprint at `pose`: centres inside the outline moved one
   * cell inwards. collides() reads the outline only (as costmap_2d does), which suffices
   * while rollouts sweep it over every cell; an escape move that lets the outline cross an
   * obstacle (a box's corner) would leave it inside, unseen.
   */
  int lethalInside(const Costmap2D& cm, const Pose2D& pose) const;

 private:
  Status rotateToGoal(const Costmap2D& cm, const Pose2D& pose, const Twist2D& vel, Twist2D& cmd);
  bool search(const Costmap2D& cm, const Pose2D& pose, const Twist2D& vel, double v_cap,
              Twist2D& cmd);
  void prepareGrids(const Costmap2D& cm, const Pose2D& pose);
  double xyTolerance() const;
  /** Direction from the robot to the plan ~1 m ahead of its nearest point; false when too close. */
  bool pathHeading(const Pose2D& pose, double& heading) const;
  Status controlCycle(const Costmap2D& cm, const Pose2D& pose, const Twist2D& vel, Twist2D& cmd);
  /** Speed (m/s) the window's linear range is centred on (see dwa.cpp). */
  double rampingSpeed(const Twist2D& vel) const;
  /** Rate (rad/s, signed by `dir`) of an in-place turn with `left` rad to go. */
  double inPlaceRate(double left, double dir, const Twist2D& vel) const;
  /** In-place turn by `err` (rad) at the fastest rate that stops there; false when blocked. */
  bool turnInPlace(const Costmap2D& cm, const Pose2D& pose, const Twist2D& vel, double err,
                   Twist2D& cmd) const;
  void scoreTrajectory(const Costmap2D& cm, const Pose2D& pose, Trajectory& t) const;
  /** Cost of `t` s until the goal is reached (a rollout's arrival, or its whole horizon). */
  double timeCost(double t) const;
  /** Highest forward speed (m/s) from which the robot still stops within `d` (m) of the goal. */
  double goalSpeedCap(double d) const;
  /** True when braking from (v, w) at the acceleration limits, starting at `s`, touches nothing. */
  bool brakingTailClear(const Costmap2D& cm, Pose2D s, double v, double w) const;
  /**
   * How deep the footprint at `pose` lies in obstacles (0: no cost under its outline):
   * 10 per lethal or unknown outline cell (and for a centre within the inscribed radius),
   * plus cost / 254 per other outline cell. `lethal`: the number of those 10s.
   */
  double footprintPenalty(const Costmap2D& cm, const Pose2D& pose, int* lethal = nullptr) const;
  /**
   * The command that gets the footprint out of the inflated band fastest, to where it is
   * kEscapeMargin clear; false when none helps. `touching`: the footprint at `pose`
   * collides (else it is clear but not by the margin, and only a margin exit counts).
   * `continuing`: the last cycle's command (last_cmd_) was an escape move, kept while it
   * still qualifies.
   */
  bool escapeBand(const Costmap2D& cm, const Pose2D& pose, bool touching, bool continuing, Twist2D& cmd);
  /** True when the footprint padded by kEscapeMargin at `pose` touches nothing lethal. */
  bool clearWithMargin(const Costmap2D& cm, const Pose2D& pose) const;
  double goalDistance(const Costmap2D& cm, double x, double y) const;
  double gridDistance(const std::vector<float>& grid, const Costmap2D& cm, double x, double y) const;

  DwaParams params_;
  Polygon footprint_;
  Polygon escape_footprint_;  // footprint_ padded by kEscapeMargin
  bool escaping_ = false;  // this cycle's command is an escape move (no dithering between moves)
  Twist2D last_cmd_;  // the command of the last cycle (the base ramps towards it)
  uint8_t check_cost_ = kInscribed;  // centre costs from here up need a footprint check
  Path2D plan_;
  bool xy_latched_ = false;
  // Turning to the goal yaw was blocked short of the goal position: drive on to the goal
  // position itself (the goal pose is collision-free) before turning again.
  bool closing_in_ = false;
  bool turning_to_heading_ = false;  // hysteresis of rotate_to_heading_min_angle
  OscillationGuard osc_;
  std::vector<float> path_dist_, goal_dist_;
  Pose2D local_goal_;
  bool near_goal_ = false;
  Trajectory best_, scratch_;
  int evaluated_ = 0;
  int collided_ = 0, unreached_ = 0;  // of the last search: rollouts that hit / left the field
  std::string failure_;
};

/** 4-connected grid distance (m) from seed cells, through cells cheaper than 253. */
void gridDistanceField(const Costmap2D& cm, const std::vector<int>& seeds, std::vector<float>& out);

}  // namespace nav
}  // namespace coverage_nav
