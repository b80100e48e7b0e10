"""The verdict of a verification from its constraint traces (§VII eq. 3).

:func:`judge` searches a consistent node-time assignment on the grid
(:mod:`stratgraph_cli.verify.assignment`; the node times the input claims are tried
first, not trusted) and fills the report: the node times, or the node that cannot be
placed and the constraint failures responsible; what the claimed node times break; the
constraints and conditions that could not be evaluated (which make the verdict
``unverified`` at best); when each conditional arc's condition holds (§IX).
"""

from __future__ import annotations

import numpy as np

from stratgraph_cli.lang.emit import constraint_text
from stratgraph_cli.model.tdcsp import SPLIT_SUFFIX, TDCSP
from stratgraph_cli.temporal.problem import TemporalProblem
from stratgraph_cli.verify.assignment import AssignmentSearch
from stratgraph_cli.verify.report import Issue, Report, amount_text, times_text
from stratgraph_cli.verify.sampling import runs
from stratgraph_cli.verify.values import ConstraintTrace, arc_masks


def node_name(var: str) -> str:
    """The strategy node of a TDCSP variable (a split node's exit variable → the node)."""
    return var[: -len(SPLIT_SUFFIX)] if var.endswith(SPLIT_SUFFIX) else var


def _arc_label(arc) -> str:
    return arc.label or f"{arc.source} -> {arc.target}"


def _source_line(c) -> str | None:
    return f"{c.span.path}:{c.span.line}" if c.span is not None else None


def _failing_spans(trace: ConstraintTrace, grid: np.ndarray, a: int, b: int, label: str,
                   first_only: bool = False) -> list[Issue]:
    """Issues for the samples of [a, b] where ``trace`` fails."""
    d = trace.distance[a:b + 1]
    out = []
    for lo, hi in runs(d > trace.tolerance):
        out.append(Issue("constraint", constraint_text(trace.constraint), float(grid[a + lo]), float(grid[a + hi]),
                         float(d[lo:hi + 1].max()), trace.unit, _source_line(trace.constraint), label))
        if first_only:
            break
    return out


def _indices(grid: np.ndarray, times: dict[str, float]) -> dict[str, int]:
    return {v: int(np.argmin(np.abs(grid - t))) for v, t in times.items()}


def judge(report: Report, tdcsp: TDCSP, grid: np.ndarray, traces: list[ConstraintTrace],
          claimed: dict[str, float] | None, origin: float | None = None) -> dict[str, float] | None:
    """Search node times and fill ``report``: verdict, node times, constraint issues.
    Windows count from ``origin`` (s on the grid's clock; default the first grid time).
    Returns the assignment found (TDCSP variable → s), or None."""
    origin = float(grid[0]) if origin is None else float(origin)
    report.conditions = _conditions(tdcsp, grid, [t for t in traces if t.arc < 0])
    report.unchecked = [f"{constraint_text(t.constraint)} ({_source_line(t.constraint) or 'no source'}): {t.note}"
                        for t in traces if t.distance is None]
    traces = [t for t in traces if t.arc >= 0]
    checked = [t for t in traces if t.distance is not None]
    report.checked_constraints = len(checked)
    claimed_vars = None
    if claimed is not None:
        report.claimed = dict(claimed)
        if all(node_name(v) in claimed for v in tdcsp.variables):
            claimed_vars = {v: claimed[node_name(v)] for v in tdcsp.variables}
    search = AssignmentSearch(tdcsp, grid, arc_masks(tdcsp, traces, len(grid)), claimed_vars, origin=origin)
    result = search.witness() or search.solve()
    if claimed_vars is not None:
        claimed_issues = _claimed_issues(tdcsp, grid, checked, claimed_vars, origin)
        report.claimed_consistent = not claimed_issues
    if result.assignment is not None:
        report.node_times = {node_name(v): t for v, t in result.assignment.items() if not v.endswith(SPLIT_SUFFIX)}
        report.consistent = not report.issues and not report.unchecked
        return result.assignment
    unplaced, found = _explain(result.unplaced, grid, checked)
    core = _temporal_core(tdcsp, float(grid[0] - origin), float(grid[-1] - origin))
    if core:
        unplaced.detail = (f"node {unplaced.what}: no node times of a {grid[-1] - grid[0]:.3f} s path meet the "
                           f"strategy's temporal constraints alone ({'; '.join(core)}), whatever the motion")
        found = []
    report.issues.append(unplaced)
    report.issues += claimed_issues if claimed_vars is not None else found
    report.consistent = False
    return None


def _first_failure(trace: ConstraintTrace, grid: np.ndarray, start: int, label: str) -> Issue | None:
    """The first run of samples from ``start`` on where ``trace`` fails, as an issue."""
    issues = _failing_spans(trace, grid, start, len(grid) - 1, label, first_only=True)
    return issues[0] if issues else None


def _explain(unplaced, grid: np.ndarray, checked: list[ConstraintTrace]) -> tuple[Issue, list[Issue]]:
    """The issue naming the node that could not be placed, and the constraint failures
    responsible: the first failure of the blamed arc's constraints after its source can
    be reached, and, for a node's own constraints or an interval that cannot be met, the
    failure on an arc into the source that cut the source's times short."""
    arc, reach = unplaced.arc, unplaced.source_times
    found: list[Issue] = []
    if arc is None or not reach:
        return Issue("unplaced", node_name(unplaced.node), detail=unplaced.reason), found
    label = _arc_label(arc)
    own = [t for t in checked if t.arc == arc.index]
    start = int(np.searchsorted(grid, reach.lo - 1e-9))
    reason = unplaced.reason
    if not unplaced.temporal and arc.node is not None:
        inside = np.zeros(len(grid), dtype=bool)
        for lo, hi in reach:
            inside |= (grid >= lo - 1e-9) & (grid <= hi + 1e-9)
        never = [t for t in own if not (t.holds(len(grid)) & inside).any()]
        names = ", ".join(constraint_text(t.constraint) for t in never) or "its constraints"
        reason = f"node {arc.node}: {names} holds at none of the times {arc.node} can be reached ({times_text(reach)})"
        for trace in never:
            issue = _first_failure(trace, grid, start, label)
            if issue is not None:
                k = int(np.argmin(np.where(inside, trace.distance, np.inf)))
                closest = Issue(issue.kind, issue.what, amount=float(trace.distance[k]), unit=trace.unit)
                issue.detail = f"closest {amount_text(closest)} outside at {grid[k]:.3f} s"
                found.append(issue)
    elif not unplaced.temporal:
        failures = sorted((i for i in (_first_failure(t, grid, start, label) for t in own) if i is not None),
                          key=lambda i: i.start)
        if failures:
            first = failures[0]
            found.append(first)
            reason = (f"arc {label}: {first.what} fails at {first.start:.3f} s (by up to {amount_text(first)}), "
                      f"before {node_name(unplaced.node)} can be reached ({arc.source} is reached from "
                      f"{reach.lo:.3f} s)")
    if unplaced.temporal or arc.node is not None:
        cut = _cut_short(unplaced, grid, checked)
        if cut is not None:
            found.append(cut)
            reason += (f"; {arc.source} is reached no later because on arc {cut.arc} {cut.what} fails from "
                       f"{cut.start:.3f} s (by up to {amount_text(cut)})")
    return Issue("unplaced", node_name(unplaced.node), arc=label, detail=reason), found


def _cut_short(unplaced, grid: np.ndarray, checked: list[ConstraintTrace]) -> Issue | None:
    """The constraint of an arc into the blamed arc's source that fails right after the
    last time the source can be reached (what ends its times), if one does."""
    after = int(np.searchsorted(grid, unplaced.source_times.hi + 1e-9))
    if after >= len(grid):
        return None
    feeding = {f.index: f for f in unplaced.feeding}
    for trace in checked:
        if trace.arc in feeding:
            issue = _first_failure(trace, grid, after, _arc_label(feeding[trace.arc]))
            if issue is not None and issue.start <= grid[after] + 1e-9:
                return issue
    return None


def _temporal_core(tdcsp: TDCSP, begin: float, end: float) -> list[str]:
    """Labels of temporal constraints that no path from ``begin`` to ``end`` (s since the
    strategy's origin) can meet (the start at ``begin``, the target at ``end``), by the
    temporal part's complete solver; empty when some node times exist."""
    from stratgraph_cli.temporal.problem import Constraint, Disjunct
    from stratgraph_cli.temporal.solver import solve

    problem = TemporalProblem.from_tdcsp(tdcsp)
    pins = tuple(Constraint((Disjunct(None, problem.index[v], t, t),), label=label, kind="window")
                 for v, t, label in ((tdcsp.start, begin, "the path's start" + (f" at {begin:.3f} s" if begin else "")),
                                     (tdcsp.target, end, f"the path's end at {end:.3f} s")))
    pinned = TemporalProblem(problem.variables, problem.constraints + pins, problem.start, problem.target)
    # a strategy's few node times: the uncompiled sparse search decides them at once (the
    # compiled dense one would cost its one-off compilation on a fresh machine)
    solution = solve(pinned, timeout=2.0, domains=False, sparse=True)
    if solution.status != "inconsistent":
        return []
    return [pinned.constraints[k].label for k in solution.core]


def _conditions(tdcsp: TDCSP, grid: np.ndarray, traces: list[ConstraintTrace]) -> list[dict]:
    """When each conditional arc's condition holds (§IX: monitoring an execution), or
    why it cannot be checked; informational, not part of the verdict."""
    out = []
    for k, cond in enumerate(tdcsp.conditions):
        own = [t for t in traces if t.arc == -1 - k]
        entry = {"from": node_name(cond.source), "to": cond.target, "priority": cond.priority,
                 "condition": [constraint_text(c) for c in cond.condition]}
        missing = [t for t in own if t.distance is None]
        if missing:
            entry["unchecked"] = missing[0].note
        else:
            mask = np.ones(len(grid), dtype=bool)
            for t in own:
                mask &= t.holds(len(grid))
            entry["holds"] = [[float(grid[a]), float(grid[b])] for a, b in runs(mask)]
        out.append(entry)
    return out


def _claimed_issues(tdcsp: TDCSP, grid: np.ndarray, checked: list[ConstraintTrace],
                    claimed: dict[str, float], origin: float) -> list[Issue]:
    """What breaks at the node times the input claims (s on the grid's clock, windows from
    ``origin``): temporal constraints, constraints."""
    out = []
    problem = TemporalProblem.from_tdcsp(tdcsp)
    shifted = {v: t - origin for v, t in claimed.items()}
    for k in problem.violated(shifted, tolerance=1e-6):
        c = problem.constraints[k]
        out.append(Issue("temporal", c.label, detail="not met by the claimed node times"))
    for var, at in ((tdcsp.start, grid[0]), (tdcsp.target, grid[-1])):
        if abs(claimed[var] - at) > 1e-6:
            out.append(Issue("temporal", f"{node_name(var)} at {claimed[var]:.3f} s",
                             detail=f"the path is at {node_name(var)} at {at:.3f} s"))
    index = _indices(grid, claimed)
    by_arc = {a.index: a for a in tdcsp.arcs}
    for trace in checked:
        arc = by_arc[trace.arc]
        a, b = index[arc.source], index[arc.target]
        if b >= a:
            out += _failing_spans(trace, grid, a, b, _arc_label(arc))
    return out
