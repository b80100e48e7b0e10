"""Fixtures of the execution tests: the force grasps on the ur5-barrett, planned once."""

from __future__ import annotations

import pytest

from stratgraph_cli import resources
from stratgraph_cli.pipeline import Task
from stratgraph_cli.planning import plan

pytest.importorskip("mujoco")


def _planned(file: str, seed: int = 0):
    task = Task.create(resources.strategies_dir() / file, "ur5-barrett")
    trajectory = plan(task.tdcsp, task.robot, task.scene, seed=seed, timeout=120.0, pieces=task.pieces)
    return task, trajectory


@pytest.fixture(scope="session")
def force_grasp():
    """(task, trajectory) of ForceGrasp (force_grasp.sg) in its default scene, seed 0."""
    return _planned("force_grasp.sg")


@pytest.fixture(scope="session")
def back_off_task():
    """The task of ForceGraspWithBackOff: two conditional arcs leave ``descending``."""
    return Task.create(resources.strategies_dir() / "force_grasp_priorities.sg", "ur5-barrett")
