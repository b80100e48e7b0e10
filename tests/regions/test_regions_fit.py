"""``fit``: the smallest region of a type, in the points' frame, that encloses them (eq. 2)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from stratgraph_cli.model.constraints import RegionKind
from stratgraph_cli.regions import Cone, Cube, Cylinder, DirectionCone, InfeasibleFit, Sphere, fit, fit_volume


def _on_sphere(rng, count, radius, dim=3):
    d = rng.standard_normal((count, dim))
    return d / np.linalg.norm(d, axis=1, keepdims=True) * radius


@pytest.fixture
def rng():
    return np.random.default_rng(99)


def test_points_on_a_known_shell_give_exactly_that_shell(rng):
    pts = np.vstack([_on_sphere(rng, 20, 0.3), _on_sphere(rng, 20, 0.8), Sphere(0.3, 0.8).sample(rng, 100)])
    got = fit(RegionKind.SPHERE, pts)
    assert isinstance(got, Sphere)
    assert (got.r0, got.r1) == pytest.approx((0.3, 0.8), abs=1e-12)


def test_points_on_a_known_box_give_exactly_that_box(rng):
    box = Cube((0.1, 0.5, 0.2))
    corners = np.array([[0.1, -0.5, 0.2], [-0.1, 0.5, -0.2]])
    got = fit(RegionKind.CUBE, np.vstack([corners, box.sample(rng, 50)]))
    assert got.r == pytest.approx((0.1, 0.5, 0.2), abs=1e-12)


def test_points_on_a_known_cylinder_give_exactly_that_cylinder(rng):
    pts = Cylinder(0.1, 0.4, 0.3).sample(rng, 200)
    rim = np.array([[0.1, 0.0, 0.0], [0.0, -0.4, 0.3]])
    got = fit(RegionKind.CYLINDER, np.vstack([pts, rim]))
    assert (got.r0, got.r1, got.h) == pytest.approx((0.1, 0.4, 0.3), abs=1e-12)


def test_points_on_a_known_cone_give_exactly_that_cone(rng):
    a0, a1, h = math.radians(15), math.radians(40), 0.5
    edge = np.array([[h * math.tan(a0), 0.0, h], [0.0, 0.2 * math.tan(a1), 0.2]])
    got = fit(RegionKind.CONE, np.vstack([Cone(a0, a1, h).sample(rng, 200), edge]))
    assert (got.a0, got.a1, got.h) == pytest.approx((a0, a1, h), abs=1e-12)


def test_circle_drawn_on_a_table_fits_an_annulus_of_negligible_height(rng):
    phi = rng.uniform(0, 2 * math.pi, 300)
    radius = rng.uniform(0.09, 0.11, 300)
    pts = np.c_[radius * np.cos(phi), radius * np.sin(phi), rng.uniform(0.0, 1e-3, 300)]
    got = fit(RegionKind.CYLINDER, pts)
    assert got.r0 == pytest.approx(radius.min()) and got.r1 == pytest.approx(radius.max())
    assert got.h <= 1e-3


KINDS = [RegionKind.SPHERE, RegionKind.CUBE, RegionKind.CONE, RegionKind.CYLINDER]


def _cloud(kind, rng):
    if kind in (RegionKind.CONE, RegionKind.CYLINDER):
        pts = rng.normal([0.0, 0.0, 0.6], [0.1, 0.1, 0.2], size=(60, 3))
        pts[:, 2] = np.abs(pts[:, 2]) + 0.05
        return pts
    return rng.normal(size=(60, 3)) * [0.3, 0.2, 0.1] + [0.05, 0.0, 0.0]


@pytest.mark.parametrize("kind", KINDS, ids=[k.value for k in KINDS])
def test_fit_encloses_all_points_and_removing_the_extreme_point_shrinks_it(kind, rng):
    pts = _cloud(kind, rng)
    got = fit(kind, pts)
    assert got.kind is kind
    assert got.contains(pts).all()
    # the point farthest outside the region fitted to the others is the extreme one
    rest_fits = [fit(kind, np.delete(pts, i, axis=0)) for i in range(len(pts))]
    shrinks = [r.volume() < got.volume() for r in rest_fits]
    assert any(shrinks)
    for i, r in enumerate(rest_fits):
        assert r.volume() <= got.volume() + 1e-15
        if r.volume() < got.volume():
            assert not r.contains(pts[i], tol=0.0)


def _tighter(region, delta):
    """Every region of the same type obtained by tightening one parameter by ``delta``."""
    if isinstance(region, Sphere):
        out = [Sphere(region.r0, region.r1 - delta)]
        return out + ([Sphere(region.r0 + delta, region.r1)] if region.r0 + delta < region.r1 else [])
    if isinstance(region, Cube):
        return [Cube(tuple(v - delta * (j == i) for j, v in enumerate(region.r))) for i in range(region.dim)]
    if isinstance(region, Cylinder):
        return [Cylinder(region.r0 + delta, region.r1, region.h), Cylinder(region.r0, region.r1 - delta, region.h),
                Cylinder(region.r0, region.r1, region.h - delta)]
    return [Cone(region.a0 + delta, region.a1, region.h), Cone(region.a0, region.a1 - delta, region.h),
            Cone(region.a0, region.a1, region.h - delta)]


@pytest.mark.parametrize("kind", KINDS, ids=[k.value for k in KINDS])
def test_no_smaller_region_of_the_type_in_the_frame_encloses_the_points(kind, rng):
    pts = _cloud(kind, rng)
    got = fit(kind, pts)
    # tightening any one parameter loses a point
    for smaller in _tighter(got, 1e-6):
        if smaller.spec_params() != got.spec_params():
            assert not smaller.contains(pts, tol=0.0).all()
    # and random enclosing candidates of the type are never smaller
    candidates = (_random_candidate(kind, rng) for _ in range(3000))
    enclosing = [c.volume() for c in candidates if c.contains(pts, tol=0.0).all()]
    assert enclosing and min(enclosing) >= got.volume()


def _random_candidate(kind, rng):
    if kind is RegionKind.SPHERE:
        r0 = rng.uniform(0, 0.2)
        return Sphere(r0, r0 + rng.uniform(0, 1.5))
    if kind is RegionKind.CUBE:
        return Cube(tuple(rng.uniform(0, 1.2, 3)))
    if kind is RegionKind.CYLINDER:
        r0 = rng.uniform(0, 0.05)
        return Cylinder(r0, r0 + rng.uniform(0, 0.6), rng.uniform(0, 1.6))
    a0 = rng.uniform(0, 0.05)
    return Cone(a0, a0 + rng.uniform(0, 1.2), rng.uniform(0, 1.6))


def test_margin_widens_every_length_bound(rng):
    pts = Cylinder(0.1, 0.4, 0.3).sample(rng, 100)
    tight, loose = fit(RegionKind.CYLINDER, pts), fit(RegionKind.CYLINDER, pts, margin=0.01)
    assert loose.r0 == pytest.approx(tight.r0 - 0.01)
    assert loose.r1 == pytest.approx(tight.r1 + 0.01)
    assert loose.h == pytest.approx(tight.h + 0.01)
    assert fit(RegionKind.SPHERE, [[0.0, 0.0, 0.005]], margin=0.01).r0 == 0.0  # clipped at 0
    cone = fit(RegionKind.CONE, [[0.0, 0.1, 1.0]], margin=0.1, angle_margin=0.05)
    assert (cone.a0, cone.a1, cone.h) == pytest.approx((math.atan(0.1) - 0.05, math.atan(0.1) + 0.05, 1.1))


def test_a_single_point_fits_a_degenerate_region_of_zero_volume():
    got = fit(RegionKind.SPHERE, [0.0, 0.3, 0.4])
    assert (got.r0, got.r1) == pytest.approx((0.5, 0.5))
    assert got.volume() == 0.0
    assert got.contains([0.0, 0.3, 0.4])


def test_points_below_the_base_are_infeasible_in_this_frame():
    below = [[0.1, 0.0, 0.2], [0.0, 0.1, -0.05]]
    for kind in (RegionKind.CYLINDER, RegionKind.CONE):
        with pytest.raises(InfeasibleFit, match="below the region's base"):
            fit(kind, below)
        assert fit_volume(kind, below) == math.inf
    assert fit_volume(RegionKind.SPHERE, below) == pytest.approx(fit(RegionKind.SPHERE, below).volume())
    with pytest.raises(InfeasibleFit, match="base plane"):
        fit(RegionKind.CONE, [[0.1, 0.0, 0.0], [0.0, 0.2, 0.0]])


def test_cone_points_in_the_base_plane_give_an_unbounded_cone():
    got = fit(RegionKind.CONE, [[0.0, 0.0, 0.5], [0.3, 0.0, 0.0]])
    assert got.a1 == pytest.approx(math.pi / 2)
    assert fit_volume(RegionKind.CONE, [[0.0, 0.0, 0.5], [0.3, 0.0, 0.0]]) == math.inf


def test_apex_points_fit_any_cone():
    got = fit(RegionKind.CONE, [[0.0, 0.0, 0.0], [0.0, 0.1, 0.1]])
    assert got.a0 == pytest.approx(math.pi / 4) and got.a1 == pytest.approx(math.pi / 4)
    assert got.contains([0.0, 0.0, 0.0])


def test_direction_cone_fit_uses_angles_only(rng):
    axes = DirectionCone(math.radians(10), math.radians(35)).sample(rng, 200) * rng.uniform(0.5, 2, (200, 1))
    edge = np.array([[math.sin(math.radians(10)), 0.0, math.cos(math.radians(10))],
                     [0.0, 3 * math.sin(math.radians(35)), 3 * math.cos(math.radians(35))]])
    got = fit(RegionKind.CONE, np.vstack([axes, edge]), directions=True)
    assert isinstance(got, DirectionCone)
    assert (got.a0, got.a1) == pytest.approx((math.radians(10), math.radians(35)), abs=1e-12)
    upside_down = fit(RegionKind.CONE, [[0.0, 0.0, -1.0], [0.1, 0.0, -1.0]], directions=True, angle_margin=0.5)
    assert upside_down.a1 == math.pi


def test_fit_in_other_dimensions():
    joints = np.array([[0.1, -0.2], [0.3, 0.05], [-0.25, 0.1]])  # e.g. H1.theta[0, 1]
    assert fit(RegionKind.CUBE, joints).r == pytest.approx((0.3, 0.2))
    assert fit(RegionKind.SPHERE, joints).dim == 2
    with pytest.raises(ValueError, match="n ≥ 3"):
        fit(RegionKind.CYLINDER, joints)


def test_bad_inputs_are_value_errors():
    with pytest.raises(ValueError, match="non-empty"):
        fit(RegionKind.SPHERE, np.zeros((0, 3)))
    with pytest.raises(ValueError, match="finite"):
        fit(RegionKind.CUBE, [[np.nan, 0.0, 0.0]])
    with pytest.raises(ValueError, match="margins"):
        fit(RegionKind.CUBE, [[0.0, 0.0, 0.0]], margin=-1.0)
