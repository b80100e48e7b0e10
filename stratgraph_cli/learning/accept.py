"""Does a recorded demonstration satisfy a linear strategy? (the learning-side ``verify``)

:func:`check_demonstration` searches node times t_s = 0 ≤ t_1 ≤ … ≤ t_t = end of the
recording such that every node's constraints hold at its time, every arc's
constraints hold at every sample in [t_i, t_j] and every arc's duration lies in one of
its intervals. The search is exact on the recording's time grid: a dynamic programme
over (node, sample) that is linear in the number of samples per arc (prefix sums
over the feasible times of the previous node, and runs of samples where the arc's
constraints hold).

Strategy parameters are bound to recorded subjects of the same name, or through
``bindings`` (parameter → subject). Only linear strategies (a chain of arcs from start
to target, as learning produces; expand sub-strategies first) are checked.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

import numpy as np

from stratgraph_cli.errors import InputError
from stratgraph_cli.io.mcap_reader import Recording
from stratgraph_cli.kb import KnowledgeBase
from stratgraph_cli.lang.emit import constraint_text
from stratgraph_cli.learning.signals import Observer, resample
from stratgraph_cli.model.constraints import ConstrainedObject, DomainConstraint, FrameRef
from stratgraph_cli.model.graph import StrategyGraph
from stratgraph_cli.regions import region_from_spec

#: Membership tolerance (m, rad, N) when checking recorded values.
TOLERANCE = 1e-6


@dataclass
class Acceptance:
    """Verdict on one recording: node times (s) if accepted, else the reason."""

    accepted: bool
    reason: str
    node_times: dict[str, float] = field(default_factory=dict)


def chain(graph: StrategyGraph) -> list[int]:
    """Arc indices from start to target if the graph is a simple chain, else InputError."""
    out, node, seen = [], graph.start, {graph.start}
    while node != graph.target:
        outgoing = [i for i, a in enumerate(graph.arcs) if a.source == node]
        if len(outgoing) != 1 or graph.arcs[outgoing[0]].call is not None:
            raise InputError(f"strategy {graph.name}: checking a demonstration needs a linear strategy "
                             f"(node {node} has {len(outgoing)} outgoing arcs; expand sub-strategies first)")
        arc = graph.arcs[outgoing[0]]
        if arc.target in seen:
            raise InputError(f"strategy {graph.name}: cycle through {arc.target}")
        seen.add(arc.target)
        out.append(outgoing[0])
        node = arc.target
    if len(out) != len(graph.arcs):
        raise InputError(f"strategy {graph.name}: checking a demonstration needs a linear strategy "
                         f"({len(graph.arcs) - len(out)} arcs off the start-target chain)")
    return out


def _bind(c: DomainConstraint, bindings: dict[str, str]) -> tuple[ConstrainedObject, FrameRef]:
    obj = replace(c.obj, subject=bindings.get(c.obj.subject, c.obj.subject))
    frame = c.region.frame
    if frame.subject is not None:
        frame = replace(frame, subject=bindings.get(frame.subject, frame.subject))
    return obj, frame


def holds(observer: Observer, c: DomainConstraint, bindings: dict[str, str] | None = None) -> np.ndarray:
    """Per grid sample: does the recorded value of ``c.obj`` lie in ``c.region``?"""
    obj, frame = _bind(c, bindings or {})
    values = observer.values(obj, frame)
    try:
        region = region_from_spec(c.region, c.obj.quantity, dim=values.shape[1])
    except ValueError as exc:
        raise InputError(f"constraint {c.obj}: {exc}") from None
    return np.asarray(region.contains(values, TOLERANCE), dtype=bool)


def observer_for(recording: Recording, kb: KnowledgeBase, types: dict[str, str], rate: float | None = None) -> Observer:
    """An observer of ``recording`` with the knowledge-base frames of typed subjects."""
    frames, axes = {}, {}
    for subject, type_name in types.items():
        try:
            t = kb.get(type_name)
        except KeyError:
            raise InputError(f"no knowledge-base type {type_name!r} (for {subject})") from None
        frames[subject] = {name: pose.matrix() for name, pose in t.frames.items()}
        axes[subject] = np.asarray(t.axis, dtype=float)
    return Observer(resample(recording, rate), frames, axes)


def check_demonstration(graph: StrategyGraph, recording: Recording, kb: KnowledgeBase,
                        bindings: dict[str, str] | None = None, rate: float | None = None) -> Acceptance:
    """Accept or reject ``recording`` against the linear ``graph`` (module docstring)."""
    bindings = dict(bindings or {})
    arcs = [graph.arcs[i] for i in chain(graph)]
    order = [graph.start] + [a.target for a in arcs]
    types = {bindings.get(p.name, p.name): p.type_name for p in graph.parameters}
    for subject in types:
        if subject not in recording.tracks:
            raise InputError(f"{recording.path}: strategy parameter {subject} is not recorded "
                             f"(recorded: {', '.join(recording.tracks) or 'nothing'})")
    observer = observer_for(recording, kb, types, rate)
    times = observer.signals.times
    n = len(times)
    dt = (times[-1] - times[0]) / (n - 1) if n > 1 else 1.0

    def all_hold(constraints) -> np.ndarray:
        ok = np.ones(n, dtype=bool)
        for c in constraints:
            ok &= holds(observer, c, bindings)
        return ok

    feasible = np.zeros(n, dtype=bool)
    feasible[0] = all_hold(graph.nodes[order[0]].constraints)[0]
    if not feasible[0]:
        return Acceptance(False, f"start node {order[0]}: " + _first_failure(observer, graph.nodes[order[0]].constraints,
                                                                         bindings, np.array([0]), times))
    history = [feasible]
    index = np.arange(n)
    for arc, name in zip(arcs, order[1:]):
        ok_arc = all_hold(arc.constraints)
        ok_node = all_hold(graph.nodes[name].constraints)
        # start of the run of ok_arc samples that contains each sample
        breaks = np.where(ok_arc, -1, index)
        run_start = np.maximum.accumulate(np.concatenate([[-1], breaks]))[1:] + 1
        prefix = np.concatenate([[0], np.cumsum(history[-1])])
        reach = np.zeros(n, dtype=bool)
        for lo, hi in arc.intervals:
            lo_i = int(math.ceil(lo / dt - 1e-6))
            hi_i = n if math.isinf(hi) else int(math.floor(hi / dt + 1e-6))
            a = np.maximum(index - hi_i, run_start)
            b = index - lo_i
            valid = (b >= a) & (b >= 0) & ok_arc
            a_c, b_c = np.clip(a, 0, n - 1), np.clip(b, 0, n - 1)
            reach |= valid & (prefix[b_c + 1] - prefix[a_c] > 0)
        current = reach & ok_node
        if name == order[-1]:
            current[:-1] = False
        if not current.any():
            return Acceptance(False, _explain(observer, arc, graph.nodes[name], history[-1], reach, bindings, times))
        history.append(current)
    node_times = _backtrack(order, arcs, history, times, dt)
    return Acceptance(True, "every constraint holds at the node times found", node_times)


def _backtrack(order, arcs, history, times, dt) -> dict[str, float]:
    n = len(times)
    t = n - 1
    out = {order[-1]: float(times[t])}
    for k in range(len(arcs), 0, -1):
        prev = history[k - 1]
        arc = arcs[k - 1]
        candidates = []
        for lo, hi in arc.intervals:
            lo_i = int(math.ceil(lo / dt - 1e-6))
            hi_i = n if math.isinf(hi) else int(math.floor(hi / dt + 1e-6))
            js = np.flatnonzero(prev[max(0, t - hi_i): max(0, t - lo_i + 1)]) + max(0, t - hi_i)
            candidates.extend(js.tolist())
        # the latest previous node time whose arc constraints hold all the way to t
        t = max(candidates)
        out[order[k - 1]] = float(times[t])
    return dict(reversed(list(out.items())))


def _first_failure(observer, constraints, bindings, idx, times) -> str:
    for c in constraints:
        ok = holds(observer, c, bindings)[idx]
        if not ok.all():
            return f"{constraint_text(c)} fails at {times[idx[np.argmin(ok)]]:.2f} s"
    return "constraints hold"


def _explain(observer, arc, node, previous, reach, bindings, times) -> str:
    """Why no time for ``node`` is reachable: the first failing arc or node constraint."""
    starts = np.flatnonzero(previous)
    if not starts.size:
        return f"arc {arc.label}: its source is never reached"
    first = int(starts[0])
    after = np.arange(first, len(times))
    worst = None
    for c in arc.constraints:
        ok = holds(observer, c, bindings)[after]
        if not ok.all():
            at = int(np.argmin(ok))
            if worst is None or at < worst[0]:
                worst = (at, c)
    if reach.any():
        idx = np.flatnonzero(reach)
        for c in node.constraints:
            if not holds(observer, c, bindings)[idx].any():
                return f"node {node.name}: {constraint_text(c)} holds at no time the arc {arc.label} can end"
    if worst is not None:
        return (f"arc {arc.label}: {constraint_text(worst[1])} fails at {times[first + worst[0]]:.2f} s, "
                f"before a time for {node.name} that satisfies its constraints and the interval")
    return f"arc {arc.label}: no duration in {list(arc.intervals)} s reaches a time where {node.name} holds"
