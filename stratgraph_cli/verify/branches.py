"""The branches of a planned trajectory (one per conditional arc), verified each on its own.

A branch of the conditional arc ``source -> target`` is judged against the strategy's
meaning of taking that arc: from ``source`` an unconstrained arc into ``target`` (the
target's node constraints hold on arrival), then the part of the graph reachable from
``target`` (:func:`branch_tdcsp`, derived here from the strategy graph). The branch must
leave the nominal path where the nominal path is at the branch's first time (every
joint within :data:`~stratgraph_cli.verify.world_checks.START_TOLERANCE`), and the
pick-ups it lists from before that time must be the nominal path's own (which the
nominal verification checks); its own pick-ups are checked like a trajectory's. Its
times are the nominal path's: node windows count from the nominal path's start.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from stratgraph_cli.errors import InputError
from stratgraph_cli.model.graph import UNBOUNDED, Arc, Node, NodeKind, StrategyGraph
from stratgraph_cli.model.lower import lower
from stratgraph_cli.model.tdcsp import TDCSP
from stratgraph_cli.verify.report import Issue, Report
from stratgraph_cli.verify.sampling import DEFAULT_RESOLUTION
from stratgraph_cli.world.phases import interpolate, robot_columns


def _reach(graph: StrategyGraph, target: str) -> set[str]:
    """The nodes reachable from ``target`` (itself included) by the arcs of ``graph``."""
    reach, frontier = {target}, [target]
    while frontier:
        node = frontier.pop()
        for arc in graph.arcs:
            if arc.source == node and arc.target not in reach:
                reach.add(arc.target)
                frontier.append(arc.target)
    return reach


def leaving_node(graph: StrategyGraph, source: str, target: str) -> str:
    """The start node of the branch of ``source -> target``: ``source``, or, for an arc
    back to an earlier node (a retry, which passes ``source`` again later),
    ``source.branch``."""
    return f"{source}.branch" if source in _reach(graph, target) else source


def branch_tdcsp(graph: StrategyGraph, source: str, target: str) -> TDCSP:
    """The TDCSP of a branch of the conditional arc ``source -> target`` of the expanded
    ``graph`` (see the module documentation)."""
    reach = _reach(graph, target)
    leaving = leaving_node(graph, source, target)
    nodes = {leaving: Node(leaving, NodeKind.START)}
    for name in sorted(reach):
        node = graph.nodes[name]
        nodes[name] = node if node.kind is NodeKind.TARGET else dataclasses.replace(node, kind=NodeKind.INNER)
    arcs = [Arc(leaving, target, UNBOUNDED), *(a for a in graph.arcs if a.source in reach)]
    return lower(StrategyGraph(f"{graph.name}.branch", parameters=graph.parameters, nodes=nodes, arcs=arcs))


def _same(a, b) -> bool:
    return (a.object, a.by) == (b.object, b.by) and abs(a.time - b.time) <= 1e-9 and \
        np.allclose(a.grasp.matrix(), b.grasp.matrix(), atol=1e-9)


def verify_branches(trajectory, graph: StrategyGraph, robot, scene, resolution: float = DEFAULT_RESOLUTION,
                    source: str = "<trajectory>") -> list[tuple[object, Report]]:
    """(branch, report) for every branch of a planned ``trajectory`` of the expanded
    strategy ``graph`` in ``scene``; InputError for a branch of an arc the strategy does
    not have."""
    from stratgraph_cli.formats.trajectory import Trajectory
    from stratgraph_cli.verify.verifier import verify_with

    if not trajectory.branches:
        return []
    conditional = {(c.source, c.target) for c in graph.conditional_arcs}
    columns = robot_columns(robot, trajectory.joint_names, source)
    times = np.asarray(trajectory.times, dtype=float)
    out = []
    for k, branch in enumerate(trajectory.branches):
        if (branch.source, branch.target) not in conditional:
            raise InputError(f"{source}: branches[{k}]: {branch.source} -> {branch.target} is not a conditional "
                             f"arc of {graph.name}")
        path = branch.path
        t0 = float(path.times[0])
        label = f"{source} (branch {branch.source} -> {branch.target})"
        start = np.asarray(scene.start, dtype=float).copy()
        start[columns] = interpolate(times, np.asarray(trajectory.positions, dtype=float), np.array([t0]))[0]
        inherited = [p for p in branch.pick_ups if p.time < t0 - 1e-9]
        claimed = dict(path.node_times)
        leaving = leaving_node(graph, branch.source, branch.target)
        if leaving != branch.source:  # a retry: the branch leaves at its first time
            claimed[leaving] = t0
        as_trajectory = Trajectory(trajectory.robot, f"{graph.name}.branch", trajectory.joint_names, path.times,
                                   path.positions, claimed, trajectory.planner, [], trajectory.scene,
                                   list(branch.pick_ups))
        # on the nominal path's clock: the strategy's windows count from its start, not the branch's
        report = verify_with(as_trajectory, branch_tdcsp(graph, branch.source, branch.target), robot, scene,
                             resolution, label, start, len(inherited), origin=float(times[0]))
        if not times[0] - 1e-9 <= t0 <= times[-1] + 1e-9:
            report.issues.insert(0, Issue("start", f"branch at {t0:.3f} s", t0, t0,
                                          detail=f"the nominal path runs {times[0]:.3f}–{times[-1]:.3f} s"))
        for pick in inherited:
            if not any(_same(pick, own) for own in trajectory.pick_ups):
                report.issues.insert(0, Issue("pick-up", f"{pick.object} by {pick.by} at {pick.time:.3f} s",
                                              pick.time, pick.time,
                                              detail="made before the branch leaves, but not by the nominal path"))
        report.consistent = report.consistent and not report.issues
        out.append((branch, report))
    return out
