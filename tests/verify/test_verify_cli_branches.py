"""`stratgraph verify` checks a planned trajectory's branches (conditional arcs), each as a
trajectory of its own against its branch problem: the verdict, the JSON and the exit code
cover them."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from typer.testing import CliRunner

from stratgraph_cli.cli.main import app
from stratgraph_cli.formats.trajectory import load_trajectory, save_trajectory

runner = CliRunner()
SHORTCUT = Path(__file__).parent.parent / "data" / "shortcut_branch.sg"


@pytest.fixture(scope="module")
def planned(tmp_path_factory):
    """Shortcut planned on the panda: the nominal path s -> aside -> mid -> t and the
    branch s -> mid, whose condition holds at the start."""
    out = tmp_path_factory.mktemp("branches") / "shortcut.json"
    result = runner.invoke(app, ["plan", str(SHORTCUT), "--robot", "panda", "--seed", "2", "-o", str(out)])
    assert result.exit_code == 0, result.output
    return out


def _verify(path: Path, *args: str):
    return runner.invoke(app, ["verify", str(path), str(SHORTCUT), *args])


def test_a_planned_branch_is_verified_and_reported(planned):
    result = _verify(planned, "--format", "json")
    assert result.exit_code == 0, result.output
    report = json.loads(result.output)
    assert report["consistent"]
    (branch,) = report["branches"]
    assert (branch["source"], branch["target"], branch["priority"]) == ("s", "mid", 1)
    assert branch["consistent"] and branch["report"]["strategy"] == "Shortcut.branch"
    assert set(branch["report"]["node_times"]) >= {"s", "mid", "t"}
    text = _verify(planned)
    assert "(branch s -> mid)" in text.output and text.exit_code == 0


def test_a_broken_branch_fails_the_verification_though_the_nominal_path_holds(planned, tmp_path):
    trajectory = load_trajectory(planned)
    branch = trajectory.branches[0]
    branch.path.positions[:] = branch.path.positions[0]  # the branch never leaves its start
    broken = tmp_path / "broken.json"
    save_trajectory(trajectory, broken)
    result = _verify(broken, "--format", "json")
    assert result.exit_code == 1
    report = json.loads(result.output)
    assert report["consistent"] and not report["branches"][0]["consistent"]


def test_a_branch_of_an_arc_the_strategy_does_not_have_is_bad_input(planned, tmp_path):
    trajectory = load_trajectory(planned)
    trajectory.branches[0].target = "nowhere"
    odd = tmp_path / "odd.json"
    save_trajectory(trajectory, odd)
    result = _verify(odd)
    assert result.exit_code == 2
    assert "branches[0]: s -> nowhere is not a conditional arc of Shortcut" in result.output
