"""Segmentation of a demonstration into strategy-graph nodes (§VI): penalised change points.

A node is a moment where the demonstration changes character: the demonstrator pauses
or starts to move, another subject takes over the motion, or a contact begins or ends.
The paper learns a DBN for this; without labelled training data we use penalised
change-point detection (``ruptures``' PELT, exact for a penalised cost), which needs no
training, has one interpretable parameter (the penalty per change point, in units of
the features' noise) and finds every change point at once rather than by thresholds
along the signal (:class:`SegmentationParams`):

1. Features on a grid of ``rate`` Hz, each about 1 for a meaningful change and ≈ 0.1
   for noise: per tracked subject log(1 + a/``still_speed``) of its activity a (speed
   of its origin + ``lever`` × angular speed, or ``joint_lever`` × the fastest joint
   speed; smoothed by a Gaussian of σ = ``smoothing``); per force sensor its force
   magnitude / ``force_jump`` (the magnitude, since a turning sensor sees gravity
   turn without any contact).
2. PELT with the least-squares (piecewise-constant mean) cost and penalty
   ``penalty`` × log(n) (BIC-like, n samples; with the features' noise ≈ 0.1 a
   pause or a motion of 0.5 s of two subjects gains ≥ 25, while 1.5 × log(n) ≈ 8 for
   a 15 s demonstration at 20 Hz), segments of at least ``min_pause``. Splits inside a
   motion (the bell of a minimum-jerk profile) are merged again in step 3.
3. Each segment is *still* if every subject's median activity in it is below
   ``still_speed``, else *moving*. Neighbouring still segments merge into a pause
   (a node at its middle whose constraints are fitted over the whole pause);
   neighbouring moving segments merge unless the force means differ by at least one
   feature unit (a contact event: a node of zero duration at the change point) or the
   set of moving subjects (median activity ≥ ``still_speed``) changes (another
   subject takes over the motion). Motions shorter than
   ``min_segment`` between two pauses are merged into the pause.
4. The start node is the beginning of the recording and the target node its end (a
   pause within ``min_segment`` of an end is that end's node).
5. A *free* subject (a hand moving with nothing held, nothing near: its path is all the
   task says, and it is placed anywhere) is segmented further where its path changes
   character: a stroke is a local maximum of its speed whose prominence is at least
   ``stroke_prominence`` × the motion's top speed; a node where the stroke reaches half
   its top speed and one where it falls below it again (fitted over ± ``stroke_window``),
   so that the arc between them is a motion that never stops. A circle is one stroke;
   a line wiped back and forth is one stroke per pass (it stops to reverse), so their
   strategies differ in shape, not only in size.

``method="threshold"`` keeps the earlier heuristic for comparison (velocity minima with
hysteresis between ``still_speed`` and ``move_speed``, force jumps of ``force_jump``
over ``force_window``): ``benchmarks/learning_eval.py --segmentation threshold``.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy.ndimage import gaussian_filter1d
from scipy.spatial.transform import Rotation

from stratgraph_cli.learning.signals import Signals

METHODS = ("changepoint", "threshold")


@dataclass(frozen=True)
class SegmentationParams:
    """Parameters of :func:`segment` (SI: m/s, m/rad, s, N, Hz)."""

    method: str = "changepoint"
    still_speed: float = 0.03
    move_speed: float = 0.06       # threshold method only: moving above this activity
    lever: float = 0.1
    joint_lever: float = 0.05
    smoothing: float = 0.05
    min_pause: float = 0.12
    min_segment: float = 0.4
    force_jump: float = 2.0
    force_window: float = 0.2      # threshold method only
    penalty: float = 1.5           # change-point method: × log(n) per change point
    rate: float = 20.0             # change-point method: feature grid (Hz)
    stroke_prominence: float = 0.3  # free subjects: a stroke's speed peak rises this × top speed above its dips
    stroke_window: float = 0.05     # s: a stroke node is fitted over its time ± this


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
    change_points: list[float] = field(default_factory=list)  # s, every change point PELT found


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


# --- change points ---------------------------------------------------------------------

def _features(signals: Signals, per_subject: dict[str, np.ndarray], params: SegmentationParams):
    """Grid times (s), feature matrix (T, d), the activity columns' subjects, force columns."""
    times = np.arange(signals.times[0], signals.times[-1] + 1e-9, 1.0 / params.rate)
    subjects = sorted(per_subject)
    cols = [np.log1p(np.interp(times, signals.times, per_subject[s]) / params.still_speed) for s in subjects]
    forces = []
    for subject in sorted(signals.forces):
        magnitude = np.linalg.norm(signals.forces[subject], axis=1)
        smooth = gaussian_filter1d(magnitude, params.smoothing * signals.rate, mode="nearest")
        forces.append(np.interp(times, signals.times, smooth) / params.force_jump)
    feats = np.column_stack(cols + forces) if cols or forces else np.zeros((len(times), 1))
    return times, feats, subjects, len(cols)


def _change_point_spans(signals: Signals, per_subject: dict[str, np.ndarray],
                        params: SegmentationParams) -> tuple[list[NodeSpan], list[float]]:
    """Pauses and contact events from PELT change points (module docstring, steps 1–3)."""
    import ruptures  # lazy: only learning needs it

    times, feats, subjects, n_act = _features(signals, per_subject, params)
    n = len(feats)
    min_size = max(2, int(round(params.min_pause * params.rate)))
    if n < 2 * min_size:
        return [], []
    ends = ruptures.Pelt(model="l2", min_size=min_size, jump=2).fit(feats).predict(pen=params.penalty * np.log(n))
    bounds = [0] + [int(e) for e in ends]
    segments = []
    for a, b in zip(bounds, bounds[1:]):
        act = np.array([np.median(np.interp(times[a:b], signals.times, per_subject[s])) for s in subjects])
        still = bool(np.all(act < params.still_speed)) if len(act) else True
        mover = ", ".join(s for s, a in zip(subjects, act) if a >= params.still_speed) or None
        force = feats[a:b, n_act:].mean(axis=0)
        segments.append([float(times[a]), float(times[b - 1]), still, mover, force])
    change_points = [float(times[e]) for e in bounds[1:-1]]
    spans: list[NodeSpan] = []
    merged: list[list] = []
    for seg in segments:
        if merged and merged[-1][2] == seg[2]:
            last = merged[-1]
            contact = not seg[2] and len(seg[4]) and float(np.max(np.abs(seg[4] - last[4]))) >= 1.0
            handover = not seg[2] and seg[3] != last[3]
            if not (contact or handover):
                last[1] = seg[1]
                continue
            t = seg[0]
            why = (f"force change of {', '.join(sorted(signals.forces))} ({float(np.max(np.abs(seg[4] - last[4]))) * params.force_jump:.1f} N)"
                   if contact else f"the moving subjects change from {last[3]} to {seg[3]}")
            spans.append(NodeSpan(t, t, t, f"change point at {t:.2f} s: {why}"))
        merged.append(list(seg))
    for lo, hi, still, _, _ in merged:
        if still:
            spans.append(NodeSpan((lo + hi) / 2, lo, hi, f"pause {lo:.2f}–{hi:.2f} s between change points "
                                                         f"(every subject below {params.still_speed:g} m/s)"))
    return spans, change_points


# --- the earlier heuristic (comparison) -------------------------------------------------

def _threshold_spans(signals: Signals, activity: np.ndarray, params: SegmentationParams) -> list[NodeSpan]:
    """Velocity minima with hysteresis and force jumps (the earlier heuristic)."""
    times = signals.times
    still = activity[0] < params.move_speed
    begin, intervals = (times[0] if still else None), []
    for t, a in zip(times, activity):
        if still and a > params.move_speed:
            intervals.append((float(begin), float(t)))
            still = False
        elif not still and a < params.still_speed:
            still, begin = True, t
    if still:
        intervals.append((float(begin), float(times[-1])))
    t0, t1 = float(times[0]), float(times[-1])
    spans = [NodeSpan((lo + hi) / 2, lo, hi, f"pause {lo:.2f}–{hi:.2f} s (activity < {params.still_speed:g} m/s)")
             for lo, hi in intervals if hi - lo >= params.min_pause or lo <= t0 or hi >= t1]
    w = max(1, int(round(params.force_window * signals.rate)))
    for subject, f in signals.forces.items():
        if len(f) <= 2 * w:
            continue
        c = np.concatenate([[0.0], np.cumsum(np.linalg.norm(f, axis=1))])
        idx = np.arange(w, len(f) - w)
        jump = np.abs((c[idx + w] - c[idx]) - (c[idx] - c[idx - w])) / w
        taken: list[int] = []
        for k in np.argsort(-jump, kind="stable"):
            if jump[k] < params.force_jump:
                break
            if all(abs(k - j) >= params.min_segment * signals.rate for j in taken):
                taken.append(k)
                t = float(times[idx[k]])
                spans.append(NodeSpan(t, t, t, f"force change of {subject} ({jump[k]:.1f} N)"))
    return spans


# --- nodes -----------------------------------------------------------------------------

def _merge_pauses(spans: list[NodeSpan], params: SegmentationParams) -> list[NodeSpan]:
    """Pauses closer than ``min_segment`` become one; events inside a pause are dropped."""
    pauses = sorted((s for s in spans if s.hi > s.lo), key=lambda s: s.lo)
    merged: list[NodeSpan] = []
    for p in pauses:
        if merged and p.lo - merged[-1].hi < params.min_segment:
            last = merged.pop()
            merged.append(NodeSpan((last.lo + p.hi) / 2, last.lo, p.hi, last.cause + "; " + p.cause))
        else:
            merged.append(p)
    events = [s for s in spans if s.hi <= s.lo and not any(p.lo <= s.time <= p.hi for p in merged)]
    return sorted(merged + events, key=lambda s: s.time)


def _stroke_nodes(signals: Signals, speeds: dict[str, np.ndarray], nodes: list[NodeSpan],
                  params: SegmentationParams) -> list[NodeSpan]:
    """Nodes where the strokes of free subjects between ``nodes`` reach and leave half
    their top speed (step 5)."""
    from scipy.signal import find_peaks

    out: list[NodeSpan] = []
    times, w = signals.times, params.stroke_window
    for a, b in zip(nodes, nodes[1:]):
        idx = signals.window(a.hi, b.lo)
        for subject, speed in sorted(speeds.items()):
            v = speed[idx]
            if len(idx) < 3 or float(v.max()) < 2 * params.still_speed:
                continue
            peaks, _ = find_peaks(v, prominence=params.stroke_prominence * float(v.max()))
            spans: list[list[int]] = []
            for k in peaks:
                lo, hi = k, k
                while lo > 0 and v[lo - 1] >= 0.5 * v[k]:
                    lo -= 1
                while hi < len(v) - 1 and v[hi + 1] >= 0.5 * v[k]:
                    hi += 1
                if spans and lo <= spans[-1][1]:  # no dip below half speed: the same stroke
                    spans[-1][1] = max(spans[-1][1], hi)
                else:
                    spans.append([lo, hi])
            for n, (lo, hi) in enumerate(spans, start=1):
                for k, what in ((lo, "reaches"), (hi, "falls below")):
                    t = float(times[idx[k]])
                    out.append(NodeSpan(t, max(t - w, a.hi), min(t + w, b.lo),
                                        f"stroke {n} of {subject} {what} half its top speed ({v[k]:.2f} m/s): "
                                        f"a free motion is segmented where its path changes character"))
    return out


def segment(signals: Signals, params: SegmentationParams = SegmentationParams(),
            free: tuple[str, ...] = ()) -> Segmentation:
    """Nodes of a demonstration (see the module docstring for the method); ``free``
    names the subjects whose strokes are nodes too (step 5)."""
    if params.method not in METHODS:
        raise ValueError(f"unknown segmentation method {params.method!r} (use one of {', '.join(METHODS)})")
    per_subject = subject_activity(signals, params)
    activity = (np.max(np.vstack(list(per_subject.values())), axis=0) if per_subject
                else np.zeros(len(signals.times)))
    times = signals.times
    change_points: list[float] = []
    if params.method == "changepoint":
        spans, change_points = _change_point_spans(signals, per_subject, params)
    else:
        spans = _threshold_spans(signals, activity, params)
    nodes = _merge_pauses(spans, params)
    t0, t1 = float(times[0]), float(times[-1])
    # start and target: the ends of the recording (a pause within min_segment of an end is it)
    if nodes and nodes[0].lo <= t0 + params.min_segment and nodes[0].hi > nodes[0].lo:
        first = nodes.pop(0)
        nodes.insert(0, NodeSpan(t0, t0, first.hi, "start of the recording, " + first.cause))
    else:
        nodes.insert(0, NodeSpan(t0, t0, t0, "start of the recording"))
    if len(nodes) > 1 and nodes[-1].hi >= t1 - params.min_segment and nodes[-1].hi > nodes[-1].lo:
        last = nodes.pop()
        nodes.append(NodeSpan(t1, last.lo, t1, "end of the recording, " + last.cause))
    else:
        nodes.append(NodeSpan(t1, t1, t1, "end of the recording"))
    if free:
        speeds = {s: np.linalg.norm(gaussian_filter1d(np.gradient(signals.positions[s], times, axis=0),
                                                      params.smoothing * signals.rate, axis=0, mode="nearest"), axis=1)
                  for s in free if s in signals.positions}
        nodes = sorted(nodes + _stroke_nodes(signals, speeds, nodes, params), key=lambda n: n.time)
    movers = []
    for a, b in zip(nodes, nodes[1:]):
        idx = signals.window(a.time, b.time)
        peaks = {s: float(act[idx].max()) for s, act in per_subject.items()} if len(idx) else {}
        top = max(peaks.values(), default=0.0)
        movers.append(", ".join(f"{s} ({v:.2f} m/s)" for s, v in sorted(peaks.items(), key=lambda kv: -kv[1])
                                if v >= max(2 * params.still_speed, 0.5 * top)))
    return Segmentation(signals.source, nodes, times, activity, movers, change_points)
