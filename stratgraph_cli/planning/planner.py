"""``plan``: a TDCSP, a robot and a scene → a :class:`~stratgraph_cli.io.trajectory.Trajectory`.

A strategy graph with cut nodes is planned piece by piece (§VII end, §VIII): each
piece (a TDCSP of :func:`planning_pieces`) starts where and when the previous one
ended; a graph without cut nodes is one piece. Each piece is searched by
:class:`~stratgraph_cli.planning.rrt.TDCSPRRT`, then shortcut, re-timed and sampled
(:mod:`stratgraph_cli.planning.postprocess`). For each conditional arc a branch is
planned from the arc's target onwards, starting from the configuration at the arc's
source on the nominal path. All randomness comes from one ``numpy.random.Generator``
seeded with ``seed``; only the timeout depends on wall time.
"""

from __future__ import annotations

import dataclasses
import time as wallclock
from collections import Counter
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from stratgraph_cli.errors import PlanningFailed
from stratgraph_cli.io.scene import Scene
from stratgraph_cli.io.trajectory import Branch, PlannerInfo, TimedPath, Trajectory
from stratgraph_cli.model.graph import NodeKind, StrategyGraph
from stratgraph_cli.model.tdcsp import SPLIT_SUFFIX, TDCSP
from stratgraph_cli.planning.postprocess import PathTools
from stratgraph_cli.planning.rrt import Options, TDCSPRRT
from stratgraph_cli.planning.space import PlanningSpace
from stratgraph_cli.robot.model import Robot

PLANNERS = ("tdcsp-rrt", "rrt")


def planning_pieces(graph: StrategyGraph) -> list[TDCSP]:
    """The TDCSPs of the pieces of an expanded graph, cut at its subgoals, in order.

    A subgoal is a cut node with node constraints (§VII end: "nodes representing
    subgoals"); the pieces of :func:`~stratgraph_cli.model.linearise.linearise` that
    meet at a cut node without constraints are planned together, since such a node
    does not fix where one piece must end (D1–D3 have none and are planned whole).
    """
    from stratgraph_cli.model.linearise import linearise
    from stratgraph_cli.model.lower import lower

    merged: list[StrategyGraph] = []
    for piece in linearise(graph):
        previous = merged[-1] if merged else None
        if previous is not None and not graph.nodes[previous.target].constraints:
            merged[-1] = _join_pieces(previous, piece)
        else:
            merged.append(piece)
    for k in range(len(merged) - 1):
        merged[k] = _with_boundary(merged[k], merged[k + 1])
    return [lower(piece) for piece in merged]


def _with_boundary(piece: StrategyGraph, following: StrategyGraph) -> StrategyGraph:
    """``piece`` whose target also carries the constraints of the arcs leaving it in the
    following piece: they hold from the boundary's time on, so at it too (eq. 3)."""
    boundary = piece.target
    leaving = tuple(c for a in following.arcs if a.source == boundary for c in a.constraints)
    node = piece.nodes[boundary]
    extra = tuple(c for c in leaving if c not in node.constraints)
    if not extra:
        return piece
    nodes = dict(piece.nodes)
    nodes[boundary] = dataclasses.replace(node, constraints=node.constraints + extra)
    return dataclasses.replace(piece, nodes=nodes)


def _join_pieces(first: StrategyGraph, second: StrategyGraph) -> StrategyGraph:
    """Two consecutive pieces as one: the shared boundary becomes an inner node."""
    nodes = dict(first.nodes)
    boundary = first.target
    nodes[boundary] = dataclasses.replace(first.nodes[boundary], kind=NodeKind.INNER)
    for name, node in second.nodes.items():
        if name != boundary:
            nodes[name] = node
    return StrategyGraph(name=first.name, parameters=first.parameters, nodes=nodes,
                         arcs=[*first.arcs, *second.arcs],
                         conditional_arcs=[*first.conditional_arcs, *second.conditional_arcs], span=first.span)


@dataclass
class PieceResult:
    """A planned piece: waypoint times (s), configurations (active joints), node times."""

    tdcsp: TDCSP
    times: np.ndarray
    configs: np.ndarray
    assignment: dict[str, float]
    iterations: int
    tree_sizes: tuple[int, int]


def _reason(search: TDCSPRRT) -> str:
    """Why a search did not finish: the arcs whose constraints failed most often."""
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
        parts.append(f"{stats.collisions} extensions collided")
    if not search.trees[1].roots:
        target = search.tdcsp.target
        parts.append(f"no collision-free configuration satisfying the constraints at `{target}` was found")
    if stats.goal_tests:
        parts.append(f"{stats.goal_tests} candidate paths were temporally inconsistent")
    return "; ".join(parts) or "no extension succeeded"


def _per_arc(by_set: Counter) -> Counter:
    """Projection failures per single arc from failures per arc set."""
    out: Counter = Counter()
    for arcs, n in by_set.items():
        for k in arcs:
            out[k] += n
    return out


def _plan_piece(piece: TDCSP, space: PlanningSpace, q: np.ndarray, t: float, rng: np.random.Generator,
                deadline: float, options: Options, baseline: bool, progress) -> PieceResult:
    search = TDCSPRRT(piece, space, rng, options, baseline=baseline)
    found = search.solve(q, t, deadline, progress=progress)
    if found is None:
        if search.trees[0].nodes:
            why = _reason(search)
        else:
            why = _root_reason(search, q, t)
        raise PlanningFailed(f"no trajectory for {piece.strategy} ({piece.start} -> {piece.target}) "
                             f"within the timeout: {why}", reason=why)
    times, configs, assignment = found
    return PieceResult(piece, times, configs, assignment, search.stats.iterations,
                       (len(search.trees[0]), len(search.trees[1])))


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


def plan(tdcsp: TDCSP, robot: Robot, scene: Scene, seed: int = 0, timeout: float = 60.0,
         planner: str = "tdcsp-rrt", pieces: list[TDCSP] | None = None, options: Options | None = None,
         progress: Callable | None = None, warn: Callable[[str], None] | None = None) -> Trajectory:
    """Plan ``tdcsp`` (or its linearised ``pieces``) for ``robot`` in ``scene``.

    ``timeout`` bounds the wall time (s) of the whole plan, branches included.
    ``progress(search)`` is called every few iterations; ``warn(message)`` for problems
    that do not fail the plan (a branch that could not be planned). Raises
    :class:`PlanningFailed` with the reason when no trajectory is found in time.
    """
    if planner not in PLANNERS:
        raise ValueError(f"unknown planner {planner!r} (expected {', '.join(PLANNERS)})")
    started = wallclock.monotonic()
    deadline = started + timeout
    rng = np.random.default_rng(seed)
    options = options or Options()
    pieces = pieces or [tdcsp]
    extra = [c for cond in tdcsp.conditions for c in cond.condition]
    space = PlanningSpace(tdcsp, robot, scene, extra=[c for c in extra if c.obj.quantity.value in ("r", "q", "theta")])
    baseline = planner == "rrt"
    q, t = space.start.copy(), 0.0
    results: list[PieceResult] = []
    for piece in pieces:
        result = _plan_piece(piece, space, q, t, rng, deadline, options, baseline, progress)
        results.append(result)
        q, t = result.configs[-1].copy(), float(result.times[-1])
    times, configs, node_times, unrepaired = _assemble(results, space, rng)
    branches = []
    for cond in tdcsp.conditions:
        branch = _plan_branch(cond, pieces, node_times, times, configs, space, rng, deadline, options, baseline)
        if isinstance(branch, str):
            if warn is not None:
                warn(branch)
        else:
            branches.append(branch)
    if unrepaired and warn is not None:
        warn(f"{unrepaired} output samples could not be projected back onto their constraints")
    info = PlannerInfo(planner, seed, wallclock.monotonic() - started, sum(r.iterations for r in results),
                       (sum(r.tree_sizes[0] for r in results), sum(r.tree_sizes[1] for r in results)))
    return Trajectory(robot.name, tdcsp.strategy, robot.joint_names, times, _full(space, configs),
                      node_times, info, branches, str(scene.path))


def _full(space: PlanningSpace, configs: np.ndarray) -> np.ndarray:
    out = np.tile(space.start_full, (len(configs), 1))
    out[:, space.active_q] = configs
    return out


def _node_names(assignment: dict[str, float]) -> dict[str, float]:
    """Strategy node times from variable times (a split node's exit variable dropped)."""
    return {v: t for v, t in assignment.items() if not v.endswith(SPLIT_SUFFIX)}


def _assemble(results: list[PieceResult], space: PlanningSpace, rng: np.random.Generator):
    """Post-process every piece and join them into one sampled path."""
    from stratgraph_cli.planning.projection import Projector

    projector = Projector(space.kin, space.lower, space.upper)
    all_times, all_configs, node_times, unrepaired = [], [], {}, 0
    for n, result in enumerate(results):
        sets = space.compile_arcs(result.tdcsp)
        ends = {a.index: (a.source, a.target) for a in result.tdcsp.arcs}
        tools = PathTools(space, sets, {k: ends[k] for k in sets}, projector)
        times, configs = tools.shortcut(result.times, result.configs, result.assignment, rng)
        times = tools.retime(times, configs, result.assignment)
        stamps, samples, bad = tools.sample(times, configs, result.assignment)
        unrepaired += bad
        if n > 0:
            stamps, samples = stamps[1:], samples[1:]
        all_times.append(stamps)
        all_configs.append(samples)
        node_times.update(_node_names(result.assignment))
    return np.concatenate(all_times), np.concatenate(all_configs), node_times, unrepaired


def _plan_branch(cond, pieces: list[TDCSP], node_times: dict[str, float], times: np.ndarray, configs: np.ndarray,
                 space: PlanningSpace, rng, deadline: float, options: Options, baseline: bool):
    """The branch of a conditional arc, or a warning text when it cannot be planned."""
    source = cond.source[: -len(SPLIT_SUFFIX)] if cond.source.endswith(SPLIT_SUFFIX) else cond.source
    label = f"conditional arc {source} -> {cond.target}"
    start = next((k for k, p in enumerate(pieces) if p.start == cond.target), None)
    if start is None or source not in node_times:
        return f"{label}: its target is not a piece boundary of the plan; branch not planned"
    t = node_times[source]
    k = int(np.argmin(np.abs(times - t)))
    q = configs[k].copy()
    results = []
    try:
        for piece in pieces[start:]:
            result = _plan_piece(piece, space, q, t, rng, deadline, options, baseline, None)
            results.append(result)
            q, t = result.configs[-1].copy(), float(result.times[-1])
    except PlanningFailed as exc:
        return f"{label}: branch not planned: {exc}"
    b_times, b_configs, b_nodes, _ = _assemble(results, space, rng)
    return Branch(source, cond.target, cond.priority, tuple(str(c) for c in cond.condition),
                  TimedPath(b_times, _full(space, b_configs), b_nodes))
