"""Packaging stays whole as the code grows: every Python folder under src/ is a package that
setup.py finds, files are found through coverage_nav.paths (no walks up from __file__),
package.xml names what config/apt-packages.txt and requirements.txt install, and the
install rules cover what the nodes load."""
import os
import re
import xml.etree.ElementTree as ET

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
SRC = os.path.join(ROOT, "src")
# A script's one bootstrap line: src/ first on sys.path when run from a checkout.
BOOTSTRAP = 'sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "src"))'


def read(*parts):
    with open(os.path.join(ROOT, *parts)) as f:
        return f.read()


def scripts():
    folder = os.path.join(ROOT, "scripts")
    return sorted(os.path.join(folder, n) for n in os.listdir(folder)
                  if os.path.isfile(os.path.join(folder, n)))


def test_every_python_folder_under_src_is_a_package_setup_py_finds():
    from setuptools import find_packages
    found = set(find_packages(where=SRC))
    for folder, dirs, files in os.walk(os.path.join(SRC, "coverage_nav")):
        dirs[:] = [d for d in dirs if d != "__pycache__"]
        if any(f.endswith(".py") for f in files):
            name = os.path.relpath(folder, SRC).replace(os.sep, ".")
            assert name in found, f"{name} has no __init__.py: setup.py would not install it"
    assert "find_packages(where=\"src\")" in read("setup.py")


def test_code_finds_its_files_through_paths_not_file_walks():
    for folder, dirs, files in os.walk(os.path.join(SRC, "coverage_nav")):
        for name in files:
            path = os.path.join(folder, name)
            if name.endswith(".py") and name != "paths.py":
                with open(path) as f:
                    assert "__file__" not in f.read(), f"{os.path.relpath(path, ROOT)} walks up from __file__"
    for path in scripts():
        with open(path) as f:
            uses = [ln.strip() for ln in f if "__file__" in ln and not ln.lstrip().startswith("#")]
        assert all(ln == BOOTSTRAP for ln in uses), (os.path.basename(path), uses)


def test_package_xml_names_the_debian_and_pip_dependencies():
    xml = read("package.xml")
    keys = {e.text for e in ET.fromstring(xml) if e.tag.endswith("depend")}
    apt = {ln.strip() for ln in read("config", "apt-packages.txt").splitlines()
           if ln.strip() and not ln.startswith("#")}
    python_keys = {k for k in keys if k.startswith("python3-")}
    assert len(python_keys) >= 9 and python_keys <= apt, python_keys - apt
    pins = [re.split(r"[=<>\s]", ln.strip())[0] for ln in read("requirements.txt").splitlines()
            if ln.strip() and not ln.startswith("#")]
    comment = " ".join(re.findall(r"<!--(.*?)-->", xml, re.S))
    assert len(pins) >= 4 and all(p in comment for p in pins), [p for p in pins if p not in comment]


def test_install_rules_cover_the_nodes_and_what_they_load():
    cmake = read("CMakeLists.txt")
    # Plain install(PROGRAMS): catkin_install_python's devel relays (#!/usr/bin/python3) would
    # shadow scripts/ for roslaunch and run the nodes without the venv (torch, py_trees).
    assert "install(PROGRAMS ${CN_SCRIPTS} DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})" in cmake
    assert "catkin_install_python(" not in cmake
    devel = os.path.join(ROOT, ".catkin_ws", "devel", "lib", "coverage_nav")
    relays = [f for f in os.listdir(devel) if _is_catkin_relay(os.path.join(devel, f))] if os.path.isdir(devel) else []
    assert not relays, f"devel-space relays shadow scripts/: {relays}"
    assert "install(DIRECTORY launch config maps models DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})" in cmake
    components = [d for d in os.listdir(SRC) if os.path.isfile(os.path.join(SRC, d, "component.cmake"))]
    assert len(components) >= 5
    for component in components:
        assert "cn_install_targets(" in read("src", component, "component.cmake"), component


def _is_catkin_relay(path: str) -> bool:
    try:
        with open(path, "rb") as fh:
            return b"generated from catkin/cmake/template/script.py.in" in fh.read(400)
    except OSError:
        return False
