"""The render and linearise commands through typer's runner, on real .sg sources."""

from __future__ import annotations

from pathlib import Path

import json
import xml.etree.ElementTree as ET

import pytest
from typer.testing import CliRunner

from stratgraph_cli.cli.main import app

SOURCE = (Path(__file__).parents[1] / "data" / "design_example.sg").read_text(encoding="utf-8")
SVG = "{http://www.w3.org/2000/svg}"


@pytest.fixture
def pour_file(tmp_path):
    path = tmp_path / "pour.sg"
    path.write_text(SOURCE)
    return path


def run(*args: str):
    return CliRunner().invoke(app, [str(a) for a in args])


def test_render_svg_of_a_strategy(pour_file, tmp_path):
    out = tmp_path / "pour.svg"
    result = run("render", pour_file, "-n", "PourIn", "-o", out)
    assert result.exit_code == 0, result.output
    root = ET.parse(out).getroot()
    nodes = [g.find(f"{SVG}title").text for g in root.iter(f"{SVG}g") if g.get("class") == "node"]
    assert sorted(nodes) == sorted(["s", "ready", "above", "tilted", "upright", "t"])
    edges = [g for g in root.iter(f"{SVG}g") if g.get("class") == "edge"]
    assert len(edges) == 6  # five arcs and the conditional arc


def test_render_default_strategy_draws_the_call_as_cluster(pour_file, tmp_path):
    out = tmp_path / "serve.dot"
    assert run("render", pour_file, "-o", out).exit_code == 0
    text = out.read_text()
    assert "subgraph cluster_1" in text and "PourIn(bottle = bottle, cup = cup)" in text
    expanded = tmp_path / "serve_x.dot"
    assert run("render", pour_file, "-o", expanded, "--expand").exit_code == 0
    assert '"PourIn/tilted"' in expanded.read_text()


def test_render_without_dot_fails_with_install_hint_but_writes_dot(pour_file, tmp_path, monkeypatch):
    monkeypatch.setenv("PATH", "")
    result = run("render", pour_file, "-o", tmp_path / "x.png")
    assert result.exit_code == 2
    assert "apt-get install graphviz" in result.output and "Traceback" not in result.output
    assert run("render", pour_file, "-o", tmp_path / "x.dot").exit_code == 0


def test_render_bad_input_exits_2(tmp_path, pour_file):
    bad = tmp_path / "bad.sg"
    bad.write_text("strategy {")
    assert run("render", bad, "-o", tmp_path / "x.svg").exit_code == 2
    assert run("render", tmp_path / "none.sg", "-o", tmp_path / "x.svg").exit_code == 2
    assert run("render", pour_file, "-o", tmp_path / "x.jpg").exit_code == 2
    result = run("render", pour_file, "-n", "Nope", "-o", tmp_path / "x.svg")
    assert result.exit_code == 2 and "Nope" in result.output


def test_linearise_text_lists_the_pieces_plan_plans_between_subgoals(pour_file):
    result = run("linearise", pour_file, "-n", "PourIn")
    assert result.exit_code == 0, result.output
    lines = result.output.splitlines()
    assert lines[0] == ("PourIn: 2 piece(s) at subgoal(s) above; "
                        "cut node(s) without constraints inside a piece: ready, tilted, upright")
    assert [l for l in lines if l.startswith("piece")] == ["piece 1: s -> above", "piece 2: above -> t"]
    # the pieces plan plans: one TDCSP per piece, between the same ends
    from stratgraph_cli.pipeline import Strategy

    planned = Strategy.load(pour_file, "PourIn").pieces()
    assert [(p.start, p.target.removesuffix(".out")) for p in planned] == [("s", "above"), ("above", "t")]


def test_linearise_json_expands_calls_by_default(pour_file):
    result = run("linearise", pour_file, "--format", "json")
    assert result.exit_code == 0, result.output
    data = json.loads(result.output)
    assert data["strategy"] == "Serve"
    assert data["cut_nodes"] == ["PourIn/ready", "PourIn/above", "PourIn/tilted", "PourIn/upright", "poured"]
    assert data["subgoals"] == ["PourIn/above"]
    assert [(p["start"], p["target"]) for p in data["pieces"]][0] == ("s", "PourIn/above")
    flat = json.loads(run("linearise", pour_file, "--format", "json", "--no-expand").output)
    assert flat["cut_nodes"] == ["poured"]
    assert flat["pieces"][0]["arcs"][0]["call"] == {"strategy": "PourIn", "arguments": {"bottle": "bottle", "cup": "cup"}}


def test_render_tightened_labels_arcs_with_the_minimal_network(tmp_path):
    path = tmp_path / "tri.sg"
    path.write_text('''\
strategy Tri() {
    start s at [0 s, 0 s]
    target t
    node a
    s -> a [0 s, 5 s] { }
    a -> t [2 s, 5 s] { }
    s -> t [0 s, 3 s] { }
}
''')
    out = tmp_path / "tri.dot"
    result = run("render", path, "-o", out, "--tightened")
    assert result.exit_code == 0, result.output
    text = out.read_text()
    assert 'label="[0 s, 1 s]"' in text and 'label="[2 s, 3 s]"' in text and "[0 s, 5 s]" not in text
    inconsistent = tmp_path / "bad.sg"
    inconsistent.write_text(path.read_text().replace("[0 s, 3 s]", "[0 s, 1 s]"))
    failed = run("render", inconsistent, "-o", out, "--tightened")
    assert failed.exit_code == 1 and "temporally inconsistent" in failed.output


def test_render_rejects_a_non_positive_timeout_and_an_unwritable_output(tmp_path, pour_file):
    result = run("render", pour_file, "--tightened", "--timeout", "-1", "-o", tmp_path / "x.svg")
    assert result.exit_code == 2 and "--timeout -1: must be a positive number" in result.output
    result = run("render", pour_file, "-o", "/proc/x.svg")
    assert result.exit_code == 2 and "/proc/x.svg: cannot write" in result.output
