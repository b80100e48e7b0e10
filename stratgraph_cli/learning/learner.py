"""Learning a strategy graph from demonstrations (§VI): segments → nodes, regions → constraints.

:func:`learn` takes one or more recordings of the same task and returns a
:class:`LearnResult` whose ``graph`` is a linear StrategyGraph ``s -> n1 -> … -> t``:

1. Each recording is resampled (:mod:`~stratgraph_cli.learning.signals`) and segmented
   into nodes (:mod:`~stratgraph_cli.learning.segment`); the nodes of several
   recordings are matched (:mod:`~stratgraph_cli.learning.align`).
2. For every arc (the samples between two node times, of every recording) and every
   node (the samples of its still interval) candidate constrained objects are fitted
   with the smallest region of each Table I type over frames (eq. 2,
   :mod:`~stratgraph_cli.learning.fitting`); the smallest wins:

   - ``X.q`` of every object (the axis direction, in the world: gravity matters) — a Cone;
   - positions ``X.r`` and ``X.<frame>.r`` (frames that carry a knowledge-base region,
     e.g. ``bottle.opening``) relative to another object Y: a named region of Y
     (``cup.opening``) when it encloses every sample (symbolic binding, §VI end), else a
     learned region ``at Y.frame * Pose(...)`` in the frame of Y nearest to the point,
     if the point stays within ``proximity`` of it. World-frame positions only with
     ``world_positions``;
   - ``X.v`` (with ``velocities``), forces ``F.f``, joint values ``G.theta``.

   A manipulator rigidly holding an object (relative pose constant over the whole
   recording) gives no candidates of its own: the object's constraints say it.
3. A candidate is kept if it is informative: its volume is at most ``keep_ratio`` of
   the reference volume — the whole sphere of directions for ``X.q``, and for every
   other candidate the region fitted to the same value over the whole recording(s).
4. Arc intervals span the observed durations widened by ``time_margin``.
"""

from __future__ import annotations

import math
from collections.abc import Callable

from stratgraph_cli.errors import InputError
from stratgraph_cli.formats.mcap_reader import Recording
from stratgraph_cli.kb import KnowledgeBase
from stratgraph_cli.learning.align import match_nodes
from stratgraph_cli.learning.audit import audit, missing_subjects
from stratgraph_cli.learning.candidates import Candidates
from stratgraph_cli.learning.options import LearnOptions
from stratgraph_cli.learning.result import Learned, LearnResult
from stratgraph_cli.learning.rounding import TIME_STEP, round_outward
from stratgraph_cli.learning.segment import segment, subject_activity
from stratgraph_cli.learning.structure import Piece
from stratgraph_cli.model.graph import Arc, Node, NodeKind, Parameter, StrategyGraph

__all__ = ["LearnOptions", "LearnResult", "Learned", "learn"]


def _strategy_name(recordings: list[Recording]) -> str:
    stem = recordings[0].path.stem
    words = [w for w in "".join(c if c.isalnum() else " " for c in stem).split() if not w.isdigit()]
    name = "".join(w[:1].upper() + w[1:] for w in words) or "Learned"
    return name if name[0].isalpha() else "Learned" + name


def learn(recordings: list[Recording], kb: KnowledgeBase, name: str | None = None,
          options: LearnOptions = LearnOptions(),
          progress: Callable[[str, int, int], None] | None = None) -> LearnResult:
    """Learn one linear strategy graph from demonstrations of the same task (module docstring).

    ``progress(what, done, total)`` is called before each node and arc is fitted.
    """
    if not recordings:
        raise InputError("learn: no demonstrations given")
    problems = {k: audit(r) for k, r in enumerate(recordings)}
    for k, missing in missing_subjects(recordings).items():
        problems[k] = problems[k] + missing
    skipped = [p for k in sorted(problems) for p in problems[k]]
    usable = [r for k, r in enumerate(recordings) if not problems[k]]
    if not usable:
        raise InputError("learn: no usable demonstration: " + "; ".join(str(p) for p in skipped))
    recordings = usable
    learner = Candidates(recordings, kb, options)
    if not learner.subjects:
        raise InputError(f"{recordings[0].path}: no tracked subject is a knowledge-base object "
                         f"({', '.join(sorted(kb.types))}) or a manipulator (H1, G1, F1, ...)")
    segs = [segment(sig, options.segmentation, learner.free) for sig in learner.signals]
    activities = [subject_activity(sig, options.segmentation) for sig in learner.signals]
    matched, notes = match_nodes(segs, activities)
    count = len(matched[0])
    names = ["s"] + [f"n{i}" for i in range(1, count - 1)] + ["t"]
    graph = StrategyGraph(name or _strategy_name(recordings))
    sp, fo = options.segmentation, options.fit
    method = (f"penalised change points (PELT, penalty {sp.penalty:g} × log n, {sp.rate:g} Hz features)"
              if sp.method == "changepoint" else
              f"thresholds (still below {sp.still_speed * 1000:g} mm/s, moving above {sp.move_speed * 1000:g} mm/s)")
    settings = [f"segmentation: {method}; still: every subject below {sp.still_speed * 1000:g} mm/s "
                f"(activity = speed + {sp.lever:g} m/rad × angular speed, smoothed σ {sp.smoothing * 1000:g} ms), "
                f"pauses ≥ {sp.min_pause * 1000:g} ms, motions ≥ {sp.min_segment * 1000:g} ms, "
                f"force changes ≥ {sp.force_jump:g} N",
                f"regions: {fo.method} over frames, base margins {fo.margin * 1000:g} mm (world frame "
                f"{options.world_margin * 1000:g} mm), {math.degrees(fo.angle_margin):g}°, {fo.force_margin:g} N, "
                f"each + {options.factor(len(recordings)):.2f} × the spread between demonstrations at the same phase"
                f"{' (the 95 % prediction factor for ' + str(len(recordings)) + ')' if options.spread_factor is None else ''}"
                f"; keep if volume ≤ "
                f"{options.keep_ratio:g} × reference; relative positions within {options.proximity * 1000:g} mm"]
    left_out = sorted({str(p.path) for p in skipped})
    result = LearnResult(graph, [], segs, matched, notes=settings + learner.notes + notes, skipped=skipped,
                         time_margin=options.time_margin)
    if left_out:
        result.notes.append(f"left out {len(left_out)} demonstration(s) with problems: {', '.join(left_out)}")
    used: set[str] = set()

    total = 2 * count - 1

    def keep(piece: Piece) -> tuple:
        if progress is not None:
            progress(f"fitting {piece.where}", len(graph.nodes) + len(graph.arcs), total)
        cands = learner.candidates(piece)
        result.candidates.extend(cands)
        kept = tuple(c.constraint for c in cands if c.kept)
        for c in kept:
            used.update(s for s in (c.obj.subject, c.region.frame.subject) if s in learner.types)
        return kept

    for i, node_name in enumerate(names):
        kind = NodeKind.START if i == 0 else NodeKind.TARGET if i == count - 1 else NodeKind.INNER
        parts = [(obs, sig.window(nodes[i].lo, nodes[i].hi)) for obs, sig, nodes
                 in zip(learner.observers, learner.signals, matched)]
        graph.nodes[node_name] = Node(node_name, kind, None, keep(Piece(node_name, parts)))
    for i in range(count - 1):
        label = f"{names[i]} -> {names[i + 1]}"
        parts = [(obs, sig.window(nodes[i].time, nodes[i + 1].time)) for obs, sig, nodes
                 in zip(learner.observers, learner.signals, matched)]
        durations = [nodes[i + 1].time - nodes[i].time for nodes in matched]
        lo = round_outward(max(0.0, min(durations) * (1.0 - options.time_margin)), TIME_STEP, False)
        hi = round_outward(max(durations) * (1.0 + options.time_margin), TIME_STEP, True)
        graph.arcs.append(Arc(names[i], names[i + 1], ((lo, hi),), keep(Piece(label, parts))))
    graph.parameters = tuple(Parameter(s, learner.types[s].name) for s in learner.types if s in used)
    result.uses = [p.type_name for p in graph.parameters]
    return result
