"""Frame helpers and the orientation readings of Cube (rotation vector) and Cone (axis direction)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from stratgraph_cli.pose import Pose
from stratgraph_cli.regions import (
    Cube,
    DirectionCone,
    axis_direction,
    from_region_frame,
    orientation_from_direction,
    orientation_from_region_frame,
    orientation_to_region_frame,
    orientation_to_rotvec,
    orientation_to_rotvec_one,
    rotvec_to_orientation,
    to_region_frame,
    vector_from_region_frame,
    vector_to_region_frame,
)

FRAME = Pose((1.0, 2.0, 3.0), (0.0, 0.0, math.pi / 2)).matrix()  # region frame: shifted, turned 90° about z


def test_positions_move_into_the_region_frame():
    assert to_region_frame([1.0, 3.0, 3.0], FRAME) == pytest.approx([1.0, 0.0, 0.0])
    batch = to_region_frame([[1.0, 2.0, 3.0], [0.0, 2.0, 4.0]], FRAME)
    assert batch == pytest.approx(np.array([[0.0, 0.0, 0.0], [0.0, 1.0, 1.0]]))


def test_free_vectors_only_rotate():
    assert vector_to_region_frame([0.0, 5.0, 0.0], FRAME) == pytest.approx([5.0, 0.0, 0.0])


def test_from_region_frame_inverts_and_poses_are_accepted():
    pose = Pose((0.3, -0.2, 1.0), (0.4, -0.7, 2.0))
    x = np.random.default_rng(0).normal(size=(10, 3))
    R = Rotation.random(10, random_state=1).as_matrix()
    assert from_region_frame(to_region_frame(x, pose), pose) == pytest.approx(x)
    assert to_region_frame(x, pose) == pytest.approx(to_region_frame(x, pose.matrix()))
    assert vector_from_region_frame(vector_to_region_frame(x, pose), pose) == pytest.approx(x)
    assert orientation_from_region_frame(orientation_to_region_frame(R, pose), pose) == pytest.approx(R)


def test_orientations_move_into_the_region_frame():
    R_world = Pose(rpy=(0.0, 0.0, math.pi / 2 + 0.3)).rotation()
    rel = orientation_to_region_frame(R_world, FRAME)
    assert orientation_to_rotvec(rel) == pytest.approx([0.0, 0.0, 0.3])


@pytest.mark.parametrize(
    ("axis", "angle"),
    [((0, 0, 1), 0.3), ((1, 1, 0), 2.0), ((1, -2, 3), math.pi - 1e-4), ((0, 1, 0), math.pi - 0.005), ((1, 0, 0), 1e-9),
     ((1, 2, 2), 0.0)],
)
def test_rotation_vector_of_known_rotations(axis, angle):
    a = np.asarray(axis, float) / np.linalg.norm(axis)
    R = Rotation.from_rotvec(a * angle).as_matrix()
    assert orientation_to_rotvec(R) == pytest.approx(a * angle, abs=1e-9)
    assert orientation_to_rotvec_one(R) == pytest.approx(a * angle, abs=1e-9)
    assert orientation_to_rotvec_one(R.tolist()) == pytest.approx(a * angle, abs=1e-9)
    assert rotvec_to_orientation(a * angle) == pytest.approx(R, abs=1e-12)


def test_rotation_vector_at_a_half_turn_is_either_sign():
    v = orientation_to_rotvec(Rotation.from_rotvec([0.0, math.pi, 0.0]).as_matrix())
    assert np.abs(v) == pytest.approx([0.0, math.pi, 0.0])


def test_log_and_exp_are_inverse_on_random_rotations():
    R = Rotation.random(500, random_state=3).as_matrix()
    v = orientation_to_rotvec(R)
    assert np.all(np.linalg.norm(v, axis=1) <= math.pi + 1e-12)
    assert rotvec_to_orientation(v) == pytest.approx(R, abs=1e-9)
    batch = rotvec_to_orientation(v)  # one vector at a time (the float path) gives the same
    assert np.array([rotvec_to_orientation(one) for one in v]) == pytest.approx(batch, abs=1e-14)
    assert v == pytest.approx(Rotation.from_matrix(R).as_rotvec(), abs=1e-9)
    axes = np.random.default_rng(4).standard_normal((200, 3))
    axes /= np.linalg.norm(axes, axis=1, keepdims=True)
    near_pi = Rotation.from_rotvec(axes * np.linspace(3.10, math.pi, 200)[:, None]).as_matrix()
    for rot in np.concatenate([R[:100], near_pi]):
        assert orientation_to_rotvec_one(rot) == pytest.approx(orientation_to_rotvec(rot), abs=1e-12)


def test_cube_on_orientation_bounds_the_rotation_vector():
    free_yaw = Cube((0.0, 0.0, math.pi))  # D2.2: rotation about z permitted
    fixed = Cube((0.05, 0.05, 0.05))  # D2.1: orientation (nearly) fixed
    yawed = orientation_to_rotvec(Rotation.from_euler("z", 2.5).as_matrix())
    tilted = orientation_to_rotvec(Rotation.from_euler("x", 0.1).as_matrix())
    assert free_yaw.contains(yawed) and not free_yaw.contains(tilted)
    assert not fixed.contains(yawed) and not fixed.contains(tilted)
    assert fixed.contains(orientation_to_rotvec(Rotation.from_euler("xyz", [0.01, -0.02, 0.03]).as_matrix()))


def test_cone_on_orientation_uses_the_object_axis_in_the_region_frame():
    upright = DirectionCone(0.0, math.radians(30))
    tilt40 = Rotation.from_euler("x", 40, degrees=True).as_matrix()
    assert not upright.contains(axis_direction(tilt40))
    assert DirectionCone(0.0, math.radians(45)).contains(axis_direction(tilt40))
    assert upright.distance(axis_direction(tilt40)) == pytest.approx(math.radians(10))
    # an object whose axis is +x in its own frame, turned -90° about y, points up
    turned = Rotation.from_euler("y", -90, degrees=True).as_matrix()
    assert upright.contains(axis_direction(turned, axis=(1.0, 0.0, 0.0)))
    assert not upright.contains(axis_direction(turned))


@pytest.mark.parametrize("direction", [(0, 0, 1), (0, 0, -1), (1, 2, -0.5), (0.3, 0, 0)])
@pytest.mark.parametrize("axis", [(0, 0, 1), (1, 0, 0)])
def test_orientation_from_direction_aligns_the_axis(direction, axis):
    d = np.asarray(direction, float) / np.linalg.norm(direction)
    for spin in (0.0, 1.3):
        R = orientation_from_direction(direction, axis=axis, spin=spin)
        assert R @ R.T == pytest.approx(np.eye(3), abs=1e-12)
        assert np.linalg.det(R) == pytest.approx(1.0)
        assert axis_direction(R, axis) == pytest.approx(d, abs=1e-12)
    plain = orientation_from_direction(direction, axis=axis)
    turned = orientation_from_direction(direction, axis=axis, spin=1.3) @ plain.T
    assert orientation_to_rotvec(turned) == pytest.approx(d * 1.3, abs=1e-12)
