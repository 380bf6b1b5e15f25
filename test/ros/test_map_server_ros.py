"""map_server serves the file's grid on /map and /static_map; map_saver writes it back."""
import numpy as np
import pytest
from rosutil import wait_for

from coverage_nav.gridmap import GridMap
from coverage_nav.mapio import load_map, save_map


def test_map_server_and_saver_round_trip(ros, tmp_path):
    import rospy
    from nav_msgs.msg import OccupancyGrid
    from nav_msgs.srv import GetMap
    from coverage_nav.ros.grid_msgs import msg_to_gridmap

    rng = np.random.default_rng(7)
    data = rng.choice(np.array([-1, 0, 100], dtype=np.int8), size=(40, 60))
    yml, _ = save_map(GridMap(data=data, resolution=0.05, origin=(1.0, -2.0, 0.0)),
                      str(tmp_path / "src"))
    server = ros.spawn(["scripts/map_server", yml, "__name:=ms_rt"], "map_server")
    got = []
    sub = rospy.Subscriber("/map", OccupancyGrid, got.append)
    try:
        assert wait_for(lambda: got, 20.0), ros.log("map_server")
        grid = msg_to_gridmap(got[0])
        assert np.array_equal(grid.data, data)
        assert grid.origin[:2] == pytest.approx((1.0, -2.0))
        rospy.wait_for_service("/static_map", timeout=10)
        served = msg_to_gridmap(rospy.ServiceProxy("/static_map", GetMap)().map)
        assert np.array_equal(served.data, data)

        saver = ros.spawn(["scripts/map_saver", "-f", str(tmp_path / "saved")], "map_saver")
        assert saver.wait(30) == 0, ros.log("map_saver")
        assert np.array_equal(load_map(str(tmp_path / "saved.yaml")).data, data)
    finally:
        sub.unregister()
        ros.stop(server)


def test_map_server_refuses_a_malformed_map_with_its_name(ros, tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("image: nothing.pgm\nresolution: 0.05\norigin: [0, 0, 0]\n")
    proc = ros.spawn(["scripts/map_server", str(bad), "__name:=ms_bad"], "map_server_bad")
    assert proc.wait(20) == 1
    log = ros.log("map_server_bad")
    assert "bad.yaml" in log and "image" in log and "Traceback" not in log


def test_map_server_serves_the_map_a_world_file_names(ros, tmp_path):
    import rospy
    from nav_msgs.msg import OccupancyGrid
    from coverage_nav.ros.grid_msgs import msg_to_gridmap

    # A world elsewhere, its map in a sibling folder and named unlike the world.
    data = np.zeros((30, 20), np.int8)
    data[5:9, 3:7] = 100
    (tmp_path / "maps").mkdir()
    save_map(GridMap(data=data, resolution=0.1, origin=(0.0, 0.0, 0.0)), str(tmp_path / "maps" / "site"))
    (tmp_path / "worlds").mkdir()
    world = tmp_path / "worlds" / "yard.world.yaml"
    world.write_text("map: ../maps/site.yaml\nrobot: {start: [1.0, 1.0, 0.0]}\n"
                     "area: [[0.5, 0.5], [1.8, 0.5], [1.8, 2.8], [0.5, 2.8]]\n")
    server = ros.spawn(["scripts/map_server", str(world), "__name:=ms_world"], "map_server_world")
    got = []
    sub = rospy.Subscriber("/map", OccupancyGrid, got.append)
    try:
        assert wait_for(lambda: got, 20.0), ros.log("map_server_world")
        assert np.array_equal(msg_to_gridmap(got[-1]).data, data)
    finally:
        sub.unregister()
        ros.stop(server)
