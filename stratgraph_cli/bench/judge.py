"""Verify's verdict: the planner's gate, and the bench's success column from a judge process.

:func:`refutation` is the :class:`~stratgraph_cli.planning.acceptance.Gate` the
commands hand to the planner (in the planner's process). :func:`judge_file` decides
whether a bench run counts as a success: the trajectory file the planner wrote is judged
by :mod:`stratgraph_cli.verify.worker` in a process of its own (one per bench worker,
started on first use), which never loads planning code and loads the strategy, robot
and scene from their files anew for every judgement, so nothing the planner built or
cached takes part in the verdict.
"""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np

from stratgraph_cli.formats.trajectory import PickUp, PlannerInfo, Trajectory
from stratgraph_cli.model.tdcsp import TDCSP


def refutation(tdcsp: TDCSP, robot, scene, times: np.ndarray, positions: np.ndarray,
               node_times: dict[str, float], pick_ups: list[PickUp] = ()) -> str | None:
    """Why ``verify`` refutes the path (times s, full robot positions) against ``tdcsp``
    in ``scene`` (objects held as in the scene, then as ``pick_ups`` say), or None when
    it accepts it."""
    from stratgraph_cli.verify import verify_trajectory

    trajectory = Trajectory(robot.name, tdcsp.strategy, tuple(robot.joint_names), np.asarray(times),
                            np.asarray(positions), dict(node_times), PlannerInfo("gate"), [],
                            str(scene.path), list(pick_ups))
    # a piece starts where and when the previous one ended (its times, and the windows,
    # are on the strategy's clock); the planner cannot plan what the verifier cannot
    # evaluate (forces), so only an inconsistent path is refuted here
    report = verify_trajectory(trajectory, tdcsp, robot, scene, start=np.asarray(positions)[0], origin=0.0)
    return None if report.verdict != "inconsistent" else report.first_issue()


class JudgeProcess:
    """A ``python -m stratgraph_cli.verify.worker`` process, started on first use and
    started again when it died."""

    def __init__(self) -> None:
        self._process: subprocess.Popen | None = None

    def _running(self) -> subprocess.Popen:
        if self._process is None or self._process.poll() is not None:
            self._process = subprocess.Popen([sys.executable, "-m", "stratgraph_cli.verify.worker"],
                                             stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True, bufsize=1)
        return self._process

    def ask(self, request: dict) -> dict:
        """The judge's reply to ``request`` (see :mod:`stratgraph_cli.verify.worker`); a
        judge that dies answers ``error``."""
        process = self._running()
        try:
            process.stdin.write(json.dumps(request) + "\n")
            process.stdin.flush()
            line = process.stdout.readline()
        except (BrokenPipeError, OSError):
            line = ""
        if not line:
            code = process.wait()
            return {"verdict": "error", "why": f"the judge process ended (exit {code})", "branches": 0,
                    "seconds": 0.0, "planning_loaded": False}
        return json.loads(line)

    def close(self) -> None:
        if self._process is not None and self._process.poll() is None:
            self._process.stdin.close()
            self._process.wait()
        self._process = None


_JUDGE = JudgeProcess()


def judge_file(trajectory: str, strategy_file: str, strategy_name: str | None, robot: str, scene: str) -> dict:
    """The judge process's verdict on the ``trajectory`` file as a plan of the strategy
    ``strategy_name`` of ``strategy_file`` by ``robot`` in ``scene``."""
    return _JUDGE.ask({"trajectory": trajectory, "strategy": strategy_file, "name": strategy_name,
                       "robot": robot, "scene": scene})
