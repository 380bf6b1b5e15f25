"""The mapping tools (scripts/map_site, scripts/map_from_bag) and run_sim_mission --map refuse
bad input before any node starts, naming the input and what is wrong with it."""
import pytest
import rosbag
from std_msgs.msg import String

from test_bad_input_args import tool


@pytest.fixture
def bag_without_scan(tmp_path):
    path = str(tmp_path / "no_scan.bag")
    with rosbag.Bag(path, "w") as bag:
        bag.write("/chatter", String(data="hello"))
    return path


def test_map_from_bag_refuses_a_file_that_is_not_a_bag(tmp_path):
    junk = tmp_path / "junk.bag"
    junk.write_text("not a bag")
    proc = tool("map_from_bag", [str(junk), "--out", str(tmp_path / "out")], tmp_path)
    assert proc.returncode == 2
    assert "junk.bag: not a readable bag" in proc.stderr
    assert "Traceback" not in proc.stderr and not (tmp_path / "out").exists()


def test_map_from_bag_refuses_a_bag_without_the_scan_topic(tmp_path, bag_without_scan):
    proc = tool("map_from_bag", [bag_without_scan, "--out", str(tmp_path / "out")], tmp_path)
    assert proc.returncode == 2
    assert "no sensor_msgs/LaserScan messages on /scan" in proc.stderr and "/chatter" in proc.stderr
    assert "Traceback" not in proc.stderr


def test_map_from_bag_refuses_a_missing_bag_and_a_bad_rate(tmp_path):
    proc = tool("map_from_bag", [str(tmp_path / "missing.bag"), "--out", str(tmp_path / "o")], tmp_path)
    assert proc.returncode == 2 and "missing.bag" in proc.stderr and "Traceback" not in proc.stderr
    proc = tool("map_from_bag", ["x.bag", "--out", str(tmp_path / "o"), "--rate", "nan"], tmp_path)
    assert proc.returncode == 2 and "argument --rate: must be" in proc.stderr


def test_map_site_refuses_a_bad_world_and_a_bad_route_argument(tmp_path):
    bad = tmp_path / "bad.world.yaml"
    bad.write_text("map: nowhere.yaml\nrobot: {start: [0, 0, 0]}\narea: [[0, 0], [1, 0], [1, 1]]\n")
    proc = tool("map_site", ["--world", str(bad), "--out", str(tmp_path / "out")], tmp_path)
    assert proc.returncode == 2
    assert "map_site: bad world" in proc.stderr and "bad.world.yaml" in proc.stderr
    assert "Traceback" not in proc.stderr
    for flag, value in (("--laps", "0"), ("--spacing", "-1"), ("--route", "spiral")):
        proc = tool("map_site", ["--world", "simple", "--out", str(tmp_path / "o"), flag, value], tmp_path)
        assert proc.returncode == 2 and f"argument {flag}" in proc.stderr, (flag, proc.stderr)


def test_map_site_refuses_an_output_under_a_file(tmp_path):
    (tmp_path / "file").write_text("x")
    proc = tool("map_site", ["--world", "simple", "--out", str(tmp_path / "file" / "out")], tmp_path)
    assert proc.returncode == 2 and "--out" in proc.stderr and "Traceback" not in proc.stderr


def test_run_sim_mission_refuses_a_map_that_cannot_be_loaded(tmp_path):
    pgm = tmp_path / "map.pgm"
    pgm.write_bytes(b"P5\n2 2\n255\n\x00\x00\x00\x00")
    for given in (str(pgm), str(tmp_path / "missing.yaml"), str(tmp_path)):
        proc = tool("run_sim_mission", ["--map", given], tmp_path)
        assert proc.returncode == 2, (given, proc.stderr)
        assert f"--map {given}" in proc.stderr
        assert "Traceback" not in proc.stderr
