"""Three verdicts: consistent (exit 0), inconsistent (exit 1) and unverified (exit 1): a
constraint the judge cannot evaluate, such as a force condition on a planned trajectory
(there is no force model), never passes."""

from __future__ import annotations

import json

from typer.testing import CliRunner

from stratgraph_cli import resources
from stratgraph_cli.cli.main import app
from stratgraph_cli.formats.trajectory import save_trajectory
from stratgraph_cli.verify import verify_trajectory

runner = CliRunner()


def test_a_force_conditioned_strategy_comes_back_unverified(force_grasp, tmp_path):
    robot, scene, _, tdcsp, trajectory = force_grasp
    assert any(c.obj.quantity.value == "f" for cond in tdcsp.conditions for c in cond.condition)
    report = verify_trajectory(trajectory, tdcsp, robot, scene)
    assert report.issues == [] and report.node_times is not None  # nothing found ...
    assert report.verdict == "unverified" and not report.consistent and report.exit_code == 1  # ... not passed
    assert any("F1.f" in note for note in report.unchecked)
    source = tmp_path / "grasp.json"
    save_trajectory(trajectory, source)
    strategy = str(resources.strategies_dir() / "force_grasp.sg")
    result = runner.invoke(app, ["verify", str(source), strategy, "--format", "json"])
    assert result.exit_code == 1, result.output
    document = json.loads(result.output)
    assert document["verdict"] == "unverified" and document["consistent"] is False
    text = runner.invoke(app, ["verify", str(source), strategy])
    assert text.exit_code == 1 and "unverified" in text.output


def test_a_planned_pour_in_is_consistent_with_exit_0(planned, tdcsp, robot, scene):
    report = verify_trajectory(planned, tdcsp, robot, scene)
    assert report.verdict == "consistent" and report.exit_code == 0 and not report.unchecked
