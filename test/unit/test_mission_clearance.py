"""Poses kept clear of obstacles the plan did not know (coordinator.stages.clearance and the
tree's ClearOfObstacles): pushed off an obstacle beside them, refused inside one, and in
the tree never sent to move_base when blocked."""
import math
import os
import sys

import numpy as np
from py_trees.common import Status

sys.path.insert(0, os.path.dirname(__file__))
from coordinator_fakes import free_grid  # noqa: E402
from test_coordinator_tree import make, patch, run  # noqa: E402

from coverage_nav.coordinator.bt import obstacles  # noqa: E402
from coverage_nav.coordinator.bt.unstick import Unstick  # noqa: E402
from coverage_nav.coordinator.stages import clearance  # noqa: E402
from coverage_nav.coordinator.stages.subareas import split_goal  # noqa: E402
from coverage_nav.coordinator.stages.turn_room import drivable_poses  # noqa: E402

BOX = patch(2.0, 2.0, half=0.5)          # a 1 m unmapped box in the middle of the 4 m area


def _box_distance(xy):
    """m from ``xy`` to the 1 m box round (2, 2)."""
    dx, dy = max(abs(xy[0] - 2.0) - 0.5, 0.0), max(abs(xy[1] - 2.0) - 0.5, 0.0)
    return math.hypot(dx, dy)


def test_nearest_blocked_cell_and_off_grid_cells_count_as_blocked():
    grid = free_grid()
    d, cell = clearance.nearest_blocked((2.0, 3.0), BOX, grid, 1.0)
    assert abs(d - 0.5) <= grid.resolution and abs(cell[0] - 2.0) <= 0.05
    assert clearance.nearest_blocked((2.0, 3.6), BOX, grid, 0.5) == (math.inf, None)
    # The map ends at 4.5 m: a pose 0.2 m from its end has an obstacle 0.2 m away.
    d, _ = clearance.nearest_blocked((4.3, 1.0), np.zeros_like(BOX), grid, 0.5)
    assert d < 0.25


def test_pose_beside_the_box_is_pushed_to_the_clearance_and_keeps_its_heading():
    grid = free_grid()
    moved = clearance.clear_pose((2.0, 2.8, 1.0), BOX, grid, need=0.66, max_shift=0.5)
    assert moved is not None and moved[2] == 1.0
    assert 0.66 <= _box_distance(moved[:2]) <= 0.66 + 2 * grid.resolution
    assert abs(moved[0] - 2.0) < 0.05, "straight away from the box"


def test_pose_already_clear_is_unchanged():
    grid = free_grid()
    pose = (0.6, 0.6, 0.3)
    assert np.allclose(clearance.clear_pose(pose, BOX, grid, 0.66, 0.5), pose)


def test_pose_inside_the_box_or_too_deep_to_push_is_blocked():
    grid = free_grid()
    assert clearance.clear_pose((2.0, 2.0, 0.0), BOX, grid, 0.46, 0.5) is None
    assert clearance.clear_pose((2.0, 2.45, 0.0), BOX, grid, 0.66, 0.5) is None   # 0.7 m needed
    # A 1 m gap between two boxes has no room for a 0.66 m clearance on both sides.
    gap = patch(1.0, 2.0, 0.5) | patch(3.0, 2.0, 0.5)
    assert clearance.clear_pose((2.0, 2.0, 0.0), gap, grid, 0.66, 0.5) is None


def test_blocked_cells_are_the_map_obstacles_and_the_unmapped_ones():
    grid = free_grid()
    data = grid.data.copy()
    data[0:5, :] = 100
    grid = grid.like(data)
    blocked = clearance.blocked_cells(grid, BOX)
    assert blocked[0:5].all() and blocked[BOX].all()
    assert blocked.sum() == BOX.sum() + 5 * grid.width
    assert clearance.blocked_cells(grid, None).sum() == 5 * grid.width


def test_the_tree_never_sends_a_pose_inside_an_unmapped_box_and_covers_round_it():
    root, mission, world, planner, clock = make(world_kw={"unmapped": BOX})
    assert run(root, world, clock) == Status.SUCCESS
    # Every goal sent kept the driving clearance from the box (less a cell: the push
    # measures from the box cells' centres).
    nearest = min(_box_distance(g) for g in world.sent)
    assert nearest >= mission.config.obstacle_clearance - 0.05, nearest
    # The box's cells left the target, so poses over them are skipped as covered or blocked.
    assert mission.poses_skipped_failed + mission.poses_skipped_covered > 0
    # Poses beside the box were moved, not dropped: the ring round the box is covered.
    around = patch(2.0, 2.0, half=1.1) & ~patch(2.0, 2.0, half=0.55)
    cov = world.covered()
    assert cov[around].mean() > 0.95, cov[around].mean()
    assert world.coverage.percent() > 90.0


def test_clearance_off_sends_poses_into_the_box():
    root, mission, world, planner, clock = make(world_kw={"unmapped": BOX}, obstacle_clearance=0.0)
    assert run(root, world, clock) == Status.SUCCESS
    assert min(_box_distance(g) for g in world.sent) < 0.1


def test_a_robot_that_stops_moving_fails_its_pose_after_stall_time_not_pose_timeout():
    stuck = lambda g: abs(g[0] - 1.3) < 0.26 and abs(g[1] - 0.3) < 0.1  # noqa: E731
    root, mission, world, planner, clock = make(world_kw={"stuck": stuck}, pose_timeout=60.0,
                                                stall_time=3.0, blocked_wait=1.0, max_replans=0)
    assert run(root, world, clock) == Status.SUCCESS
    stalls = [t for t, text in mission.events if "no progress in 3 s" in text]
    assert len(stalls) >= 2 and mission.poses_skipped_failed >= 1
    assert not any("not reached" in text for _, text in mission.events)
    # First try and retry, each ended a little after stall_time, no blocked_wait between.
    assert 3.0 <= stalls[1] - stalls[0] <= 3.0 + 0.5, stalls


def test_stall_detection_off_leaves_the_pose_to_its_timeout():
    stuck = lambda g: abs(g[0] - 1.3) < 0.26 and abs(g[1] - 0.3) < 0.1  # noqa: E731
    root, mission, world, planner, clock = make(world_kw={"stuck": stuck}, pose_timeout=4.0,
                                                stall_time=0.0, blocked_wait=1.0, max_replans=0)
    assert run(root, world, clock) == Status.SUCCESS
    assert any("not reached in 4 s" in text for _, text in mission.events)
    assert not any("no progress" in text for _, text in mission.events)


def test_a_turn_pose_retried_after_a_failure_gets_retry_room_off_the_edges():
    # Lanes 0.3 m off the edge; turn room 0.5 moves their ends, and the first try at any
    # goal fails: each retried turn pose is sent 0.5 + 0.15 m off the edge it was 0.5 from.
    def fail(pose, attempt):
        return attempt == 1

    root, mission, world, planner, clock = make(world_kw={"fail": fail}, turn_clearance=0.5,
                                                retry_room=0.15, max_replans=0, blocked_wait=0.5)
    assert run(root, world, clock) == Status.SUCCESS
    edge = lambda p: min(p[0], p[1], 4.0 - p[0], 4.0 - p[1])  # noqa: E731
    # A retry is the goal sent right after a failed one, at most 0.15 * sqrt(2) from it.
    pairs = [(a, b) for a, b in zip(world.sent, world.sent[1:])
             if np.hypot(a[0] - b[0], a[1] - b[1]) <= 0.15 * math.sqrt(2) + 1e-6]
    turns = [(a, b) for a, b in pairs if abs(edge(a) - 0.5) < 0.01]
    assert len(turns) >= 4
    assert all(abs(edge(b) - 0.65) < 0.01 for _, b in turns), turns


def test_a_box_seen_from_one_corner_is_filled_and_large_or_open_groups_are_not():
    grid = free_grid()
    box = patch(2.0, 2.0, half=0.5)
    faces = box & ~patch(2.0, 2.0, half=0.45)                   # its outline, 1 cell thick
    xs, ys = grid.cell_to_world(*np.meshgrid(np.arange(grid.width), np.arange(grid.height)))
    seen = faces & ((xs < 1.55) | (ys < 1.55))                  # the two faces a robot at (0, 0) sees
    solid = clearance.solid_obstacles(seen, grid, max_extent=3.0)
    # The hull of the L is the triangle under the diagonal: the box's middle is blocked now.
    i, j = grid.world_to_cell(1.8, 1.8)
    assert not seen[j, i] and solid[j, i]
    assert solid.sum() >= 0.45 * box.sum() and not (solid & ~box).any()
    # A 4.2 m wall the map lacks (wider than max_extent) stays a line.
    wall = (np.abs(ys - 3.5) < 0.03) & (xs > 0.0) & (xs < 4.2)
    assert (clearance.solid_obstacles(wall | seen, grid, 3.0) & ~box).sum() == wall.sum()
    assert clearance.solid_obstacles(None, grid) is None


def test_a_pose_blocked_by_an_obstacle_seen_for_blocked_wait_is_skipped_without_waiting():
    root, mission, world, planner, clock = make(world_kw={"unmapped": BOX}, blocked_wait=3.0)
    mission.area_mask = np.ones(mission.grid.data.shape, bool)
    mission.set_plan(np.array([[2.0, 2.0, 0.0], [0.6, 0.6, 0.0]]))
    check = obstacles.ClearOfObstacles("c", mission, world=world)
    wait = obstacles.BlockedWait("w", mission, world=world)

    def tick(leaf):
        leaf.tick_once()
        return leaf.status

    # Just seen (a person stepping in, as far as the robot knows): blocked, then waited for.
    assert tick(check) == Status.FAILURE and not mission.static_block
    assert tick(wait) == Status.RUNNING
    # Still there blocked_wait later: not worth waiting for.
    clock.t = 3.5
    assert tick(check) == Status.FAILURE and mission.static_block
    wait.stop(Status.INVALID)
    assert tick(wait) == Status.FAILURE
    # A pose clear of it is driven as before.
    mission.pose_index = 1
    assert tick(check) == Status.SUCCESS and not mission.static_block


def test_unstick_does_not_drive_off_the_edge_into_an_obstacle():
    wall = patch(1.1, 2.0, half=0.25)              # 0.25 m ahead of the footprint's front
    for unmapped, drives in ((None, True), (wall, False)):
        root, mission, world, planner, clock = make(world_kw={"unmapped": unmapped, "drivable": True,
                                                              "start": (0.3, 2.0, 0.0)})
        mission.area_mask = np.ones(mission.grid.data.shape, bool)
        mission.set_plan(np.array([[2.0, 2.0, 0.0]]))
        leaf = Unstick("u", mission, nav=world, world=world)
        leaf.tick_once()
        assert (world.nudges > 0) == drives, (unmapped is not None, world.nudges)
        assert leaf.status == (Status.RUNNING if drives else Status.SUCCESS)
    assert any("an obstacle ahead" in text for _, text in mission.events)


def test_unstick_drives_a_robot_parallel_to_the_wall_off_it_past_the_virtual_walls_scan_hits():
    # The costmap marks the virtual wall's scan hits in the cells the edge runs through
    # (inside the area by their centres): they are the wall the drive leaves, not an
    # obstacle ahead. The robot stands 0.47 m off the south edge, heading along it.
    grid = free_grid()
    xs, ys = grid.cell_to_world(*np.meshgrid(np.arange(grid.width), np.arange(grid.height)))
    scan_hits = (ys > 0.0) & (ys < 0.05) & (xs > 0.0) & (xs < 4.0)
    root, mission, world, planner, clock = make(world_kw={"unmapped": scan_hits, "drivable": True,
                                                          "start": (2.0, 0.47, 0.0)})
    mission.set_plan(np.array([[2.0, 2.0, 0.0]]))
    leaf = Unstick("u", mission, nav=world, world=world)
    leaf.tick_once()
    assert world.nudges > 0 and leaf.status == Status.RUNNING
    assert not any("an obstacle" in text for _, text in mission.events)


def test_the_virtual_walls_cells_at_the_area_edge_are_not_obstacles_for_the_mission():
    # The costmap marks the virtual walls' scan hits, smeared a few cm inwards while the
    # robot turns: a corner pose 0.66 m off the edge read "blocked" (5 s standing, with amcl).
    root, mission, world, planner, clock = make()
    root.tick_once()                                           # goal checked, area split
    grid = mission.grid
    xs, ys = grid.cell_to_world(*np.meshgrid(np.arange(grid.width), np.arange(grid.height)))
    smear = (ys > -0.3) & (ys < 0.17) & (xs > 0.0) & (xs < 4.0)   # the south wall's band, 17 cm in
    seen = smear | BOX
    solid = mission.unmapped.solid(seen)
    assert not solid[smear].any()
    assert solid[BOX].all()                                    # a box inside still is one
    assert mission.unmapped.solid(seen) is solid              # once per grid
    assert mission.unmapped.solid(None) is None


def test_cells_beside_a_map_obstacle_are_that_obstacle_seen_off_not_a_new_one():
    # With amcl the costmap marks a mapped fountain's outline a few cm off the map's: 680
    # such cells dropped every early plan on circuit. An unmapped box beside it still counts.
    root, mission, world, planner, clock = make()
    grid = mission.grid
    xs, ys = grid.cell_to_world(*np.meshgrid(np.arange(grid.width), np.arange(grid.height)))
    grid.data[np.hypot(xs - 2.0, ys - 3.0) < 0.4] = 100        # a mapped pillar
    root.tick_once()
    ring = (np.hypot(xs - 2.0, ys - 3.0) >= 0.4) & (np.hypot(xs - 2.0, ys - 3.0) < 0.5)
    box = patch(2.0, 1.5, half=0.3)
    solid = mission.unmapped.solid(ring | box)
    assert not solid[ring].any()
    assert solid[box].all()


def test_a_box_the_costmap_forgot_stays_in_the_planners_obstacles_and_a_walker_does_not():
    # move_base's costmap reset forgets obstacles beyond its reset distance: a re-plan put
    # 14 poses inside obstacle's box. Static cells (seen 10 s in a row) are remembered.
    root, mission, world, planner, clock = make(static_obstacle_dwell=10.0, static_obstacle_memory=60.0)
    root.tick_once()
    walker = patch(3.0, 1.0, half=0.2)
    for t in range(0, 13):                     # the box seen 12 s, a person crossing 2 s of it
        clock.t = float(t)
        seen = BOX | walker if 4 <= t <= 5 else BOX.copy()
        mission.unmapped.solid(seen)
    clock.t = 14.0
    forgotten = np.zeros_like(BOX)             # the costmap reset: nothing seen any more
    kept = mission.unmapped.planning(forgotten)
    assert kept[BOX].all() and not kept[walker].any()
    assert not mission.unmapped.solid(forgotten).any()       # the pose checks see what is there
    clock.t = 80.0                             # 60 s after it was last seen
    assert not mission.unmapped.planning(np.zeros_like(BOX).copy()).any()


def test_a_corner_pose_by_a_map_block_at_the_wall_is_moved_along_the_wall_not_refused():
    # circuit's block in the area's corner: the corner pose 0.66 m off the wall and 0.62 m
    # off the block's side; the block's nearest cell centre 1.5 cm higher, the move off it
    # went 1 mm nearer the wall and cleared_pose refused it (stood 10 s, three times).
    from coverage_nav.coordinator.stages.area_check import check_goal
    _, mission, *_ = make(subarea_size=0.0, turn_clearance=0.66)
    grid = mission.grid
    xs, ys = grid.cell_to_world(*np.meshgrid(np.arange(grid.width), np.arange(grid.height)))
    grid.data[(xs > 3.5) & (ys < 0.675 + 0.03)] = 100        # the block, 0.5 m into the area's corner
    mission.area_mask = check_goal(mission.goal, grid, mission.config)
    mission.subareas, mission.subarea_masks = split_goal(mission.goal, grid, mission.area_mask, mission.config)
    mission.set_plan(np.array([[2.0, 0.66, 0.0], [2.88, 0.66, 0.0], [2.88, 2.0, math.pi / 2]]))
    mission.note_blocked(mission.unmapped.blocked_cells(None))
    assert mission.corners[1] and clearance.clearance_needed(mission, 1) == 0.66
    moved = clearance.cleared_pose(mission, 1)
    assert moved is not None
    assert moved[0] <= 3.5 - 0.66 and abs(moved[1] - 0.66) < 0.03


def test_turn_room_moves_a_corner_by_a_map_block_off_it_and_adds_the_approach():
    # The headland round a block in the area's corner turns 0.5 m from the block's side:
    # the corner pose goes corner_turn_clearance off it (it stood 30 s there in circuit).
    from coverage_nav.coordinator.stages.area_check import check_goal
    _, mission, *_ = make(subarea_size=0.0, turn_clearance=0.66, corner_turn_clearance=0.74)
    grid = mission.grid
    xs, ys = grid.cell_to_world(*np.meshgrid(np.arange(grid.width), np.arange(grid.height)))
    grid.data[(xs > 3.5) & (ys < 1.0)] = 100
    mission.area_mask = check_goal(mission.goal, grid, mission.config)
    poses = np.array([[0.66, 0.53, 0.0], [2.97, 0.53, 0.0], [2.97, 1.53, math.pi / 2], [3.47, 1.53, 0.0]])
    out = drivable_poses(mission, poses)
    corner = out[np.argmin(np.hypot(out[:, 0] - 2.97, out[:, 1] - 0.66))]
    assert corner[0] <= 3.5 - 0.74 + 0.03, out                 # off the block's side
    assert corner[1] >= 0.66 - 0.03, out                       # still off the area's edge
    # The lane before it rejoined where it was planned: a pose back on y = 0.53.
    assert any(abs(p[1] - 0.53) < 1e-6 and 1.0 < p[0] < 2.5 for p in out), out
