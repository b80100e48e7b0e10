"""Runs on a real Dask cluster (a LocalCluster of 2 processes; a `dask scheduler` and
`dask worker` of their own) give the local pool's answers, survive a worker's death, and
keep the finished runs when the scheduler goes away."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest

pytest.importorskip("dask.distributed")

from stratgraph_cli.bench.bundle import CarriedJob, make_bundle, run_carried  # noqa: E402
from stratgraph_cli.bench.dask_executor import DaskExecutor, SchedulerLost  # noqa: E402
from stratgraph_cli.bench.executor import LocalExecutor  # noqa: E402
from stratgraph_cli.bench.experiment import load_experiment  # noqa: E402
from stratgraph_cli.bench.jobs import make_jobs  # noqa: E402
from stratgraph_cli.bench.runs import run_job  # noqa: E402
from stratgraph_cli.bench.results import read_results  # noqa: E402
from stratgraph_cli.bench.sitting import lost_run  # noqa: E402

from bench_data import GOOD, run  # noqa: E402

SEEDS = 6
#: s per run: far above what these runs take (< 2 s), so no run is cut short by a busy machine;
#: the time limit is the planner's only wall-clock decision, the one thing that may differ between executors.
TIMEOUT = 60.0


def answer(result) -> tuple:
    """What a run must give wherever it runs (times, and whether it ran first in its
    worker, aside): success, verdict, reason, iterations, node count, path length."""
    d = result.to_dict()
    return tuple((k, v) for k, v in sorted(d.items()) if k not in ("time", "cpu_time", "cold", "load_time",
                                                                   "judge_time"))


def worker_pids(executor: DaskExecutor) -> dict[str, int]:
    """Worker address → process id (the worker's, not its nanny's)."""
    return executor.client.run(os.getpid)


@pytest.fixture(scope="module")
def cluster():
    with DaskExecutor(local_workers=2, lost=lost_run) as executor:
        yield executor


@pytest.fixture
def carried(write_experiment):
    experiment = load_experiment(write_experiment(GOOD))
    jobs = make_jobs([experiment], runs=SEEDS, timeout=TIMEOUT)
    bundle = make_bundle(experiment.strategy_file, experiment.robot, experiment.scene)
    return jobs, [CarriedJob(job, bundle) for job in jobs]


def test_the_cluster_gives_the_local_pools_answers_seed_by_seed(cluster, carried):
    jobs, tasks = carried
    local = LocalExecutor(1).run(run_job, jobs)  # one warm process runs every seed in turn
    remote = cluster.run(run_carried, tasks)  # two processes share them, from a bundle in a temp folder
    assert [answer(r) for r in remote] == [answer(r) for r in local]
    assert all(r.status == "ok" for r in local), [r.reason for r in local]
    assert all(r.nodes > 0 and r.path_length > 0 for r in local)  # compared too: node counts, path length
    assert len(set(worker_pids(cluster).values())) == 2


def test_a_worker_killed_mid_run_loses_nothing_and_counts_each_run_once(cluster, carried):
    jobs, tasks = carried
    expected = [answer(r) for r in LocalExecutor(1).run(run_job, jobs)]
    victims = list(worker_pids(cluster).values())
    seen: list[int] = []

    def kill_one_worker(index, result) -> None:
        if not seen:
            os.kill(victims[0], signal.SIGKILL)  # its nanny starts a new one; its task goes elsewhere
        seen.append(index)

    results = cluster.run(run_carried, tasks, kill_one_worker)
    assert sorted(seen) == list(range(len(tasks)))  # every run reported once
    assert [answer(r) for r in results] == expected
    assert victims[0] not in worker_pids(cluster).values()


def test_losing_the_scheduler_hands_back_the_runs_finished_so_far(carried):
    _, tasks = carried
    executor = DaskExecutor(local_workers=1, lost=lost_run)
    try:
        def stop_scheduler(index, result) -> None:
            if index == 0:
                threading.Thread(target=executor.cluster.close).start()

        with pytest.raises(SchedulerLost) as info:
            executor.run(run_carried, tasks, stop_scheduler)
        assert 1 <= len(info.value.results) < len(tasks)
    finally:
        executor.close()


def test_warm_caches_do_not_change_the_answers(carried):
    jobs, _ = carried
    forward = LocalExecutor(1).run(run_job, jobs)
    backward = LocalExecutor(1).run(run_job, jobs[::-1])[::-1]  # each seed after different others, in one process
    assert [answer(r) for r in backward] == [answer(r) for r in forward]


@pytest.fixture
def remote_scheduler(tmp_path):
    """A `dask scheduler` and one `dask worker` (separate processes, own working folder), on 127.0.0.1."""
    from dask.distributed import Client

    folder = tmp_path / "cluster"
    folder.mkdir()
    dask = str(Path(sys.executable).parent / "dask")
    scheduler = subprocess.Popen([dask, "scheduler", "--host", "127.0.0.1", "--port", "0", "--dashboard-address",
                                  "127.0.0.1:0", "--scheduler-file", "scheduler.json"], cwd=folder,
                                 stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)
    worker = subprocess.Popen([dask, "worker", "--scheduler-file", "scheduler.json", "--nworkers", "1", "--nthreads",
                               "1", "--host", "127.0.0.1", "--no-dashboard"], cwd=folder,
                              stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)
    try:
        deadline = time.monotonic() + 60
        while not (folder / "scheduler.json").is_file() and time.monotonic() < deadline:
            time.sleep(0.2)
        address = json.loads((folder / "scheduler.json").read_text())["address"]
        with Client(address, timeout=60) as client:
            client.wait_for_workers(1, timeout=60)
        yield address, scheduler
    finally:
        for process in (worker, scheduler):
            if process.poll() is None:
                os.killpg(process.pid, signal.SIGKILL)
            process.wait()


def test_a_remote_scheduler_runs_the_bench_and_losing_it_keeps_the_finished_runs(remote_scheduler, write_experiment,
                                                                                 tmp_path):
    address, scheduler = remote_scheduler
    experiment = write_experiment(GOOD)
    first = tmp_path / "first.jsonl"
    result = run("bench", experiment, "--runs", "3", "--scheduler", address, "--results", first)
    assert result.exit_code == 0, result.output
    assert f"Dask: {address}" in result.output
    stored = read_results(first)
    assert stored.complete and len(stored.runs) == 3
    assert all(line["run"]["status"] == "ok" for line in stored.runs.values())

    second = tmp_path / "second.jsonl"

    def stop_scheduler_after_the_first_run() -> None:
        while not (second.is_file() and '"type":"run"' in second.read_text()):
            time.sleep(0.05)
        scheduler.kill()

    threading.Thread(target=stop_scheduler_after_the_first_run, daemon=True).start()
    result = run("bench", experiment, "--runs", "40", "--scheduler", address, "--results", second)
    assert result.exit_code == 1 and "lost the Dask scheduler" in result.output
    assert f"--resume {second}" in result.output
    kept = read_results(second)
    assert 1 <= len(kept.runs) < 40 and not kept.complete
