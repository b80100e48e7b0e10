"""ConstrainedSample (Fig. 5): configurations drawn from an arc's regions, then projected."""

from __future__ import annotations

import numpy as np
import pytest

from stratgraph_cli.planning.options import Options
from stratgraph_cli.planning.projection import Projector
from stratgraph_cli.planning.sampling import ConstrainedSampler
from stratgraph_cli.planning.space import PlanningSpace


@pytest.fixture(scope="module")
def space(pour_tdcsp, panda, panda_scene):
    return PlanningSpace(pour_tdcsp, panda, panda_scene)


def _sampler(space, seed, **options):
    rng = np.random.default_rng(seed)
    return ConstrainedSampler(space, Projector(space.kin, space.lower, space.upper, "newton", rng), rng,
                              Options(**options))


def test_projected_samples_lie_in_every_region_and_within_the_joint_limits(space, over_the_table):
    """Given the iterations to converge (the search gives a sample 12: it only steers)."""
    evaluators = over_the_table
    sampler = _sampler(space, 3, sample_projection_iterations=50)
    inside = 0
    for _ in range(20):
        q = sampler.sample(evaluators)
        assert np.all(q >= space.lower) and np.all(q <= space.upper)
        space.kin.update(q)
        inside += all(e.distance(space.kin) <= e.tolerance for e in evaluators)
    assert inside >= 10  # a projection that does not converge hands back the unprojected sample


def test_ik_places_the_constrained_point_in_its_region_before_any_projection(space, over_the_table):
    """With IK always on, the unprojected sample has the opening within 1 cm of the cube
    often (IK may fail or leave the joint limits); uniform configurations hardly ever."""
    evaluators = over_the_table
    position = evaluators[0]

    def share_inside(sampler):
        hits = 0
        for _ in range(40):
            space.kin.update(sampler.sample(evaluators, project=False))
            hits += position.distance(space.kin) <= 0.01
        return hits / 40

    assert share_inside(_sampler(space, 5, ik_sample=1.0)) >= 0.25
    assert share_inside(_sampler(space, 5, ik_sample=0.0)) <= 0.05


def test_joints_that_no_region_sets_keep_the_base_configuration(space, over_the_table):
    """Without IK or projection, a sample from position regions alone is ``base`` itself."""
    evaluators = over_the_table
    base = space.start.copy()
    q = _sampler(space, 7, ik_sample=0.0).sample(evaluators, base=base, project=False)
    assert np.array_equal(q, base) and q is not base


def test_the_same_seed_gives_the_same_samples(space, over_the_table):
    evaluators = over_the_table
    first, second = _sampler(space, 11), _sampler(space, 11)
    for _ in range(5):
        assert np.array_equal(first.sample(evaluators), second.sample(evaluators))
