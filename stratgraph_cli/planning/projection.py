"""Projection of a configuration onto the manifold of a set of domain constraints.

Regions are volumes, so the "manifold" is the set where every constraint's signed
distance is ≤ 0. Two methods:

* ``newton`` (default): damped Newton–Raphson on the violated distances with the
  Jacobian pseudo-inverse, Δq = −Jᵀ(JJᵀ + λI)⁻¹ e, e_k = d_k + margin_k for the rows
  with e_k > 0 (each constraint aims ``margin`` inside its region), clipped to joint
  limits.
* ``rgd``: Stilman's randomized gradient descent (IROS 2007): random perturbations of
  shrinking size, accepted when they reduce the summed violation.

Both return None when the constraints cannot be met within the iteration budget.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from stratgraph_cli.planning.evaluation import ConstraintEvaluator
from stratgraph_cli.planning.kinematics import Kinematics

#: Newton iterations before giving up.
NEWTON_ITERATIONS = 40
#: Damping λ of the pseudo-inverse.
DAMPING = 1e-6
#: Largest joint step per Newton iteration (rad or m, max norm).
MAX_STEP = 0.3
#: Newton steps after which a configuration within every region's tolerance is accepted
#: although it is not yet ``margin`` inside (the first step of a projection lands close
#: to the margin already; further steps cost a Jacobian each, about two per projection).
ACCEPT_AFTER = 1
#: A projection asked to give up when it stalls does so from iteration STALL_FROM on when
#: its summed error is above STALL_FACTOR times its value STALL_WINDOW iterations before.
STALL_FROM, STALL_WINDOW, STALL_FACTOR = 10, 5, 0.9


class Reach(NamedTuple):
    """How far (s, in the weighted max norm) a projection may stray from where an extension
    starts: ``origin`` (active joints, within the limits), ``weights`` (s/rad: 1/velocity),
    ``limit`` (s), ``heaviest`` = max(weights), and ``start``, an upper bound of the
    projected configuration's own distance from ``origin`` (None: computed)."""

    origin: np.ndarray
    weights: np.ndarray
    limit: float
    heaviest: float
    start: float | None = None


class Projector:
    """Projects active joint vectors onto sets of evaluators; counts what it did."""

    def __init__(self, kin: Kinematics, lower: np.ndarray, upper: np.ndarray, method: str = "newton",
                 rng: np.random.Generator | None = None) -> None:
        if method not in ("newton", "rgd"):
            raise ValueError(f"unknown projection method {method!r} (newton or rgd)")
        self.kin = kin
        self.lower = lower
        self.upper = upper
        self.method = method
        self.rng = rng if rng is not None else np.random.default_rng(0)
        self.calls = 0
        self.iterations = 0

    def project(self, q: np.ndarray, evaluators: tuple[ConstraintEvaluator, ...],
                within: Reach | None = None, iterations: int = NEWTON_ITERATIONS,
                stall: bool = False) -> np.ndarray | None:
        """A configuration near ``q`` satisfying every evaluator, or None.

        ``within`` (a :class:`Reach`) gives up (None) as soon as a Newton iterate
        is farther than its ``limit`` from its ``origin`` in the weighted max norm
        (max_k |q_k − origin_k| · weights_k; with weights 1/velocity, s): an extension
        whose projection runs that far is rejected anyway, so it need not converge.
        ``iterations`` bounds the Newton iterations (not RGD's); ``stall`` gives up
        (None) once the summed error stops falling (:data:`STALL_FACTOR`). On success the
        kinematics are left updated at the returned configuration.
        """
        self.calls += 1
        if not evaluators:
            self.kin.update(q)
            return q
        if self.method == "rgd":
            return self._rgd(q, evaluators)
        return self._newton(q, evaluators, within, iterations, stall)

    def _newton(self, q: np.ndarray, evaluators, within=None, iterations: int = NEWTON_ITERATIONS,
                stall: bool = False) -> np.ndarray | None:
        kin = self.kin
        lower, upper = self.lower, self.upper
        q = np.minimum(np.maximum(q, lower), upper)
        # an upper bound of the iterate's weighted distance from ``within``'s origin: the
        # clipped start's, plus each step's max norm times the largest weight (clipping to
        # the limits, which hold the origin, only shortens it); the exact distance is
        # computed only when the bound exceeds the reach
        reach, bound, heaviest = math.inf, 0.0, 0.0
        history: list[float] = []  # the summed error per iteration (with ``stall``)
        if within is not None:
            reach, heaviest = within.limit, within.heaviest
            bound = within.start if within.start is not None else _weighted_distance(q, within)
        for it in range(iterations):
            if it and bound > reach:
                bound = _weighted_distance(q, within)
                if bound > reach:
                    return None
            self.iterations += 1
            kin.update(q, jacobians=True)
            rows = []
            errors = []
            inside = True
            for e in evaluators:
                d, row = e.distance_and_row(kin)
                if d > e.tolerance:
                    inside = False
                err = d + e.margin
                if err > 1e-9:
                    rows.append(row)
                    errors.append(err)
            if inside and (not errors or it >= ACCEPT_AFTER):
                return q
            if stall:
                history.append(sum(errors))
                if it >= STALL_FROM and history[-1] > STALL_FACTOR * history[-1 - STALL_WINDOW]:
                    return None
            if len(rows) == 1:  # the common case: one violated constraint, a scalar Gram "matrix"
                row = rows[0]
                step = row * (errors[0] / (float(row @ row) + DAMPING))
            elif len(rows) == 2:  # two: the 2×2 system in closed form
                r0, r1 = rows
                a, b, c = float(r0 @ r0) + DAMPING, float(r0 @ r1), float(r1 @ r1) + DAMPING
                det = a * c - b * b
                if not det > 0.0:
                    return None
                e0, e1 = errors
                step = r0 * ((c * e0 - b * e1) / det) + r1 * ((a * e1 - b * e0) / det)
            else:
                jac = np.array(rows)
                gram = jac @ jac.T
                gram.flat[:: len(errors) + 1] += DAMPING
                try:
                    step = jac.T @ np.linalg.solve(gram, np.array(errors))
                except np.linalg.LinAlgError:
                    return None
            values = step.tolist()
            biggest = max(map(abs, values))
            if not math.isfinite(sum(values)) or (biggest < 1e-12 and not inside):
                return None
            if biggest > MAX_STEP:
                step *= MAX_STEP / biggest
                biggest = MAX_STEP
            bound += biggest * heaviest
            q = np.minimum(np.maximum(q - step, lower), upper)
        return None

    def violation(self, q: np.ndarray, evaluators) -> float:
        """Summed distance outside the regions (each beyond its tolerance) at ``q``."""
        self.kin.update(q)
        total = 0.0
        for e in evaluators:
            d = e.distance(self.kin)
            if d > e.tolerance:
                total += d
        return total

    def _rgd(self, q: np.ndarray, evaluators, iterations: int = 400, scale: float = 0.1) -> np.ndarray | None:
        q = np.clip(q, self.lower, self.upper)
        best = self.violation(q, evaluators)
        failures = 0
        for _ in range(iterations):
            self.iterations += 1
            if best == 0.0:
                self.kin.update(q)
                return q
            candidate = np.clip(q + self.rng.uniform(-scale, scale, q.shape), self.lower, self.upper)
            value = self.violation(candidate, evaluators)
            if value < best:
                q, best, failures = candidate, value, 0
            else:
                failures += 1
                if failures > 20:
                    scale *= 0.5
                    failures = 0
                    if scale < 1e-5:
                        break
        return None


def _weighted_distance(q: np.ndarray, within: Reach) -> float:
    """max_k |q_k − origin_k| · weights_k of ``within``'s origin and weights (s)."""
    return max(map(abs, ((q - within.origin) * within.weights).tolist()))
