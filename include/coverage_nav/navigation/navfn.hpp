// Global planner in the style of NavFn / global_planner: a navigation potential grown from
// the goal over the costmap, and the path found by descending the potential's gradient from
// the start. Dijkstra (default): each cell's value from the quadratic (Eikonal)
// interpolation of its two cheapest neighbours, as NavFn does. A*: 8-connected edge costs
// with a Euclidean heuristic, as global_planner does.
#pragma once

#include <string>
#include <vector>

#include "coverage_nav/navigation/costmap.hpp"

namespace coverage_nav {
namespace nav {

/** Parameters, named as navfn / global_planner name them. */
struct NavfnParams {
  bool allow_unknown = true;       // plan through unknown (255) cells
  double default_tolerance = 0.0;  // m, a blocked goal may move this far to a free cell
  bool use_dijkstra = true;        // false: A* on 8-connected edge costs (expands fewer cells)
  double neutral_cost = 50.0;      // cost of crossing a free cell
  double cost_factor = 3.0;        // multiplies the cell cost on top of neutral_cost
  double escape_distance = 0.5;    // m, around the start inscribed cells may be crossed
};

class NavfnPlanner {
 public:
  enum class Status { Ok, StartOffMap, GoalOffMap, GoalInObstacle, NoPath };
  static const char* describe(Status s);

  explicit NavfnPlanner(const NavfnParams& p = {}) : params_(p) {}
  void setParams(const NavfnParams& p) { params_ = p; }
  const NavfnParams& params() const { return params_; }

  /**
   * Plans on `costmap` (its world frame) from `start` to `goal`. On success `plan` runs
   * from the start to the goal (poses about half a cell apart, yaw along the path, the last
   * one with the goal's yaw).
   */
  Status makePlan(const Costmap2D& costmap, const Pose2D& start, const Pose2D& goal,
                  Path2D& plan);
  /** Potential of the last plan (row-major, +inf where not reached). */
  const std::vector<float>& potential() const { return pot_; }
  /** Cells expanded by the last plan (for benchmarks). */
  size_t expansions() const { return expansions_; }

 private:
  bool traversable(int i) const { return travel_[i] > 0.0f; }
  void buildTravelCosts(const Costmap2D& cm, int sx, int sy);
  bool findGoalCell(const Costmap2D& cm, int& gx, int& gy) const;
  bool propagate(int start_idx, int goal_idx);
  void propagateDijkstra(int start_idx, int goal_idx);
  void propagateAStar(int start_idx, int goal_idx);
  float updatedPotential(int i) const;
  bool extractPath(const Costmap2D& cm, int sx, int sy, int gx, int gy, Path2D& plan) const;
  void gradientAt(int i, double& gx, double& gy) const;

  NavfnParams params_;
  int nx_ = 0, ny_ = 0;
  std::vector<float> travel_;  // cost of crossing each cell; 0 = blocked
  std::vector<float> pot_;
  size_t expansions_ = 0;
};

}  // namespace nav
}  // namespace coverage_nav
