"""Segmentation of a demonstration into strategy-graph nodes (§VI).

A node is a moment where the demonstrator pauses or where a contact begins or ends.
The method is deterministic and has few, physical parameters
(:class:`SegmentationParams`):

1. Activity: for every tracked subject the speed of its origin plus ``lever`` times
   its angular speed (m/s), and ``joint_lever`` times the fastest joint speed; the
   activity a(t) is the largest over subjects (every subject must be still at a
   node), smoothed by a Gaussian of σ = ``smoothing``.
2. Velocity minima with hysteresis: the demonstration is *still* from the moment a(t)
   drops below ``still_speed`` until it rises above ``move_speed``. Still intervals of
   at least ``min_pause`` are node candidates; motions shorter than ``min_segment``
   between two of them are merged into one pause.
3. Change points on force: where the mean force magnitude over ``force_window`` before
   and after a time differs by at least ``force_jump`` (N) during a motion, a contact
   event is a node of zero duration. (The magnitude, because a force sensor that turns
   sees gravity turn without any contact.)
4. The start node is the beginning of the recording and the target node its end; an
   inner node lies at the middle of its still interval. Its node constraints are
   fitted to the whole still interval (the node's samples [t_i, t_i] widened by the
   pause, which makes them robust to noise).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy.ndimage import gaussian_filter1d
from scipy.spatial.transform import Rotation

from stratgraph_cli.learning.signals import Signals


@dataclass(frozen=True)
class SegmentationParams:
    """Parameters of :func:`segment` (SI: m/s, m/rad, s, N)."""

    still_speed: float = 0.03
    move_speed: float = 0.06
    lever: float = 0.1
    joint_lever: float = 0.05
    smoothing: float = 0.05
    min_pause: float = 0.12
    min_segment: float = 0.4
    force_jump: float = 2.0
    force_window: float = 0.2


@dataclass(frozen=True)
class NodeSpan:
    """A node at ``time`` (s) whose constraints are fitted over [lo, hi]; ``cause`` says why."""

    time: float
    lo: float
    hi: float
    cause: str


@dataclass
class Segmentation:
    """Nodes of one demonstration in time order (start first, target last)."""

    source: str
    nodes: list[NodeSpan]
    times: np.ndarray
    activity: np.ndarray
    movers: list[str] = field(default_factory=list)  # per arc: the subjects that moved most


def subject_activity(signals: Signals, params: SegmentationParams) -> dict[str, np.ndarray]:
    """Smoothed activity (m/s) of every subject along the grid."""
    dt = np.gradient(signals.times)
    sigma = params.smoothing * signals.rate
    out: dict[str, np.ndarray] = {}

    def smooth(x: np.ndarray) -> np.ndarray:
        return gaussian_filter1d(x, sigma, axis=0, mode="nearest") if sigma > 0 else x

    for subject, pos in signals.positions.items():
        v = smooth(np.gradient(pos, signals.times, axis=0))
        rots = Rotation.from_matrix(signals.rotations[subject])
        step = (rots[1:] * rots[:-1].inv()).as_rotvec()
        omega = np.vstack([step[:1], (step[1:] + step[:-1]) / 2, step[-1:]]) / dt[:, None]
        omega = smooth(omega)
        out[subject] = np.linalg.norm(v, axis=1) + params.lever * np.linalg.norm(omega, axis=1)
    for subject, (_, values) in signals.joints.items():
        rate = smooth(np.gradient(values, signals.times, axis=0))
        act = params.joint_lever * np.max(np.abs(rate), axis=1)
        out[subject] = np.maximum(out.get(subject, 0.0), act)
    return out


def _still_intervals(times: np.ndarray, activity: np.ndarray, params: SegmentationParams) -> list[list[float]]:
    still = activity[0] < params.move_speed
    begin = times[0] if still else None
    intervals = []
    for t, a in zip(times, activity):
        if still and a > params.move_speed:
            intervals.append([begin, t])
            still = False
        elif not still and a < params.still_speed:
            still, begin = True, t
    if still:
        intervals.append([begin, times[-1]])
    return intervals


def _force_events(signals: Signals, params: SegmentationParams) -> list[tuple[float, str]]:
    events = []
    w = max(1, int(round(params.force_window * signals.rate)))
    for subject, f in signals.forces.items():
        if len(f) <= 2 * w:
            continue
        c = np.concatenate([[0.0], np.cumsum(np.linalg.norm(f, axis=1))])
        idx = np.arange(w, len(f) - w)
        jump = np.abs((c[idx + w] - c[idx]) - (c[idx] - c[idx - w])) / w
        order = np.argsort(-jump, kind="stable")
        taken: list[int] = []
        for k in order:
            if jump[k] < params.force_jump:
                break
            if all(abs(k - j) >= params.min_segment * signals.rate for j in taken):
                taken.append(k)
        events += [(float(signals.times[idx[k]]), f"force change of {subject} ({jump[k]:.1f} N)") for k in taken]
    return events


def segment(signals: Signals, params: SegmentationParams = SegmentationParams()) -> Segmentation:
    """Nodes of a demonstration (see the module docstring for the method)."""
    per_subject = subject_activity(signals, params)
    if not per_subject:
        activity = np.zeros(len(signals.times))
    else:
        activity = np.max(np.vstack(list(per_subject.values())), axis=0)
    times = signals.times
    intervals = _still_intervals(times, activity, params)
    t0, t1 = float(times[0]), float(times[-1])
    # a short still interval is a node only at the ends of the recording
    intervals = [iv for iv in intervals if iv[1] - iv[0] >= params.min_pause or iv[0] <= t0 or iv[1] >= t1]
    merged: list[list[float]] = []
    for iv in intervals:
        if merged and iv[0] - merged[-1][1] < params.min_segment:
            merged[-1][1] = iv[1]
        else:
            merged.append(list(iv))
    nodes: list[NodeSpan] = []
    for lo, hi in merged:
        lo, hi = float(lo), float(hi)
        nodes.append(NodeSpan((lo + hi) / 2, lo, hi, f"pause {lo:.2f}–{hi:.2f} s (activity < {params.still_speed:g} m/s)"))
    for t, cause in _force_events(signals, params):
        if not any(n.lo <= t <= n.hi for n in nodes):
            nodes.append(NodeSpan(t, t, t, cause))
    nodes.sort(key=lambda n: n.time)
    # start and target: the ends of the recording (a pause within min_segment of an end is it)
    if nodes and nodes[0].lo <= t0 + params.min_segment:
        first = nodes.pop(0)
        nodes.insert(0, NodeSpan(t0, t0, first.hi, "start of the recording, " + first.cause))
    else:
        nodes.insert(0, NodeSpan(t0, t0, t0, "start of the recording"))
    if len(nodes) > 1 and nodes[-1].hi >= t1 - params.min_segment:
        last = nodes.pop()
        nodes.append(NodeSpan(t1, last.lo, t1, "end of the recording, " + last.cause))
    else:
        nodes.append(NodeSpan(t1, t1, t1, "end of the recording"))
    movers = []
    for a, b in zip(nodes, nodes[1:]):
        idx = signals.window(a.time, b.time)
        peaks = {s: float(act[idx].max()) for s, act in per_subject.items()} if len(idx) else {}
        top = max(peaks.values(), default=0.0)
        movers.append(", ".join(f"{s} ({v:.2f} m/s)" for s, v in sorted(peaks.items(), key=lambda kv: -kv[1])
                                if v >= max(params.move_speed, 0.5 * top)))
    return Segmentation(signals.source, nodes, times, activity, movers)
