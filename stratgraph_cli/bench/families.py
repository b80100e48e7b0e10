"""The constraint families and robots of generated problems (:mod:`stratgraph_cli.bench.generate`).

A *family* says which constraints hold along the motion of hand ``H1``; every region is
drawn around the start (the start's hand position lies on the slab's centre plane, its
axis on the cone's axis) so the start meets it:

* ``cone``: the hand's axis within 1-4 deg of the start's axis (``H1.q in Cone``);
* ``slab``: the hand's position on a 2 mm thick slab (a thin ``Cube``) through the
  start, its normal tilted up to 30 deg from the vertical;
* ``box``: the hand's position in a box of 0.24-0.6 m sides holding the start;
* ``cone-slab``: both the cone and the slab;
* ``two-arc``: a slab to a via point ``m`` reached within a time window, then a box
  around ``m`` to the goal.

Robots (:data:`ROBOTS`): ``panda``, ``ur5-barrett`` and the right arm of ``baxter``,
each with the part of its workspace (world frame, m) where start, via point and goal
are drawn.
"""

from __future__ import annotations

import statistics
from collections import Counter, defaultdict
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

FAMILIES = ("cone", "slab", "box", "cone-slab", "two-arc")

#: Slab half-thickness and half-width (m), cone half-angles (deg), box half-sides (m).
SLAB_HALF_THICKNESS = 0.001
SLAB_HALF_WIDTH = 0.6
SLAB_MAX_TILT = 30.0
CONE_HALF_ANGLES = (1.0, 4.0)
BOX_HALF_SIDES = (0.12, 0.3)
#: The goal (and via) sphere's radius (m).
TARGET_RADIUS = 0.02


@dataclass(frozen=True)
class RobotSetup:
    """A robot of the generator: its name, its arm H1's joints are the ones drawn, and
    the workspace box (world frame, m) where hand positions are drawn."""

    name: str
    low: tuple[float, float, float]
    high: tuple[float, float, float]

    def holds(self, p: np.ndarray) -> bool:
        return bool(np.all(p >= self.low) and np.all(p <= self.high))


ROBOTS = (
    RobotSetup("panda", (0.3, -0.45, 0.15), (0.7, 0.45, 0.65)),
    RobotSetup("ur5-barrett", (0.3, -0.45, 0.05), (0.65, 0.45, 0.55)),
    RobotSetup("baxter", (0.5, -0.8, -0.2), (0.95, -0.1, 0.45)),
)


def robot_setup(name: str) -> RobotSetup:
    return next(r for r in ROBOTS if r.name == name)


def _mm(v) -> str:
    return ", ".join(f"{1000 * x:.3f} mm" for x in v)


def _deg(v) -> str:
    return ", ".join(f"{np.degrees(x):.4f} deg" for x in v)


def frame_with_z(z: np.ndarray, rng: np.random.Generator) -> np.ndarray:
    """A rotation matrix whose third column is the unit vector ``z`` (spin about it random)."""
    z = np.asarray(z, float) / np.linalg.norm(z)
    helper = np.array([1.0, 0.0, 0.0]) if abs(z[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    x = np.cross(helper, z)
    x /= np.linalg.norm(x)
    y = np.cross(z, x)
    spin = pin.rpy.rpyToMatrix(0.0, 0.0, float(rng.uniform(-np.pi, np.pi)))
    return np.column_stack([x, y, z]) @ spin


def placed(xyz: np.ndarray, rotation: np.ndarray) -> str:
    """``world * Pose(...)`` of a region frame (xyz m, rotation matrix)."""
    rpy = pin.rpy.matrixToRpy(rotation)
    return f"world * Pose(xyz = [{_mm(xyz)}], rpy = [{_deg(rpy)}])"


@dataclass(frozen=True)
class Region:
    """One constraint of an arc: its ``.sg`` text and what it is (for the peer's docs)."""

    kind: str  # cone | slab | box
    text: str


def cone(axis: np.ndarray, rng: np.random.Generator) -> Region:
    """The hand's axis within a small angle of ``axis`` (world)."""
    half = float(rng.uniform(*CONE_HALF_ANGLES))
    return Region("cone", f"H1.q in Cone(a0 = 0 deg, a1 = {half:.3f} deg, h = 1) at "
                          f"{placed(np.zeros(3), frame_with_z(axis, rng))}")


def slab(point: np.ndarray, rng: np.random.Generator) -> Region:
    """A 2 mm slab through ``point`` (world, m), normal tilted from the vertical."""
    tilt = np.radians(rng.uniform(0.0, SLAB_MAX_TILT))
    azimuth = rng.uniform(-np.pi, np.pi)
    normal = np.array([np.sin(tilt) * np.cos(azimuth), np.sin(tilt) * np.sin(azimuth), np.cos(tilt)])
    r = [SLAB_HALF_WIDTH, SLAB_HALF_WIDTH, SLAB_HALF_THICKNESS]
    return Region("slab", f"H1.r in Cube(r = [{_mm(r)}]) at {placed(point, frame_with_z(normal, rng))}")


def box(point: np.ndarray, rng: np.random.Generator, margin: float = 0.03) -> Region:
    """An axis-aligned box (random yaw) holding ``point`` at least ``margin`` (m) inside."""
    half = rng.uniform(*BOX_HALF_SIDES, size=3)
    yaw = float(rng.uniform(-np.pi, np.pi))
    rotation = pin.rpy.rpyToMatrix(0.0, 0.0, yaw)
    local = rng.uniform(-1.0, 1.0, size=3) * (half - margin)
    centre = point - rotation @ local
    return Region("box", f"H1.r in Cube(r = [{_mm(half)}]) at {placed(centre, rotation)}")


def target(point: np.ndarray) -> str:
    """The node constraint of a goal or via point: the hand within 20 mm of ``point``."""
    return (f"H1.r in Sphere(r0 = 0 mm, r1 = {1000 * TARGET_RADIUS:g} mm) at "
            f"world * Pose(xyz = [{_mm(point)}], rpy = [0 deg, 0 deg, 0 deg])")


def path_regions(family: str, point: np.ndarray, axis: np.ndarray, rng: np.random.Generator) -> list[Region]:
    """The regions of the first arc of ``family`` around the start hand (point m, axis)."""
    if family == "cone":
        return [cone(axis, rng)]
    if family in ("slab", "two-arc"):
        return [slab(point, rng)]
    if family == "box":
        return [box(point, rng)]
    if family == "cone-slab":
        return [cone(axis, rng), slab(point, rng)]
    raise ValueError(f"unknown family {family!r} (known: {', '.join(FAMILIES)})")


def strategy_text(name: str, title: str, arcs: list[tuple[list[Region], tuple[float, float]]],
                  targets: list[np.ndarray]) -> str:
    """The ``.sg`` source of a chain s -> m -> ... -> t: arc k holds ``arcs[k]`` (regions,
    duration window s) and ends at a node constraining the hand to ``targets[k]``."""
    nodes = ["s"] + [f"m{k}" for k in range(1, len(arcs))] + ["t"]
    lines = [f"# {title}", f"strategy {name}() {{", "    start s"]
    if len(nodes) > 2:
        lines.append(f"    node {', '.join(nodes[1:-1])}")
    lines.append(f"    target t")
    for node, point in zip(nodes[1:], targets):
        lines.append(f"    {node} {{ {target(point)} }}")
    for (regions, (lo, hi)), a, b in zip(arcs, nodes, nodes[1:]):
        lines.append(f"    {a} -> {b} [{lo:g} s, {hi:g} s] {{")
        lines += [f"        {r.text}" for r in regions]
        lines.append("    }")
    lines.append("}")
    return "\n".join(lines) + "\n"


def family_summary(runs) -> list[str]:
    """One line per family and planner of the runs of generated problems (experiments
    named ``<family>-<seed>``): how many the judge found consistent (TDCSP-RRT) or the
    peer solved, the median time (s, wall and CPU) of those, and the failures by kind."""
    groups: dict[tuple[str, str], list] = defaultdict(list)
    for run in runs:
        family = run.experiment.rsplit("-", 1)[0]
        if family in FAMILIES:
            groups[(family, run.planner)].append(run)
    lines = []
    for (family, planner), group in sorted(groups.items(), key=lambda item: (FAMILIES.index(item[0][0]), item[0][1])):
        won = [r for r in group if _succeeded(r)]
        line = f"{family} ({planner}): {len(won)}/{len(group)} {'solved' if planner == 'ompl' else 'consistent'}"
        if won:
            line += (f", median {statistics.median(r.time for r in won):.2f} s "
                     f"(CPU {statistics.median(r.cpu_time or 0.0 for r in won):.2f} s)")
        failed = Counter(r.failure or r.status for r in group if not _succeeded(r))
        if failed:
            line += "; failures: " + ", ".join(f"{kind} {n}" for kind, n in failed.most_common())
        lines.append(line)
    return lines


def _succeeded(run) -> bool:
    """TDCSP-RRT's runs succeed when the judge finds them consistent; a peer's paths are not
    judged, so its success is its own solution."""
    return run.solved if run.planner == "ompl" else run.verified is True
