"""Exact uniform sampling and volume of every region type.

Volumes are checked against Monte-Carlo (hit rate of uniform points in an enclosing
box, an estimate independent of the formulas). Uniformity is a χ² test: samples are
binned into cells (radius/angle × height bands, azimuth sectors, box cells) whose
expected share is the cell's volume, computed from sub-regions of the same type; the
same test rejects the naive samplers that a shortcut would use, so it has the power
to catch a biased sampler. Seeds are fixed; the threshold is p > 1e-3.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from regions_catalogue import BOUNDED, DIRECTIONS, bounding_box
from scipy import stats

from stratgraph_cli.regions import Cone, Cube, Cylinder, DirectionCone, Sphere

SAMPLES = 40000
P_MIN = 1e-3


def _bands(lo, hi, count=6):
    return np.linspace(lo, hi, count + 1)


def _cells(region):
    """(statistics of points → cell index, expected volume per cell) for ``region``."""
    if isinstance(region, Sphere):
        edges = _bands(region.r0, region.r1)
        vols = np.array([Sphere(a, b, region.dim).volume() for a, b in zip(edges[:-1], edges[1:])])
        return lambda x: _digitize(np.linalg.norm(x, axis=1), edges), vols
    if isinstance(region, Cube):
        k = 4
        r = np.array(region.r)

        def index(x):
            ijk = np.clip(((x + r) / (2 * r) * k).astype(int), 0, k - 1)
            return np.ravel_multi_index(ijk.T, (k,) * region.dim)

        return index, np.full(k**region.dim, region.volume() / k**region.dim)
    if isinstance(region, Cylinder):
        radial = lambda x: np.linalg.norm(x[:, :-1], axis=1)  # noqa: E731
        edges = _bands(region.r0, region.r1, 5)
        return _height_grid(region, radial, edges, lambda a, b, z: Cylinder(a, b, z, region.dim))
    if isinstance(region, Cone):
        angle = lambda x: np.arctan2(np.linalg.norm(x[:, :-1], axis=1), x[:, -1])  # noqa: E731
        return _height_grid(region, angle, _bands(region.a0, region.a1, 5), lambda a, b, z: Cone(a, b, z, region.dim))
    a_edges = _bands(region.a0, min(region.a1, math.pi), 8)
    vols = np.array([DirectionCone(a, b, region.dim).volume() for a, b in zip(a_edges[:-1], a_edges[1:])])
    return lambda x: _digitize(np.arctan2(np.linalg.norm(x[:, :-1], axis=1), x[:, -1]), a_edges), vols


def _height_grid(region, statistic, edges, sub_region):
    """Cells ``edges[i] ≤ statistic < edges[i+1]`` × four height bands, volumes from sub-regions."""
    z_edges = _bands(0.0, region.h, 4)
    vols = np.array(
        [
            sub_region(a, b, z1).volume() - sub_region(a, b, z0).volume()
            for a, b in zip(edges[:-1], edges[1:])
            for z0, z1 in zip(z_edges[:-1], z_edges[1:])
        ]
    )
    return lambda x: _digitize(statistic(x), edges) * 4 + _digitize(x[:, -1], z_edges), vols


def _digitize(values, edges):
    return np.clip(np.searchsorted(edges, values, side="right") - 1, 0, len(edges) - 2)


def chi2_pvalue(region, samples) -> float:
    index, vols = _cells(region)
    counts = np.bincount(index(samples), minlength=len(vols))
    expected = vols / vols.sum() * len(samples)
    return float(stats.chisquare(counts, expected).pvalue)


def azimuth_pvalue(samples) -> float:
    """Rotational symmetry about the axis: the azimuth in the (x0, x1) plane is uniform."""
    phi = np.arctan2(samples[:, 1], samples[:, 0])
    return float(stats.kstest(phi, stats.uniform(-math.pi, 2 * math.pi).cdf).pvalue)


ALL = {**BOUNDED, **DIRECTIONS}


@pytest.mark.parametrize("name", list(ALL))
def test_samples_are_uniform_and_inside(name):
    region = ALL[name]
    rng = np.random.default_rng(7)
    samples = region.sample(rng, SAMPLES)
    assert samples.shape == (SAMPLES, region.dim)
    assert region.contains(samples).all()
    assert chi2_pvalue(region, samples) > P_MIN
    if region.dim >= 3 and not isinstance(region, Cube):
        assert azimuth_pvalue(samples) > P_MIN


def _naive(region, rng, count):
    """The biased shortcuts: radius, height or cos-angle drawn uniformly."""
    n = region.dim
    u = rng.random(count)
    w = rng.standard_normal((count, n - 1))
    w /= np.linalg.norm(w, axis=1, keepdims=True)
    if isinstance(region, Sphere):
        d = rng.standard_normal((count, n))
        return d / np.linalg.norm(d, axis=1, keepdims=True) * (region.r0 + u * (region.r1 - region.r0))[:, None]
    if isinstance(region, Cylinder):
        s = region.r0 + u * (region.r1 - region.r0)
        return np.c_[w * s[:, None], rng.random(count) * region.h]
    if isinstance(region, Cone):
        z = u * region.h
        s = z * np.tan(region.a0 + rng.random(count) * (region.a1 - region.a0))
        return np.c_[w * s[:, None], z]
    theta = region.a0 + u * (min(region.a1, math.pi) - region.a0)
    return np.c_[w * np.sin(theta)[:, None], np.cos(theta)]


@pytest.mark.parametrize("name", ["sphere-shell-3d", "cylinder-annulus-3d", "cone-hollow-3d", "dircone-band-3d"])
def test_uniformity_test_rejects_naive_samplers(name):
    region = ALL[name]
    samples = _naive(region, np.random.default_rng(7), SAMPLES)
    assert region.contains(samples).all()
    assert chi2_pvalue(region, samples) < 1e-6


@pytest.mark.parametrize("name", list(BOUNDED))
def test_volume_matches_monte_carlo(name):
    region = BOUNDED[name]
    lo, hi = bounding_box(region)
    rng = np.random.default_rng(11)
    count = 400000
    pts = rng.uniform(lo, hi, size=(count, region.dim))
    hit = region.contains(pts, tol=0.0).mean()
    box = float(np.prod(hi - lo))
    stderr = box * math.sqrt(hit * (1 - hit) / count)
    assert region.volume() == pytest.approx(box * hit, abs=5 * stderr)


@pytest.mark.parametrize("name", list(DIRECTIONS))
def test_solid_angle_matches_monte_carlo(name):
    region = DIRECTIONS[name]
    rng = np.random.default_rng(12)
    count = 400000
    d = rng.standard_normal((count, region.dim))
    hit = region.contains(d, tol=0.0).mean()
    area = 2 * math.pi ** (region.dim / 2) / math.gamma(region.dim / 2)
    stderr = area * math.sqrt(hit * (1 - hit) / count)
    assert region.volume() == pytest.approx(area * hit, abs=5 * stderr)


def test_closed_form_volumes():
    assert Sphere(1.0, 2.0).volume() == pytest.approx(4 / 3 * math.pi * 7)
    assert Sphere(0.0, 1.0, dim=2).volume() == pytest.approx(math.pi)
    assert Cube((1.0, 2.0, 0.5)).volume() == pytest.approx(8.0)
    assert Cylinder(1.0, 2.0, 3.0).volume() == pytest.approx(math.pi * 3 * 3)
    assert Cone(0.0, math.pi / 4, 2.0).volume() == pytest.approx(math.pi * 8 / 3)
    assert DirectionCone(0.0, math.pi / 3).volume() == pytest.approx(2 * math.pi * 0.5)
    assert DirectionCone(0.0, math.pi).volume() == pytest.approx(4 * math.pi)
    assert DirectionCone(0.0, math.pi / 2, dim=2).volume() == pytest.approx(math.pi)  # an arc of the circle


def test_unbounded_cone_has_infinite_volume_and_refuses_to_sample():
    wide = Cone(0.0, math.radians(95), 1.0)
    assert wide.volume() == math.inf
    with pytest.raises(ValueError, match="unbounded"):
        wide.sample(np.random.default_rng(0), 3)


def test_sampling_is_reproducible_from_the_seed(region):
    a = region.sample(np.random.default_rng(3), 50)
    b = region.sample(np.random.default_rng(3), 50)
    assert np.array_equal(a, b)
    assert region.sample(np.random.default_rng(3), 0).shape == (0, region.dim)
