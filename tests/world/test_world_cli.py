"""The robot, scene and view commands through the typer app (exit codes, output)."""

from __future__ import annotations

import json
import re

import stratgraph_cli.cli.main  # noqa: F401  (registers the commands)
from typer.testing import CliRunner

from stratgraph_cli import resources
from stratgraph_cli.cli.app import app

runner = CliRunner()


def test_robot_info_json():
    result = runner.invoke(app, ["robot", "info", "panda", "--format", "json"])
    assert result.exit_code == 0, result.output
    data = json.loads(result.stdout)
    assert data["name"] == "panda" and data["nq"] == 8
    assert data["manipulators"]["H1"]["tip"] == "panda_hand_tcp"
    assert data["mimic_joints"] == {"panda_finger_joint2": "panda_finger_joint1"}
    assert data["active_collision_pairs"] == 252
    joint4 = data["joints"][3]
    assert joint4["name"] == "panda_joint4" and joint4["upper"] == -0.0698


def test_robot_info_table():
    result = runner.invoke(app, ["robot", "info", "baxter"])
    assert result.exit_code == 0, result.output
    assert "right_gripper" in result.stdout and "active" in result.stdout and "head_pan" in result.stdout


def test_robot_check_ok_and_failing(tmp_path):
    ok = runner.invoke(app, ["robot", "check", "panda"])
    assert ok.exit_code == 0 and "ok" in ok.stdout
    text = (resources.robots_dir() / "panda" / "robot.yaml").read_text()
    bad = re.sub(r"home: \{panda_joint2: -0.785398", "home: {panda_joint2: 2.5", text)
    bad = bad.replace("open: {", "folded: {panda_joint2: 0.0, panda_joint4: 0.0}\n  open: {")
    (tmp_path / "robot.yaml").write_text(bad)
    result = runner.invoke(app, ["robot", "check", str(tmp_path / "robot.yaml")])
    assert result.exit_code == 1
    assert "configuration home: panda_joint2 = 2.5 outside" in result.stderr
    assert "configuration folded: panda_joint4 = 0 outside" in result.stderr


def test_robot_errors_exit_2():
    result = runner.invoke(app, ["robot", "info", "no-such-robot"])
    assert result.exit_code == 2 and "no such robot" in result.stderr


def test_scene_check(tmp_path):
    scene = resources.scenes_dir() / "panda_pour.yaml"
    ok = runner.invoke(app, ["scene", "check", str(scene), "--robot", "panda"])
    assert ok.exit_code == 0 and "ok" in ok.stdout
    colliding = scene.read_text().replace("xyz: [0.5, -0.65, 0.4]", "xyz: [0.4, 0.15, 0.4]")
    (tmp_path / "s.yaml").write_text(colliding)
    result = runner.invoke(app, ["scene", "check", str(tmp_path / "s.yaml"), "--robot", "panda"])
    assert result.exit_code == 1 and "in collision" in result.stderr and "wall" in result.stderr
    (tmp_path / "t.yaml").write_text(scene.read_text().replace("type: Glass", "type: Chalice"))
    result = runner.invoke(app, ["scene", "check", str(tmp_path / "t.yaml")])
    assert result.exit_code == 2 and "unknown object type 'Chalice'" in result.stderr


def test_view_writes_a_self_contained_page(tmp_path):
    out = tmp_path / "scene.html"
    result = runner.invoke(app, ["view", "--robot", "panda", "--scene", str(resources.scenes_dir() / "panda_pour.yaml"),
                                 "-c", "home", "-o", str(out)])
    assert result.exit_code == 0, result.output
    page = out.read_text()
    assert page.startswith("<!DOCTYPE html>") and "<canvas" in page
    assert "http://" not in page and "https://" not in page and "<script src" not in page
    data = json.loads(page.split("const DATA = ", 1)[1].split(";\n", 1)[0])
    names = {m["name"].split(" ")[0] for m in data["meshes"]}
    assert {"bottle", "glass", "table", "wall", "panda_link3"} <= names


def test_robot_check_reports_shared_and_idle_joints(tmp_path):
    text = (resources.robots_dir() / "baxter" / "robot.yaml").read_text()
    text = text.replace("joints: [left_s0, left_s1,", "joints: [right_s0, left_s1,")
    (tmp_path / "robot.yaml").write_text(text)
    result = runner.invoke(app, ["robot", "check", str(tmp_path / "robot.yaml")])
    assert result.exit_code == 1
    assert "joint right_s0 belongs to both H1 and H2" in result.stderr
    assert "H2: joint right_s0 does not move the tip left_gripper" in result.stderr


def test_view_takes_the_robot_from_the_scene(tmp_path):
    out = tmp_path / "scene.html"
    result = runner.invoke(app, ["view", "--scene", str(resources.scenes_dir() / "panda_pour.yaml"), "-o", str(out)])
    assert result.exit_code == 0, result.output
    assert "panda_link3" in out.read_text()
    result = runner.invoke(app, ["view", "-o", str(out)])
    assert result.exit_code == 2 and "give --robot NAME" in result.stderr


def test_view_to_an_unwritable_path_exits_2():
    result = runner.invoke(app, ["view", "--robot", "panda", "-o", "/proc/view.html"])
    assert result.exit_code == 2 and "/proc/view.html: cannot write" in result.stderr


def test_robot_info_prints_whole_names_and_paths():
    result = runner.invoke(app, ["robot", "info", "panda"])
    assert result.exit_code == 0
    assert "panda_finger_joint1" in result.stdout and "panda_finger_join…" not in result.stdout
    assert any(line.startswith("URDF /") and line.endswith("panda_collision.urdf") for line in result.stdout.splitlines())
