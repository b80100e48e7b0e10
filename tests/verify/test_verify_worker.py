"""The judge process (`python -m stratgraph_cli.verify.worker`): one JSON verdict per
request line, from the files alone, without loading any planning code."""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pytest

from stratgraph_cli import resources
from stratgraph_cli.formats.trajectory import PlannerInfo, Trajectory, save_trajectory
from stratgraph_cli.pipeline import load_world
from stratgraph_cli.verify.report import KINDS

PANDA_SCENE = resources.scenes_dir() / "panda_constrained.yaml"


def _ask(*requests: dict | str) -> list[dict]:
    lines = "".join((r if isinstance(r, str) else json.dumps(r)) + "\n" for r in requests)
    done = subprocess.run([sys.executable, "-m", "stratgraph_cli.verify.worker"], input=lines, text=True,
                          capture_output=True, timeout=300, check=True)
    return [json.loads(line) for line in done.stdout.splitlines()]


@pytest.fixture(scope="module")
def reach(tmp_path_factory):
    """A strategy whose target the panda's start already meets, and a still trajectory there."""
    folder = tmp_path_factory.mktemp("worker")
    robot, scene = load_world("panda", PANDA_SCENE)
    source = folder / "stay.sg"
    source.write_text("strategy Stay() {\n    start s\n    target t\n    s -> t [0 s, 5 s]\n}\n")
    still = np.tile(np.asarray(scene.start, dtype=float), (2, 1))
    trajectory = Trajectory("panda", "Stay", tuple(robot.joint_names), np.array([0.0, 1.0]), still,
                            {"s": 0.0, "t": 1.0}, PlannerInfo("test"), [], str(PANDA_SCENE), [])
    path = folder / "still.json"
    save_trajectory(trajectory, path)
    jump = still.copy()
    jump[1, 0] += 3.0  # the first joint turns 3 rad in 1 s: past its velocity limit
    moved = folder / "jump.json"
    save_trajectory(Trajectory("panda", "Stay", tuple(robot.joint_names), np.array([0.0, 1.0]), jump,
                               {"s": 0.0, "t": 1.0}, PlannerInfo("test"), [], str(PANDA_SCENE), []), moved)
    return source, path, moved


def test_the_judge_answers_each_request_in_order_and_never_loads_planning(reach):
    source, still, jump = reach
    request = {"strategy": str(source), "name": "Stay", "robot": "panda", "scene": str(PANDA_SCENE)}
    good, bad, broken = _ask({**request, "trajectory": str(still)}, {**request, "trajectory": str(jump)},
                             "not json")
    assert good["verdict"] == "consistent" and good["why"] == "" and good["seconds"] > 0
    assert bad["verdict"] == "inconsistent" and bad["why"].startswith(KINDS)  # the first issue, named
    assert broken["verdict"] == "error" and "Expecting value" in broken["why"]
    assert not any(reply["planning_loaded"] for reply in (good, bad, broken))


def test_a_request_for_a_missing_file_is_an_error_verdict_not_a_crash(reach, tmp_path):
    source, _, _ = reach
    (reply,) = _ask({"trajectory": str(tmp_path / "none.json"), "strategy": str(source)})
    assert reply["verdict"] == "error" and "none.json" in reply["why"]
