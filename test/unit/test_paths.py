"""coverage_nav.paths: the package root from $COVERAGE_NAV_ROOT, else the ROS package path,
else the checkout; the config files the code loads are found through it."""
import os

import pytest

from coverage_nav import paths

CHECKOUT = os.path.realpath(os.path.join(os.path.dirname(__file__), "..", ".."))


@pytest.fixture(autouse=True)
def fresh_cache():
    paths.package_root.cache_clear()
    yield
    paths.package_root.cache_clear()


def test_the_environment_variable_wins(monkeypatch, tmp_path):
    monkeypatch.setenv(paths.ENV_ROOT, str(tmp_path))
    assert paths.package_root() == os.path.realpath(tmp_path)
    assert paths.config_path("robot.yaml") == os.path.join(os.path.realpath(tmp_path), "config", "robot.yaml")


def test_the_ros_package_path_is_asked_next(monkeypatch, tmp_path):
    rospkg = pytest.importorskip("rospkg")
    pkg = tmp_path / "ws" / "coverage_nav"
    pkg.mkdir(parents=True)
    (pkg / "package.xml").write_text('<package format="2"><name>coverage_nav</name><version>0.0.0</version>'
                                     '<description>d</description><maintainer email="a@b.c">m</maintainer>'
                                     '<license>BSD</license></package>')
    monkeypatch.delenv(paths.ENV_ROOT, raising=False)
    monkeypatch.setenv("ROS_PACKAGE_PATH", str(tmp_path / "ws"))
    assert rospkg.RosPack().get_path("coverage_nav") == str(pkg)
    assert paths.package_root() == os.path.realpath(pkg)


def test_without_ros_the_checkout_is_the_root(monkeypatch):
    monkeypatch.delenv(paths.ENV_ROOT, raising=False)
    monkeypatch.setenv("ROS_PACKAGE_PATH", "")
    assert paths.package_root() == CHECKOUT
    assert os.path.isfile(paths.resource("package.xml"))


def test_the_default_config_files_resolve_inside_the_package():
    from coverage_nav.robot_config import DEFAULT_PATH as robot_yaml
    from coverage_nav.sim.settings import DEFAULT_PATH as sim_yaml
    for path in (robot_yaml, sim_yaml):
        assert os.path.isfile(path), path
        assert os.path.dirname(path) == os.path.join(paths.package_root(), "config")
