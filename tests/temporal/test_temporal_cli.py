"""``stratgraph tcsp``: JSON output and exit codes through the real typer app."""

from __future__ import annotations

import json

import numpy as np
from typer.testing import CliRunner

import stratgraph_cli.cli.main  # noqa: F401  (registers the commands)
from stratgraph_cli.cli.app import app
from stratgraph_cli.temporal.random_dtp import stergiou_koubarakis

runner = CliRunner()


def write(tmp_path, data, name="p.json"):
    path = tmp_path / name
    path.write_text(json.dumps(data))
    return path


PROBLEM = {"variables": ["s", "a", "t"], "constraints": [
    {"disjuncts": [{"var": "s", "lo": 0, "hi": 0}]},
    {"disjuncts": [{"from": "s", "to": "a", "lo": 1, "hi": 2}]},
    {"disjuncts": [{"from": "a", "to": "t", "lo": 1, "hi": 3}, {"from": "a", "to": "t", "lo": 5, "hi": 6}]},
    {"disjuncts": [{"from": "s", "to": "t", "lo": None, "hi": 4.5}]}]}


def test_consistent_problem_prints_assignment_and_domains(tmp_path):
    result = runner.invoke(app, ["tcsp", str(write(tmp_path, PROBLEM))])
    assert result.exit_code == 0, result.output
    out = json.loads(result.stdout)
    assert out["consistent"] is True and out["status"] == "consistent"
    a = out["assignment"]
    assert a["s"] == 0 and 1 <= a["a"] - a["s"] <= 2 and a["t"] <= 4.5
    assert out["domains"] == {"s": [[0.0, 0.0]], "a": [[1.0, 2.0]], "t": [[2.0, 4.5]]}
    assert out["domains_exact"] is True and "core" not in out


def test_inconsistent_problem_prints_core_and_exits_0(tmp_path):
    data = json.loads(json.dumps(PROBLEM))
    data["constraints"].append({"disjuncts": [{"var": "t", "lo": 7, "hi": None}]})
    result = runner.invoke(app, ["tcsp", str(write(tmp_path, data))])
    assert result.exit_code == 0, result.output
    out = json.loads(result.stdout)
    # t ≥ 7, t − s ≤ 4.5 and s = 0
    assert out == {"consistent": False, "status": "inconsistent", "core": [0, 3, 4]}


def test_timeout_prints_unknown_and_exits_1(tmp_path):
    problem = stergiou_koubarakis(np.random.default_rng(7), 35, 6 * 35)
    result = runner.invoke(app, ["tcsp", str(write(tmp_path, problem.to_json_data())), "--timeout", "0"])
    assert result.exit_code == 1
    assert json.loads(result.stdout) == {"consistent": None, "status": "unknown"}


def test_malformed_input_is_a_one_line_error_with_exit_2(tmp_path):
    path = write(tmp_path, {"variables": ["a"], "constraints": [{"disjuncts": [{"var": "a", "hi": "soon"}]}]})
    result = runner.invoke(app, ["tcsp", str(path)])
    assert result.exit_code == 2
    assert result.stderr.strip() == (f"stratgraph: error: {path}: constraints[0].disjuncts[0].hi: "
                                     'expected a number (seconds) or null, got "soon"')
    missing = runner.invoke(app, ["tcsp", str(tmp_path / "nope.json")])
    assert missing.exit_code == 2 and "no such file" in missing.stderr
