"""The judge trusts nothing a trajectory file says about the world: pick-ups are checked
against the strategy and the scene (what may be picked up, by whom, when, at which grasp),
the first sample must be the scene's start, and lying objects must rest on their supports."""

from __future__ import annotations

import copy
import json
from dataclasses import replace

import numpy as np
from typer.testing import CliRunner

from stratgraph_cli.cli.main import app
from stratgraph_cli.formats.trajectory import PickUp, save_trajectory
from stratgraph_cli.pose import Pose
from stratgraph_cli.world.scene import load_scene
from stratgraph_cli.verify import verify_trajectory

from verify_data import POUR_IN

runner = CliRunner()


def _raised_table(scene, tmp_path, by: float = 0.1):
    """The pour-in kitchen with its table ``by`` m higher."""
    text = scene.path.read_text().replace("table: {type: Table, pose: {xyz: [0.85, 0.0, 0.0]",
                                          f"table: {{type: Table, pose: {{xyz: [0.85, 0.0, {by}]")
    assert f"0.85, 0.0, {by}]" in text
    path = tmp_path / "raised.yaml"
    path.write_text(text)
    return path


def _honest_grasp(robot, scene, by: str, name: str, q: np.ndarray) -> Pose:
    """The object's pose in the tip frame of ``by`` at ``q``: the grasp a forger would claim."""
    tip = robot.frame_pose(robot.manipulators[by].tip_id, q)
    return Pose.from_matrix(np.linalg.solve(tip, scene.object(name).pose.matrix()))


def test_a_raised_table_is_not_hidden_by_a_claimed_pick_up_of_it(planned, tdcsp, robot, scene, tmp_path):
    path = _raised_table(scene, tmp_path)
    raised = load_scene(path, robot)
    report = verify_trajectory(planned, tdcsp, robot, raised)
    assert report.verdict == "inconsistent"
    forged = copy.deepcopy(planned)
    q0 = np.asarray(raised.start, dtype=float)
    forged.pick_ups = [PickUp("table", "G2", 0.0, _honest_grasp(robot, raised, "G2", "table", q0))]
    claimed = verify_trajectory(forged, tdcsp, robot, raised)
    assert claimed.verdict == "inconsistent"
    assert any("judged in" in note and "raised.yaml" in note for note in claimed.notes)  # not the file's scene
    (pick,) = [i for i in claimed.issues if i.kind == "pick-up"]
    assert pick.what.startswith("table by G2") and "never constrains where table is" in pick.detail
    # from the command line, the forged file exits 1
    source = tmp_path / "forged.json"
    save_trajectory(forged, source)
    result = runner.invoke(app, ["verify", str(source), str(POUR_IN), "--scene", str(path), "--format", "json"])
    assert result.exit_code == 1, result.output
    assert json.loads(result.output)["verdict"] == "inconsistent"


def test_a_lying_object_sunk_into_its_support_is_found(planned, tdcsp, robot, scene, tmp_path):
    """The tray stands on the table top; with the table 1 cm higher it lies 1 cm inside it."""
    report = verify_trajectory(planned, tdcsp, robot, load_scene(_raised_table(scene, tmp_path, 0.01), robot))
    (resting,) = [i for i in report.issues if i.kind == "resting"]
    assert resting.what == "table – tray" and abs(resting.amount - 0.01) < 1e-3
    assert report.verdict == "inconsistent"
    assert not [i for i in verify_trajectory(planned, tdcsp, robot, scene).issues if i.kind == "resting"]


def test_a_trajectory_that_does_not_start_at_the_scenes_start_is_rejected(trajectory, tdcsp, robot, scene):
    k = trajectory.joint_names.index("G1_index_prox")
    trajectory.positions[:, k] += 0.6  # every row, so the path itself is smooth
    report = verify_trajectory(trajectory, tdcsp, robot, scene)
    assert report.verdict == "inconsistent"
    (start,) = [i for i in report.issues if i.kind == "start"]
    assert start.what == "G1_index_prox" and abs(start.amount - 0.6) < 1e-9
    # a start within the tolerance (1 mrad) is the start
    nudged = copy.deepcopy(trajectory)
    nudged.positions[:, k] -= 0.6 - 5e-4
    assert not [i for i in verify_trajectory(nudged, tdcsp, robot, scene).issues if i.kind == "start"]


def _pick_up_issue(robot, scene, tdcsp, trajectory, **change):
    (pick,) = trajectory.pick_ups
    forged = copy.deepcopy(trajectory)
    forged.pick_ups = [replace(pick, **change)]
    report = verify_trajectory(forged, tdcsp, robot, scene)
    assert report.verdict == "inconsistent"
    return [i for i in report.issues if i.kind == "pick-up"]


def test_a_pick_up_is_checked_against_the_scene_and_the_strategy(force_grasp):
    robot, scene, _, tdcsp, trajectory = force_grasp
    (pick,) = trajectory.pick_ups
    assert not [i for i in verify_trajectory(trajectory, tdcsp, robot, scene).issues if i.kind == "pick-up"]
    # by a manipulator the scene does not let touch the box
    (issue,) = _pick_up_issue(robot, scene, tdcsp, trajectory, by="H1")
    assert "does not allow H1 to touch box" in issue.detail
    # at a grasp 5 cm off where the box lies relative to the hand
    shifted = Pose(tuple(np.add(pick.grasp.xyz, (0.0, 0.0, 0.05))), pick.grasp.rpy)
    (issue,) = _pick_up_issue(robot, scene, tdcsp, trajectory, grasp=shifted)
    assert "mm and" in issue.detail and "away from where it lies" in issue.detail
    # at the start, where the hand is far from the box
    (issue,) = _pick_up_issue(robot, scene, tdcsp, trajectory, time=float(trajectory.times[0]))
    assert "mm from box" in issue.detail
    # of an object the scene does not have: bad input
    try:
        _pick_up_issue(robot, scene, tdcsp, trajectory, object="anvil")
    except Exception as exc:  # the scene phases refuse it, naming the object
        assert "anvil" in str(exc)
