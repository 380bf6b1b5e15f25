"""The benchmark's per-job peak memory (evaluation.peak_memory) and its CSV column."""
import numpy as np

from coverage_nav.evaluation import peak_memory
from coverage_nav.evaluation.benchmark import COLUMNS


def test_peak_follows_an_allocation_and_resets_after_it():
    # from the current set, not an earlier test's peak in this worker (Linux resets it)
    resets = peak_memory.reset_peak()
    before = peak_memory.peak_mib()
    block = np.ones(200 * 2 ** 20 // 8)          # 200 MiB, touched
    grown = peak_memory.peak_mib()
    del block
    assert grown >= before
    if resets:
        assert grown - before > 150.0
        assert peak_memory.reset_peak()          # back to the current set
        assert peak_memory.peak_mib() < grown - 150.0


def test_results_csv_has_the_peak_column():
    assert "peak_rss_mb" in COLUMNS
