"""Deciding a temporal problem file as ``stratgraph tcsp`` does: the verdict (a consistent
assignment, an unsatisfiable core, or "unknown" with the arc-consistency bounds) and,
when asked for, every variable's feasible times (s)."""

from __future__ import annotations

import os
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from stratgraph_cli.temporal.problem import TemporalProblem


def load_problem(path: str | os.PathLike) -> "TemporalProblem":
    """The temporal problem of a JSON file (DESIGN.md format, or ``lower --format json``)."""
    from stratgraph_cli.temporal.problem import TemporalProblem

    return TemporalProblem.load_json(path)


def _as_lists(domains) -> dict:
    return {name: u.to_list() for name, u in domains.items()}


def verdict(problem: "TemporalProblem", timeout: float) -> dict:
    """``{"consistent", "status", and "assignment" | "core" | "domains" (+ "domains_exact")}``
    within ``timeout`` s; status "unknown" carries the AC-3 bounds (a sound superset)."""
    from stratgraph_cli.temporal.decision import decide

    solution = decide(problem, timeout=max(0.0, timeout))
    head: dict = {"consistent": solution.consistent, "status": solution.status}
    if solution.status == "consistent":
        head["assignment"] = solution.assignment
    elif solution.status == "inconsistent":
        head["core"] = list(solution.core or ())
    else:  # the best bound known: arc consistency
        from stratgraph_cli.temporal.ac3 import by_name, initial_restrictions

        bounds = initial_restrictions(problem)
        if bounds is not None:
            head["domains"] = _as_lists(by_name(problem, bounds))
            head["domains_exact"] = False
    return head


def feasible_times(problem: "TemporalProblem", deadline: float) -> dict:
    """``{"domains": variable → [[lo, hi], ...], "domains_exact": bool}`` by ``deadline``
    (a ``time.perf_counter()`` value); not exact means a sound superset."""
    from stratgraph_cli.temporal.tightening import feasible_domains

    found, exact = feasible_domains(problem, deadline=deadline)
    return {"domains": _as_lists(found or {}), "domains_exact": exact}
