"""Fixtures shared by several parts' tests: the library's pour-in (§VIII-A), expanded and
lowered once per test session."""

from __future__ import annotations

import pytest

from stratgraph_cli import resources
from stratgraph_cli.lang.compiler import compile_file
from stratgraph_cli.model.expand import expand
from stratgraph_cli.model.lower import lower


@pytest.fixture(scope="session")
def pour_graph():
    """PourIn of ``library/strategies/pour_in.sg`` with its sub-strategies expanded."""
    result = compile_file(resources.strategies_dir() / "pour_in.sg")
    return expand(result.strategies["PourIn"], result.available)


@pytest.fixture(scope="session")
def pour_tdcsp(pour_graph):
    """The pour-in's TDCSP."""
    return lower(pour_graph)
