"""Projection onto region constraints: Newton–Raphson (pseudo-inverse) and Stilman's RGD."""

from __future__ import annotations

import math

import numpy as np
import pytest

from stratgraph_cli.model.constraints import ConstrainedObject, DomainConstraint, FrameRef, Quantity, RegionKind, RegionSpec
from stratgraph_cli.planning.projection import Projector
from stratgraph_cli.planning.space import PlanningSpace
from stratgraph_cli.pose import Pose


@pytest.fixture(scope="module")
def space(pour_tdcsp, panda, panda_scene):
    return PlanningSpace(pour_tdcsp, panda, panda_scene)


@pytest.mark.parametrize("method", ["newton", "rgd"])
def test_projection_lands_inside_every_region(space, over_the_table, method):
    evaluators = over_the_table
    projector = Projector(space.kin, space.lower, space.upper, method, np.random.default_rng(0))
    rng = np.random.default_rng(1)
    landed = 0
    for _ in range(10):
        q = projector.project(space.random_configuration(rng), evaluators)
        if q is None:
            continue
        landed += 1
        assert np.all(q >= space.lower) and np.all(q <= space.upper)
        space.kin.update(q)
        assert all(e.distance(space.kin) <= e.tolerance for e in evaluators)
    assert landed >= (6 if method == "newton" else 3)


def test_newton_goes_strictly_inside_not_onto_the_boundary(space, over_the_table):
    evaluators = over_the_table
    projector = Projector(space.kin, space.lower, space.upper)
    q = projector.project(space.start, evaluators)
    assert q is not None
    space.kin.update(q)
    assert evaluators[0].margin > 0
    assert evaluators[0].distance(space.kin) < 0 and evaluators[1].distance(space.kin) < 0


def test_an_unreachable_region_is_reported_as_none(space):
    far = DomainConstraint(ConstrainedObject("H1", Quantity.POSITION),
                           RegionSpec(RegionKind.SPHERE, (("r0", 0.0), ("r1", 0.05)), FrameRef(None, None, Pose((3.0, 0.0, 0.0)))))
    projector = Projector(space.kin, space.lower, space.upper)
    assert projector.project(space.start, (space.compile(far),)) is None


def test_a_stalled_projection_gives_up_early_and_a_converging_one_is_unchanged(space, over_the_table):
    """``stall``: a region out of reach (3 m away) is given up once the error stops
    falling, long before the iteration budget; projections that converge land where
    they land without it."""
    from stratgraph_cli.planning.projection import NEWTON_ITERATIONS, STALL_FROM

    far = DomainConstraint(ConstrainedObject("H1", Quantity.POSITION),
                           RegionSpec(RegionKind.SPHERE, (("r0", 0.0), ("r1", 0.05)), FrameRef(None, None, Pose((3.0, 0.0, 0.0)))))
    projector = Projector(space.kin, space.lower, space.upper)
    assert projector.project(space.start, (space.compile(far),), stall=True) is None
    assert STALL_FROM < projector.iterations < NEWTON_ITERATIONS
    rng = np.random.default_rng(2)
    landed = 0
    for _ in range(10):
        q0 = space.random_configuration(rng)
        plain, stalled = projector.project(q0, over_the_table), projector.project(q0, over_the_table, stall=True)
        if stalled is not None:
            landed += 1
            assert plain is not None and np.array_equal(plain, stalled)
    assert landed >= 6


def test_a_reach_stops_a_projection_that_strays_and_its_start_bound_changes_nothing(space, over_the_table):
    """``Reach``: a projection that must go farther than the limit from the origin gives
    up (None); a start bound that holds gives the same answers as one computed."""
    from stratgraph_cli.planning.projection import Reach

    evaluators = over_the_table
    projector = Projector(space.kin, space.lower, space.upper)
    weights = space.inverse_velocity
    heaviest = float(weights.max())
    free = projector.project(space.start, evaluators)
    assert free is not None
    far = float(np.max(np.abs(free - space.start) * weights))
    assert projector.project(space.start, evaluators, Reach(space.start, weights, 0.5 * far, heaviest)) is None
    rng = np.random.default_rng(4)
    for _ in range(10):
        q = space.random_configuration(rng)
        own = float(np.max(np.abs(q - space.start) * weights))
        for limit in (0.5 * own, own + 0.2, math.inf):
            computed = projector.project(q, evaluators, Reach(space.start, weights, limit, heaviest))
            bounded = projector.project(q, evaluators, Reach(space.start, weights, limit, heaviest, own * (1 + 1e-9)))
            assert (computed is None) == (bounded is None)
            if computed is not None:
                assert np.array_equal(computed, bounded)
