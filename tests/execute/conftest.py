"""Fixtures of the execution tests: the force grasp for the Barrett hand, its stored plan,
executed in the ur5-barrett's scene with the hand allowed to touch the table (the contact
its force condition feels)."""

from __future__ import annotations

from pathlib import Path

import pytest

from stratgraph_cli import resources
from stratgraph_cli.pipeline import Task
from stratgraph_cli.planning import plan

pytest.importorskip("mujoco")

FORCE_GRASP = str(resources.strategies_dir() / "force_grasp_barrett.sg")
PLAN = Path(__file__).parent / "data" / "force_grasp_barrett_plan.json"


@pytest.fixture(scope="session")
def contact_scene(tmp_path_factory):
    """force_grasp.yaml with G1 allowed to touch the table."""
    from stratgraph_cli.execute.contact import touchable

    return touchable(resources.scenes_dir() / "force_grasp.yaml", {"table": ["G1"]},
                     tmp_path_factory.mktemp("scene") / "force_grasp_contact.yaml")


@pytest.fixture(scope="session")
def force_grasp(contact_scene):
    """(task, trajectory) of ForceGraspBarrett on the contact scene. The plan is stored
    (data/force_grasp_barrett_plan.json: planned on force_grasp.yaml, seed 16, its regions
    drawn in by 3 mm and 8°, a tip's region about the box by half its radius, as the Row C
    bench plans; re-planned when the grasp arc's hand was made to keep pointing down): the planner's later
    pieces depend on its wall clock, and MuJoCo is deterministic, so a stored plan makes
    every run of these tests the same run."""
    from stratgraph_cli.formats.trajectory import load_trajectory

    return Task.create(FORCE_GRASP, "ur5-barrett", str(contact_scene)), load_trajectory(PLAN)


@pytest.fixture(scope="session")
def planned_force_grasp():
    """(task, trajectory) of force_grasp.sg (the hand-independent strategy), planned now."""
    task = Task.create(resources.strategies_dir() / "force_grasp.sg", "ur5-barrett")
    return task, plan(task.tdcsp, task.robot, task.scene, seed=0, timeout=120.0, pieces=task.pieces)


@pytest.fixture(scope="session")
def back_off_task():
    """The task of ForceGraspWithBackOff: two conditional arcs leave ``descending``."""
    return Task.create(resources.strategies_dir() / "force_grasp_priorities.sg", "ur5-barrett")
