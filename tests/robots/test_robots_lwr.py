"""The authored KUKA LWR 4 arms of kuka-schunk match the published DH table and limits."""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin
import pytest

from robots_helpers import frame_pose, set_joints

# Published numbers (shared/facts/robots.md), written out here as the specification.
DH_D = (0.3105, 0.0, 0.4, 0.0, 0.39, 0.0, 0.078)
DH_ALPHA = (math.pi / 2, -math.pi / 2, -math.pi / 2, math.pi / 2, math.pi / 2, -math.pi / 2, 0.0)
LIMITS_DEG = (170, 120, 170, 120, 170, 120, 170)
VELOCITY_DEG_S = (110, 110, 128, 128, 204, 184, 184)
TORQUE_NM = (176, 176, 100, 100, 100, 38, 38)
PANDA_UPPER = (2.8973, 1.7628, 2.8973, -0.0698, 2.8973, 3.7525, 2.8973)
ARMS = ("H1", "H2")


def dh_flange(q) -> np.ndarray:
    """Flange pose in the arm base frame: product of standard DH transforms (a = 0)."""
    out = np.eye(4)
    for theta, d, alpha in zip(q, DH_D, DH_ALPHA):
        ct, st, ca, sa = math.cos(theta), math.sin(theta), math.cos(alpha), math.sin(alpha)
        out = out @ np.array([[ct, -st * ca, st * sa, 0.0],
                              [st, ct * ca, -ct * sa, 0.0],
                              [0.0, sa, ca, d],
                              [0.0, 0.0, 0.0, 1.0]])
    return out


def arm_joints(arm: str) -> list[str]:
    return [f"{arm}_a{i}" for i in range(1, 8)]


@pytest.mark.parametrize("arm", ARMS)
def test_flange_pose_equals_dh_product_for_random_joints(kuka_model, arm):
    rng = np.random.default_rng(7)
    limits = np.radians(LIMITS_DEG)
    for _ in range(200):
        q_arm = rng.uniform(-limits, limits)
        q = set_joints(kuka_model, dict(zip(arm_joints(arm), q_arm)))
        base = frame_pose(kuka_model, q, f"{arm}_link0")
        flange = frame_pose(kuka_model, q, f"{arm}_flange")
        relative = (base.inverse() * flange).homogeneous
        np.testing.assert_allclose(relative, dh_flange(q_arm), atol=1e-9)


@pytest.mark.parametrize("arm", ARMS)
def test_zero_pose_is_straight_up_the_base_axis(kuka_model, arm):
    q = set_joints(kuka_model, {})
    base = frame_pose(kuka_model, q, f"{arm}_link0")
    points = {n: (base.inverse() * frame_pose(kuka_model, q, n)).translation
              for n in (f"{arm}_link2", f"{arm}_link4", f"{arm}_link6", f"{arm}_flange")}
    np.testing.assert_allclose(points[f"{arm}_link2"], [0, 0, 0.3105], atol=1e-12)
    np.testing.assert_allclose(points[f"{arm}_link4"], [0, 0, 0.7105], atol=1e-12)
    np.testing.assert_allclose(points[f"{arm}_link6"], [0, 0, 1.1005], atol=1e-12)
    np.testing.assert_allclose(points[f"{arm}_flange"], [0, 0, 1.1785], atol=1e-12)


@pytest.mark.parametrize("arm", ARMS)
def test_joint_axes_at_zero_pose_are_z_minus_y_z_plus_y_z_minus_y_z(kuka_model, arm):
    q = set_joints(kuka_model, {})
    base = frame_pose(kuka_model, q, f"{arm}_link0")
    expected = ([0, 0, 1], [0, -1, 0], [0, 0, 1], [0, 1, 0], [0, 0, 1], [0, -1, 0], [0, 0, 1])
    for name, axis in zip(arm_joints(arm), expected):
        jid = kuka_model.getJointId(name)
        # turning the joint a little turns its child link about the axis (in the base frame)
        q_plus = q.copy()
        q_plus[kuka_model.joints[jid].idx_q] = 1e-6
        child = f"{arm}_link{int(name[-1])}"
        r0 = (base.inverse() * frame_pose(kuka_model, q, child)).rotation
        r1 = (base.inverse() * frame_pose(kuka_model, q_plus, child)).rotation
        omega = pin.log3(r1 @ r0.T) / 1e-6
        np.testing.assert_allclose(omega, axis, atol=1e-6, err_msg=name)


@pytest.mark.parametrize("arm", ARMS)
def test_limits_are_the_lwr_ones_not_panda_or_swapped(kuka_model, arm):
    for i, name in enumerate(arm_joints(arm)):
        jid = kuka_model.getJointId(name)
        iq, iv = kuka_model.joints[jid].idx_q, kuka_model.joints[jid].idx_v
        assert kuka_model.upperPositionLimit[iq] == pytest.approx(math.radians(LIMITS_DEG[i]), abs=1e-8)
        assert kuka_model.lowerPositionLimit[iq] == pytest.approx(-math.radians(LIMITS_DEG[i]), abs=1e-8)
        assert kuka_model.upperPositionLimit[iq] != pytest.approx(PANDA_UPPER[i], abs=1e-3)
        assert kuka_model.velocityLimit[iv] == pytest.approx(math.radians(VELOCITY_DEG_S[i]), rel=1e-5)
        assert kuka_model.effortLimit[iv] == pytest.approx(TORQUE_NM[i])
    # ±170° on the odd joints A1, A3, A5, A7 and ±120° on A2, A4, A6, not the swapped pattern
    uppers = [kuka_model.upperPositionLimit[kuka_model.joints[kuka_model.getJointId(n)].idx_q]
              for n in arm_joints(arm)]
    assert min(uppers[0::2]) > max(uppers[1::2])


def test_every_moving_body_has_a_physical_inertia_and_each_arm_weighs_like_an_lwr(kuka_model):
    for jid in range(1, kuka_model.njoints):
        inertia = kuka_model.inertias[jid]
        moments = np.linalg.eigvalsh(inertia.inertia)
        assert inertia.mass > 0.0, kuka_model.names[jid]
        assert moments.min() > 0.0 and moments[0] + moments[1] >= moments[2] * (1 - 1e-9), kuka_model.names[jid]
    # joints A1..A7 carry links 1..7 (A7 also the palm; the base is fixed to the mount): LWR 4 ≈ 16 kg
    arm_mass = sum(kuka_model.inertias[kuka_model.getJointId(f"H1_a{i}")].mass for i in range(1, 8))
    assert 12.0 < arm_mass < 20.0
