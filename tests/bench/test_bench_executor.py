"""The executor interface: jobs run in worker processes, results come back in job order."""

from __future__ import annotations

import os
import time
from pathlib import Path

import pytest

from stratgraph_cli.bench.executor import LocalExecutor
from stratgraph_cli.bench.jobs import BASELINE_RUNS, make_jobs
from stratgraph_cli.bench.experiment import resolve_experiments


def pid_after(job: tuple[float, str]) -> tuple[float, int]:
    """A job: sleep ``delay`` s, then name the process that ran it. The first job (delay
    0.4) also waits until another process has run a job (at most 30 s), so that two
    workers take part however slowly the second one starts on a busy machine."""
    delay, folder = job
    time.sleep(delay)
    mine = os.getpid()
    Path(folder, f"{mine}-{delay}").touch()
    deadline = time.monotonic() + 30.0
    while delay == 0.4 and time.monotonic() < deadline:
        if any(int(p.name.split("-")[0]) != mine for p in Path(folder).iterdir()):
            break
        time.sleep(0.01)
    return delay, mine


def test_jobs_run_in_other_processes_and_come_back_in_job_order(tmp_path):
    delays = [0.4, 0.0, 0.2, 0.05]  # later jobs finish first
    finished = []
    results = LocalExecutor(2).run(pid_after, [(d, str(tmp_path)) for d in delays],
                                   lambda index, result: finished.append(index))
    assert [d for d, _ in results] == delays
    pids = {pid for _, pid in results}
    assert os.getpid() not in pids and len(pids) == 2
    assert sorted(finished) == [0, 1, 2, 3] and finished != [0, 1, 2, 3]


def test_no_jobs_no_processes():
    assert LocalExecutor(3).run(pid_after, []) == []


def test_workers_must_be_positive():
    with pytest.raises(ValueError):
        LocalExecutor(0)


def test_jobs_pair_planners_on_distinct_seeds_in_seed_order():
    experiment = resolve_experiments(["D2.1"])[0]
    jobs = make_jobs([experiment], runs=3, timeout=2.0, seed=10, peers=("ompl",))
    assert [(j.planner, j.seed) for j in jobs] == [(p, s) for p in ("tdcsp-rrt", "rrt", "ompl") for s in (10, 11, 12)]
    assert {j.timeout for j in jobs} == {2.0}
    default = make_jobs([experiment])
    assert len(default) == experiment.runs + min(experiment.runs, BASELINE_RUNS)
    assert default[0].timeout == experiment.timeout


def test_the_plain_rrt_baseline_runs_at_most_ten_times_and_the_others_every_run():
    experiment = resolve_experiments(["D2.1"])[0]
    jobs = make_jobs([experiment], runs=100, peers=("ompl",))
    counts = {p: sum(1 for j in jobs if j.planner == p) for p in ("tdcsp-rrt", "rrt", "ompl")}
    assert counts == {"tdcsp-rrt": 100, "rrt": BASELINE_RUNS, "ompl": 100} and BASELINE_RUNS == 10
    assert [j.seed for j in jobs if j.planner == "rrt"] == list(range(10))  # paired with TDCSP-RRT's first seeds


def test_ctrl_c_stops_the_workers_and_hands_back_the_results_so_far(tmp_path):
    from stratgraph_cli.bench.executor import Interrupted

    def interrupt(index, result) -> None:  # Ctrl-C arrives while the first result is handled
        raise KeyboardInterrupt

    started = time.monotonic()
    with pytest.raises(Interrupted) as info:
        LocalExecutor(2).run(pid_after, [(d, str(tmp_path)) for d in (0.0, 5.0, 5.0, 5.0)], interrupt)
    assert list(info.value.results) == [0] and info.value.results[0][0] == 0.0
    assert time.monotonic() - started < 4.0  # the 5 s jobs were not waited for
