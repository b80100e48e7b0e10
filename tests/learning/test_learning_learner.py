"""Learning the pour-in from demonstrations: what is learned, what it accepts and rejects."""

from __future__ import annotations

import math

import numpy as np
import pytest

from stratgraph_cli.errors import InputError
from stratgraph_cli.lang.compiler import compile_file, compile_text
from stratgraph_cli.lang.emit import emit_source
from stratgraph_cli.learning.accept import check_demonstration, holds, observer_for
from stratgraph_cli.learning.learner import LearnOptions, learn
from stratgraph_cli.model.constraints import Quantity
from stratgraph_cli.model.expand import expand
from stratgraph_cli.resources import scenes_dir, strategies_dir

from learning_data import DEMOS, HELD_OUT, LEARNING, OTHER_TASK


def _types(result) -> dict[str, str]:
    return {p.name: p.type_name for p in result.graph.parameters}


@pytest.mark.parametrize("k", range(len(LEARNING)))
def test_every_demonstration_sample_lies_inside_the_learned_regions(learned, recordings, kb, k: int) -> None:
    observer = observer_for(recordings[LEARNING[k]], kb, _types(learned))
    times = observer.signals.times
    nodes = learned.matched[k]
    graph = learned.graph
    checked = 0
    for i, arc in enumerate(graph.arcs):
        idx = np.flatnonzero((times >= nodes[i].time - 1e-9) & (times <= nodes[i + 1].time + 1e-9))
        for c in arc.constraints:
            assert holds(observer, c)[idx].all(), f"{arc.label}: {c}"
            checked += len(idx)
    for name, span in zip(graph.nodes, nodes):
        idx = np.flatnonzero((times >= span.lo - 1e-9) & (times <= span.hi + 1e-9))
        for c in graph.nodes[name].constraints:
            assert holds(observer, c)[idx].all(), f"{name}: {c}"
    assert checked >= 3 * len(times)  # several constraints on every sample


def test_the_pour_in_is_learned_with_its_nodes_and_the_opening_bound_to_the_cup(learned) -> None:
    g = learned.graph
    assert list(g.nodes) == ["s", "n1", "n2", "n3", "n4", "t"]
    assert {p.name: p.type_name for p in g.parameters} == {"bottle": "Bottle", "cup": "Cup"}
    # the tilt and the erection keep the bottle opening in the cup's opening region (§VIII-A)
    for arc in g.arcs[2:4]:
        named = [c for c in arc.constraints if c.region.named == "cup.opening"]
        assert [str(c.obj) for c in named] == ["bottle.opening.r"]
    # the approach and the return do not (the bottle is far from the cup)
    assert not any(c.region.named for arc in (g.arcs[1], g.arcs[4]) for c in arc.constraints)
    # positions are only relative to objects unless asked for: nothing at the world frame
    assert not any(c.obj.quantity is Quantity.POSITION and c.region.frame.is_world
                   for arc in g.arcs for c in arc.constraints)
    # the bottle stays upright while carried: a narrow cone about the vertical
    carry = next(c for c in g.arcs[1].constraints if str(c.obj) == "bottle.q")
    axis = carry.region.frame.offset.rotation()[:, 2]
    assert carry.region.param("a1") < math.radians(30) and axis[2] > math.cos(math.radians(15))
    # the hands hold the objects: no constraints of their own
    assert not any(c.obj.subject in ("H1", "H2") for arc in g.arcs for c in arc.constraints)


def test_arc_intervals_cover_the_observed_durations_with_the_margin(learned) -> None:
    for i, arc in enumerate(learned.graph.arcs):
        (lo, hi), = arc.intervals
        durations = [nodes[i + 1].time - nodes[i].time for nodes in learned.matched]
        assert lo <= min(durations) * 0.7 + 1e-3 and hi >= max(durations) * 1.3 - 1e-3
        assert lo >= min(durations) * 0.7 - 2e-3 and hi <= max(durations) * 1.3 + 2e-3


def test_regions_grow_with_more_demonstrations(learned, learned_one) -> None:
    def cone(result, arc: int, subject: str):
        c = next(c for c in result.graph.arcs[arc].constraints if str(c.obj) == f"{subject}.q")
        return c.region.param("a1") - c.region.param("a0")

    assert cone(learned, 1, "bottle") >= cone(learned_one, 1, "bottle")
    assert cone(learned, 4, "bottle") >= cone(learned_one, 4, "bottle")
    for one, three in zip(learned_one.graph.arcs, learned.graph.arcs):
        assert three.intervals[0][0] <= one.intervals[0][0] and three.intervals[0][1] >= one.intervals[0][1]


def test_the_learned_strategy_accepts_its_demonstrations_and_a_held_out_one(learned, recordings, kb) -> None:
    for name in LEARNING + (HELD_OUT,):
        verdict = check_demonstration(learned.graph, recordings[name], kb)
        assert verdict.accepted, f"{name}: {verdict.reason}"
        assert list(verdict.node_times) == list(learned.graph.nodes)
        assert sorted(verdict.node_times.values()) == list(verdict.node_times.values())


def test_a_demonstration_of_another_task_is_rejected_with_a_reason(learned, learned_one, recordings, kb) -> None:
    for result in (learned, learned_one):
        verdict = check_demonstration(result.graph, recordings[OTHER_TASK], kb)
        assert not verdict.accepted
        assert verdict.reason.startswith(("node ", "arc ", "start node"))


def test_the_strategy_learned_from_one_demonstration_accepts_it(learned_one, recordings, kb) -> None:
    assert check_demonstration(learned_one.graph, recordings[LEARNING[0]], kb).accepted


CUP_IS_MUG = {"/cup/pose": "mug", "cup": "mug"}
#: what pour_in.sg asks that the bundled demonstrations (scripted before it did) may miss:
#: motion 1's Clearance of 150 mm and motion 5's return to within 20 mm of the start
NEWER_THAN_THE_DEMONSTRATIONS = ("cup in Clearance(d = 150 mm)", "at start(bottle)")


def test_the_demonstrations_are_consistent_with_the_library_pour_in(recordings, kb) -> None:
    # made in the kitchen, whose obstacles the cup's Clearance (motion 1) is measured against;
    # the recordings' cup (a pose topic or a /tf frame) is the kitchen's mug
    from stratgraph_cli.formats.mcap_reader import read_recording
    from stratgraph_cli.problem import load_world

    compiled = compile_file(strategies_dir() / "pour_in.sg")
    pour_in = expand(compiled.strategies["PourIn"], compiled.strategies)
    kitchen = load_world(scene=scenes_dir() / "kitchen_pour.yaml")[1]
    accepted = 0
    for name in LEARNING + (HELD_OUT,):
        verdict = check_demonstration(pour_in, read_recording(DEMOS / f"{name}.mcap", CUP_IS_MUG), kb, scene=kitchen)
        # every motion of the task is demonstrated; where one is refused, it is for what
        # the strategy asks beyond the demonstrations, nothing else
        refused_for = verdict.reason.split(" holds at none")[0]
        assert verdict.accepted or (refused_for.startswith(("node BringOver/cup_ready: ", "node t: "))
                                    and any(c in refused_for for c in NEWER_THAN_THE_DEMONSTRATIONS)), \
            f"{name}: {verdict.reason}"
        accepted += verdict.accepted
    assert accepted >= 1
    blind = check_demonstration(pour_in, recordings[LEARNING[0]], kb)  # no scene: nothing to measure against
    assert not blind.accepted and blind.reason.startswith("unverified") and "Clearance" in blind.reason
    verdict = check_demonstration(pour_in, read_recording(DEMOS / f"{OTHER_TASK}.mcap", CUP_IS_MUG), kb,
                                  scene=kitchen)
    assert not verdict.accepted and not verdict.reason.startswith("unverified")  # refused, not undecided


def test_the_emitted_text_compiles_back_to_a_strategy_that_accepts_the_same(learned, recordings, kb) -> None:
    text = emit_source([learned.graph], learned.uses)
    result = compile_text(text, "learned.sg", kb)
    assert not [d for d in result.diagnostics if d.severity == "error"], result.diagnostics
    graph = result.strategies[learned.graph.name]
    assert check_demonstration(graph, recordings[HELD_OUT], kb).accepted
    assert not check_demonstration(graph, recordings[OTHER_TASK], kb).accepted


def test_world_positions_are_learned_only_when_asked(recordings, kb) -> None:
    result = learn([recordings[LEARNING[0]]], kb, options=LearnOptions(world_positions=True, forces=False,
                                                                       joints=False))
    world = [c for arc in result.graph.arcs for c in arc.constraints
             if c.obj.quantity is Quantity.POSITION and c.region.frame.is_world]
    assert world  # the cup's carry to the pouring pose, for one
    assert not any(c.obj.subject == "F1" for arc in result.graph.arcs for c in arc.constraints)
    assert check_demonstration(result.graph, recordings[LEARNING[0]], kb).accepted


def test_checking_needs_a_linear_strategy_and_recorded_parameters(recordings, kb) -> None:
    compiled = compile_file(strategies_dir() / "pour_in.sg")
    with pytest.raises(InputError, match="linear strategy"):
        check_demonstration(compiled.strategies["PourIn"], recordings[HELD_OUT], kb)
    pour_in = expand(compiled.strategies["PourIn"], compiled.strategies)
    with pytest.raises(InputError, match="strategy parameter glass is not recorded"):
        check_demonstration(pour_in, recordings[HELD_OUT], kb, bindings={"cup": "glass"})


def test_learning_needs_an_object_of_the_knowledge_base(tmp_path, kb) -> None:
    from stratgraph_cli.formats.mcap_reader import read_recording
    from stratgraph_cli.formats.mcap_writer import McapWriter

    path = tmp_path / "w.mcap"
    with McapWriter(path, "ros2") as w:
        for i in range(100):
            w.write_pose("/widget/pose", 10 + 0.01 * i, "world", (0.001 * i, 0, 0), (0, 0, 0, 1))
    with pytest.raises(InputError, match="no tracked subject is a knowledge-base object"):
        learn([read_recording(path)], kb)


def test_velocity_regions_are_learned_when_asked_and_hold_on_the_demonstration(recordings, kb) -> None:
    recording = recordings[LEARNING[0]]
    result = learn([recording], kb, options=LearnOptions(velocities=True))
    velocity = [c for c in result.candidates if c.constraint.obj.quantity is Quantity.VELOCITY]
    assert velocity and any(c.kept for c in velocity)
    # still at the start: the kept velocity regions there are small (a box of ±0.1 m/s is 0.008 (m/s)³)
    start = [c for c in velocity if c.where == "s" and c.kept]
    assert start and all(c.volume < 0.008 for c in start)
    assert check_demonstration(result.graph, recording, kb).accepted


def test_without_a_named_region_the_learned_region_is_bound_to_the_other_object(recordings, kb) -> None:
    from dataclasses import replace

    from stratgraph_cli.kb import KnowledgeBase

    # a knowledge base whose cups store no regions: the relation must be learned in the cup's frame
    bare = KnowledgeBase({**kb.types, "Cup": replace(kb.get("Cup"), regions={})})
    result = learn([recordings[n] for n in LEARNING], bare)
    for arc in result.graph.arcs[2:4]:  # the tilt and the erection
        relative = [c for c in arc.constraints if c.obj.quantity is Quantity.POSITION]
        assert len(relative) == 1
        c = relative[0]
        assert c.obj.subject == "bottle" and c.region.frame.subject == "cup" and c.region.named is None
    assert check_demonstration(result.graph, recordings[HELD_OUT], bare).accepted
    assert not check_demonstration(result.graph, recordings[OTHER_TASK], bare).accepted


def test_margins_grow_by_the_prediction_factor_of_the_number_of_demonstrations() -> None:
    from stratgraph_cli.learning.options import prediction_factor

    # t(0.975, n - 1) * sqrt(1 + 1/n): Student's t quantiles 12.706, 4.303, 2.571
    assert prediction_factor(1) == 0.0
    assert prediction_factor(2) == pytest.approx(12.706 * math.sqrt(1.5), rel=1e-3)
    assert prediction_factor(3) == pytest.approx(4.303 * math.sqrt(4 / 3), rel=1e-3)
    assert prediction_factor(6) == pytest.approx(2.571 * math.sqrt(7 / 6), rel=1e-3)
    assert LearnOptions(spread_factor=2.0).factor(3) == 2.0


def test_every_region_relative_to_an_object_is_in_one_frame_of_it(learned, recordings, kb) -> None:
    """One frame per relation (subject point, other object) for every node and arc, so that
    consecutive regions keep overlapping on an object of another size (a glass is 2 cm
    taller than the demonstrated cup; an arc in the cup's opening and its target in the
    cup's bottom would part on it), and it is the frame nearest at the closest approach."""
    for result in (learned, learn([recordings[OTHER_TASK]], kb)):
        frames: dict[tuple, set] = {}
        constraints = [c for arc in result.graph.arcs for c in arc.constraints]
        constraints += [c for node in result.graph.nodes.values() for c in node.constraints]
        for c in constraints:
            if c.obj.quantity is Quantity.POSITION and c.region.frame.subject is not None:
                frames.setdefault((c.obj.subject, c.obj.frame, c.region.frame.subject), set()).add(c.region.frame.frame)
        assert frames and all(len(f) == 1 for f in frames.values()), frames
    place = learn([recordings[OTHER_TASK]], kb)  # put down beside the cup: related to its bottom (origin)
    assert {c.region.frame.frame for node in place.graph.nodes.values() for c in node.constraints
            if c.obj.quantity is Quantity.POSITION and c.region.frame.subject == "cup"} == {None}
