"""Compiled domain constraints: distances match the scene's own kinematics, and the joint
gradients match finite differences (objects held by the arm, regions in moving frames)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from stratgraph_cli.model.constraints import (
    ConstrainedObject, DomainConstraint, FrameRef, Quantity, RegionKind, RegionSpec,
)
from stratgraph_cli.planning.evaluation import (
    DirectionConeEvaluator, JointEvaluator, PositionEvaluator, RotationCubeEvaluator,
)
from stratgraph_cli.planning.space import PlanningSpace
from stratgraph_cli.pose import Pose
from stratgraph_cli.regions import region_from_spec


def _constraint(subject, quantity, kind, params, frame=FrameRef(), frame_name=None, indices=None):
    return DomainConstraint(ConstrainedObject(subject, quantity, frame_name, indices), RegionSpec(kind, params, frame))


CASES = {
    "bottle opening in a sphere at world": _constraint(
        "bottle", Quantity.POSITION, RegionKind.SPHERE, (("r0", 0.2), ("r1", 0.3)), frame_name="opening"),
    "H1 tip in a cylinder at the glass": _constraint(
        "H1", Quantity.POSITION, RegionKind.CYLINDER, (("r0", 0.0), ("r1", 0.05), ("h", 0.1)), FrameRef("cup", "opening")),
    "bottle axis in a cone at world": _constraint(
        "bottle", Quantity.ORIENTATION, RegionKind.CONE, (("a0", math.radians(70)), ("a1", math.radians(120)), ("h", 1.0))),
    "bottle rotation in a cube": _constraint(
        "bottle", Quantity.ORIENTATION, RegionKind.CUBE, (("r", (0.1, 0.1, 0.1)),), FrameRef(None, None, Pose(rpy=(0.3, 0.0, 0.2)))),
    "H1 joints 0 and 3 in a cube": _constraint(
        "H1", Quantity.JOINTS, RegionKind.CUBE, (("r", (0.1, 0.2)),), indices=(0, 3)),
}


@pytest.fixture(scope="module")
def space(pour_tdcsp, panda, panda_scene):
    return PlanningSpace(pour_tdcsp, panda, panda_scene)


@pytest.mark.parametrize("name", sorted(CASES))
def test_gradient_matches_finite_differences(space, name):
    evaluator = space.compile(CASES[name])
    rng = np.random.default_rng(3)
    kin = space.kin
    checked = 0
    for _ in range(6):
        q = space.random_configuration(rng)
        kin.update(q, jacobians=True)
        d, row = evaluator.distance_and_row(kin)
        numeric = np.zeros_like(row)
        h = 1e-6
        for i in range(len(q)):
            dq = np.zeros_like(q)
            dq[i] = h
            kin.update(q + dq)
            up = evaluator.distance(kin)
            kin.update(q - dq)
            numeric[i] = (up - evaluator.distance(kin)) / (2 * h)
        if abs(d) < 1e-3:  # too close to a kink of the distance function
            continue
        np.testing.assert_allclose(row, numeric, atol=2e-5, rtol=1e-4)
        checked += 1
    assert checked >= 3


def test_distances_agree_with_the_scene_kinematics(space, panda_scene):
    """The evaluator's value equals the one computed from Scene.frame_pose and the region."""
    rng = np.random.default_rng(5)
    position = space.compile(CASES["bottle opening in a sphere at world"])
    in_cup = space.compile(CASES["H1 tip in a cylinder at the glass"])
    cone = space.compile(CASES["bottle axis in a cone at world"])
    assert isinstance(position, PositionEvaluator) and isinstance(cone, DirectionConeEvaluator)
    sphere = region_from_spec(CASES["bottle opening in a sphere at world"].region)
    cylinder = region_from_spec(CASES["H1 tip in a cylinder at the glass"].region)
    for _ in range(5):
        q = space.random_configuration(rng)
        full = space.kin.full(q)
        space.kin.update(q)
        opening = panda_scene.frame_pose("bottle", "opening", full)[:3, 3]
        assert position.distance(space.kin) == pytest.approx(float(sphere.distance(opening)), abs=1e-9)
        tip = panda_scene.frame_pose("H1", None, full)[:3, 3]
        cup = panda_scene.frame_pose("cup", "opening", full)
        local = np.linalg.solve(cup, np.append(tip, 1.0))[:3]
        assert in_cup.distance(space.kin) == pytest.approx(float(cylinder.distance(local)), abs=1e-9)
        axis = panda_scene.object_pose("bottle", full)[:3, :3] @ np.array(panda_scene.object("bottle").type.axis)
        angle = math.acos(max(-1.0, min(1.0, axis[2])))
        expected = max(math.radians(70) - angle, angle - math.radians(120))
        assert cone.distance(space.kin) == pytest.approx(expected, abs=1e-9)


def test_kinds_and_unplanned_quantities(space):
    assert isinstance(space.compile(CASES["bottle rotation in a cube"]), RotationCubeEvaluator)
    assert isinstance(space.compile(CASES["H1 joints 0 and 3 in a cube"]), JointEvaluator)
    force = _constraint("H1", Quantity.FORCE, RegionKind.CUBE, (("r", (2.0, 2.0, 50.0)),))
    assert not space.compile(force).plannable


def test_active_joints_are_the_arm_holding_the_bottle(space, panda):
    assert space.manipulators == ("H1",)
    assert space.joint_names == tuple(panda.manipulators["H1"].joints)
