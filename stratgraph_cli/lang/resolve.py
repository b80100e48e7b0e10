"""Resolution of a syntax tree against the knowledge base: strategy blocks → StrategyGraphs.

Everything that can be checked by reading one strategy block is checked here, with
the span of the offending text: names (nodes, parameters, subjects, frames, regions),
units, intervals, region parameters (Table I ranges), the space of a region against
its constrained object, sub-strategy calls, and the graph structure (start/target,
nodes off every path, cycles, targets of conditional arcs). Values are converted to SI.
Resolution never stops at the first error: every finding is collected.
"""

from __future__ import annotations

import difflib
import math
from dataclasses import dataclass, field

import networkx as nx

from stratgraph_cli.diagnostics import Diagnostic, Span, error, warning
from stratgraph_cli.lang import codes, syntax
from stratgraph_cli.lang.units import Dimension, UNITS, describe
from stratgraph_cli.model import analysis
from stratgraph_cli.model.constraints import (
    FINGERTIPS, WORLD, ConstrainedObject, DomainConstraint, FrameRef, Quantity, RegionKind, RegionSpec, is_hand,
    is_manipulator)
from stratgraph_cli.model.graph import (
    UNBOUNDED, Arc, ConditionalArc, Interval, Node, NodeKind, Parameter, StrategyCall, StrategyGraph)
from stratgraph_cli.pose import IDENTITY, Pose
from stratgraph_cli.regions.spec import validate_params

#: Parameters of each region kind, in canonical order (Table I).
REGION_PARAMETERS: dict[RegionKind, tuple[str, ...]] = {
    RegionKind.SPHERE: ("r0", "r1"),
    RegionKind.CUBE: ("r",),
    RegionKind.CONE: ("a0", "a1", "h"),
    RegionKind.CYLINDER: ("r0", "r1", "h"),
}
#: Smallest dimension n of the space R^n each kind lives in (Table I).
MIN_DIMENSION = {RegionKind.SPHERE: 2, RegionKind.CUBE: 1, RegionKind.CONE: 2, RegionKind.CYLINDER: 3}
#: Dimension of each quantity's values (θ: the number of selected joints).
QUANTITY_DIMENSION = {Quantity.POSITION: 3, Quantity.ORIENTATION: 3, Quantity.VELOCITY: 3,
                      Quantity.FORCE: 3, Quantity.JOINTS: None}
#: Units admissible for the values of each quantity.
QUANTITY_UNITS = {
    Quantity.POSITION: (Dimension.LENGTH,),
    Quantity.ORIENTATION: (Dimension.ANGLE,),
    Quantity.VELOCITY: (Dimension.VELOCITY,),
    Quantity.FORCE: (Dimension.FORCE,),
    Quantity.JOINTS: (Dimension.ANGLE, Dimension.LENGTH),
}
QUANTITY_WORDS = {Quantity.POSITION: "position", Quantity.ORIENTATION: "orientation",
                  Quantity.VELOCITY: "velocity", Quantity.FORCE: "force", Quantity.JOINTS: "joint values"}
TWO_PI = 2.0 * math.pi
#: Enum members by their written name (a dict lookup is much faster than Enum(value)).
QUANTITIES = {q.value: q for q in Quantity}
REGION_KINDS = {k.value: k for k in RegionKind}
NODE_KINDS = {k.value: k for k in NodeKind}
_ANGLE_TOLERANCE = 1e-9


def param_dimensions(quantity: Quantity, kind: RegionKind, name: str) -> tuple[Dimension, ...]:
    """Admissible units of region parameter ``name`` on a constrained object of ``quantity``."""
    if kind is RegionKind.CONE and name in ("a0", "a1"):
        return (Dimension.ANGLE,)
    if kind is RegionKind.CONE and name == "h" and quantity is Quantity.ORIENTATION:
        return (Dimension.NONE,)
    return QUANTITY_UNITS[quantity]


def _a(noun: str) -> str:
    """'a position', 'an orientation'."""
    return ("an " if noun[0] in "aeio" else "a ") + noun


def _suggest(word: str, candidates) -> tuple[str, ...]:
    close = difflib.get_close_matches(word, list(candidates), n=1, cutoff=0.6)
    return (f"did you mean '{close[0]}'?",) if close else ()


@dataclass
class Signature:
    """What a call needs to know of a strategy: its parameters (name → type name)."""

    name: str
    parameters: dict[str, str]
    calls: list[str] = field(default_factory=list)


@dataclass
class FileScope:
    """Names visible in one file: imported object types and callable strategies."""

    path: str
    types: dict = field(default_factory=dict)  # type name → kb ObjectType
    signatures: dict[str, Signature] = field(default_factory=dict)
    broken: set[str] = field(default_factory=set)  # strategies that did not parse or import
    failed_types: set[str] = field(default_factory=set)  # types whose `use` was reported


class StrategyResolver:
    """Resolves one ``strategy`` block; findings go to ``diagnostics``."""

    def __init__(self, decl: syntax.StrategyDecl, scope: FileScope, diagnostics: list[Diagnostic]) -> None:
        self.decl = decl
        self.scope = scope
        self.diagnostics = diagnostics
        self.subjects: dict[str, str] = {}  # parameter name → type name
        self.dropped_arcs = False  # an arc with an unknown end: path checks would only repeat that

    # -- reporting
    def err(self, code: str, message: str, span: Span | None, *notes: str) -> None:
        self.diagnostics.append(error(code, message, span, *notes))

    def warn(self, code: str, message: str, span: Span | None, *notes: str) -> None:
        self.diagnostics.append(warning(code, message, span, *notes))

    # -- the block
    def resolve(self) -> StrategyGraph:
        decl = self.decl
        parameters = self.parameters()
        graph = StrategyGraph(decl.name.text, parameters, span=decl.name.span)
        declared: dict[str, Span] = {}
        starts: list[syntax.NodeItem] = []
        targets: list[syntax.NodeItem] = []
        for stmt in decl.statements:
            if not isinstance(stmt, syntax.NodeDecl):
                continue
            kind = NODE_KINDS[stmt.kind]
            for item in stmt.items:
                name = item.name.text
                if name in declared:
                    first = declared[name]
                    self.err(codes.DUPLICATE_NODE, f"node '{name}' is declared twice", item.name.span,
                             f"first declared at {first}")
                    continue
                declared[name] = item.name.span
                if kind is NodeKind.START:
                    starts.append(item)
                elif kind is NodeKind.TARGET:
                    targets.append(item)
                window = self.intervals(item.window, f"the window of node '{name}'") if item.window else None
                constraints = self.block(item.block) if item.block else ()
                graph.nodes[name] = Node(name, kind, window, constraints, span=item.name.span)
        self.start_target(starts, targets)
        for stmt in decl.statements:
            if isinstance(stmt, syntax.NodeConstraints):
                node = self.node(graph, stmt.name)
                constraints = self.block(stmt.block)
                if node is not None:
                    node.constraints = node.constraints + constraints
            elif isinstance(stmt, syntax.ArcDecl):
                arc = self.arc(graph, stmt)
                if arc is not None:
                    graph.arcs.append(arc)
            elif isinstance(stmt, syntax.CondArcDecl):
                carc = self.cond_arc(graph, stmt)
                if carc is not None:
                    graph.conditional_arcs.append(carc)
        if len(starts) == 1 and len(targets) == 1:
            self.structure(graph)
        return graph

    def parameters(self) -> tuple[Parameter, ...]:
        out = []
        for p in self.decl.params:
            name, type_name = p.name.text, p.type.text
            if name in self.subjects:
                self.err(codes.DUPLICATE_PARAMETER, f"parameter '{name}' is declared twice", p.name.span)
                continue
            if is_manipulator(name):
                self.err(codes.DUPLICATE_PARAMETER,
                         f"parameter '{name}' has the name of a manipulator; manipulators are bound by the robot",
                         p.name.span)
                continue
            if type_name not in self.scope.types and type_name not in self.scope.failed_types:
                self.err(codes.UNKNOWN_PARAMETER_TYPE, f"type '{type_name}' is not imported",
                         p.type.span, f'add it to a use line, e.g. use {type_name} from "objects"',
                         *_suggest(type_name, self.scope.types))
            self.subjects[name] = type_name
            out.append(Parameter(name, type_name, span=p.name.span))
        return tuple(out)

    def start_target(self, starts: list[syntax.NodeItem], targets: list[syntax.NodeItem]) -> None:
        for items, what, missing, repeated in ((starts, "start", codes.MISSING_START, codes.REPEATED_START),
                                               (targets, "target", codes.MISSING_TARGET, codes.REPEATED_TARGET)):
            if not items:
                self.err(missing, f"strategy '{self.decl.name.text}' has no {what} node", self.decl.name.span,
                         f"declare one, e.g. '{what} {what[0]}'")
            for extra in items[1:]:
                self.err(repeated, f"a second {what} node '{extra.name.text}'; a strategy has exactly one",
                         extra.name.span, f"the {what} node is '{items[0].name.text}' ({items[0].name.span})")

    def node(self, graph: StrategyGraph, name: syntax.Name) -> Node | None:
        node = graph.nodes.get(name.text)
        if node is None:
            self.err(codes.UNKNOWN_NODE, f"node '{name.text}' is not declared", name.span,
                     *(_suggest(name.text, graph.nodes) or (f"declare it with 'node {name.text}'",)))
        return node

    # -- arcs
    def arc(self, graph: StrategyGraph, stmt: syntax.ArcDecl) -> Arc | None:
        source = self.node(graph, stmt.source)
        target = self.node(graph, stmt.target)
        call = self.call(stmt.call) if stmt.call is not None else None
        intervals = self.intervals(stmt.intervals, "an arc interval") if stmt.intervals else UNBOUNDED
        constraints = self.block(stmt.block) if stmt.block else ()
        if source is None or target is None:
            self.dropped_arcs = True
            return None
        # a call that failed to resolve keeps its arc (without the call) for the structure checks
        return Arc(source.name, target.name, intervals, constraints, call, span=stmt.span)

    def cond_arc(self, graph: StrategyGraph, stmt: syntax.CondArcDecl) -> ConditionalArc | None:
        source = self.node(graph, stmt.source)
        target = self.node(graph, stmt.target)
        priority = 0
        if stmt.priority is not None:
            digits = stmt.priority.number.lstrip("+")
            if not digits.isdigit() or len(digits) > 9:
                self.err(codes.BAD_PRIORITY, "priority must be a non-negative whole number below 10^9, "
                         f"not {stmt.priority.number}", stmt.priority.span)
            else:
                priority = int(digits)
        condition = self.block(stmt.block)
        if source is None or target is None:
            self.dropped_arcs = True
            return None
        return ConditionalArc(source.name, target.name, condition, priority, span=stmt.span)

    def call(self, call: syntax.Call) -> StrategyCall | None:
        name = call.name.text
        signature = self.scope.signatures.get(name)
        if signature is None:
            if name not in self.scope.broken:
                self.err(codes.UNKNOWN_STRATEGY, f"strategy '{name}' is not defined in this file or used from another",
                         call.name.span, *(_suggest(name, self.scope.signatures)
                                           or (f'use it from its file, e.g. use {name} from "file.sg"',)))
            return None
        bound: dict[str, str] = {}
        ok = True
        for arg in call.arguments:
            pname = arg.name.text
            if pname in bound:
                self.err(codes.DUPLICATE_ARGUMENT, f"parameter '{pname}' of {name} is bound twice", arg.name.span)
                ok = False
                continue
            if pname not in signature.parameters:
                self.err(codes.UNKNOWN_ARGUMENT, f"strategy {name} has no parameter '{pname}'", arg.name.span,
                         f"its parameters: {', '.join(signature.parameters) or 'none'}",
                         *_suggest(pname, signature.parameters))
                ok = False
                continue
            if not isinstance(arg.value, syntax.Name):
                self.err(codes.ARGUMENT_NOT_A_NAME, f"argument '{pname}' must name a parameter of "
                         f"{self.decl.name.text}, not a value", arg.value.span)
                ok = False
                continue
            subject = arg.value.text
            wanted = signature.parameters[pname]
            if subject not in self.subjects:
                if is_manipulator(subject):
                    self.err(codes.WRONG_ARGUMENT_TYPE, f"'{subject}' is a manipulator; parameter '{pname}' of {name} "
                             f"takes an object of type {wanted}", arg.value.span)
                else:
                    self.err(codes.UNKNOWN_SUBJECT, f"'{subject}' is not a parameter of {self.decl.name.text}",
                             arg.value.span, *_suggest(subject, self.subjects))
                ok = False
                bound[pname] = subject
                continue
            have = self.subjects[subject]
            if have != wanted:
                self.err(codes.WRONG_ARGUMENT_TYPE, f"parameter '{pname}' of {name} takes a {wanted}, "
                         f"but '{subject}' is a {have}", arg.value.span)
                ok = False
            bound[pname] = subject
        missing = [p for p in signature.parameters if p not in bound]
        if missing:
            self.err(codes.MISSING_ARGUMENT, f"call of {name} does not bind {', '.join(missing)}", call.span,
                     f"write e.g. {missing[0]} = {missing[0] if missing[0] in self.subjects else 'x'}")
            ok = False
        if not ok:
            return None
        arguments = tuple((p, bound[p]) for p in signature.parameters)
        return StrategyCall(name, arguments, span=call.span)

    # -- time
    def time_value(self, bound: syntax.Quantity | syntax.Infinity, what: str) -> float | None:
        if isinstance(bound, syntax.Infinity):
            return math.inf
        return self.quantity(bound, (Dimension.TIME,), what)

    def intervals(self, ivs: syntax.Intervals, what: str) -> tuple[Interval, ...]:
        out: list[Interval] = []
        for iv in ivs.items:
            lo = self.time_value(iv.lo, what)
            hi = self.time_value(iv.hi, what)
            if lo is None or hi is None:
                continue
            if math.isinf(lo):
                self.err(codes.INFINITE_LOWER_BOUND, "an interval cannot start at inf", iv.lo.span)
                continue
            if lo < 0 or hi < 0:
                bad = iv.lo if lo < 0 else iv.hi
                self.err(codes.NEGATIVE_TIME, f"times are durations or instants and cannot be negative",
                         bad.span)
                continue
            if lo > hi:
                self.err(codes.BAD_INTERVAL, f"empty interval: lower bound is above the upper bound", iv.span,
                         "write the smaller bound first")
                continue
            out.append((lo, hi))
        ordered = sorted(out)
        for (lo1, hi1), (lo2, hi2) in zip(ordered, ordered[1:]):
            if lo2 <= hi1:
                self.warn(codes.OVERLAPPING_INTERVALS, "intervals of this disjunction overlap", ivs.span,
                          "merge them into one interval")
                break
        return tuple(out) if out else UNBOUNDED

    # -- quantities
    def quantity(self, q: syntax.Quantity, dims: tuple[Dimension, ...], what: str) -> float | None:
        """SI value of ``q`` if its unit has one of ``dims``; reports and returns None otherwise."""
        number = q.value
        if not math.isfinite(number):
            self.err(codes.NUMBER_TOO_LARGE, f"{q.number} is too large a number", q.span, "write inf for no bound")
            return None
        if q.unit is None:
            if Dimension.NONE in dims:
                return number
            self.err(codes.MISSING_UNIT, f"{what} needs a unit: expected {describe(dims)}", q.span)
            return None
        entry = UNITS.get(q.unit)
        if entry is None:
            self.err(codes.UNKNOWN_UNIT, f"unknown unit '{q.unit}'", q.unit_span or q.span,
                     "units are mm, cm, m, deg, rad, ms, s, N, mm/s, cm/s, m/s, deg/s, rad/s",
                     *_suggest(q.unit, UNITS))
            return None
        dim, factor = entry
        if dim not in dims:
            self.err(codes.WRONG_DIMENSION, f"{what} is {describe(dims)}, but '{q.unit}' is a unit of "
                     f"{dim.value}", q.unit_span or q.span)
            return None
        return number * factor

    # -- domain constraints
    def block(self, block: syntax.Block) -> tuple[DomainConstraint, ...]:
        out = []
        for c in block.constraints:
            constraint = self.constraint(c)
            if constraint is not None:
                out.append(constraint)
        return tuple(out)

    def constraint(self, c: syntax.Constraint) -> DomainConstraint | None:
        obj = self.constrained_object(c.obj)
        if obj is None:
            return None
        if isinstance(c.region, syntax.NamedRegion):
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
                 "manipulator (H1, G1, F1, ...)", name.span, *_suggest(text, self.subjects))
        return False

    def constrained_object(self, ref: syntax.ObjectRef) -> ConstrainedObject | None:
        parts = ref.parts
        if len(parts) > 3:
            self.err(codes.BAD_CONSTRAINED_OBJECT, "a constrained object is SUBJECT.QUANTITY or "
                     "SUBJECT.FRAME.QUANTITY", ref.span)
            return None
        subject, quantity_name = parts[0], parts[-1]
        frame = parts[1] if len(parts) == 3 else None
        obj_type = self.subject_type(subject)
        if obj_type is False:
            return None
        quantity = QUANTITIES.get(quantity_name.text)
        if quantity is None:
            self.err(codes.BAD_CONSTRAINED_OBJECT, f"unknown quantity '{quantity_name.text}'", quantity_name.span,
                     "quantities: r (position), q (orientation), v (velocity), f (force), theta (joint values)",
                     *_suggest(quantity_name.text, [q.value for q in Quantity]))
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
                         *_suggest(frame.text, obj_type.frames),
                         *((f"'{FINGERTIPS}' is a frame of hands only: G1.{FINGERTIPS}.r",) if frame.text == FINGERTIPS
                           else ()))
                return None
        indices = self.selection(ref, quantity) if ref.selection is not None else None
        if ref.selection is not None and indices is None:
            return None
        return ConstrainedObject(subject.text, quantity, frame.text if frame else None, indices)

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
                     *_suggest(region.name.text, obj_type.regions))
            return None
        return kb_region.bind(region.subject.text)

    def shaped_region(self, region: syntax.ShapedRegion, obj: ConstrainedObject) -> RegionSpec | None:
        call = region.call
        kind = REGION_KINDS.get(call.name.text)
        if kind is None:
            self.err(codes.UNKNOWN_REGION_TYPE, f"unknown region type '{call.name.text}'", call.name.span,
                     "region types: Sphere, Cube, Cone, Cylinder",
                     *_suggest(call.name.text, [k.value for k in RegionKind]))
            return None
        wanted = REGION_PARAMETERS[kind]
        given: dict[str, syntax.Value] = {}
        ok = True
        for arg in call.arguments:
            pname = arg.name.text
            if pname not in wanted:
                self.err(codes.UNKNOWN_REGION_PARAMETER, f"{kind.value} has no parameter '{pname}'", arg.name.span,
                         f"its parameters: {', '.join(wanted)}", *_suggest(pname, wanted))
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

    def placement(self, fe: syntax.FrameExpr, obj: ConstrainedObject) -> FrameRef | None:
        if obj.quantity is Quantity.JOINTS:
            self.err(codes.PLACED_JOINT_REGION, "a region on joint values lives in joint space and takes no 'at'",
                     fe.span)
            return None
        subject = frame = None
        if not fe.is_world:
            subject_name = fe.parts[0]
            obj_type = self.subject_type(subject_name)
            if obj_type is False:
                return None
            subject = subject_name.text
            if len(fe.parts) == 2:
                frame_name = fe.parts[1]
                if obj_type is None:
                    message = (f"'{subject}.{FINGERTIPS}' are several frames; a region is placed in one frame "
                               f"(e.g. at {'H' + subject[1:] if is_hand(subject) else subject})"
                               if frame_name.text == FINGERTIPS else
                               f"manipulator '{subject}' has no named frames in a strategy")
                    self.err(codes.UNKNOWN_FRAME, message, frame_name.span)
                    return None
                if frame_name.text not in obj_type.frames:
                    self.err(codes.UNKNOWN_FRAME, f"object type {obj_type.name} has no frame '{frame_name.text}'",
                             frame_name.span, f"its frames: {', '.join(obj_type.frames) or 'none'}",
                             *_suggest(frame_name.text, obj_type.frames))
                    return None
                frame = frame_name.text
        offset = IDENTITY
        for call in fe.poses:
            pose = self.pose(call)
            if pose is None:
                return None
            offset = pose if offset.is_identity else offset.compose(pose)
        return FrameRef(subject, frame, offset)

    def pose(self, call: syntax.Call) -> Pose | None:
        if call.name.text != "Pose":
            self.err(codes.BAD_VALUE_SHAPE, f"a frame is composed with Pose(xyz = [...], rpy = [...]), "
                     f"not {call.name.text}(...)", call.name.span)
            return None
        parts = {"xyz": (0.0, 0.0, 0.0), "rpy": (0.0, 0.0, 0.0)}
        seen = set()
        ok = True
        for arg in call.arguments:
            pname = arg.name.text
            if pname not in parts or pname in seen:
                self.err(codes.UNKNOWN_REGION_PARAMETER,
                         f"Pose takes xyz and rpy once each, not '{pname}'" if pname not in parts
                         else f"'{pname}' is given twice", arg.name.span)
                ok = False
                continue
            seen.add(pname)
            value = arg.value
            if not isinstance(value, syntax.Vector) or len(value.items) != 3:
                self.err(codes.BAD_VALUE_SHAPE, f"Pose {pname} is a list of three values", value.span)
                ok = False
                continue
            dims = (Dimension.LENGTH,) if pname == "xyz" else (Dimension.ANGLE,)
            items = [self.quantity(q, dims, f"Pose {pname}") for q in value.items]
            if any(v is None for v in items):
                ok = False
                continue
            parts[pname] = tuple(items)
        return Pose(parts["xyz"], parts["rpy"]) if ok else None

    def space_fits(self, obj: ConstrainedObject, region: RegionSpec, span: Span) -> bool:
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
                     f"{what} has fewer", span)
            return False
        return True

    # -- structure
    def structure(self, graph: StrategyGraph) -> None:
        connected = nx.has_path(graph.digraph(), graph.start, graph.target)
        if self.dropped_arcs:
            connected = False  # the graph is incomplete: only the cycle check still says something
        elif not connected:
            self.err(codes.TARGET_UNREACHABLE, f"no path of arcs leads from '{graph.start}' to "
                     f"'{graph.target}'", graph.nodes[graph.target].span, "add arcs from the start to the target")
        if connected:
            for name in analysis.nodes_off_path(graph):
                node = graph.nodes[name]
                self.err(codes.NODE_OFF_PATH, f"node '{name}' is on no path from '{graph.start}' to "
                         f"'{graph.target}'", node.span, "connect it with arcs or remove it")
        cycle = analysis.find_cycle(graph)
        if cycle:
            arcs = [graph.arcs[i] for i in cycle]
            path = " -> ".join([arcs[0].source] + [a.target for a in arcs])
            self.err(codes.CYCLE, f"cycle through normal arcs: {path}", arcs[0].span,
                     *(f"arc {a.label} at {a.span}" for a in arcs[1:]),
                     "strategy graphs are acyclic; repeat with a conditional arc instead")
        if graph.conditional_arcs and connected:
            cuts = analysis.cut_nodes(graph)
            for carc in graph.conditional_arcs:
                if carc.target not in cuts:
                    self.err(codes.COND_TARGET_NOT_CUT, f"the target '{carc.target}' of a conditional arc is not a "
                             "cut node", carc.span, f"cut nodes of {graph.name}: {', '.join(cuts) or 'none'}",
                             "removing the target must split the graph into two parts (§IV-D)")


def check_recursion(signatures: dict[str, Signature], decls: list[syntax.StrategyDecl],
                    diagnostics: list[Diagnostic]) -> None:
    """E605 at every call that leads back to its own strategy."""
    calls = {name: set(sig.calls) for name, sig in signatures.items()}

    def reaches(origin: str, goal: str) -> bool:
        seen, todo = set(), [origin]
        while todo:
            current = todo.pop()
            if current == goal:
                return True
            if current in seen:
                continue
            seen.add(current)
            todo.extend(calls.get(current, ()))
        return False

    for decl in decls:
        for stmt in decl.statements:
            if isinstance(stmt, syntax.ArcDecl) and stmt.call is not None:
                callee = stmt.call.name.text
                if callee in calls and reaches(callee, decl.name.text):
                    how = "itself" if callee == decl.name.text else f"itself through {callee}"
                    diagnostics.append(error(codes.RECURSION, f"strategy {decl.name.text} calls {how}",
                                             stmt.call.span, "a strategy cannot be expanded inside itself"))
