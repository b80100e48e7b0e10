"""Membership, signed distance, gradient and projection of every region type.

Known points first (inside, outside, on the boundary, in a shell's hole, at a cone's
apex, on a cylinder's axis), then properties checked on random points: the gradient
against finite differences, the projection against dense sampling, and the scalar
hot-loop path against the vectorised one.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from regions_catalogue import BOUNDED, DIRECTIONS, bounding_box
from scipy.spatial import cKDTree

from stratgraph_cli.regions import Cone, Cube, Cylinder, DirectionCone, Sphere

SQRT2 = math.sqrt(2.0)

# (region, point, expected signed distance)
KNOWN = [
    # shell 0.5 ≤ ‖x‖ ≤ 1
    (Sphere(0.5, 1.0), (0.0, 0.0, 0.75), -0.25),
    (Sphere(0.5, 1.0), (0.0, 0.6, 0.0), -0.1),
    (Sphere(0.5, 1.0), (0.0, 0.0, 0.2), 0.3),  # in the hole
    (Sphere(0.5, 1.0), (0.0, 0.0, 0.0), 0.5),  # centre of the hole
    (Sphere(0.5, 1.0), (0.0, 0.0, 1.5), 0.5),
    (Sphere(0.5, 1.0), (1.0, 0.0, 0.0), 0.0),  # outer surface
    (Sphere(0.5, 1.0), (0.0, -0.5, 0.0), 0.0),  # inner surface
    (Sphere(0.0, 1.0), (0.0, 0.0, 0.0), -1.0),  # centre of a ball
    (Sphere(1.0, 2.0, dim=2), (3.0, 4.0), 3.0),
    (Sphere(1.0, 2.0, dim=4), (1.0, 1.0, 1.0, 1.0), -0.0),
    # box |x| ≤ (1, 2, 3)
    (Cube((1.0, 2.0, 3.0)), (0.0, 0.0, 0.0), -1.0),
    (Cube((1.0, 2.0, 3.0)), (0.5, -1.5, 0.0), -0.5),
    (Cube((1.0, 2.0, 3.0)), (2.0, 0.0, 0.0), 1.0),
    (Cube((1.0, 2.0, 3.0)), (-2.0, 3.0, 0.0), SQRT2),  # off an edge
    (Cube((1.0, 2.0, 3.0)), (2.0, 3.0, 4.0), math.sqrt(3.0)),  # off a corner
    (Cube((1.0, 2.0, 3.0)), (1.0, 2.0, 3.0), 0.0),  # the corner
    (Cube((0.5,)), (-2.0,), 1.5),
    (Cube((1.0, 0.0)), (0.5, 0.0), 0.0),  # a flat box is all boundary
    # solid cone, 45° half-angle, height 1
    (Cone(0.0, math.pi / 4, 1.0), (0.0, 0.0, 0.0), 0.0),  # apex
    (Cone(0.0, math.pi / 4, 1.0), (0.0, 0.0, 0.5), -0.5 / SQRT2),  # on the axis, nearest the side
    (Cone(0.0, math.pi / 4, 1.0), (0.0, 0.0, 0.9), -0.1),  # on the axis, nearest the top
    (Cone(0.0, math.pi / 4, 1.0), (0.0, 0.0, 2.0), 1.0),  # above the top
    (Cone(0.0, math.pi / 4, 1.0), (0.0, 0.0, -1.0), 1.0),  # below the apex
    (Cone(0.0, math.pi / 4, 1.0), (0.6, -0.8, 0.5), 0.5 / SQRT2),  # s = 1, beside the side
    (Cone(0.0, math.pi / 4, 1.0), (2.0, 0.0, 1.0), 1.0),  # beside the rim
    (Cone(0.0, math.pi / 4, 1.0, dim=2), (-0.5, 0.5), 0.0),  # 2-D: on the side
    # hollow cone 30°..60°: the axis is outside
    (Cone(math.pi / 6, math.pi / 3, 1.0), (0.0, 0.0, 0.5), 0.25),
    (Cone(math.pi / 6, math.pi / 3, 1.0), (0.0, 0.5, 0.5), -math.sin(math.pi / 12) / SQRT2),  # 45°, ρ = 1/√2
    # unbounded cone (a1 ≥ 90°): the flat base z = 0 is its lower side
    (Cone(0.0, math.radians(120), 1.0), (5.0, 0.0, 0.5), -0.5),
    (Cone(0.0, math.radians(120), 1.0), (5.0, 0.0, -0.5), 0.5),
    # cylinder annulus 0.2 ≤ s ≤ 0.5, 0 ≤ z ≤ 1
    (Cylinder(0.2, 0.5, 1.0), (0.0, 0.0, 0.5), 0.2),  # on the axis: in the hole
    (Cylinder(0.2, 0.5, 1.0), (0.3, 0.0, 0.5), -0.1),
    (Cylinder(0.2, 0.5, 1.0), (0.0, 0.45, 0.5), -0.05),
    (Cylinder(0.2, 0.5, 1.0), (0.0, 0.3, 0.95), -0.05),
    (Cylinder(0.2, 0.5, 1.0), (0.6, 0.0, 1.1), math.sqrt(0.02)),  # off the outer rim
    (Cylinder(0.2, 0.5, 1.0), (0.3, 0.0, -0.5), 0.5),
    (Cylinder(0.0, 0.5, 1.0), (0.0, 0.0, 0.5), -0.5),  # solid: the axis is inside
    (Cylinder(0.0, 0.5, 1.0), (0.0, 0.0, 0.2), -0.2),
    (Cylinder(0.0, 0.5, 1.0), (0.0, 0.0, -0.3), 0.3),
    (Cylinder(0.0, 1.0, 1.0, dim=4), (0.0, 0.6, 0.8, 0.5), 0.0),  # 4-D: radial norm of 3 coordinates
    # direction cones: angle (rad) on the unit sphere, length ignored
    (DirectionCone(0.0, math.pi / 6), (0.0, 0.0, 1.0), -math.pi / 6),
    (DirectionCone(0.0, math.pi / 6), (3.0, 0.0, 0.0), math.pi / 3),
    (DirectionCone(0.0, math.pi / 6), (0.0, 0.0, -2.0), 5 * math.pi / 6),
    (DirectionCone(math.pi / 3, 2 * math.pi / 3), (0.0, 1.0, 0.0), -math.pi / 6),
    (DirectionCone(math.pi / 3, 2 * math.pi / 3), (0.0, 0.0, 1.0), math.pi / 3),
    (DirectionCone(math.pi / 3, 2 * math.pi), (0.0, 0.0, -1.0), -2 * math.pi / 3),  # a1 > π: all angles ≥ a0
]


@pytest.mark.parametrize(("region", "point", "expected"), KNOWN, ids=[f"{r!r}@{p}" for r, p, _ in KNOWN])
def test_signed_distance_and_membership_on_known_points(region, point, expected):
    assert region.distance(point) == pytest.approx(expected, abs=1e-12)
    assert region.distance_one(point) == pytest.approx(expected, abs=1e-12)
    assert bool(region.contains(point)) == (expected <= 0.0)
    assert region.contains_one(point) == (expected <= 0.0)


def test_membership_is_vectorised_over_rows():
    cube = Cube((1.0, 1.0, 1.0))
    pts = np.array([[0.0, 0.0, 0.0], [2.0, 0.0, 0.0], [1.0, 1.0, 1.0], [0.5, -1.01, 0.0]])
    assert cube.contains(pts).tolist() == [True, False, True, False]
    assert cube.distance(pts).shape == (4,)
    assert cube.contains(pts.reshape(2, 2, 3)).shape == (2, 2)


def test_wrong_dimension_is_a_value_error():
    with pytest.raises(ValueError, match="3 coordinates"):
        Sphere(0.0, 1.0).distance(np.zeros((4, 2)))
    with pytest.raises(ValueError, match="3 coordinates"):
        Cylinder(0.0, 1.0, 1.0).distance_one((1.0, 2.0))


def test_boundary_tolerance_is_explicit():
    ball = Sphere(0.0, 1.0)
    assert ball.contains((0.0, 0.0, 1.0 + 1e-10))
    assert not ball.contains((0.0, 0.0, 1.0 + 1e-10), tol=0.0)
    assert not ball.contains((0.0, 0.0, 1.0 + 1e-6))


def _random_points(region, rng, count):
    lo, hi = bounding_box(region)
    pad = 0.3 * (hi - lo) + 0.1
    return rng.uniform(lo - pad, hi + pad, size=(count, region.dim))


def _random_directions(rng, count, dim):
    v = rng.standard_normal((count, dim))
    return v / np.linalg.norm(v, axis=1, keepdims=True)


def _finite_difference(region, pts, eps=1e-7):
    cols = [(region.distance(pts + eps * e) - region.distance(pts - eps * e)) / (2 * eps) for e in np.eye(region.dim)]
    return np.stack(cols, axis=-1)


def test_gradient_matches_finite_differences(region, rng):
    pts = _random_points(region, rng, 3000)
    d, g = region.distance_and_gradient(pts)
    assert np.allclose(np.linalg.norm(g, axis=1), 1.0)
    fd = _finite_difference(region, pts)
    agree = np.linalg.norm(fd - g, axis=1) < 1e-5
    # the distance has kinks only on measure-zero sets (medial axes, box diagonals)
    assert agree.mean() > 0.995
    assert np.array_equal(region.gradient(pts), g)


def test_direction_gradient_matches_finite_differences_on_the_unit_sphere(direction_cone, rng):
    region = direction_cone
    pts = _random_directions(rng, 3000, region.dim)
    _, g = region.distance_and_gradient(pts)
    assert np.allclose(np.linalg.norm(g, axis=1), 1.0)
    assert np.allclose(np.sum(g * pts, axis=1), 0.0)  # tangent to the sphere
    fd = _finite_difference(region, pts)
    assert (np.linalg.norm(fd - g, axis=1) < 1e-5).mean() > 0.995


def test_gradient_moves_a_point_out_at_unit_rate(region, rng):
    pts = _random_points(region, rng, 500)
    d, g = region.distance_and_gradient(pts)
    step = 1e-4
    moved = region.distance(pts + step * g)
    assert np.median(moved - d) == pytest.approx(step, rel=1e-3)


def test_projection_lands_inside_and_is_the_closest_point(region, rng):
    pts = _random_points(region, rng, 300)
    proj = region.project(pts)
    assert region.contains(proj, tol=1e-9).all()
    inside = region.contains(pts, tol=0.0)
    assert np.allclose(proj[inside], pts[inside])
    # outside, the projection realises the distance ...
    outside = ~inside
    assert np.allclose(np.linalg.norm(pts[outside] - proj[outside], axis=1), region.distance(pts[outside]))
    # ... and no point of a dense sample of the region is closer
    nearest, _ = cKDTree(region.sample(rng, 20000)).query(pts)
    assert np.all(np.linalg.norm(pts - proj, axis=1) <= nearest + 1e-12)


def test_direction_projection_is_the_closest_direction(direction_cone, rng):
    region = direction_cone
    pts = _random_directions(rng, 300, region.dim) * rng.uniform(0.5, 2.0, size=(300, 1))
    proj = region.project(pts)
    assert np.allclose(np.linalg.norm(proj, axis=1), 1.0)
    assert region.contains(proj).all()
    unit = pts / np.linalg.norm(pts, axis=1, keepdims=True)
    angle_to_proj = np.arccos(np.clip(np.sum(unit * proj, axis=1), -1, 1))
    assert np.allclose(angle_to_proj, np.maximum(region.distance(pts), 0.0), atol=1e-7)
    dense = region.sample(rng, 20000)
    nearest = np.min(np.arccos(np.clip(unit @ dense.T, -1, 1)), axis=1)
    assert np.all(angle_to_proj <= nearest + 1e-7)


DEGENERATE = {
    "cone-unbounded": Cone(0.2, math.radians(100), 0.5),
    "cone-flat": Cone(0.1, 0.3, 0.0),
    "cylinder-flat": Cylinder(0.1, 0.3, 0.0),
    "cylinder-thin": Cylinder(0.2, 0.2, 0.4),
    "sphere-thin": Sphere(0.5, 0.5),
}


@pytest.mark.parametrize("name", list(BOUNDED) + list(DIRECTIONS) + list(DEGENERATE))
def test_scalar_path_agrees_with_vectorised_path(name, rng):
    region = {**BOUNDED, **DIRECTIONS, **DEGENERATE}[name]
    pts = rng.uniform(-1.0, 1.0, size=(400, region.dim))
    pts[:5] = 0.0  # centre, apex, axis: the singular points
    pts[5:10, :-1] = 0.0
    pts[10:15, -1] = 0.0  # the base plane
    d, g = region.distance_and_gradient(pts)
    proj = region.project(pts)
    for i, row in enumerate(pts.tolist()):
        d1, g1 = region.distance_and_gradient_one(row)
        assert isinstance(d1, float) and isinstance(g1, tuple)
        assert d1 == pytest.approx(d[i], abs=1e-12)
        assert np.allclose(g1, g[i], atol=1e-12)
        assert region.distance_one(row) == pytest.approx(d[i], abs=1e-12)
        assert np.allclose(region.project_one(row), proj[i], atol=1e-12)
        assert region.contains_one(row) == bool(d[i] <= 1e-9)


@pytest.mark.parametrize("name", list(BOUNDED) + list(DIRECTIONS))
def test_scalar_path_returns_python_floats_for_numpy_input(name):
    region = {**BOUNDED, **DIRECTIONS}[name]
    arr = np.linspace(0.05, 0.2, region.dim)
    for given in (arr, tuple(arr), list(arr)):
        d, g = region.distance_and_gradient_one(given)
        p = region.project_one(given)
        assert type(d) is float and all(type(v) is float for v in g + p)
        assert d == region.distance_one(arr.tolist())
    with pytest.raises(ValueError, match="coordinates"):
        region.distance_one(())


def test_singular_points_have_unit_gradients():
    assert Sphere(0.5, 1.0).distance_and_gradient_one((0.0, 0.0, 0.0)) == (0.5, (-0.0, -0.0, -1.0))
    d, g = Cylinder(0.2, 0.5, 1.0).distance_and_gradient_one((0.0, 0.0, 0.5))
    assert d == pytest.approx(0.2) and g == pytest.approx((-1.0, 0.0, 0.0))
    d, g = Cone(0.0, math.pi / 4, 1.0).distance_and_gradient_one((0.0, 0.0, 0.0))
    assert d == 0.0 and math.hypot(*g) == pytest.approx(1.0)
    assert Sphere(0.5, 1.0).project_one((0.0, 0.0, 0.0)) == (0.0, 0.0, 0.5)


def test_direction_cone_ignores_length_and_whole_sphere_has_no_boundary():
    cap = DirectionCone(0.0, math.pi / 6)
    assert cap.distance((0.0, 0.0, 5.0)) == cap.distance((0.0, 0.0, 0.1))
    everything = DirectionCone(0.0, math.pi)
    assert everything.contains(np.eye(3)).all()
    assert everything.distance_and_gradient_one((1.0, 0.0, 0.0)) == (-math.pi, (0.0, 0.0, 0.0))


def test_inside_distance_is_the_radius_of_the_largest_inscribed_ball(region, rng):
    pts = region.sample(rng, 200)
    d, g = region.distance_and_gradient(pts)
    depth = -d
    assert np.all(depth >= 0.0)
    u = _random_directions(rng, 200, region.dim)
    for x, r in zip(pts, depth):
        assert region.contains(x + u * (r * (1 - 1e-6)), tol=1e-12).all()
    # one step past the depth along the gradient leaves the region
    assert not region.contains(pts + g * (depth + 1e-6)[:, None], tol=0.0).any()


def test_distance_is_one_lipschitz(region, rng):
    a = _random_points(region, rng, 2000)
    b = a + rng.normal(scale=0.05, size=a.shape)
    assert np.all(np.abs(region.distance(a) - region.distance(b)) <= np.linalg.norm(a - b, axis=1) + 1e-12)
