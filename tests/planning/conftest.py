"""Shared fixtures of the planning tests: the panda in its pour scene, the pour-in TDCSP."""

from __future__ import annotations

import pytest

from stratgraph_cli import resources
from stratgraph_cli.io.scene import default_scene, load_scene
from stratgraph_cli.lang.compiler import compile_file
from stratgraph_cli.model.expand import expand
from stratgraph_cli.model.lower import lower
from stratgraph_cli.robot import load_robot

POUR_IN = resources.strategies_dir() / "pour_in.sg"


@pytest.fixture(scope="session")
def panda():
    return load_robot("panda")


@pytest.fixture(scope="session")
def panda_scene(panda):
    return load_scene(default_scene(panda), panda)


@pytest.fixture(scope="session")
def pour_graph():
    result = compile_file(POUR_IN)
    return expand(result.strategies["PourIn"], result.available)


@pytest.fixture(scope="session")
def pour_tdcsp(pour_graph):
    return lower(pour_graph)
