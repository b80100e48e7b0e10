"""After the search: shortcutting, time parameterisation and sampling at a fixed step.

Each keeps the order of the node times: between two consecutive node times the set of
active constraints C(t) (eq. 3) is fixed, so a shortcut inside such a *phase* is
projected onto that one set, and a phase may get shorter but keeps its C(t).

* ``shortcut``: random pairs of waypoints within one phase are joined by a straight joint-space segment whose intermediate
  points are projected onto the phase's constraints; accepted when every point is
  valid, collision-free and the motion is faster and fits the phase's time at the
  velocity limits.
* ``compress``: the node times move as early as the temporal constraints allow, each
  phase keeping at least its motions' time at a share of the velocity limits
  (:mod:`~stratgraph_cli.planning.node_times`); ``timing`` compresses, then re-times.
* ``retime``: inside each phase the waypoint times are redistributed in proportion to
  each motion's minimum time at the joint velocity limits and the phase's velocity
  constraints (:mod:`~stratgraph_cli.planning.velocity`), so no joint exceeds its
  limit and no constrained point its speed bound; the phase's duration is unchanged,
  and a phase that cannot fit is reported (None).
* ``sample``: positions at a fixed step (s) plus every node time, linearly
  interpolated; an interpolated point that leaves C(t) is projected back onto it.
* ``NodePassing.through`` (:mod:`~stratgraph_cli.planning.passing`): samples either side
  of a node instant that velocity constraints are active at, so the path has one velocity there.
* ``repaired``: a sampled path checked at the judge's resolution
  (:mod:`~stratgraph_cli.planning.path_check`), a straight motion between two samples
  that bows off its constraints bisected at projected midpoints.
* ``candidates``: the sampled path shortcut and compressed, compressed only, and as the
  search timed it, each ``repaired``: the first valid one is used, so a step that fails
  leaves the less processed path.
"""

from __future__ import annotations

import math
import time as wallclock

import numpy as np

from stratgraph_cli.planning.node_times import active_arcs, distinct_times, earliest_node_times
from stratgraph_cli.planning.passing import NodePassing
from stratgraph_cli.planning.path_check import COLLISION, PathCheck, straight_runs
from stratgraph_cli.planning.projection import Projector
from stratgraph_cli.planning.space import PlanningSpace
from stratgraph_cli.planning.velocity import SLACK, SpeedLimit
from stratgraph_cli.temporal.problem import TemporalProblem

#: Output sampling step (s).
SAMPLE_STEP = 0.02
#: Least gain (s of motion at the velocity limits) for which a shortcut is taken.
IMPROVEMENT = 1e-6
#: Shortest phase (s) a compression leaves between two node times it keeps apart.
SHORTEST_PHASE = 0.01
#: Re-checks of a sampled path after mending a motion that left its constraints.
REPAIRS = 20
#: Halvings of one such motion (at most 2**BISECTIONS pieces).
BISECTIONS = 5


class PathTools:
    """Post-processing of one timed path for a planning space and its compiled arcs."""

    def __init__(self, space: PlanningSpace, sets, arc_ends: dict[int, tuple[str, str]], projector: Projector,
                 speed_limits: dict[int, tuple[SpeedLimit, ...]] | None = None, check: PathCheck | None = None,
                 passing: NodePassing | None = None) -> None:
        self.space = space
        self.passing = passing
        self.sets = sets
        self.arc_ends = arc_ends
        self.projector = projector
        self.speed_limits = speed_limits or {}
        self.check = check if check is not None else PathCheck(space)

    def active(self, assignment: dict[str, float], t: float, tol: float = 1e-9) -> list[int]:
        """C(t) for the assignment: arcs with x_from ≤ t ≤ x_to."""
        return active_arcs(self.arc_ends, assignment, t, tol)

    def _evaluators(self, arcs):
        return tuple(e for k in arcs if k in self.sets for e in self.sets[k].evaluators)

    def _limits(self, assignment: dict[str, float], t: float) -> tuple[SpeedLimit, ...]:
        if not self.speed_limits:
            return ()
        return tuple(limit for k in self.active(assignment, t) for limit in self.speed_limits.get(k, ()))

    def motion_time(self, a: np.ndarray, b: np.ndarray, limits: tuple[SpeedLimit, ...] = (),
                    slack: float = SLACK) -> float:
        """Shortest time (s) of the motion from ``a`` to ``b`` at the joint velocity limits
        and the speed ``limits`` (those timed ``slack`` times slower than their bound)."""
        need = self.space.motion_time(a, b)
        for limit in limits:
            need = max(need, limit.shortest_time(self.space.kin, a, b, slack))
        return need

    def _valid(self, q: np.ndarray, evaluators) -> bool:
        kin = self.space.kin
        kin.update(q)
        return all(e.distance(kin) <= e.tolerance for e in evaluators)

    def phases(self, times: np.ndarray, assignment: dict[str, float]) -> list[tuple[int, int]]:
        """Index ranges [i, j] of waypoints between consecutive node times (inclusive)."""
        marks = sorted(set(assignment.values()))
        cuts = {0, len(times) - 1}
        for m in marks:
            k = int(np.argmin(np.abs(times - m)))
            cuts.add(k)
            if times[k] > m and k > 0:
                cuts.add(k - 1)
            elif times[k] < m and k + 1 < len(times):
                cuts.add(k + 1)
        cuts = sorted(cuts)
        return [(a, b) for a, b in zip(cuts, cuts[1:]) if b > a]

    def shortcut(self, times: np.ndarray, configs: np.ndarray, assignment: dict[str, float],
                 rng: np.random.Generator, attempts: int = 60, patience: int = 5, resolution: float = 0.08,
                 deadline: float | None = None):
        """Shortened path (times, configs) with the same node times; see the module doc.

        Random pairs of waypoints within a phase, at most ``attempts`` in all, stopping
        after ``patience`` failures in a row or when ``time.monotonic()`` passes ``deadline``.
        """
        times = list(times)
        configs = list(configs)
        failures = 0
        for _ in range(attempts):
            phases = [(a, b) for a, b in self.phases(np.array(times), assignment) if b - a >= 2]
            if not phases or failures >= patience or (deadline is not None and wallclock.monotonic() > deadline):
                break
            a, b = phases[int(rng.integers(len(phases)))]
            i = int(rng.integers(a, b - 1))
            j = int(rng.integers(i + 2, b + 1))
            joined = self._join(times, configs, assignment, i, j, resolution)
            if joined is None:
                failures += 1
            else:
                (times, configs), failures = joined, 0
        return np.array(times), np.array(configs)

    def _join(self, times: list, configs: list, assignment: dict[str, float], i: int, j: int,
              resolution: float) -> tuple[list, list] | None:
        """The path with waypoints i..j (one phase) replaced by a straight segment projected
        onto the phase's constraints, or None when that segment is invalid, collides or is
        not faster at the velocity limits."""
        space = self.space
        t_mid = 0.5 * (times[i] + times[j])
        evaluators = self._evaluators(self.active(assignment, t_mid))
        limits = self._limits(assignment, t_mid)
        qa, qb = configs[i], configs[j]
        old = sum(self.motion_time(p, r, limits) for p, r in zip(configs[i:j], configs[i + 1:j + 1]))
        # the straight motion's time at the joint limits bounds the segment's from below
        # (a norm: the projected chain is no shorter), so most hopeless pairs end here
        if self.space.motion_time(qa, qb) >= min(old - IMPROVEMENT, times[j] - times[i]):
            return None
        steps = max(1, int(np.abs(qb - qa).max() / resolution))
        points = []
        for s in range(1, steps):
            q = qa + (qb - qa) * (s / steps)
            if not self._valid(q, evaluators):
                q = self.projector.project(q, evaluators)
                if q is None:
                    return None
            if space.in_collision(q):
                return None
            points.append(q)
        chain = [qa, *points, qb]
        need = sum(self.motion_time(p, r, limits) for p, r in zip(chain, chain[1:]))
        if need > times[j] - times[i] or need >= old - IMPROVEMENT:
            return None
        if any(self._edge_collides(p, r) for p, r in zip(chain, chain[1:])):
            return None
        new_times = list(np.linspace(times[i], times[j], len(chain)))
        return times[:i] + new_times + times[j + 1:], configs[:i] + chain + configs[j + 1:]

    def _edge_collides(self, a: np.ndarray, b: np.ndarray, resolution: float = 0.04) -> bool:
        """A collision on the motion a → b at joint steps of ``resolution`` (rad): the
        search's own check; the sampled result is checked finely by :meth:`candidates`."""
        steps = int(np.max(np.abs(b - a)) / resolution)
        return any(self.space.in_collision(a + (b - a) * (s / (steps + 1))) for s in range(1, steps + 1))

    def compress(self, times: np.ndarray, configs: np.ndarray, assignment: dict[str, float],
                 problem: TemporalProblem, start: str, share: float) -> tuple[np.ndarray, dict[str, float]] | None:
        """(waypoint times, node times) with every node time as early as ``problem``
        allows (:func:`~stratgraph_cli.planning.node_times.earliest_node_times`), each
        phase lasting at least its motions' time at ``share`` of the velocity limits (and
        speed bounds), never longer than now; waypoint times follow their phase linearly.
        None when nothing can move."""
        marks = distinct_times(assignment)
        if len(marks) < 2 or len(times) < 2:
            return None
        motions = [self.motion_time(configs[k], configs[k + 1], self._limits(assignment, 0.5 * (times[k] + times[k + 1])))
                   for k in range(len(times) - 1)]
        needed = np.diff(np.interp(marks, times, np.concatenate(([0.0], np.cumsum(motions)))))
        least = [float(min(gap, max(need / share, SHORTEST_PHASE))) for gap, need in zip(np.diff(marks), needed)]
        earliest = earliest_node_times(problem, assignment, least, start)
        if earliest is None:
            return None
        before = np.array(marks)
        moved = before.copy()
        for name, t in assignment.items():
            moved[int(np.argmin(np.abs(before - t)))] = earliest[name]
        if np.allclose(moved, before, rtol=0.0, atol=1e-9):
            return None
        return np.interp(times, before, moved), earliest

    def timing(self, times: np.ndarray, configs: np.ndarray, assignment: dict[str, float],
               problem: TemporalProblem, start: str, share: float) -> tuple[np.ndarray | None, dict[str, float]]:
        """(waypoint times, node times) of the path: :meth:`compress`-ed (``share`` > 0)
        and :meth:`retime`-d, or, when that cannot be re-timed, the search's node times
        re-timed; waypoint times None when neither fits the velocity limits."""
        compressed = self.compress(times, configs, assignment, problem, start, share) if share > 0.0 else None
        if compressed is not None:
            retimed = self.retime(compressed[0], configs, compressed[1])
            if retimed is not None:
                return retimed, compressed[1]
        return self.retime(times, configs, assignment), assignment

    def retime(self, times: np.ndarray, configs: np.ndarray, assignment: dict[str, float]) -> np.ndarray | None:
        """Waypoint times redistributed within each phase by minimum motion times, so that
        every motion between consecutive waypoints is within the velocity limits (and,
        the output being linear between samples, every instant in between); None when a
        phase's motions need more time than the node times leave it."""
        out = times.copy()
        for a, b in self.phases(times, assignment):
            limits = self._limits(assignment, 0.5 * (times[a] + times[b]))
            need = np.array([self.motion_time(configs[k], configs[k + 1], limits) for k in range(a, b)])
            span = times[b] - times[a]
            total = float(need.sum())
            if total > span * (1.0 + 1e-9) + 1e-12:
                return None
            if total <= 0.0:
                continue
            out[a + 1:b + 1] = times[a] + span * np.cumsum(need) / total
            out[b] = times[b]
        return out

    def sample(self, times: np.ndarray, configs: np.ndarray, assignment: dict[str, float],
               step: float = SAMPLE_STEP) -> tuple[np.ndarray, np.ndarray, list[float]]:
        """(sample times, configurations, times of the faulty samples).

        Samples are every waypoint, every ``step`` seconds and every node time. A sample is
        faulty when it leaves C(t) and cannot be projected back, or when the motion from
        the previous sample exceeds the velocity limits. Collisions, at the samples and
        between them, and constraints between samples are checked by :meth:`candidates`
        (:class:`~stratgraph_cli.planning.path_check.PathCheck`).
        """
        t0, t1 = float(times[0]), float(times[-1])
        grid = np.arange(t0, t1, step) if t1 > t0 else np.array([t0])
        stamps = np.unique(np.concatenate((grid, times, [v for v in assignment.values() if t0 <= v <= t1])))
        stamps = stamps[np.concatenate(([True], np.diff(stamps) > 1e-9))]  # times equal up to rounding once
        out = np.empty((len(stamps), configs.shape[1]))
        faulty: list[float] = []
        for n, t in enumerate(stamps):
            k = int(np.clip(np.searchsorted(times, t, side="right") - 1, 0, len(times) - 2)) if len(times) > 1 else 0
            if len(times) == 1:
                q = configs[0].copy()
            else:
                span = times[k + 1] - times[k]
                w = 0.0 if span <= 0 else min(1.0, max(0.0, (t - times[k]) / span))
                q = configs[k] + (configs[k + 1] - configs[k]) * w
            evaluators = self._evaluators(self.active(assignment, float(t)))
            ok = True
            if evaluators and not self._valid(q, evaluators):
                fixed = self.projector.project(q, evaluators)
                if fixed is not None:
                    q = fixed
                else:
                    ok = False
            if n > 0:
                limits = self._limits(assignment, 0.5 * float(stamps[n - 1] + t))
                if self.motion_time(out[n - 1], q, limits, slack=1.0) > (t - stamps[n - 1]) * (1.0 + 1e-6) + 1e-9:
                    ok = False  # a (projected) sample moves faster than the velocity limits allow
            if not ok:
                faulty.append(float(t))
            out[n] = q
        return stamps, out, faulty

    def repaired(self, stamps: np.ndarray, samples: np.ndarray, nodes: dict[str, float], deadline: float | None
                 ) -> tuple[np.ndarray, np.ndarray, tuple[str, float] | None]:
        """(sample times, samples, the first fault or None) of a sampled path after
        :class:`~stratgraph_cli.planning.path_check.PathCheck`: where a straight motion
        between two samples leaves its constraints (it bows off a thin region as the
        kinematics curve; the samples lie on it), the motion is bisected (:meth:`_bisected`)
        and the path checked again from there on, at most :data:`REPAIRS` times."""
        def evaluators_at(t: float) -> tuple:
            return self._evaluators(self.active(nodes, t))

        found = self.check.path_fault(stamps, samples, evaluators_at, deadline)
        first = 0  # the samples before passed the check
        for _ in range(REPAIRS):
            if found is None:
                break
            ends, active = straight_runs(stamps[first:], samples[first:], evaluators_at)
            ends = [first + k for k in ends]
            run = int(np.clip(np.searchsorted(stamps[ends], found[1], side="right") - 1, 0, len(active) - 1))
            first, last = ends[run], ends[run + 1]
            times, configs = [], []
            for k in range(first, last):
                inner = self._bisected(float(stamps[k]), samples[k], float(stamps[k + 1]), samples[k + 1],
                                       active[run], self._limits(nodes, 0.5 * float(stamps[k] + stamps[k + 1])),
                                       BISECTIONS)
                if inner is None:  # a collision, or a motion that bisecting does not mend
                    return stamps, samples, found
                times += [float(stamps[k]), *(t for t, _ in inner)]
                configs += [samples[k], *(q for _, q in inner)]
            if len(times) == last - first:  # nothing inserted: the fault is at a sample, not between two
                return stamps, samples, found
            stamps = np.concatenate((stamps[:first], times, stamps[last:]))
            samples = np.concatenate((samples[:first], configs, samples[last:]))
            found = self.check.path_fault(stamps[first:], samples[first:], evaluators_at, deadline)
        return stamps, samples, found

    def _bisected(self, ta: float, qa: np.ndarray, tb: float, qb: np.ndarray, evaluators, limits,
                  depth: int) -> list[tuple[float, np.ndarray]] | None:
        """Samples (time s, configuration) to put strictly between (ta, qa) and (tb, qb) so
        that every motion between them passes the check under ``evaluators``: none when
        the motion does; else its midpoint projected onto them, timed so that both halves
        keep to the velocity limits (and ``limits``), and the halves bisected in turn, at
        most ``depth`` times. None when a collision is in the way (a projected midpoint is
        no detour), a projection fails or the halves are too fast."""
        fault = self.check.segment_fault(qa, qb, evaluators)
        if fault is None:
            return []
        if depth == 0 or fault == COLLISION:
            return None
        middle = self.projector.project(0.5 * (qa + qb), evaluators)
        if middle is None or self.space.in_collision(middle):
            return None
        first = self.motion_time(qa, middle, limits, slack=1.0)
        second = self.motion_time(middle, qb, limits, slack=1.0)
        if first + second > (tb - ta) * (1.0 + 1e-6):
            return None
        tm = ta + (tb - ta) * (first / (first + second) if first + second > 0.0 else 0.5)
        before = self._bisected(ta, qa, tm, middle, evaluators, limits, depth - 1)
        after = None if before is None else self._bisected(tm, middle, tb, qb, evaluators, limits, depth - 1)
        return None if after is None else before + [(tm, middle)] + after

    def candidates(self, times: np.ndarray, configs: np.ndarray, assignment: dict[str, float],
                   problem: TemporalProblem, start: str, share: float, rng: np.random.Generator,
                   deadline: float | None = None):
        """Sampled versions of a searched path, most processed first: shortcut and
        compressed, compressed only, the search's own node times (each re-timed and
        sampled). Yields (sample times, configurations, node times, fault, segment):
        ``fault`` is None for a path whose samples and the segments between them pass
        :class:`~stratgraph_cli.planning.path_check.PathCheck` (after :meth:`repaired`:
        a motion that left its constraints between samples is bisected), else why not; for the
        last, unshortened candidate ``segment`` is the waypoint k of the searched path
        whose motion to waypoint k + 1 holds the fault (else None). A step that fails
        leaves the less processed path, so processing never turns a valid path into an
        invalid one. Past ``deadline`` (``time.monotonic()``) the shortcut stops and the
        check raises :class:`~stratgraph_cli.planning.path_check.CheckTimeout`."""
        short_times, short_configs = self.shortcut(times, configs, assignment, rng, deadline=deadline)
        shortened = len(short_times) != len(times) or not np.array_equal(short_configs, configs)
        tried = [(short_times, short_configs, share)] if shortened else []
        tried += [(times, configs, share)] if share > 0.0 else []
        tried.append((times, configs, 0.0))
        for n, (path_times, path_configs, path_share) in enumerate(tried):
            last = n == len(tried) - 1
            retimed, nodes = self.timing(path_times, path_configs, assignment, problem, start, path_share)
            if retimed is None:
                yield None, None, nodes, "the path does not fit its phases at the velocity limits", None
                continue
            stamps, samples, faulty = self.sample(retimed, path_configs, nodes)
            if faulty:  # projected samples can lie off the straight motions they were cut from:
                again = self.retime(stamps, samples, nodes)  # time the samples as they lie
                if again is not None:
                    stamps, samples, faulty = self.sample(again, samples, nodes, step=math.inf)
            if faulty:
                found = (f"{len(faulty)} samples off their constraints or too fast (the first at {faulty[0]:.3f} s)",
                         faulty[0])
            else:
                if self.passing is not None:  # one velocity at each node instant (planning/passing.py)
                    stamps, samples = self.passing.through(stamps, samples, nodes)
                stamps, samples, found = self.repaired(stamps, samples, nodes, deadline)
            if found is None:
                yield stamps, samples, nodes, None, None
                continue
            fault, when = found
            segment = int(np.clip(np.searchsorted(retimed, when, side="right") - 1, 0, len(retimed) - 2))
            yield stamps, samples, nodes, fault, segment if last and len(retimed) > 1 else None
