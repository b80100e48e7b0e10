"""The reserved hand frame ``fingertips``: ``G1.fingertips.r`` compiles to a constrained
object of every fingertip of the hand; on anything but a hand's position it is an error
that says what to write instead."""

from __future__ import annotations

import pytest

from stratgraph_cli.lang import codes
from stratgraph_cli.lang.compiler import compile_text, load_tdcsp
from stratgraph_cli.lang.emit import emit_source
from stratgraph_cli.model.constraints import FINGERTIPS, FrameRef, Quantity, RegionKind
from stratgraph_cli.resources import strategies_dir

HEAD = '''use Box from "objects"
strategy A(object: Box) {
    start s
    target t
    s -> t [0 s, 1 s] {
'''


def _compile(line: str):
    return compile_text(HEAD + "        " + line + "\n    }\n}\n", "t.sg")


def test_hand_fingertips_position_compiles_to_one_constrained_object():
    result = _compile("G1.fingertips.r in Cylinder(r0 = 40 mm, r1 = 50 mm, h = 95 mm) at object")
    assert result.diagnostics == []
    (arc,) = result.strategies["A"].arcs
    (c,) = arc.constraints
    assert (c.obj.subject, c.obj.frame, c.obj.quantity) == ("G1", FINGERTIPS, Quantity.POSITION)
    assert str(c.obj) == "G1.fingertips.r"
    assert c.region.kind is RegionKind.CYLINDER and c.region.frame == FrameRef("object")
    assert dict(c.region.params) == pytest.approx({"r0": 0.04, "r1": 0.05, "h": 0.095})
    # emitted back as written (learning writes strategies with emit_source)
    assert "G1.fingertips.r in Cylinder(r0 = 40 mm, r1 = 50 mm, h = 95 mm) at object" in emit_source(
        list(result.strategies.values()), ["Box"])


@pytest.mark.parametrize("line, code, words", [
    ("H1.fingertips.r in Sphere(r0 = 0 mm, r1 = 45 mm) at object.centre", codes.UNKNOWN_FRAME,
     ["'fingertips' is a frame of hands", "'H1' is an arm", "G1.fingertips.r"]),
    ("F1.fingertips.r in Sphere(r0 = 0 mm, r1 = 45 mm) at object.centre", codes.UNKNOWN_FRAME,
     ["'fingertips' is a frame of hands", "'F1' is a sensor"]),
    ("object.fingertips.r in Sphere(r0 = 0 mm, r1 = 45 mm) at world", codes.UNKNOWN_FRAME,
     ["object type Box has no frame 'fingertips'", "a frame of hands only"]),
    ("G1.fingertips.q in Cone(a0 = 0 deg, a1 = 10 deg, h = 1) at world", codes.BAD_CONSTRAINED_OBJECT,
     ["positions only", "G1.fingertips.r"]),
    ("H1.r in Sphere(r0 = 0 mm, r1 = 45 mm) at G1.fingertips", codes.UNKNOWN_FRAME,
     ["several frames", "at H1"]),
    ("G1.palm.r in Sphere(r0 = 0 mm, r1 = 45 mm) at world", codes.UNKNOWN_FRAME,
     ["no frame 'palm'", "G1.fingertips.r"]),
])
def test_fingertips_anywhere_else_is_one_clear_error(line, code, words):
    result = _compile(line)
    (d,) = result.diagnostics
    assert d.code == code
    text = " ".join([d.message, *d.notes])
    for word in words:
        assert word in text, text
    assert d.span.line == 6  # at the constraint's line


def test_the_library_force_grasp_constrains_fingertips_not_finger_joints():
    tdcsp = load_tdcsp(strategies_dir() / "force_grasp.sg", "ForceGrasp")
    objects = {str(c.obj) for arc in tdcsp.arcs for c in arc.constraints}
    assert "G1.fingertips.r" in objects
    assert not any(o.startswith("G1.theta") for o in objects)
