"""The headless simulator core: steps sim time, moves the robot and the actors, checks
collisions, integrates odometry, records ground-truth coverage and makes lidar scans.

Typical use (no ROS)::

    sim = Simulator(load_world("maps/simple.world.yaml"))
    sim.set_cmd(0.5, 0.0)
    for _ in range(500):
        out = sim.step()          # StepResult: time, collision, cloud (every 0.1 s)
    print(sim.coverage_percent(), sim.collisions)

Everything random comes from ``seed`` through independent streams (odometry, lidar),
so a run is replayed exactly and turning the lidar off leaves the odometry unchanged.

On a world with terrain the robot rides its raster (sim.terrain_ride): the base moves
v cos(pitch) over the map, grades limit its speed, and once it tips over it stays down
(commands are refused) and the report says so. A world without terrain runs exactly as
before: none of this is computed.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from coverage_nav.coverage import CoverageFootprint, CoverageGrid
from coverage_nav.geometry import rasterize_polygon, se2_compose, se2_inverse
from coverage_nav.robot_config import RobotConfig, load_robot_config
from coverage_nav.sim.collision import CollisionChecker
from coverage_nav.sim.kinematics import CommandReport, Limits, SkidSteer, integrate_pose, sanitize_command
from coverage_nav.sim.lidar import Lidar
from coverage_nav.sim.odometry import Odometry
from coverage_nav.sim.people import PeopleWatch
from coverage_nav.sim.settings import SimConfig, load_sim_config
from coverage_nav.sim.terrain_ride import TerrainRide

_BISECTIONS = 5          # a blocked step is shortened to the last free 1/32 of it
_CONTACT_CLEARANCE = 0.05   # m or rad the robot must move from a contact before the next counts


def _moved_away(contact_pose, pose) -> bool:
    """True once the robot left a contact pose, so that creeping along (or pushing on)
    the same wall is one collision, not one per step."""
    return (math.hypot(pose[0] - contact_pose[0], pose[1] - contact_pose[1]) >= _CONTACT_CLEARANCE
            or abs(math.remainder(pose[2] - contact_pose[2], 2 * math.pi)) >= _CONTACT_CLEARANCE)


@dataclass
class StepResult:
    time: float                  # sim time (s) after the step
    collision: str | None = None  # what a NEW contact touched ('wall', 'obstacles[0]', ...)
    cloud: object = None         # sim.cloud.Cloud when a scan completed in this step
    watchdog: bool = False       # True on the step the watchdog stopped the base
    tipped_over: bool = False    # True on the step the robot tipped over (the run failed)


class Simulator:
    """One robot in one world.

    Args:
        world: coverage_nav.world.World.
        robot: RobotConfig (default: config/robot.yaml).
        config: SimConfig (default: config/sim.yaml).
        lidar_profile: e.g. "64x1024" (default: the robot config's profile).
        seed: overrides ``config.seed``.
        lidar: False to make no scans (faster, for kinematic tests).
    """

    def __init__(self, world, robot: RobotConfig | None = None, config: SimConfig | None = None,
                 lidar_profile: str | None = None, seed: int | None = None, lidar: bool = True):
        self.world = world
        self.robot = robot or load_robot_config()
        if lidar_profile:
            self.robot = RobotConfig(**{**self.robot.__dict__,
                                        "lidar": self.robot.lidar.with_profile(lidar_profile)})
        self.config = config or load_sim_config()
        self.seed = self.config.seed if seed is None else int(seed)
        odo_rng, lidar_rng = (np.random.default_rng(s) for s in np.random.SeedSequence(self.seed).spawn(2))
        self.limits = Limits.from_robot(self.robot)
        self.base = SkidSteer(self.limits)
        self.odometry = Odometry(self.config.odometry, odo_rng)
        self.checker = CollisionChecker(world.truth_map, self.robot.footprint, world.obstacles)
        terrain = world.terrain
        self.ground = terrain.raster(world.truth_map.extent) if terrain is not None else None
        self.ride = TerrainRide(self.ground, self.robot) if terrain is not None else None
        self.lidar = Lidar(world, self.robot, self.config.lidar, self.config.wall_height,
                           lidar_rng, self.ground) if lidar else None
        area = rasterize_polygon(world.map, world.area) & world.map.free_mask()
        self.coverage = CoverageGrid(world.map, area, CoverageFootprint(radius=self.robot.coverage_radius))
        self.time = 0.0
        self.pose = tuple(float(v) for v in world.start)
        self.collisions = 0
        self.collision_log = []          # (time, x, y, what)
        self.people = PeopleWatch(self.robot.footprint)   # contacts with actors, nearness (issue 20)
        self.trajectory = []             # (t, x, y, yaw, odom x, odom y, odom yaw)
        self._contact = None
        self._target = (0.0, 0.0)
        self._last_cmd = -math.inf
        self._stopped_by_watchdog = True
        self._next_scan = 1.0 / self.robot.lidar.rate   # the first sweep ends one period in
        self._last_cover = None
        self.attitude = None
        if self.ride is not None:
            self.attitude = self.ride.attitude(self.pose)
            self.ride.observe(0.0, self.pose, self.attitude)
        self._record_coverage()

    # --- commands -------------------------------------------------------------------
    def set_cmd(self, v, w) -> CommandReport:
        """Command body velocities (m/s, rad/s). Invalid commands are ignored (the report
        says why); out-of-limit ones are clamped. A valid command feeds the watchdog."""
        report = sanitize_command(v, w, self.limits)
        if self.ride is not None and self.ride.tipped_over is not None:
            return CommandReport(False, 0.0, 0.0, "cmd_vel ignored: the robot tipped over at "
                                 f"t={self.ride.tipped_over['time']:.2f} s")
        if report.accepted:
            self._target = (report.v, report.w)
            self._last_cmd = self.time
            self._stopped_by_watchdog = False
        return report

    # --- state ----------------------------------------------------------------------
    @property
    def velocity(self) -> tuple:
        """True body velocities (v, w)."""
        return self.base.v, self.base.w

    @property
    def odom_pose(self) -> tuple:
        return self.odometry.pose

    def map_to_odom(self) -> tuple:
        """The map->odom transform that makes odom agree with the ground truth
        (what fake_localization publishes)."""
        return se2_compose(self.pose, se2_inverse(self.odometry.pose))

    def actor_states(self, t: float | None = None) -> list:
        """(x, y, radius, height) of every actor at sim time t (default: now)."""
        t = self.time if t is None else t
        return [(*a.position(t), a.radius, a.height) for a in self.world.actors]

    def coverage_percent(self) -> float:
        return self.coverage.percent()

    def terrain_figures(self) -> dict:
        """max_tilt_deg, dropoff_crossings, tipped_over (None, or where and when)."""
        if self.ride is None:
            return {"max_tilt_deg": 0.0, "dropoff_crossings": 0, "tipped_over": None}
        return self.ride.figures()

    # --- stepping -------------------------------------------------------------------
    def step(self, dt: float | None = None) -> StepResult:
        """Advance sim time by dt (default config.dt)."""
        dt = self.config.dt if dt is None else float(dt)
        out = StepResult(time=self.time + dt)
        target = self._target
        if self.time - self._last_cmd > self.config.watchdog_timeout:
            target = (0.0, 0.0)
            if not self._stopped_by_watchdog:
                self._stopped_by_watchdog = out.watchdog = True
                self._target = target
        self.time += dt
        actors = [(x, y, r) for x, y, r, _ in self.actor_states()]
        v, w = self.base.step(target[0], target[1], dt)
        if self.ride is not None:
            v = self._grade_limited(v)
        out.collision = self._move(v, w, dt, actors)
        if self.ride is not None:
            out.tipped_over = self._settle()
        if actors:
            self._watch_people(out.collision, v, actors)
        self._record_coverage()
        if self.lidar is not None and self.time + 1e-9 >= self._next_scan:
            out.cloud = self.lidar.scan(self.pose, self.time, self.actor_states(), self.attitude)
            self._next_scan += 1.0 / self.robot.lidar.rate
            if self._next_scan <= self.time:      # after a long dt: do not queue a burst
                self._next_scan = self.time + 1.0 / self.robot.lidar.rate
        return out

    def run(self, duration: float, v=None, w=None) -> list:
        """Step for ``duration`` s (re-sending (v, w) each step when given); returns the
        StepResults that carried a collision or a cloud."""
        events = []
        for _ in range(int(round(duration / self.config.dt))):
            if v is not None:
                self.set_cmd(v, w)
            res = self.step()
            if res.collision or res.cloud is not None:
                events.append(res)
        return events

    def _move(self, v: float, w: float, dt: float, actors) -> str | None:
        """Move by (v, w) over dt unless that touches something; then move the largest
        free fraction, stop the base and count a collision when the contact is new."""
        what = self.checker.check(self.pose, actors) if actors else None
        # On terrain v runs along the surface: over the map the base moves v cos(pitch).
        vh = v if self.attitude is None else v * math.cos(self.attitude.pitch)
        if what is None and (v or w):
            new = integrate_pose(self.pose, vh, w, dt)
            what = self.checker.check(new, actors)
            frac = 1.0
            if what is not None:
                frac = self._free_fraction(vh, w, dt, actors)
                new = integrate_pose(self.pose, vh, w, dt * frac)
            self.pose = new
            if self.attitude is None:
                self.odometry.update(v * frac, w * frac, dt)
            else:
                self.odometry.update(v * frac, w * frac, dt, self.attitude.pitch, self.attitude.roll)
        else:
            self.odometry.update(0.0, 0.0, dt)
        if what is None:
            if self._contact is not None and _moved_away(self._contact[1], self.pose):
                self._contact = None
            return None
        self.base.stop()
        new_contact = self._contact is None
        self._contact = (what, self.pose)
        if new_contact:
            self.collisions += 1
            self.collision_log.append((self.time, self.pose[0], self.pose[1], what))
            return what
        return None

    def _grade_limited(self, v: float) -> float:
        """The base's speed held within what the grade under it allows."""
        fwd, rev = self.ride.speed_limits(self.attitude)
        self.base.v = min(max(v, -rev), fwd)
        return self.base.v

    def _settle(self) -> bool:
        """The attitude at the new pose; True on the step the robot tips over."""
        self.attitude = self.ride.attitude(self.pose)
        if self.ride.observe(self.time, self.pose, self.attitude):
            self.base.stop()
            self._target = (0.0, 0.0)
            return True
        return False

    def _watch_people(self, collision: str | None, v: float, actors) -> None:
        """The step for the people figures: a new contact with an actor at the speed the
        robot had (the base stops at it), then the state after the step."""
        if collision is not None and collision.startswith("actors"):
            self.people.contact(self.time, collision, v)
        self.people.sample(self.time, self.pose, self.base.v, actors)

    def _free_fraction(self, v: float, w: float, dt: float, actors) -> float:
        lo, hi = 0.0, 1.0
        for _ in range(_BISECTIONS):
            mid = 0.5 * (lo + hi)
            if self.checker.check(integrate_pose(self.pose, v, w, dt * mid), actors) is None:
                lo = mid
            else:
                hi = mid
        return lo

    def _record_coverage(self) -> None:
        x, y, yaw = self.pose
        last = self._last_cover
        # A disc footprint does not care about yaw: extend the sweep every half cell.
        if last is None or math.hypot(x - last[0], y - last[1]) >= 0.5 * self.world.map.resolution:
            self.coverage.add_pose(x, y, yaw)
            self._last_cover = self.pose
            self.trajectory.append((self.time, x, y, yaw, *self.odometry.pose))

    # --- kidnapping -----------------------------------------------------------------
    def teleport(self, x: float, y: float, yaw: float) -> tuple:
        """Move the robot to (x, y, yaw) in the map, at rest; odometry does not notice
        (a kidnapped robot). Returns (ok, message); refused where the footprint would
        touch something or leave the map."""
        pose = (float(x), float(y), math.remainder(float(yaw), 2 * math.pi))
        if not all(math.isfinite(v) for v in pose):
            return False, f"teleport refused: non-finite pose {pose}"
        ix, iy = self.world.truth_map.world_to_cell(pose[0], pose[1])
        if not self.world.truth_map.in_bounds(ix, iy):
            return False, f"teleport refused: ({pose[0]:.2f}, {pose[1]:.2f}) is outside the map"
        what = self.checker.check(pose, [(ax, ay, r) for ax, ay, r, _ in self.actor_states()])
        if what is not None:
            return False, f"teleport refused: the footprint at {pose} would touch {what}"
        self.pose = pose
        self.base.stop()
        if self.ride is not None:
            self.attitude = self.ride.attitude(pose)
        self._contact = None
        self.coverage.break_trajectory()
        self._last_cover = None
        self.trajectory.append((self.time,) + (math.nan,) * 6)   # a break in the line
        self._record_coverage()
        return True, f"teleported to ({pose[0]:.2f}, {pose[1]:.2f}, {pose[2]:.2f})"
