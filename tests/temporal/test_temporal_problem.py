"""TemporalProblem: loading from a TDCSP and from JSON (with precise error messages),
checking assignments and the time inversion for the backward tree."""

from __future__ import annotations

import json
import math

import pytest

from stratgraph_cli.errors import InputError
from stratgraph_cli.model.tdcsp import TDCSP, TemporalArc, TemporalWindow
from stratgraph_cli.temporal.problem import INVERTED_ORIGIN, TemporalProblem


def pour_tdcsp() -> TDCSP:
    return TDCSP(
        strategy="Pour", variables=("s", "a", "a.out", "t"), start="s", target="t",
        windows=(TemporalWindow("s", ((0.0, 0.0),)), TemporalWindow("t", ((0.0, 8.0),))),
        arcs=(TemporalArc(0, "s", "a", ((0.0, 5.0),), label="reach"),
              TemporalArc(1, "a", "a.out", ((0.0, 0.0),), node="a"),
              TemporalArc(2, "a.out", "t", ((1.0, 2.0), (4.0, math.inf)))))


def test_from_tdcsp_numbers_windows_then_arcs_like_to_dict():
    tdcsp = pour_tdcsp()
    problem = TemporalProblem.from_tdcsp(tdcsp)
    kinds = [c["kind"] for c in tdcsp.to_dict()["constraints"]]
    assert [c.kind for c in problem.constraints] == kinds == ["window", "window", "arc", "arc", "arc"]
    assert problem.constraint_of_arc(2) == 4
    assert problem.constraints[4].union.intervals == ((1.0, 2.0), (4.0, math.inf))
    assert problem.start == "s" and problem.target == "t"


def test_json_of_lower_output_loads_with_the_same_indices(tmp_path):
    tdcsp = pour_tdcsp()
    path = tmp_path / "p.json"
    path.write_text(json.dumps(tdcsp.to_dict()))
    loaded = TemporalProblem.load_json(path)
    direct = TemporalProblem.from_tdcsp(tdcsp)
    assert [c.disjuncts for c in loaded.constraints] == [c.disjuncts for c in direct.constraints]
    roundtrip = TemporalProblem.from_json_data(loaded.to_json_data())
    assert [c.disjuncts for c in roundtrip.constraints] == [c.disjuncts for c in direct.constraints]


@pytest.mark.parametrize("data, where", [
    ({"variables": "a"}, "variables: expected a list"),
    ({"variables": ["a", "a"], "constraints": []}, "variables[1]: duplicate variable 'a'"),
    ({"variables": ["a"], "constraints": [{"disjuncts": []}]}, "constraints[0].disjuncts: a constraint needs at least one"),
    ({"variables": ["a"], "constraints": [{"disjuncts": [{"var": "b"}]}]}, "constraints[0].disjuncts[0].var: unknown variable 'b'"),
    ({"variables": ["a"], "constraints": [{"disjuncts": [{"var": "a", "lo": True}]}]}, "constraints[0].disjuncts[0].lo: expected a number"),
    ({"variables": ["a", "b"], "constraints": [{"disjuncts": [{"var": "a"}, {"from": "a"}]}]}, "constraints[0].disjuncts[1]: expected 'var' or both"),
    ({"variables": ["a"], "constraints": [{"disjuncts": [{"var": "a", "lo": 3, "hi": 1}]}]}, "constraints[0].disjuncts[0]: empty interval"),
    ([1, 2], "$: expected an object"),
])
def test_malformed_json_names_file_and_json_path(tmp_path, data, where):
    path = tmp_path / "bad.json"
    path.write_text(json.dumps(data))
    with pytest.raises(InputError) as info:
        TemporalProblem.load_json(path)
    message = str(info.value)
    assert message.startswith(f"{path}: ") and where in message and "\n" not in message


def test_unparsable_and_missing_files_are_input_errors(tmp_path):
    path = tmp_path / "broken.json"
    path.write_text('{"variables": [')
    with pytest.raises(InputError, match=r"broken.json: invalid JSON at line 1"):
        TemporalProblem.load_json(path)
    with pytest.raises(InputError, match="no such file"):
        TemporalProblem.load_json(tmp_path / "missing.json")


def test_violated_checks_every_constraint_and_nonnegativity():
    problem = TemporalProblem.from_tdcsp(pour_tdcsp())
    good = {"s": 0.0, "a": 3.0, "a.out": 3.0, "t": 4.5}
    assert problem.violated(good) == []
    assert problem.violated({**good, "t": 6.0}) == [4]  # 3 s after a.out: in neither disjunct
    assert -1 in problem.violated({"s": -1.0, "a": 0.0, "a.out": 0.0, "t": 1.0})


def test_inverted_problem_maps_solutions_by_time_reversal():
    problem = TemporalProblem.from_tdcsp(pour_tdcsp())
    inverted = problem.inverted()
    assert inverted.variables[-1] == INVERTED_ORIGIN and inverted.start == "t" and inverted.target == "s"
    assert len(inverted.constraints) == len(problem.constraints) + len(problem.variables)
    forward = {"s": 0.0, "a": 3.0, "a.out": 3.0, "t": 4.5}
    horizon = forward["t"]
    backward = {name: horizon - t for name, t in forward.items()} | {INVERTED_ORIGIN: horizon}
    assert inverted.violated(backward) == []
    # and a violation maps to the same constraint index
    forward_bad = {**forward, "t": 6.0}
    backward_bad = {name: 6.0 - t for name, t in forward_bad.items()} | {INVERTED_ORIGIN: 6.0}
    assert inverted.violated(backward_bad) == problem.violated(forward_bad) == [4]
