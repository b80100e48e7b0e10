"""``plan``: a TDCSP, a robot and a scene → a :class:`~stratgraph_cli.formats.trajectory.Trajectory`.

A strategy graph with cut nodes is planned piece by piece (§VII end, §VIII): each
piece (a TDCSP of :func:`stratgraph_cli.model.pieces.planning_pieces`) starts where and when the previous one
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
from stratgraph_cli.world.scene import Scene
from stratgraph_cli.formats.trajectory import Branch, PickUp, PlannerInfo, TimedPath, Trajectory
from stratgraph_cli.model.constraints import is_manipulator
from stratgraph_cli.model.graph import NodeKind, StrategyGraph
from stratgraph_cli.model.tdcsp import SPLIT_SUFFIX, TDCSP
from stratgraph_cli.planning.acceptance import Gate
from stratgraph_cli.planning.postprocess import PathTools
from stratgraph_cli.planning.options import Options
from stratgraph_cli.planning.passing import CLEAR, GIVE_WAY, NodePassing
from stratgraph_cli.planning.path_check import CheckTimeout, PathCheck
from stratgraph_cli.planning.protocol import SearchFailed, final_failure
from stratgraph_cli.planning.rrt import TDCSPRRT
from stratgraph_cli.planning.search_failure import refused, search_failed
from stratgraph_cli.planning.space import PICK_UP_REACH, PlanningSpace
from stratgraph_cli.planning.velocity import velocity_constraints
from stratgraph_cli.problem.task import check_planned_size
from stratgraph_cli.world.model import Robot

PLANNERS = ("tdcsp-rrt", "rrt")

@dataclass
class PieceResult:
    """A planned piece: its samples (times in s, active-joint rows), node times, search sizes."""

    tdcsp: TDCSP
    times: np.ndarray
    configs: np.ndarray
    assignment: dict[str, float]
    iterations: int
    tree_sizes: tuple[int, int]


def _plan_piece(piece: TDCSP, space: PlanningSpace, q: np.ndarray, t: float, rng: np.random.Generator,
                deadline: float, options: Options, baseline: bool, progress, gate: Gate | None,
                max_iterations: int | None = None) -> PieceResult:
    """Search one piece from (q, t), then shortcut, re-time and sample it (in the space's
    current scene, so objects picked up later do not change it). Of the processed
    versions of a found path the first that passes the planner's own check
    (:class:`~stratgraph_cli.planning.path_check.PathCheck`) and the ``gate`` is kept; when
    none does, the search goes on without the edge of the searched path at fault (or
    afresh, when only the gate refused it), until the deadline, or until the searches
    took ``max_iterations`` iterations together."""
    iterations, rejected, last_refutation, last_fault = 0, 0, None, None
    check = PathCheck(space)
    ends = {a.index: (a.source, a.target) for a in piece.arcs}
    velocities = velocity_constraints(piece, space)  # one velocity at each node instant they hold at
    passing = NodePassing(space, ends, velocities) if velocities else None
    search = None
    budget = options.restart_iterations  # of a search before it is begun afresh (doubling)
    restarts = 0
    while True:
        if search is None:  # a new search (the first, after a refused path gave no edge to drop, a restart)
            search = TDCSPRRT(piece, space, rng, options, baseline=baseline)
            left = None if max_iterations is None else max_iterations - iterations
            counted = 0
            cap = left if budget is None else budget if left is None else min(left, budget)
            found = search.solve(q, t, deadline, progress=progress, max_iterations=cap)
            # the restart budget ran out (not the backtracking one, nor the time): afresh
            restart = found is None and cap != left and search.stats.iterations >= cap
        else:  # the same trees, for as many iterations as the refused path took; then afresh
            restart = False
            found = search.resume(deadline, progress=progress, more=counted)
            if found is None and wallclock.monotonic() < deadline and (left is None or search.stats.iterations < left):
                iterations += search.stats.iterations - counted
                search = None
                continue
        iterations += search.stats.iterations - counted
        counted = search.stats.iterations
        if restart and wallclock.monotonic() < deadline:
            restarts += 1
            budget *= 2
            search = None
            continue
        if found is None:  # the deadline, or else the iteration budget, ended the search
            spent = None if wallclock.monotonic() >= deadline else left
            raise search_failed(piece, search, q, t, rejected, last_fault, last_refutation, restarts, spent)
        times, configs, assignment = found
        tools = PathTools(space, search.sets, {k: ends[k] for k in search.sets}, search.projector, search.limits,
                          check, passing)
        segment = None
        try:
            for stamps, samples, nodes, fault, segment in tools.candidates(
                    times, configs, assignment, search.problem, piece.start, options.speed_share, rng, deadline):
                if fault is None and gate is not None:
                    fault = gate(piece, space.robot, space.scene, stamps, _full(space, samples), _node_names(nodes))
                    if fault is not None:
                        last_refutation = fault
                if fault is None:
                    return PieceResult(piece, stamps, samples, nodes, iterations,
                                       (len(search.trees[0]), len(search.trees[1])))
                last_fault = fault
        except CheckTimeout as late:
            why = f"a path was found, but the timeout passed while it was checked ({late})"
            if rejected:  # the paths before were refused: that is why the time ran out
                why = f"{refused(rejected, last_fault, last_refutation)}; then {why}"
            raise SearchFailed(f"no trajectory for {piece.strategy} ({piece.start} -> {piece.target}) "
                               f"within the timeout: {why}", why, "path-refuted" if rejected else "check-timeout") from None
        rejected += 1
        # the searched path itself failed the check: drop the edge at fault and go on with
        # the same trees; otherwise (only the gate refuted it) search afresh
        if segment is None or not search.discard_edge(segment):
            search = None


def _leaving(piece: TDCSP) -> set:
    """Constraints of the arcs that leave a piece's start (after its node arc)."""
    exits = {a.target for a in piece.arcs if a.source == piece.start and a.node is not None} | {piece.start}
    return {c for a in piece.arcs if a.source in exits and a.node is None for c in a.constraints}


def _pick_ups(piece: TDCSP, following: TDCSP | None, space: PlanningSpace, q: np.ndarray, t: float) -> list[PickUp]:
    """Objects lying in the scene whose own pose this piece constrains are picked up at
    its start by the manipulator allowed to touch them (the space switches scenes).
    Constraints the piece's end only carries for the following piece do not count."""
    carried = _leaving(following) if following is not None else set()
    out = []
    subjects = dict.fromkeys(c.obj.subject for a in piece.arcs for c in a.constraints
                             if c.obj.quantity.value in ("r", "q") and not is_manipulator(c.obj.subject)
                             and not (a.target == piece.target and a.node is not None and c in carried))
    for subject in subjects:
        holder = space.holder_for_pick_up(subject)
        if holder is None:
            continue
        name = space.bindings.get(subject, subject)
        gap = space.reach(subject, holder, q)
        if gap > PICK_UP_REACH:
            raise SearchFailed(f"{holder} is {gap * 1000:.1f} mm from {name} at {piece.start} (t = {t:.3f} s), "
                               f"where {piece.strategy} picks it up: farther than {PICK_UP_REACH * 1000:g} mm",
                               f"{holder} out of reach of {name} at {piece.start}", "pick-up-out-of-reach")
        scene, grasp = space.pick_up(subject, holder, q)
        space.use_scene(scene)
        out.append(PickUp(name, holder, t, grasp))
    return out


def _plan_pieces(pieces: list[TDCSP], space: PlanningSpace, q: np.ndarray, t: float, rng, deadline: float,
                 options: Options, baseline: bool, progress,
                 gate: Gate | None) -> tuple[list[PieceResult], list[PickUp], list]:
    """Plan pieces one after the other; also the scene each piece started in and the
    number of pick-ups made before it.

    A piece starts where the previous one ended, and that state may leave it no way on (an
    arm posture from which the next motion collides everywhere). So a piece after the
    first that finds nothing within ``options.backtrack_iterations`` sends the planner
    back: the previous piece is planned again, to end in another state — the n-th time
    that piece fails, n pieces back (the posture may have been fixed earlier). A piece
    that picks an object up fails at once when the hand ends the piece before farther
    than :data:`~stratgraph_cli.planning.space.PICK_UP_REACH` from it. When the deadline
    passes, the failure of the furthest piece reached is raised."""
    results: list[PieceResult] = []
    pick_ups: list[PickUp] = []
    scenes: list = []
    starts = [(q, t)]
    furthest: tuple[int, PlanningFailed] | None = None
    failures: Counter = Counter()
    k = 0
    while k < len(pieces):
        piece = pieces[k]
        q, t = starts[k]
        del scenes[k:]
        scenes.append((space.scene, len(pick_ups)))
        try:  # a pick-up out of reach fails the piece at once: the previous one ends elsewhere
            pick_ups += _pick_ups(piece, pieces[k + 1] if k + 1 < len(pieces) else None, space, q, t)
            result = _plan_piece(piece, space, q, t, rng, deadline, options, baseline, progress, gate,
                                 max_iterations=options.backtrack_iterations if k > 0 else None)
        except PlanningFailed as failure:
            if furthest is None or k >= furthest[0]:
                furthest = (k, failure)
            if k == 0 or wallclock.monotonic() >= deadline:
                raise final_failure(furthest[1]) from None
            failures[k] += 1  # back one piece more each time this one fails, in the scene it started in
            k -= min(k, failures[k])
            scene, count = scenes[k]
            space.use_scene(scene)
            del pick_ups[count:], results[k:], starts[k + 1:]
            continue
        results.append(result)
        starts.append((result.configs[-1].copy(), float(result.times[-1])))
        k += 1
    return results, pick_ups, scenes


def plan(tdcsp: TDCSP, robot: Robot, scene: Scene, seed: int = 0, timeout: float = 60.0,
         planner: str = "tdcsp-rrt", pieces: list[TDCSP] | None = None, options: Options | None = None,
         progress: Callable | None = None, warn: Callable[[str], None] | None = None,
         gate: Gate | None = None) -> Trajectory:
    """Plan ``tdcsp`` (or its linearised ``pieces``) for ``robot`` in ``scene``.

    ``timeout`` bounds the wall time (s) of the whole plan, branches included.
    ``gate`` judges every planned piece, branch and the joined path
    (:class:`~stratgraph_cli.planning.acceptance.Gate`; the commands pass verify's);
    a refuted piece is searched again, a refuted joined path has its pieces planned again
    (until the timeout).
    ``progress(search)`` is called every few iterations; ``warn(message)`` for problems
    that do not fail the plan (a branch that could not be planned). Raises
    :class:`PlanningFailed` with the reason when no trajectory is found in time.
    """
    if planner not in PLANNERS:
        raise ValueError(f"unknown planner {planner!r} (expected {', '.join(PLANNERS)})")
    check_planned_size(tdcsp)
    started = wallclock.monotonic()
    deadline = started + timeout
    rng = np.random.default_rng(seed)
    options = options or Options()
    pieces = pieces or [tdcsp]
    extra = [c for cond in tdcsp.conditions for c in cond.condition]
    space = PlanningSpace(tdcsp, robot, scene, extra=[c for c in extra if c.obj.quantity.value in ("r", "q", "theta")])
    baseline = planner == "rrt"
    scene_at_start = space.scene
    refuted = None
    while True:
        try:
            results, pick_ups, scenes = _plan_pieces(pieces, space, space.start.copy(), 0.0, rng, deadline,
                                                     options, baseline, progress, gate)
        except PlanningFailed as exc:
            if refuted is None:
                raise
            raise SearchFailed(f"the planned trajectory of {tdcsp.strategy} was refuted by verify ({refuted}); "
                               f"planned again: {exc}", f"refuted by verify: {refuted}", "path-refuted") from None
        times, configs, node_times = _assemble(results)
        # every piece passed the gate on its own; the joined path must pass too (unless the
        # one piece is the whole strategy in an unchanged scene: then it is the same check)
        judged = len(pieces) == 1 and not pick_ups and dataclasses.replace(pieces[0], strategy=tdcsp.strategy) == tdcsp
        refuted = None if judged or gate is None else gate(tdcsp, robot, scene_at_start, times,
                                                           _full(space, configs), node_times, pick_ups)
        if refuted is None:
            break
        if wallclock.monotonic() >= deadline:  # else the pieces are planned again, from the start
            raise SearchFailed(f"the planned trajectory of {tdcsp.strategy} is refuted by verify: {refuted}",
                               f"refuted by verify: {refuted}", "path-refuted")
        space.use_scene(scene_at_start)
    branches = []
    for cond in tdcsp.conditions:
        branch = _plan_branch(cond, pieces, scenes, pick_ups, node_times, times, configs, space, rng, deadline,
                              options, baseline, gate)
        if isinstance(branch, str):
            if warn is not None:
                warn(branch)
        else:
            branches.append(branch)
    space.use_scene(scene_at_start)
    info = PlannerInfo(planner, seed, wallclock.monotonic() - started, sum(r.iterations for r in results),
                       (sum(r.tree_sizes[0] for r in results), sum(r.tree_sizes[1] for r in results)))
    return Trajectory(robot.name, tdcsp.strategy, robot.joint_names, times, _full(space, configs),
                      node_times, info, branches, str(scene.path), pick_ups)


def _full(space: PlanningSpace, configs: np.ndarray) -> np.ndarray:
    out = np.tile(space.start_full, (len(configs), 1))
    out[:, space.active_q] = configs
    return out


def _node_names(assignment: dict[str, float]) -> dict[str, float]:
    """Strategy node times from variable times (a split node's exit variable dropped)."""
    return {v: t for v, t in assignment.items() if not v.endswith(SPLIT_SUFFIX)}


def _assemble(results: list[PieceResult]) -> tuple[np.ndarray, np.ndarray, dict[str, float]]:
    """The pieces' samples joined into one path (a shared boundary sample kept once). A
    piece that passes its start with one velocity (:mod:`~stratgraph_cli.planning.passing`:
    a sample within CLEAR after it) sets the path's velocity there: the previous piece's
    samples within GIVE_WAY before the boundary give way."""
    times, configs, node_times = [], [], {}
    for n, result in enumerate(results):
        skip = 1 if n > 0 else 0
        if n > 0 and len(result.times) > 1 and result.times[1] - result.times[0] < CLEAR:
            end = times[-1][-1]
            keep = (times[-1] <= end - GIVE_WAY) | (np.arange(len(times[-1])) == len(times[-1]) - 1)
            keep[0] = True
            times[-1], configs[-1] = times[-1][keep], configs[-1][keep]
        times.append(result.times[skip:])
        configs.append(result.configs[skip:])
        node_times.update(_node_names(result.assignment))
    return np.concatenate(times), np.concatenate(configs), node_times


def _bridge(source: str, piece: TDCSP) -> TDCSP:
    """The motion of a branch from the state at ``source`` to the conditional arc's target:
    an unconstrained arc into the target, whose node constraints (§IV-D: evaluated when
    the arc is taken) and the constraints of the arcs leaving it must hold when the branch
    goes on."""
    from stratgraph_cli.model.graph import Arc, Node, UNBOUNDED
    from stratgraph_cli.model.lower import lower

    target = piece.start
    constraints = tuple(c for a in piece.arcs if a.source == target and a.node is not None for c in a.constraints)
    constraints += tuple(c for c in _leaving(piece) if c not in constraints)
    nodes = {source: Node(source, NodeKind.START), target: Node(target, NodeKind.TARGET, constraints=constraints)}
    return lower(StrategyGraph(f"{piece.strategy}.bridge", nodes=nodes, arcs=[Arc(source, target, UNBOUNDED)]))


def _plan_branch(cond, pieces: list[TDCSP], scenes: list, pick_ups: list[PickUp], node_times: dict[str, float],
                 times: np.ndarray, configs: np.ndarray, space: PlanningSpace, rng, deadline: float, options: Options,
                 baseline: bool, gate: Gate | None):
    """The branch of a conditional arc, or a warning text when it cannot be planned; its
    pick-ups are the nominal path's made before the branch's piece and its own."""
    source = cond.source[: -len(SPLIT_SUFFIX)] if cond.source.endswith(SPLIT_SUFFIX) else cond.source
    label = f"conditional arc {source} -> {cond.target}"
    start = next((k for k, p in enumerate(pieces) if p.start == cond.target), None)
    if start is None or source not in node_times:
        return f"{label}: its target is not a subgoal boundary of the plan; branch not planned"
    t = node_times[source]
    q = configs[int(np.argmin(np.abs(times - t)))].copy()
    scene, held = scenes[start]
    space.use_scene(scene)
    try:
        results, own, _ = _plan_pieces([_bridge(source, pieces[start]), *pieces[start:]], space, q, t, rng,
                                       deadline, options, baseline, None, gate)
    except PlanningFailed as exc:
        return f"{label}: branch not planned: {exc}"
    b_times, b_configs, b_nodes = _assemble(results)
    return Branch(source, cond.target, cond.priority, tuple(str(c) for c in cond.condition),
                  TimedPath(b_times, _full(space, b_configs), b_nodes), [*pick_ups[:held], *own])
