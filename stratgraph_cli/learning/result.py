"""What learning returns: the graph, every fitted candidate, and its explanation (``--explain``)."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from stratgraph_cli.lang.emit import constraint_text
from stratgraph_cli.learning.audit import Problem
from stratgraph_cli.learning.segment import Segmentation
from stratgraph_cli.model.constraints import DomainConstraint, Quantity
from stratgraph_cli.model.graph import StrategyGraph


@dataclass(frozen=True)
class Learned:
    """A kept or rejected candidate: where, what, its volume and reference volume."""

    where: str
    constraint: DomainConstraint
    volume: float
    reference: float
    kept: bool
    note: str = ""

    @property
    def ratio(self) -> float:
        return self.volume / self.reference if self.reference > 0 else math.inf


@dataclass
class LearnResult:
    """A learned strategy graph with its ``use`` lines, the segmentations per recording,
    the matched node spans, every fitted candidate and notes for ``--explain``."""

    graph: StrategyGraph
    uses: list[str]
    segmentations: list[Segmentation]
    matched: list[list]                      # per recording: its matched NodeSpans
    candidates: list[Learned] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)
    skipped: list[Problem] = field(default_factory=list)   # problems of the recordings left out
    time_margin: float = 0.3

    def summary(self) -> list[str]:
        """Short lines on what was learned (for stderr); the .sg file has the numbers."""
        g = self.graph
        kept = [c for c in self.candidates if c.kept]
        lines = [f"learned strategy {g.name}({', '.join(f'{p.name}: {p.type_name}' for p in g.parameters)}) "
                 f"from {len(self.segmentations)} demonstration(s): {len(g.nodes)} nodes, {len(g.arcs)} arcs, "
                 f"{len(kept)} constraints"]
        for arc in g.arcs:
            lo, hi = arc.intervals[0]
            lines.append(f"  {arc.source} -> {arc.target} [{lo:.2f} s, {hi:.2f} s]: "
                         + ("; ".join(_brief(c) for c in arc.constraints) or "no constraints"))
        for node in g.nodes.values():
            if node.constraints:
                lines.append(f"  node {node.name}: " + "; ".join(_brief(c) for c in node.constraints))
        return lines

    def explanation(self) -> list[str]:
        """The segmentation and every candidate with its volume ratio (``--explain``)."""
        lines = list(self.notes)
        for k, (seg, nodes) in enumerate(zip(self.segmentations, self.matched)):
            lines.append(f"demonstration {k + 1}: {seg.source}")
            for name, span in zip(self.graph.nodes, nodes):
                lines.append(f"  node {name} at {span.time:.2f} s (fitted over {span.lo:.2f}–{span.hi:.2f} s): {span.cause}")
            for (a, b), movers in zip(zip(nodes, nodes[1:]), seg.movers if len(seg.movers) == len(nodes) - 1 else []):
                lines.append(f"  motion {a.time:.2f}–{b.time:.2f} s: {movers or 'nothing moved much'}")
        count = len(self.segmentations)
        for i, name in enumerate(self.graph.nodes):
            lines.append(f"node {name}: " + "; ".join(f"demonstration {k + 1} at {nodes[i].time:.2f} s ({nodes[i].cause})"
                                                   for k, nodes in enumerate(self.matched)))
        for i, arc in enumerate(self.graph.arcs):
            durations = [nodes[i + 1].time - nodes[i].time for nodes in self.matched]
            lo, hi = arc.intervals[0]
            lines.append(f"arc {arc.source} -> {arc.target}: the motion between them in all {count} demonstration(s), "
                         f"durations {', '.join(f'{d:.2f}' for d in durations)} s → [{lo:.2f} s, {hi:.2f} s] "
                         f"(shortest × (1 − {self.time_margin:g}), longest × (1 + {self.time_margin:g}))")
        lines.append("candidates (volume / reference volume; kept if ≤ keep ratio):")
        for c in self.candidates:
            mark = "kept" if c.kept else "dropped"
            lines.append(f"  {c.where}: {constraint_text(c.constraint)}  μ={c.volume:.3g} ratio={c.ratio:.3g} {mark}"
                         + (f" ({c.note})" if c.note else ""))
        return lines


def _brief(c: DomainConstraint) -> str:
    """``bottle.q in Cone at world``: a constraint without its numbers (joint values,
    which have no frame: ``G1.theta in Cube``)."""
    if c.region.named:
        return f"{c.obj} in {c.region.named}"
    if c.obj.quantity is Quantity.JOINTS:
        return f"{c.obj} in {c.region.kind.value}"
    frame = c.region.frame
    base = "world" if frame.is_world else ".".join(p for p in (frame.subject, frame.frame) if p)
    return f"{c.obj} in {c.region.kind.value} at {base}"
