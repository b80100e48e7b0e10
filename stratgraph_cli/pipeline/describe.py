"""What ``lower`` and ``linearise`` print: a TDCSP and the pieces of a strategy, as text
(values as the language writes them: mm, deg, ms) or as JSON documents (SI: m, rad, s)."""

from __future__ import annotations

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from stratgraph_cli.model.graph import StrategyGraph
    from stratgraph_cli.model.tdcsp import TDCSP
    from stratgraph_cli.problem.strategy import Strategy


def tdcsp_text(tdcsp: "TDCSP") -> str:
    """Text listing: variables, windows, arcs with their domain constraints, conditions."""
    from stratgraph_cli.lang.emit import constraint_text, intervals_text

    lines = [f"strategy {tdcsp.strategy}: {len(tdcsp.variables)} variable(s), {len(tdcsp.windows)} window(s), "
             f"{len(tdcsp.arcs)} arc(s)", f"variables: {', '.join(tdcsp.variables)}"]
    for w in tdcsp.windows:
        lines.append(f"window {w.var} {intervals_text(w.intervals)}")
    for a in tdcsp.arcs:
        what = f" (node {a.node})" if a.node else ""
        lines.append(f"arc {a.index}: {a.source} -> {a.target} {intervals_text(a.intervals)}{what}")
        lines.extend(f"    {constraint_text(c)}" for c in a.constraints)
    for c in tdcsp.conditions:
        lines.append(f"cond {c.source} -> {c.target} priority {c.priority}")
        lines.extend(f"    {constraint_text(d)}" for d in c.condition)
    return "\n".join(lines)


class Linearised:
    """The pieces of a strategy (:meth:`Strategy.piece_graphs`), of its expanded graph or
    (``expanded`` False) of the graph as written, with the cut nodes and subgoals."""

    def __init__(self, strategy: "Strategy", expanded: bool = True) -> None:
        from stratgraph_cli.model.analysis import cut_nodes

        self.graph = strategy.graph if expanded else strategy.written
        self.cuts: list[str] = cut_nodes(self.graph)
        self.pieces: list["StrategyGraph"] = strategy.piece_graphs(expanded=expanded)
        self.subgoals: list[str] = [p.target for p in self.pieces[:-1]]

    def document(self) -> dict:
        """JSON (format stratgraph.linearised/1)."""
        from stratgraph_cli.model.linearise import graph_to_dict

        return {"format": "stratgraph.linearised/1", "strategy": self.graph.name, "cut_nodes": self.cuts,
                "subgoals": self.subgoals, "pieces": [graph_to_dict(p) for p in self.pieces]}

    def text(self) -> str:
        """Text listing of the pieces: their ends, windows, arcs and constraints."""
        from stratgraph_cli.model.render import format_constraint, format_intervals

        where = f" at subgoal(s) {', '.join(self.subgoals)}" if self.subgoals else " (no subgoals)"
        inside = [c for c in self.cuts if c not in self.subgoals]
        if inside:
            where += f"; cut node(s) without constraints inside a piece: {', '.join(inside)}"
        lines = [f"{self.graph.name}: {len(self.pieces)} piece(s){where}"]
        for number, piece in enumerate(self.pieces, start=1):
            lines.append(f"piece {number}: {piece.start} -> {piece.target}")
            for node in piece.nodes.values():
                if node.window is not None or node.constraints:
                    window = f" at {format_intervals(node.window)}" if node.window is not None else ""
                    lines.append(f"  node {node.name}{window}")
                    lines.extend(f"    {format_constraint(c)}" for c in node.constraints)
            for arc in piece.arcs:
                body = f"{arc.call.strategy}(...)" if arc.call else format_intervals(arc.intervals)
                lines.append(f"  {arc.source} -> {arc.target} {body}")
                lines.extend(f"    {format_constraint(c)}" for c in arc.constraints)
            for c in piece.conditional_arcs:
                lines.append(f"  cond {c.source} -> {c.target} priority {c.priority}")
        return "\n".join(lines)
