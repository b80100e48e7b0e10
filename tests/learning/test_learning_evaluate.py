"""The leave-one-out evaluation: files grouped by task, every verdict from the verifier, the table."""

from __future__ import annotations

from pathlib import Path

import pytest

from stratgraph_cli.errors import InputError
from stratgraph_cli.formats.mcap_reader import read_recording
from stratgraph_cli.learning.evaluate import evaluate, group_by_task, table, wilson
from stratgraph_cli.learning.learner import learn


def test_files_are_grouped_by_task_in_index_order() -> None:
    groups = group_by_task([Path("a/pour_in_10.mcap"), Path("pour_in_2.mcap"), Path("wipe_line_1.mcap")])
    assert groups == {"pour_in": [Path("pour_in_2.mcap"), Path("a/pour_in_10.mcap")], "wipe_line": [Path("wipe_line_1.mcap")]}
    with pytest.raises(InputError, match="<task>_<index>.mcap"):
        group_by_task([Path("demo.mcap")])


def test_a_strategy_of_one_task_is_judged_on_its_held_out_demonstration_and_on_the_others(tmp_path: Path, task_demos, kb) -> None:
    demos = {task: [read_recording(p) for p in task_demos.make_set(task, [500 + 10 * t, 501 + 10 * t], tmp_path, kb)]
             for t, task in enumerate(("place_on", "wipe_line"))}
    verdicts = evaluate(demos, kb, sizes=(1,))
    assert len(verdicts) == 2 * 2 * 2  # tasks × held-out × (own + other)
    others = [v for v in verdicts if v.against != v.task]
    assert all(v.accepted is False and v.correct for v in others), [v.reason for v in others]
    assert all(v.accepted is not None for v in verdicts)
    lines = table(verdicts)
    assert lines[2].startswith("| place_on | 1 |") and "2/2 (100 %, 95 % CI 34–100 %)" in lines[2].split("|")[4]


def test_rates_carry_wilson_intervals_that_shrink_with_the_number_of_verdicts() -> None:
    lo, hi = wilson(17, 18)  # 94 %: 74–99 % (Wilson score, z = 1.96)
    assert round(lo, 3) == 0.742 and round(hi, 3) == 0.990
    assert wilson(0, 10)[0] == 0.0 and round(wilson(0, 10)[1], 3) == 0.278
    assert wilson(114, 120)[0] > wilson(19, 20)[0]  # same 95 %, six times the verdicts: a tighter lower bound
    assert wilson(0, 0) == (0.0, 1.0)


def _wipes(task_demos, tmp_path: Path, kb, first_seed: int, count: int) -> dict:
    """``count`` recorded demonstrations each of the wiping circle (seeds from
    ``first_seed``) and the wiping line (from ``first_seed + 10``)."""
    return {task: [read_recording(p) for p in task_demos.make_set(
                task, [first_seed + 10 * t + k for k in range(count)], tmp_path, kb)]
            for t, task in enumerate(("wipe_circle", "wipe_line"))}


def test_a_wiping_line_rejects_a_wiping_circle_placed_anywhere(tmp_path: Path, task_demos, kb) -> None:
    """The hand wipes with nothing to relate to and the wipe's placement varies by ±3 cm:
    world-frame regions alone accepted the circle as a line. The learned velocities (the
    path's shape, wherever it is placed) reject it; the line's own held-out is accepted."""
    demos = _wipes(task_demos, tmp_path, kb, first_seed=600, count=3)
    verdicts = [v for v in evaluate(demos, kb, sizes=(2,), held_out=1) if v.task == "wipe_line"]
    assert {v.against: v.accepted for v in verdicts} == {"wipe_line": True, "wipe_circle": False}, \
        [v.reason for v in verdicts]
    line = learn(demos["wipe_line"][1:], kb)
    nodes = line.matched[0]
    reversals = [arc for arc, a, b in zip(line.graph.arcs, nodes, nodes[1:])
                 if "falls below" in a.cause and "reaches" in b.cause]
    assert len(reversals) == 3  # four strokes back and forth
    assert all(any(str(c.obj) == "H1.v" for c in arc.constraints) for arc in reversals)


def test_a_wiping_circle_rejects_a_line_by_its_speed_floor(tmp_path: Path, task_demos, kb) -> None:
    """The line is the circle's projection on one axis: its positions and velocities lie in
    the circle's smallest regions (a box about the origin of velocity space). The circle's
    stroke never stops, so it carries a speed floor (a Sphere shell, r0 > 0) that the line,
    which stops to reverse, breaks; the circle's own held-out keeps above it."""
    demos = _wipes(task_demos, tmp_path, kb, first_seed=700, count=4)
    verdicts = [v for v in evaluate(demos, kb, sizes=(3,), held_out=1) if v.task == "wipe_circle"]
    assert {v.against: v.accepted for v in verdicts} == {"wipe_circle": True, "wipe_line": False}, \
        [v.reason for v in verdicts]
    line_verdict = next(v for v in verdicts if v.against == "wipe_line")
    assert "H1.v in Sphere(r0 = " in line_verdict.reason  # broken by the speed floor
    circle = learn(demos["wipe_circle"][1:], kb)
    floors = [c for c in circle.candidates if c.kept and "speed floor" in c.note]
    assert floors and max(dict(c.constraint.region.params)["r0"] for c in floors) > 0.05  # m/s: the stroke's
