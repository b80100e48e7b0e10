"""Many perturbed executions of one plan, through an :class:`~stratgraph_cli.planning.protocol.Executor`.

A :class:`TrialJob` is picklable (file names, the perturbations, a seed), so the bench's
local process pool or a Dask cluster can run :func:`run_trial` on it. Each trial draws
its world from its own seed (``base seed + trial index``), executes the plan once and
returns a :class:`TrialResult`; :func:`summarise` counts successes, arc firings and
timing. A trial's recording is written when the job names a file for it; with ``judge``
the recording is verified (``stratgraph verify``'s verdict, the independent judge: the
executor's own success is that the strategy's target was reached in time).
"""

from __future__ import annotations

import tempfile
from collections import Counter
from dataclasses import asdict, dataclass, field
from functools import lru_cache
from pathlib import Path

from stratgraph_cli.execute.perturb import Perturbation, draw


@dataclass(frozen=True)
class TrialJob:
    """One execution to run: the plan ``trajectory`` of ``strategy`` on ``robot`` in ``scene``."""

    strategy_file: str
    strategy_name: str | None
    robot: str
    scene: str | None
    trajectory: str
    perturbations: tuple[Perturbation, ...]
    seed: int
    recording: str | None = None  #: MCAP path, or None
    wall_limit: float = 600.0  #: s
    judge: bool = False  #: verify the run's recording (the independent judge)
    replan: bool = False  #: plan the rest on the spot when a conditional arc fires


@dataclass
class TrialResult:
    """What one trial gave; ``firings`` lists ``source -> target`` of every arc that fired."""

    seed: int
    success: bool
    reason: str
    firings: list[str] = field(default_factory=list)
    sim_time: float = 0.0  #: s simulated
    wall_time: float = 0.0  #: s of the control loop
    cpu_time: float = 0.0  #: s
    offsets: dict[str, list[float]] = field(default_factory=dict)  #: object → real − modelled position (m)
    recording: str | None = None
    events: list[dict] = field(default_factory=list)
    verdict: str | None = None  #: verify's verdict of the recording (consistent, inconsistent, unverified)
    refuted_by: str | None = None  #: verify's first issue when it is not consistent

    def to_dict(self) -> dict:
        return asdict(self)


@lru_cache(maxsize=4)
def _task_and_plan(strategy_file: str, strategy_name: str | None, robot: str, scene: str | None, trajectory: str):
    from stratgraph_cli.formats.trajectory import load_trajectory
    from stratgraph_cli.problem import Task

    return Task.create(strategy_file, robot, scene, name=strategy_name), load_trajectory(trajectory)


def run_trial(job: TrialJob) -> TrialResult:
    """Execute one trial (top level, picklable: executors call it in their workers); never
    raises: bad input or a crash is a failed trial whose reason says so."""
    from stratgraph_cli.errors import StratgraphError

    try:
        return _run_trial(job)
    except StratgraphError as exc:
        return TrialResult(job.seed, False, f"input: {exc}")
    except Exception as exc:  # a bug: the trial fails with its cause, the others go on
        return TrialResult(job.seed, False, f"crash: {type(exc).__name__}: {exc}")


def _run_trial(job: TrialJob) -> TrialResult:
    from stratgraph_cli.execute.record import write_recording
    from stratgraph_cli.execute.run import execute

    task, trajectory = _task_and_plan(job.strategy_file, job.strategy_name, job.robot, job.scene, job.trajectory)
    overrides = draw(list(job.perturbations), task.scene, job.seed)
    execution = execute(task, trajectory, overrides, wall_limit=job.wall_limit, replan=job.replan)
    verdict = refuted_by = None
    if job.recording is not None:
        write_recording(task, execution, job.recording)
    if job.judge:
        with tempfile.TemporaryDirectory() as folder:
            path = job.recording or write_recording(task, execution, Path(folder) / f"trial_{job.seed}.mcap")
            verdict, refuted_by = _judged(job, path)
    offsets = {name: [round(float(a - b), 6) for a, b in zip(o.pose.xyz, task.scene.objects[name].pose.xyz)]
               for name, o in overrides.items() if o.pose is not None}
    return TrialResult(job.seed, execution.success, execution.reason,
                       [f"{f.source} -> {f.target}" for f in execution.firings], execution.sim_time,
                       execution.wall_time, execution.cpu_time, offsets, job.recording,
                       [e.to_dict() for e in execution.events], verdict, refuted_by)


def _judged(job: TrialJob, path) -> tuple[str, str | None]:
    """verify's verdict of a recording, and its first issue (the judge shares nothing with the executor)."""
    from stratgraph_cli.problem import RecordedTask
    from stratgraph_cli.verify import JOINT_STATES_SUBJECT, JOINT_STATES_TOPIC, recording_metadata, verify_recording

    loaded = RecordedTask.load(path, job.strategy_file, recording_metadata(path),
                               {JOINT_STATES_TOPIC: JOINT_STATES_SUBJECT}, name=job.strategy_name)
    report = verify_recording(loaded.recording, loaded.tdcsp, loaded.kb, loaded.robot, loaded.scene,
                              source=str(path), bindings=loaded.bindings, pick_ups=loaded.pick_ups).to_dict()
    issue = next(iter(report["issues"]), None)
    first = None if issue is None else f"{issue['kind']}: {issue['what']}" + (
        f" at {issue['start']:.3f} s" if issue.get("start") is not None else "")
    return report["verdict"], first if report["verdict"] != "consistent" else None


@dataclass
class Summary:
    """Success rate, arc firings and timing of a set of trials."""

    trials: int
    successes: int
    firings: dict[str, int]  #: arc → trials in which it fired
    fired_in_every_success: dict[str, bool]
    failures: dict[str, int]  #: reason → trials
    verdicts: dict[str, int]  #: verify's verdict → trials (empty when not judged)
    sim_time: float  #: s simulated, all trials
    wall_time: float  #: s of the control loops, all trials
    cpu_time: float  #: s, all trials

    @property
    def success_rate(self) -> float:
        return self.successes / self.trials if self.trials else 0.0

    @property
    def real_time_factor(self) -> float:
        """Simulated seconds per second of the control loop's wall time."""
        return self.sim_time / self.wall_time if self.wall_time > 0 else 0.0

    def to_dict(self) -> dict:
        out = asdict(self)
        out["success_rate"] = self.success_rate
        out["real_time_factor"] = self.real_time_factor
        return out


def summarise(results: list[TrialResult]) -> Summary:
    """The :class:`Summary` of ``results``."""
    fired = Counter(arc for r in results for arc in set(r.firings))
    successes = [r for r in results if r.success]
    return Summary(
        trials=len(results), successes=len(successes), firings=dict(fired),
        fired_in_every_success={arc: all(arc in r.firings for r in successes) for arc in fired},
        failures=dict(Counter(_reason_kind(r.reason) for r in results if not r.success)),
        verdicts=dict(Counter(r.verdict for r in results if r.verdict is not None)),
        sim_time=sum(r.sim_time for r in results), wall_time=sum(r.wall_time for r in results),
        cpu_time=sum(r.cpu_time for r in results))


def _reason_kind(reason: str) -> str:
    """A failure's reason without its times (so that like failures count together)."""
    head = reason.split(": entered at")[0]
    return head


def check_simulator() -> None:
    """InputError when MuJoCo (the ``sim`` extra) is missing, before anything is planned."""
    try:
        import mujoco  # noqa: F401
    except ImportError:
        from stratgraph_cli.errors import InputError

        raise InputError("stratgraph simulate needs MuJoCo: pip install 'stratgraph[sim]'") from None


def check_executable(task) -> None:
    """InputError when the task's conditions cannot be sensed (e.g. a force condition on a
    robot without that wrench sensor), before anything is planned or simulated."""
    from stratgraph_cli.execute.monitor import Monitor

    Monitor(task.tdcsp, task.robot, task.scene, task.bindings)


def run_trials(executor, jobs: list[TrialJob], on_result=None) -> list[TrialResult]:
    """Run ``jobs`` on ``executor`` (local pool or Dask); results in job order."""
    return executor.run(run_trial, jobs, on_result)
