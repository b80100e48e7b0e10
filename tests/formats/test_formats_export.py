"""Exports of a trajectory: CSV columns, MCAP read back by the recording reader (joint states
and object poses as the scene's kinematics places them), a self-contained HTML animation;
the export command's formats and exit codes."""

from __future__ import annotations

import csv
import io
import json
import re

import numpy as np
import pytest
from typer.testing import CliRunner

from stratgraph_cli import resources
from stratgraph_cli.cli.main import app
from stratgraph_cli.formats.export_csv import export_csv
from stratgraph_cli.formats.export_html import export_html
from stratgraph_cli.formats.export_mcap import export_mcap
from stratgraph_cli.formats.mcap_reader import read_recording
from stratgraph_cli.world.scene import default_scene, load_scene
from stratgraph_cli.formats.trajectory import PlannerInfo, Trajectory, save_trajectory
from stratgraph_cli.lang.compiler import load_tdcsp
from stratgraph_cli.world import load_robot

POUR_IN = resources.strategies_dir() / "pour_in.sg"


@pytest.fixture(scope="module")
def robot():
    return load_robot("kuka-schunk")


@pytest.fixture(scope="module")
def scene(robot):
    return load_scene(default_scene(robot), robot)


@pytest.fixture(scope="module")
def trajectory(robot, scene) -> Trajectory:
    """Both arms from the scene's start towards home in 2 s, 41 samples; made-up node times."""
    times = np.linspace(0.0, 2.0, 41)
    home = robot.configuration("home")
    s = times[:, None] / 2.0
    positions = (1 - s) * scene.start[None, :] + s * home[None, :]
    nodes = {"s": 0.0, "BringOver/cup_ready": 0.0, "above": 0.5, "tilted": 1.0, "ErectAndReturn/upright": 1.5, "t": 2.0}
    return Trajectory(robot.name, "PourIn", robot.joint_names, times, positions, nodes, PlannerInfo("test"),
                      scene=str(scene.path))


def test_csv_has_a_time_column_and_one_column_per_joint(trajectory, tmp_path):
    path = tmp_path / "out.csv"
    export_csv(trajectory, path)
    rows = list(csv.reader(io.StringIO(path.read_text())))
    assert rows[0] == ["time", *trajectory.joint_names]
    values = np.array(rows[1:], dtype=float)
    assert values.shape == (len(trajectory.times), 1 + len(trajectory.joint_names))
    assert np.allclose(values[:, 0], trajectory.times) and np.allclose(values[:, 1:], trajectory.positions, atol=1e-12)


def test_mcap_holds_joint_states_and_the_scene_objects_poses(trajectory, robot, scene, tmp_path):
    path = tmp_path / "out.mcap"
    export_mcap(trajectory, robot, scene, path)
    recording = read_recording(path, {"/joint_states": "robot"})
    joints = recording.tracks["robot"].joints
    assert joints.names == trajectory.joint_names
    assert np.allclose(joints.times, trajectory.times, atol=1e-9)
    assert np.allclose(joints.positions, trajectory.positions, atol=1e-12)
    assert set(scene.objects) <= set(recording.tracks)
    for name in scene.objects:
        pose = recording.tracks[name].pose
        for k in (0, 20, 40):
            expected = scene.object_pose(name, trajectory.positions[k])
            assert np.allclose(pose.positions[k], expected[:3, 3], atol=1e-9)
            assert np.allclose(pose.rotations()[k], expected[:3, :3], atol=1e-9)
    bottle = recording.tracks["bottle"].pose.positions
    assert np.linalg.norm(bottle[-1] - bottle[0]) > 0.01  # held by H1: it moves with the arm
    table = recording.tracks["table"].pose.positions
    assert np.ptp(table, axis=0).max() == 0.0


def test_html_is_self_contained_and_embeds_the_animation(trajectory, robot, scene, tmp_path):
    path = tmp_path / "out.html"
    export_html(trajectory, robot, scene, path, load_tdcsp(POUR_IN))
    page = path.read_text()
    assert not re.search(r"https?://", page) and "<script src" not in page and "<link" not in page
    assert 'id="play"' in page and 'id="slider"' in page
    anim = json.loads(re.search(r"const ANIM = (\{.*?\});\n", page).group(1))
    assert anim["times"] == pytest.approx(list(trajectory.times), abs=1e-4)
    assert len(anim["placements"]) == len(trajectory.times)
    assert all(len(frame) == len(anim["local"]) for frame in anim["placements"])
    labels = {r["label"] for r in anim["regions"]}
    assert "bottle.opening.r in cup.opening" in labels
    assert "bottle.r in Sphere(r0 = 0 mm, r1 = 20 mm) at start(bottle)" in labels  # motion 5: back to the start
    spans = {(r["from"], r["to"]) for r in anim["regions"] if r["label"] == "bottle.opening.r in cup.opening"}
    assert spans == {(0.5, 0.5), (0.5, 1.0), (1.0, 1.5)}  # node above, the tilt, the erection (node times)


def test_the_export_command_picks_the_format_by_suffix(trajectory, tmp_path):
    source = tmp_path / "pour.traj.json"
    save_trajectory(trajectory, source)
    runner = CliRunner()
    for suffix in (".csv", ".mcap", ".html"):
        out = tmp_path / f"pour{suffix}"
        result = runner.invoke(app, ["export", str(source), str(POUR_IN), "-o", str(out)])
        assert result.exit_code == 0, result.output
        assert out.stat().st_size > 0
    bad = runner.invoke(app, ["export", str(source), "-o", str(tmp_path / "pour.bag")])
    assert bad.exit_code == 2 and all(s in bad.output for s in (".csv", ".mcap", ".html"))
    assert not (tmp_path / "pour.bag").exists()
    missing = runner.invoke(app, ["export", str(tmp_path / "none.json"), "-o", str(tmp_path / "x.csv")])
    assert missing.exit_code == 2 and "no such file" in missing.output
