"""Matching the nodes of several demonstrations of one task.

When every demonstration segments into the same number of nodes they match in order.
Otherwise the demonstration with the most common node count is the reference, and
each other one is aligned to it by dynamic time warping (DTW) of the subjects'
activity profiles (:func:`stratgraph_cli.learning.segment.subject_activity`, sampled at
``DTW_RATE``): a reference node maps to the median time of the other demonstration
aligned with it, and takes the still interval of that demonstration containing the
mapped time (or a zero-length window at it).
"""

from __future__ import annotations

from collections import Counter

import numpy as np

from stratgraph_cli.learning.segment import NodeSpan, Segmentation

#: Samples per second of the activity profiles compared by DTW.
DTW_RATE = 10.0


def profile(seg: Segmentation, activities: dict[str, np.ndarray], subjects: list[str]) -> tuple[np.ndarray, np.ndarray]:
    """Times and activity features (T, S) of a demonstration at :data:`DTW_RATE`."""
    times = np.arange(seg.times[0], seg.times[-1] + 1e-9, 1.0 / DTW_RATE)
    feats = np.column_stack([np.interp(times, seg.times, activities[s]) if s in activities
                             else np.zeros(len(times)) for s in subjects])
    return times, feats


def dtw_path(a: np.ndarray, b: np.ndarray) -> list[tuple[int, int]]:
    """Optimal monotone alignment of feature sequences ``a`` (n, d) and ``b`` (m, d)."""
    n, m = len(a), len(b)
    cost = np.linalg.norm(a[:, None, :] - b[None, :, :], axis=2)
    acc = np.full((n + 1, m + 1), np.inf)
    acc[0, 0] = 0.0
    for i in range(1, n + 1):
        row, prev = acc[i], acc[i - 1]
        c = cost[i - 1]
        for j in range(1, m + 1):
            row[j] = c[j - 1] + min(prev[j], prev[j - 1], row[j - 1])
    path = []
    i, j = n, m
    while i > 0 and j > 0:
        path.append((i - 1, j - 1))
        step = int(np.argmin([acc[i - 1, j - 1], acc[i - 1, j], acc[i, j - 1]]))
        i, j = (i - 1, j - 1) if step == 0 else (i - 1, j) if step == 1 else (i, j - 1)
    return path[::-1]


def match_nodes(segs: list[Segmentation], activities: list[dict[str, np.ndarray]]) -> tuple[list[list[NodeSpan]], list[str]]:
    """Nodes of every demonstration matched to a common sequence, and notes on how."""
    counts = [len(s.nodes) for s in segs]
    if len(set(counts)) == 1:
        return [s.nodes for s in segs], [f"all {len(segs)} demonstration(s) have {counts[0]} nodes: matched in order"]
    mode = Counter(counts).most_common(1)[0][0]
    ref = counts.index(mode)
    subjects = sorted({s for act in activities for s in act})
    ref_t, ref_f = profile(segs[ref], activities[ref], subjects)
    out, notes = [], [f"node counts {counts} differ: aligned to demonstration {ref + 1} ({mode} nodes) by DTW"]
    for k, seg in enumerate(segs):
        if k == ref or counts[k] == mode:
            out.append(seg.nodes)
            continue
        t, f = profile(seg, activities[k], subjects)
        path = dtw_path(ref_f, f)
        mapped = []
        for i, node in enumerate(segs[ref].nodes):
            if i == 0:
                mapped.append(seg.nodes[0])
                continue
            if i == len(segs[ref].nodes) - 1:
                mapped.append(seg.nodes[-1])
                continue
            ri = int(np.argmin(np.abs(ref_t - node.time)))
            js = [j for a, j in path if a == ri]
            time = float(np.median(t[js]))
            inside = [n for n in seg.nodes[1:-1] if n.lo <= time <= n.hi]
            mapped.append(NodeSpan(inside[0].time, inside[0].lo, inside[0].hi, inside[0].cause) if inside
                          else NodeSpan(time, time, time, f"aligned by DTW to {node.cause}"))
        out.append(mapped)
        notes.append(f"demonstration {k + 1}: {counts[k]} nodes mapped onto {mode}")
    return out, notes
