"""TickTiming: the mission tree's tick intervals, late ticks counted."""
import pytest

from coverage_nav.coordinator.tick_timing import TickTiming


def test_regular_ticks_are_not_late_and_a_stall_is():
    timing = TickTiming(0.1)
    late = [timing.tick(0.1 * k) for k in range(11)]          # 0.0 .. 1.0 s, every 0.1 s
    assert late == [None] * 11
    assert timing.tick(2.0) == pytest.approx(1.0)             # a 1 s stall
    f = timing.figures()
    assert f["ticks"] == 12 and f["ticks_late"] == 1
    assert f["tick_interval_max_s"] == pytest.approx(1.0)
    assert 0.1 <= f["tick_interval_p99_s"] <= 1.0


def test_no_ticks_no_figures_and_a_clock_going_back_is_no_interval():
    timing = TickTiming(0.1)
    assert timing.figures()["tick_interval_max_s"] is None
    timing.tick(5.0)
    assert timing.tick(1.0) is None                           # sim time reset
    assert timing.figures()["ticks_late"] == 0
