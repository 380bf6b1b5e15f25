"""The robot-shaped move_base configurations of test/configs/ (see its README.md): per robot,
the (NS, FILE) pairs in the order its move_base.launch loads them, and the same as the
--nav-params arguments of scripts/bench_navigation."""
import os

CONFIGS = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "configs"))

LOADS = {
    "husky_like": [("move_base", "planner.yaml"), ("move_base", "move_base.yaml"),
                   ("move_base/global_costmap", "costmap_common.yaml"),
                   ("move_base/local_costmap", "costmap_common.yaml"),
                   ("move_base/local_costmap", "costmap_local.yaml"),
                   ("move_base/global_costmap", "costmap_global_static.yaml")],
    "jackal_like": [("move_base/global_costmap", "costmap_common_params.yaml"),
                    ("move_base/local_costmap", "costmap_common_params.yaml"),
                    ("move_base", "local_costmap_params.yaml"), ("move_base", "global_costmap_params.yaml"),
                    ("move_base", "base_local_planner_params.yaml"), ("move_base", "move_base_params.yaml"),
                    ("move_base", "planners.yaml")],
    "turtlebot3_like": [("move_base/global_costmap", "costmap_common_params.yaml"),
                        ("move_base/local_costmap", "costmap_common_params.yaml"),
                        ("move_base", "local_costmap_params.yaml"), ("move_base", "global_costmap_params.yaml"),
                        ("move_base", "move_base_params.yaml"), ("move_base", "dwa_local_planner_params.yaml")],
}


def specs(robot, leave_out=()):
    """[(NS, absolute FILE), ...] of ``robot``, but the files named in ``leave_out``."""
    return [(ns, os.path.join(CONFIGS, robot, name)) for ns, name in LOADS[robot] if name not in leave_out]


def nav_params_args(robot, leave_out=()):
    """bench_navigation's arguments for ``robot``: --nav-params NS=FILE, ..."""
    return [a for ns, path in specs(robot, leave_out) for a in ("--nav-params", f"{ns}={path}")]

# What move_base does not use of the TurtleBot3-like files, in its one warning (names below its
# namespace; an entry may carry why in parentheses).
TURTLEBOT3_IGNORED = ["DWAPlannerROS/max_scaling_factor", "DWAPlannerROS/min_vel_trans",
                      "DWAPlannerROS/publish_cost_grid_pc (true: only false is implemented",
                      "DWAPlannerROS/publish_traj_pc (true: only false is implemented",
                      "DWAPlannerROS/scaling_speed", "DWAPlannerROS/stop_time_buffer"]
