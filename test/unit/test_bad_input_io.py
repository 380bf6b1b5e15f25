"""Issue 24: I/O errors are one clear line naming the input, exit status non-zero, no
traceback; output paths are checked before the work; one bad bag does not stop the others."""
import json
import os
import shutil

import pytest

from test_bad_input_args import ROOT, tool


def one_line(text):
    lines = [ln for ln in text.splitlines() if ln.strip()]
    assert len(lines) == 1 and "Traceback" not in text, text
    return lines[0]


def test_plan_coverage_out_under_a_file_is_refused_before_planning(tmp_path):
    (tmp_path / "taken").write_text("a file")
    out = tmp_path / "taken" / "run"
    proc = tool("plan_coverage", ["--world", os.path.join(ROOT, "maps", "simple.world.yaml"),
                                  "--algorithm", "all", "--no-png", "--out", str(out)], tmp_path)
    assert proc.returncode == 1
    assert one_line(proc.stderr) == (f"plan_coverage: --out {out}: {tmp_path / 'taken'} is a file, "
                                     f"not a folder")
    assert "coverage_coverable" not in proc.stdout      # refused before any plan


def test_map_server_given_the_pgm_names_it_in_one_line(tmp_path):
    pgm = tmp_path / "simple.pgm"
    shutil.copy(os.path.join(ROOT, "maps", "simple.pgm"), pgm)
    proc = tool("map_server", [str(pgm)], tmp_path, timeout=30)
    assert proc.returncode == 1
    assert one_line(proc.stderr) == (f"map_server: cannot load map: {pgm}: not a text file; "
                                     f"expected a map YAML (give the .yaml, not its image)")


def test_map_server_given_a_folder_or_a_missing_file_names_it(tmp_path):
    for path in (tmp_path, tmp_path / "none.yaml"):
        proc = tool("map_server", [str(path)], tmp_path, timeout=30)
        assert proc.returncode == 1 and str(path) in one_line(proc.stderr)


@pytest.fixture
def good_bag(tmp_path):
    """A mission bag (as test_mission_rescore writes it) that also records /tf, a type
    the rosbags store may lack."""
    rosbag = pytest.importorskip("rosbag")
    import rospy
    from tf2_msgs.msg import TFMessage
    from test_mission_rescore import _write_bag
    path = str(tmp_path / "good.bag")
    _write_bag(path, [(1.0, 1.0, 0.0), (2.0, 1.0, 0.0)])
    with rosbag.Bag(path, "a") as bag:
        bag.write("/tf", TFMessage(), rospy.Time(11))
    return path


def test_rescore_bag_reports_an_empty_bag_and_scores_the_next(tmp_path, good_bag):
    empty = tmp_path / "empty.bag"
    empty.write_bytes(b"")
    proc = tool("rescore_bag", ["--json", str(empty), good_bag], tmp_path, timeout=120)
    assert proc.returncode == 1
    assert one_line(proc.stderr).startswith(f"rescore_bag: {empty}: not a readable ROS 1 bag")
    assert json.loads(proc.stdout.strip().splitlines()[-1])["collisions"] == 2


def test_rescore_bag_reports_a_truncated_bag_in_one_line(tmp_path, good_bag):
    cut = tmp_path / "cut.bag"
    cut.write_bytes(open(good_bag, "rb").read()[:40])
    proc = tool("rescore_bag", [str(cut)], tmp_path, timeout=120)
    assert proc.returncode == 1 and one_line(proc.stderr).startswith(f"rescore_bag: {cut}: ")
