"""Issue 24: scripts/benchmark refuses --max-maps below 1 and a --resume into a folder
that holds no run, naming it; the dask dashboard listens on loopback only."""
import pytest

from test_bad_input_args import tool


@pytest.mark.parametrize("value, words", [("0", "must be >= 1, got '0'"),
                                          ("-3", "must be >= 1, got '-3'")])
def test_benchmark_max_maps_must_be_positive(tmp_path, value, words):
    # the old code ran every map of the dataset for 0 (and for a negative N all but |N|)
    proc = tool("benchmark", ["--dataset", "synthetic:2", "--max-maps", value, "--algorithms",
                              "boustrophedon", "--no-figures", "--no-progress",
                              "--out", str(tmp_path / "b")], tmp_path, timeout=120)
    assert proc.returncode == 2
    assert f"argument --max-maps: {words}" in proc.stderr
    assert not (tmp_path / "b").exists()


def test_benchmark_resume_into_a_missing_folder_is_refused_naming_it(tmp_path):
    missing = tmp_path / "typo"
    proc = tool("benchmark", ["--dataset", "synthetic:1", "--algorithms", "boustrophedon",
                              "--no-figures", "--no-progress", "--resume", "--out", str(missing)],
                tmp_path, timeout=120)
    assert proc.returncode == 2
    assert f"--resume: {missing} does not exist" in proc.stderr
    assert not missing.exists()


def test_benchmark_resume_into_a_folder_without_a_run_is_refused(tmp_path):
    from coverage_nav.datasets import open_dataset
    from coverage_nav.evaluation.benchmark import run_benchmark
    (tmp_path / "empty").mkdir()
    with pytest.raises(ValueError, match="holds no run"):
        run_benchmark(open_dataset("synthetic:1"), ["boustrophedon"], str(tmp_path / "empty"),
                      resume=True)


def listening_hosts(scheduler) -> set:
    """IP addresses the scheduler's dashboard and (tcp) comm sockets are bound to."""
    hosts = {sock.getsockname()[0] for sock in scheduler.http_server._sockets.values()}
    for listener in scheduler.listeners:
        if listener.listen_address.startswith("tcp://"):
            hosts |= {s.getsockname()[0] for s in listener.tcp_server._sockets.values()}
    return hosts


@pytest.mark.parametrize("processes", [False, True])
def test_dask_dashboard_and_scheduler_listen_on_loopback_only(processes):
    pytest.importorskip("distributed")
    from coverage_nav.evaluation.executors import DaskExecutor
    client, cluster = DaskExecutor(None, workers=1, processes=processes)._client()
    try:
        assert listening_hosts(cluster.scheduler) == {"127.0.0.1"}
    finally:
        client.close()
        cluster.close()
