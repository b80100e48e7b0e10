"""One benchmark run: a :class:`~stratgraph_cli.planning.protocol.Job` → a
:class:`~stratgraph_cli.bench.results.BenchRun`.

:func:`run_job` is what an executor calls in a worker process. It loads the
experiment's :class:`~stratgraph_cli.pipeline.Task` (strategy, robot, scene; cached per
process: the first run of an experiment in a process is *cold*, the others *warm*),
plans it with the job's planner and seed within the experiment's time limit, writes the
trajectory to a file and has the judge process judge that file
(:func:`stratgraph_cli.bench.judge.judge_file`). A run succeeds only when the judge
finds it ``consistent``: ``inconsistent`` and ``unverified`` (a constraint the judge
cannot evaluate, e.g. a force) are failures. The planner plans with its own checks only
(:data:`PLANNER_GATE`; docs/bench/index.md gives the measurements behind that choice).
Planners: ``tdcsp-rrt`` and ``rrt`` (:func:`stratgraph_cli.planning.plan`), and ``ompl``
(the peer of :mod:`stratgraph_cli.peers.ompl`, for single-arc problems; its untimed
paths cannot be judged).
"""

from __future__ import annotations

import dataclasses
import importlib
import os
import re
import tempfile
import time as wallclock
import traceback
from pathlib import Path

import numpy as np

from stratgraph_cli.bench.judge import judge_file, refutation
from stratgraph_cli.bench.results import BenchRun
from stratgraph_cli.errors import InputError, PlanningFailed
from stratgraph_cli.problem import Strategy, Task
from stratgraph_cli.planning.protocol import Job, Planner, failure_kind

#: Planners a job may name.
JOB_PLANNERS = ("tdcsp-rrt", "rrt", "ompl")


_TASKS: dict[tuple, Task] = {}

#: Modules the planner imports on first use (scipy.special: cone sampling). A worker
#: imports them with its first problem, so the first timed run of a worker does not
#: pay ~0.4 s of imports that every later run is spared.
FIRST_USE_IMPORTS = ("scipy.special",)

#: The gate the bench's planner runs on every piece: None, its own checks only. The
#: judge's verdict on the final trajectory is the success column either way; the
#: swept gate made plans 2-10x slower for no change in judged success (measured:
#: docs/bench/index.md, "The planner's gate"). A :attr:`Job.gated` job (``ci``'s) is
#: planned with verify as the gate instead, as ``plan`` plans.
PLANNER_GATE = None


def load_task(strategy_file: str, strategy_name: str | None, robot: str, scene: str) -> Task:
    """The task of a job: the strategy (temporal consistency decided), robot and scene (cached per process)."""
    key = (strategy_file, strategy_name, robot, scene)
    cached = _TASKS.get(key)
    if cached is not None:
        return cached
    for module in FIRST_USE_IMPORTS:
        importlib.import_module(module)
    task = Task.create(Strategy.load(strategy_file, strategy_name, check_time=True), robot, scene)
    _ = task.pieces  # the planning pieces, cut once here rather than in a timed run
    _TASKS[key] = task
    return task


class _IterationCounter:
    """Progress callback of the planner: remembers the iterations of every search."""

    def __init__(self) -> None:
        self.by_search: dict[int, int] = {}

    def __call__(self, search) -> None:
        self.by_search[id(search)] = search.stats.iterations

    @property
    def total(self) -> int:
        return sum(self.by_search.values())


def judged(job: Job, trajectory) -> tuple[bool, str, float]:
    """(consistent, why not, judge wall time s): the judge process's verdict on
    ``trajectory`` written to a file (removed after the judgement)."""
    from stratgraph_cli.formats.trajectory import save_trajectory

    label = re.sub(r"[^A-Za-z0-9._-]+", "_", job.experiment)
    handle, path = tempfile.mkstemp(prefix=f"stratgraph-{label}-{job.seed}-", suffix=".json")
    os.close(handle)
    try:
        save_trajectory(trajectory, path)
        reply = judge_file(path, job.strategy_file, job.strategy_name, job.robot, job.scene)
    finally:
        Path(path).unlink(missing_ok=True)
    if reply.get("planning_loaded"):
        return False, "judge: planning code is loaded in the judge process", float(reply["seconds"])
    verdict, why = reply["verdict"], reply["why"]
    return verdict == "consistent", "" if verdict == "consistent" else f"judge: {why}", float(reply["seconds"])


def run_ours(job: Job, task: Task) -> BenchRun:
    """TDCSP-RRT or the plain RRT (``job.planner``) on ``task``, judged by the judge process."""
    from stratgraph_cli.planning import plan

    counter = _IterationCounter()
    started, cpu = wallclock.monotonic(), wallclock.process_time()
    try:
        trajectory = plan(task.tdcsp, task.robot, task.scene, seed=job.seed, timeout=job.timeout,
                          planner=job.planner, pieces=task.pieces, progress=counter,
                          gate=refutation if job.gated else PLANNER_GATE)
    except PlanningFailed as exc:
        return BenchRun(job.experiment, job.planner, job.seed, wallclock.monotonic() - started, counter.total,
                        False, None, exc.reason or str(exc), "failed", wallclock.process_time() - cpu,
                        failure=failure_kind(exc))
    cpu = wallclock.process_time() - cpu
    info = trajectory.planner
    consistent, why, judge_time = judged(job, trajectory)
    length = float(np.linalg.norm(np.diff(trajectory.positions, axis=0), axis=1).sum())
    return BenchRun(job.experiment, job.planner, job.seed, float(info.wall_time), int(info.iterations),
                    True, consistent, why, "ok" if consistent else "failed", cpu, int(sum(info.tree_sizes)),
                    length, judge_time=judge_time)


def _planner(name: str) -> Planner:
    """The :class:`~stratgraph_cli.planning.protocol.Planner` a job names."""
    if name == "ompl":
        from stratgraph_cli.peers.ompl import run_peer

        return run_peer
    return run_ours


def run_job(job: Job) -> BenchRun:
    """Run one job; never raises (bad input and crashes come back as a status)."""
    started = wallclock.monotonic()
    try:
        cold = (job.strategy_file, job.strategy_name, job.robot, job.scene) not in _TASKS
        task = load_task(job.strategy_file, job.strategy_name, job.robot, job.scene)
        loaded = wallclock.monotonic() - started
        result = _planner(job.planner)(job, task)
        fields = {f.name: getattr(result, f.name) for f in dataclasses.fields(result)}
        fields.update(cold=cold, load_time=loaded if cold else None)
        return BenchRun(**fields)
    except PlanningFailed as exc:
        return BenchRun(job.experiment, job.planner, job.seed, wallclock.monotonic() - started, 0, False, None,
                        exc.reason or str(exc), "failed")
    except InputError as exc:
        return BenchRun(job.experiment, job.planner, job.seed, wallclock.monotonic() - started, 0, False, None,
                        str(exc), "input")
    except Exception as exc:  # a bug: report it with its place, keep the benchmark going
        where = traceback.extract_tb(exc.__traceback__)[-1]
        return BenchRun(job.experiment, job.planner, job.seed, wallclock.monotonic() - started, 0, False, None,
                        f"{type(exc).__name__}: {exc} ({Path(where.filename).name}:{where.lineno})", "crash")
