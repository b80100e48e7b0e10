"""Hover text (Markdown) for the name under the cursor.

A region kind shows its parameters as written with their admissible units; a named
region its kind, parameters (mm, deg) and frame; an object type its regions and
frames; a sub-strategy its signature and its start and target constraints.
"""

from __future__ import annotations

from stratgraph_cli.kb import ObjectType
from stratgraph_cli.lang import syntax
from stratgraph_cli.lang.constraint_check import (
    QUANTITIES, QUANTITY_DIMENSION, QUANTITY_UNITS, QUANTITY_WORDS, REGION_KINDS, REGION_PARAMETERS, param_dimensions)
from stratgraph_cli.model.units import UNITS, describe
from stratgraph_cli.lsp.analysis import Analysis
from stratgraph_cli.lsp.occurrences import Occurrence, Role
from stratgraph_cli.model.constraints import FrameRef, Quantity, RegionKind, RegionSpec, is_manipulator
from stratgraph_cli.model.graph import NodeKind, StrategyGraph
from stratgraph_cli.model.render import format_constraint, format_frame, format_intervals, format_region

#: What each region parameter of Table I means.
PARAMETER_MEANING = {
    ("Sphere", "r0"): "inner radius", ("Sphere", "r1"): "outer radius",
    ("Cube", "r"): "half-extents, one per dimension",
    ("Cone", "a0"): "inner opening angle", ("Cone", "a1"): "outer opening angle", ("Cone", "h"): "height",
    ("Cylinder", "r0"): "inner radius", ("Cylinder", "r1"): "outer radius", ("Cylinder", "h"): "height",
    ("Clearance", "d"): "least distance of the body to every obstacle and lying object",
}
MANIPULATOR_WORDS = {"H": "an arm (its end effector)", "G": "a hand", "F": "a force sensor"}


def hover_text(analysis: Analysis, occurrence: Occurrence) -> str | None:
    """Markdown describing ``occurrence``, or None when there is nothing to say."""
    role, name = occurrence.role, occurrence.name.text
    if role in (Role.STRATEGY, Role.CALL) or (role is Role.IMPORTED and analysis.strategy(name)):
        graph = analysis.strategy(name)
        return signature_text(graph) if graph is not None else None
    if role in (Role.TYPE, Role.IMPORTED):
        obj_type = analysis.types.get(name)
        return type_text(obj_type) if obj_type is not None else None
    if role in (Role.SUBJECT, Role.PARAMETER):
        return subject_text(analysis, occurrence)
    if role is Role.REGION_KIND:
        return region_kind_text(occurrence.context)
    if role is Role.NAMED_REGION:
        return named_region_text(analysis, occurrence)
    if role is Role.QUANTITY:
        quantity = QUANTITIES.get(name)
        return quantity_text(quantity) if quantity is not None else None
    if role is Role.FRAME:
        return frame_text(analysis, occurrence)
    if role in (Role.NODE, Role.NODE_DECLARATION):
        return node_text(analysis, occurrence)
    if role is Role.POSE:
        return ("**Pose**(xyz = [x, y, z], rpy = [roll, pitch, yaw]): an offset composed onto the frame before it; "
                "xyz are lengths, rpy angles (fixed-axis x, y, z).")
    return None


def signature_text(graph: StrategyGraph) -> str:
    params = ", ".join(f"{p.name}: {p.type_name}" for p in graph.parameters)
    ends = {kind: next((n for n in graph.nodes.values() if n.kind is kind), None)
            for kind in (NodeKind.START, NodeKind.TARGET)}
    parts = [f"```stratgraph\nstrategy {graph.name}({params})\n```",
             f"{len(graph.nodes)} nodes, {len(graph.arcs)} arcs"
             + "".join(f", {kind.value} `{node.name}`" for kind, node in ends.items() if node is not None)]
    conditions = [f"- {label}: {format_constraint(c)}"
                  for label, node in (("pre", ends[NodeKind.START]), ("post", ends[NodeKind.TARGET]))
                  if node is not None for c in node.constraints]
    if conditions:
        parts.append("\n".join(conditions))
    if graph.span is not None:
        parts.append(f"defined at {graph.span}")
    return "\n\n".join(parts)


def type_text(obj_type: ObjectType) -> str:
    lines = [f"**object type {obj_type.name}**" + (f" ({obj_type.path.name})" if obj_type.path else "")]
    if obj_type.regions:
        lines.append("regions:")
        for region in obj_type.regions.values():
            spec = RegionSpec(region.kind, region.params, FrameRef(obj_type.name, region.frame, region.offset))
            lines.append(f"- `{region.name}`: {format_region(spec, Quantity.POSITION)}")
    if obj_type.frames:
        lines.append("frames:")
        lines += [f"- `{name}`: {format_frame(FrameRef(obj_type.name, None, pose))}"
                  for name, pose in obj_type.frames.items()]
    return "\n".join(lines)


def subject_text(analysis: Analysis, occurrence: Occurrence) -> str | None:
    name = occurrence.name.text
    if is_manipulator(name):
        return f"`{name}`: {MANIPULATOR_WORDS[name[0]]} of the robot"
    param = analysis.parameter(name, occurrence.strategy)
    if param is None:
        return None
    strategy = occurrence.strategy.name.text
    obj_type = analysis.types.get(param.type.text)
    head = f"`{name}`: parameter of {strategy}, an object of type {param.type.text}"
    return head + ("\n\n" + type_text(obj_type) if obj_type is not None else "")


def region_kind_text(constraint: syntax.Constraint) -> str:
    call = constraint.region.call
    kind = REGION_KINDS.get(call.name.text)
    if kind is None:
        return f"`{call.name.text}` is not a region type (Sphere, Cube, Cone, Cylinder, Clearance)"
    parts = constraint.obj.parts
    quantity = Quantity.BODY if len(parts) == 1 else QUANTITIES.get(parts[-1].text)
    on = ".".join(p.text for p in parts)
    source = "not of Table I: coal distances to the scene's obstacles" if kind is RegionKind.CLEARANCE else "Table I"
    head = f"**{kind.value}** region ({source}) on `{on}`" + (f" ({QUANTITY_WORDS[quantity]})" if quantity else "")
    lines = [head, "parameters:"]
    given = {a.name.text: a.value for a in call.arguments}
    for pname in REGION_PARAMETERS[kind]:
        written = _value_text(given[pname]) if pname in given else "missing"
        units = ""
        if quantity is not None:
            dims = param_dimensions(quantity, kind, pname)
            names = [u for u, (d, _) in UNITS.items() if d in dims]
            units = f" — {describe(dims)}" + (f" ({', '.join(names)})" if names else "")
        lines.append(f"- `{pname}` = {written}: {PARAMETER_MEANING[(kind.value, pname)]}{units}")
    placement = constraint.region.placement
    if placement is not None:
        frame = "world" if placement.is_world else ".".join(p.text for p in placement.parts)
        lines.append("placed at " + (f"start({frame}) (where it was at the start)" if placement.start else frame)
                     + (" composed with " + ", ".join(f"{p.name.text}(...)" for p in placement.poses)
                        if placement.poses else ""))
    return "\n".join(lines)


def _value_text(value: syntax.Value) -> str:
    if isinstance(value, syntax.Quantity):
        return f"{value.number} {value.unit}" if value.unit else value.number
    if isinstance(value, syntax.Vector):
        return "[" + ", ".join(_value_text(q) for q in value.items) + "]"
    return value.text


def named_region_text(analysis: Analysis, occurrence: Occurrence) -> str | None:
    constraint = occurrence.context
    subject = constraint.region.subject.text
    obj_type = analysis.subject_type(subject, occurrence.strategy)
    if obj_type is None or occurrence.name.text not in obj_type.regions:
        return None
    region = obj_type.regions[occurrence.name.text]
    quantity = QUANTITIES.get(constraint.obj.parts[-1].text, Quantity.POSITION)
    spec = RegionSpec(region.kind, region.params, FrameRef(subject, region.frame, region.offset))
    return (f"**{subject}.{region.name}**: a {region.kind.value} region of {obj_type.name}\n\n"
            f"`{format_region(spec, quantity)}`")


def quantity_text(quantity: Quantity) -> str:
    size = QUANTITY_DIMENSION[quantity]
    count = f"{size} values" if size else "one value per selected joint"
    return f"`{quantity.value}`: {QUANTITY_WORDS[quantity]} ({count}; {describe(QUANTITY_UNITS[quantity])})"


def frame_text(analysis: Analysis, occurrence: Occurrence) -> str | None:
    constraint = occurrence.context
    parts = constraint.obj.parts
    placement = getattr(constraint.region, "placement", None)
    if placement is not None and occurrence.name in placement.parts:
        parts = placement.parts
    obj_type = analysis.subject_type(parts[0].text, occurrence.strategy)
    if obj_type is None or occurrence.name.text not in obj_type.frames:
        return None
    pose = obj_type.frames[occurrence.name.text]
    return f"frame `{occurrence.name.text}` of {obj_type.name}: `{format_frame(FrameRef(obj_type.name, None, pose))}`"


def node_text(analysis: Analysis, occurrence: Occurrence) -> str | None:
    if occurrence.strategy is None:
        return None
    graph = analysis.result.strategies.get(occurrence.strategy.name.text)
    node = graph.nodes.get(occurrence.name.text) if graph is not None else None
    if node is None:
        return None
    lines = [f"**{node.kind.value} node `{node.name}`** of {graph.name}"]
    if node.window is not None:
        lines.append(f"window: at {format_intervals(node.window)}")
    lines += [f"- {format_constraint(c)}" for c in node.constraints]
    leaving = [a.target for a in graph.arcs if a.source == node.name]
    entering = [a.source for a in graph.arcs if a.target == node.name]
    if entering or leaving:
        lines.append("arcs: " + ", ".join([f"{s} -> {node.name}" for s in entering]
                                          + [f"{node.name} -> {t}" for t in leaving]))
    return "\n".join(lines)
