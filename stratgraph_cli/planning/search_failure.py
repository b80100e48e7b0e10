"""Why a piece's search found nothing, in words and as a failure kind.

:func:`search_failed` builds the :class:`~stratgraph_cli.planning.protocol.SearchFailed`
a piece raises: the arcs whose constraints failed most often, the extensions and goal
samples that collided (and, for the failure a plan ends with, with what), the paths the
check refused, and the :data:`~stratgraph_cli.planning.protocol.FAILURES` kind.
"""

from __future__ import annotations

from collections import Counter

import numpy as np

from stratgraph_cli.model.tdcsp import SPLIT_SUFFIX, TDCSP
from stratgraph_cli.planning.protocol import SearchFailed
from stratgraph_cli.planning.rrt import TDCSPRRT


def _reason(search: TDCSPRRT, world=None) -> str:
    """Why a search did not finish: the arcs whose constraints failed most often; given
    the collision ``world`` it searched in, also what its kept colliding configurations
    collide with (a pass over every pair for each: only for the failure shown)."""
    stats = search.stats
    labels = {a.index: a.label or f"{a.source} -> {a.target}" for a in search.tdcsp.arcs}
    parts = []
    if stats.emptied:
        k, n = stats.emptied.most_common(1)[0]
        parts.append(f"the restrictions emptied {n} times because the constraints of `{labels[k]}` failed")
    failed = _per_arc(stats.projection_failed)
    if failed:
        k, n = failed.most_common(1)[0]
        parts.append(f"projection onto the constraints of `{labels[k]}` failed {n} times")
    if stats.collisions:
        named = _most_colliding(search, world, stats.collided, " (", ")")
        parts.append(f"{stats.collisions} extensions collided{named}")
    if stats.late or stats.late_roots:
        parts.append(f"{stats.late} extensions and {stats.late_roots} goal configurations were out of reach "
                     f"in the time allowed")
    if not search.trees[1].roots:
        target = search.tdcsp.target.removesuffix(SPLIT_SUFFIX)
        parts.append(f"no collision-free configuration satisfying the constraints at `{target}` was found"
                     f"{_goal_attempts(search, world)}")
    if stats.goal_tests:
        parts.append(f"{stats.goal_tests} candidate paths were temporally inconsistent")
    return "; ".join(parts) or "no extension succeeded"


def _goal_attempts(search: TDCSPRRT, world) -> str:
    """What the goal samples of a search that found no goal ran into, as a clause: how
    many were drawn, projected, in collision, and (given ``world``) the pairs colliding
    most often in the configurations it kept."""
    stats = search.stats
    if not stats.goal_samples:
        return ""
    text = (f" ({stats.goal_samples} goal samples; {stats.goal_projected} projections onto the constraints "
            f"converged, retries near a colliding one included")
    if stats.goal_in_collision:
        named = _most_colliding(search, world, stats.goal_collided, "; ")
        text += f", {stats.goal_in_collision} of them in collision{named}"
    if not stats.goal_projected:
        text += f"; no configuration met together {_goal_constraints(search)}"
    return text + ")"


def _goal_constraints(search: TDCSPRRT, shown: int = 6) -> str:
    """The constraints a goal sample is projected onto (those that may hold at the target
    instant: the target's own and those of the arcs meeting it there), as text."""
    backward = search.backward_timeline
    restrictions = backward.initial({search.tdcsp.target: 0.0})
    if restrictions is None:
        return "the constraints at the target"
    texts = list(dict.fromkeys(f"`{e.constraint}`" for k in backward.candidates(restrictions, 0.0)
                               for e in search.sets[k].evaluators))
    more = f" and {len(texts) - shown} more" if len(texts) > shown else ""
    return ", ".join(texts[:shown]) + more


def _most_colliding(search: TDCSPRRT, world, configs: list, before: str = "", after: str = "") -> str:
    """The two pairs of ``world`` colliding most often in ``configs`` (active joints, the
    first ones a search kept), as "of the first N: a with b in k, ..." between ``before``
    and ``after``; "" without a world."""
    if world is None or not configs:
        return ""
    seen: Counter = Counter()
    for q in configs:
        seen.update(set(world.collisions(search.space.kin.full(q))))
    pairs = ", ".join(f"{a} with {b} in {n}" for (a, b), n in seen.most_common(2))
    return f"{before}of the first {len(configs)}: {pairs}{after}" if pairs else ""


def _kind(search: TDCSPRRT, rejected: int, why: str) -> str:
    """The :data:`~stratgraph_cli.planning.protocol.FAILURES` key of a search that found nothing."""
    forward, backward = search.trees
    if not forward.nodes:
        return "time-window-infeasible" if "temporal restriction" in why else "no-start-projection"
    if not backward.roots:
        return "no-goal-projection"
    if rejected:
        return "path-refuted"
    if search.stats.goal_tests:
        return "time-window-infeasible"
    if search.stats.grown_at < search.stats.iterations // 2:
        return "tree-stalled"
    return "connect-timeout"


def _per_arc(by_set: Counter) -> Counter:
    """Projection failures per single arc from failures per arc set."""
    out: Counter = Counter()
    for arcs, n in by_set.items():
        for k in arcs:
            out[k] += n
    return out


def refused(rejected: int, fault: str | None, refutation: str | None) -> str:
    """Why the paths a piece's search found were not kept."""
    return (f"{rejected} paths found failed the check of their samples ({fault})"
            f"{f' (verify: {refutation})' if refutation else ''}")


def search_failed(piece: TDCSP, search: TDCSPRRT, q: np.ndarray, t: float, rejected: int, last_fault: str | None,
                   last_refutation: str | None, restarts: int, budget: int | None,
                   world=None) -> SearchFailed:
    """The failure of a piece whose search found nothing: ``budget`` is the iterations it
    was allowed when they, not the deadline, ended it (None: the deadline did). Without
    ``world`` (the collision world it searched in) what collided is not named, and the
    failure's ``named`` builds it again, named in the world the piece searched in."""
    why = _reason(search, world) if search.trees[0].nodes else _root_reason(search, q, t)
    if rejected:
        why = f"{refused(rejected, last_fault, last_refutation)}; {why}"
    if restarts:
        why = f"{why} (the last of {restarts + 1} searches, each begun afresh after twice the iterations)"
    kind = _kind(search, rejected, why)
    # a start the piece refuses is refused at once, not for want of time
    within = "" if not search.trees[0].nodes else f" within the {'iteration budget' if budget is not None else 'timeout'}"
    searched_in = search.space.world  # the piece's scene: later pieces may hold other objects
    named = None if world is not None else (
        lambda: search_failed(piece, search, q, t, rejected, last_fault, last_refutation, restarts, budget, searched_in))
    return SearchFailed(f"no trajectory for {piece.strategy} ({piece.start} -> {piece.target}){within}: {why}",
                        why, "iteration-budget" if budget is not None and kind != "no-start-projection" else kind, named)


def _root_reason(search: TDCSPRRT, q: np.ndarray, t: float) -> str:
    """Why the start state itself is inconsistent with the piece."""
    start = search.tdcsp.start
    restrictions = search.forward_timeline.initial({start: t})
    if restrictions is None:
        return f"the temporal restriction of {start} is empty when it is reached at t = {t:.3f} s"
    space = search.space
    space.kin.update(q)
    labels = {a.index: a.label for a in search.tdcsp.arcs}
    failed = [f"`{e.constraint}` ({labels[k]})" for k in search.forward_timeline.candidates(restrictions, t)
              for e in search.sets[k].evaluators if e.distance(space.kin) > e.tolerance]
    if failed:
        return f"the configuration at {start} (t = {t:.3f} s) violates " + ", ".join(failed)
    return f"the state at {start} (t = {t:.3f} s) is inconsistent with the strategy"
