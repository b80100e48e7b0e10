"""Issue 18, item 4: every strategy learned from the bundled demonstrations passes ``check``
and plans on the robot of its scene (the panda in ``panda_pour.yaml``, where the strategy's
cup is a glass: taller, with its opening 2 cm higher than the demonstrated cup's)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from typer.testing import CliRunner

import stratgraph_cli.cli.main  # noqa: F401  (registers every command on the app)
from stratgraph_cli.cli.app import app

from learning_data import DEMOS

runner = CliRunner()

#: Every bundled demonstration set (examples/demos/*.mcap made by make_demos.py), by task.
SETS = {"pour_in": ("pour_in_1", "pour_in_2", "pour_in_3", "pour_in_4"), "place": ("place_1",)}
#: Wall-time limit of one plan (s); the planner's own default is 60 s.
TIMEOUT = 60


def test_the_sets_are_every_bundled_demonstration() -> None:
    assert sorted(p.stem for p in DEMOS.glob("*.mcap")) == sorted(n for names in SETS.values() for n in names)


@pytest.mark.parametrize("task", sorted(SETS))
def test_a_strategy_learned_from_a_bundled_set_checks_and_plans(tmp_path: Path, task: str) -> None:
    learned = tmp_path / f"{task}.sg"
    demos = [str(DEMOS / f"{name}.mcap") for name in SETS[task]]
    # the panda has no wrist force sensor (F1) and no hand joints (G1): learn neither
    result = runner.invoke(app, ["learn", *demos, "-o", str(learned), "--no-forces", "--no-joints"])
    assert result.exit_code == 0, result.output
    checked = runner.invoke(app, ["check", str(learned)])
    assert checked.exit_code == 0, checked.output
    trajectory = tmp_path / f"{task}.traj.json"
    planned = runner.invoke(app, ["plan", str(learned), "--robot", "panda", "--seed", "0",
                                  "--timeout", str(TIMEOUT), "-o", str(trajectory)])
    assert planned.exit_code == 0, planned.output
    data = json.loads(trajectory.read_text())
    times = data["node_times"]
    nodes = ["s", *(f"n{i}" for i in range(1, len(times) - 1)), "t"]
    assert sorted(times, key=times.get) == nodes  # every node reached, in the strategy's order
