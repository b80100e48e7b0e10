"""Goal configurations in collision pushed apart while they keep to their constraints
(planning/separation.py): the panda's bottle opening in a 10 cm cube beside the glass, the
bottle upright — many projections put the bottle (or the hand) into the glass or the table;
a separating projection makes most of them collision free, inside the same regions."""

from __future__ import annotations

import math

import numpy as np
import pytest

from stratgraph_cli.model.constraints import ConstrainedObject, DomainConstraint, FrameRef, Quantity, RegionKind, RegionSpec
from stratgraph_cli.planning.projection import Projector
from stratgraph_cli.planning.separation import CLEARANCE, PairSeparation, Separator
from stratgraph_cli.planning.space import PlanningSpace
from stratgraph_cli.pose import Pose


@pytest.fixture(scope="module")
def space(pour_tdcsp, panda, panda_scene):
    return PlanningSpace(pour_tdcsp, panda, panda_scene)


def _opening_in_cube(space, centre, half: float = 0.05):
    """Evaluators: the bottle's opening in a cube of half-size ``half`` (m) at ``centre``
    (world), the bottle's axis within 20° of vertical."""
    inside = DomainConstraint(ConstrainedObject("bottle", Quantity.POSITION, "opening"),
                              RegionSpec(RegionKind.CUBE, (("r", (half, half, half)),), FrameRef(None, None, Pose(centre))))
    upright = DomainConstraint(ConstrainedObject("bottle", Quantity.ORIENTATION),
                               RegionSpec(RegionKind.CONE, (("a0", 0.0), ("a1", math.radians(20)), ("h", 1.0))))
    return (space.compile(inside), space.compile(upright))


def _colliding_projections(space, evaluators, count: int, seed: int = 1):
    projector = Projector(space.kin, space.lower, space.upper)
    rng = np.random.default_rng(seed)
    found = []
    while len(found) < count:
        q = projector.project(space.random_configuration(rng), evaluators)
        if q is not None and space.in_collision(q):
            found.append(q)
    return projector, found


def test_most_colliding_projections_are_separated_inside_their_regions(space):
    evaluators = _opening_in_cube(space, (0.54, -0.2, 0.3))  # the glass (r 3 cm) stands at (0.5, -0.2)
    projector, colliding = _colliding_projections(space, evaluators, 12)
    separator = Separator(space, projector)
    separated = [separator.separate(q, evaluators) for q in colliding]
    assert sum(q is not None for q in separated) >= 8
    for q in separated:
        if q is None:
            continue
        assert not space.in_collision(q)
        assert np.all(q >= space.lower) and np.all(q <= space.upper)
        space.kin.update(q)
        assert all(e.distance(space.kin) <= e.tolerance for e in evaluators)


def test_a_collision_free_configuration_is_returned_as_it_is(space):
    separator = Separator(space, Projector(space.kin, space.lower, space.upper))
    assert not space.in_collision(space.start)
    assert separator.separate(space.start, ()) is space.start


def test_regions_that_force_the_collision_give_none(space):
    # the opening 3-7 cm above the table inside the glass's footprint, the bottle (25 cm) upright
    evaluators = _opening_in_cube(space, (0.5, -0.2, 0.05), half=0.02)
    projector, colliding = _colliding_projections(space, evaluators, 4)
    separator = Separator(space, projector)
    assert all(separator.separate(q, evaluators) is None for q in colliding)


def test_a_pairs_value_is_its_coal_distance_and_its_row_the_gradient(space):
    evaluators = _opening_in_cube(space, (0.54, -0.2, 0.3))
    projector, (q,) = _colliding_projections(space, evaluators, 1)
    separator = Separator(space, projector)
    names = space.world.shape_names
    kin = space.kin
    free = separator.separate(q, evaluators)
    assert free is not None
    pair = next((i, j) for i, j in space.world.active_pairs if {names[i], names[j]} == {"bottle", "glass"})
    separation = PairSeparation(separator, *pair)
    kin.update(free, jacobians=True)
    value, row = separation.distance_and_row(kin)
    d = separator.nearest(kin, *pair)[0]
    assert value == pytest.approx(CLEARANCE - d) and d > 0.0
    rng = np.random.default_rng(5)
    for _ in range(5):
        step = rng.normal(size=len(free)) * 1e-5
        kin.update(free + step)
        assert separation.distance(kin) - value == pytest.approx(float(row @ step), abs=1e-7)


def test_colliding_pairs_name_the_same_pairs_as_collisions(space):
    evaluators = _opening_in_cube(space, (0.54, -0.2, 0.3))
    _, colliding = _colliding_projections(space, evaluators, 5)
    world, names = space.world, space.world.shape_names
    for q in colliding:
        full = space.kin.full(q)
        pairs = world.colliding_pairs(full)
        assert pairs
        assert list(dict.fromkeys((names[i], names[j]) for i, j in pairs)) == world.collisions(full)
