"""Drawing strategy graphs with Graphviz, in the style of the paper's figures (§IV-C).

Nodes show their name, global window and node constraints; start and target are
highlighted; arcs show their intervals and their domain constraints, each with the
region icon of Table I (○ □ ▽ ◻) and its constrained object; conditional arcs are
grey with their priority at the root (the tail label). A sub-strategy call is drawn
as a cluster holding the callee's graph between the arc's two nodes (nested calls
nest); with ``expand=True`` the expanded graph is drawn instead, its inlined nodes
grouped in clusters by the call they came from.

Times are shown in s (ms below 1 s), lengths in m (mm below 1 m), angles in degrees,
forces in N.
"""

from __future__ import annotations

import shutil
import subprocess
from collections.abc import Mapping
from pathlib import Path
from typing import TYPE_CHECKING

from stratgraph_cli.errors import InputError, JobFailed
from stratgraph_cli.files import write_atomic
from stratgraph_cli.model.constraints import DomainConstraint, FrameRef, Quantity, RegionKind, RegionSpec
from stratgraph_cli.model.expand import call_id_parent, call_id_strategy, expand as expand_graph
from stratgraph_cli.model.graph import UNBOUNDED, Arc, Interval, Node, NodeKind, StrategyCall, StrategyGraph
from stratgraph_cli.model.units import Dimension, format_reading

if TYPE_CHECKING:  # graphviz is imported by the drawing itself: the label formatters need none
    import graphviz

#: Output formats by file suffix; ``.dot``/``.gv`` need no Graphviz installation.
FORMATS = {".dot": "dot", ".gv": "dot", ".svg": "svg", ".png": "png", ".pdf": "pdf"}
INSTALL_HINT = "install Graphviz: `apt-get install graphviz` (Debian/Ubuntu) or `brew install graphviz` (macOS)"

START_STYLE = {"style": "filled,bold", "fillcolor": "#cfe3ff", "peripheries": "2"}
TARGET_STYLE = {"style": "filled,bold", "fillcolor": "#ffdcb0", "peripheries": "2"}
CONDITIONAL_STYLE = {"color": "grey60", "fontcolor": "grey45", "constraint": "false", "arrowhead": "vee"}
CLUSTER_STYLE = {"style": "rounded,dashed", "color": "grey40", "fontcolor": "grey25", "fontsize": "11"}
ANGLE_PARAMS = ("a0", "a1")
LAYOUTS = {"lr": "LR", "tb": "TB"}


def format_time(seconds: float) -> str:
    """``1.5 s``, ``500 ms``, ``∞``."""
    return format_reading(seconds, Dimension.TIME)


def format_intervals(intervals: tuple[Interval, ...]) -> str:
    """``[0 s, 5 s] | [2 s, ∞]``."""
    return " | ".join(f"[{format_time(lo)}, {format_time(hi)}]" for lo, hi in intervals)


#: The dimension of a region parameter's values, by constrained quantity (angles a0, a1 always).
_PARAMETER_DIMENSIONS = {
    Quantity.POSITION: {"*": Dimension.LENGTH},
    Quantity.BODY: {"*": Dimension.LENGTH},  # a Clearance's d
    Quantity.FORCE: {"*": Dimension.FORCE},
    Quantity.VELOCITY: {"*": Dimension.VELOCITY},
    Quantity.JOINTS: {"r0": Dimension.ANGLE, "r1": Dimension.ANGLE, "r": Dimension.ANGLE},
    Quantity.ORIENTATION: {"r": Dimension.ANGLE},  # rotation-vector bounds
}


def _value(v: float, quantity: Quantity, name: str) -> str:
    if name in ANGLE_PARAMS:
        return format_reading(v, Dimension.ANGLE)
    by_name = _PARAMETER_DIMENSIONS.get(quantity, {})
    # the unitless extents of a direction or joint region have no dimension
    return format_reading(v, by_name.get(name, by_name.get("*", Dimension.NONE)))


def format_frame(frame: FrameRef) -> str:
    """``world``, ``cup.opening``, ``box.top * Pose(xyz = [0 mm, 0 mm, 150 mm])``."""
    base = frame.name
    if frame.offset.is_identity:
        return base
    parts = []
    if any(frame.offset.xyz):
        parts.append("xyz = [" + ", ".join(format_reading(v, Dimension.LENGTH) for v in frame.offset.xyz) + "]")
    if any(frame.offset.rpy):
        parts.append("rpy = [" + ", ".join(format_reading(v, Dimension.ANGLE) for v in frame.offset.rpy) + "]")
    return f"{base} * Pose({', '.join(parts)})"


def format_region(region: RegionSpec, quantity: Quantity) -> str:
    """``cup.opening`` for a named region, else ``Sphere(r0 = 250 mm, r1 = 2 m) at world``."""
    if region.named:
        return region.named
    parts = []
    for name, value in region.params:
        shown = "[" + ", ".join(_value(v, quantity, name) for v in value) + "]" if isinstance(value, tuple) \
            else _value(value, quantity, name)
        parts.append(f"{name} = {shown}")
    if region.kind is RegionKind.CLEARANCE:  # measured to the scene's obstacles, placed nowhere
        return f"{region.kind.value}({', '.join(parts)})"
    return f"{region.kind.value}({', '.join(parts)}) at {format_frame(region.frame)}"


def format_constraint(c: DomainConstraint) -> str:
    """``▽ bottle.q ∈ Cone(a0 = 0°, a1 = 30°, h = 1) at world``."""
    return f"{c.region.icon} {c.obj} ∈ {format_region(c.region, c.obj.quantity)}"


def _label(lines: list[str]) -> str:
    return "\\n".join(line.replace("\\", "\\\\").replace('"', '\\"') for line in lines)


class _Drawing:
    """Accumulates one graphviz Digraph."""

    def __init__(self, title: str, strategies: Mapping[str, StrategyGraph], arc_intervals: Mapping[int, tuple[Interval, ...]] | None,
                 node_windows: Mapping[str, tuple[Interval, ...]] | None, rankdir: str) -> None:
        import graphviz

        self.dot = graphviz.Digraph(name=title, graph_attr={
            "rankdir": rankdir, "label": title, "labelloc": "t", "fontname": "DejaVu Sans", "nodesep": "0.4"},
            node_attr={"fontname": "DejaVu Sans", "fontsize": "11", "shape": "ellipse"},
            edge_attr={"fontname": "DejaVu Sans", "fontsize": "10"})
        self.strategies = strategies
        self.arc_intervals = arc_intervals or {}
        self.node_windows = node_windows or {}
        self.clusters = 0

    def node(self, where: graphviz.Digraph, node_id: str, node: Node, style: dict | None = None, window_key: str | None = None) -> None:
        window = self.node_windows.get(window_key, node.window) if window_key is not None else node.window
        lines = [node.name.rpartition("/")[2] if style is None else node.name]
        if window is not None:
            # a node inside a call cluster counts its window from the callee's start
            lines.append(f"at {format_intervals(window)}" if style is not None else f"at start + {format_intervals(window)}")
        lines.extend(format_constraint(c) for c in node.constraints)
        attrs = dict(style or {})
        if node.constraints:
            attrs.setdefault("shape", "box")
            attrs.setdefault("style", "rounded")
        where.node(node_id, label=_label(lines), **attrs)

    def arc(self, source: str, target: str, arc: Arc, intervals: tuple[Interval, ...] | None = None,
            header: list[str] | None = None) -> None:
        lines = list(header or [])
        shown = intervals if intervals is not None else arc.intervals
        if shown != UNBOUNDED or not arc.constraints:
            lines.append(format_intervals(shown))
        lines.extend(format_constraint(c) for c in arc.constraints)
        self.dot.edge(source, target, label=_label(lines))

    def conditional(self, source: str, target: str, condition: tuple[DomainConstraint, ...], priority: int) -> None:
        lines = ["if"] + [format_constraint(c) for c in condition] if condition else ["if (no condition)"]
        self.dot.edge(source, target, label=_label(lines), taillabel=str(priority), **CONDITIONAL_STYLE)

    def graph(self, g: StrategyGraph, where: graphviz.Digraph, ids: dict[str, str], prefix: str,
              stack: tuple[str, ...], top: bool, header: list[str] | None = None) -> None:
        """Draw ``g`` into ``where``; ``ids`` maps g's node names to drawn ids (start/target given).

        ``header`` lines head the label of every arc (a callee drawn without a cluster).
        """
        for name, node in g.nodes.items():
            if name in ids:
                continue
            ids[name] = f"{prefix}{name}"
            style = None
            if top:
                style = START_STYLE if node.kind is NodeKind.START else TARGET_STYLE if node.kind is NodeKind.TARGET else {}
            self.node(where, ids[name], node, style, window_key=name if top else None)
        for index, arc in enumerate(g.arcs):
            if arc.call is not None:
                self.call(arc, ids[arc.source], ids[arc.target], f"{prefix}call{index}/", stack)
            else:
                self.arc(ids[arc.source], ids[arc.target], arc, self.arc_intervals.get(index) if top else None, header)
        for c in g.conditional_arcs:
            self.conditional(ids[c.source], ids[c.target], c.condition, c.priority)

    def call(self, arc: Arc, source: str, target: str, prefix: str, stack: tuple[str, ...]) -> None:
        call = arc.call
        callee = self.strategies.get(call.strategy)
        if callee is None or call.strategy in stack:
            self.dot.edge(source, target, label=_label([call_text(call)]), style="bold")
            return
        lines = [call_text(call)]
        lines += [f"pre: {format_constraint(c)}" for c in callee.nodes[callee.start].constraints]
        lines += [f"post: {format_constraint(c)}" for c in callee.nodes[callee.target].constraints]
        if arc.intervals != UNBOUNDED or arc.constraints:
            self.arc(source, target, arc)
        ends = {callee.start: source, callee.target: target}
        if all(node.kind is not NodeKind.INNER for node in callee.nodes.values()):
            # nothing to put in a cluster: the callee's arcs carry the call as their heading
            self.graph(callee, self.dot, ends, prefix, stack + (call.strategy,), top=False, header=lines)
            return
        self.clusters += 1
        with self.dot.subgraph(name=f"cluster_{self.clusters}") as cluster:
            cluster.attr(label=_label(lines), **CLUSTER_STYLE)
            self.graph(callee, cluster, ends, prefix, stack + (call.strategy,), top=False)


def call_text(call: StrategyCall) -> str:
    """``PourIn(bottle = bottle, cup = cup)``."""
    return f"{call.strategy}(" + ", ".join(f"{p} = {a}" for p, a in call.arguments) + ")"


def render_graph(g: StrategyGraph, strategies: Mapping[str, StrategyGraph] | None = None, *, expand: bool = False,
                 arc_intervals: Mapping[int, tuple[Interval, ...]] | None = None,
                 node_windows: Mapping[str, tuple[Interval, ...]] | None = None, layout: str = "lr") -> str:
    """The Graphviz DOT source of ``g``, laid out left to right (``layout="lr"``) or top down (``"tb"``).

    ``strategies`` are the strategies its calls may name (drawn as clusters; a call of
    an unknown strategy is a bold arc labelled with the call). With ``expand`` the
    expanded graph is drawn (``arc_intervals`` then index the expanded graph's arcs).
    ``arc_intervals`` and ``node_windows`` replace the drawn intervals of arcs (by
    index) and windows of nodes (by name), e.g. with the minimal network's.
    """
    if layout not in LAYOUTS:
        raise InputError(f"unknown layout {layout!r}; use {' or '.join(LAYOUTS)}")
    strategies = strategies or {}
    drawing = _Drawing(g.name, strategies, arc_intervals, node_windows, LAYOUTS[layout])
    if expand:
        g = expand_graph(g, strategies)
        clusters = _origin_clusters(g)
        for name, node in g.nodes.items():
            style = START_STYLE if node.kind is NodeKind.START else TARGET_STYLE if node.kind is NodeKind.TARGET else {}
            where = clusters[node.origin_call] if node.origin_call else drawing.dot
            drawing.node(where, name, node, style, window_key=name)
        for index, arc in enumerate(g.arcs):
            drawing.arc(arc.source, arc.target, arc, drawing.arc_intervals.get(index))
        for c in g.conditional_arcs:
            drawing.conditional(c.source, c.target, c.condition, c.priority)
        for call_id in sorted(clusters, key=lambda c: -c.count("/")):
            parent = call_id_parent(call_id)
            (clusters[parent] if parent is not None else drawing.dot).subgraph(clusters[call_id])
    else:
        drawing.graph(g, drawing.dot, {}, "", (g.name,), top=True)
    return drawing.dot.source


def _origin_clusters(g: StrategyGraph) -> dict[str, graphviz.Digraph]:
    """One cluster per call id of the expanded graph (and its enclosing calls)."""
    import graphviz

    ids = set()
    for node in g.nodes.values():
        call_id = node.origin_call
        while call_id is not None:
            ids.add(call_id)
            call_id = call_id_parent(call_id)
    clusters = {}
    for number, call_id in enumerate(sorted(ids), start=1):
        clusters[call_id] = graphviz.Digraph(name=f"cluster_{number}", graph_attr={"label": call_id_strategy(call_id), **CLUSTER_STYLE})
    return clusters


def write_rendering(source: str, out: str | Path) -> None:
    """Write DOT ``source`` to ``out`` in the format of its suffix, atomically.

    ``.dot``/``.gv`` are written as is; ``.svg``, ``.png``, ``.pdf`` run Graphviz's
    ``dot`` (InputError with how to install it when it is not on PATH; JobFailed if
    it fails).
    """
    out = Path(out)
    fmt = output_format(out)
    if fmt == "dot":
        write_atomic(out, source)
        return
    dot = shutil.which("dot")
    if dot is None:
        raise InputError(f"{out}: rendering {fmt} needs Graphviz's `dot`, which is not on PATH; {INSTALL_HINT} "
                         "(or write a .dot file)")
    try:
        done = subprocess.run([dot, f"-T{fmt}"], input=source.encode("utf-8"), capture_output=True, timeout=120)
    except (OSError, subprocess.TimeoutExpired) as exc:
        raise JobFailed(f"{out}: running dot failed: {exc}") from None
    if done.returncode != 0:
        message = done.stderr.decode("utf-8", "replace").strip().splitlines()
        raise JobFailed(f"{out}: dot failed: {message[0] if message else f'exit code {done.returncode}'}")
    write_atomic(out, done.stdout)


def output_format(out: str | Path) -> str:
    """Graphviz format for the suffix of ``out``; InputError for an unsupported one."""
    suffix = Path(out).suffix.lower()
    if suffix not in FORMATS:
        raise InputError(f"{out}: unsupported output format {suffix or '(no suffix)'!r}; use {', '.join(FORMATS)}")
    return FORMATS[suffix]
