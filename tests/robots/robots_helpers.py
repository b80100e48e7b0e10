"""Helpers for the authored-robot tests: paths, configurations, frame poses."""

from __future__ import annotations

import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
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


def never_pairs_in_collision(model: pin.Model, urdf: Path, srdf: Path, seed: int, samples: int) -> set[tuple[str, str]]:
    """Link pairs the SRDF disables as ``Never`` that collide in fresh random configurations
    (uniform, every other one folded: joints pushed to one of their limits)."""
    geom = pin.buildGeomFromUrdf(model, str(urdf), pin.COLLISION)
    geom.addAllCollisionPairs()
    never = {frozenset((d.get("link1"), d.get("link2"))) for d in ET.parse(srdf).getroot().iter("disable_collisions")
             if d.get("reason") == "Never"}
    names = [(model.frames[geom.geometryObjects[cp.first].parentFrame].name,
              model.frames[geom.geometryObjects[cp.second].parentFrame].name) for cp in geom.collisionPairs]
    watched = [i for i, pair in enumerate(names) if frozenset(pair) in never]
    assert watched, "the SRDF disables no pair as Never"
    data, gdata = model.createData(), pin.GeometryData(geom)
    rng = np.random.default_rng(seed)
    lo, hi = model.lowerPositionLimit, model.upperPositionLimit
    found = set()
    for k in range(samples):
        q = rng.uniform(lo, hi)
        if k % 2:
            folded = rng.random(len(q)) < 0.4
            q[folded] = np.where(rng.random(len(q)) < 0.5, lo, hi)[folded]
        pin.computeCollisions(model, data, geom, gdata, q, False)
        found.update(names[i] for i in watched if gdata.collisionResults[i].isCollision())
    return found
