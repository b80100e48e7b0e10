"""The compiler: SI values, knowledge-base resolution, frames, calls, imports, the API."""

from __future__ import annotations

import math

import pytest

from stratgraph_cli.errors import InputError, LanguageError
from stratgraph_cli.kb import load_knowledge_base
from stratgraph_cli.lang import codes
from stratgraph_cli.lang.compiler import compile_file, compile_text, load_strategy, load_tdcsp
from stratgraph_cli.model.constraints import FrameRef, Quantity, RegionKind
from stratgraph_cli.model.graph import UNBOUNDED, NodeKind
from stratgraph_cli.model.tdcsp import SPLIT_SUFFIX
from stratgraph_cli.pose import Pose

from stratgraph_cli.resources import strategies_dir

LIBRARY_FILES = sorted(strategies_dir().glob("*.sg"))



def compile_ok(text: str):
    result = compile_text(text, "t.sg")
    assert result.diagnostics == [], [str(d.message) for d in result.diagnostics]
    return result


def test_values_are_si_and_frames_resolved():
    result = compile_ok('''use Cup, Bottle from "objects"
    strategy A(bottle: Bottle, cup: Cup) {
        start s
        target t at [1 s, 2500 ms] | [3 s, inf]
        node a
        s -> a [500 ms, 2 s] {
            bottle.opening.r in Cylinder(r0 = 0 mm, r1 = 3 cm, h = 0.15 m) at cup.opening * Pose(xyz = [0 mm, 0 mm, 20 mm], rpy = [0 deg, 0 deg, 90 deg])
            bottle.q in Cone(a0 = 0 deg, a1 = 30 deg, h = 1) at world
            H1.theta[0..2] in Cube(r = [1 rad, 90 deg, 10 deg])
            H1.v in Sphere(r0 = 0 mm/s, r1 = 1 m/s) at world
            F1.f in Cube(r = [2 N, 2 N, 50 N]) at H1
        }
        a -> t
    }''')
    g = result.strategies["A"]
    assert g.nodes["t"].window == ((1.0, 2.5), (3.0, math.inf))
    assert g.nodes["s"].kind is NodeKind.START and g.nodes["t"].kind is NodeKind.TARGET
    arc = g.arcs[0]
    assert arc.intervals == ((0.5, 2.0),)
    assert g.arcs[1].intervals == UNBOUNDED
    cyl, cone, joints, velocity, force = arc.constraints
    assert cyl.obj.subject == "bottle" and cyl.obj.frame == "opening" and cyl.obj.quantity is Quantity.POSITION
    assert cyl.region.kind is RegionKind.CYLINDER
    assert cyl.region.param_dict == pytest.approx({"r0": 0.0, "r1": 0.03, "h": 0.15})
    assert cyl.region.frame.subject == "cup" and cyl.region.frame.frame == "opening"
    assert cyl.region.frame.offset.xyz == pytest.approx((0.0, 0.0, 0.02))
    assert cyl.region.frame.offset.rpy == pytest.approx((0.0, 0.0, math.pi / 2))
    assert cone.region.param("a1") == pytest.approx(math.radians(30)) and cone.region.param("h") == 1.0
    assert cone.region.frame == FrameRef()
    assert joints.obj.indices == (0, 1, 2)
    assert joints.region.param("r") == pytest.approx((1.0, math.pi / 2, math.radians(10)))
    assert velocity.region.param("r1") == 1.0 and velocity.obj.quantity is Quantity.VELOCITY
    assert force.region.frame == FrameRef("H1")
    assert cyl.span.line == 7


def test_named_regions_bind_the_knowledge_base_region_to_the_subject():
    g = compile_ok('''use Cup, Bottle from "objects"
    strategy A(bottle: Bottle, mycup: Cup) {
        start s
        target t { bottle.opening.r in mycup.opening }
        s -> t
    }''').strategies["A"]
    (c,) = g.nodes["t"].constraints
    kb_region = load_knowledge_base().get("Cup").regions["opening"]
    assert c.region == kb_region.bind("mycup")
    assert c.region.named == "mycup.opening"


def test_composed_poses_multiply_in_order():
    g = compile_ok('''strategy A() {
        start s
        target t
        s -> t { H1.r in Sphere(r0 = 0 mm, r1 = 1 mm) at world * Pose(xyz = [1 m, 0 m, 0 m], rpy = [0 deg, 0 deg, 90 deg]) * Pose(xyz = [1 m, 0 m, 0 m]) }
    }''').strategies["A"]
    offset = g.arcs[0].constraints[0].region.frame.offset
    expected = Pose((1.0, 0.0, 0.0), (0.0, 0.0, math.pi / 2)).compose(Pose((1.0, 0.0, 0.0)))
    assert offset.xyz == pytest.approx(expected.xyz) and offset.xyz == pytest.approx((1.0, 1.0, 0.0))


def test_sub_strategy_calls_are_bound_by_name_in_parameter_order():
    result = compile_ok('''use Cup, Bottle from "objects"
    strategy Sub(cup: Cup, bottle: Bottle) { start s target t s -> t [0 s, 1 s] }
    strategy Main(b: Bottle, c: Cup) {
        start s
        target t
        s -> t [0 s, 20 s] : Sub(bottle = b, cup = c)
    }''')
    arc = result.strategies["Main"].arcs[0]
    assert arc.call.strategy == "Sub" and arc.call.arguments == (("cup", "c"), ("bottle", "b"))
    assert arc.intervals == ((0.0, 20.0),)
    assert set(result.available) == {"Sub", "Main"}


def test_kb_types_come_from_a_given_knowledge_base(write):
    objects = write("objs/spoon.yaml", "name: Spoon\ngeometry:\n  - {shape: box, size: [0.2, 0.03, 0.01]}\n"
                    "frames:\n  tip: {xyz: [0.1, 0.0, 0.0]}\n")
    kb = load_knowledge_base([objects.parent])
    path = write("s.sg", 'use Spoon from "objects"\nstrategy A(s1: Spoon) { start s target t s -> t { '
                 's1.tip.r in Sphere(r0 = 0 mm, r1 = 5 mm) at world } }\n')
    result = compile_file(path, kb=kb)
    assert result.ok, result.diagnostics
    assert result.strategies["A"].arcs[0].constraints[0].obj.frame == "tip"
    # the same file against the shipped knowledge base: Spoon is unknown there
    assert [d.code for d in compile_file(path).diagnostics] == [codes.UNKNOWN_OBJECT_TYPE]
    # a folder of object files can be used directly, relative to the file
    local = write("t.sg", 'use Spoon from "objs"\nstrategy A(s1: Spoon) { start s target t s -> t }\n')
    assert compile_file(local).ok


def test_strategies_are_used_from_other_files_beside_the_file_then_the_library(write):
    write("lib/sub.sg", 'use Cup from "objects"\nstrategy Hold(cup: Cup) { start s target t s -> t [0 s, 1 s] }\n')
    main = write("lib/main.sg", 'use Cup from "objects"\nuse Hold from "sub.sg"\nuse BringOver from "pour_in.sg"\n'
                 'strategy M(cup: Cup) { start s target t s -> t : Hold(cup = cup) }\n')
    result = compile_file(main)
    assert result.ok, result.diagnostics
    assert {"Hold", "BringOver", "M"} <= set(result.available)
    tdcsp = load_tdcsp(main)
    assert tdcsp.arcs[0].intervals == ((0.0, 1.0),)


def test_files_that_use_each_other_are_an_import_cycle(write):
    write("a.sg", 'use B from "b.sg"\nstrategy A() { start s target t s -> t }\n')
    b = write("b.sg", 'use A from "a.sg"\nstrategy B() { start s target t s -> t }\n')
    result = compile_file(b)
    found = [d.code for d in result.diagnostics]
    assert codes.IMPORT_CYCLE in found or codes.BAD_USE_SOURCE in found
    a_result = compile_file(b.parent / "a.sg")
    assert codes.BAD_USE_SOURCE in [d.code for d in a_result.diagnostics]


def test_an_import_cycle_is_reported_at_the_use_that_closes_it(write):
    write("a.sg", 'use B from "b.sg"\nstrategy A() { start s target t s -> t }\n')
    write("b.sg", 'use A from "a.sg"\nstrategy B() { start s target t s -> t }\n')
    from stratgraph_cli.lang.compiler import Compiler

    compiler = Compiler()
    a = compiler.compile_file(write("a.sg", 'use B from "b.sg"\nstrategy A() { start s target t s -> t }\n'))
    b = compiler.compile_file(a.path.replace("a.sg", "b.sg"))
    assert [d.code for d in b.diagnostics] == [codes.IMPORT_CYCLE]
    assert [d.code for d in a.diagnostics] == [codes.BAD_USE_SOURCE]


def test_load_strategy_picks_the_last_or_the_named_one():
    pour = next(p for p in LIBRARY_FILES if p.name == "pour_in.sg")
    assert load_strategy(pour).name == "PourIn"
    assert load_strategy(pour, "BringOver").name == "BringOver"
    with pytest.raises(InputError, match="no strategy named 'Nope'"):
        load_strategy(pour, "Nope")


def test_load_strategy_raises_language_error_with_every_diagnostic(write):
    path = write("bad.sg", "strategy A() { start s target t s -> x\n x -> y }\n")
    with pytest.raises(LanguageError) as info:
        load_strategy(path)
    assert [d.code for d in info.value.diagnostics] == [codes.UNKNOWN_NODE] * 3
    assert str(path) in str(info.value) and "[E108]" in str(info.value)


def test_load_tdcsp_expands_and_splits_constrained_nodes():
    pour = next(p for p in LIBRARY_FILES if p.name == "pour_in.sg")
    tdcsp = load_tdcsp(pour)
    assert tdcsp.strategy == "PourIn" and tdcsp.start == "s"
    assert "above" + SPLIT_SUFFIX in tdcsp.variables
    split = [a for a in tdcsp.arcs if a.node == "above"]
    assert len(split) == 1 and split[0].intervals == ((0.0, 0.0),)
    assert split[0].constraints[0].region.named == "cup.opening"
    assert not any(a.source.startswith("BringOver/") and a.target.startswith("ErectAndReturn/") for a in tdcsp.arcs)


def test_unreadable_paths_are_input_errors(tmp_path):
    with pytest.raises(InputError, match="no such file"):
        compile_file(tmp_path / "missing.sg")
    with pytest.raises(InputError, match="directory"):
        compile_file(tmp_path)


@pytest.mark.parametrize("path", LIBRARY_FILES, ids=lambda p: p.name)
def test_every_library_file_compiles_clean_and_lowers(path):
    result = compile_file(path)
    assert result.diagnostics == []
    for name in result.strategies:
        tdcsp = load_tdcsp(path, name)
        assert tdcsp.variables[0] == tdcsp.start
        assert all(lo <= hi for a in tdcsp.arcs for lo, hi in a.intervals)


def test_library_covers_the_paper_figures():
    names = {p.name: set(compile_file(p).strategies) for p in LIBRARY_FILES}
    assert names["d2_bypass.sg"] == {"D2_1", "D2_2", "D2_3"}
    assert "PourIn" in names["pour_in.sg"] and "PowerfulPouring" in names["powerful_pouring.sg"]
    fig1 = compile_file(next(p for p in LIBRARY_FILES if p.name == "fig1_example.sg")).strategies["PickAndPlace"]
    assert fig1.conditional_arcs and any(a.call for a in fig1.arcs)
    grasp = compile_file(next(p for p in LIBRARY_FILES if p.name == "force_grasp.sg")).strategies["ForceGrasp"]
    assert grasp.conditional_arcs[0].condition[0].obj.subject == "F1"
    assert any(a.call and a.call.strategy == "Grasp" for a in grasp.arcs)
    d1 = compile_file(next(p for p in LIBRARY_FILES if p.name == "d1_two_objects.sg")).strategies["D1"]
    assert [(a.source, a.target) for a in d1.arcs] == [("s", "t"), ("s", "t")]
    pour = compile_file(next(p for p in LIBRARY_FILES if p.name == "pour_in.sg")).strategies
    expanded_motions = load_tdcsp(next(p for p in LIBRARY_FILES if p.name == "pour_in.sg"))
    assert sum(1 for a in expanded_motions.arcs if a.node is None) == 5
    assert pour["PourIn"].parameters[0].type_name == "Bottle"


def test_temporally_inconsistent_strategies_point_at_the_conflict(write):
    path = write("late.sg", "strategy Late() {\n    start s\n    target t at [0 s, 2 s]\n    node a\n"
                 "    s -> a [1 s, 2 s]\n    a -> t [3 s, 4 s]\n}\n")
    (d,) = compile_file(path).diagnostics
    assert d.code == codes.TEMPORALLY_INCONSISTENT and (d.span.line, d.span.col) == (3, 12)
    assert any(":6:5: arc a -> t" in note for note in d.notes)
    # loading does not solve: the planner and `tcsp` report the inconsistency themselves
    assert load_tdcsp(path).windows[0].intervals == ((0.0, 2.0),)


def test_temporal_conflicts_inside_sub_strategies_are_found(write):
    path = write("sub.sg", "strategy Slow() { start s target t s -> t [10 s, 20 s] }\n"
                 "strategy Main() { start s target t at [0 s, 5 s] s -> t : Slow() }\n")
    found = compile_file(path).diagnostics
    assert [d.code for d in found] == [codes.TEMPORALLY_INCONSISTENT]
    assert "Main" in found[0].message


def test_the_tour_of_the_docs_compiles_clean():
    import re
    from pathlib import Path

    doc = (Path(__file__).resolve().parents[2] / "docs" / "language.md").read_text(encoding="utf-8")
    tour = re.search(r"```\n(.*?)```", doc, re.S).group(1)
    result = compile_text(tour, "docs/tour.sg")
    assert result.diagnostics == [] and list(result.strategies) == ["Pour"]
    assert result.strategies["Pour"].conditional_arcs[0].priority == 2


def test_a_generated_strategy_of_1000_nodes_and_2000_arcs_compiles_and_lowers():
    import importlib.util
    from pathlib import Path

    from stratgraph_cli.lang.compiler import Compiler
    from stratgraph_cli.model.expand import expand
    from stratgraph_cli.model.lower import lower

    script = Path(__file__).resolve().parents[2] / "benchmarks" / "lang_compile.py"
    spec = importlib.util.spec_from_file_location("lang_compile", script)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    result = Compiler(check_time=False).compile_source(module.generate(1000), "big.sg")
    assert result.diagnostics == []
    graph = result.strategies["Big"]
    assert len(graph.nodes) == 1000 and len(graph.arcs) == 1997
    tdcsp = lower(expand(graph, result.available))
    assert len(tdcsp.variables) == 1000 and len(tdcsp.arcs) == 1997


def test_a_strategy_without_parameters_may_drop_the_parentheses():
    text = "strategy Reach {\n    start s\n    target t\n    s -> t [0 s, 5 s] { H1.theta[0] in Cube(r = [90 deg]) }\n}\n"
    result = compile_text(text, "reach.sg")
    assert not result.diagnostics
    graph = result.strategies["Reach"]
    assert graph.parameters == () or list(graph.parameters) == []
    assert [(a.source, a.target) for a in graph.arcs] == [("s", "t")]
    assert compile_text(text.replace("Reach {", "Reach() {"), "reach.sg").strategies["Reach"].arcs == graph.arcs


def test_a_sphere_on_one_joint_value_points_to_the_cube_that_bounds_it(write):
    path = write("one.sg", "strategy One() {\n    start s\n    target t\n"
                 "    s -> t { H1.theta[6] in Sphere(r0 = 0 deg, r1 = 15 deg) }\n}\n")
    (d,) = compile_file(path).diagnostics
    assert d.code == codes.SPACE_MISMATCH and (d.span.line, d.span.col) == (4, 29)
    assert list(d.notes) == ["use a Cube(r = [...]): one half-extent per value"]
