"""Type checking of domain constraints: constrained objects, regions and frames against
the knowledge base, region parameters against Table I, a region's space against its object,
a Clearance on a whole subject (frames and poses: :mod:`stratgraph_cli.lang.frame_check`).

The second layer of :class:`~stratgraph_cli.lang.resolve.StrategyResolver` (it
needs the parameters' types, ``self.subjects``, and the file's imported types). The
tables here (region parameters, quantities and their units) are the language's own
and are read by the language server too.
"""

from __future__ import annotations

import math

from stratgraph_cli.diagnostics import Span
from stratgraph_cli.lang import codes, syntax
from stratgraph_cli.lang.frame_check import FrameChecker
from stratgraph_cli.lang.quantities import suggest
from stratgraph_cli.model.constraints import (
    FINGERTIPS, MIN_DIMENSION, REGION_PARAMETERS, WORLD, ConstrainedObject, DomainConstraint, Quantity,
    RegionKind, RegionSpec, is_hand, is_manipulator)
from stratgraph_cli.model.units import Dimension
from stratgraph_cli.regions.rules import validate_params

#: Dimension of each quantity's values (θ: the number of selected joints).
QUANTITY_DIMENSION = {Quantity.POSITION: 3, Quantity.ORIENTATION: 3, Quantity.VELOCITY: 3,
                      Quantity.FORCE: 3, Quantity.JOINTS: None, Quantity.BODY: None}
#: Units admissible for the values of each quantity.
QUANTITY_UNITS = {
    Quantity.POSITION: (Dimension.LENGTH,),
    Quantity.ORIENTATION: (Dimension.ANGLE,),
    Quantity.VELOCITY: (Dimension.VELOCITY,),
    Quantity.FORCE: (Dimension.FORCE,),
    Quantity.JOINTS: (Dimension.ANGLE, Dimension.LENGTH),
    Quantity.BODY: (Dimension.LENGTH,),
}
QUANTITY_WORDS = {Quantity.POSITION: "position", Quantity.ORIENTATION: "orientation",
                  Quantity.VELOCITY: "velocity", Quantity.FORCE: "force", Quantity.JOINTS: "joint values",
                  Quantity.BODY: "body"}
TWO_PI = 2.0 * math.pi
#: Enum members by their written name (a dict lookup is much faster than Enum(value)); a
#: body is written as the bare subject (``cup``), never ``cup.body``.
QUANTITIES = {q.value: q for q in Quantity if q is not Quantity.BODY}
REGION_KINDS = {k.value: k for k in RegionKind}
_ANGLE_TOLERANCE = 1e-9


def param_dimensions(quantity: Quantity, kind: RegionKind, name: str) -> tuple[Dimension, ...]:
    """Admissible units of region parameter ``name`` on a constrained object of ``quantity``."""
    if kind is RegionKind.CLEARANCE:
        return (Dimension.LENGTH,)
    if kind is RegionKind.CONE and name in ("a0", "a1"):
        return (Dimension.ANGLE,)
    if kind is RegionKind.CONE and name == "h" and quantity is Quantity.ORIENTATION:
        return (Dimension.NONE,)
    return QUANTITY_UNITS[quantity]


def _a(noun: str) -> str:
    """'a position', 'an orientation'."""
    return ("an " if noun[0] in "aeio" else "a ") + noun


class ConstraintChecker(FrameChecker):
    """Checks and builds the domain constraints of one strategy block (``self.subjects``:
    parameter name -> type name, ``self.scope.types``: type name -> kb ObjectType)."""

    # -- domain constraints
    def block(self, block: syntax.Block, condition: bool = False) -> tuple[DomainConstraint, ...]:
        """The constraints of ``block`` (a conditional arc's ``when`` block when ``condition``)."""
        out = []
        for c in block.constraints:
            if condition and len(c.obj.parts) == 1:
                self.err(codes.CLEARANCE_SUBJECT, "a Clearance is a domain constraint of arcs and nodes, not a "
                         "condition of a conditional arc", c.span)
                continue
            constraint = self.constraint(c)
            if constraint is not None:
                out.append(constraint)
        return tuple(out)

    def constraint(self, c: syntax.Constraint) -> DomainConstraint | None:
        obj = self.constrained_object(c.obj)
        if obj is None:
            return None
        if isinstance(c.region, syntax.NamedRegion):
            if obj.quantity is Quantity.BODY:
                self.err(codes.CLEARANCE_SUBJECT, f"a whole subject ('{obj.subject}') is constrained by a Clearance "
                         f"only, not by the region {c.region.subject.text}.{c.region.name.text}", c.region.span,
                         f"a position: {obj.subject}.r in {c.region.subject.text}.{c.region.name.text}")
                return None
            region = self.named_region(c.region)
        else:
            region = self.shaped_region(c.region, obj)
        if region is None:
            return None
        if not self.space_fits(obj, region, c.region.span):
            return None
        return DomainConstraint(obj, region, span=c.span)

    def subject_type(self, name: syntax.Name):
        """The kb ObjectType of a parameter, None for a manipulator; reports unknown subjects."""
        text = name.text
        if text in self.subjects:
            return self.scope.types.get(self.subjects[text], False)
        if is_manipulator(text):
            return None
        self.err(codes.UNKNOWN_SUBJECT, f"'{text}' is neither a parameter of {self.decl.name.text} nor a "
                 "manipulator (H1, G1, F1, ...)", name.span, *suggest(text, self.subjects))
        return False

    def constrained_object(self, ref: syntax.ObjectRef) -> ConstrainedObject | None:
        parts = ref.parts
        if len(parts) > 3:
            self.err(codes.BAD_CONSTRAINED_OBJECT, "a constrained object is SUBJECT.QUANTITY or "
                     "SUBJECT.FRAME.QUANTITY (or SUBJECT, its body, for a Clearance)", ref.span)
            return None
        if len(parts) == 1:
            return self.body(ref)
        subject, quantity_name = parts[0], parts[-1]
        frame = parts[1] if len(parts) == 3 else None
        obj_type = self.subject_type(subject)
        if obj_type is False:
            return None
        quantity = QUANTITIES.get(quantity_name.text)
        if quantity is None:
            self.err(codes.BAD_CONSTRAINED_OBJECT, f"unknown quantity '{quantity_name.text}'", quantity_name.span,
                     "quantities: r (position), q (orientation), v (velocity), f (force), theta (joint values)",
                     *suggest(quantity_name.text, [q.value for q in Quantity]))
            return None
        manipulator = obj_type is None
        if quantity is Quantity.JOINTS and not manipulator:
            self.err(codes.BAD_CONSTRAINED_OBJECT, f"'{subject.text}' is an object; only manipulators "
                     "(H1, G1, ...) have joint values theta", quantity_name.span)
            return None
        if frame is not None:
            if manipulator and frame.text == FINGERTIPS:
                if not self.fingertips_fit(subject, quantity, ref):
                    return None
            elif manipulator:
                self.err(codes.UNKNOWN_FRAME, f"manipulator '{subject.text}' has no frame '{frame.text}' in a strategy",
                         frame.span, *((f"a hand's one frame is '{FINGERTIPS}' (all its fingertips): "
                                        f"{subject.text}.{FINGERTIPS}.r",) if is_hand(subject.text) else ()))
                return None
            elif frame.text not in obj_type.frames:
                self.err(codes.UNKNOWN_FRAME, f"object type {obj_type.name} has no frame '{frame.text}'",
                         frame.span, f"its frames: {', '.join(obj_type.frames) or 'none'}",
                         *suggest(frame.text, obj_type.frames),
                         *((f"'{FINGERTIPS}' is a frame of hands only: G1.{FINGERTIPS}.r",) if frame.text == FINGERTIPS
                           else ()))
                return None
        indices = self.selection(ref, quantity) if ref.selection is not None else None
        if ref.selection is not None and indices is None:
            return None
        return ConstrainedObject(subject.text, quantity, frame.text if frame else None, indices)

    def body(self, ref: syntax.ObjectRef) -> ConstrainedObject | None:
        """A bare subject: the body of an object or of an arm or hand (for a Clearance)."""
        subject = ref.parts[0]
        obj_type = self.subject_type(subject)
        if obj_type is False:
            return None
        if obj_type is None and subject.text[0] == "F":
            self.err(codes.CLEARANCE_SUBJECT, f"'{subject.text}' is a sensor: it has no body to keep clear",
                     subject.span, "an object (cup), an arm (H1) or a hand (G1) keeps a Clearance")
            return None
        if ref.selection is not None:
            self.err(codes.BAD_SELECTION, f"the body '{subject.text}' has no components to select", ref.span)
            return None
        return ConstrainedObject(subject.text, Quantity.BODY)

    def fingertips_fit(self, subject: syntax.Name, quantity: Quantity, ref: syntax.ObjectRef) -> bool:
        """``H.fingertips.r`` needs a hand ``G1..`` and a position; reports otherwise."""
        frame = ref.parts[1]
        if not is_hand(subject.text):
            arm = subject.text.startswith("H")
            notes = (f"the fingertips of the hand on that arm are G{subject.text[1:]}.{FINGERTIPS}.r",) if arm else ()
            self.err(codes.UNKNOWN_FRAME, f"'{FINGERTIPS}' is a frame of hands (G1, G2, ...); '{subject.text}' is "
                     f"{'an arm' if arm else 'a sensor'}", frame.span, *notes)
            return False
        if quantity is not Quantity.POSITION:
            self.err(codes.BAD_CONSTRAINED_OBJECT, f"the fingertips of {subject.text} are constrained by their "
                     f"positions only: {subject.text}.{FINGERTIPS}.r", ref.parts[-1].span)
            return False
        return True

    def selection(self, ref: syntax.ObjectRef, quantity: Quantity) -> tuple[int, ...] | None:
        if quantity is Quantity.ORIENTATION:
            self.err(codes.BAD_SELECTION, "an orientation has no components to select", ref.span)
            return None
        limit = None if quantity is Quantity.JOINTS else 3
        out: list[int] = []
        for index in ref.selection:
            numbers = [index.lo] + ([index.hi] if index.hi is not None else [])
            values = []
            for n in numbers:
                if not n.number.isdigit() or len(n.number) > 3:
                    self.err(codes.BAD_SELECTION, f"an index is a whole number from 0 to 999, not {n.number}",
                             n.span)
                    return None
                values.append(int(n.number))
            lo, hi = values[0], values[-1]
            if hi < lo:
                self.err(codes.BAD_SELECTION, f"empty range {lo}..{hi}", index.span, "write the smaller index first")
                return None
            if limit is not None and hi >= limit:
                self.err(codes.BAD_SELECTION, f"a {QUANTITY_WORDS[quantity]} has components 0..2 (x, y, z)",
                         index.span)
                return None
            for i in range(lo, hi + 1):
                if i in out:
                    self.err(codes.BAD_SELECTION, f"index {i} is selected twice", index.span)
                    return None
                out.append(i)
        return tuple(out)

    def named_region(self, region: syntax.NamedRegion) -> RegionSpec | None:
        obj_type = self.subject_type(region.subject)
        if obj_type is False:
            return None
        if obj_type is None:
            self.err(codes.UNKNOWN_NAMED_REGION, f"manipulator '{region.subject.text}' has no named regions",
                     region.span)
            return None
        kb_region = obj_type.regions.get(region.name.text)
        if kb_region is None:
            self.err(codes.UNKNOWN_NAMED_REGION, f"object type {obj_type.name} has no region '{region.name.text}'",
                     region.name.span, f"its regions: {', '.join(obj_type.regions) or 'none'}",
                     *suggest(region.name.text, obj_type.regions))
            return None
        return kb_region.bind(region.subject.text)

    def shaped_region(self, region: syntax.ShapedRegion, obj: ConstrainedObject) -> RegionSpec | None:
        call = region.call
        kind = REGION_KINDS.get(call.name.text)
        if kind is None:
            self.err(codes.UNKNOWN_REGION_TYPE, f"unknown region type '{call.name.text}'", call.name.span,
                     "region types: Sphere, Cube, Cone, Cylinder (Table I), Clearance",
                     *suggest(call.name.text, [k.value for k in RegionKind]))
            return None
        if (kind is RegionKind.CLEARANCE) != (obj.quantity is Quantity.BODY):
            if kind is RegionKind.CLEARANCE:
                self.err(codes.CLEARANCE_SUBJECT, f"a Clearance constrains a whole subject, not {_a(QUANTITY_WORDS[obj.quantity])} "
                         f"({obj})", region.span, f"{obj.subject} in Clearance(d = ...): the body of "
                         f"{obj.subject} keeps d from every obstacle")
            else:
                self.err(codes.CLEARANCE_SUBJECT, f"a whole subject ('{obj.subject}') is constrained by a Clearance "
                         f"only, not by a {kind.value}", region.span,
                         f"its position: {obj.subject}.r in {kind.value}(...), its orientation: {obj.subject}.q")
            return None
        if kind is RegionKind.CLEARANCE and region.placement is not None:
            self.err(codes.PLACED_CLEARANCE, "a Clearance is measured to the scene's obstacles and takes no 'at'",
                     region.placement.span)
            return None
        wanted = REGION_PARAMETERS[kind]
        given: dict[str, syntax.Value] = {}
        ok = True
        for arg in call.arguments:
            pname = arg.name.text
            if pname not in wanted:
                self.err(codes.UNKNOWN_REGION_PARAMETER, f"{kind.value} has no parameter '{pname}'", arg.name.span,
                         f"its parameters: {', '.join(wanted)}", *suggest(pname, wanted))
                ok = False
            elif pname in given:
                self.err(codes.UNKNOWN_REGION_PARAMETER, f"parameter '{pname}' is given twice", arg.name.span)
                ok = False
            else:
                given[pname] = arg.value
        missing = [p for p in wanted if p not in given]
        if missing:
            self.err(codes.MISSING_REGION_PARAMETER, f"{kind.value} needs {', '.join(missing)}", call.span,
                     f"{kind.value}({', '.join(p + ' = ...' for p in wanted)})")
            ok = False
        values: dict[str, float | tuple[float, ...]] = {}
        for pname, value in given.items():
            dims = param_dimensions(obj.quantity, kind, pname)
            what = f"{kind.value} parameter {pname} on {_a(QUANTITY_WORDS[obj.quantity])}"
            if kind is RegionKind.CUBE:
                if not isinstance(value, syntax.Vector):
                    self.err(codes.BAD_VALUE_SHAPE, "Cube r is a list of half-extents such as [10 mm, 10 mm, 5 mm]",
                             value.span)
                    ok = False
                    continue
                if not value.items:
                    self.err(codes.BAD_VALUE_SHAPE, "Cube r needs at least one half-extent", value.span)
                    ok = False
                    continue
                items = [self.quantity(q, dims, what) for q in value.items]
                if any(v is None for v in items):
                    ok = False
                    continue
                for q, v in zip(value.items, items):
                    if v < 0:
                        self.err(codes.PARAMETER_OUT_OF_RANGE, "half-extents of a Cube are ≥ 0", q.span)
                        ok = False
                values[pname] = tuple(items)
            else:
                if not isinstance(value, syntax.Quantity):
                    self.err(codes.BAD_VALUE_SHAPE, f"{kind.value} parameter {pname} is a single value", value.span)
                    ok = False
                    continue
                v = self.quantity(value, dims, what)
                if v is None:
                    ok = False
                    continue
                values[pname] = v
        if not ok:
            return None
        if not self.in_range(kind, values, call, given, obj):
            return None
        frame = self.placement(region.placement, obj) if region.placement is not None else WORLD
        if frame is None:
            return None
        params = tuple((p, values[p]) for p in wanted)
        return RegionSpec(kind, params, frame)

    def in_range(self, kind: RegionKind, v: dict, call: syntax.Call, given: dict, obj: ConstrainedObject) -> bool:
        ok = True

        def bad(pname: str, message: str) -> None:
            nonlocal ok
            self.err(codes.PARAMETER_OUT_OF_RANGE, message, given[pname].span)
            ok = False

        if kind in (RegionKind.SPHERE, RegionKind.CYLINDER):
            for p in ("r0", "r1") + (("h",) if kind is RegionKind.CYLINDER else ()):
                if v[p] < 0:
                    bad(p, f"{kind.value} {p} must be ≥ 0")
            if ok and not v["r1"] > v["r0"]:
                bad("r1", f"{kind.value} needs r1 > r0 (the outer radius above the inner one)")
        if kind is RegionKind.CONE:
            for p in ("a0", "a1"):
                if not -_ANGLE_TOLERANCE <= v[p] <= TWO_PI + _ANGLE_TOLERANCE:
                    bad(p, f"Cone {p} must lie in [0 deg, 360 deg]")
            if v["h"] < 0:
                bad("h", "Cone h must be ≥ 0")
            if ok and not v["a1"] > v["a0"]:
                bad("a1", "Cone needs a1 > a0")
        if ok:
            # the geometry's own rules for this reading of the region (an empty or
            # unbounded cone, an orientation outside 3-D): what the planner would reject
            for problem in validate_params(kind, v, quantity=obj.quantity):
                self.err(codes.PARAMETER_OUT_OF_RANGE, problem, call.span)
                ok = False
        return ok

    def space_fits(self, obj: ConstrainedObject, region: RegionSpec, span: Span) -> bool:
        if region.kind is RegionKind.CLEARANCE:
            return True
        dim = len(obj.indices) if obj.indices is not None else QUANTITY_DIMENSION[obj.quantity]
        need = MIN_DIMENSION[region.kind]
        what = f"{obj} ({dim} value{'s' if dim != 1 else ''})" if dim is not None else str(obj)
        if region.kind is RegionKind.CUBE:
            n = len(region.param("r"))
            if dim is not None and n != dim:
                self.err(codes.SPACE_MISMATCH, f"a Cube with {n} half-extent{'s' if n != 1 else ''} does not fit "
                         f"{what}", span, f"give {dim} half-extent{'s' if dim != 1 else ''}")
                return False
            return True
        if dim is not None and dim < need:
            self.err(codes.SPACE_MISMATCH, f"a {region.kind.value} lives in a space of {need} or more dimensions; "
                     f"{what} has fewer", span,
                     f"use a Cube(r = [{', '.join(['...'] * dim)}]): one half-extent per value")
            return False
        return True
