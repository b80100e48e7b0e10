"""Commands load through the pipeline: a scene's robot: key is honoured, view draws the
robot's default scene, plan and linearise count the same pieces, and progress off a
terminal is plain unwrapped lines."""

from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path

from typer.testing import CliRunner

from stratgraph_cli import resources
from stratgraph_cli.cli.main import app

POUR_IN = resources.strategies_dir() / "pour_in.sg"
PANDA_POUR = resources.scenes_dir() / "panda_pour.yaml"


def run(*args) -> object:
    return CliRunner().invoke(app, [str(a) for a in args])


def test_plan_takes_the_robot_the_scene_names(tmp_path):
    result = run("plan", POUR_IN, "-n", "PourIn", "--scene", PANDA_POUR, "--timeout", "0.05",
                 "-o", tmp_path / "t.json")
    assert result.exit_code in (0, 1), result.output  # solved, or not within 50 ms: never bad usage
    assert "planning PourIn on panda in panda_pour.yaml (5 pieces, tdcsp-rrt, seed 0)" in result.output


def test_plan_without_a_robot_names_what_to_give(tmp_path):
    scene = tmp_path / "anonymous.yaml"
    scene.write_text("objects: {}\n")
    result = run("plan", POUR_IN, "--scene", scene)
    assert result.exit_code == 2 and "names none" in result.output
    result = run("plan", POUR_IN)
    assert result.exit_code == 2 and "no robot given" in result.output


def test_plan_timeout_counts_the_loading_too(tmp_path, monkeypatch):
    # --timeout bounds the command: what loading the strategy, robot and scene took is not
    # given to the planner again
    import time

    from stratgraph_cli.pipeline import Task
    from stratgraph_cli.pipeline.jobs import plan as jobs

    given = []
    create, plan_task = Task.create.__func__, jobs.plan_task

    def slow_create(cls, *args, **kwargs):
        time.sleep(1.0)
        return create(cls, *args, **kwargs)

    def recording(task, timeout, **kwargs):
        given.append(timeout)
        return plan_task(task, timeout=timeout, **kwargs)

    # a region 5 m away: no planner solves it, however fast the machine (the strategy once
    # was PourIn, which a fast machine solved in what was left of the timeout)
    far = tmp_path / "far.sg"
    far.write_text('use Bottle from "objects"\n'
                   "strategy Far(bottle: Bottle) {\n    start s\n    target t {\n"
                   "        bottle.r in Sphere(r0 = 5 m, r1 = 6 m) at world\n    }\n"
                   "    s -> t [0 s, 5 s] { }\n}\n")
    monkeypatch.setattr(Task, "create", classmethod(slow_create))
    monkeypatch.setattr(jobs, "plan_task", recording)
    result = run("plan", far, "--scene", PANDA_POUR, "--timeout", "1.2", "-o", tmp_path / "t.json")
    assert result.exit_code == 1 and "no trajectory for Far" in result.output, result.output
    assert len(given) == 1 and 0 < given[0] <= 0.2


def test_plan_and_linearise_count_the_same_pieces():
    listed = run("linearise", POUR_IN, "-n", "PourIn")
    assert listed.exit_code == 0 and listed.output.startswith("PourIn: 5 piece(s)")


def test_view_of_a_robot_draws_its_default_scene(tmp_path):
    out = tmp_path / "panda.html"
    result = run("view", "--robot", "panda", "-o", out)
    assert result.exit_code == 0, result.output
    page = out.read_text(encoding="utf-8")
    assert all(name in page for name in ("bottle", "glass"))  # objects of examples/scenes/panda_pour.yaml
    bare = tmp_path / "bare.html"
    assert run("view", "--robot", "panda", "--scene", PANDA_POUR, "-o", bare).exit_code == 0


def test_the_plan_header_off_a_terminal_is_one_unwrapped_line(tmp_path):
    scene = tmp_path / ("a_scene_file_with_a_name_long_enough_to_pass_eighty_columns_" * 2 + ".yaml")
    shutil.copy(PANDA_POUR, scene)
    done = subprocess.run([sys.executable, "-m", "stratgraph_cli", "plan", str(POUR_IN), "-n", "PourIn",
                           "--scene", str(scene), "--timeout", "0.05", "-o", str(tmp_path / "t.json")],
                          capture_output=True, text=True, timeout=300, cwd=tmp_path)
    header = [line for line in done.stderr.splitlines() if line.startswith("planning PourIn on panda")]
    assert header == [f"planning PourIn on panda in {scene.name} (5 pieces, tdcsp-rrt, seed 0)"], done.stderr
    assert "\x1b" not in done.stderr  # no terminal control sequences in a log
