"""Table I parameter rules and building regions from the RegionSpec contract."""

from __future__ import annotations

import math
import re

import pytest

from stratgraph_cli.model.constraints import Quantity, RegionKind, RegionSpec
from stratgraph_cli.regions import Cone, Cube, Cylinder, DirectionCone, Sphere, region_from_spec, validate_params

VALID = [
    (RegionKind.SPHERE, {"r0": 0.0, "r1": 0.25}),
    (RegionKind.CUBE, {"r": (0.1, 0.0, 2.0)}),
    (RegionKind.CUBE, {"r": [1.0]}),
    (RegionKind.CONE, {"a0": 0.0, "a1": math.radians(30), "h": 1.0}),
    (RegionKind.CONE, {"a0": math.radians(70), "a1": math.radians(360), "h": 0.0}),
    (RegionKind.CYLINDER, {"r0": 0.0, "r1": 0.04, "h": 0.1}),
]


@pytest.mark.parametrize(("kind", "params"), VALID)
def test_valid_parameters_have_no_problems(kind, params):
    assert validate_params(kind, params) == []
    assert validate_params(kind, tuple(params.items())) == []


INVALID = [
    (RegionKind.SPHERE, {"r0": 0.5, "r1": 0.5}, "r1 > r0"),
    (RegionKind.SPHERE, {"r0": -0.1, "r1": 0.5}, "r0 must be ≥ 0"),
    (RegionKind.SPHERE, {"r1": 0.5}, "needs parameter 'r0'"),
    (RegionKind.SPHERE, {"r0": 0.0, "r1": 0.5, "h": 1.0}, "no parameter 'h'"),
    (RegionKind.SPHERE, {"r0": 0.0, "r1": math.inf}, "finite"),
    (RegionKind.SPHERE, {"r0": "a", "r1": 1.0}, "must be a number"),
    (RegionKind.CUBE, {"r": ()}, "non-empty list"),
    (RegionKind.CUBE, {"r": 0.5}, "non-empty list"),
    (RegionKind.CUBE, {"r": (0.1, -0.2)}, r"r\[1\]"),
    (RegionKind.CONE, {"a0": 0.5, "a1": 0.5, "h": 1.0}, "a1 > a0"),
    (RegionKind.CONE, {"a0": 0.0, "a1": 7.0, "h": 1.0}, "≤ 360°"),
    (RegionKind.CONE, {"a0": math.pi, "a1": 4.0, "h": 1.0}, "< 180°"),
    (RegionKind.CONE, {"a0": 0.0, "a1": 1.0, "h": -1.0}, "h must be ≥ 0"),
    (RegionKind.CYLINDER, {"r0": 0.2, "r1": 0.1, "h": 1.0}, "r1 > r0"),
]


@pytest.mark.parametrize(("kind", "params", "message"), INVALID)
def test_invalid_parameters_are_reported(kind, params, message):
    problems = validate_params(kind, params)
    assert problems and any(re.search(message, p) for p in problems), problems


def test_dimension_rules_of_table_one():
    assert validate_params(RegionKind.CYLINDER, {"r0": 0, "r1": 1, "h": 1}, dim=2)
    assert validate_params(RegionKind.SPHERE, {"r0": 0, "r1": 1}, dim=1)
    assert validate_params(RegionKind.CONE, {"a0": 0, "a1": 1, "h": 1}, dim=2) == []
    assert "2 half-extents" in validate_params(RegionKind.CUBE, {"r": (1, 1)}, dim=3)[0]


def test_quantity_rules():
    wide = {"a0": math.radians(100), "a1": math.radians(170), "h": 1.0}
    assert validate_params(RegionKind.CONE, wide) == []
    assert validate_params(RegionKind.CONE, wide, quantity=Quantity.ORIENTATION) == []
    assert "needs a0 < 90°" in validate_params(RegionKind.CONE, wide, quantity=Quantity.FORCE)[0]
    assert "3 dimensions" in validate_params(RegionKind.SPHERE, {"r0": 0, "r1": 1}, 4, Quantity.ORIENTATION)[0]


def _spec(kind, **params):
    return RegionSpec(kind, tuple(params.items()))


def test_region_from_spec_builds_each_type():
    assert region_from_spec(_spec(RegionKind.SPHERE, r0=0.25, r1=2.0)) == Sphere(0.25, 2.0)
    assert region_from_spec(_spec(RegionKind.CUBE, r=(0.1, 0.2))) == Cube((0.1, 0.2))
    assert region_from_spec(_spec(RegionKind.CYLINDER, r0=0.0, r1=0.04, h=0.1)) == Cylinder(0.0, 0.04, 0.1)
    cone = _spec(RegionKind.CONE, a0=0.0, a1=0.5, h=1.0)
    assert region_from_spec(cone) == Cone(0.0, 0.5, 1.0)
    assert region_from_spec(cone, Quantity.ORIENTATION) == DirectionCone(0.0, 0.5)
    assert region_from_spec(_spec(RegionKind.SPHERE, r0=0.0, r1=1.0), dim=7).dim == 7


def test_region_round_trips_through_its_spec():
    for region in (Sphere(0.1, 0.2), Cube((1.0, 2.0, 3.0)), Cone(0.1, 0.4, 0.3), Cylinder(0.0, 0.1, 0.2)):
        assert region_from_spec(region.to_spec(named="x.y")) == region
    assert region_from_spec(DirectionCone(0.2, 1.0).to_spec(), Quantity.ORIENTATION) == DirectionCone(0.2, 1.0)


def test_bad_specs_raise_one_clear_value_error():
    with pytest.raises(ValueError, match=r"invalid Sphere \(cup.opening\): Sphere needs r1 > r0"):
        region_from_spec(RegionSpec(RegionKind.SPHERE, (("r0", 1.0), ("r1", 0.5)), named="cup.opening"))
    with pytest.raises(ValueError, match="2 half-extents but the constrained value has 3 dimensions"):
        region_from_spec(_spec(RegionKind.CUBE, r=(0.1, 0.1)), Quantity.ORIENTATION)
    with pytest.raises(ValueError, match="a Cone on position is a solid cone above z = 0 and needs a0 < 90°"):
        region_from_spec(_spec(RegionKind.CONE, a0=math.radians(100), a1=math.radians(120), h=1.0))
    # the same cone is fine on a direction
    wide = _spec(RegionKind.CONE, a0=math.radians(100), a1=math.radians(120), h=1.0)
    assert region_from_spec(wide, Quantity.ORIENTATION) == DirectionCone(math.radians(100), math.radians(120))
