"""Writing StrategyGraphs as ``.sg`` text (used by learning): the inverse of the compiler.

Values are SI in the graph and written with units: lengths in mm, angles in deg,
times in ms, velocities in mm/s, forces in N, unless a value is not exact in that
unit and another unit is (``0.3 rad``). The text is in the formatter's canonical
layout and compiles back to an equal graph.
"""

from __future__ import annotations

import math
import re

from stratgraph_cli.lang.formatter import format_source
from stratgraph_cli.lang.terminals import KEYWORD_TERMINALS
from stratgraph_cli.lang.constraint_check import param_dimensions
from stratgraph_cli.model.constraints import REGION_PARAMETERS, DomainConstraint, Quantity, RegionKind, RegionSpec
from stratgraph_cli.model.graph import UNBOUNDED, Interval, NodeKind, StrategyGraph
from stratgraph_cli.model.units import Dimension, format_quantity

_IDENTIFIER = re.compile(r"[A-Za-z_][A-Za-z0-9_]*\Z")


def _name(text: str, what: str) -> str:
    if not _IDENTIFIER.match(text) or text in KEYWORD_TERMINALS:
        raise ValueError(f"{what} {text!r} cannot be written in the strategy language "
                         "(letters, digits and '_', not a keyword)")
    return text


def _time(value: float) -> str:
    return "inf" if math.isinf(value) else format_quantity(value, Dimension.TIME)


def intervals_text(intervals: tuple[Interval, ...]) -> str:
    """``[0 ms, 5000 ms] | [6000 ms, inf]``."""
    return " | ".join(f"[{_time(lo)}, {_time(hi)}]" for lo, hi in intervals)


def _selection(indices: tuple[int, ...]) -> str:
    runs: list[list[int]] = []
    for i in indices:
        if runs and i == runs[-1][-1] + 1:
            runs[-1].append(i)
        else:
            runs.append([i])
    parts = [f"{r[0]}..{r[-1]}" if len(r) >= 3 else ", ".join(map(str, r)) for r in runs]
    return "[" + ", ".join(parts) + "]"


def _pose(xyz, rpy) -> str:
    lengths = ", ".join(format_quantity(v, Dimension.LENGTH) for v in xyz)
    angles = ", ".join(format_quantity(v, Dimension.ANGLE) for v in rpy)
    return f"Pose(xyz = [{lengths}], rpy = [{angles}])"


def region_text(region: RegionSpec, quantity: Quantity) -> str:
    """A region as written after ``in``: a named region or ``Kind(...) at frame``."""
    if region.named:
        return region.named
    args = []
    for pname in REGION_PARAMETERS[region.kind]:
        dim = param_dimensions(quantity, region.kind, pname)[0]
        value = region.param(pname)
        if region.kind is RegionKind.CUBE:
            text = "[" + ", ".join(format_quantity(v, dim) for v in value) + "]"
        else:
            text = format_quantity(value, dim)
        args.append(f"{pname} = {text}")
    text = f"{region.kind.value}({', '.join(args)})"
    if quantity is Quantity.JOINTS or region.kind is RegionKind.CLEARANCE:
        return text
    frame = region.frame
    base = frame.name
    text += f" at {base}"
    if not frame.offset.is_identity:
        text += " * " + _pose(frame.offset.xyz, frame.offset.rpy)
    return text


def constraint_text(c: DomainConstraint) -> str:
    """``subject[.frame].quantity[selection] in REGION``."""
    obj = c.obj
    text = ".".join(p for p in (obj.subject, obj.frame, obj.quantity.value) if p) if obj.quantity is not Quantity.BODY \
        else obj.subject
    if obj.indices is not None:
        text += _selection(obj.indices)
    return f"{text} in {region_text(c.region, obj.quantity)}"


def _block(constraints, indent: str) -> list[str]:
    if not constraints:
        return []
    return [" {"] + [f"{indent}    {constraint_text(c)}" for c in constraints] + [f"{indent}}}"]


def strategy_text(g: StrategyGraph) -> str:
    """One ``strategy`` block (not yet in canonical layout)."""
    params = ", ".join(f"{_name(p.name, 'parameter')}: {_name(p.type_name, 'type')}" for p in g.parameters)
    lines = [f"strategy {_name(g.name, 'strategy')}({params}) {{"]
    order = sorted(g.nodes.values(), key=lambda n: {NodeKind.START: 0, NodeKind.TARGET: 1}.get(n.kind, 2))
    for node in order:
        head = f"    {node.kind.value} {_name(node.name, 'node')}"
        if node.window is not None:
            head += " at " + intervals_text(node.window)
        block = _block(node.constraints, "    ")
        lines.append(head + (block[0] if block else ""))
        lines.extend(block[1:])
    for arc in g.arcs:
        head = f"    {arc.source} -> {arc.target}"
        if tuple(arc.intervals) != UNBOUNDED:
            head += " " + intervals_text(arc.intervals)
        if arc.call is not None:
            args = ", ".join(f"{p} = {s}" for p, s in arc.call.arguments)
            head += f" : {_name(arc.call.strategy, 'strategy')}({args})"
        block = _block(arc.constraints, "    ")
        lines.append(head + (block[0] if block else ""))
        lines.extend(block[1:])
    for carc in g.conditional_arcs:
        head = f"    cond {carc.source} -> {carc.target} priority {int(carc.priority)} when"
        block = _block(carc.condition, "    ")
        lines.append(head + (block[0] if block else " {}"))
        lines.extend(block[1:])
    lines.append("}")
    return "\n".join(lines)


def emit_source(graphs: list[StrategyGraph], uses: list[str]) -> str:
    """Canonical ``.sg`` text of ``graphs``.

    ``uses`` holds either whole lines (``use PourIn from "pour_in.sg"``) or names of
    knowledge-base types; the types of the graphs' parameters are added to the
    ``use ... from "objects"`` line when missing. Raises ValueError for a name the
    language cannot write.
    """
    lines = [u.strip() for u in uses if u.strip().startswith("use ")]
    declared = set()
    for line in lines:
        names = line[len("use "):].rsplit(" from ", 1)[0]
        declared.update(n.strip() for n in names.split(","))
    types: list[str] = []
    for name in [u.strip() for u in uses if not u.strip().startswith("use ")] + \
            [p.type_name for g in graphs for p in g.parameters]:
        if name and name not in declared and name not in types:
            types.append(_name(name, "type"))
    if types:
        lines.insert(0, f'use {", ".join(types)} from "objects"')
    text = "\n".join(lines) + ("\n\n" if lines else "") + "\n\n".join(strategy_text(g) for g in graphs) + "\n"
    return format_source(text, "<emitted>")
