"""How the benchmark's jobs run: a process pool that kills overrunning plans, or dask.

Both take ``run(dataset, jobs, settings, on_result)``, where jobs are (map_id, algorithm)
pairs and ``on_result`` receives ``benchmark.run_job``'s {"row", "poses"} in the parent
process, in completion order.

ProcessPool: N forked workers, each fed one job at a time over a pipe. The parent keeps
each job's deadline; a worker past it is killed and replaced (status ``timeout``), and a
worker that dies (segfault, os._exit, out of memory) gives status ``crash``. Jobs of one
map go to the worker that already holds it, so a map is rendered about once per worker.

DaskExecutor: the same jobs on a dask.distributed cluster (an address, or a LocalCluster
of N single-thread workers). Dask cannot kill a task, so the timeout is enforced inside
the task: the plan runs in a thread that is abandoned when it overruns; a hung planner
then keeps one worker thread busy until it returns. ``dask_client``, ``dask_session`` and
``run_on_dask`` are the cluster plumbing it shares with scripts/evaluate's missions
(``mission_jobs.DaskMissions``).
"""
from __future__ import annotations

import collections
import contextlib
import logging
import multiprocessing as mp
import os
import signal
import time
from multiprocessing.connection import wait

from coverage_nav.evaluation import benchmark

_JOIN_S = 2.0


def _worker_main(conn, dataset, settings):
    """Worker loop: receive (map_id, algorithm), send back run_job's result."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)     # Ctrl-C is the parent's to handle
    try:
        import cv2
        cv2.setNumThreads(1)                         # one core per worker, no oversubscription
    except ImportError:
        pass
    while True:
        try:
            job = conn.recv()
        except EOFError:
            return
        if job is None:
            return
        conn.send(benchmark.run_job(dataset, job[0], job[1], settings))


class _Worker:
    def __init__(self, ctx, dataset, settings):
        self.conn, child = ctx.Pipe()
        self.proc = ctx.Process(target=_worker_main, args=(child, dataset, settings), daemon=True)
        self.proc.start()
        child.close()          # so the parent sees EOF when the worker dies
        self.job, self.deadline, self.map_id = None, None, None

    def give(self, job, timeout):
        self.job, self.map_id = job, job[0]
        self.deadline = time.monotonic() + timeout if timeout else None
        self.conn.send(job)

    def stop(self, kill=False):
        if self.proc.is_alive() and not kill:
            try:
                self.conn.send(None)
            except (BrokenPipeError, OSError):
                pass
            self.proc.join(_JOIN_S)
        if self.proc.is_alive():
            self.proc.kill()
            self.proc.join(_JOIN_S)
        self.conn.close()


class _Queue:
    """Pending jobs grouped by map, in order; a worker prefers the map it holds."""

    def __init__(self, jobs):
        self.by_map = collections.OrderedDict()
        for m, a in jobs:
            self.by_map.setdefault(m, collections.deque()).append((m, a))

    def __bool__(self):
        return bool(self.by_map)

    def pop(self, map_id):
        key = map_id if map_id in self.by_map else next(iter(self.by_map))
        job = self.by_map[key].popleft()
        if not self.by_map[key]:
            del self.by_map[key]
        return job


class ProcessPool:
    """``workers`` forked processes; ``timeout`` s per plan (0 or None: no limit)."""

    def __init__(self, workers: int = 2, timeout: float | None = benchmark.TIMEOUT):
        self.workers, self.timeout = max(int(workers), 1), timeout

    def run(self, dataset, jobs, settings, on_result):
        ctx = mp.get_context("fork")
        queue = _Queue(jobs)
        pool = [_Worker(ctx, dataset, settings) for _ in range(min(self.workers, len(jobs)))]
        try:
            while queue or any(w.job for w in pool):
                for w in pool:
                    if w.job is None and queue:
                        w.give(queue.pop(w.map_id), self.timeout)
                busy = [w for w in pool if w.job]
                ready = wait([w.conn for w in busy], timeout=self._wait_s(busy))
                for i, w in enumerate(pool):
                    if w.job is None:
                        continue
                    result = self._collect(w, ready)
                    if result is None:
                        continue
                    if result["row"]["status"] in ("timeout", "crash"):
                        w.stop(kill=True)
                        pool[i] = _Worker(ctx, dataset, settings)
                    else:
                        w.job = None
                    on_result(result)
        finally:
            for w in pool:
                w.stop(kill=True)

    def _wait_s(self, busy):
        deadlines = [w.deadline for w in busy if w.deadline is not None]
        return max(min(deadlines) - time.monotonic(), 0.0) + 0.01 if deadlines else None

    def _collect(self, w, ready):
        """The worker's result when it has one, a timeout/crash row, or None (running)."""
        m, a = w.job
        if w.conn in ready:
            try:
                return w.conn.recv()
            except (EOFError, OSError):
                w.proc.join(_JOIN_S)
                code = w.proc.exitcode
                why = f"signal {-code}" if code is not None and code < 0 else f"exit code {code}"
                return {"row": benchmark.empty_row(m, a, "crash", f"worker died ({why})"),
                        "poses": None}
        if w.deadline is not None and time.monotonic() >= w.deadline:
            return {"row": benchmark.empty_row(m, a, "timeout",
                                               f"no plan after {self.timeout:g} s (worker killed)"),
                    "poses": None}
        return None


LOOPBACK = "127.0.0.1"


def dask_client(scheduler=None, workers: int = 2, processes: bool = True,
                dashboard_address: str | None = None, worker_env: dict | None = None):
    """(client, cluster, owned): a Client of ``scheduler`` (an address "tcp://host:8786", or
    a Client, which is used as it is), or of a new LocalCluster of ``workers`` processes
    (threads without ``processes``) with one thread each. ``owned``: this call made the
    client, and the caller closes it (and the cluster, when there is one).

    The LocalCluster's scheduler (tcp with processes, in-process without) and its dashboard
    listen on loopback only (":0" alone binds every interface: anyone on the network could
    see and submit jobs); ``dashboard_address`` (e.g. ":8787") moves the dashboard where the
    user asks. Port 0: a free one. Worker processes (Nanny) get PYTHONPATH and ``worker_env``."""
    from distributed import Client, LocalCluster
    if scheduler is not None and not isinstance(scheduler, str):
        return scheduler, None, False
    if scheduler:
        return Client(scheduler), None, True
    extra = ({"host": LOOPBACK, "env": {"PYTHONPATH": os.environ.get("PYTHONPATH", ""), **(worker_env or {})}}
             if processes else {})
    cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=processes,
                           dashboard_address=dashboard_address or f"{LOOPBACK}:0",
                           silence_logs=logging.WARNING, **extra)
    return Client(cluster), cluster, True


@contextlib.contextmanager
def dask_session(scheduler=None, workers: int = 2, processes: bool = True,
                 dashboard_address: str | None = None, worker_env: dict | None = None):
    """``dask_client`` as a context: what it made is closed on the way out."""
    client, cluster, owned = dask_client(scheduler, workers, processes, dashboard_address, worker_env)
    try:
        yield client
    finally:
        if owned:
            client.close()
        if cluster is not None:
            cluster.close()


def run_on_dask(client, fn, jobs, on_result, on_error) -> None:
    """Each ``(tag, args)`` of ``jobs`` as ``fn(*args)`` on the cluster; ``on_result(tag,
    value)`` or, when the task raised or was lost, ``on_error(tag, exc)``, in this process,
    in completion order. What has not run yet is cancelled on the way out (Ctrl-C)."""
    from distributed import as_completed
    futures = {}
    try:
        for tag, args in jobs:
            futures[client.submit(fn, *args, pure=False)] = tag
        for fut in as_completed(list(futures)):
            tag = futures.pop(fut)
            try:
                value = fut.result()
            except Exception as exc:   # noqa: BLE001 - a lost worker, pickling...
                on_error(tag, exc)
                continue
            on_result(tag, value)
    finally:
        if futures:
            client.cancel(list(futures))


class DaskExecutor:
    """Jobs on dask.distributed: ``scheduler`` an address ("tcp://host:8786"), a Client,
    or None for a LocalCluster of ``workers`` processes with one thread each."""

    def __init__(self, scheduler=None, workers: int = 2,
                 timeout: float | None = benchmark.TIMEOUT, processes: bool = True,
                 dashboard_address: str | None = None):
        self.scheduler, self.workers, self.timeout = scheduler, workers, timeout
        self.processes, self.dashboard_address = processes, dashboard_address

    def _args(self):
        return (self.scheduler, self.workers, self.processes, self.dashboard_address,
                {"OMP_NUM_THREADS": "1"})

    def _client(self):
        client, cluster, _ = dask_client(*self._args())
        return client, cluster

    def run(self, dataset, jobs, settings, on_result):
        def crash(job, exc):
            on_result({"row": benchmark.empty_row(*job, "crash", f"dask: {exc!r}"), "poses": None})

        with dask_session(*self._args()) as client:
            run_on_dask(client, benchmark.run_job,
                        [((m, a), (dataset, m, a, settings, self.timeout or None)) for m, a in jobs],
                        lambda job, result: on_result(result), crash)
