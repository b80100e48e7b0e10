"""Generate robots/ur5-barrett/: the UR5 of example-robot-data, a wrist F/T sensor and a Barrett BH8-282.

    python tools/make_ur5_barrett.py [--samples N] [--seed S] [--no-srdf]

Writes ``ur5_barrett.urdf`` and ``ur5_barrett.srdf`` (and a draft ``robot.yaml`` if there
is none; the robot part owns that file). The UR5's kinematics, limits and inertials
are copied from ``ur_description/urdf/ur5_robot.urdf`` of the installed
example-robot-data; its meshes are replaced by cylinders placed from the link offsets
and the meshes' extents (primitives only, so that collision checks stay fast and the
file needs no package paths). The sensor is a cylinder Ø 75 × 33 mm on ``tool0``; its hand-side face
is the wrench frame ``F1_sensor`` (z along the tool axis). The Barrett hand
``G1_palm`` sits on that face and follows the BH8-282 DH table of
shared/facts/robots.md (modified DH: Rx(α)·Tx(a)·Rz(θ)·Tz(d) per row). World = UR5
``base_link``.
"""

from __future__ import annotations

import argparse
import math
import xml.etree.ElementTree as ET
from pathlib import Path

from urdf_kit import ROOT, Cylinder, UrdfBuilder, cylinder_between, write_text

OUT_DIR = ROOT / "robots" / "ur5-barrett"
URDF_NAME = "ur5_barrett.urdf"
SRDF_NAME = "ur5_barrett.srdf"
UR5_URDF = "robots/ur_description/urdf/ur5_robot.urdf"   # inside share/example-robot-data

DEG = math.pi / 180.0
UR5_JOINTS = ("shoulder_pan_joint", "shoulder_lift_joint", "elbow_joint", "wrist_1_joint", "wrist_2_joint",
              "wrist_3_joint")
# UR5 link → primitives (link frame), fitted to the extents of the UR5 collision meshes
# (tests/robots check that the meshes' vertices lie within 2 cm of the primitives)
UR5_SHAPES = {
    "base_link": [cylinder_between((0, 0, -0.003), (0, 0, 0.021), 0.075)],                   # mounting disc
    "shoulder_link": [cylinder_between((0, 0, -0.065), (0, 0, 0.068), 0.06)],
    "upper_arm_link": [cylinder_between((0, -0.065, 0), (0, 0.069, 0), 0.06),                # shoulder housing
                       cylinder_between((0, 0, 0.06), (0, 0, 0.365), 0.05),                  # tube
                       cylinder_between((0, -0.065, 0.425), (0, 0.069, 0.425), 0.06)],       # elbow housing
    "forearm_link": [cylinder_between((0, -0.04, 0), (0, 0.055, 0), 0.058),                  # elbow housing
                     cylinder_between((0, 0, 0.05), (0, 0, 0.36), 0.039),                    # tube
                     cylinder_between((0, -0.057, 0.39225), (0, 0.047, 0.39225), 0.04)],     # wrist 1 housing
    "wrist_1_link": [cylinder_between((0, 0.09, -0.057), (0, 0.09, 0.047), 0.043)],
    "wrist_2_link": [cylinder_between((0, -0.057, 0.09), (0, 0.047, 0.09), 0.043)],
    "wrist_3_link": [cylinder_between((0, 0.047, 0), (0, 0.0823, 0), 0.038)],
}

SENSOR_RADIUS = 0.0375
SENSOR_LENGTH = 0.033

# Barrett BH8-282 (facts): link dimensions (m), Φ3, per-finger signs r and j
AW, A1, A2, A3, D3, DW = 0.025, 0.05, 0.07, 0.05, 0.0095, 0.076
PHI3 = 42.0 * DEG
FINGER_R = {1: -1.0, 2: 1.0, 3: 0.0}
FINGER_J = {1: 1.0, 2: 1.0, 3: -1.0}
SPREAD_LIMIT = math.pi
PROXIMAL_LIMIT = 140.0 * DEG
DISTAL_RATIO = 0.344          # distal = 0.344 · proximal (48° at 140°)
DISTAL_LIMIT = 48.0 * DEG
FINGER_RADIUS = 0.012
PALM_RADIUS = 0.045
TCP_HEIGHT = DW + 0.05        # grasp centre on the palm axis, between the closed fingers
BH_EFFORT, BH_VELOCITY = 5.0, 2.0

HOME = {"shoulder_pan_joint": 0.0, "shoulder_lift_joint": -1.9, "elbow_joint": 1.9, "wrist_1_joint": -1.57,
        "wrist_2_joint": -1.57, "wrist_3_joint": 0.0,
        "G1_f1_spread": 0.0, "G1_f1_prox": 0.3, "G1_f2_prox": 0.3, "G1_f3_prox": 0.3}


def ur5_urdf_path() -> Path:
    """The installed UR5 URDF of example-robot-data (cmeel prefix)."""
    import cmeel

    return Path(cmeel.__file__).resolve().parent.parent / "cmeel.prefix" / "share" / "example-robot-data" / UR5_URDF


def add_ur5(b: UrdfBuilder) -> None:
    """The UR5's links (primitives, original inertials) and joints, copied from example-robot-data."""
    source = ET.parse(ur5_urdf_path()).getroot()
    b.comment("UR5 kinematics, limits and inertials from example-robot-data ur5_robot.urdf; primitives")
    for link in source.findall("link"):
        name = link.get("name")
        b.link(name, UR5_SHAPES.get(name, []), material="ur5", inertial=link.find("inertial"))
    for joint in source.findall("joint"):
        b.append(joint)


def add_sensor(b: UrdfBuilder) -> None:
    b.comment("wrist force/torque sensor: cylinder 75 mm x 33 mm; F1_sensor is its hand-side face")
    b.joint("F1_mount_joint", "fixed", "tool0", "F1_body")
    b.link("F1_body", [cylinder_between((0, 0, 0), (0, 0, SENSOR_LENGTH), SENSOR_RADIUS)], mass=0.3,
           material="sensor")
    b.joint("F1_sensor_joint", "fixed", "F1_body", "F1_sensor", xyz=(0.0, 0.0, SENSOR_LENGTH))
    b.link("F1_sensor")


def add_finger(b: UrdfBuilder, k: int) -> None:
    """Finger k: spread (F1, F2), proximal and coupled distal joints per the modified DH rows."""
    r, j = FINGER_R[k], FINGER_J[k]
    p = f"G1_f{k}"
    # row 1: Rx(0) Tx(r·Aw) Rz(r·Θ1 − j·π/2) Tz(Dw): the spread axis through the knuckle
    knuckle_rpy = (0.0, 0.0, -j * math.pi / 2.0)
    if k == 3:
        b.joint(f"{p}_knuckle_joint", "fixed", "G1_palm", f"{p}_knuckle", xyz=(0.0, 0.0, DW), rpy=knuckle_rpy)
    else:
        # The spread joint turns about z; its child frame is rotated by −j·π/2 at Θ1 = 0. The
        # URDF rotates the origin first (rpy), then about the axis, which commutes here (both z).
        axis = (0.0, 0.0, r)
        mimic = None if k == 1 else ("G1_f1_spread", 1.0, 0.0)
        b.joint(f"{p}_spread", "revolute", "G1_palm", f"{p}_knuckle", xyz=(r * AW, 0.0, DW), rpy=knuckle_rpy,
                axis=axis, limits=(0.0, SPREAD_LIMIT, BH_EFFORT, BH_VELOCITY), mimic=mimic)
    b.link(f"{p}_knuckle", [cylinder_between((0.0, 0, 0), (A1, 0, 0), FINGER_RADIUS)], mass=0.1, material="bh")
    # row 2: Rx(π/2) Tx(A1) Rz(Θ2)
    b.joint(f"{p}_prox", "revolute", f"{p}_knuckle", f"{p}_proximal", xyz=(A1, 0.0, 0.0),
            rpy=(math.pi / 2.0, 0.0, 0.0), axis=(0, 0, 1),
            limits=(0.0, PROXIMAL_LIMIT, BH_EFFORT, BH_VELOCITY))
    b.link(f"{p}_proximal", [cylinder_between((0, 0, 0), (A2, 0, 0), FINGER_RADIUS)], mass=0.1, material="bh")
    # row 3: Rx(0) Tx(A2) Rz(Θ3 + Φ3), Θ3 = 0.344·Θ2
    b.joint(f"{p}_dist", "revolute", f"{p}_proximal", f"{p}_distal", xyz=(A2, 0.0, 0.0), rpy=(0.0, 0.0, PHI3),
            axis=(0, 0, 1), limits=(0.0, DISTAL_LIMIT, BH_EFFORT, BH_VELOCITY),
            mimic=(f"{p}_prox", DISTAL_RATIO, 0.0))
    b.link(f"{p}_distal", [cylinder_between((0, 0, 0), (A3, D3 / 2.0, 0), 0.011)], mass=0.05, material="bh")
    # tip row: Rx(−π/2) Tx(A3) Tz(D3)
    b.joint(f"{p}_tip_joint", "fixed", f"{p}_distal", f"{p}_tip", xyz=(A3, D3, 0.0), rpy=(-math.pi / 2.0, 0.0, 0.0))
    b.link(f"{p}_tip")


def add_barrett(b: UrdfBuilder) -> None:
    b.comment("Barrett BH8-282 on the sensor face, from its DH table")
    b.joint("G1_palm_joint", "fixed", "F1_sensor", "G1_palm")
    b.link("G1_palm", [Cylinder(PALM_RADIUS, DW - 0.012, (0.0, 0.0, (DW - 0.012) / 2.0))], mass=1.0, material="bh")
    b.joint("G1_tcp_joint", "fixed", "G1_palm", "H1_tcp", xyz=(0.0, 0.0, TCP_HEIGHT))
    b.link("H1_tcp")
    for k in (1, 2, 3):
        add_finger(b, k)


def build_urdf() -> str:
    b = UrdfBuilder("ur5_barrett")
    add_ur5(b)
    add_sensor(b)
    add_barrett(b)
    b.materials({"ur5": (0.7, 0.75, 0.8, 1.0), "sensor": (0.2, 0.2, 0.2, 1.0), "bh": (0.35, 0.35, 0.4, 1.0)})
    return b.to_string("generated by tools/make_ur5_barrett.py from example-robot-data's UR5 and "
                       "shared/facts/robots.md; do not edit")


HAND_JOINTS = ["G1_f1_spread", "G1_f1_prox", "G1_f2_prox", "G1_f3_prox"]


def robot_yaml() -> str:
    """Draft robot.yaml (the robot part refines it)."""
    lines = [
        "# UR5 (example-robot-data kinematics, primitive collision shapes) with a wrist F/T sensor F1",
        "# and a Barrett BH8-282 hand G1; URDF/SRDF generated by tools/make_ur5_barrett.py.",
        "name: ur5-barrett",
        f"urdf: {URDF_NAME}",
        f"srdf: {SRDF_NAME}",
        "manipulators:",
        "  H1:",
        "    tip: H1_tcp",
        f"    joints: [{', '.join(UR5_JOINTS)}]",
        "  G1:",
        "    tip: G1_palm",
        f"    joints: [{', '.join(HAND_JOINTS)}]",
        "    fingertips: [G1_f1_tip, G1_f2_tip, G1_f3_tip]",
        "sensors:",
        "  F1: {type: wrench, frame: F1_sensor}",
        "configurations:",
        "  home:   # rad; hand above the table in front, pointing down, fingers slightly closed",
    ]
    lines += [f"    {name}: {value:g}" for name, value in HOME.items()]
    lines += ["default_scene: force_grasp.yaml"]
    return "\n".join(lines) + "\n"


def groups() -> dict[str, dict]:
    return {"H1": {"chain": ("base_link", "H1_tcp")}, "G1": {"joints": HAND_JOINTS}}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--samples", type=int, default=50000, help="random configurations for the collision matrix")
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--no-srdf", action="store_true", help="write the URDF only")
    args = parser.parse_args()
    urdf_path = OUT_DIR / URDF_NAME
    write_text(urdf_path, build_urdf())
    print(f"wrote {urdf_path}")
    if not (OUT_DIR / "robot.yaml").exists():
        write_text(OUT_DIR / "robot.yaml", robot_yaml())
        print(f"wrote draft {OUT_DIR / 'robot.yaml'}")
    if args.no_srdf:
        return
    from collision_matrix import build_srdf

    srdf = build_srdf(urdf_path, "ur5_barrett", groups(), {"home": HOME}, samples=args.samples, seed=args.seed,
                      sampled_groups=[["H1", "G1"]])
    write_text(OUT_DIR / SRDF_NAME, srdf)
    print(f"wrote {OUT_DIR / SRDF_NAME}")


if __name__ == "__main__":
    main()
