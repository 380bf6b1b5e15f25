"""Grid helpers shared by the six coverage planners.

Every planner starts with ``prepare(problem)`` and ends with ``finish.finish_plan(...)``
(planners/finish.py: gap filling, wall passes, connection, yaw); what lies between is the
algorithm. Pixel coordinates are ``(row, col) = (iy, ix)`` of
``GridMap.data`` (row 0 is the lowest y, so the pixel frame (col, row) is right-handed like
the map frame and angles mean the same in both).

Helpers:
    prepare(problem) -> PreparedArea
        validates the area polygon, builds the masks (target, configuration space,
        reachable component, coverable cells), moves a start that lies in an obstacle to
        the nearest reachable cell (warning in ``prep.warnings``).
    PreparedArea.to_world(rc) / to_pixel(xy)
        pixel <-> map-frame conversions.
    snap_to_reachable(prep, rc)
        float pixel points -> nearest reachable pixels.
    disc_kernel(radius_px)
        the uint8 disc that ``coverage.stamp`` draws at a pixel centre.
    covered_mask(prep, poses) / uncovered_mask(prep, poses)
        what a pose sequence covers (disc stamps, as the metrics count it) / leaves.
    dominant_direction(mask) and RotatedFrame(mask, angle)
        main edge direction of an area, and a rotation of the masks that makes it the
        x axis (for sweep-line planners), with point transforms both ways.
    line_of_sight(mask, a, b) / segment_free(prep, a, b)
        straight segment inside a mask.
    geodesic_distance(prep, sources) / shortest_path(prep, a, b)
        distances and paths on the reachable configuration space (skimage MCP_Geometric).
    WorkingGrid(prep, cell_px)
        coarse cells of side ~ sqrt(2)*r_c: a pose per cell, the cell graph and its
        all-pairs geodesic distances (scipy csgraph), used for TSP orderings.
    finish.fill_gaps(prep, rc_seq)
        greedy extra poses for coverable pixels a sequence misses (largest pieces first,
        up to the ``fill_goal`` fraction), inserted where they lengthen the tour least.
    finish.boundary_poses(prep, spacing_px)
        wall-hugging poses along each outline of the reachable space.
    pairwise_geodesic(prep, pts, neighbour_px)
        (N, N) geodesic distance matrix between reachable points.
    finish.connect(prep, rc_seq)
        via points so that consecutive poses are joined by straight collision-free segments.
    finish.assign_yaw(xy)
        heading of each pose towards the next one.
    finish.finish_plan(prep, rc_seq, algorithm, t0, diagnostics)
        gap filling, connection, yaw, timing -> CoveragePlan.
"""
from __future__ import annotations

import functools
import math
from dataclasses import dataclass, field

import cv2
import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import dijkstra
from skimage.graph import MCP_Geometric

from coverage_nav.coverage import CoverageFootprint, stamp
from coverage_nav.gridmap import GridMap
from coverage_nav.geometry import PolygonError, rasterize_polygon, validate_polygon
from coverage_nav.planners import sizing
from coverage_nav.planners.masks import NearestPixel, clearance, disc_dilate
from coverage_nav.planners.base import CoverageProblem, PlanningError

# --- parameter defaults (problem.params keys) --------------------------------------
KEEP_INSIDE_AREA = True   # poses and transits stay inside the polygon (virtual walls)
FILL_GAPS = True          # add poses for coverable pixels the algorithm missed
CONNECT = True            # insert via points so straight segments avoid obstacles
FINISH = "gaps"           # "gaps": our gap-filling finish on top; "none": the algorithm's plan
FINISHES = ("none", "gaps")
FILL_GOAL = 0.999         # fraction of coverable pixels the gap-filling finish aims at
POSE_SPACING = 0.0        # × r_c: least step a pose is kept at when dropping it loses nothing
FILL_MIN_GAIN = 0.01      # a gap pose must cover this fraction of a disc's cells
MAX_GAP_POSES = 2000      # safety bound on fill_gaps iterations


@dataclass
class PreparedArea:
    """A CoverageProblem turned into masks (all bool (H, W) arrays unless noted).

    Attributes:
        problem, grid: the input.
        area_region: cells inside the area polygon (all cells when no polygon).
        target: free cells of the area (∩ the problem's target mask) = what counts.
        cspace: cells where the robot disc (robot_radius) fits, inside the area when
            ``keep_inside_area``.
        reachable: the 8-connected component of ``cspace`` that holds the start.
        coverable: target cells that a disc of coverage_radius at some reachable cell covers.
        useful (property): reachable cells whose disc covers some coverable cell: where a
            pose can do any good; all of ``reachable`` unless the problem has a target.
        start_rc: (row, col) start cell (moved into ``reachable`` if needed).
        start_yaw: rad.
        rc_px, robot_px: coverage and robot radius in pixels.
        warnings: human-readable notes (moved start, unreachable parts, ...).
    """

    problem: CoverageProblem
    grid: object
    area_region: np.ndarray
    target: np.ndarray
    cspace: np.ndarray
    reachable: np.ndarray
    coverable: np.ndarray
    start_rc: tuple
    start_yaw: float
    rc_px: float
    robot_px: float
    warnings: list = field(default_factory=list)
    _nearest: object = field(default=None, repr=False)
    _mcp: object = field(default=None, repr=False)
    _useful: object = field(default=None, repr=False)
    _clearance: object = field(default=None, repr=False)
    _clear_bound: object = field(default=None, repr=False)
    _free_dist: object = field(default=None, repr=False)
    finish_cost: dict = field(default_factory=lambda: {"time_s": 0.0, "poses": 0})

    @property
    def finish(self) -> str:
        """``gaps`` (our gap-filling finish on top of the algorithm) or ``none``."""
        return self.param("finish", FINISH)

    @property
    def clear_bound(self) -> np.ndarray:
        """A lower bound (px) of ``clearance`` from the configuration space's own distance
        transform (no new one): a pixel q nearer to reachable p than dist(p) - robot_px
        has dist(q) > robot_px (distances are 1-Lipschitz), so it is in the same piece of
        the configuration space. Good for the segment tests, which need no more."""
        if self._clear_bound is None:
            dist, r0 = self._free_dist
            self._clear_bound = np.where(self.reachable, np.maximum(dist - r0, 0.0), 0.0)
        return self._clear_bound

    @property
    def clearance(self) -> np.ndarray:
        """Distance (px) from each cell to the nearest cell outside ``reachable`` (once)."""
        if self._clearance is None:
            self._clearance = clearance(self.reachable)
        return self._clearance

    @property
    def useful(self) -> np.ndarray:
        if self._useful is None:
            if self.problem.target is None:
                self._useful = self.reachable
            else:       # a re-plan: poses only where their disc reaches what is left
                self._useful = self.reachable & disc_dilate(self.coverable, disc_kernel(self.rc_px))
        return self._useful

    @property
    def resolution(self) -> float:
        return self.grid.resolution

    def nearest_reachable(self, rc) -> tuple:
        """((N, 2) nearest reachable pixels, (N,) distances px) of (N, 2) pixels in the map."""
        if self._nearest is None:
            self._nearest = NearestPixel(self.reachable)
        return self._nearest.query(rc)

    def param(self, name: str, default):
        return self.problem.params.get(name, default)

    def to_world(self, rc) -> np.ndarray:
        """(N, 2) pixel (row, col) -> (N, 2) map-frame (x, y) of the cell centres."""
        rc = np.asarray(rc, dtype=float).reshape(-1, 2)
        x, y = self.grid.cell_to_world(rc[:, 1], rc[:, 0])
        return np.c_[x, y]

    def to_pixel(self, xy) -> np.ndarray:
        """(N, 2) map-frame (x, y) -> (N, 2) int pixel (row, col)."""
        xy = np.asarray(xy, dtype=float).reshape(-1, 2)
        ix, iy = self.grid.world_to_cell(xy[:, 0], xy[:, 1])
        return np.c_[iy, ix]


@functools.lru_cache(maxsize=16)
def disc_kernel(radius_px: float) -> np.ndarray:
    """uint8 (2k+1)^2 disc exactly as ``coverage.stamp`` draws it at a pixel centre.

    Drawn by ``stamp`` itself on a roomy canvas: OpenCV's fixed-point circle differs
    when it touches the image border, and the masks must agree with the metrics."""
    k = int(math.ceil(radius_px)) + 1
    size = 2 * k + 1 + 64
    canvas = np.zeros((size, size), np.uint8)
    grid = GridMap(np.zeros((size, size), np.int8), 1.0)
    stamp(canvas, grid, CoverageFootprint(radius=float(radius_px)), size // 2 + 0.5, size // 2 + 0.5)
    c = size // 2
    ker = canvas[c - k:c + k + 1, c - k:c + k + 1].copy()
    ker.setflags(write=False)       # cached: shared by every caller
    return ker


def _area_region(problem: CoverageProblem) -> np.ndarray:
    grid = problem.grid
    if problem.area is None or len(problem.area) == 0:
        if problem.area is not None:
            raise PlanningError("area: empty polygon (give None to cover all free space)")
        return np.ones(grid.data.shape, bool)
    try:
        pts = validate_polygon(problem.area, "area")
    except PolygonError as exc:
        raise PlanningError(str(exc)) from None
    region = rasterize_polygon(grid, pts)
    if not region.any():
        xmin, xmax, ymin, ymax = grid.extent
        raise PlanningError(f"area: polygon lies outside the map (map spans x {xmin:.2f}..{xmax:.2f}, "
                            f"y {ymin:.2f}..{ymax:.2f} m) or is thinner than one cell")
    return region


def _cspace(free: np.ndarray, robot_px: float) -> tuple:
    """(cells whose centre is at least robot_px from every blocked cell's edge, the
    distance (px) of each cell centre to the nearest blocked one)."""
    padded = np.pad(free.astype(np.uint8), 1)   # outside the map counts as blocked
    dist = cv2.distanceTransform(padded, cv2.DIST_L2, cv2.DIST_MASK_PRECISE)[1:-1, 1:-1]
    # distance is centre to centre; a blocked cell's edge is half a cell closer
    return free & (dist >= robot_px + 0.5), dist


def _nearest_true(mask: np.ndarray, rc) -> tuple:
    near, _ = NearestPixel(mask).query([rc])
    return int(near[0, 0]), int(near[0, 1])


def _start_cell(problem, cspace, warnings) -> tuple:
    grid = problem.grid
    ix, iy = grid.world_to_cell(problem.start[0], problem.start[1])
    rc = (int(iy), int(ix))
    inside = bool(grid.in_bounds(ix, iy))
    if inside and cspace[rc]:
        return rc
    clipped = (min(max(rc[0], 0), grid.height - 1), min(max(rc[1], 0), grid.width - 1))
    new = _nearest_true(cspace, clipped)
    if not inside:
        why = "outside the map"
    elif not grid.free_mask()[rc]:
        why = "inside an obstacle"
    else:
        why = "too close to an obstacle or outside the area"
    x, y = grid.cell_to_world(new[1], new[0])
    dist = math.hypot(x - problem.start[0], y - problem.start[1])
    warnings.append(f"start ({problem.start[0]:.2f}, {problem.start[1]:.2f}) is {why}; "
                    f"planning from the nearest free start ({float(x):.2f}, {float(y):.2f}), "
                    f"{dist:.2f} m away")
    return new


def coverable_from(reachable: np.ndarray, target: np.ndarray, rc_px: float) -> np.ndarray:
    """Target cells that a coverage disc at some reachable cell centre covers."""
    # stamp's disc is not exactly symmetric (fixed-point rounding): pixel q is covered
    # from p when q - p lies in the kernel, so dilate with the reflected kernel
    return target & disc_dilate(reachable, disc_kernel(rc_px)[::-1, ::-1])


def check_finish_params(params: dict) -> None:
    """PlanningError naming the parameter for a bad ``finish``, ``fill_goal`` or
    ``pose_spacing`` (the parameters every planner's finishing reads)."""
    mode = params.get("finish", FINISH)
    if mode not in FINISHES:
        raise PlanningError(f"finish: expected one of {', '.join(FINISHES)}, got {mode!r}")
    for name, low, high, default in (("fill_goal", 0.0, 1.0, FILL_GOAL),
                                     ("pose_spacing", 0.0, math.inf, POSE_SPACING)):
        value = params.get(name, default)
        ok = isinstance(value, (int, float)) and not isinstance(value, bool)
        if not ok or not (low <= value <= high) or not math.isfinite(value):
            span = f"in [{low:g}, {high:g}]" if math.isfinite(high) else f">= {low:g} and finite"
            raise PlanningError(f"{name}: expected a number {span}, got {value!r}")


def prepare(problem: CoverageProblem) -> PreparedArea:
    """Validate a problem and build its masks; raises PlanningError with a clear message."""
    grid = problem.grid
    sizing.check_problem(problem)   # before any mask: a too-big request is refused, not run
    check_finish_params(problem.params)
    region = _area_region(problem)
    free = grid.free_mask()
    target = region & free
    if problem.target is not None:
        tmask = np.asarray(problem.target, dtype=bool)
        if tmask.shape != free.shape:
            raise PlanningError(f"target: shape {tmask.shape} differs from the map's {free.shape}")
        target &= tmask
    if not target.any():
        raise PlanningError("area: contains no free cell to cover")
    robot_px = problem.robot_radius / grid.resolution
    rc_px = problem.coverage_radius / grid.resolution
    keep_inside = problem.params.get("keep_inside_area", KEEP_INSIDE_AREA)
    cspace, free_dist = _cspace(free & region if keep_inside else free, robot_px)
    if not cspace.any():
        raise PlanningError(f"area: no collision-free pose for a robot of radius "
                            f"{problem.robot_radius:.2f} m (the free space is too narrow)")
    warnings = []
    start_rc = _start_cell(problem, cspace, warnings)
    n_parts, labels = cv2.connectedComponents(cspace.astype(np.uint8), connectivity=8)
    n_parts -= 1                    # label 0 is the background
    reachable = labels == labels[start_rc] if n_parts > 1 else cspace
    coverable = coverable_from(reachable, target, rc_px)
    if not coverable.any():
        raise PlanningError("area: no target cell can be covered from the start's free space")
    # the free space the start cannot reach, only when there is some (one dilation less)
    lost = (int((coverable_from(cspace & ~reachable, target, rc_px) & ~coverable).sum())
            if n_parts > 1 else 0)
    if lost:
        warnings.append(f"{lost} target cells are coverable only from free space that the "
                        f"start cannot reach; they are left out")
    prep = PreparedArea(problem, grid, region, target, cspace, reachable, coverable, start_rc,
                        float(problem.start[2]) if len(problem.start) > 2 else 0.0,
                        rc_px, robot_px, warnings)
    prep._free_dist = (free_dist, robot_px + 0.5)
    return prep


def snap_to_reachable(prep: PreparedArea, rc) -> np.ndarray:
    """Round (N, 2) float pixel points, clip them to the map and move those outside
    ``reachable`` to the nearest reachable pixel (rotations and rounding push border
    points out)."""
    rc = np.rint(np.asarray(rc, float)).astype(int).reshape(-1, 2)
    h, w = prep.reachable.shape
    rc[:, 0] = rc[:, 0].clip(0, h - 1)
    rc[:, 1] = rc[:, 1].clip(0, w - 1)
    return prep.nearest_reachable(rc)[0]


# --- coverage of a pose sequence -----------------------------------------------------

def covered_mask(prep: PreparedArea, rc_seq) -> np.ndarray:
    """Bool mask of what discs of coverage_radius at the (row, col) poses cover: the stamp
    kernel OR-ed in place (what ``coverage.stamp`` draws away from the map border, without
    a cv2 call each)."""
    ker = disc_kernel(prep.rc_px).astype(bool)
    k = ker.shape[0] // 2
    mask = np.zeros(prep.target.shape, bool)
    h, w = mask.shape
    for r, c in np.reshape(np.asarray(rc_seq, int), (-1, 2)):
        r0, r1, c0, c1 = max(r - k, 0), min(r + k + 1, h), max(c - k, 0), min(c + k + 1, w)
        mask[r0:r1, c0:c1] |= ker[r0 - r + k:r1 - r + k, c0 - c + k:c1 - c + k]
    return mask


def uncovered_mask(prep: PreparedArea, rc_seq) -> np.ndarray:
    return prep.coverable & ~covered_mask(prep, rc_seq)


# --- dominant direction and rotation -------------------------------------------------

def dominant_direction(mask: np.ndarray) -> float:
    """Main edge direction of a region (rad, in [0, pi)), from a length-weighted histogram
    of its outline's edge directions modulo 90°; of the two perpendicular candidates the
    one along which the region is longer is returned (fewer, longer lanes)."""
    contours, _ = cv2.findContours(mask.astype(np.uint8), cv2.RETR_LIST, cv2.CHAIN_APPROX_SIMPLE)
    hist = np.zeros(90)
    for c in contours:
        poly = cv2.approxPolyDP(c, 2.0, True).reshape(-1, 2).astype(float)
        d = np.roll(poly, -1, axis=0) - poly
        length = np.hypot(d[:, 0], d[:, 1])
        ang = np.degrees(np.arctan2(d[:, 1], d[:, 0])) % 90.0
        np.add.at(hist, np.round(ang).astype(int) % 90, length)
    # smooth circularly so that 89° and 1° vote together
    hist = hist + 0.5 * (np.roll(hist, 1) + np.roll(hist, -1))
    base = math.radians(float(np.argmax(hist)))
    rr, cc = np.nonzero(mask)
    pts = np.c_[cc, rr].astype(float)

    def extent(a):
        proj = pts @ np.array([math.cos(a), math.sin(a)])
        return proj.max() - proj.min() if len(proj) else 0.0
    return base if extent(base) >= extent(base + math.pi / 2) else base + math.pi / 2


class RotatedFrame:
    """Rotates masks by -angle (about the image centre, canvas enlarged) so that the
    direction ``angle`` becomes the +col axis; points map both ways as (row, col)."""

    def __init__(self, shape, angle: float):
        h, w = shape
        c, s = abs(math.cos(angle)), abs(math.sin(angle))
        self.shape = (int(math.ceil(h * c + w * s)) + 2, int(math.ceil(w * c + h * s)) + 2)
        rot = cv2.getRotationMatrix2D(((w - 1) / 2, (h - 1) / 2), math.degrees(angle), 1.0)
        # cv2 angles are counter-clockwise for a y-down image; our rows grow upwards,
        # so this matrix turns the +col axis *to* -angle, which is what we want
        rot[0, 2] += (self.shape[1] - w) / 2
        rot[1, 2] += (self.shape[0] - h) / 2
        self.M = rot
        self.Minv = cv2.invertAffineTransform(rot)
        self.src_shape = (h, w)

    def mask(self, mask: np.ndarray) -> np.ndarray:
        out = cv2.warpAffine(mask.astype(np.uint8), self.M, (self.shape[1], self.shape[0]),
                             flags=cv2.INTER_NEAREST)
        return out.astype(bool)

    @staticmethod
    def _apply(M, rc):
        rc = np.asarray(rc, dtype=float).reshape(-1, 2)
        xy = rc[:, ::-1] @ M[:, :2].T + M[:, 2]
        return xy[:, ::-1]

    def to_rotated(self, rc) -> np.ndarray:
        return self._apply(self.M, rc)

    def from_rotated(self, rc) -> np.ndarray:
        return self._apply(self.Minv, rc)


# --- straight segments, geodesics --------------------------------------------------------

def line_of_sight(mask: np.ndarray, a, b) -> bool:
    """True when every cell on the straight segment a -> b ((row, col)) is in mask."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    n = int(math.ceil(2 * np.abs(b - a).max())) + 1
    t = np.linspace(0.0, 1.0, n + 1)[:, None]
    pts = np.rint(a + t * (b - a)).astype(int)
    h, w = mask.shape
    if (pts < 0).any() or (pts[:, 0] >= h).any() or (pts[:, 1] >= w).any():
        return False
    return bool(mask[pts[:, 0], pts[:, 1]].all())


def segment_free(prep: PreparedArea, a, b) -> bool:
    return line_of_sight(prep.reachable, a, b)


def _mcp(prep: PreparedArea) -> MCP_Geometric:
    """The MCP graph of ``reachable``, built once per prepared area (find_costs resets it)."""
    if prep._mcp is None:
        prep._mcp = MCP_Geometric(np.where(prep.reachable, 1.0, np.inf), fully_connected=True)
    return prep._mcp


def geodesic_distance(prep: PreparedArea, sources) -> np.ndarray:
    """Distance (pixels, 8-connected geometric) from the nearest source to every reachable
    cell; inf elsewhere. ``sources``: (N, 2) (row, col) reachable cells."""
    mcp = _mcp(prep)
    dist, _ = mcp.find_costs([tuple(int(v) for v in s) for s in np.reshape(sources, (-1, 2))])
    return dist


def shortest_path(prep: PreparedArea, a, b) -> np.ndarray:
    """(K, 2) (row, col) cells of a shortest 8-connected path a -> b inside ``reachable``
    (raises PlanningError when b cannot be reached)."""
    a, b = tuple(int(v) for v in a), tuple(int(v) for v in b)
    mcp = _mcp(prep)
    dist, _ = mcp.find_costs([a], [b], find_all_ends=True)
    if not np.isfinite(dist[b]):
        raise PlanningError(f"no collision-free path between cells {a} and {b}")
    return np.asarray(mcp.traceback(b))


def simplify_path(mask: np.ndarray, path: np.ndarray) -> np.ndarray:
    """Keep the fewest path cells such that consecutive kept cells see each other."""
    keep, i = [0], 0
    while i < len(path) - 1:
        j = len(path) - 1
        while j > i + 1 and not line_of_sight(mask, path[i], path[j]):
            j = (i + j) // 2 if j - i > 8 else j - 1
        keep.append(j)
        i = j
    return path[keep]


# --- coarse working grid -----------------------------------------------------------------

class WorkingGrid:
    """Square cells of ``cell_px`` pixels (default floor(sqrt(2)*(r_c - 1 px)), so that the
    drawn disc at a cell's centre covers the whole cell). Each cell with coverable pixels gets one pose:
    the reachable pixel nearest its centre (within the cell or its ring).

    Attributes:
        cell_px: side in pixels.
        poses: (N, 2) (row, col) pose pixel of each used cell.
        cells: (N, 2) (cell_row, cell_col) index of each used cell.
        dist: (N, N) geodesic distances (pixels) between the poses.
    """

    def __init__(self, prep: PreparedArea, cell_px: int | None = None):
        self.prep = prep
        self.cell_px = int(cell_px or self.default_cell_px(prep))
        self.cells, self.poses = self._place()
        self._dist = None

    @staticmethod
    def default_cell_px(prep: PreparedArea) -> int:
        return max(1, math.floor(math.sqrt(2.0) * (prep.rc_px - 1.0)))

    @property
    def dist(self) -> np.ndarray:
        """(N, N) geodesic distances (pixels) between the poses, computed on first use."""
        if self._dist is None:
            self._dist = pairwise_geodesic(self.prep, self.poses, 1.5 * self.cell_px + 1)
        return self._dist

    def _place(self):
        s, h, w = self.cell_px, *self.prep.target.shape
        pad, has = used_blocks(self.prep.coverable, s)
        cells = np.argwhere(has).reshape(-1, 2)
        centres = np.minimum(cells * s + s // 2, (h - 1, w - 1))
        poses, dist = self.prep.nearest_reachable(centres)
        # far away: the cell is fringe only; snap its middle coverable pixel instead
        for k in np.nonzero(dist > self.prep.rc_px + s)[0]:
            (cy, cx) = cells[k]
            rr, cc = np.nonzero(pad[cy * s:(cy + 1) * s, cx * s:(cx + 1) * s])
            mid = (int(rr[len(rr) // 2] + cy * s), int(cc[len(cc) // 2] + cx * s))
            poses[k] = self.prep.nearest_reachable([mid])[0][0]
        return cells, poses.astype(int).reshape(-1, 2)


def used_blocks(mask: np.ndarray, s: int) -> tuple:
    """(``mask`` zero-padded to whole s x s blocks, bool grid of the blocks holding a cell)."""
    h, w = mask.shape
    ny, nx = -(-h // s), -(-w // s)
    pad = np.zeros((ny * s, nx * s), bool)
    pad[:h, :w] = mask
    return pad, pad.reshape(ny, s, nx, s).any(axis=(1, 3))


def pairwise_geodesic(prep: PreparedArea, pts, neighbour_px: float) -> np.ndarray:
    """(N, N) geodesic distances (pixels) between reachable points: a graph whose edges
    join points closer than ``neighbour_px`` that see each other, shortest paths by
    Dijkstra; pieces of the graph left apart are joined by exact MCP distances."""
    pts = np.asarray(pts, float).reshape(-1, 2)
    n = len(pts)
    if n == 0:
        return np.zeros((0, 0))
    sizing.check_matrix(prep.problem, n, "poses")
    d = np.hypot(*(pts[:, None, :] - pts[None, :, :]).transpose(2, 0, 1))
    ii, jj = np.nonzero(np.triu(d <= neighbour_px, 1))
    ok = [k for k in range(len(ii)) if segment_free(prep, pts[ii[k]], pts[jj[k]])]
    rows, cols, vals = list(ii[ok]), list(jj[ok]), list(d[ii[ok], jj[ok]])
    dist = _graph_dist(n, rows, cols, vals)
    mcp_cache = {}
    while not np.isfinite(dist[0]).all():
        # join the first unreached point by an exact geodesic from point 0's side
        j = int(np.nonzero(~np.isfinite(dist[0]))[0][0])
        if j not in mcp_cache:
            mcp_cache[j] = geodesic_distance(prep, [pts[j].astype(int)])
        gj = mcp_cache[j][pts[:, 0].astype(int), pts[:, 1].astype(int)]
        reached = np.isfinite(dist[0])
        i = int(np.argmin(np.where(reached, gj, np.inf)))
        if not np.isfinite(gj[i]):
            raise PlanningError("working grid: a pose is not connected to the start's free space")
        rows.append(i), cols.append(j), vals.append(float(gj[i]))
        dist = _graph_dist(n, rows, cols, vals)
    return dist


def _graph_dist(n, rows, cols, vals) -> np.ndarray:
    g = coo_matrix((np.asarray(vals, float) + 1e-9, (rows, cols)), shape=(n, n)).tocsr()
    return dijkstra(g, directed=False)
