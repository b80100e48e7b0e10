"""Witness paths of generated problems (:mod:`stratgraph_cli.bench.generate`): for every
arc, a path from its first to its last configuration that meets the arc's constraints
and is free of collision, built without any planner's search, so that a kept problem is
feasible by construction.

An arc's witness is a *projected walk*: from the arc's start to a random *bend* (a
configuration projected onto the arc's constraints whose hand lies 0.08-0.3 m off the
straight line between the arc's hand positions, so an obstacle across that line can
leave the witness free) and on to the arc's end, in joint steps of at most
:data:`STEP`, each step's target projected onto the constraints (Newton,
:class:`~stratgraph_cli.planning.projection.Projector`). The walk is checked *densely*:
every sample and the midpoint of every step meet the constraints and are free of
collision. The timed witness moves at :data:`SPEED` of the joint velocity limits,
slowed on an arc that would arrive before its time window opens.
"""

from __future__ import annotations

import numpy as np

#: Largest joint step (rad or m, max norm) between consecutive witness samples.
STEP = 0.02
#: Distance (m) of the bend's hand from the straight line between the arc's hands.
BEND = (0.08, 0.3)
BEND_TRIES = 12
#: Share of the joint velocity limits the timed witness moves at.
SPEED = 0.8
#: Most samples of one leg of a walk, in units of the straight leg's step count.
DETOUR = 3


def _leg(projector, evaluators, a: np.ndarray, b: np.ndarray) -> list[np.ndarray] | None:
    """Samples after ``a`` up to ``b`` (both meeting ``evaluators``), at most 2 × STEP
    apart, each projected onto ``evaluators``; None when a projection fails or strays."""
    out: list[np.ndarray] = []
    q = a
    n = int(np.ceil(float(np.abs(b - a).max()) / STEP))
    for _ in range(DETOUR * max(n, 1)):
        left = int(np.ceil(float(np.abs(b - q).max()) / STEP))
        if left <= 1:
            out.append(b.copy())
            return out
        p = projector.project(q + (b - q) / left, evaluators)
        if p is None or float(np.abs(p - q).max()) > 2.0 * STEP:
            return None
        out.append(p)
        q = p
    return None


def dense_fault(space, evaluators, samples: np.ndarray) -> str | None:
    """Why ``samples`` (a walk) is no witness in ``space`` (None: it is): a sample or a
    step's midpoint in collision or outside ``evaluators``."""
    kin = space.kin
    for i in range(len(samples)):
        points = [samples[i]] if i == 0 else [0.5 * (samples[i - 1] + samples[i]), samples[i]]
        for q in points:
            if space.in_collision(q):
                return f"sample {i} in collision"
            kin.update(q)
            for e in evaluators:
                if not e.satisfied(kin):
                    return f"sample {i} outside {e.constraint}"
    return None


def _off_line(p: np.ndarray, a: np.ndarray, b: np.ndarray) -> float:
    ab = b - a
    t = float(np.clip((p - a) @ ab / max(float(ab @ ab), 1e-12), 0.0, 1.0))
    return float(np.linalg.norm(p - (a + t * ab)))


def arc_witness(draw, space, evaluators, a: np.ndarray, b: np.ndarray) -> np.ndarray | None:
    """A witness walk ``a`` → bend → ``b`` on ``evaluators`` (rows: samples, ``a`` first,
    ``b`` last), checked densely in ``space`` (no obstacles yet); None if no bend of
    :data:`BEND_TRIES` gives one."""
    from stratgraph_cli.planning.projection import Projector

    projector = Projector(space.kin, space.lower, space.upper)
    rng = draw.rng
    p_a, p_b = draw.hand(a)[0], draw.hand(b)[0]
    for _ in range(BEND_TRIES):
        seed = np.clip(0.5 * (a + b) + rng.normal(0.0, 0.4, len(a)), space.lower, space.upper)
        bend = projector.project(seed, evaluators)
        if bend is None or space.in_collision(bend):
            continue
        if not BEND[0] <= _off_line(draw.hand(bend)[0], p_a, p_b) <= BEND[1]:
            continue
        first = _leg(projector, evaluators, a, bend)
        second = _leg(projector, evaluators, bend, b) if first is not None else None
        if second is None:
            continue
        samples = np.array([a, *first, *second])
        if dense_fault(space, evaluators, samples) is None:
            return samples
    return None


def timed(space, legs: list[np.ndarray], windows: list[tuple[float, float]]) -> tuple[np.ndarray, np.ndarray, list[int]] | None:
    """(times s, samples, index of each node: start, via..., goal) of the witness made of
    ``legs`` (one walk per arc), moving at :data:`SPEED` of the velocity limits and each
    arc lasting within its window ``(lo, hi)`` s (slowed to last ``lo`` + 10 % of the
    window when faster); None when an arc cannot end before ``hi``."""
    times, samples, nodes = [0.0], [legs[0][0]], [0]
    for leg, (lo, hi) in zip(legs, windows):
        steps = np.array([space.motion_time(leg[i - 1], leg[i]) for i in range(1, len(leg))]) / SPEED
        total = float(steps.sum())
        if total > hi:
            return None
        wanted = max(total, lo + 0.1 * (hi - lo))
        if total > 0:
            steps = steps * (wanted / total)
        clock = times[-1] + np.cumsum(steps)
        times += [float(t) for t in clock]
        samples += list(leg[1:])
        nodes.append(len(samples) - 1)
    return np.array(times), np.array(samples), nodes
