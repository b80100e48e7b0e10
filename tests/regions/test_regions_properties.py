"""Properties over random region parameters (hypothesis): the projection realises the
signed distance, lands in the region and is a fixed point there; the scalar and the
vectorised paths agree."""

from __future__ import annotations

import math

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from stratgraph_cli.regions import Cone, Cube, Cylinder, DirectionCone, Sphere

size = st.floats(0.0, 2.0)
angle = st.floats(0.0, math.pi)


@st.composite
def regions(draw):
    kind = draw(st.sampled_from(["sphere", "cube", "cone", "cylinder", "direction"]))
    dim = draw(st.integers(3, 5)) if kind == "cylinder" else draw(st.integers(2, 4))
    if kind == "sphere":
        a, b = sorted((draw(size), draw(size)))
        return Sphere(a, b, dim)
    if kind == "cube":
        return Cube(tuple(draw(size) for _ in range(draw(st.integers(1, 4)))))
    if kind == "cylinder":
        a, b = sorted((draw(size), draw(size)))
        return Cylinder(a, b, draw(size), dim)
    if kind == "cone":
        a, b = sorted((draw(st.floats(0.0, math.pi / 2 - 1e-3)), draw(st.floats(0.0, 2.0))))
        return Cone(a, b, draw(size), dim)
    a, b = sorted((draw(angle), draw(angle)))
    return DirectionCone(a, b, dim)


@settings(max_examples=300, deadline=None)
@given(regions(), st.integers(0, 2**32 - 1))
def test_projection_realises_the_distance_and_paths_agree(region, seed):
    rng = np.random.default_rng(seed)
    pts = rng.normal(scale=1.5, size=(20, region.dim))
    d, g = region.distance_and_gradient(pts)
    proj = region.project(pts)
    assert np.all(np.isfinite(d)) and np.all(np.isfinite(g))
    assert region.contains(proj, tol=1e-9).all()
    assert np.allclose(region.project(proj), proj, atol=1e-9)
    if isinstance(region, DirectionCone):
        unit = pts / np.linalg.norm(pts, axis=1, keepdims=True)
        moved = np.arccos(np.clip(np.sum(unit * proj, axis=1), -1.0, 1.0))
    else:
        moved = np.linalg.norm(pts - proj, axis=1)
    assert np.allclose(moved, np.maximum(d, 0.0), atol=1e-7)
    for i, row in enumerate(pts.tolist()):
        d1, g1 = region.distance_and_gradient_one(row)
        assert math.isclose(d1, d[i], abs_tol=1e-12)
        assert math.isclose(region.distance_one(row), d[i], abs_tol=1e-12)
        assert np.allclose(g1, g[i], atol=1e-9)
        assert np.allclose(region.project_one(row), proj[i], atol=1e-12)
