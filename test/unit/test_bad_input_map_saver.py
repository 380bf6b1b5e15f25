"""Issue 24: scripts/map_saver refuses, before it waits for a map, a basename with no
file name (it wrote hidden ".yaml" / ".pgm"), a folder under a file and a --timeout that
is not a finite number > 0 (nan waited forever)."""
import os

import numpy as np
import pytest

from coverage_nav.gridmap import GridMap
from coverage_nav.mapio import save_map
from test_bad_input_args import tool


@pytest.mark.parametrize("basename", ["maps/", "maps/.", "./"])
def test_map_saver_refuses_a_basename_without_a_file_name(tmp_path, basename):
    (tmp_path / "maps").mkdir()
    proc = tool("map_saver", ["-f", basename, "--timeout", "2"], tmp_path, timeout=30)
    assert proc.returncode == 2
    assert f"-f {basename!r}: needs a file name" in proc.stderr
    assert not list((tmp_path / "maps").iterdir())


@pytest.mark.parametrize("value", ["nan", "inf", "-1", "0"])
def test_map_saver_refuses_a_timeout_that_is_not_a_positive_number(tmp_path, value):
    # the old code waited forever for nan
    proc = tool("map_saver", ["-f", "m", "--timeout", value], tmp_path, timeout=30)
    assert proc.returncode == 2 and "argument --timeout:" in proc.stderr


def test_map_saver_refuses_a_folder_under_a_file_before_waiting(tmp_path):
    (tmp_path / "plain").write_text("a file")
    proc = tool("map_saver", ["-f", "plain/sub/map", "--timeout", "20"], tmp_path, timeout=15)
    assert proc.returncode == 2 and "plain is a file, not a folder" in proc.stderr


def test_save_map_creates_missing_folders(tmp_path):
    # map_saver -f into a missing folder: the folders are made (documented in map_saver)
    yml, pgm = save_map(GridMap(np.zeros((4, 5), np.int8), 0.1), str(tmp_path / "a" / "b" / "m"))
    assert os.path.isfile(yml) and os.path.isfile(pgm)
