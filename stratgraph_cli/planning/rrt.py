"""TDCSP-RRT (§VII, Figs. 4–8): a bidirectional constrained RRT with temporal restrictions.

Every tree node holds a configuration (active joints), a time (s; for the backward tree
seconds *before* the target, on the inverted TDCSP) and the restrictions of all TDCSP
variables consistent with its path from the root. One iteration (RRT-Connect, §VIII):

1. ``RandomConfiguration`` (Fig. 5): a uniform sample, or — with probability
   ``constrained_sample`` — ``ConstrainedSample`` from the regions of the next time point
   of a random tree node (IK for a position and an orientation of one manipulator).
2. ``NearestNeighbor`` in a time metric (joint distance over velocity limits).
3. ``ConstrainedExtend``: a step towards the sample; ``NextTime`` advances the time by
   the motion's duration at the velocity limits times a random slow-down; the step is
   projected onto the constraints of ``Constraints(q)`` (Fig. 6); the new state and the
   motion to it are collision checked; Remove-Inconsistent-Values (Fig. 7/8) prunes the
   restrictions with every arc whose constraints fail at the new state; a node whose
   restrictions empty is dropped, and so is a node later than its tree's far end may be
   (the target's latest time for the forward tree, the start's for the backward one:
   with no restriction emptied, such a node would otherwise stay and wander on, useless
   to every path — on a piece with a window most of a tree was such nodes). A goal root
   in collision is pushed out of it (:mod:`~stratgraph_cli.planning.separation`); one
   that even a straight motion cannot reach from the start in time is not kept.
4. CONNECT: the other tree extends towards the new node until it reaches it or is
   trapped; two trees that meet form a path, accepted when the goal test (full
   consistency, :mod:`stratgraph_cli.planning.consistency`) finds node times for it.

The forward tree also tests the goal alone when its new node may be the target.
``baseline=True`` gives the plain bidirectional RRT of Table II: no constraints in the
extension, restrictions ignored, the goal test applied to the joined path only.
"""

from __future__ import annotations

import time as wallclock

import numpy as np

from stratgraph_cli.model.tdcsp import TDCSP
from stratgraph_cli.planning.consistency import assign_node_times
from stratgraph_cli.planning.evaluation import ConstraintSet
from stratgraph_cli.planning.projection import Projector, Reach
from stratgraph_cli.planning.sampling import ConstrainedSampler
from stratgraph_cli.planning.separation import Separator
from stratgraph_cli.planning.space import PlanningSpace
from stratgraph_cli.planning.options import Options
from stratgraph_cli.planning.timeline import Timeline
from stratgraph_cli.planning.tree import KEPT_COLLISIONS, Node, Statistics, Tree
from stratgraph_cli.planning.velocity import SLACK, SpeedLimit, speed_limits
from stratgraph_cli.temporal.problem import TemporalProblem

ADVANCED, REACHED, TRAPPED = "advanced", "reached", "trapped"


class TDCSPRRT:
    """One planning problem: a TDCSP from a start state (see the module documentation)."""

    def __init__(self, tdcsp: TDCSP, space: PlanningSpace, rng: np.random.Generator,
                 options: Options | None = None, baseline: bool = False) -> None:
        self.tdcsp = tdcsp
        self.space = space
        self.rng = rng
        self.options = options or Options()
        self.baseline = baseline
        self.problem = TemporalProblem.from_tdcsp(tdcsp)
        self.sets: dict[int, ConstraintSet] = space.compile_arcs(tdcsp)
        #: speed bounds per arc; an arc with one but no configuration constraint is a
        #: constrained arc with an empty set, so the timeline says when it is active
        self.limits: dict[int, tuple[SpeedLimit, ...]] = speed_limits(tdcsp, space)
        for k in self.limits:
            self.sets.setdefault(k, ConstraintSet(k, ()))
        self.arcs = sorted(self.sets)
        self.bit = {k: 1 << i for i, k in enumerate(self.arcs)}
        self.all_bits = (1 << len(self.arcs)) - 1
        self.forward_timeline = Timeline(tdcsp, self.arcs, inverted=False, problem=self.problem)
        self.backward_timeline = Timeline(tdcsp, self.arcs, inverted=True, problem=self.problem)
        self.projector = Projector(space.kin, space.lower, space.upper, self.options.projection, rng)
        self.sampler = ConstrainedSampler(space, self.projector, rng, self.options)
        self.separator = Separator(space, self.projector) if self.options.goal_separation else None
        self.weights = space.inverse_velocity
        self._heaviest = max(self.weights.tolist())
        self._evaluators_of: dict[tuple[int, ...], tuple] = {}
        self.stats = Statistics()
        by_index = {a.index: a for a in tdcsp.arcs}
        self.into_target = [k for k in self.arcs if by_index[k].target == tdcsp.target]

    # ---- the temporal side of a node ---------------------------------------------------
    def _evaluators(self, arcs: list[int]):
        """The evaluators of the constraint sets of ``arcs`` (kept per arc list)."""
        key = tuple(arcs)
        found = self._evaluators_of.get(key)
        if found is None:
            found = self._evaluators_of[key] = tuple(e for k in arcs for e in self.sets[k].evaluators)
        return found

    def _seen_bits(self, candidates: list[int], projected: list[int] = ()) -> tuple[list[int], int]:
        """(invalid arcs among candidates, bitmask of valid ones) at the current kinematics;
        the arcs ``projected`` onto are valid by construction."""
        kin = self.space.kin
        invalid, bits = [], 0
        for k in candidates:
            if k in projected or self.sets[k].satisfied(kin):
                bits |= self.bit[k]
            else:
                invalid.append(k)
        return invalid, bits

    def _root(self, tree: Tree, q: np.ndarray, t: float, pin: dict[str, float]) -> int | None:
        """Add a root at ``q`` and time ``t``; None if its restrictions are empty."""
        timeline = tree.timeline
        restrictions = timeline.initial(pin)
        if restrictions is None:
            return None
        self.space.kin.update(q)
        invalid, bits = self._seen_bits(timeline.candidates(restrictions, t))
        if not self.baseline:
            restrictions = timeline.restrict(restrictions, t, invalid)
            if restrictions is None:
                for k in invalid:
                    self.stats.emptied[k] += 1
                return None
        return tree.add(Node(q.copy(), t, restrictions, -1, bits))

    # ---- Fig. 5: RandomConfiguration / ConstrainedSample ----------------------------
    def random_configuration(self, tree: Tree) -> np.ndarray:
        if self.baseline or self.rng.random() >= self.options.constrained_sample or not self.arcs:
            return self.space.random_configuration(self.rng)
        node = tree.nodes[int(self.rng.integers(len(tree)))]
        t = node.time + self.options.step_time * self.rng.uniform(0.5, self.options.slowdown)
        arcs = tree.timeline.constraints(node.restrictions, t, self.rng)
        evaluators = self._evaluators(arcs)
        if not evaluators:
            return self.space.random_configuration(self.rng)
        return self.sampler.sample(evaluators)

    # ---- ConstrainedExtend -----------------------------------------------------------
    def extend(self, tree: Tree, index: int, target: np.ndarray) -> tuple[str, int]:
        """One ConstrainedExtend step of ``tree`` from node ``index`` towards ``target``."""
        space, opts, stats = self.space, self.options, self.stats
        stats.extensions += 1
        node = tree.nodes[index]
        full = space.motion_time(node.q, target)
        if full <= 1e-9:
            return REACHED, index
        reached = full <= opts.step_time
        q_step = target if reached else node.q + (target - node.q) * (opts.step_time / full)
        dt = max(min(full, opts.step_time), opts.min_dt) * (1.0 + (opts.slowdown - 1.0) * self.rng.random())
        t_new = node.time + dt
        timeline = tree.timeline
        if self.baseline:
            arcs: list[int] = []
        else:
            arcs = timeline.constraints(node.restrictions, t_new, self.rng)
        # q_step's weighted distance from node.q is at most ``full`` or the step (a hair
        # over, for rounding): Newton's reach test starts from that bound
        within = Reach(node.q, self.weights, 2.0 * opts.step_time, self._heaviest,
                       full if reached else opts.step_time * (1.0 + 1e-9))
        q_new = self.projector.project(q_step, self._evaluators(arcs), within)
        if q_new is None and any(k in timeline.instant for k in arcs):
            # arriving at a split node here is out of reach: stay on the arcs before it
            stats.projection_failed[tuple(arcs)] += 1
            arcs = timeline.constraints(node.restrictions, t_new, self.rng, instants=False)
            q_new = self.projector.project(q_step, self._evaluators(arcs), within)
        if q_new is None:
            stats.projection_failed[tuple(arcs)] += 1
            return TRAPPED, index
        motion = space.motion_time(node.q, q_new)
        if motion > 2.0 * opts.step_time or motion < 1e-6:
            return TRAPPED, index
        # timed SLACK slower than the joint limits allow, as speed bounds are: the output's
        # samples between two nodes are projected onto C(t) again and may lie off the line
        least = motion * SLACK
        for k in arcs:  # speed bounds of the active arcs take more time (kin ends at q_new)
            for limit in self.limits.get(k, ()):
                least = max(least, limit.shortest_time(space.kin, node.q, q_new))
        t_new = node.time + max(dt, least)
        if not self.baseline and t_new > self._latest(tree, node.restrictions):
            stats.late += 1
            return TRAPPED, index
        hit = q_new if space.in_collision(q_new) else self._motion_collision(node.q, q_new)
        if hit is not None:
            stats.collisions += 1
            if len(stats.collided) < KEPT_COLLISIONS:
                stats.collided.append(hit)
            return TRAPPED, index
        if self.baseline:
            restrictions = None
            _, bits = self._seen_bits(self.arcs)
        else:
            invalid, bits = self._seen_bits(timeline.candidates(node.restrictions, t_new), arcs)
            restrictions = timeline.restrict(node.restrictions, t_new, invalid, before=node.time)
            if restrictions is None:
                for k in invalid:
                    stats.emptied[k] += 1
                return TRAPPED, index
        if len(tree) >= opts.max_nodes:
            return TRAPPED, index
        new = tree.add(Node(q_new, t_new, restrictions, index, node.seen | bits))
        stats.grown_at = stats.iterations
        close = reached and space.motion_time(q_new, target) < 1e-3
        return (REACHED if close else ADVANCED), new

    def _latest(self, tree: Tree, restrictions) -> float:
        """The latest time a node of ``tree`` may have: its far end's (the target's for the
        forward tree, the start's in the backward tree's inverted time) latest time."""
        far = self.tdcsp.start if tree.backward else self.tdcsp.target
        return tree.timeline.value(restrictions, far).hi

    def _motion_collision(self, a: np.ndarray, b: np.ndarray) -> np.ndarray | None:
        """The first configuration of the straight motion a → b, at joint steps of
        ``edge_resolution`` (rad; the ends are not checked), that collides; None if none."""
        delta = b - a
        steps = int(max(map(abs, delta.tolist())) / self.options.edge_resolution)
        in_collision = self.space.in_collision
        for i in range(1, steps + 1):
            q = a + delta * (i / (steps + 1))
            if in_collision(q):
                return q
        return None

    # ---- goal tests ------------------------------------------------------------------
    def path_validity(self, configs: np.ndarray) -> dict[int, np.ndarray]:
        """For each constrained arc, whether its constraints hold at each configuration."""
        kin = self.space.kin
        valid = {k: np.zeros(len(configs), dtype=bool) for k in self.arcs}
        for i, q in enumerate(configs):
            kin.update(q)
            for k in self.arcs:
                valid[k][i] = self.sets[k].satisfied(kin)
        return valid

    def goal_test(self, times: np.ndarray, configs: np.ndarray) -> dict[str, float] | None:
        """Node times making the timed path consistent, or None."""
        self.stats.goal_tests += 1
        return assign_node_times(self.tdcsp, self.problem, times, self.path_validity(configs))

    def _forward_goal(self, tree: Tree, index: int):
        node = tree.nodes[index]
        if node.seen != self.all_bits:
            return None
        if node.restrictions is not None and node.time not in tree.timeline.value(node.restrictions, self.tdcsp.target):
            return None
        kin = self.space.kin
        kin.update(node.q)
        if not all(self.sets[k].satisfied(kin) for k in self.into_target):
            return None
        ids = tree.branch(index)
        if tree.discarded(ids):
            return None
        times = np.array([tree.nodes[i].time for i in ids])
        configs = np.array([tree.nodes[i].q for i in ids])
        self.path_edges = [(tree, i) for i in ids[1:]]
        assignment = self.goal_test(times, configs)
        return None if assignment is None else (times, configs, assignment)

    def _join(self, forward: Tree, f: int, backward: Tree, b: int):
        """The path through forward node ``f`` and backward node ``b`` (same configuration)."""
        self.stats.joins += 1
        fn, bn = forward.nodes[f], backward.nodes[b]
        if (fn.seen | bn.seen) != self.all_bits:
            return None
        horizon = fn.time + bn.time
        if not self.baseline:
            for v in self.tdcsp.variables:
                ahead = forward.timeline.value(fn.restrictions, v)
                behind = backward.timeline.value(bn.restrictions, v).mirror().shift(horizon)
                if not ahead.intersection(behind).intervals:
                    return None
        ids_f = forward.branch(f)
        to_b = backward.branch(b)
        from_b = to_b[::-1]
        ids_b = from_b[1:]  # b itself coincides with f
        if forward.discarded(ids_f) or backward.discarded(to_b):
            return None
        # the node whose edge to its parent is each segment of the path
        self.path_edges = [(forward, i) for i in ids_f[1:]] + [(backward, i) for i in from_b[:-1]]
        times = [forward.nodes[i].time for i in ids_f] + [horizon - backward.nodes[i].time for i in ids_b]
        configs = [forward.nodes[i].q for i in ids_f] + [backward.nodes[i].q for i in ids_b]
        times_a, configs_a = np.array(times), np.array(configs)
        assignment = self.goal_test(times_a, configs_a)
        return None if assignment is None else (times_a, configs_a, assignment)

    # ---- the search ------------------------------------------------------------------
    def sample_goal_root(self, tree: Tree) -> None:
        """Add a goal configuration (a root of the backward tree) if one can be found."""
        pin = {self.tdcsp.target: 0.0}
        restrictions = tree.timeline.initial(pin)
        if restrictions is None:
            return
        arcs = tree.timeline.constraints(restrictions, 0.0, self.rng)
        evaluators = self._evaluators(arcs)
        forward, stats, opts = self.trees[0], self.stats, self.options
        base = None
        if forward.nodes and self.rng.random() < opts.goal_near_tree:
            base = forward.nodes[int(self.rng.integers(len(forward)))].q
        q = self.sampler.sample(evaluators, base, project=False) if evaluators else self.space.random_configuration(self.rng)
        stats.goal_samples += 1
        for _ in range(opts.goal_retries + 1):
            projected = self.projector.project(q, evaluators, stall=opts.goal_stall)
            if projected is None:
                return
            stats.goal_projected += 1
            root = projected
            if self.space.in_collision(projected):
                stats.goal_in_collision += 1
                if len(stats.goal_collided) < KEPT_COLLISIONS:
                    stats.goal_collided.append(projected)
                root = None if self.separator is None else self.separator.separate(projected, evaluators)
                stats.goal_separated += root is not None
            if root is not None:
                start = forward.nodes[0] if forward.nodes else None
                if start is None or self.space.motion_time(start.q, root) <= self._latest(tree, restrictions):
                    self._root(tree, root, 0.0, pin)
                else:
                    stats.late_roots += 1  # not even a straight motion gets there in time
                return
            # in collision: try again near it (the constrained set is often a thin shell)
            q = projected + self.rng.normal(0.0, opts.goal_jitter, projected.shape)

    def solve(self, q_start: np.ndarray, t_start: float, deadline: float, goal_q: np.ndarray | None = None,
              progress=None, max_iterations: int | None = None):
        """(times, configs, node times) of a consistent path from ``q_start`` at ``t_start``,
        or None when ``deadline`` (a ``time.monotonic()`` value) passes or after
        ``max_iterations`` iterations (of this search, resumed or not)."""
        forward = Tree(self.forward_timeline, self.space.kin.dof, self.weights, backward=False)
        backward = Tree(self.backward_timeline, self.space.kin.dof, self.weights, backward=True)
        self.trees = (forward, backward)
        self._goal_q, self._max_iterations = goal_q, max_iterations
        self._turn = (forward, backward)
        self.path_edges: list[tuple[Tree, int]] = []
        if self._root(forward, q_start, t_start, {self.tdcsp.start: t_start}) is None:
            return None
        found = None if self.baseline else self._forward_goal(forward, 0)
        if found is not None:
            return found
        if goal_q is not None:
            self._root(backward, goal_q, 0.0, {self.tdcsp.target: 0.0})
        else:
            self.sample_goal_root(backward)
        return self.resume(deadline, progress)

    def discard_edge(self, segment: int) -> bool:
        """Drop the tree edge that is segment ``segment`` (waypoint k → k + 1) of the path
        last returned, so a resumed search does not return that path again; False when
        there is no such edge (the path was the start alone)."""
        if not 0 <= segment < len(self.path_edges):
            return False
        tree, index = self.path_edges[segment]
        tree.discard(index)
        return True

    def resume(self, deadline: float, progress=None, more: int | None = None):
        """Go on searching (after :meth:`solve`, or after a returned path was refused and
        one of its edges discarded) for at most ``more`` iterations; as :meth:`solve`."""
        opts, stats = self.options, self.stats
        forward, backward = self.trees
        tree_a, tree_b = self._turn
        max_iterations = self._max_iterations
        if more is not None:
            max_iterations = stats.iterations + more if max_iterations is None else min(max_iterations,
                                                                                         stats.iterations + more)
        while wallclock.monotonic() < deadline and (max_iterations is None or stats.iterations < max_iterations):
            stats.iterations += 1
            if progress is not None and stats.iterations % 25 == 0:
                progress(self)
            if (len(backward.roots) < opts.goal_roots + stats.iterations // opts.root_every and self._goal_q is None
                    and (not backward.roots or self.rng.random() < opts.new_root)):
                self.sample_goal_root(backward)
            if not tree_a.nodes:
                tree_a, tree_b = tree_b, tree_a
                continue
            q_rand = self.random_configuration(tree_a)
            status, new = self.extend(tree_a, tree_a.nearest(q_rand), q_rand)
            found = None
            if status != TRAPPED:
                if tree_a is forward and not self.baseline:
                    found = self._forward_goal(forward, new)
                if found is None:
                    found = self._connect(tree_b, tree_a, new)
            tree_a, tree_b = tree_b, tree_a
            if found is not None:
                self._turn = (tree_a, tree_b)
                return found
        return None

    def _connect(self, tree: Tree, other: Tree, index: int):
        """CONNECT: extend ``tree`` towards node ``index`` of ``other`` until reached or trapped."""
        if not tree.nodes:
            return None
        target = other.nodes[index].q
        current = tree.nearest(target)
        while True:
            status, current = self.extend(tree, current, target)
            if status == TRAPPED:
                return None
            if tree is self.trees[0] and not self.baseline:
                found = self._forward_goal(tree, current)
                if found is not None:
                    return found
            if status == REACHED:
                if tree.backward:
                    return self._join(other, index, tree, current)
                return self._join(tree, current, other, index)
