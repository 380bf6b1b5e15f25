"""The coordinator's parameters: config/coordinator.yaml's ``mission`` section, grouped by
the mission stage that reads them (docs/architecture.md §7), each declared once here.

The robot's own figures (coverage radius, footprint half sizes, circumradius) are not
parameters: they come from the robot description (config/robot.yaml, on /robot) and are
filled in by ``from_dict`` and ``give_way_config``.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import yaml

from coverage_nav.config_fields import dataclass_from_dict
from coverage_nav.robot_config import RobotConfig, load_robot_config

_ROBOT = RobotConfig()   # the code's defaults of the robot fields, for configs built in code

# Fields filled from the robot description; a config file that sets one is refused.
ROBOT_FIELDS = ("coverage_radius", "robot_half_length", "robot_half_width", "robot_circumradius")
GIVE_WAY_ROBOT_FIELDS = ("robot_circumradius", "robot_half_length", "robot_half_width",
                         "give_way_edge_clearance")
RENAMED = {"robot_radius": "lane_offset"}


@dataclass
class MissionConfig:
    """Coordinator parameters by mission stage (units: m, s of sim time unless "wall", rad)."""

    # --- goal defaults and servers
    algorithm: str = "boustrophedon"        # planner when a goal leaves it empty
    navigation: str = "move_base"           # MoveBase server kind when a goal leaves it empty
    navigation_servers: dict = field(default_factory=lambda: {"move_base": "/move_base",
                                                              "rl": "/rl_controller"})
    planner_timeout: float = 120.0          # s (wall), a /plan_coverage call taking longer fails
    server_timeout: float = 10.0            # s (wall), wait for the navigation server

    # --- sub-areas: the area cut into tiles planned and driven one by one
    subarea_size: float = 10.0              # about the tiles' side (a goal's 0: this); 0: one area
    sliver_fraction: float = 0.3            # tiles under this x subarea_size² join a neighbour

    # --- headland: each tile's piece of the area outline, driven before its lanes
    headland: bool = True                   # drive the headland first; the planner gets the rest
    headland_offset: float = 0.53           # headland this far inside the edge (as lane_offset)
    headland_step: float = 1.0              # pose spacing along the headland
    headland_map_obstacles: bool = True     # also ring the map's obstacles inside the area
    headland_obstacle_min_area: float = 0.25  # m², smaller map obstacles (speckles) get no ring

    # --- planning the lanes and the re-plans
    lane_offset: float = 0.53               # lanes this far off the area edge (planner's robot_radius)
    early_plan: bool = True                 # ask for a tile's plan while its headland is driven
    early_plan_tolerance_cells: int = 50    # new unmapped obstacle cells an early plan tolerates
    max_replans: int = 3                    # re-plans of a tile after its first plan
    min_gap_cells: int = 12                 # smaller uncovered crumbs are not re-planned
    exclude_after_failures: int = 2         # failed poses over a cell before it leaves the targets
    solid_extent: float = 3.0               # unmapped obstacles up to this wide: filled to their hull
    edge_obstacle_band: float = 0.2         # unmapped cells this near the edge are virtual-wall hits
    static_obstacle_dwell: float = 10.0     # s, an unmapped cell seen this long in a row is static
    static_obstacle_memory: float = 600.0   # s, a static cell is kept this long after last seen; 0: off

    # --- preparing each pose before it is sent
    jog_tolerance: float = 0.08             # poses off their neighbours' line by less are dropped
    skip_new_fraction: float = 0.03         # a pose adding less than this of its disc is skipped
    transit_distance: float = 2.5           # a pose farther from the robot than this ...
    transit_new_fraction: float = 0.0       # ... is skipped when it adds less than this; 0: off
    obstacle_clearance: float = 0.46        # a pose driven on is moved this far from obstacles; 0: off
    clear_shift: float = 0.5                # at most this far; a pose needing more is blocked
    turn_clearance: float = 0.66            # a turn-in-place pose is moved this far off the edge; 0: off
    corner_turn_clearance: float = 0.74     # the same in an area corner; 0: turn_clearance
    approach_distance: float = 1.5          # a far pose in the edge band is reached via a stop off it
    approach_angle: float = 0.4             # rad, ... also a near one whose way heads into the edge
    rejoin_distance: float = 0.8            # a lane whose end turn moved rejoins its line this far off
    rejoin_angle: float = 0.15              # rad, ... or farther, so that the way off it is this flat

    # --- driving the poses
    drive_runs: bool = True                 # a pass pose's goal is the end of its straight run
    pass_distance: float = 0.5              # a pose on a run counts as reached this near
    line_tolerance: float = 0.08            # farther off a run's line: steered onto it first ...
    join_distance: float = 0.15             # ... its start counting as reached this near
    corner_angle: float = 0.5               # rad, poses where the path turns more are driven exactly
    u_turn_arcs: bool = True                # drive a lane change as a half circle where it fits
    arc_min_width: float = 0.4              # lane widths driven as arcs: from this ...
    arc_max_width: float = 1.6              # ... to this (wider: stop and turn in place)
    arc_margin: float = 0.05                # the arc's footprint grown by this stays clear
    arc_pull_back: float = 0.6              # lane ends move back at most this for an arc's room
    arc_entry: float = 0.15                 # the arc starts this near the lane's end, still moving
    arc_rate: float = 1.0                   # rad/s, yaw rate on the arc (at most max_vel_theta)

    # --- failures and recovery
    pose_timeout: float = 60.0              # s, a pose not reached by then fails
    blocked_wait: float = 5.0               # s, wait before retrying a pose the navigation refused
    stall_time: float = 8.0                 # s, no motion this long fails the pose; 0: off
    stall_distance: float = 0.05            # motion: at least this far ...
    stall_angle: float = 0.15               # rad, ... or this much turned
    retry_room: float = 0.10                # a retried turn pose moves this much farther off the edge
    unstick_distance: float = 0.65          # after a failure nearer the edge: drive off it; 0: off
    unstick_speed: float = 0.2              # m/s, that drive
    unstick_half: float = 0.44              # half side of the square checked ahead of it; 0: unchecked
    unstick_look: float = 0.15              # how far ahead (or behind) that square lies
    unstick_time: float = 4.0               # s, at most this long

    # --- moving people and machines
    give_way: bool = False                  # drive off tracked movers' paths (the node's give_way)

    # --- the robot (filled from the robot description, not set in config files)
    coverage_radius: float = _ROBOT.coverage_radius        # r_c of the coverage disc
    robot_half_length: float = _ROBOT.half_length          # footprint's reach along x
    robot_half_width: float = _ROBOT.half_width            # footprint's reach along y
    robot_circumradius: float = _ROBOT.circumradius        # footprint's farthest vertex

    @property
    def robot_radius(self) -> float:
        """lane_offset under the name PlanCoverage requests give it."""
        return self.lane_offset

    @classmethod
    def from_dict(cls, doc: dict | None, robot: RobotConfig | None = None) -> "MissionConfig":
        """The ``mission`` section plus the robot's fields (``robot``: config/robot.yaml when
        None). Unknown and robot keys are refused by name (a typo must not fall back to a default)."""
        doc = _refuse_robot_keys(doc, ROBOT_FIELDS, "coordinator config")
        return dataclass_from_dict(cls, {**doc, **robot_fields(robot)}, "coordinator config")

    @classmethod
    def load(cls, path: str, robot: RobotConfig | None = None) -> "MissionConfig":
        with open(path, encoding="utf-8") as f:
            return cls.from_dict(yaml.safe_load(f), robot)


def robot_fields(robot: RobotConfig | None = None) -> dict:
    """MissionConfig's robot fields from the robot description (config/robot.yaml when None)."""
    r = robot or load_robot_config()
    return {"coverage_radius": r.coverage_radius, "robot_half_length": r.half_length,
            "robot_half_width": r.half_width, "robot_circumradius": r.circumradius}


def give_way_config(doc: dict | None, robot: RobotConfig | None = None):
    """GiveWayConfig from the node's ``give_way`` section plus the robot's fields: the centre
    keeps the footprint's half width inside the area (its side stays in, driving along the edge)."""
    from coverage_nav.coordinator.bt.give_way import GiveWayConfig
    doc = _refuse_robot_keys(doc, GIVE_WAY_ROBOT_FIELDS, "give_way")
    r = robot_fields(robot)
    derived = {k: r[k] for k in GIVE_WAY_ROBOT_FIELDS if k in r}
    derived["give_way_edge_clearance"] = r["robot_half_width"]
    return GiveWayConfig.from_dict({**doc, **derived})


def _refuse_robot_keys(doc: dict | None, names, section: str) -> dict:
    doc = dict(doc or {})
    robot = sorted(set(doc) & set(names))
    if robot:
        raise ValueError(f"{section}: {robot} come from the robot description (config/robot.yaml)")
    renamed = sorted(set(doc) & set(RENAMED))
    if renamed:
        raise ValueError(f"{section}: {renamed} renamed to {[RENAMED[k] for k in renamed]}")
    return doc
