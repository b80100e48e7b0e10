"""Shared helpers of the temporal tests: a brute-force reference decider."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from stratgraph_cli.temporal.intervals import IntervalUnion
from stratgraph_cli.temporal.problem import TemporalProblem
from stratgraph_cli.temporal.stp import floyd_warshall, interval_edges, weight_matrix


def component_matrices(problem: TemporalProblem):
    """Shortest-path matrices of every consistent full choice of one disjunct per constraint."""
    n = len(problem.variables)
    base = [(v, n, 0.0) for v in range(n)]
    for choice in itertools.product(*(c.disjuncts for c in problem.constraints)):
        edges = list(base)
        for d in choice:
            edges += interval_edges(n if d.source is None else d.source, d.target, d.lo, d.hi)
        dist = floyd_warshall(weight_matrix(n + 1, edges))
        if dist is not None:
            yield dist


class BruteForce:
    """Reference answers by enumerating every disjunct choice (tiny problems only)."""

    @staticmethod
    def consistent(problem: TemporalProblem) -> bool:
        return next(component_matrices(problem), None) is not None

    @staticmethod
    def domains(problem: TemporalProblem) -> list[IntervalUnion] | None:
        mats = list(component_matrices(problem))
        if not mats:
            return None
        n = len(problem.variables)
        return [IntervalUnion((-m[v, n], m[n, v]) for m in mats) for v in range(n)]


@pytest.fixture
def brute() -> type[BruteForce]:
    return BruteForce


@pytest.fixture
def rng() -> np.random.Generator:
    return np.random.default_rng(20260613)
