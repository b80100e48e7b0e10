"""The planning margin: the strategy's regions drawn in, its conditions and joints untouched."""

from __future__ import annotations

import math

import numpy as np
import pytest

from stratgraph_cli import resources
from stratgraph_cli.execute.margin import OBJECT_SHARE, about_object, inset
from stratgraph_cli.execute.monitor import Monitor
from stratgraph_cli.model.constraints import Quantity, RegionKind
from stratgraph_cli.pipeline import Task


@pytest.fixture(scope="module")
def task():
    return Task.create(resources.strategies_dir() / "force_grasp_barrett.sg", "ur5-barrett")


def _pairs(a, b):
    for arc_a, arc_b in zip(a.arcs, b.arcs):
        assert (arc_a.source, arc_a.target, arc_a.intervals) == (arc_b.source, arc_b.target, arc_b.intervals)
        yield from zip(arc_a.constraints, arc_b.constraints)


def test_every_position_and_orientation_region_is_drawn_in(task):
    drawn = inset(task.tdcsp, 0.003, math.radians(2))
    cylinders = cones = 0
    for c, d in _pairs(task.tdcsp, drawn):
        kind, p, q = c.region.kind, c.region.param_dict, d.region.param_dict
        if c.obj.quantity is Quantity.POSITION and kind is RegionKind.CYLINDER:
            cylinders += 1
            radial = max(0.003, OBJECT_SHARE * p["r1"]) if about_object(c) else 0.003
            assert q["r1"] == pytest.approx(p["r1"] - radial) and q["h"] == pytest.approx(p["h"] - 0.006)
            assert q["r0"] == (pytest.approx(p["r0"] + 0.003) if p["r0"] > 0 else 0.0)
            # the base raised by the margin, in the region's own frame
            lift = np.linalg.inv(c.region.frame.offset.matrix()) @ d.region.frame.offset.matrix()
            np.testing.assert_allclose(lift[:3, 3], [0, 0, 0.003], atol=1e-12)
        elif c.obj.quantity is Quantity.ORIENTATION and kind is RegionKind.CONE:
            cones += 1
            if p["a1"] < math.pi - 1e-9:
                assert q["a1"] == pytest.approx(p["a1"] - math.radians(2))
            else:
                assert q["a0"] == pytest.approx(p["a0"] + math.radians(2)) and q["a1"] == p["a1"]
        elif kind is RegionKind.SPHERE:
            radial = max(0.003, OBJECT_SHARE * p["r1"]) if about_object(c) else 0.003
            assert q["r1"] == pytest.approx(p["r1"] - radial)
        elif kind is RegionKind.CUBE and c.obj.quantity is Quantity.POSITION:
            assert np.allclose(q["r"], np.asarray(p["r"]) - 0.003)
        else:  # force conditions and joint regions (the grasp's spread) as written
            assert d == c
    assert cylinders >= 5 and cones >= 2
    assert drawn.conditions == task.tdcsp.conditions  # the sensed force condition as written


def test_a_tip_s_region_about_the_object_is_drawn_in_by_a_share_of_its_radius(task):
    """The hand's 20 mm cylinder about the box while the fingers close is planned 10 mm wide
    (the box moves under the hand as they close); the fingertips' regions keep the margin."""
    drawn = inset(task.pieces[0] if task.pieces else task.tdcsp, 0.003, 0.0, 0.5)
    seen = set()
    for c, d in _pairs(task.pieces[0] if task.pieces else task.tdcsp, drawn):
        if c.obj.quantity is Quantity.POSITION and c.region.kind is RegionKind.CYLINDER:
            seen.add(about_object(c))
            expected = 0.5 * c.region.param("r1") if about_object(c) else c.region.param("r1") - 0.003
            assert d.region.param("r1") == pytest.approx(expected)
    assert seen == {True, False}
    assert not inset(task.tdcsp, 0.003, 0.0, 0.0).arcs == inset(task.tdcsp, 0.003, 0.0, 0.5).arcs


def test_a_region_the_margin_would_empty_is_kept(task):
    drawn = inset(task.tdcsp, 0.2, 0.0)  # wider than the 10-20 mm cylinders
    for c, d in _pairs(task.tdcsp, drawn):
        if c.region.kind is RegionKind.CYLINDER and c.region.param("r1") <= 0.2:
            assert d == c


def test_the_monitor_knows_which_nodes_only_a_condition_enters(task):
    monitor = Monitor(task.tdcsp, task.robot, task.scene, task.bindings)
    assert monitor.condition_targets("descending") == {"touched"}
    assert monitor.condition_targets("above") == set()
