"""``stratgraph simulate``: bad input is one line and exit 2; a run writes its recording and
reports its trials; the exit code follows --require."""

from __future__ import annotations

import json

import pytest
from typer.testing import CliRunner

from stratgraph_cli import resources
from stratgraph_cli.cli.main import app
from stratgraph_cli.execute import parse_perturbation
from stratgraph_cli.formats.trajectory import save_trajectory

runner = CliRunner()
FORCE_GRASP = str(resources.strategies_dir() / "force_grasp_barrett.sg")


@pytest.mark.parametrize("spec, says", [
    ("object=nope,sigma=20mm", "no object 'nope'"),
    ("object=box,sigma=20", "expected a non-negative number with a unit"),
    ("object=box,sigma=-3mm", "expected a non-negative number with a unit"),
    ("object=box,sigma=5km", "expected a non-negative number with a unit"),
    ("object=box,sigma=2m", "larger than the limit"),
    ("object=box,colour=red", "expected key=value"),
    ("object=box,sigma=1mm,range=1mm", "sigma or range, not both"),
    ("object=box,sigma=1mm,axes=xq", "expected some of x, y, z"),
    ("sigma=20mm", "name the object"),
])
def test_a_bad_perturbation_is_one_line_and_exit_2(spec, says):
    result = runner.invoke(app, ["simulate", FORCE_GRASP, "-r", "ur5-barrett", "--perturb", spec])
    assert result.exit_code == 2
    assert says in result.output and "Traceback" not in result.output


def test_without_the_sim_extra_simulate_says_so_before_planning(monkeypatch, tmp_path):
    import sys

    monkeypatch.setitem(sys.modules, "mujoco", None)  # as if MuJoCo were not installed
    monkeypatch.chdir(tmp_path)
    result = runner.invoke(app, ["simulate", FORCE_GRASP, "-r", "ur5-barrett"])
    assert result.exit_code == 2 and "needs MuJoCo: pip install 'stratgraph[sim]'" in result.output
    assert "planning" not in result.output and not list(tmp_path.iterdir())  # nothing was planned


def test_perturbations_read_as_si_units():
    p = parse_perturbation("object=box,range=2cm,axes=xyz,yaw=90deg,mass=20%,friction=0.5")
    assert (p.object, p.range, p.axes, p.mass, p.friction) == ("box", 0.02, "xyz", 0.2, 0.5)
    assert abs(p.yaw - 3.141592653589793 / 2) < 1e-12
    assert p.describe() == "object=box,range=20mm,axes=xyz,yaw=90deg,mass=20%,friction=50%"


def test_a_run_writes_its_recording_and_reports_as_json(force_grasp, contact_scene, tmp_path):
    task, trajectory = force_grasp
    plan_file = tmp_path / "plan.traj.json"
    save_trajectory(trajectory, plan_file)
    record, report = tmp_path / "run.mcap", tmp_path / "report.json"
    result = runner.invoke(app, ["simulate", FORCE_GRASP, "-r", "ur5-barrett", "-s", str(contact_scene),
                                 "--trajectory", str(plan_file),
                                 "--perturb", "object=box,range=10mm", "--record", str(record), "-o", str(report),
                                 "--require", "0", "-q"])
    assert result.exit_code == 0, result.output
    document = json.loads(report.read_text())
    trial = document["trials"][0]
    assert document["summary"]["trials"] == 1 and trial["recording"] == str(record)
    assert record.is_file() and record.with_suffix(".scene.yaml").is_file()
    assert max(abs(v) for v in trial["offsets"]["box"]) <= 0.01
    kinds = [e["kind"] for e in trial["events"]]
    # the box perceived away from its model first (when it is), then the start entered
    assert kinds[kinds[0] == "perceived"] == "enter" and kinds[-1] in ("success", "failure")
    # --require 1 (the default) exits 1 exactly when the trial failed
    again = runner.invoke(app, ["simulate", FORCE_GRASP, "-r", "ur5-barrett", "-s", str(contact_scene),
                                "--trajectory", str(plan_file),
                                "--perturb", "object=box,range=10mm", "--record", str(record), "-q"])
    assert again.exit_code == (0 if trial["success"] else 1)


def test_a_force_condition_on_a_robot_without_the_sensor_is_refused_before_planning(tmp_path):
    scene = resources.scenes_dir() / "panda_force_grasp.yaml"
    result = runner.invoke(app, ["simulate", FORCE_GRASP, "-r", "panda", "-s", str(scene), "--record",
                                 str(tmp_path / "run.mcap")])
    assert result.exit_code == 2
    assert "robot panda has no wrench sensor F1" in result.output and "Traceback" not in result.output
    assert not (tmp_path / "run.mcap").exists()


@pytest.mark.parametrize("option, value, says", [
    ("--touch", "nope=G1", "no object 'nope'"),
    ("--touch", "table", "expected OBJECT=MANIPULATOR"),
    ("--touch", "table=G9", "--touch table=G9: robot ur5-barrett has no manipulator 'G9'"),
    ("--margin", "5", "give the length's unit"),
    ("--angle-margin", "3 mm", "expected a angle"),
])
def test_a_bad_margin_or_contact_is_one_line_and_exit_2(option, value, says):
    result = runner.invoke(app, ["simulate", FORCE_GRASP, "-r", "ur5-barrett", option, value])
    assert result.exit_code == 2
    assert says in result.output and "Traceback" not in result.output


def test_touch_lets_the_hand_touch_the_table_in_the_execution_and_the_judge(force_grasp, tmp_path, monkeypatch):
    import tempfile

    scratch = tmp_path / "scratch"
    scratch.mkdir()
    monkeypatch.setattr(tempfile, "tempdir", str(scratch))  # where the command's scene copy goes
    _, trajectory = force_grasp
    plan_file = tmp_path / "plan.traj.json"
    save_trajectory(trajectory, plan_file)
    report = tmp_path / "report.json"
    result = runner.invoke(app, ["simulate", FORCE_GRASP, "-r", "ur5-barrett", "--trajectory", str(plan_file),
                                 "--touch", "table=G1", "--judge", "--record", str(tmp_path / "run.mcap"),
                                 "-o", str(report), "--require", "0", "-q"])
    assert result.exit_code == 0, result.output
    document = json.loads(report.read_text())
    assert document["scene"].endswith("force_grasp.touch.yaml")
    assert not list(scratch.iterdir())  # the scene copy removed at the end of the command
    # the recording names its own copy of the scene as simulated (the hand allowed to touch the table)
    import yaml

    simulated = yaml.safe_load((tmp_path / "run.scene.yaml").read_text())
    assert "G1" in simulated["objects"]["table"]["allow_contact"]
    trial = document["trials"][0]
    # unperturbed, the stored plan grasps the box; its fingertips pressed on the table
    # to feel the force, which the judge now does not count as a collision
    assert trial["success"] and trial["verdict"] == "consistent", trial


def test_replan_plans_the_rest_on_the_spot_when_the_contact_arc_fires(force_grasp, contact_scene, tmp_path):
    task, trajectory = force_grasp
    plan_file, report = tmp_path / "plan.traj.json", tmp_path / "report.json"
    save_trajectory(trajectory, plan_file)
    result = runner.invoke(app, ["simulate", FORCE_GRASP, "-r", "ur5-barrett", "-s", str(contact_scene),
                                 "--trajectory", str(plan_file), "--replan", "--require", "0", "-q",
                                 "-o", str(report), "--record", str(tmp_path / "replan.mcap")])  # not in the cwd
    assert result.exit_code == 0, result.output
    kinds = [(e["kind"], e["node"]) for e in json.loads(report.read_text())["trials"][0]["events"]]
    fired = kinds.index(("fire", "descending"))
    assert kinds[fired + 1] == ("replanned", "touched")


def test_a_touchable_copy_of_a_scene_keeps_its_exponent_numbers(tmp_path):
    from stratgraph_cli.execute import touchable
    from stratgraph_cli.world.scene import load_scene

    source = tmp_path / "scene.yaml"
    text = (resources.scenes_dir() / "force_grasp.yaml").read_text()
    source.write_text(text.replace("size: [0.02, 0.8, 0.6]", "size: [2e-2, 8e-1, 6e-1]"))
    scene = load_scene(touchable(source, {"table": ["G1"]}, tmp_path / "touch.yaml"))
    assert "G1" in scene.objects["table"].allow_contact
    assert load_scene(source).obstacles[0] == scene.obstacles[0]  # the wall read as numbers in both
