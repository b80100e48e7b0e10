"""Does a recorded demonstration satisfy a linear strategy? (the learning-side ``verify``)

:func:`check_demonstration` searches node times t_s = 0 ≤ t_1 ≤ … ≤ t_t = end of the
recording such that every node's constraints hold at its time, every arc's
constraints hold at every sample in [t_i, t_j] and every arc's duration lies in one of
its intervals: the check of ``stratgraph verify`` on a recording of subjects
(:func:`stratgraph_cli.verify.verify_recording`), exact on the recording's time grid.

Strategy parameters are bound to recorded subjects of the same name, or through
``bindings`` (parameter → subject). Only linear strategies (a chain of arcs from start
to target, as learning produces; expand sub-strategies first) are checked.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np

from stratgraph_cli.errors import InputError
from stratgraph_cli.formats.mcap_reader import Recording
from stratgraph_cli.kb import KnowledgeBase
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
                        bindings: dict[str, str] | None = None, rate: float | None = None,
                        scene=None) -> Acceptance:
    """Accept or reject ``recording`` against the linear ``graph`` (module docstring):
    :func:`stratgraph_cli.verify.verify_recording` on the recorded subjects, at ``rate``
    Hz (default: the recording's own). ``scene``, the scene the demonstration was made in,
    holds the obstacles a ``Clearance`` is measured against and binds parameters to its
    objects (``bindings`` add to it); without it a Clearance leaves the verdict unverified,
    which is not an acceptance."""
    from stratgraph_cli.model.lower import lower
    from stratgraph_cli.verify import verify_recording

    chain(graph)
    bound = {**(scene.bindings if scene is not None else {}), **(bindings or {})}
    report = verify_recording(recording, lower(graph), kb, scene=scene,
                              resolution=None if rate is None else 1.0 / rate, bindings=bound)
    if report.consistent:
        return Acceptance(True, "every constraint holds at the node times found",
                          {name: report.node_times[name] for name in graph.nodes})
    unplaced = report.first("unplaced")
    return Acceptance(False, unplaced.detail if unplaced is not None else report.first_issue())
