"""planners.masks: the fast exact dilation and nearest-pixel lookups agree with the
slow whole-map operations they replace."""
import cv2
import numpy as np
import pytest
from scipy import ndimage

from coverage_nav.planners.common import disc_kernel
from coverage_nav.planners.masks import NearestPixel, disc_dilate


def _blobs(seed, shape=(120, 140)):
    rng = np.random.default_rng(seed)
    mask = ndimage.gaussian_filter(rng.random(shape), 4) > 0.52
    mask[rng.integers(0, shape[0], 30), rng.integers(0, shape[1], 30)] = True   # specks
    return mask


@pytest.mark.parametrize("radius", [1.0, 2.5, 6.0, 12.3, 30.0])
@pytest.mark.parametrize("seed", [0, 1])
def test_disc_dilate_equals_cv2_dilate(radius, seed):
    mask = _blobs(seed)
    for ker in (disc_kernel(radius), disc_kernel(radius)[::-1, ::-1].copy()):
        ref = cv2.dilate(mask.astype(np.uint8), ker).astype(bool)
        assert np.array_equal(disc_dilate(mask, ker), ref)


def test_disc_dilate_of_nothing_is_nothing():
    assert not disc_dilate(np.zeros((20, 20), bool), disc_kernel(4.0)).any()


def test_nearest_pixel_distance_is_the_exact_one():
    mask = _blobs(3)
    dist, _ = ndimage.distance_transform_edt(~mask, return_indices=True)
    rng = np.random.default_rng(4)
    pts = np.c_[rng.integers(0, mask.shape[0], 400), rng.integers(0, mask.shape[1], 400)]
    near, d = NearestPixel(mask).query(pts)
    assert mask[near[:, 0], near[:, 1]].all()
    assert np.allclose(d, dist[pts[:, 0], pts[:, 1]])
    assert np.allclose(np.hypot(*(near - pts).T), d)
