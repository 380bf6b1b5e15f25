"""The coordinator's parameters (config/coordinator.yaml's coordinator section), each
declared once, with its unit and why it has its default next to it."""
from __future__ import annotations

from dataclasses import dataclass, field

import yaml

from coverage_nav.config_fields import dataclass_from_dict


@dataclass
class MissionConfig:
    """Coordinator parameters; each is declared once here (units in the comments)."""

    algorithm: str = "boustrophedon"        # default planner when the goal leaves it empty
    navigation: str = "move_base"           # default MoveBase server kind: move_base | rl
    navigation_servers: dict = field(default_factory=lambda: {"move_base": "/move_base",
                                                              "rl": "/rl_controller"})
    subarea_size: float = 10.0              # m, about the side of the sub-area tiles (0 in a goal: this);
    #   5 m tiles cut `simple` into 4 with 4 m lanes, 2 headlands a side and 3 plans each: 8.5-9.0 sim
    #   min against 5.2 as one
    sliver_fraction: float = 0.3            # 1, tiles smaller than this x size² join a neighbour
    max_replans: int = 3                    # plans per sub-area after the first
    blocked_wait: float = 5.0               # s (sim), wait before retrying a pose that failed
    pose_timeout: float = 60.0              # s (sim), a pose not reached by then fails
    stall_time: float = 8.0                 # s (sim), a pose whose robot neither moved stall_distance
    #   nor turned stall_angle this long fails (move_base's oscillation recoveries took ~57 s); 0: off
    stall_distance: float = 0.05            # m
    stall_angle: float = 0.15               # rad
    retry_room: float = 0.10                # m, a turn pose retried after a failure is moved this much
    #   farther off the area's edges than turn_clearance (the robot had stopped too near them to turn)
    drive_runs: bool = True                 # a pass pose's goal is the end of its straight run
    pass_distance: float = 0.5              # m, a pose on a straight run counts once this near
    line_tolerance: float = 0.08            # m, a robot farther than this off the run a pass pose
    #   starts is steered onto it first: the pose is the goal and counts only join_distance near
    join_distance: float = 0.15             # m, that nearness
    corner_angle: float = 0.5               # rad, turns sharper than this are driven to exactly
    skip_new_fraction: float = 0.03         # 1, a pose adding less of its disc is skipped
    transit_distance: float = 2.5           # m, a pose farther from the robot ...
    transit_new_fraction: float = 0.0       # 1, ... is skipped when it adds less than this; 0: off
    #   (as skip_new_fraction). At 0.12 simple took 4.6-6.0 sim min instead of 5.2-8.4, but covered
    #   96.5 % with amcl and obstacle_part 92.2 % of its reachable part: gaps by the box were skipped
    min_gap_cells: int = 12                 # cells, smaller uncovered crumbs are not re-planned
    exclude_after_failures: int = 2         # failed poses over a cell before it is dropped
    unstick_distance: float = 0.65          # m, a robot nearer the area edge after a failed pose
    #   is driven straight off it before the retry (move_base finds no command there); 0: off
    unstick_speed: float = 0.2              # m/s, that drive
    unstick_half: float = 0.44              # m, half side of the square checked for obstacles ahead of
    #   that drive (footprint 0.80 x 0.84 + padding); 0: unchecked (it drove into circuit's fountain)
    unstick_look: float = 0.15              # m, how far ahead (or behind) along the drive
    unstick_time: float = 4.0               # s (sim), at most this long
    robot_radius: float = 0.53              # m, for the planner: lanes this far from the area edge
    #   (inscribed 0.42 + footprint padding 0.02 + 0.09 for localization error, yaw and the local
    #   costmap's raster of a wall at an angle; at 0.50 an amcl robot got stuck beside a wall)
    approach_distance: float = 1.5          # m, a pose nearer the edge than turn_clearance and
    #   farther than this from the robot is approached through a stop turn_clearance off the edge
    jog_tolerance: float = 0.08             # m, poses off the line of their neighbours by less are
    #   dropped (a planner's cell-sized jogs would each be a stop and two turns)
    rejoin_distance: float = 0.8            # m, a lane whose end turn moved off the edge goes
    #   back to the planned line this far from the turn (a lane along a wall stays on it)
    rejoin_angle: float = 0.15              # rad, ... or farther, so that the way off the line to
    #   the moved turn is no steeper than this (from 0.53 m off a wall the robot cannot turn more
    #   than a few degrees off it: its rear corner dips in; at 20 deg it stood until the stall cut)
    approach_angle: float = 0.4             # rad, a nearer pose at the edge gets the stop too when
    #   the way to it heads into the edge more steeply than this
    turn_clearance: float = 0.66            # m, poses where the robot turns in place are moved
    #   at least this far from the area edge (circumscribed 0.58 + padding + cells); 0: off
    corner_turn_clearance: float = 0.74     # m, the same in a corner of the area (two edges):
    #   arriving along one wall the robot stops a few cm short of the pose's offset from the
    #   other, and a 0.66 m corner left it unable to turn (stalled up to 100 s); 0: as turn_clearance
    coverage_radius: float = 0.58           # m, r_c (DESIGN §4)
    headland: bool = True                   # each sub-area first drives its piece of the area's
    #   outline, headland_offset inside it (coordinator.edges); the planner gets the rest
    headland_offset: float = 0.53           # m, from the area edge (as robot_radius; the coverage
    #   disc, 0.58, still reaches the edge)
    headland_step: float = 1.0              # m, pose spacing along the headland
    headland_map_obstacles: bool = True     # the headland runs round the map's obstacles in the area
    #   too (a fountain, walls the polygon runs over: coordinator.edges.map_free_space); false: the
    #   area's outline only (circuit: the re-plans of the ring round its fountain took 6 of 15 min)
    headland_obstacle_min_area: float = 0.25  # m², smaller map obstacles get no ring of their own
    early_plan: bool = True                 # a sub-area's first plan is asked for when its headland
    #   is planned, computed while the robot drives it, taken if nothing changed meanwhile
    early_plan_tolerance_cells: int = 50    # cells, this many new unmapped obstacle cells (none gone)
    #   and the early plan is still taken (circuit with amcl: dropped in every run, 6 s stood)
    obstacle_clearance: float = 0.46        # m, a pose the robot drives on is moved at least this
    #   far from obstacles (map and costmap: coordinator.clearance) before it is sent; a pose where
    #   it turns in place, turn_clearance; 0: off (move_base then spends a minute on each)
    solid_extent: float = 3.0               # m, unmapped obstacles no wider than this are filled to
    #   their convex hull (the lidar sees a box's near faces only; its inside looked free)
    edge_obstacle_band: float = 0.2         # m, unmapped cells this near the area's edge (or outside) are the
    #   virtual walls' scan hits for the planner and the pose checks (at 0.1 m a corner pose 0.74 m off
    #   both edges still read blocked: hits 0.1-0.15 m in); this near a map obstacle, that obstacle
    #   seen a few cm off (the localizer's error)
    static_obstacle_dwell: float = 10.0     # s (sim), an unmapped obstacle cell seen this long in a row is static ...
    static_obstacle_memory: float = 600.0   # s (sim), ... and stays in targets' and plans' obstacles this long after
    #   it was last seen (the costmap's reset forgets it); 0: off
    clear_shift: float = 0.5                # m, at most this far; a pose that needs more is blocked
    u_turn_arcs: bool = True                # a lane change (a U-turn) is driven as a half circle of
    #   the lane width, without stopping (coordinator.arcs), where its footprint fits the area
    arc_min_width: float = 0.4              # m, lane widths driven as arcs: from this ...
    arc_max_width: float = 1.6              # m, ... to this (wider: stops and turns in place)
    arc_margin: float = 0.05                # m, the footprint along the arc, grown by this, stays in
    #   the area and its centre circumradius + this off the map's and costmap's obstacles
    arc_pull_back: float = 0.6              # m, at most this far the lane ends move back for an arc's
    #   room (the headland run covers the edge they leave)
    arc_entry: float = 0.15                 # m, the arc starts this near the lane's end (the robot
    #   still moving, at about the arc's speed)
    arc_rate: float = 1.0                   # rad/s, yaw rate on the arc (max_vel_theta)
    robot_half_length: float = 0.40         # m, footprint half size along x (config/robot.yaml)
    robot_half_width: float = 0.42          # m, ... along y
    robot_circumradius: float = 0.58        # m, ... circumscribed
    give_way: bool = False                  # GiveWay (coordinator.give_way) drives the robot off the path of
    #   tracked people and machines (without it a worker was touched 9 times in 55 min, issue 20); its
    #   parameters: the node's give_way. The tracker calls a track moving only on sustained motion; off until proven on missions
    planner_timeout: float = 120.0          # s (wall), a /plan_coverage call taking longer fails
    server_timeout: float = 10.0            # s (wall), wait for the navigation server

    @classmethod
    def from_dict(cls, doc: dict | None) -> "MissionConfig":
        """Unknown keys are refused by name (a typo must not fall back to a default)."""
        return dataclass_from_dict(cls, doc, "coordinator config")

    @classmethod
    def load(cls, path: str) -> "MissionConfig":
        with open(path, encoding="utf-8") as f:
            return cls.from_dict(yaml.safe_load(f))
