"""The bench's success column is the judge process's verdict on the trajectory file the
planner wrote: refuted and unverified runs are failures; cold runs are told from warm
ones; success rates carry their Wilson 95 % interval."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from stratgraph_cli.bench.experiment import resolve_experiments
from stratgraph_cli.bench.report import summarise, wilson
from stratgraph_cli.bench.results import BenchRun
from stratgraph_cli.bench import runs
from stratgraph_cli.bench.runs import judged, load_task, run_job
from stratgraph_cli.planning import plan
from stratgraph_cli.planning.protocol import Job

from bench_data import GOOD


def _job(write_experiment, seed: int = 0) -> Job:
    (e,) = resolve_experiments([str(write_experiment(GOOD))])
    return Job(e.name, "tdcsp-rrt", seed, 10.0, str(e.strategy_file), e.strategy_name, e.robot, str(e.scene))


def test_a_run_is_judged_in_the_judge_process_and_the_first_of_its_experiment_is_cold(write_experiment,
                                                                                        monkeypatch):
    monkeypatch.setattr(runs, "_TASKS", {})  # a worker process that has run nothing yet
    first, second = run_job(_job(write_experiment, 0)), run_job(_job(write_experiment, 1))
    assert first.status == "ok" and first.verified is True and first.success, first.reason
    assert first.judge_time > 0 and first.cold is True and first.load_time > 0
    assert second.cold is False and second.load_time is None  # the task was loaded by the first run


def test_a_trajectory_the_judge_refutes_is_a_failure_whatever_the_planner_said(write_experiment):
    job = _job(write_experiment)
    task = load_task(job.strategy_file, job.strategy_name, job.robot, job.scene)
    trajectory = plan(task.tdcsp, task.robot, task.scene, seed=0, timeout=10, pieces=task.pieces)
    assert judged(job, trajectory)[0] is True
    positions = trajectory.positions.copy()
    positions[len(positions) // 2:, 0] += 2.5  # the first joint jumps 2.5 rad mid-way
    consistent, why, seconds = judged(job, dataclasses.replace(trajectory, positions=positions))
    assert consistent is False and why.startswith("judge: ") and seconds > 0


def test_a_force_conditioned_strategy_comes_back_unverified_and_counts_as_a_failure():
    (e,) = resolve_experiments(["G-panda-force-grasp"])
    result = run_job(Job(e.name, "tdcsp-rrt", 0, e.timeout, str(e.strategy_file), e.strategy_name, e.robot,
                         str(e.scene)))
    assert result.solved and result.verified is False and not result.success
    assert result.reason.startswith("judge: unverified: F1.f") and "force model" in result.reason
    (summary,) = summarise([result])
    assert summary.unverified == 1 and summary.successes == 0


@pytest.mark.parametrize("successes, runs, low, high", [
    (0, 10, 0.0, 27.75), (10, 10, 72.25, 100.0), (99, 100, 94.55, 99.82), (100, 100, 96.30, 100.0),
    (90, 100, 82.56, 94.48)])
def test_wilson_intervals_match_the_published_values(successes, runs, low, high):
    got = wilson(successes, runs)
    assert got == pytest.approx((low, high), abs=0.01)


def _run(seed: int, time: float, cold: bool, success: bool = True) -> BenchRun:
    return BenchRun("X", "tdcsp-rrt", seed, time, 1, True, success, "" if success else "judge: collision a – b",
                    "ok" if success else "failed", time, cold=cold, judge_time=0.5)


def test_a_summary_gives_quartiles_and_cold_and_warm_medians_apart():
    runs = [_run(0, 2.0, True), _run(1, 0.1, False), _run(2, 0.2, False), _run(3, 0.3, False),
            _run(4, 9.0, False, success=False)]
    (s,) = summarise(runs)
    assert (s.runs, s.successes, s.cold_runs) == (5, 4, 1)
    assert s.cold_median == 2.0 and s.warm_median == 0.2 and s.median == pytest.approx(0.25)
    assert s.quartiles == pytest.approx((0.175, 0.725))
    assert s.interval == pytest.approx(wilson(4, 5)) and s.judge_median == 0.5
    assert s.failures == ("judge: collision a – b",) and np.isclose(s.success_rate, 80.0)
