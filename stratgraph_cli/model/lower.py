"""Lowering a StrategyGraph to its TDCSP (§III, §VII), and inverting a TDCSP in time.

``lower`` expects an expanded graph (no sub-strategy calls; see
:mod:`stratgraph_cli.model.expand`). Every node with domain constraints is split into
its entry variable ``name`` and its exit variable ``name`` + ``.out`` joined by a
[0, 0] arc carrying the node constraints (§VII): arcs into the node end at ``name``,
arcs and conditional arcs out of it leave from ``name.out``, a node window applies
to ``name``, and a conditional arc leads to the entry ``name`` of its target. When
the target node is split, the TDCSP's ``target`` is its exit variable, so reaching
the target includes satisfying its constraints.
"""

from __future__ import annotations

import dataclasses

from stratgraph_cli.errors import InputError
from stratgraph_cli.model.analysis import find_cycle, topological_order
from stratgraph_cli.model.graph import StrategyGraph
from stratgraph_cli.model.tdcsp import SPLIT_SUFFIX, TDCSP, Condition, TemporalArc, TemporalWindow


def lower(g: StrategyGraph) -> TDCSP:
    """The TDCSP of an expanded strategy graph.

    Variables are topologically ordered (ties broken by declaration order) with the
    start first and the target last; an exit variable follows its entry variable.
    Arcs are ordered by the position of their source variable, then declaration
    order, so a split node's [0, 0] arc comes before the arcs leaving its exit.
    Raises InputError for a graph with sub-strategy calls or a cycle of normal arcs.
    """
    for arc in g.arcs:
        if arc.call is not None:
            raise InputError(f"{g.name}: arc {arc.label} calls {arc.call.strategy}; expand sub-strategies before lowering")
    order = _node_order(g)
    split = {name for name in order if g.nodes[name].constraints}

    def exit_of(name: str) -> str:
        return name + SPLIT_SUFFIX if name in split else name

    variables: list[str] = []
    for name in order:
        variables.append(name)
        if name in split:
            variables.append(exit_of(name))
    position = {var: i for i, var in enumerate(variables)}

    # (position of the source variable, declaration order, the arc's fields but its index)
    pending: list[tuple[int, int, dict]] = []
    for index, arc in enumerate(g.arcs):
        source = exit_of(arc.source)
        pending.append((position[source], index, {
            "source": source, "target": arc.target, "intervals": arc.intervals, "constraints": arc.constraints,
            "label": arc.label, "origin": arc.span, "arc": index}))
    for name in split:
        node = g.nodes[name]
        pending.append((position[name], -1, {
            "source": name, "target": exit_of(name), "intervals": ((0.0, 0.0),), "constraints": node.constraints,
            "node": name, "label": f"node {name}", "origin": node.span}))
    pending.sort(key=lambda item: (item[0], item[1]))
    arcs = tuple(TemporalArc(index=i, **fields) for i, (_, _, fields) in enumerate(pending))

    windows = tuple(TemporalWindow(name, g.nodes[name].window, g.nodes[name].span)
                    for name in order if g.nodes[name].window is not None)
    conditions = tuple(Condition(exit_of(c.source), c.target, c.condition, c.priority, c.span)
                       for c in g.conditional_arcs)
    return TDCSP(
        strategy=g.name,
        variables=tuple(variables),
        start=g.start,
        target=exit_of(g.target),
        windows=windows,
        arcs=arcs,
        conditions=conditions,
        parameters={p.name: p.type_name for p in g.parameters},
    )


def _node_order(g: StrategyGraph) -> list[str]:
    order = topological_order(g)
    if order is None:
        cycle = " -> ".join(g.arcs[i].source for i in find_cycle(g))
        raise InputError(f"{g.name}: cycle of arcs through {cycle}; a strategy graph must be acyclic")
    start, target = g.start, g.target
    return [start] + [n for n in order if n not in (start, target)] + [target]


def invert(tdcsp: TDCSP) -> TDCSP:
    """The TDCSP in reversed time, for the planner's backward tree (§VII).

    With τ = t_target − t, an arc ``i → j`` with t_j − t_i ∈ I becomes ``j → i`` with
    τ_i − τ_j ∈ I: same index, same intervals and constraints, ends swapped. The
    variables are reversed (the old target first, the old start last). The forward
    problem's time origin is its start (t_start = 0, as the forward tree's root), so a
    window t_v ∈ W becomes the arc ``v → start`` with the intervals W (indices after
    the arcs); a window on the start itself is dropped. Conditions are reversed too.
    """
    arcs = [dataclasses.replace(a, source=a.target, target=a.source) for a in tdcsp.arcs]
    for w in tdcsp.windows:
        if w.var != tdcsp.start:
            arcs.append(TemporalArc(len(arcs), w.var, tdcsp.start, w.intervals, label=f"window {w.var}", origin=w.origin))
    conditions = tuple(Condition(c.target, c.source, c.condition, c.priority, c.origin) for c in tdcsp.conditions)
    return TDCSP(
        strategy=tdcsp.strategy,
        variables=tuple(reversed(tdcsp.variables)),
        start=tdcsp.target,
        target=tdcsp.start,
        windows=(),
        arcs=tuple(arcs),
        conditions=conditions,
        parameters=dict(tdcsp.parameters),
    )
