"""``plan`` refuses a start configuration it cannot leave at once (exit 2, one line naming
the cause) instead of searching its whole timeout; ``scene check`` reports the same start
as a failed check (exit 1), since finding it is that command's job."""

from __future__ import annotations

from typer.testing import CliRunner

from stratgraph_cli import resources
from stratgraph_cli.cli.main import app

runner = CliRunner()
POUR_IN = resources.strategies_dir() / "pour_in.sg"
PANDA_POUR = resources.scenes_dir() / "panda_pour.yaml"
WALL = "xyz: [0.5, -0.65, 0.4]"


def _scene(tmp_path, old: str, new: str):
    text = PANDA_POUR.read_text()
    assert old in text
    path = tmp_path / "scene.yaml"
    path.write_text(text.replace(old, new))
    return path


def _plan(scene, tmp_path):
    return runner.invoke(app, ["plan", str(POUR_IN), "-s", str(scene), "--timeout", "60", "-o", str(tmp_path / "t.json")])


def test_plan_refuses_a_start_in_collision_at_once(tmp_path):
    scene = _scene(tmp_path, WALL, "xyz: [0.4, 0.15, 0.4]")  # the wall through the arm
    result = _plan(scene, tmp_path)
    assert result.exit_code == 2, result.output
    (line,) = result.stderr.strip().splitlines()
    assert line.startswith(f"stratgraph: error: {scene}: start configuration in collision:") and "wall" in line
    assert not (tmp_path / "t.json").exists()
    check = runner.invoke(app, ["scene", "check", str(scene)])
    assert check.exit_code == 1 and "in collision" in check.stderr


def test_plan_refuses_a_start_outside_the_joint_limits(tmp_path):
    scene = _scene(tmp_path, "panda_joint4: -2.9218", "panda_joint4: 0.5")  # joint 4 of the panda stays below 0
    result = _plan(scene, tmp_path)
    assert result.exit_code == 2, result.output
    (line,) = result.stderr.strip().splitlines()
    assert line.startswith(f"stratgraph: error: {scene}: start: panda_joint4") and "outside" in line
    assert runner.invoke(app, ["scene", "check", str(scene)]).exit_code == 1
