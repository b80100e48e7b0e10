"""Helpers for the authored-robot tests: paths, configurations, frame poses."""

from __future__ import annotations

from pathlib import Path

import pinocchio as pin

ROBOTS = Path(__file__).resolve().parents[2] / "robots"
KUKA_DIR = ROBOTS / "kuka-schunk"
KUKA_URDF = KUKA_DIR / "kuka_schunk.urdf"
KUKA_SRDF = KUKA_DIR / "kuka_schunk.srdf"


def set_joints(model: pin.Model, values: dict[str, float]):
    """Neutral configuration with the named (non-mimic) joints set, rad."""
    q = pin.neutral(model)
    for name, value in values.items():
        assert model.existJointName(name), name
        joint = model.joints[model.getJointId(name)]
        assert joint.nq == 1, f"{name} is not an independent joint"
        q[joint.idx_q] = value
    return q


def frame_pose(model: pin.Model, q, frame: str) -> pin.SE3:
    data = model.createData()
    pin.framesForwardKinematics(model, data, q)
    return data.oMf[model.getFrameId(frame)]


UR5_BARRETT_DIR = ROBOTS / "ur5-barrett"
UR5_BARRETT_URDF = UR5_BARRETT_DIR / "ur5_barrett.urdf"
UR5_BARRETT_SRDF = UR5_BARRETT_DIR / "ur5_barrett.srdf"


def example_robot_data_share() -> Path:
    """``<prefix>/share`` of the installed example-robot-data (for package:// URIs)."""
    import cmeel

    return Path(cmeel.__file__).resolve().parent.parent / "cmeel.prefix" / "share"
