"""``scene check`` and ``robot check`` report like every other command: ``--format text``
(problems on stderr, the summary on stdout), ``json`` (one object) or ``github``
(one annotation per problem), on stdout or into ``-o FILE``; exit 1 when a problem is found."""

from __future__ import annotations

import json

from typer.testing import CliRunner

from stratgraph_cli import resources
from stratgraph_cli.cli.main import app

runner = CliRunner()
PANDA_POUR = resources.scenes_dir() / "panda_pour.yaml"


def _bad_scene(tmp_path):
    """The panda pour-in scene with its wall moved through the arm's start."""
    text = PANDA_POUR.read_text()
    path = tmp_path / "scene.yaml"
    path.write_text(text.replace("xyz: [0.5, -0.65, 0.4]", "xyz: [0.4, 0.15, 0.4]"))
    return path


def test_a_good_scene_in_json_says_ok_with_its_summary(tmp_path):
    result = runner.invoke(app, ["scene", "check", str(PANDA_POUR), "--format", "json"])
    assert result.exit_code == 0, result.output
    report = json.loads(result.stdout)
    assert report["kind"] == "scene" and report["ok"] is True and report["problems"] == []
    assert report["summary"].startswith(f"scene {PANDA_POUR}: ok")


def test_a_scene_in_collision_in_every_format(tmp_path):
    scene = _bad_scene(tmp_path)
    text = runner.invoke(app, ["scene", "check", str(scene)])
    assert text.exit_code == 1 and "in collision" in text.stderr and "ok" not in text.stdout
    as_json = runner.invoke(app, ["scene", "check", str(scene), "--format", "json"])
    report = json.loads(as_json.stdout)
    assert as_json.exit_code == 1 and report["ok"] is False and any("in collision" in p for p in report["problems"])
    github = runner.invoke(app, ["scene", "check", str(scene), "--format", "github"])
    lines = github.stdout.splitlines()
    assert github.exit_code == 1 and lines and all(line.startswith(f"::error file={scene},") for line in lines)


def test_a_report_goes_into_the_output_file_as_json_by_its_suffix(tmp_path):
    out = tmp_path / "robot.json"
    result = runner.invoke(app, ["robot", "check", "panda", "-o", str(out)])
    assert result.exit_code == 0, result.output
    report = json.loads(out.read_text())
    assert report["kind"] == "robot" and report["ok"] is True and report["summary"].startswith("robot panda: ok")
    assert result.stdout == "" and f"wrote {out}" in result.stderr
