"""One exact verdict on decimal times from every command that decides temporal
consistency: 100 ms + 200 ms = 300 ms for ``check``, ``tcsp``, ``render --tightened``
and the planner's restrictions (in floats 0.1 + 0.2 > 0.3, and they disagreed)."""

from __future__ import annotations

import json

import pytest
from typer.testing import CliRunner

import stratgraph_cli.cli.main  # noqa: F401  (registers the commands)
from stratgraph_cli.cli.app import app
from stratgraph_cli.lang.compiler import compile_text
from stratgraph_cli.model.lower import lower
from stratgraph_cli.planning.timeline import Timeline

runner = CliRunner()


def strategy(total: str) -> str:
    return f"""strategy Ms() {{
    start s
    target t
    node a
    s -> a [100 ms, 100 ms] {{ }}
    a -> t [200 ms, 200 ms] {{ }}
    s -> t [{total}, {total}] {{ }}
}}
"""


@pytest.fixture(params=["300 ms", "299 ms"])
def case(request, tmp_path):
    path = tmp_path / "ms.sg"
    path.write_text(strategy(request.param))
    return path, request.param == "300 ms"


def test_check_tcsp_render_and_the_planner_give_one_verdict(case, tmp_path):
    path, consistent = case
    check = runner.invoke(app, ["check", str(path)])
    assert check.exit_code == (0 if consistent else 1), check.output
    assert ("temporally inconsistent" in check.output) != consistent

    lowered = runner.invoke(app, ["lower", str(path), "--format", "json"])
    assert lowered.exit_code == 0, lowered.output
    problem = tmp_path / "ms.json"
    problem.write_text(lowered.stdout)
    tcsp = runner.invoke(app, ["tcsp", str(problem), "--domains"])
    assert tcsp.exit_code == 0, tcsp.output
    out = json.loads(tcsp.stdout)
    assert out["consistent"] is consistent
    if consistent:
        assert out["assignment"]["t"] - out["assignment"]["s"] == pytest.approx(0.3, abs=1e-12)
        assert out["domains_exact"] is True

    dot = tmp_path / "ms.dot"
    render = runner.invoke(app, ["render", str(path), "--tightened", "-o", str(dot)])
    if consistent:
        assert render.exit_code == 0, render.output
        assert 's -> t [label="[300 ms, 300 ms]"]' in dot.read_text()
    else:
        assert render.exit_code == 1 and "temporally inconsistent" in render.output

    graph = compile_text(path.read_text(), str(path)).strategies["Ms"]
    tdcsp = lower(graph)
    timeline = Timeline(tdcsp, [a.index for a in tdcsp.arcs])
    restrictions = timeline.initial({tdcsp.start: 0.0})  # what `plan` starts from
    assert (restrictions is not None) == consistent
    if consistent:
        t = timeline.index["t"]
        assert restrictions[t].intervals == ((0.3, 0.3),)
