"""A trajectory file or a recording judged against a strategy: what ``verify`` runs."""

from __future__ import annotations

import os
from dataclasses import dataclass, field
from pathlib import Path

from stratgraph_cli.problem.recorded import RecordedTask
from stratgraph_cli.problem.task import Task
from stratgraph_cli.verify import (JOINT_STATES_SUBJECT, JOINT_STATES_TOPIC, Report, recording_metadata, render,
                                   verify_branches, verify_recording, verify_trajectory)

__all__ = ["Judgement", "judge_recording", "judge_trajectory", "render"]


@dataclass
class Judgement:
    """The verifier's report on a trajectory or recording and, for a planned trajectory,
    one report per branch (``branches``: (branch, report) pairs)."""
    report: Report
    branches: list[tuple[object, Report]] = field(default_factory=list)

    @property
    def exit_code(self) -> int:
        """0 consistent (the path and every branch), 1 inconsistent or unverified."""
        return max([self.report.exit_code, *(r.exit_code for _, r in self.branches)])


def judge_trajectory(source: str | os.PathLike, strategy: str | os.PathLike, *, name: str | None = None,
                     robot: str | None = None, scene: str | os.PathLike | None = None,
                     resolution: float) -> Judgement:
    """The trajectory JSON at ``source`` and its branches judged against the strategy ``name``
    of the file ``strategy`` (robot and scene default to the trajectory's) at grid step
    ``resolution`` (s)."""
    from stratgraph_cli.formats.trajectory import load_trajectory

    trajectory = load_trajectory(Path(source))
    task = Task.for_trajectory(trajectory, strategy, name=name, robot=robot, scene=scene, source=source)
    report = verify_trajectory(trajectory, task.tdcsp, task.robot, task.scene, resolution, str(source))
    if name is None and trajectory.strategy and trajectory.strategy != task.tdcsp.strategy:
        report.notes.append(f"the trajectory is of strategy {trajectory.strategy}, which {Path(strategy).name} "
                            f"does not define; it is judged against {task.tdcsp.strategy} (--name chooses)")
    branches = verify_branches(trajectory, task.strategy.graph, task.robot, task.scene, resolution, str(source))
    return Judgement(report, branches)


def judge_recording(source: str | os.PathLike, strategy: str | os.PathLike, mapping: dict[str, str], *,
                    name: str | None = None, robot: str | None = None, scene: str | os.PathLike | None = None,
                    resolution: float) -> Judgement:
    """The MCAP recording at ``source`` judged against the strategy ``name`` of the file
    ``strategy``; ``mapping`` (topic or frame → subject) says what each channel is (the
    robot's joint states are always the robot's); robot, scene and strategy default to the
    recording's ``stratgraph`` metadata."""
    mapping = {JOINT_STATES_TOPIC: JOINT_STATES_SUBJECT, **mapping}
    run = RecordedTask.load(source, strategy, recording_metadata(source), mapping, name=name, robot=robot,
                            scene=scene)
    return Judgement(verify_recording(run.recording, run.tdcsp, run.kb, run.robot, run.scene, resolution,
                                      str(source), run.bindings, run.pick_ups))
