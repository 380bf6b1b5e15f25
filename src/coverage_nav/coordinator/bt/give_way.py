"""GiveWay: the robot gets out of a moving person's (or machine's) way.

move_base sees a person as a static obstacle: it plans around where the person is, and
the person (who avoids nothing) walks into the robot. Each tick GiveWay predicts every
moving track (``world.moving_obstacles()``: objects with ``id``, ``position``,
``velocity``, ``radius``, see ``perception.tracks``) over ``give_way_horizon`` s at
constant velocity (``perception.prediction``), against the robot standing still and the
robot going on along its heading at its current speed. When some track comes within the
robot's circumradius + its radius + ``give_way_margin`` it RUNS:

  * cancels the navigation goal;
  * when the track would hit the robot even standing still, or the robot stands on the
    path line of a track that, turned round, would reach it within ``give_way_turn_time``,
    drives (``nav.nudge``,
    straight to /cmd_vel) across the track's path line to its own side (the side with
    room when it is on the line), ``give_way_clearance`` past the contact distance, never
    with the footprint more than ``give_way_edge_limit`` outside the area, its centre nearer
    the area's edge than ``give_way_edge_clearance`` or nearer a map or costmap obstacle
    than ``give_way_obstacle_clearance`` (``motion.escape.Room``); else it stops (stopping is
    out of the way: the threat was the robot going on);
  * waits until the track has passed (moving away from the robot) and nothing threatens.

FAILURE when there is no threat, so the tree goes on (it is the first child of DrivePlan:
the pose driven before is driven again afterwards). A pose pre-empted
``give_way_max_preempts`` times is skipped once the track has passed (a static thing
taken for a walker must not hold the mission at one pose; the re-plans get its cells).

On when the mission config's ``give_way`` is (the default: the tracker reports only
sustained motion, so a static box is no walker); the parameters are the mission's
``give_way_config`` (the node's ``give_way`` section, config/coordinator.yaml), else the
defaults of ``GiveWayConfig``.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from py_trees.common import Status

from coverage_nav.config_fields import dataclass_from_dict
from coverage_nav.coordinator.bt.leaf import MissionBehaviour
from coverage_nav.coordinator.motion.escape import (ESCAPE_ANGLES, Limits, ObstacleField, Room, best_heading,
                                                     command, stopping_speed)
from coverage_nav.perception.prediction import first_contact, going_contact, lateral_offset, walk_direction


MAX_ENCOUNTER_S = 12.0   # s, the longest escape rollout (a slow track takes long to pass)


@dataclass
class GiveWayConfig:
    """GiveWay's parameters (units in the comments); config/coordinator.yaml's give_way."""

    give_way_horizon: float = 4.0        # s, tracks and robot predicted this far ahead
    give_way_margin: float = 0.25        # m, added to circumradius + track radius for a threat
    give_way_clearance: float = 0.25     # m, the robot drives this far past the threat distance off the path line
    give_way_turn_time: float = 3.0      # s, with the robot on a track's path line, the track is a threat
    #   whichever way it walks while, turned round, it would reach the robot within this long
    #   (a person at the end of a walk turns, faster than its velocity estimate follows)
    give_way_speed: float = 0.9          # m/s, largest speed of that drive (running ahead of a 1 m/s person)
    give_way_turn_speed: float = 1.0     # rad/s, largest turn rate of that drive
    give_way_brake: float = 0.8          # m/s², the drive is never faster than stops it in its room at this
    #   deceleration (acc_lim_x 1.0; at 0.9 m/s towards the edge it stopped 0.65 m outside)
    give_way_latency: float = 0.3        # s, the pose a tick acts on is this old (TF, the tick's own work), on top
    #   of the tick interval: at rtf 4 the robot was ~0.2 m past the pose its last command was for
    give_way_edge_limit: float = 0.0     # m, the footprint never leaves the area by more (the mission's bound: 0.1;
    #   with 0.05 a reverse at 0.9 m/s ended 0.09 m outside)
    give_way_edge_clearance: float = 0.42  # m, the robot's centre stays this far inside the area (inscribed radius)
    give_way_obstacle_clearance: float = 0.45  # m, ... and this far from map and costmap obstacles
    give_way_field_period: float = 1.0   # s (sim), the costmap's obstacles are re-read this often while giving way
    give_way_max_preempts: int = 3       # times one pose may be pre-empted; then it is skipped
    give_way_timeout: float = 30.0       # s (sim), a track waited for longer is ignored as long again
    #   (one that never passes, e.g. walking round the robot, must not stop the mission), except
    #   while it would walk into the robot standing still
    robot_circumradius: float = 0.58     # m, config/robot.yaml's footprint, circumscribed
    robot_half_length: float = 0.40      # m, footprint half size along x (config/robot.yaml)
    robot_half_width: float = 0.42       # m, ... along y

    @classmethod
    def from_dict(cls, doc: dict | None) -> "GiveWayConfig":
        """Unknown keys are refused by name (a typo must not fall back to a default)."""
        return dataclass_from_dict(cls, doc, "give_way")


# --- the behaviour ---------------------------------------------------------------------
@dataclass
class Threat:
    track: object
    t_still: float | None                # contact time with the robot standing still
    t_going: float | None                # ... going on along its heading
    near: bool = False                   # near, with the robot on its path line
    horizon: float = math.inf

    @property
    def t(self) -> float:
        ts = [t for t in (self.t_still, self.t_going) if t is not None]
        return min(ts) if ts else self.horizon

    @property
    def off_the_line(self) -> bool:
        """The robot must get off the track's path line (stopping is not enough)."""
        return self.t_still is not None or self.near


class GiveWay(MissionBehaviour):
    """See the module's docstring."""

    def __init__(self, name, mission, planner=None, nav=None, world=None):
        super().__init__(name, mission, planner=planner, nav=nav, world=world)
        self.p = mission.give_way_config or GiveWayConfig()
        self.events = 0                  # give-way manoeuvres started (for tests and logs)
        self.ignored = {}                # track id -> until when it is ignored (waited for too long)
        self._space, self._space_t = None, -math.inf   # escape.Room and when it was built
        self._last = None                # (t, x, y) of the last tick: the robot's speed
        self._gaps = []                  # s (sim) between the last ticks: how late a brake may take
        self.track_id = self.side = None
        self._line_normal = None         # the track line's normal (map frame) at the last tick
        self.pose_key = None             # (x, y) of the pose this manoeuvre pre-empted
        self.speed = 0.0                 # m/s along the heading, from the last two ticks
        self.driving = False

    # threats -------------------------------------------------------------------------
    def _robot_speed(self, pose) -> float:
        now = self.mission.now()
        last, self._last = self._last, (now, pose[0], pose[1])
        if last is not None and now > last[0]:
            self._gaps = (self._gaps + [now - last[0]])[-30:]
        if last is None or now - last[0] <= 1e-6 or now - last[0] > 1.0:
            return 0.0
        d = np.array([pose[0] - last[1], pose[1] - last[2]])
        return float(d @ (math.cos(pose[2]), math.sin(pose[2]))) / (now - last[0])

    def _distance(self, track) -> float:
        return self.p.robot_circumradius + float(track.radius) + self.p.give_way_margin

    def _turn_distance(self, track) -> float:
        """Nearer than this, the track turned round reaches the robot within turn_time
        (at its walking speed: one turning round right now slows through zero)."""
        speed = max(float(np.hypot(*track.velocity)), float(getattr(track, "peak_speed", 0.0)))
        return self._distance(track) + speed * self.p.give_way_turn_time

    def _going_for(self, pose, speed: float) -> float:
        """How long the robot goes on at ``speed``: until its navigation goal (it stops
        there), at most the horizon."""
        h, goal = self.p.give_way_horizon, self.mission.nav_goal
        if goal is None or abs(speed) < 0.05:
            return h
        return min(h, float(np.hypot(goal[0] - pose[0], goal[1] - pose[1])) / abs(speed))

    def _threats(self, pose, speed) -> list:
        xy = np.asarray(pose[:2], float)
        going = speed * np.array([math.cos(pose[2]), math.sin(pose[2])])
        t_go = self._going_for(pose, speed)
        out = []
        now = self.mission.now()
        for tr in self._tracks(with_ignored=True):
            rel = np.asarray(tr.position, float) - xy
            v = np.asarray(tr.velocity, float)
            d, h = self._distance(tr), self.p.give_way_horizon
            t_still = first_contact(rel, v, d, h)
            if self.ignored.get(tr.id, -math.inf) >= now:
                # Ignoring is for the mission's progress (near, going on), never for a track
                # that walks into the robot standing still: ignored after a 30 s wait, the
                # person of dynamic_part walked into a robot 0.44 m off its line.
                if t_still is not None:
                    out.append(Threat(tr, t_still, None, False, h))
                continue
            # Going on matters only towards a track that comes nearer: one walking away
            # is, to the robot behind it, an obstacle ahead, which move_base keeps off.
            t_going = going_contact(rel, v, going, t_go, d, h) if float(rel @ v) < 0.0 else None
            near = (float(np.hypot(*rel)) < self._turn_distance(tr)
                    and abs(lateral_offset(xy, tr.position, walk_direction(tr))[0]) < d)
            if t_still is not None or t_going is not None or near:
                out.append(Threat(tr, t_still, t_going, near, h))
        return sorted(out, key=lambda th: th.t)

    def _tracks(self, with_ignored: bool = False) -> list:
        get = getattr(self.world, "moving_obstacles", None)
        tracks = (get() or []) if get is not None else []
        now = self.mission.now()
        return [t for t in tracks if with_ignored or self.ignored.get(t.id, -math.inf) < now]

    # the tick ------------------------------------------------------------------------
    def update(self) -> Status:
        m = self.mission
        pose = self.world.robot_pose()
        if not m.config.give_way or pose is None or getattr(self.nav, "nudge", None) is None:
            return Status.FAILURE
        self.speed = self._robot_speed(pose)
        threats = self._threats(pose, self.speed)
        if self.status != Status.RUNNING:
            if not threats:
                return Status.FAILURE
            self._start(threats[0], pose)
        elif self._done(threats, pose):
            self._skip_if_worn()
            return Status.FAILURE
        # The most urgent threat that wants the robot off its line decides where to go.
        still = [th for th in threats if th.off_the_line]
        if still and still[0].track.id != self.track_id:
            self._follow(still[0].track, pose)
        if still:
            self._escape(still[0].track, pose)
        else:
            self._stop()
        return Status.RUNNING

    def _start(self, threat: Threat, pose) -> None:
        m = self.mission
        self.events += 1
        self.since = m.now()
        self._note_preempt()
        self._space = None                # the costmap as it is now
        self.nav.cancel()
        m.nav_goal = None
        m.state = "giving way"
        tr = threat.track
        why = "standing" if threat.t_still is not None else "going on" if threat.t_going is not None else "near"
        m.log(f"give way: track {tr.id} at ({tr.position[0]:.2f}, {tr.position[1]:.2f}) "
              f"{np.hypot(*tr.velocity):.2f} m/s, contact in {threat.t:.1f} s ({why})")
        self._follow(tr, pose)

    def _follow(self, track, pose) -> None:
        self.track_id, self.side, self._line_normal = track.id, None, None

    def _done(self, threats, pose) -> bool:
        """No threat left and the track waited for has passed (or is gone); or timed out."""
        m = self.mission
        if m.now() - self.since > self.p.give_way_timeout:
            m.log(f"give way: track {self.track_id} still near after {self.p.give_way_timeout:.0f} s, ignored")
            self.ignored[self.track_id] = m.now() + self.p.give_way_timeout
            self._stop()
            return True
        if threats:
            return False
        mine = [t for t in self._tracks() if t.id == self.track_id]
        if mine:
            rel = np.asarray(pose[:2], float) - np.asarray(mine[0].position, float)
            if float(rel @ np.asarray(mine[0].velocity, float)) > 0.0:
                return False                             # still coming towards the robot
            # Back on its line the robot would be near it again (a threat: it may turn).
            if float(np.hypot(*rel)) < self._turn_distance(mine[0]) + 0.3:
                return False
        m.log(f"give way: track {self.track_id} passed after {m.now() - self.since:.1f} s")
        self._stop()
        return True

    def _note_preempt(self) -> None:
        """Counts the pose being driven (a navigation goal is out) as pre-empted once more."""
        m = self.mission
        self.pose_key = None
        if m.nav_goal is None or m.pose_index >= len(m.poses):
            return                           # standing, e.g. while the planner works
        self.pose_key = _pose_key(m.poses[m.pose_index])
        m.give_way_preempts[self.pose_key] = m.give_way_preempts.get(self.pose_key, 0) + 1

    def _skip_if_worn(self) -> None:
        m, key = self.mission, self.pose_key
        if key is None or m.give_way_preempts.get(key, 0) < self.p.give_way_max_preempts:
            return
        if m.pose_index < len(m.poses) and _pose_key(m.poses[m.pose_index]) == key:
            m.log(f"give way: pose {m.pose_index} pre-empted {m.give_way_preempts[key]} times, skipped")
            m.pose_index += 1
            m.poses_skipped_give_way += 1
        self.pose_key = None

    # driving -------------------------------------------------------------------------
    def _escape(self, track, pose) -> None:
        """One command towards the robot's side of the track's path line."""
        p = self.p
        s, n = lateral_offset(pose[:2], track.position, walk_direction(track))
        want = self._distance(track) + p.give_way_clearance
        # The side sticks (no dithering on the line), but never across the line: a robot
        # already clear on the other side (the line's estimate moved) stays there. (Not
        # merely over it: one crossing to the side with room starts on the other side.)
        if self.side is not None and self._line_normal is not None and float(n @ self._line_normal) < 0.0:
            # The track turned round: its line's normal flipped, the robot's side did not
            # (kept as a sign, it sent the robot across the line into the person: dynamic_part).
            self.side = -self.side
        if self.side is None or (self.side * s < 0 and abs(s) > self._distance(track)):
            self.side = self._pick_side(pose, s, n, want, track)
        self._line_normal = n
        if (self.side * s >= want - 0.5 * p.give_way_clearance
                or self._reach(pose, self.side * n, _unit(walk_direction(track)), 0.1) < 0.05):
            self._stop()                     # far enough off the line, or no room: wait there
            return
        # Straight across, or running ahead of the track while veering off: whichever
        # keeps the robot farthest from it (motion.escape).
        allowed = self._bounds(pose[:2], pose[2])
        lim = Limits(v=p.give_way_speed, w=p.give_way_turn_speed, duration=self._encounter_time(track, pose))
        line_p, side, goal = np.asarray(track.position, float), self.side, want - 0.5 * p.give_way_clearance
        heading, reverse = best_heading(pose, self.speed, self.side * n, track.position, track.velocity, lim,
                                        lambda xy, yaw: self._fits(xy, yaw, allowed),
                                        arrived=lambda xy: side * float((np.asarray(xy) - line_p) @ n) >= goal)
        v, w = command(pose[2], heading, reverse, lim)
        gap = want - self.side * s
        v = self._braked(pose, v * min(1.0, gap / 0.3), w)
        if not self._room(pose, v, w):
            v, w = (0.0, w) if self._room(pose, 0.0, w) else (0.0, 0.0)
        self._cmd(v, w)

    def _encounter_time(self, track, pose) -> float:
        """s the escape's rollouts run: until the track has walked past the robot by its
        contact distance, plus a second; at least the horizon + 1 s, at most
        ``MAX_ENCOUNTER_S``. (Cut at horizon + 1 s, a person 5 m off never came near in
        the rollout: running ahead of it, which needs a half turn first, scored best, the
        choice flipped as the robot turned, and it turned in place on the line for 2.5 s
        with the person walking at it: 0.28 m of body clearance left, dynamic_part.)"""
        least = self.p.give_way_horizon + 1.0
        v = np.asarray(track.velocity, float)
        speed = float(np.hypot(*v))
        if speed < 0.1:
            return least
        along = float((np.asarray(pose[:2], float) - np.asarray(track.position, float)) @ (v / speed))
        passed = (max(along, 0.0) + self._distance(track)) / speed + 1.0
        return float(np.clip(passed, least, MAX_ENCOUNTER_S))

    def _pick_side(self, pose, s: float, n, want: float, track) -> float:
        """The robot's side of the line, where it gets at least clear of the track's
        body (circumradius + radius + 5 cm + the near-half bias: no contact whatever its
        heading); crossing
        the line in front of the track is the last resort. On the line (the line's
        estimate is good to a few tenths at 5 m), the side the robot faces and has room
        on: turning round to the other side, a robot on the line is hit (dynamic_part,
        twice); else the side where it gets farther off."""
        u = _unit(walk_direction(track))
        reach = {side: self._reach(pose, side * n, u, max(0.0, want - side * s)) for side in (1.0, -1.0)}
        # The lidar sees a person's near half: the track's line lies ~2r/pi towards the
        # robot (dynamic_part: 0.96 m off the estimate was 0.72 m off the walk, a hit).
        r = float(track.radius)
        clear = min(want, self.p.robot_circumradius + r + 0.05 + 2.0 * r / math.pi)
        enough = {side: side * s + reach[side] >= clear - 1e-6 for side in (1.0, -1.0)}
        own = 1.0 if s >= 0 else -1.0
        if abs(s) > 0.15 and enough[own]:
            side = own
        else:
            facing = float(np.array([math.cos(pose[2]), math.sin(pose[2])]) @ n) * (-1.0 if self.speed < -0.1 else 1.0)
            ahead = 1.0 if facing >= 0 else -1.0
            if abs(s) <= 0.15 and abs(facing) > 0.3 and enough[ahead]:
                side = ahead
            else:
                side = max(reach, key=lambda k: k * s + reach[k])
        self.mission.log(f"give way: side {side:+.0f} of track {track.id}'s line, {s:+.2f} m off it, "
                         f"room {reach[1.0]:.2f} / {reach[-1.0]:.2f} m")
        return side

    def _reach(self, pose, normal, along, need: float) -> float:
        """How far (<= need) the robot can get along ``normal`` keeping in its room, straight
        across or veering towards ``along`` (the track's way) by the escape's angles: a
        box straight across still leaves the way off the line past it."""
        best = 0.0
        for a in ESCAPE_ANGLES:
            d = math.cos(a) * np.asarray(normal) + math.sin(a) * np.asarray(along)
            best = max(best, math.cos(a) * self._straight_reach(pose, d, need / math.cos(a)))
            if best >= need - 1e-6:
                break
        return min(best, need)

    def _braked(self, pose, v: float, w: float = 0.0) -> float:
        """``v`` capped to what stops the robot in its room along the way it drives: it goes
        on at the commanded speed for ``latency()`` s (the next tick may be that late), then
        brakes at give_way_brake, v L + v^2 / 2a <= free. (Capped on the current speed
        instead, a drive starting from rest got its full speed 0.7 m from the edge and
        ended 0.12 m outside.) ``free`` is the nearer of the room straight ahead and along
        the heading the turn at ``w`` reaches after the latency (reversing while turning,
        the way ahead swung to a corner 0.4 m off)."""
        if abs(v) < 1e-3:
            return v
        a, lat = self.p.give_way_brake, self.latency()
        free = math.inf
        for turn in {0.0, w * lat}:                  # one look when it does not turn
            yaw = pose[2] + turn + (0.0 if v > 0 else math.pi)
            free = min(free, self._straight_reach(pose, (math.cos(yaw), math.sin(yaw)), 1.5))
        cap = stopping_speed(free, a, lat)
        return math.copysign(min(abs(v), cap), v)

    def latency(self) -> float:
        """s (sim) from the pose a command is computed for until the next one may take: the
        pose's age (give_way_latency) plus the longest of the last tick intervals (at rtf 4
        a costmap re-read held the tree 0.7 s while the robot reversed at 0.8 m/s: it
        stopped 0.13 m outside; 0.3 s of either alone still let it end 0.12 m out)."""
        return self.p.give_way_latency + max(self._gaps, default=0.1)

    def _straight_reach(self, pose, direction, need: float) -> float:
        """How far (<= need) the robot can go along ``direction`` keeping in its room."""
        yaw = math.atan2(direction[1], direction[0])
        xy0 = np.asarray(pose[:2], float)
        allowed = self._bounds(xy0, yaw)
        ok = 0.0
        for d in np.arange(0.05, need + 0.05, 0.05):
            if not self._fits(xy0 + d * np.asarray(direction), yaw, allowed):
                break
            ok = float(d)
        return ok

    def _room(self, pose, v: float, w: float) -> bool:
        """Whether the pose 0.3 s ahead at (v, w) keeps in the room (a turn in place near
        the edge sweeps the corners out)."""
        yaw = pose[2] + 0.3 * w
        xy = np.asarray(pose[:2], float) + 0.3 * v * np.array([math.cos(yaw), math.sin(yaw)])
        return self._fits(xy, yaw, self._bounds(pose[:2], pose[2]))

    def _room_now(self) -> Room:
        """The escape's room; the costmap's obstacles re-read every field_period s, less
        the cells of the tracks themselves (a person is a track, predicted, not a wall)."""
        p, now = self.p, self.mission.now()
        if self._space is None or now - self._space_t >= p.give_way_field_period:
            grid = self.mission.grid
            field = None if grid is None else ObstacleField(grid, self._costmap_obstacles(grid))
            self._space = Room(self.mission.goal.area, p.robot_half_length, p.robot_half_width,
                              p.give_way_edge_limit, p.give_way_edge_clearance, p.give_way_obstacle_clearance,
                              field)
            self._space_t = now
        return self._space

    def _costmap_obstacles(self, grid):
        get = getattr(self.world, "obstacles", None)
        mask = get() if get is not None else None
        if mask is None or not mask.any():
            return mask
        iy, ix = np.nonzero(mask)
        x, y = grid.cell_to_world(ix, iy)
        keep = np.ones(len(ix), bool)
        for tr in self._tracks():
            keep &= np.hypot(x - tr.position[0], y - tr.position[1]) > float(tr.radius) + 0.3
        out = np.zeros_like(mask)
        out[iy[keep], ix[keep]] = True
        return out

    def _bounds(self, xy, yaw: float):
        return self._room_now().bounds(xy, yaw)

    def _fits(self, xy, yaw: float, bounds) -> bool:
        return self._room_now().fits(xy, yaw, bounds)

    def _cmd(self, v: float, w: float) -> None:
        self.nav.nudge(v, w)
        self.driving = True

    def _stop(self) -> None:
        # Zero while waiting too: the base must hold still, and /cmd_vel keeps its watchdog fed.
        self.nav.nudge(0.0, 0.0)
        self.driving = False

    def terminate(self, new_status: Status) -> None:
        if self.driving and getattr(self.nav, "nudge", None) is not None:
            self.nav.nudge(0.0, 0.0)
        self.driving = False


def _pose_key(pose) -> tuple:
    return round(float(pose[0]), 2), round(float(pose[1]), 2)


def _unit(v) -> np.ndarray:
    v = np.asarray(v, float)
    return v / max(float(np.hypot(*v)), 1e-9)
