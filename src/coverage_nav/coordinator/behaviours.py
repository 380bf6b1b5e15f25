"""Leaves of the coverage-mission tree that drive the plan, pose by pose (the planning
leaves: ``coordinator.planning``; the tree itself: ``coordinator.tree``).

Behaviours do no work themselves: they read and write the shared ``MissionState`` and hand
work to three collaborators, injected so that tests can script them:

``planner.request(target, start, obstacles) -> concurrent.futures.Future[PlanAnswer]``
    a /plan_coverage call running elsewhere;
``nav``: ``available() -> bool``, ``send(pose)``, ``status() -> NAV_*``, ``text() -> str``,
    ``cancel()``: a MoveBase action client;
``world``: ``robot_pose() -> (x, y, yaw) | None``, ``covered() -> bool grid | None``
    (what the coverage monitor believes), ``obstacles() -> bool grid | None`` (what the
    sensors saw that the map lacks).

Action-like leaves follow the py_trees pattern: ``initialise()`` sends, ``update()`` polls
and maps the answer to RUNNING/SUCCESS/FAILURE, ``terminate()`` cancels what still runs.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import cv2
import numpy as np
import py_trees
from py_trees.common import Status

from coverage_nav.coordinator import clearance, gaps
from coverage_nav.coordinator.mission import MissionError, MissionState, check_goal
from coverage_nav.coordinator.turn_room import keep_turn_room

NAV_ACTIVE, NAV_SUCCEEDED, NAV_FAILED, NAV_LOST = "active", "succeeded", "failed", "lost"


@dataclass
class PlanAnswer:
    success: bool
    poses: np.ndarray
    message: str = ""
    planning_time: float = 0.0
    expected_coverage: float = 0.0


class MissionBehaviour(py_trees.behaviour.Behaviour):
    """A leaf that sees the mission state and the collaborators."""

    def __init__(self, name: str, mission: MissionState, planner=None, nav=None, world=None):
        super().__init__(name)
        self.mission, self.planner, self.nav, self.world = mission, planner, nav, world


class CheckGoal(MissionBehaviour):
    """Refuses a goal that cannot run (bad area, unknown algorithm, no navigation server);
    SUCCESS: the area mask is set and the mission clock starts."""

    def update(self) -> Status:
        m = self.mission
        m.state = "checking"
        try:
            m.area_mask = check_goal(m.goal, m.grid, m.config)
        except MissionError as exc:
            m.abort(str(exc))
            return Status.FAILURE
        if not self.nav.available():
            m.abort(f"no navigation action server for '{m.goal.navigation}'")
            return Status.FAILURE
        m.started_at = m.now()
        return Status.SUCCESS


class SplitArea(MissionBehaviour):
    """Cuts the area into sub-areas, the snake starting near the robot."""

    def update(self) -> Status:
        pose = self.world.robot_pose()
        self.mission.split(start=None if pose is None else pose[:2])
        self.mission.log(f"{self.mission.subarea_count} sub-areas")
        return Status.SUCCESS


class AllSubAreasDone(MissionBehaviour):
    def update(self) -> Status:
        done = self.mission.subarea_index >= self.mission.subarea_count
        if done:
            self.mission.state = "done"
        return Status.SUCCESS if done else Status.FAILURE


class AllPosesDone(MissionBehaviour):
    def update(self) -> Status:
        m = self.mission
        return Status.SUCCESS if m.pose_index >= len(m.poses) else Status.FAILURE


class PoseCovered(MissionBehaviour):
    """SUCCESS (the pose is skipped) when it would add less than ``skip_new_fraction`` of
    its coverage disc to what is still to cover, and so would the plan's way to it and on
    from it (a lane whose two ends a headland covered is still driven: circuit's lanes
    that end at the ring round its fountain were skipped, their middles left for the
    re-plans); ``transit_new_fraction`` when it is farther than ``transit_distance`` from
    the robot (the drive there covers nothing: a planner's gap poses along an edge the
    headland nearly covered, joined by diagonals across the area, cost long transits for
    slivers; a re-plan takes what is left)."""

    def update(self) -> Status:
        m = self.mission
        covered = self.world.covered()
        if covered is None or m.target is None:
            return Status.FAILURE
        todo = m.target & ~covered
        if not self._skippable(m, m.pose_index, todo):
            return Status.FAILURE
        m.poses_skipped_covered += 1
        # The covered poses after it go in the same tick: one a tick, the robot stood ~0.3 s
        # (sim, rtf 4) per pose at the end of a plan whose rest the headland had covered.
        while m.pose_index + 1 < len(m.poses) and self._skippable(m, m.pose_index + 1, todo):
            m.pose_index += 1
            m.poses_skipped_covered += 1
        return Status.SUCCESS

    def _skippable(self, m: MissionState, index: int, todo) -> bool:
        c = m.config
        if self._lane_end_of_an_arc(m, index):
            return False
        pose = m.poses[index]
        new, total = gaps.pose_new_cells(todo.shape, m.grid.resolution, m.grid.origin,
                                         pose, c.coverage_radius, todo)
        fraction = c.skip_new_fraction
        if c.transit_new_fraction > fraction:        # off by default: no TF lookup every tick
            robot = self.world.robot_pose()
            if robot is not None and math.hypot(pose[0] - robot[0], pose[1] - robot[1]) > c.transit_distance:
                fraction = c.transit_new_fraction
        if not total or new >= fraction * total:
            return False
        # The plan's segments to and from the pose (to the first: from the robot), between
        # their ends' discs, as many cells as the disc's share; their band two cells narrower
        # than the sweep (its edge cells, rasterised otherwise, stay uncovered where a lane
        # was driven). A pose before an uncovered one is skipped; one before a lane is not.
        before = m.poses[index - 1] if index > 0 else self.world.robot_pose()
        after = m.poses[index + 1] if index + 1 < len(m.poses) else None
        band = c.coverage_radius - 2.0 * m.grid.resolution
        for a, b in ((before, pose), (pose, after)):
            if a is not None and b is not None:
                seg, _ = gaps.sweep_new_cells(todo.shape, m.grid.resolution, m.grid.origin, a, b, band, todo,
                                              end_radius=c.coverage_radius)
                if seg >= fraction * total:
                    return False
        return True

    ARC_KEEP_AHEAD = 2.0    # m, a covered lane end this near ahead is driven for its arc

    def _lane_end_of_an_arc(self, m: MissionState, index: int) -> bool:
        """The pose is a lane's end with an arc to the next lane, and the robot drives that
        lane towards it, at most ARC_KEEP_AHEAD short of it: skipped (its cells covered by
        the headland), the robot stopped where it was and turned twice to reach the next
        lane (simple: 8 of 15 arcs lost so); driven, the rest of the lane costs less."""
        turn = m.arcs.get(index)
        robot = self.world.robot_pose() if turn is not None else None
        if robot is None:
            return False
        c, s = math.cos(turn.heading), math.sin(turn.heading)
        dx, dy = turn.start[0] - robot[0], turn.start[1] - robot[1]
        ahead, side = dx * c + dy * s, -dx * s + dy * c
        return (0.0 < ahead <= self.ARC_KEEP_AHEAD and abs(side) < 0.35
                and abs(math.remainder(robot[2] - turn.heading, 2.0 * math.pi)) < 0.5)


def cleared_pose(m: MissionState, index: int, pose=None):
    """Pose ``index`` (or ``pose`` in its place) moved clear of ``m.blocked``, not into the
    virtual walls instead; None when it cannot be."""
    c = m.config
    pose = m.poses[index] if pose is None else np.asarray(pose, float)
    need = m.clearance_needed(index)
    moved = clearance.clear_pose(pose, m.blocked, m.grid, need, c.clear_shift)
    if moved is not None and not np.allclose(moved[:2], pose[:2]):
        # Half a cell of slack: a move straight off an obstacle's cell a few mm towards the
        # wall is no move into it (circuit: a corner by a block, 1 mm nearer, stood 10 s x 3).
        edge_now, _ = m.edge_distance(moved[:2])
        if edge_now < min(need, m.edge_distance(pose[:2])[0]) - 0.5 * m.grid.resolution:
            return None
    return moved


class ClearOfObstacles(MissionBehaviour):
    """Checks the current pose against what blocks the robot now (the map and the
    costmap's obstacles the map lacks, ``coordinator.clearance``): a pose too near one is
    moved off it (the turn room where the robot turns in place, ``obstacle_clearance``
    elsewhere); FAILURE when it cannot be (inside an unmapped box, under a person): the
    retry waits for a moving obstacle, then the pose is skipped. Without this, move_base
    spends a minute of recoveries on each such pose."""

    retry = False

    def update(self) -> Status:
        m, c = self.mission, self.mission.config
        pose = m.poses[m.pose_index]
        if self.retry and m.corners[m.pose_index] and c.turn_clearance > 0 and c.retry_room > 0:
            # The first try ended stuck or refused: the robot stops near the pose, often too
            # near the walls to turn there; the retry's turn pose leaves it more room.
            pose = keep_turn_room(pose.reshape(1, 3), np.ones(1, bool), m.goal.area,
                                  c.turn_clearance + c.retry_room, c.corner_turn_clearance + c.retry_room)[0]
        if c.obstacle_clearance <= 0:
            m.poses[m.pose_index] = pose
            return Status.SUCCESS
        m.note_blocked(m.blocked_cells(self.world.obstacles()))
        moved = cleared_pose(m, m.pose_index, pose)
        m.static_block = moved is None and m.blocked_for_long(pose[:2], m.clearance_needed(m.pose_index) + 0.05)
        if moved is None:
            kind = "an obstacle there for a while: skipped" if m.static_block else "an obstacle"
            m.log(f"pose {m.pose_index} at ({pose[0]:.2f}, {pose[1]:.2f}): blocked by {kind}")
            return Status.FAILURE
        m.poses[m.pose_index] = moved
        return Status.SUCCESS


class ClearOfObstaclesAgain(ClearOfObstacles):
    """ClearOfObstacles before a retry: a turn pose also gets ``retry_room`` more room."""

    retry = True


class DrivePose(MissionBehaviour):
    """Drives to the current pose. A pose on a straight run counts as reached once the
    robot is within ``pass_distance`` (the next goal then preempts this one without a
    stop); a corner pose needs the server's SUCCEEDED. FAILURE: aborted, timed out."""

    def initialise(self) -> None:
        m = self.mission
        m.state = "driving"
        self.pose = m.poses[m.pose_index]
        self.corner = bool(m.corners[m.pose_index])
        m.note_driven()
        # A pose near the area's edge reached from afar (after skipped poses, or a new
        # plan) is approached through a stop turn_clearance off the edge with the pose's
        # heading: arriving at speed and at an angle, the robot would end in the walls'
        # inscribed zone, where move_base finds no command out.
        robot = self.world.robot_pose()
        # An arc (DriveArc) just brought the robot here, moving: on along the lane.
        self.landed, m.arc_landed = m.arc_landed == m.pose_index, None
        self.approach = None if self.landed else m.approach_pose(self.pose, robot)
        goal = self.pose if self.approach is None else self.approach
        # Off the line of the run this pose starts, the robot first joins it at the pose.
        # So is a pose where the path bends a little (a run's end): driven to, not cut.
        self.joining = not self.corner and self.approach is None and not self.landed and (
            m.off_run(m.pose_index, robot) or m.bends_at(m.pose_index))
        if not self.corner and self.approach is None and not self.joining:
            # On a straight run the goal is the run's end (the next corner): the robot
            # drives the run at speed instead of slowing for every pose on it; the poses
            # on the way still count as each is passed.
            goal = m.run_end(m.pose_index, robot)
        self.sent_at = self.checked_at = self.moved_at = m.now()
        self.moved_from = robot
        # Landed: reached already; the next pose's goal follows at once (no goal here:
        # its stop would be what the arc saved).
        self.active = not self.landed
        if self.active:
            self._send(goal)

    def _stalled(self) -> bool:
        """The robot has neither moved ``stall_distance`` nor turned ``stall_angle`` for
        ``stall_time``: stuck (a turn the walls leave no room for, a goal behind an
        obstacle). Failing now spares move_base's minute of oscillation recoveries; the
        retry drives the robot off the edge and gives a turn more room."""
        m, c = self.mission, self.mission.config
        robot = self.world.robot_pose()
        if c.stall_time <= 0 or robot is None:
            return False
        last = self.moved_from
        if (last is None or math.hypot(robot[0] - last[0], robot[1] - last[1]) >= c.stall_distance
                or abs(math.remainder(robot[2] - last[2], 2 * math.pi)) >= c.stall_angle):
            self.moved_from, self.moved_at = robot, m.now()
            return False
        return m.now() - self.moved_at > c.stall_time

    def _became_blocked(self) -> bool:
        """An obstacle seen on the way now sits on the pose and it cannot be moved off it
        (checked once a second, with a little slack so that costmap noise does not undo
        ClearOfObstacles' push). A pose that can be moved is, and re-sent when it was the
        goal: an obstacle's outline grows as the robot sees more of it."""
        m, c = self.mission, self.mission.config
        if c.obstacle_clearance <= 0 or m.now() - self.checked_at < 1.0:
            return False
        self.checked_at = m.now()
        m.note_blocked(m.blocked_cells(self.world.obstacles()))
        need = m.clearance_needed(m.pose_index) - 0.05
        if clearance.is_clear(self.pose[:2], m.blocked, m.grid, need):
            return False
        moved = cleared_pose(m, m.pose_index, self.pose)
        if moved is None:
            return True
        was_goal = m.nav_goal is not None and np.allclose(m.nav_goal, self.pose, atol=1e-6)
        self.pose = m.poses[m.pose_index] = moved
        if was_goal:
            self._send(moved)
        return False

    def _send(self, goal) -> None:
        m = self.mission
        goal = np.asarray(goal, float)
        same = m.nav_goal is not None and np.allclose(goal, m.nav_goal, atol=1e-6)
        if not (same and self.nav.status() == NAV_ACTIVE):
            self.nav.send(goal)
        m.nav_goal = goal

    def _passed(self) -> bool:
        if self.approach is not None:
            return False
        pose = self.world.robot_pose()
        if pose is None:
            return False
        m = self.mission
        if self.landed or self._at_arc(pose):
            return True
        if self.corner:
            return False
        if self.joining:
            return m.joined_run(m.pose_index, pose)
        return math.hypot(pose[0] - self.pose[0], pose[1] - self.pose[1]) <= m.config.pass_distance

    def _at_arc(self, pose) -> bool:
        """The pose is a lane's end whose U-turn is an arc and the robot is within
        ``arc_entry`` of it, still heading along the lane: DriveArc takes over from here
        (the goal is not cancelled, so the robot does not stop: DriveArc cancels it)."""
        m = self.mission
        turn = m.arcs.get(m.pose_index)
        if turn is None or getattr(self.nav, "nudge", None) is None \
                or not np.allclose(self.pose[:2], turn.start, atol=1e-6):
            return False
        if abs(math.remainder(pose[2] - turn.heading, 2 * math.pi)) > 0.35:
            return False
        along = (pose[0] - turn.start[0]) * math.cos(turn.heading) + (pose[1] - turn.start[1]) * math.sin(turn.heading)
        if math.hypot(pose[0] - turn.start[0], pose[1] - turn.start[1]) > m.config.arc_entry and along < 0:
            return False
        m.arc_pending = turn
        return True

    def update(self) -> Status:
        m = self.mission
        status = self.nav.status()
        if status == NAV_LOST:
            m.abort(f"navigation server lost: {self.nav.text()}")
            return Status.FAILURE
        if status == NAV_SUCCEEDED and self.approach is not None:
            self.approach = None                     # at the approach stop: now the pose
            # The stop is turn_clearance off the edge: a run along the edge starts with
            # joining its line, not with passing the pose at pass_distance from 0.2 m away.
            self.joining = not self.corner and m.off_run(m.pose_index, self.world.robot_pose())
            self._send(self.pose)
            return Status.RUNNING
        if status == NAV_SUCCEEDED or self._passed():
            if status == NAV_SUCCEEDED and m.pose_index in m.arcs and m.arc_pending is None:
                m.log(f"pose {m.pose_index}: stopped at the lane's end, not on its arc")
            self.active = False
            m.poses_reached += 1
            return Status.SUCCESS
        if status == NAV_FAILED:
            self.active = False
            m.log(f"pose {m.pose_index}: {self.nav.text()}")
            return Status.FAILURE
        if m.now() - self.sent_at > m.config.pose_timeout:
            m.log(f"pose {m.pose_index}: not reached in {m.config.pose_timeout:.0f} s")
            return Status.FAILURE
        if self._became_blocked():
            m.log(f"pose {m.pose_index}: an obstacle appeared on it")
            return Status.FAILURE
        if self._stalled():
            m.log(f"pose {m.pose_index}: no progress in {m.config.stall_time:.0f} s")
            m.retry_now = True          # it stood still that long already: no blocked_wait
            return Status.FAILURE
        return Status.RUNNING

    def terminate(self, new_status: Status) -> None:
        # Only a goal still being driven to (timed out, or the tree interrupted) is
        # cancelled. A passed pose hands its goal over (active = False) so the next goal
        # replaces it without a stop; composites resetting finished leaves (INVALID) then
        # cancel nothing.
        if getattr(self, "active", False) and new_status != Status.SUCCESS:
            self.nav.cancel()
            self.mission.nav_goal = None
            self.active = False


class BlockedWait(MissionBehaviour):
    """Waits ``blocked_wait`` s (a person or machine may move off the pose); FAILURE at
    once (the pose is skipped) when what blocks it has been there that long already,
    SUCCESS at once after a stall (the robot stood still for stall_time already)."""

    def initialise(self) -> None:
        self.mission.state = "waiting"
        self.since = self.mission.now()

    def update(self) -> Status:
        m = self.mission
        if m.static_block:
            m.static_block = False
            return Status.FAILURE
        if m.retry_now:
            m.retry_now = False
            return Status.SUCCESS
        return Status.SUCCESS if m.now() - self.since >= m.config.blocked_wait else Status.RUNNING


class Unstick(MissionBehaviour):
    """Drives the robot straight out of the virtual walls' inscribed zone (nearer the area's
    edge than ``unstick_distance``), where move_base finds no valid command and stays for
    good: forward or backward, whichever leads off the edge, at ``unstick_speed`` for at
    most ``unstick_time``. SUCCESS at once when the robot is not there (or the navigation
    cannot be driven directly); the retry follows."""

    def initialise(self) -> None:
        self.since = self.mission.now()
        self.driving = False

    def update(self) -> Status:
        m, c = self.mission, self.mission.config
        pose = self.world.robot_pose()
        nudge = getattr(self.nav, "nudge", None)
        if pose is None or nudge is None or c.unstick_distance <= 0:
            return Status.SUCCESS
        dist, inward = m.edge_distance(pose[:2])
        limit = c.unstick_distance + (0.05 if self.driving else 0.0)
        if dist >= limit or m.now() - self.since > c.unstick_time:
            self._stop()
            return Status.SUCCESS
        if not self.driving:
            m.log(f"pose {m.pose_index}: robot {dist:.2f} m from the edge, driving it off")
            m.state = "unsticking"
        along = math.cos(pose[2]) * inward[0] + math.sin(pose[2]) * inward[1]
        turn = math.sin(pose[2]) * inward[0] - math.cos(pose[2]) * inward[1]   # inward to the right: < 0
        v = c.unstick_speed if along >= 0 else -c.unstick_speed
        w = 0.0 if abs(along) > 0.3 else -0.3 * math.copysign(1.0, turn) * math.copysign(1.0, v)
        if self._obstacle_ahead(pose, v):
            # Off the virtual wall into a real one (the fountain beside circuit's area edge):
            # the drive is blind to the costmap, so it checks the map and unmapped obstacles.
            m.log(f"pose {m.pose_index}: an obstacle {'ahead' if v > 0 else 'behind'}, not driving off")
            self._stop()
            return Status.SUCCESS
        nudge(v, w)
        self.driving = True
        return Status.RUNNING

    def _obstacle_ahead(self, pose, v: float) -> bool:
        """The footprint (``unstick_half`` square) moved ``unstick_look`` along the drive
        covers a map or unmapped obstacle cell inside the area, two cells or more from its
        edge: nearer are the virtual walls the drive leaves (the costmap marks their scan
        hits in the cells the edge runs through; counted, they kept a robot stuck parallel
        to a wall from driving off it for good)."""
        m, c = self.mission, self.mission.config
        obstacles = getattr(self.world, "obstacles", None)
        if c.unstick_half <= 0 or m.grid is None or obstacles is None:
            return False
        blocked = m.blocked_cells(obstacles()) & m.inner_area()
        d = math.copysign(c.unstick_look, v)
        return clearance.square_blocked(pose[0] + d * math.cos(pose[2]), pose[1] + d * math.sin(pose[2]),
                                        pose[2], c.unstick_half, blocked, m.grid)

    def _stop(self) -> None:
        if self.driving and getattr(self.nav, "nudge", None) is not None:
            self.nav.nudge(0.0, 0.0)
        self.driving = False

    def terminate(self, new_status: Status) -> None:
        self._stop()


class SkipPose(MissionBehaviour):
    """Gives the pose up; its disc counts one more failure (cells failed often enough
    leave later targets: an unmapped obstacle is not planned for forever)."""

    def update(self) -> Status:
        m = self.mission
        m.poses_skipped_failed += 1
        x, y = m.poses[m.pose_index][:2]
        stamp = np.zeros_like(m.failures)
        ix, iy = m.grid.world_to_cell(x, y)
        r = m.config.coverage_radius / m.grid.resolution
        cv2.circle(stamp, (int(ix), int(iy)), int(round(r)), 1, -1)
        m.failures = np.minimum(m.failures.astype(np.int16) + stamp, 255).astype(np.uint8)
        return Status.SUCCESS


class NextPose(MissionBehaviour):
    def update(self) -> Status:
        self.mission.pose_index += 1
        return Status.SUCCESS
