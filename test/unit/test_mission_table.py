"""The mission tools' child handling (coverage_nav.evaluation.missions, used by
scripts/mission_table and scripts/evaluate), with a stand-in for run_sim_mission: Ctrl-C is
passed on as SIGINT and waited for (the child writes its report), not a SIGKILL."""
import importlib.machinery
import importlib.util
import os
import signal
import sys
import threading
import time

import pytest

from coverage_nav.evaluation.missions import run_child

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))

CHILD = """
import signal, sys, time
def stop(*_):
    time.sleep(0.5)                                   # cancelling, writing the report
    open(sys.argv[1], "w").write("report")
    sys.exit(1)
signal.signal(signal.SIGINT, stop)
time.sleep(60)
"""


def load_mission_table():
    loader = importlib.machinery.SourceFileLoader("mission_table", os.path.join(ROOT, "scripts", "mission_table"))
    spec = importlib.util.spec_from_loader("mission_table", loader)
    module = importlib.util.module_from_spec(spec)
    loader.exec_module(module)
    return module


def test_ctrl_c_is_passed_on_to_the_mission_which_still_writes_its_report(tmp_path):
    report = tmp_path / "report.json"
    main_thread = threading.main_thread().ident
    # Python's own handler, also where this runs with SIGINT ignored (a background job).
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    timer = threading.Timer(1.0, lambda: signal.pthread_kill(main_thread, signal.SIGINT))
    timer.start()
    t0 = time.time()
    try:
        with open(tmp_path / "runs.log", "w") as log, pytest.raises(KeyboardInterrupt):
            run_child([sys.executable, "-c", CHILD, str(report)], log, timeout=30)
    finally:
        signal.signal(signal.SIGINT, previous)
    assert report.read_text() == "report"
    assert time.time() - t0 < 10


def test_a_mission_past_its_timeout_is_stopped_with_sigint_too(tmp_path):
    report = tmp_path / "report.json"
    with open(tmp_path / "runs.log", "w") as log:
        run_child([sys.executable, "-c", CHILD, str(report)], log, timeout=1.0)
    assert report.read_text() == "report"


def test_navigation_list_and_run_folders(monkeypatch, tmp_path):
    mt = load_mission_table()
    monkeypatch.setattr(sys, "argv", ["mission_table", "--worlds", "simple", "--navigation", "move_base,rl",
                                      "--out", str(tmp_path)])
    args = mt.parse_args()
    assert args.navigations == ["move_base", "rl"]
    (tmp_path / "simple-boustrophedon-rl").mkdir()
    (tmp_path / "simple-boustrophedon-rl" / "report.json").write_text('{"mission_state": "succeeded"}')
    row = mt.run_one(args, "simple", "boustrophedon", "rl")    # found, not run again
    assert row["navigation"] == "rl" and row["mission_state"] == "succeeded"
    monkeypatch.setattr(sys, "argv", ["mission_table", "--navigation", "dwa"])
    with pytest.raises(SystemExit):
        mt.parse_args()
