"""World files (docs/architecture.md §6): the map, the real world, obstacles, actors, terrain, start and area.

``load_world(path)`` reads ``maps/<name>.world.yaml`` and checks every field; anything
malformed raises WorldFormatError whose message names the file and the field, e.g.
``maps/bad.world.yaml: field 'obstacles[1].size' must be 3 numbers, got [1, 2]``.
"""
from __future__ import annotations

import math
import os
from dataclasses import dataclass, field

import numpy as np

from coverage_nav.config_fields import FieldReader
from coverage_nav.geometry import PolygonError, validate_polygon
from coverage_nav.gridmap import GridMap
from coverage_nav.mapio import MapFormatError, load_map
from coverage_nav.terrain import Berm, Crest, HeightGrid, Plane, Ramp, Terrain

OBSTACLE_TYPES = ("box", "cylinder")
ACTOR_TYPES = ("person", "machine")
# Terrain shapes: their fields, required ones first (docs/architecture.md §6).
SHAPE_FIELDS = {"plane": (("x", "y", "yaw", "slope_deg"), ("z",)),
                "ramp": (("x", "y", "yaw", "length", "rise"), ()),
                "berm": (("points", "height", "width"), ()),
                "crest": (("x", "y", "yaw", "drop"), ("face_deg",))}
HEIGHTMAP_FIELDS = ("file", "resolution", "origin", "height_scale", "z_offset")


class WorldFormatError(ValueError):
    """A world file that cannot be used; the message names the file and the field."""


@dataclass
class Box:
    """A box standing on the ground, centred at (x, y), rotated by yaw; size = (sx, sy, sz) m."""

    x: float
    y: float
    yaw: float
    size: tuple
    type: str = "box"

    @property
    def height(self) -> float:
        return self.size[2]


@dataclass
class Cylinder:
    x: float
    y: float
    radius: float
    height: float
    type: str = "cylinder"


@dataclass
class Actor:
    """A person or machine (a cylinder) walking its waypoints at ``speed`` m/s.

    ``loop``: go round the closed polygon of waypoints; otherwise back and forth.
    ``wait``: s it stands at each waypoint whenever it gets there (one per waypoint; None:
    0), at the first one at the start of every lap. ``once``: it walks the waypoints once,
    first to last, and stays at the last (``loop`` does not matter then).
    Before ``start_time`` (s of sim time) it stands at the first waypoint.
    """

    type: str
    radius: float
    height: float
    speed: float
    loop: bool
    start_time: float
    waypoints: np.ndarray
    wait: np.ndarray | None = None
    once: bool = False
    _times: np.ndarray = field(init=False, repr=False)    # s into a lap of each knot
    _knots: np.ndarray = field(init=False, repr=False)    # (K, 2) where it is then

    def __post_init__(self):
        pts = np.asarray(self.waypoints, dtype=float).reshape(-1, 2)
        self.waypoints = pts
        n = len(pts)
        self.wait = np.zeros(n) if self.wait is None else np.asarray(self.wait, float).reshape(n)
        # One lap: the waypoints once, the closed polygon, or there and back again.
        order = list(range(n)) if self.once else list(range(n)) + [0] if self.loop else \
            list(range(n)) + list(range(n - 2, -1, -1))
        self._times, self._knots = _lap(pts, self.wait, order, max(self.speed, 1e-9))

    def position(self, t: float) -> tuple:
        """(x, y) at sim time t (a pure function of time: deterministic, replayable)."""
        lap = self._times[-1]
        if lap <= 0.0 or self.speed <= 0.0 or t <= self.start_time:
            return float(self.waypoints[0, 0]), float(self.waypoints[0, 1])
        s = min(t - self.start_time, lap) if self.once else (t - self.start_time) % lap
        return (float(np.interp(s, self._times, self._knots[:, 0])),
                float(np.interp(s, self._times, self._knots[:, 1])))


def _lap(pts: np.ndarray, wait: np.ndarray, order: list, speed: float) -> tuple:
    """(times, positions) of the corners of one lap through ``pts[order]``, walked at
    ``speed`` and standing ``wait[i]`` at each waypoint but the lap's last (the next lap's
    first wait is at its start); positions are linear in time between them."""
    times, knots = [0.0], [pts[order[0]]]
    for k, i in enumerate(order):
        step = float(np.hypot(*(pts[i] - knots[-1]))) / speed
        if step > 0.0:
            times.append(times[-1] + step)
            knots.append(pts[i])
        if k < len(order) - 1 and wait[i] > 0.0:
            times.append(times[-1] + float(wait[i]))
            knots.append(pts[i])
    return np.asarray(times), np.asarray(knots)


@dataclass
class World:
    """A loaded world file. Poses and polygons are in the map frame (metres, radians)."""

    path: str
    name: str
    map: GridMap                 # what the robot is given
    map_path: str
    truth_map: GridMap           # the real static world (the map itself unless given)
    truth_map_path: str
    start: tuple                 # (x, y, yaw)
    area: np.ndarray             # (N, 2) coverage polygon
    obstacles: list = field(default_factory=list)   # Box | Cylinder, not in the map
    actors: list = field(default_factory=list)      # Actor
    terrain: Terrain | None = None                  # the ground's shape; None: flat z = 0


def _load_grid(r: FieldReader, doc: dict, key: str, required: bool):
    rel = r.get(doc, key, key, None, required)
    if rel is None:
        return None, None
    path = r.resolve(r.string(rel, key))
    try:
        return load_map(path), path
    except MapFormatError as exc:
        r.fail(key, f"names a map that cannot be loaded: {exc}")


def _obstacle(r: FieldReader, d, name: str):
    if not isinstance(d, dict):
        r.fail(name, f"must be a mapping, got {d!r}")
    kind = r.string(r.get(d, "type", name + ".type"), name + ".type", OBSTACLE_TYPES)
    x = r.number(r.get(d, "x", name + ".x"), name + ".x")
    y = r.number(r.get(d, "y", name + ".y"), name + ".y")
    if kind == "box":
        yaw = r.number(r.get(d, "yaw", name + ".yaw", 0.0, False), name + ".yaw")
        size = r.numbers(r.get(d, "size", name + ".size"), name + ".size", 3)
        if min(size) <= 0:
            r.fail(name + ".size", f"must be 3 positive numbers, got {size}")
        return Box(x, y, yaw, tuple(size))
    radius = r.number(r.get(d, "radius", name + ".radius"), name + ".radius", 0.0, lo_open=True)
    height = r.number(r.get(d, "height", name + ".height"), name + ".height", 0.0, lo_open=True)
    return Cylinder(x, y, radius, height)


def _actor(r: FieldReader, d, name: str) -> Actor:
    if not isinstance(d, dict):
        r.fail(name, f"must be a mapping, got {d!r}")
    g = lambda key, default=None, req=True: r.get(d, key, f"{name}.{key}", default, req)  # noqa: E731
    wps = r.points(g("waypoints"), name + ".waypoints", 2)
    if all(np.allclose(p, wps[0]) for p in wps):
        r.fail(name + ".waypoints", "must hold at least two distinct points")
    wait = g("wait", None, False)
    if wait is not None:
        wait = r.numbers(wait, name + ".wait", len(wps))
        if min(wait) < 0.0:
            r.fail(name + ".wait", f"must be seconds >= 0, one per waypoint, got {wait}")
    return Actor(
        type=r.string(g("type", "person", False), name + ".type", ACTOR_TYPES),
        radius=r.number(g("radius", 0.3, False), name + ".radius", 0.0, lo_open=True),
        height=r.number(g("height", 1.8, False), name + ".height", 0.0, lo_open=True),
        speed=r.number(g("speed", 1.0, False), name + ".speed", 0.0),
        loop=r.boolean(g("loop", True, False), name + ".loop"),
        start_time=r.number(g("start_time", 0.0, False), name + ".start_time", 0.0),
        waypoints=np.asarray(wps), wait=wait, once=r.boolean(g("once", False, False), name + ".once"))


def _list(r: FieldReader, doc: dict, key: str, name: str | None = None) -> list:
    name = name or key
    items = r.get(doc, key, name, [], required=False)
    if not isinstance(items, list):
        r.fail(name, f"must be a list, got {items!r}")
    return items


def _only_known(r: FieldReader, d: dict, name: str, known) -> None:
    """A terrain mapping with a key it does not know is refused: a misspelt field
    would otherwise leave the ground silently flat."""
    for key in d:
        if key not in known:
            r.fail(f"{name}.{key}", f"is not a field of {name} (known: {', '.join(known)})")


def _read_heightmap_file(r: FieldReader, path: str, name: str) -> np.ndarray:
    """The raw values (rows top first, as map images): a 16-bit PNG or a 2-D .npy."""
    if not os.path.isfile(path):
        r.fail(name, f"names a missing file {path}")
    if path.lower().endswith(".npy"):
        try:
            raw = np.load(path, allow_pickle=False)
        except (ValueError, OSError) as exc:
            r.fail(name, f"cannot be read as .npy: {exc}")
        if raw.ndim != 2 or raw.size == 0 or raw.dtype.kind not in "iuf":
            r.fail(name, f"must hold a 2-D numeric array, got {raw.dtype} of shape {raw.shape}")
        if not np.isfinite(raw).all():
            r.fail(name, "holds non-finite heights")
        return raw.astype(float)
    if not path.lower().endswith(".png"):
        r.fail(name, f"must be a .png or .npy file, got {os.path.basename(path)}")
    import cv2
    raw = cv2.imread(path, cv2.IMREAD_UNCHANGED)
    if raw is None or raw.ndim != 2 or raw.dtype != np.uint16:
        got = "nothing decodable" if raw is None else f"{raw.dtype} with shape {raw.shape}"
        r.fail(name, f"must be a single-channel 16-bit PNG, got {got}")
    return raw.astype(float)


def _heightmap(r: FieldReader, d, name: str) -> HeightGrid:
    if not isinstance(d, dict):
        r.fail(name, f"must be a mapping, got {d!r}")
    _only_known(r, d, name, HEIGHTMAP_FIELDS)
    g = lambda key, default=None, req=True: r.get(d, key, f"{name}.{key}", default, req)  # noqa: E731
    raw = _read_heightmap_file(r, r.resolve(r.string(g("file"), name + ".file")), name + ".file")
    res = r.number(g("resolution"), name + ".resolution", 0.0, lo_open=True)
    origin = r.numbers(g("origin", [0.0, 0.0], False), name + ".origin", 2)
    scale = r.number(g("height_scale", 1.0, False), name + ".height_scale", 0.0, lo_open=True)
    offset = r.number(g("z_offset", 0.0, False), name + ".z_offset")
    return HeightGrid(np.flipud(raw) * scale + offset, res, tuple(origin))


def _shape(r: FieldReader, d, name: str):
    if not isinstance(d, dict):
        r.fail(name, f"must be a mapping, got {d!r}")
    kind = r.string(r.get(d, "type", name + ".type"), name + ".type", tuple(SHAPE_FIELDS))
    required, optional = SHAPE_FIELDS[kind]
    _only_known(r, d, name, ("type",) + required + optional)

    def num(key, lo=None, hi=None, lo_open=False, default=None):
        value = r.get(d, key, f"{name}.{key}", default, key in required)
        return r.number(value, f"{name}.{key}", lo, hi, lo_open=lo_open)
    if kind == "berm":
        pts = np.asarray(r.points(r.get(d, "points", name + ".points"), name + ".points", 2))
        if np.hypot(*np.diff(pts, axis=0).T).max() <= 0.0:
            r.fail(name + ".points", "must hold at least two distinct points")
        return Berm(pts, num("height", 0.0, lo_open=True), num("width", 0.0, lo_open=True))
    x, y, yaw = num("x"), num("y"), num("yaw")
    if kind == "plane":
        slope = num("slope_deg", -89.0, 89.0)
        return Plane(x, y, yaw, slope, num("z", default=0.0))
    if kind == "ramp":
        return Ramp(x, y, yaw, num("length", 0.0, lo_open=True), num("rise"))
    return Crest(x, y, yaw, num("drop", 0.0, lo_open=True), num("face_deg", 0.0, 90.0, lo_open=True,
                                                                  default=90.0))


def _terrain(r: FieldReader, doc: dict) -> Terrain | None:
    d = r.get(doc, "terrain", "terrain", None, required=False)
    if d is None:
        return None
    if not isinstance(d, dict):
        r.fail("terrain", f"must be a mapping, got {d!r}")
    _only_known(r, d, "terrain", ("heightmap", "shapes"))
    hm = d.get("heightmap")
    shapes = _list(r, d, "shapes", "terrain.shapes")
    if hm is None and not shapes:
        r.fail("terrain", "must give a heightmap or at least one shape")
    return Terrain(heightmap=None if hm is None else _heightmap(r, hm, "terrain.heightmap"),
                   shapes=[_shape(r, s, f"terrain.shapes[{i}]") for i, s in enumerate(shapes)])


def _check_start(r: FieldReader, world: World, footprint) -> None:
    x, y, _ = world.start
    for grid, key in ((world.map, "map"), (world.truth_map, "truth_map")):
        ix, iy = grid.world_to_cell(x, y)
        if not grid.in_bounds(ix, iy):
            r.fail("robot.start", f"({x}, {y}) lies outside the {key}")
    from coverage_nav.sim.collision import CollisionChecker  # the sim's own test, no twin
    fp = footprint if footprint is not None else \
        [[0.01, 0.01], [-0.01, 0.01], [-0.01, -0.01], [0.01, -0.01]]
    what = CollisionChecker(world.truth_map, fp, world.obstacles).check(world.start)
    if what is not None:
        r.fail("robot.start", f"{list(world.start)} puts the robot inside {what}")


def load_world(path: str, footprint=None) -> World:
    """Load and check a world file.

    Args:
        path: the ``.world.yaml`` file; map paths in it are relative to its folder.
        footprint: optional (N, 2) robot polygon; when given, the start pose must leave
            the whole footprint free (otherwise only the start point is checked).
    Raises:
        WorldFormatError naming the file and the field.
    """
    r = FieldReader(os.path.normpath(path), WorldFormatError)
    doc = r.load()
    grid, map_path = _load_grid(r, doc, "map", True)
    truth, truth_path = _load_grid(r, doc, "truth_map", False)
    robot = r.get(doc, "robot", "robot")
    start = r.numbers(r.get(robot, "start", "robot.start"), "robot.start", 3)
    area = r.points(r.get(doc, "area", "area"), "area")
    try:
        area = validate_polygon(area, "area")
    except PolygonError as exc:
        r.fail("area", str(exc).split(": ", 1)[-1])
    x0, x1, y0, y1 = grid.extent
    if area[:, 0].min() < x0 or area[:, 0].max() > x1 or area[:, 1].min() < y0 or area[:, 1].max() > y1:
        r.fail("area", f"reaches outside the map ([{x0}, {x1}] x [{y0}, {y1}] m)")
    name = os.path.basename(path)
    world = World(
        path=os.path.abspath(path), name=name[:-len(".world.yaml")] if name.endswith(".world.yaml")
        else os.path.splitext(name)[0],
        map=grid, map_path=map_path, truth_map=truth if truth is not None else grid,
        truth_map_path=truth_path or map_path, start=(start[0], start[1], math.remainder(start[2], 2 * math.pi)),
        area=area,
        obstacles=[_obstacle(r, o, f"obstacles[{i}]") for i, o in enumerate(_list(r, doc, "obstacles"))],
        actors=[_actor(r, a, f"actors[{i}]") for i, a in enumerate(_list(r, doc, "actors"))],
        terrain=_terrain(r, doc))
    _check_start(r, world, footprint)
    return world
