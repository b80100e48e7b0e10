"""Shared fixtures of the planning tests: the panda in its pour scene (the pour-in itself is
in tests/conftest.py), and constraints of the bottle it holds."""

from __future__ import annotations

import math

import pytest

from stratgraph_cli.model.constraints import ConstrainedObject, DomainConstraint, FrameRef, Quantity, RegionKind, RegionSpec
from stratgraph_cli.pose import Pose
from stratgraph_cli.world.scene import default_scene, load_scene
from stratgraph_cli.world import load_robot


@pytest.fixture(scope="session")
def panda():
    return load_robot("panda")


@pytest.fixture(scope="session")
def panda_scene(panda):
    return load_scene(default_scene(panda), panda)



@pytest.fixture(scope="module")
def over_the_table(space):
    """Evaluators, on the test module's ``space``, of the bottle's opening in a 10 cm cube
    in front of the panda (at 0.5, 0.1, 0.4 m in the world) and the bottle upright (its
    axis within 20° of vertical)."""
    above = DomainConstraint(ConstrainedObject("bottle", Quantity.POSITION, "opening"),
                             RegionSpec(RegionKind.CUBE, (("r", (0.05, 0.05, 0.05)),), FrameRef(None, None, Pose((0.5, 0.1, 0.4)))))
    upright = DomainConstraint(ConstrainedObject("bottle", Quantity.ORIENTATION),
                               RegionSpec(RegionKind.CONE, (("a0", 0.0), ("a1", math.radians(20)), ("h", 1.0))))
    return (space.compile(above), space.compile(upright))
