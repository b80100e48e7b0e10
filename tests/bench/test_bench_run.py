"""A tiny benchmark run end to end, and strategies that cannot carry over to a robot."""

from __future__ import annotations

import json

import pytest

from stratgraph_cli.bench.experiment import experiments_dir, resolve_experiments
from stratgraph_cli.bench.runs import run_job
from stratgraph_cli.planning.protocol import Job

from bench_data import GOOD, run

RUN_FIELDS = {"experiment", "planner", "seed", "time", "iterations", "solved", "verified", "reason", "status",
              "cold", "load_time", "judge_time", "failure", "check_fault", "check_cpu",
              "cpu_time", "nodes", "path_length"}


def test_a_tiny_bench_run_writes_json_with_every_field_and_a_png(write_experiment, tmp_path):
    pytest.importorskip("matplotlib")
    path = write_experiment(GOOD)
    out, png, md = tmp_path / "bench.json", tmp_path / "bench.png", tmp_path / "bench.md"
    result = run("bench", path, "--runs", "1", "--timeout", "10", "-o", out, "--plot", png, "--markdown", md)
    assert result.exit_code == 0, result.output
    doc = json.loads(out.read_text())
    assert doc["format"] == "stratgraph.bench/2" and doc["complete"] is True
    assert set(doc["machine"]) >= {"cpu", "cores", "python", "packages"}
    assert doc["machine"]["packages"]["numpy"] and doc["machine"]["cores"] >= 1
    (only,) = doc["runs"]
    assert set(only) == RUN_FIELDS
    assert (only["experiment"], only["planner"], only["seed"]) == ("tiny", "tdcsp-rrt", 0)
    assert only["solved"] is True and only["verified"] is True and 0 < only["time"] < 10
    assert only["iterations"] >= 1 and 0 < only["cpu_time"] < 10
    assert doc["settings"]["runs"] == 1 and len(doc["settings"]["load_average_at_start"]) == 3
    (summary,) = doc["summary"]
    assert summary["success_rate"] == 100.0 and summary["median_time"] == only["time"]
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert "| tiny |" in md.read_text()
    assert "tiny" in result.output  # the table on stdout


def test_plot_without_matplotlib_is_a_clear_input_error(write_experiment, tmp_path, monkeypatch):
    import sys

    monkeypatch.setitem(sys.modules, "matplotlib", None)
    result = run("bench", write_experiment(GOOD), "--plot", tmp_path / "p.png")
    assert result.exit_code == 2 and "--plot needs matplotlib" in result.output


def _job(name: str, planner: str = "tdcsp-rrt", timeout: float = 5.0) -> Job:
    (e,) = resolve_experiments([name])
    return Job(e.name, planner, 0, timeout, str(e.strategy_file), e.strategy_name, e.robot, str(e.scene))


def test_force_grasp_on_a_hand_that_lists_no_fingertips_fails_with_that_reason_not_a_crash(tmp_path):
    from stratgraph_cli import resources

    text = (resources.robots_dir() / "panda" / "robot.yaml").read_text()
    robot = tmp_path / "robot.yaml"
    robot.write_text(text.replace("fingertips: [panda_leftfinger_tip, panda_rightfinger_tip]", ""))
    job = _job("G-panda-force-grasp")
    result = run_job(Job(job.experiment, job.planner, 0, job.timeout, job.strategy_file, job.strategy_name,
                         str(robot), job.scene))
    assert result.status == "failed" and not result.solved
    assert "G1 has no fingertips" in result.reason


def _reach(tmp_path, manipulator: str, x_mm: int, timeout: float) -> object:
    """Run a strategy taking ``manipulator`` to (x_mm, 0, 400 mm) on the Panda."""
    source = tmp_path / "reach.sg"
    source.write_text(f"""\
strategy Reach() {{
    start s
    target t {{
        {manipulator}.r in Sphere(r0 = 0 mm, r1 = 20 mm) at world * Pose(xyz = [{x_mm} mm, 0 mm, 400 mm], rpy = [0 deg, 0 deg, 0 deg])
    }}
    s -> t [0 s, 5 s]
}}
""")
    scene = experiments_dir().parent / "scenes" / "panda_constrained.yaml"
    return run_job(Job("reach", "tdcsp-rrt", 0, timeout, str(source), None, "panda", str(scene)))


def test_a_strategy_naming_a_missing_manipulator_fails_with_that_reason(tmp_path):
    result = _reach(tmp_path, "H2", 400, 5.0)
    assert result.status == "failed" and "missing manipulator H2" in result.reason


def test_an_unreachable_region_fails_with_a_reason(tmp_path):
    result = _reach(tmp_path, "H1", 3000, 1.0)
    assert result.status == "failed" and not result.solved
    assert "no collision-free configuration satisfying the constraints at `t" in result.reason


def test_bad_robot_is_an_input_error_through_the_cli(write_experiment):
    result = run("bench", write_experiment(GOOD.replace("robot: panda", "robot: no-such-robot")), "--timeout", "1")
    assert result.exit_code == 2 and "no-such-robot" in result.output and "Traceback" not in result.output
