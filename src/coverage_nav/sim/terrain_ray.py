"""Lidar rays against the terrain's height field, vectorised over every beam.

All rays leave one point, the sensor, so a ray is its world azimuth and the tangent t of
its world elevation. Beams are grouped into the W azimuth bins of the sensor's columns
(a level sensor puts each column in its own bin; a tilted one spreads a column's beams
over neighbouring bins). Per bin the ground is sampled along the bin's azimuth at K
horizontal distances d_k (finer near the sensor), and the tangent of the elevation at
which each sample is seen, a_k = (h(d_k) - z_s) / d_k, is turned into its running maximum
A_k. A ray of tangent t meets the ground first between d_(k-1) and d_k for the first k with
A_k >= t: A is sorted, so one ``searchsorted`` over all bins (rows offset by 4, after an
arctan that maps tangents into (-pi/2, pi/2)) finds every beam's k at once. The crossing
is then solved linearly between the two samples, re-read along the beam's own azimuth
(exact on a plane). A ray whose A never reaches t sees no ground: over a drop-off the
ground beyond the edge lies below every ray that passes over it until the pit's floor.
"""
from __future__ import annotations

import math

import numpy as np

NEAR = 2.0          # m, samples every NEAR_STEP up to here (the steep beams land here)
NEAR_STEP = 0.1     # m, the raster's cell
GROWTH = 0.04       # farther, each step is this fraction of the distance (0.8 m at 20 m)


def sample_distances(max_range: float) -> np.ndarray:
    """Horizontal distances d_k (K,) at which each bin's ground profile is read."""
    near = np.arange(NEAR_STEP, min(NEAR, max_range) + 1e-9, NEAR_STEP)
    n_far = max(0, int(math.ceil(math.log(max(max_range / NEAR, 1.0)) / math.log1p(GROWTH))))
    far = NEAR * (1.0 + GROWTH) ** np.arange(1, n_far + 1)
    return np.r_[near, far[far < max_range], max_range]


def rotation(yaw: float, pitch: float, roll: float) -> np.ndarray:
    """R = Rz(yaw) Ry(pitch) Rx(roll): base_link axes in the map (REP-103)."""
    cy, sy, cp, sp, cr, sr = (math.cos(yaw), math.sin(yaw), math.cos(pitch), math.sin(pitch),
                              math.cos(roll), math.sin(roll))
    return np.array([[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
                     [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
                     [-sp, cp * sr, cp * cr]])


class TerrainCaster:
    """Ground hits of a fan of rays over a terrain.HeightGrid.

    Args:
        grid: terrain.HeightGrid.
        bins: W, the sensor's columns.
        max_range: m, the farthest horizontal distance read.
    """

    def __init__(self, grid, bins: int, max_range: float):
        self.grid = grid
        self.bins = bins
        self.d = sample_distances(max_range)
        self._row_offset = 4.0 * np.arange(bins)[:, None]     # > the arctan's range of pi

    def cast(self, sensor, bin_az: np.ndarray, beam_bin: np.ndarray, beam_az: np.ndarray,
             beam_tan: np.ndarray) -> tuple:
        """Horizontal distance (inf: no ground) and ground slope (rad) of each beam.

        Args:
            sensor: (x, y, z) in the map.
            bin_az: (W,) world azimuth of each bin.
            beam_bin, beam_az, beam_tan: the bin, world azimuth and elevation tangent of
                each beam (any equal shapes).
        """
        sx, sy, sz = sensor
        d, k_max = self.d, self.d.size
        a = (self.grid.height(sx + np.cos(bin_az)[:, None] * d, sy + np.sin(bin_az)[:, None] * d)
             - sz) / d
        key = (np.arctan(np.maximum.accumulate(a, axis=1)) + self._row_offset).ravel()
        query = np.arctan(beam_tan) + 4.0 * beam_bin
        k = np.searchsorted(key, query.ravel()).reshape(beam_bin.shape) - beam_bin * k_max
        hit = k < k_max
        dist = np.full(beam_bin.shape, np.inf)
        slope = np.zeros(beam_bin.shape)
        if not hit.any():
            return dist, slope
        j, kk, t, az = beam_bin[hit], k[hit], beam_tan[hit], beam_az[hit]
        ca, sa = np.cos(az), np.sin(az)
        first = kk == 0                       # the ground rises within the first sample
        lo = np.maximum(kk - 1, 0)
        d_lo, d_hi = d.take(lo), d.take(kk)
        f_lo, f_hi = self._gap(sensor, ca, sa, t, d_lo), self._gap(sensor, ca, sa, t, d_hi)
        # The secant along the beam's own azimuth (exact on a plane, even where the bin's
        # bracket is off by a hair); where it leaves the samples around k, the bin's bracket.
        with np.errstate(divide="ignore", invalid="ignore"):
            dh = d_lo - f_lo * (d_hi - d_lo) / (f_hi - f_lo)
            row = a.ravel()                   # flat takes: cheaper than 2-D fancy indexing
            fb_lo, fb_hi = (row.take(j * k_max + lo) - t) * d_lo, (row.take(j * k_max + kk) - t) * d_hi
            d_bin = d_lo + np.clip(-fb_lo / (fb_hi - fb_lo), 0.0, 1.0) * (d_hi - d_lo)
        near = (dh >= d.take(np.maximum(kk - 2, 0))) & (dh <= d.take(np.minimum(kk + 1, k_max - 1)))
        dh = np.where(first, d[0], np.where(near, dh, d_bin))
        dist[hit] = dh
        _, gx, gy = self.grid.height_and_gradient(sx + dh * ca, sy + dh * sa)
        slope[hit] = np.arctan(np.hypot(gx, gy))
        return dist, slope

    def _gap(self, sensor, ca, sa, t, d):
        """Ground height minus the ray's height at horizontal distance d along the
        azimuth whose cosine and sine are ca, sa."""
        sx, sy, sz = sensor
        return self.grid.height(sx + d * ca, sy + d * sa) - (sz + t * d)
