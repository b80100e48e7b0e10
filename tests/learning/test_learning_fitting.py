"""Eq. 2: learned regions approach the true ones and always enclose every value."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from stratgraph_cli.learning.fitting import FitOptions, fit_best, fit_minimal
from stratgraph_cli.learning.optimize import nelder_mead, rosenbrock
from stratgraph_cli.model.constraints import RegionKind
from stratgraph_cli.regions import Cube, Cylinder, DirectionCone, Sphere, region_from_spec

POSE_R = Rotation.from_rotvec([0.3, -0.5, 0.8]).as_matrix()
POSE_T = np.array([0.4, 0.1, 0.9])
TRUE_REGIONS = [Sphere(0.0, 0.06), Cube((0.03, 0.08, 0.02)), Cylinder(0.02, 0.05, 0.12)]


def _banana(x: np.ndarray) -> float:
    return float((1 - x[0]) ** 2 + 100 * (x[1] - x[0] ** 2) ** 2)


@pytest.mark.parametrize("method", [rosenbrock, nelder_mead])
def test_zero_order_minimisers_find_the_minimum_of_rosenbrocks_function(method) -> None:
    res = method(_banana, np.array([-1.2, 1.0]), np.array([0.5, 0.5]), tol=1e-7, max_evals=20000)
    assert np.allclose(res.x, [1.0, 1.0], atol=1e-2)
    assert res.evaluations <= 20000


@pytest.mark.parametrize("method", ["rosenbrock", "nelder-mead"])
@pytest.mark.parametrize("true", TRUE_REGIONS, ids=lambda r: type(r).__name__)
def test_dense_uniform_samples_of_a_known_region_give_it_back(true, method: str) -> None:
    rng = np.random.default_rng(5)
    local = true.sample(rng, 4000)
    points = local @ POSE_R.T + POSE_T  # the region placed at an unknown pose
    fits = fit_best(points, "point", FitOptions(margin=0.0, method=method))
    best = fits[0]
    assert best.region.kind is true.kind
    assert 0.97 < best.volume / true.volume() < 1.12  # finite samples may fall just short of the boundary
    # the learned frame puts the region where the samples are: every one is inside
    m = best.offset.matrix()
    assert np.all(best.region.contains((points - m[:3, 3]) @ m[:3, :3], 1e-9))


def test_a_direction_cone_is_found_about_an_unknown_axis() -> None:
    rng = np.random.default_rng(6)
    true = DirectionCone(0.2, 0.5)
    directions = true.sample(rng, 3000) @ POSE_R.T
    fit = fit_minimal(RegionKind.CONE, directions, "direction", FitOptions(angle_margin=0.0))
    assert 0.97 < fit.volume / true.volume() < 1.12
    axis = fit.offset.matrix()[:3, 2]
    assert math.degrees(math.acos(np.clip(abs(axis @ POSE_R[:, 2]), -1, 1))) < 2.0


def test_margins_widen_the_region_and_it_still_encloses_every_value() -> None:
    rng = np.random.default_rng(8)
    points = rng.uniform(-0.05, 0.05, (500, 3)) + 1.0
    tight = fit_minimal(RegionKind.CUBE, points, "point", FitOptions(margin=0.0))
    wide = fit_minimal(RegionKind.CUBE, points, "point", FitOptions(margin=0.01))
    assert wide.volume > tight.volume
    assert all(w >= t + 0.01 - 1e-9 for w, t in zip(wide.region.r, tight.region.r))


def test_free_vectors_keep_their_origin_and_joints_fit_about_zero() -> None:
    forces = np.array([[0.0, 0.0, -9.0], [0.5, 0.0, -9.5], [0.0, 0.5, -8.5]])
    fit = fit_minimal(RegionKind.SPHERE, forces, "vector", FitOptions(margin=0.0))
    assert fit.offset.is_identity or np.allclose(fit.offset.xyz, 0.0)
    norms = np.linalg.norm(forces, axis=1)  # a shell about the origin: the magnitudes' range
    assert fit.region.r0 == pytest.approx(norms.min()) and fit.region.r1 == pytest.approx(norms.max())
    joints = np.array([[0.1, -0.2, 0.3, 0.9], [0.2, -0.1, 0.2, 1.0]])
    cube = fit_minimal(RegionKind.CUBE, joints, "joints", FitOptions(joint_margin=0.0))
    assert cube.region.r == pytest.approx((0.2, 0.2, 0.3, 1.0))
    spec = cube.region.to_spec()
    assert region_from_spec(spec, dim=4).volume() == pytest.approx(cube.volume)
