"""The localization watch (coordinator.localization): a mission stops when the localizer's
estimate spreads beyond its bounds for lost_time, not on one bad estimate; bad input
(NaN covariance, a typo in the config) is named."""
import math
import os

import numpy as np
import pytest
import yaml

from coverage_nav.coordinator.localization import LocalizationWatch, LocalizationWatchConfig, spread

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))


def cov(sx, sy, syaw, rho=0.0):
    c = np.zeros((6, 6))
    c[0, 0], c[1, 1], c[5, 5] = sx * sx, sy * sy, syaw * syaw
    c[0, 1] = c[1, 0] = rho * sx * sy
    return c.ravel().tolist()


def test_spread_is_the_worst_direction_and_yaw():
    pos, yaw = spread(cov(0.1, 0.2, 0.05))
    assert pos == pytest.approx(0.2) and yaw == pytest.approx(0.05)
    # Correlated x and y: the long axis of the ellipse, longer than either std alone.
    pos, _ = spread(cov(0.3, 0.3, 0.0, rho=0.9))
    assert pos == pytest.approx(0.3 * math.sqrt(1.9), rel=1e-6)
    assert spread([math.nan] * 36) == (math.inf, math.inf)


def test_lost_only_after_lost_time_above_a_bound_and_reset_by_a_good_estimate():
    w = LocalizationWatch(LocalizationWatchConfig(max_position_std=0.5, max_yaw_std=0.35, lost_time=3.0))
    w.update(cov(0.1, 0.1, 0.05), 0.0)
    assert w.lost(10.0) is None
    w.update(cov(0.8, 0.1, 0.05), 10.0)
    assert w.lost(12.9) is None, "one spread estimate is not yet lost"
    w.update(cov(0.9, 0.2, 0.05), 11.0)
    reason = w.lost(13.1)
    assert reason and "localization lost" in reason and "0.90 m" in reason and "3.1 s" in reason
    w.update(cov(0.1, 0.1, 0.05), 14.0)
    assert w.lost(30.0) is None, "a converged estimate again clears it"
    w.update(cov(0.1, 0.1, 0.5), 31.0)
    assert w.lost(33.0) is None and "0.50 rad" in w.lost(34.5)
    w.update([math.nan] * 36, 40.0)
    assert w.lost(43.5) is not None, "a NaN covariance is no estimate"


def test_config_section_is_the_declared_defaults_and_refuses_bad_values():
    from dataclasses import asdict
    with open(os.path.join(ROOT, "config", "coordinator.yaml")) as f:
        doc = yaml.safe_load(f)["localization_watch"]
    assert doc == asdict(LocalizationWatchConfig())
    with pytest.raises(ValueError, match="max_position_sdt"):
        LocalizationWatchConfig.from_dict({"max_position_sdt": 1.0})
    with pytest.raises(ValueError, match="lost_time"):
        LocalizationWatchConfig.from_dict({"lost_time": -1})
