"""The authored Schunk SAH hands of kuka-schunk: 13 DOF, phalanges, finger bases, coupling."""

from __future__ import annotations

import math

import numpy as np
import pytest

from robots_helpers import frame_pose, set_joints

PHALANGES = (0.067816, 0.02998, 0.029)       # proximal, middle, distal (m)
FINGERS = ("thumb", "index", "middle", "ring")
HANDS = ("G1", "G2")
# finger bases in the flange (= palm) frame, m (shared/facts/robots.md)
BASES = {"index": (-0.003, 0.0403, 0.1558), "middle": (-0.003, 0.0, 0.1606), "ring": (-0.003, -0.0403, 0.1558)}
THUMB_BASE_AT_ZERO = (0.0825, 0.0271, 0.1028)
THUMB_AXIS_POINT = (-0.003, 0.0271)
MIRROR = np.diag([1.0, -1.0, 1.0])   # G1 is a right hand (published numbers), G2 its mirror image
HANDEDNESS = {"G1": np.eye(3), "G2": MIRROR}


def in_palm(model, q, hand, frame):
    palm = frame_pose(model, q, f"{hand}_palm")
    return palm.inverse() * frame_pose(model, q, frame)


@pytest.mark.parametrize("hand", HANDS)
def test_robot_yaml_lists_13_independent_joints_and_four_fingertips(kuka_model, kuka_yaml, hand):
    spec = kuka_yaml["manipulators"][hand]
    assert len(spec["joints"]) == len(set(spec["joints"])) == 13
    for name in spec["joints"]:
        assert kuka_model.joints[kuka_model.getJointId(name)].nq == 1
    assert spec["fingertips"] == [f"{hand}_{f}_tip" for f in FINGERS]
    # the distal joints exist but are coupled, not listed
    for finger in FINGERS:
        assert kuka_model.existJointName(f"{hand}_{finger}_dist")
        assert f"{hand}_{finger}_dist" not in spec["joints"]


@pytest.mark.parametrize("hand", HANDS)
def test_palm_frame_is_the_flange_frame(kuka_model, hand):
    arm = {"G1": "H1", "G2": "H2"}[hand]
    q = set_joints(kuka_model, {})
    relative = frame_pose(kuka_model, q, f"{arm}_flange").inverse() * frame_pose(kuka_model, q, f"{hand}_palm")
    np.testing.assert_allclose(relative.homogeneous, np.eye(4), atol=1e-12)


@pytest.mark.parametrize("hand", HANDS)
def test_finger_bases_are_at_the_published_places(kuka_model, hand):
    q = set_joints(kuka_model, {})
    flip = HANDEDNESS[hand]
    for finger, xyz in BASES.items():
        np.testing.assert_allclose(in_palm(kuka_model, q, hand, f"{hand}_{finger}_knuckle").translation,
                                   flip @ xyz, atol=1e-12)
    np.testing.assert_allclose(in_palm(kuka_model, q, hand, f"{hand}_thumb_knuckle").translation,
                               flip @ THUMB_BASE_AT_ZERO, atol=1e-12)


@pytest.mark.parametrize("hand", HANDS)
def test_thumb_base_turns_about_an_axis_parallel_to_z_with_the_published_arm(kuka_model, hand):
    for angle in (0.0, 0.5, math.pi / 2):
        q = set_joints(kuka_model, {f"{hand}_thumb_rot": angle})
        base = HANDEDNESS[hand] @ in_palm(kuka_model, q, hand, f"{hand}_thumb_knuckle").translation
        offset = base[:2] - THUMB_AXIS_POINT
        assert np.linalg.norm(offset) == pytest.approx(0.0855, abs=1e-9)
        assert math.atan2(offset[1], offset[0]) == pytest.approx(angle, abs=1e-9)
        assert base[2] == pytest.approx(THUMB_BASE_AT_ZERO[2], abs=1e-9)


@pytest.mark.parametrize("hand", HANDS)
def test_fingertip_is_the_sum_of_the_phalanges_from_the_finger_base_at_zero(kuka_model, hand):
    q = set_joints(kuka_model, {})
    for finger in FINGERS:
        base = in_palm(kuka_model, q, hand, f"{hand}_{finger}_knuckle")
        tip = in_palm(kuka_model, q, hand, f"{hand}_{finger}_tip")
        assert np.linalg.norm(tip.translation - base.translation) == pytest.approx(sum(PHALANGES), abs=1e-9)


def test_fingers_point_along_the_forearm_and_flex_towards_the_palm_side(kuka_model):
    q0 = set_joints(kuka_model, {})
    for finger in ("index", "middle", "ring"):
        base = in_palm(kuka_model, q0, "G1", f"G1_{finger}_knuckle").translation
        tip0 = in_palm(kuka_model, q0, "G1", f"G1_{finger}_tip").translation
        assert (tip0 - base)[2] > 0.99 * sum(PHALANGES)
        bent = set_joints(kuka_model, {f"G1_{finger}_prox": 0.5})
        assert in_palm(kuka_model, bent, "G1", f"G1_{finger}_tip").translation[0] > tip0[0] + 0.03
    # the thumb (in front of the palm at zero rotation) flexes back towards the fingers
    thumb0 = in_palm(kuka_model, q0, "G1", "G1_thumb_tip").translation
    bent = set_joints(kuka_model, {"G1_thumb_prox": 0.5})
    assert in_palm(kuka_model, bent, "G1", "G1_thumb_tip").translation[0] < thumb0[0] - 0.03


def test_index_and_ring_splay_outwards_by_their_tilt(kuka_model):
    q = set_joints(kuka_model, {})
    for finger, tilt in (("index", 2.2), ("ring", -1.76), ("middle", 0.0)):
        z = in_palm(kuka_model, q, "G1", f"G1_{finger}_knuckle").rotation[:, 2]
        assert math.degrees(math.atan2(z[1], z[2])) == pytest.approx(tilt, abs=1e-9)
        assert z[0] == pytest.approx(0.0, abs=1e-12)


def test_left_hand_is_the_mirror_image_of_the_right_hand(kuka_model, kuka_yaml):
    rng = np.random.default_rng(5)
    joints = [j.removeprefix("G1_") for j in kuka_yaml["manipulators"]["G1"]["joints"]]
    lo = np.array([kuka_model.lowerPositionLimit[kuka_model.joints[kuka_model.getJointId(f"G1_{j}")].idx_q]
                   for j in joints])
    hi = np.array([kuka_model.upperPositionLimit[kuka_model.joints[kuka_model.getJointId(f"G1_{j}")].idx_q]
                   for j in joints])
    links = [f"{f}_{part}" for f in FINGERS for part in ("knuckle", "proximal", "middle", "distal", "tip")]
    for _ in range(20):
        values = dict(zip(joints, rng.uniform(lo, hi)))
        q = set_joints(kuka_model, {f"{h}_{j}": v for h in ("G1", "G2") for j, v in values.items()})
        for link in links + ["thumb_arm"]:
            right = in_palm(kuka_model, q, "G1", f"G1_{link}").translation
            left = in_palm(kuka_model, q, "G2", f"G2_{link}").translation
            np.testing.assert_allclose(left, MIRROR @ right, atol=1e-12, err_msg=link)


@pytest.mark.parametrize("finger", FINGERS)
def test_distal_joint_follows_the_middle_joint_one_to_one(kuka_model, finger):
    for middle in (0.0, 0.4, 1.2):
        q = set_joints(kuka_model, {f"G2_{finger}_mid": middle})
        middle_link = frame_pose(kuka_model, q, f"G2_{finger}_middle")
        distal_link = frame_pose(kuka_model, q, f"G2_{finger}_distal")
        relative = middle_link.inverse() * distal_link
        cos, sin = math.cos(middle), math.sin(middle)
        np.testing.assert_allclose(relative.rotation, [[cos, 0, sin], [0, 1, 0], [-sin, 0, cos]], atol=1e-12)


def test_hand_joint_limits_match_the_published_ranges(kuka_model):
    deg = math.radians
    expected = {"thumb_rot": (0, deg(90)), "abd": (-deg(20), deg(20)), "prox": (-deg(19), deg(90)),
                "mid": (0, deg(90))}
    for hand in HANDS:
        names = [f"{hand}_thumb_rot"] + [f"{hand}_{f}_{j}" for f in FINGERS for j in ("abd", "prox", "mid")]
        for name in names:
            role = "thumb_rot" if name.endswith("thumb_rot") else name.rsplit("_", 1)[1]
            iq = kuka_model.joints[kuka_model.getJointId(name)].idx_q
            lo, hi = expected[role]
            assert kuka_model.lowerPositionLimit[iq] == pytest.approx(lo, abs=1e-8), name
            assert kuka_model.upperPositionLimit[iq] == pytest.approx(hi, abs=1e-8), name
