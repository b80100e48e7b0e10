"""Name resolution of a syntax tree: strategy blocks -> StrategyGraphs, with the graph checks.

Everything that can be checked by reading one strategy block is checked, with the
span of the offending text. Here: names (nodes, parameters, strategies called, their
arguments and types) and the graph structure (start/target, nodes off every path,
cycles, targets of conditional arcs, recursive calls). Units are checked in
:mod:`~stratgraph_cli.lang.quantities`, domain constraints against the knowledge base
in :mod:`~stratgraph_cli.lang.constraint_check`. Resolution never stops at the first
error: every finding is collected.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from stratgraph_cli.diagnostics import Diagnostic, Span, error
from stratgraph_cli.lang import codes, syntax
from stratgraph_cli.lang.constraint_check import ConstraintChecker
from stratgraph_cli.lang.quantities import suggest
from stratgraph_cli.model import analysis
from stratgraph_cli.model.constraints import is_manipulator
from stratgraph_cli.model.graph import (
    UNBOUNDED, Arc, ConditionalArc, Node, NodeKind, Parameter, StrategyCall, StrategyGraph)

NODE_KINDS = {k.value: k for k in NodeKind}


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


class StrategyResolver(ConstraintChecker):
    """Resolves one ``strategy`` block; findings go to ``diagnostics``."""

    def __init__(self, decl: syntax.StrategyDecl, scope: FileScope, diagnostics: list[Diagnostic]) -> None:
        super().__init__(decl, diagnostics)
        self.scope = scope
        self.subjects: dict[str, str] = {}  # parameter name → type name
        self.dropped_arcs = False  # an arc with an unknown end: path checks would only repeat that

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
                         *suggest(type_name, self.scope.types))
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
                     *(suggest(name.text, graph.nodes) or (f"declare it with 'node {name.text}'",)))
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
        condition = self.block(stmt.block, condition=True)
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
                         call.name.span, *(suggest(name, self.scope.signatures)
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
                         *suggest(pname, signature.parameters))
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
                             arg.value.span, *suggest(subject, self.subjects))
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

    # -- structure
    def structure(self, graph: StrategyGraph) -> None:
        connected = analysis.has_path(graph, graph.start, graph.target)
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
