"""Generate robots/kuka-schunk/: two KUKA LWR 4 arms with Schunk SAH hands on a common mount.

    python tools/make_kuka_schunk.py [--samples N] [--seed S] [--no-srdf]

Writes ``kuka_schunk.urdf``, ``robot.yaml`` and ``kuka_schunk.srdf`` (the SRDF's collision matrix is
computed by sampling, see tools/collision_matrix.py). All numbers come from
/work/shared/facts/robots.md (LWR zero-pose offsets, axes, limits; SAH phalanges and
finger bases). Layout (world frame = floor, x forward, z up):

* ``mount``: a torso pillar (cylinder r 0.12 m up to 1.18 m) with a shoulder bar along y.
* Arm H1 (right, y < 0) and H2 (left, y > 0): LWR base plates at (0, ∓0.15, 1.20) m on
  the shoulder bar, the base z axis pointing outward, 30° forward and 30° down
  (base rpy = (±120°, 0, ±30°)), so that both arms' workspaces overlap in front of the
  torso; a table at 0.75 m in front (x ≈ 0.35..1.1 m) is reachable by both hands.
* Hand G1 on H1 (a right SAH with the published coordinates), G2 on H2 (the left SAH,
  mirrored in the palm's x–z plane): the palm frame is the LWR flange frame (z along
  the forearm, +x the palm normal, fingers flex towards +x).
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path

from urdf_kit import ROOT, Cylinder, Sphere, UrdfBuilder, cylinder_between, write_text

OUT_DIR = ROOT / "robots" / "kuka-schunk"
URDF_NAME = "kuka_schunk.urdf"
SRDF_NAME = "kuka_schunk.srdf"

DEG = math.pi / 180.0

# --- KUKA LWR 4 (facts: zero-pose z offsets, axes, limits) --------------------------
LWR_BASE_HEIGHT = 0.11          # base plate → A1 joint
LWR_A1_TO_A2 = 0.2005           # 0.11 + 0.2005 = 0.3105 base → A2
LWR_A2_TO_A4 = 0.40
LWR_A4_TO_A6 = 0.39
LWR_A6_TO_FLANGE = 0.078
LWR_FLANGE_LENGTH = 0.05        # the flange cylinder r 0.04 × 0.05 m (A7 → flange face)
LWR_RADIUS = 0.07
# Joint origins along the base z axis at zero pose, relative to the previous joint.
LWR_JOINT_OFFSETS = (
    LWR_BASE_HEIGHT,                         # A1
    LWR_A1_TO_A2,                            # A2
    LWR_A2_TO_A4 / 2.0,                      # A3 (in the middle of the upper arm)
    LWR_A2_TO_A4 / 2.0,                      # A4 (elbow)
    LWR_A4_TO_A6 / 2.0,                      # A5 (in the middle of the forearm)
    LWR_A4_TO_A6 / 2.0,                      # A6 (wrist)
    LWR_A6_TO_FLANGE - LWR_FLANGE_LENGTH,    # A7
)
LWR_AXES = ((0, 0, 1), (0, -1, 0), (0, 0, 1), (0, 1, 0), (0, 0, 1), (0, -1, 0), (0, 0, 1))
LWR_LIMITS_DEG = (170.0, 120.0, 170.0, 120.0, 170.0, 120.0, 170.0)
LWR_VELOCITY_DEG_S = (110.0, 110.0, 128.0, 128.0, 204.0, 184.0, 184.0)
LWR_TORQUE_NM = (176.0, 176.0, 100.0, 100.0, 100.0, 38.0, 38.0)
LWR_LINK_MASS = (2.0, 2.7, 2.7, 2.5, 2.5, 1.7, 1.6, 0.3)   # link0 (base) .. link7

# --- Schunk SAH (facts: phalanges, finger bases in the flange frame) -----------------
SAH_PROXIMAL = 0.067816
SAH_MIDDLE = 0.02998
SAH_DISTAL = 0.029
SAH_TIP_RADIUS = 0.013
SAH_THUMB_ARM = 0.0855
SAH_PHALANX_RADIUS = 0.011
# name → (position in the palm frame, tilt of the finger towards +y of the palm, rad)
SAH_FINGER_BASES = {
    "index": ((-0.003, 0.0403, 0.1558), 2.2 * DEG),
    "middle": ((-0.003, 0.0, 0.1606), 0.0),
    "ring": ((-0.003, -0.0403, 0.1558), -1.76 * DEG),
}
SAH_THUMB_AXIS = (-0.003, 0.0271, 0.1028)   # thumb rotation axis ∥ z through (−3, 27.1) mm
SAH_LIMITS = {
    "thumb_rot": (0.0, 90.0 * DEG),
    "abd": (-20.0 * DEG, 20.0 * DEG),
    "prox": (-19.0 * DEG, 90.0 * DEG),
    "mid": (0.0, 90.0 * DEG),
}
SAH_EFFORT_NM = 2.0
SAH_VELOCITY = 2.0            # rad/s
FINGERS = ("thumb", "index", "middle", "ring")

# --- the mount and the arm placement ---------------------------------------------------
SHOULDER_HEIGHT = 1.20
SHOULDER_HALF_WIDTH = 0.15
ARMS = {
    # arm → (hand, side sign of y, base rpy: the base z axis outward, 30° forward, 30° down)
    "H1": ("G1", -1.0, (120.0 * DEG, 0.0, 30.0 * DEG)),
    "H2": ("G2", 1.0, (-120.0 * DEG, 0.0, -30.0 * DEG)),
}
TCP_IN_PALM = (0.045, 0.0, 0.14)   # grasp centre in front of the palm (palm frame)

# Named configuration ``home``: both arms raised in front of the torso, hands open.
# The TCPs are then at about (0.76, ∓0.23, 1.01) m, fingers pointing forward, inward and
# slightly down, palms facing each other; H2 mirrors H1 (a1, a3, a5, a7 negated).
HOME_ARM = {
    "H1": (0.9, -0.3, -0.7, 1.9, 0.75, 0.8, -0.7),
    "H2": (-0.9, -0.3, 0.7, 1.9, -0.75, 0.8, 0.7),
}
HOME_HAND = {"thumb_rot": 0.0, "abd": 0.0, "prox": 0.2, "mid": 0.2}


def arm_joint_names(arm: str) -> list[str]:
    return [f"{arm}_a{i}" for i in range(1, 8)]


def hand_joint_names(hand: str) -> list[str]:
    """The 13 independent SAH joints (the distal joints are mimics and not listed)."""
    names = [f"{hand}_thumb_rot"]
    for finger in FINGERS:
        names += [f"{hand}_{finger}_abd", f"{hand}_{finger}_prox", f"{hand}_{finger}_mid"]
    return names


def home_configuration() -> dict[str, float]:
    """Joint name → value (rad) of ``home``; mimic joints follow their masters."""
    home: dict[str, float] = {}
    for arm, (hand, _, _) in ARMS.items():
        home.update(zip(arm_joint_names(arm), HOME_ARM[arm]))
        for name in hand_joint_names(hand):
            role = name.removeprefix(f"{hand}_")          # thumb_rot or <finger>_<joint>
            home[name] = HOME_HAND[role if role == "thumb_rot" else role.split("_")[1]]
    return home


def add_mount(b: UrdfBuilder) -> None:
    pillar_top = SHOULDER_HEIGHT + 0.08
    b.link("mount", [
        cylinder_between((0.0, 0.0, 0.0), (0.0, 0.0, pillar_top), 0.12),
        cylinder_between((0.0, -SHOULDER_HALF_WIDTH, SHOULDER_HEIGHT),
                         (0.0, SHOULDER_HALF_WIDTH, SHOULDER_HEIGHT), 0.08),
    ], mass=40.0, material="mount")


def add_lwr(b: UrdfBuilder, arm: str, side: float, base_rpy: tuple[float, float, float]) -> None:
    """One LWR 4: links ``{arm}_link0`` (base) .. ``{arm}_link7``, flange ``{arm}_flange``."""
    b.comment(f"KUKA LWR 4 arm {arm}")
    base = f"{arm}_link0"
    b.joint(f"{arm}_mount", "fixed", "mount", base, xyz=(0.0, side * SHOULDER_HALF_WIDTH, SHOULDER_HEIGHT),
            rpy=base_rpy)
    b.link(base, [cylinder_between((0, 0, 0), (0, 0, LWR_BASE_HEIGHT), LWR_RADIUS)],
           mass=LWR_LINK_MASS[0], material="lwr")
    offsets = LWR_JOINT_OFFSETS[1:] + (LWR_FLANGE_LENGTH,)   # length of link i = next offset
    for i in range(7):
        parent, child = f"{arm}_link{i}", f"{arm}_link{i + 1}"
        limit = LWR_LIMITS_DEG[i] * DEG
        b.joint(f"{arm}_a{i + 1}", "revolute", parent, child, xyz=(0.0, 0.0, LWR_JOINT_OFFSETS[i]),
                axis=LWR_AXES[i], limits=(-limit, limit, LWR_TORQUE_NM[i], LWR_VELOCITY_DEG_S[i] * DEG))
        length = offsets[i]
        if i == 6:   # A7 → flange face: the flange cylinder
            shapes = [cylinder_between((0, 0, 0), (0, 0, length), 0.04)]
        elif i in (1, 3, 5):   # A2, A4, A6: a sphere at the joint plus the segment after it
            shapes = [Sphere(LWR_RADIUS), cylinder_between((0, 0, 0), (0, 0, length), LWR_RADIUS)]
        else:
            radius = LWR_RADIUS if i < 4 else 0.065
            shapes = [cylinder_between((0, 0, 0), (0, 0, length), radius)]
        b.link(child, shapes, mass=LWR_LINK_MASS[i + 1], material="lwr")
    b.joint(f"{arm}_flange_joint", "fixed", f"{arm}_link7", f"{arm}_flange", xyz=(0.0, 0.0, LWR_FLANGE_LENGTH))
    b.link(f"{arm}_flange")


def add_finger(b: UrdfBuilder, hand: str, finger: str, parent: str, xyz, rpy, handedness: float) -> None:
    """One SAH finger: abduction (±x by handedness), proximal, middle and distal flexion (y, towards +x)."""
    p = f"{hand}_{finger}"
    r = SAH_PHALANX_RADIUS
    effort, vel = SAH_EFFORT_NM, SAH_VELOCITY
    b.joint(f"{p}_abd", "revolute", parent, f"{p}_knuckle", xyz=xyz, rpy=rpy, axis=(handedness, 0, 0),
            limits=(*SAH_LIMITS["abd"], effort, vel))
    b.link(f"{p}_knuckle", [Sphere(0.012)], mass=0.05, material="sah")
    b.joint(f"{p}_prox", "revolute", f"{p}_knuckle", f"{p}_proximal", axis=(0, 1, 0),
            limits=(*SAH_LIMITS["prox"], effort, vel))
    b.link(f"{p}_proximal", [cylinder_between((0, 0, 0), (0, 0, SAH_PROXIMAL), r)], mass=0.08, material="sah")
    b.joint(f"{p}_mid", "revolute", f"{p}_proximal", f"{p}_middle", xyz=(0, 0, SAH_PROXIMAL), axis=(0, 1, 0),
            limits=(*SAH_LIMITS["mid"], effort, vel))
    b.link(f"{p}_middle", [Sphere(r), cylinder_between((0, 0, 0), (0, 0, SAH_MIDDLE), 0.010)],
           mass=0.04, material="sah")
    b.joint(f"{p}_dist", "revolute", f"{p}_middle", f"{p}_distal", xyz=(0, 0, SAH_MIDDLE), axis=(0, 1, 0),
            limits=(*SAH_LIMITS["mid"], effort, vel), mimic=(f"{p}_mid", 1.0, 0.0))
    tip_centre = SAH_DISTAL - SAH_TIP_RADIUS
    b.link(f"{p}_distal", [Sphere(0.010), cylinder_between((0, 0, 0), (0, 0, tip_centre), 0.010),
                           Sphere(SAH_TIP_RADIUS, (0.0, 0.0, tip_centre))], mass=0.03, material="sah")
    b.joint(f"{p}_tip_joint", "fixed", f"{p}_distal", f"{p}_tip", xyz=(0, 0, SAH_DISTAL))
    b.link(f"{p}_tip")


def add_sah(b: UrdfBuilder, arm: str, hand: str, handedness: float) -> None:
    """A Schunk SAH whose palm frame ``{hand}_palm`` is the flange frame of ``arm``.

    ``handedness`` +1: a right hand with the published coordinates; −1: the left hand,
    their mirror image in the palm's x–z plane (y and the rotation axes mirrored).
    """
    s = handedness
    b.comment(f"Schunk SAH {'right' if s > 0 else 'left'} hand {hand} on {arm}")
    palm = f"{hand}_palm"
    b.joint(f"{hand}_palm_joint", "fixed", f"{arm}_flange", palm)
    b.link(palm, [
        cylinder_between((0, 0, 0), (0, 0, 0.035), 0.045),                    # wrist adapter
        cylinder_between((-0.003, 0.036, 0.035), (-0.003, 0.036, 0.14), 0.022),
        cylinder_between((-0.003, 0.0, 0.035), (-0.003, 0.0, 0.145), 0.022),
        cylinder_between((-0.003, -0.036, 0.035), (-0.003, -0.036, 0.14), 0.022),
    ], mass=1.5, material="sah")
    b.joint(f"{hand}_tcp_joint", "fixed", palm, f"{arm}_tcp", xyz=TCP_IN_PALM)
    b.link(f"{arm}_tcp")
    for finger, ((x, y, z), tilt) in SAH_FINGER_BASES.items():
        add_finger(b, hand, finger, palm, (x, s * y, z), (-s * tilt, 0.0, 0.0), s)
    # Thumb: rotation about the palm's z axis, then an 85.5 mm arm to the thumb base; the
    # thumb finger is turned by 180° about z so that it flexes back towards the palm.
    tx, ty, tz = SAH_THUMB_AXIS
    b.joint(f"{hand}_thumb_rot", "revolute", palm, f"{hand}_thumb_arm", xyz=(tx, s * ty, tz), axis=(0, 0, s),
            limits=(*SAH_LIMITS["thumb_rot"], SAH_EFFORT_NM, SAH_VELOCITY))
    b.link(f"{hand}_thumb_arm", [cylinder_between((0.02, 0, 0), (SAH_THUMB_ARM, 0, 0), 0.016)],
           mass=0.2, material="sah")
    add_finger(b, hand, "thumb", f"{hand}_thumb_arm", (SAH_THUMB_ARM, 0.0, 0.0), (0.0, 0.0, math.pi), s)


def build_urdf() -> str:
    b = UrdfBuilder("kuka_schunk")
    add_mount(b)
    for arm, (hand, side, rpy) in ARMS.items():
        add_lwr(b, arm, side, rpy)
        add_sah(b, arm, hand, handedness=-side)   # right hand on the right arm (y < 0)
    b.materials({"mount": (0.55, 0.55, 0.6, 1.0), "lwr": (0.95, 0.5, 0.1, 1.0), "sah": (0.3, 0.3, 0.35, 1.0)})
    return b.to_string("generated by tools/make_kuka_schunk.py from shared/facts/robots.md; do not edit")


def robot_yaml() -> str:
    """robot.yaml: files, manipulators H1/H2 (arms), G1/G2 (hands), configuration home."""
    lines = [
        "# Two KUKA LWR 4 arms (H1 right, H2 left) with Schunk SAH hands (G1 on H1, G2 on H2)",
        "# on a torso mount; generated by tools/make_kuka_schunk.py, see docs/readme/robots.md.",
        "name: kuka-schunk",
        f"urdf: {URDF_NAME}",
        f"srdf: {SRDF_NAME}",
        "manipulators:",
    ]
    for arm, (hand, _, _) in ARMS.items():
        lines += [f"  {arm}:", f"    tip: {arm}_tcp", f"    joints: [{', '.join(arm_joint_names(arm))}]"]
    for arm, (hand, _, _) in ARMS.items():
        tips = ", ".join(f"{hand}_{finger}_tip" for finger in FINGERS)
        lines += [f"  {hand}:", f"    tip: {hand}_palm", f"    joints: [{', '.join(hand_joint_names(hand))}]",
                  f"    fingertips: [{tips}]"]
    lines += ["configurations:", "  home:   # rad; arms raised in front, hands slightly open"]
    lines += [f"    {name}: {value:g}" for name, value in home_configuration().items()]
    lines += ["default_scene: kitchen_pour.yaml"]
    return "\n".join(lines) + "\n"


def groups() -> dict[str, dict]:
    """SRDF planning groups: arms as chains, hands as joint lists."""
    out: dict[str, dict] = {}
    for arm, (hand, _, _) in ARMS.items():
        out[arm] = {"chain": (f"{arm}_link0", f"{arm}_tcp")}
        out[hand] = {"joints": hand_joint_names(hand)}
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--samples", type=int, default=50000, help="random configurations for the collision matrix")
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--no-srdf", action="store_true", help="write the URDF only")
    args = parser.parse_args()
    urdf_path = OUT_DIR / URDF_NAME
    write_text(urdf_path, build_urdf())
    print(f"wrote {urdf_path}")
    write_text(OUT_DIR / "robot.yaml", robot_yaml())
    if args.no_srdf:
        return
    from collision_matrix import build_srdf

    srdf = build_srdf(urdf_path, "kuka_schunk", groups(), {"home": home_configuration()},
                      samples=args.samples, seed=args.seed, sampled_groups=[["H1", "G1"], ["H2", "G2"]])
    write_text(OUT_DIR / SRDF_NAME, srdf)
    print(f"wrote {OUT_DIR / SRDF_NAME}")


if __name__ == "__main__":
    main()
