"""The trajectory format of DESIGN.md (``stratgraph.trajectory/1``): load, validate, save.

A trajectory is a joint-space path sampled at times (s) with positions (rad or m per
joint, in the order of ``joint_names``), the consistent assignment of strategy node
times (node name → s), what the planner did, and one branch per conditional arc
(planned from the arc's target onwards). JSON layout::

    {"format": "stratgraph.trajectory/1", "robot": "kuka-schunk", "strategy": "PourIn",
     "scene": "…/kitchen.yaml", "joint_names": [...], "times": [...], "positions": [[...]],
     "node_times": {"s": 0.0, ...},
     "planner": {"name": "tdcsp-rrt", "seed": 0, "iterations": 300, "tree_sizes": [120, 80]},
     "branches": [{"condition": ["H1.f in Cube at world"], "priority": 2,
                   "from": "tilted", "to": "upright",
                   "trajectory": {"times": [...], "positions": [[...]], "node_times": {...}}}]}

The planner's wall time is not written (a file of the same plan and seed is the same,
byte for byte); an old file's ``planner.wall_time`` is still read.
``scene`` and ``pick_ups`` are optional extensions: the scene file the plan was made in,
and the objects lying in the scene that the plan picks up — from ``time`` (s) on, the
object is held by manipulator ``by`` at ``grasp`` (its pose in that manipulator's tip
frame, m and rad)::

    "pick_ups": [{"object": "box", "by": "G1", "time": 3.1,
                  "grasp": {"xyz": [0, 0, 0.05], "rpy": [0, 0, 0]}}]

A branch may list ``pick_ups`` of its own (same layout): every object held along the
branch, relative to the scene at the plan's start — the nominal path's pick-ups before
the branch leaves it and the branch's own — so that the branch verifies on its own.
"""

from __future__ import annotations

import json
import math
import os
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from stratgraph_cli.errors import InputError
from stratgraph_cli.files import parse_json, read_text, write_atomic
from stratgraph_cli.pose import Pose

FORMAT = "stratgraph.trajectory/1"
#: Most bytes a trajectory file may have: verify's 200,000 samples of 30 joints are about
#: 120 MB of JSON (a larger file is refused before it is read).
MAX_TRAJECTORY_BYTES = 256 * 1024 * 1024


@dataclass(frozen=True)
class PlannerInfo:
    """What produced a trajectory: planner name, seed, wall time (s), iterations, tree sizes."""

    name: str
    seed: int | None = None
    wall_time: float = 0.0
    iterations: int = 0
    tree_sizes: tuple[int, ...] = ()


@dataclass(frozen=True)
class PickUp:
    """An object lying in the scene, held by manipulator ``by`` from ``time`` (s) on at ``grasp``."""

    object: str
    by: str
    time: float
    grasp: Pose


@dataclass
class TimedPath:
    """Times (s, non-decreasing), positions (one row per time) and node times (s)."""

    times: np.ndarray
    positions: np.ndarray
    node_times: dict[str, float] = field(default_factory=dict)

    @property
    def duration(self) -> float:
        """Time from the first to the last sample (s)."""
        return float(self.times[-1] - self.times[0]) if len(self.times) else 0.0


@dataclass
class Branch:
    """A conditional arc ``source -> target`` with its trajectory from the target onwards.

    ``pick_ups`` are the objects held along the branch, relative to the scene at the
    plan's start: those the nominal path picked up before the branch leaves it, and
    those the branch picks up itself (so a branch verifies as a trajectory of its own)."""

    source: str
    target: str
    priority: int
    condition: tuple[str, ...]
    path: TimedPath
    pick_ups: list[PickUp] = field(default_factory=list)


@dataclass
class Trajectory:
    """A planned (or recorded) trajectory of one robot for one strategy."""

    robot: str
    strategy: str
    joint_names: tuple[str, ...]
    times: np.ndarray
    positions: np.ndarray
    node_times: dict[str, float]
    planner: PlannerInfo
    branches: list[Branch] = field(default_factory=list)
    scene: str | None = None
    pick_ups: list[PickUp] = field(default_factory=list)

    @property
    def duration(self) -> float:
        """Time from the first to the last sample (s)."""
        return float(self.times[-1] - self.times[0]) if len(self.times) else 0.0

    def to_dict(self) -> dict:
        """The JSON object of this trajectory (the format of DESIGN.md)."""
        out = {
            "format": FORMAT,
            "robot": self.robot,
            "strategy": self.strategy,
            "joint_names": list(self.joint_names),
            "times": _floats(self.times),
            "positions": [_floats(row) for row in self.positions],
            "node_times": {k: float(v) for k, v in self.node_times.items()},
            "planner": {
                "name": self.planner.name,
                "seed": self.planner.seed,
                "iterations": int(self.planner.iterations),
                "tree_sizes": [int(n) for n in self.planner.tree_sizes],
            },
            "branches": [
                {
                    "condition": list(b.condition),
                    "priority": b.priority,
                    "from": b.source,
                    "to": b.target,
                    "trajectory": {
                        "times": _floats(b.path.times),
                        "positions": [_floats(row) for row in b.path.positions],
                        "node_times": {k: float(v) for k, v in b.path.node_times.items()},
                    },
                    **({"pick_ups": _pick_ups_json(b.pick_ups)} if b.pick_ups else {}),
                }
                for b in self.branches
            ],
        }
        if self.scene is not None:
            out["scene"] = self.scene
        if self.pick_ups:
            out["pick_ups"] = _pick_ups_json(self.pick_ups)
        return out


def _pick_ups_json(pick_ups: list[PickUp]) -> list[dict]:
    return [{"object": p.object, "by": p.by, "time": float(p.time),
             "grasp": {"xyz": _floats(p.grasp.xyz), "rpy": _floats(p.grasp.rpy)}} for p in pick_ups]


def _floats(values) -> list[float]:
    return [round(float(v), 12) for v in values]


def save_trajectory(trajectory: Trajectory, path: str | os.PathLike) -> None:
    """Write ``trajectory`` as JSON to ``path`` atomically."""
    write_atomic(path, json.dumps(trajectory.to_dict(), indent=1) + "\n")


def load_trajectory(path: str | os.PathLike) -> Trajectory:
    """Read and validate a trajectory JSON file; :class:`InputError` with a one-line cause."""
    p = Path(path)
    text = read_text(p, MAX_TRAJECTORY_BYTES)
    try:
        raw = parse_json(text)
    except json.JSONDecodeError as exc:
        raise InputError(f"{p}: not JSON: {exc.msg} at line {exc.lineno} column {exc.colno}") from None
    except ValueError as exc:  # an integer past Python's digit limit, nested too deeply
        raise InputError(f"{p}: not JSON: {str(exc).split(';')[0]}") from None
    return trajectory_from_dict(raw, str(p))


def trajectory_from_dict(raw: object, where: str = "<trajectory>") -> Trajectory:
    """Validate the JSON object of a trajectory; ``where`` names the source in errors."""
    obj = _object(raw, "the document", where)
    if obj.get("format") != FORMAT:
        raise InputError(f"{where}: format: expected {FORMAT!r}, got {obj.get('format')!r}")
    robot = _string(obj.get("robot"), "robot", where)
    strategy = _string(obj.get("strategy"), "strategy", where)
    names = obj.get("joint_names")
    if not isinstance(names, list) or not names or not all(isinstance(n, str) for n in names):
        raise InputError(f"{where}: joint_names: expected a non-empty list of joint names")
    if len(set(names)) != len(names):
        raise InputError(f"{where}: joint_names: duplicate joint name")
    path = _path(obj, len(names), "", where)
    planner_raw = _object(obj.get("planner"), "planner", where)
    seed = planner_raw.get("seed")
    if seed is not None and (isinstance(seed, bool) or not isinstance(seed, int)):
        raise InputError(f"{where}: planner.seed: expected an integer or null")
    sizes = planner_raw.get("tree_sizes", [])
    if not isinstance(sizes, list) or not all(isinstance(s, int) and not isinstance(s, bool) for s in sizes):
        raise InputError(f"{where}: planner.tree_sizes: expected a list of integers")
    iterations = planner_raw.get("iterations", 0)
    if isinstance(iterations, bool) or not isinstance(iterations, int):
        raise InputError(f"{where}: planner.iterations: expected an integer")
    planner = PlannerInfo(
        name=_string(planner_raw.get("name"), "planner.name", where),
        seed=seed,
        wall_time=_number(planner_raw.get("wall_time", 0.0), "planner.wall_time", where),
        iterations=iterations,
        tree_sizes=tuple(sizes),
    )
    branches_raw = obj.get("branches", [])
    if not isinstance(branches_raw, list):
        raise InputError(f"{where}: branches: expected a list")
    branches = []
    for i, b in enumerate(branches_raw):
        label = f"branches[{i}]"
        b = _object(b, label, where)
        condition = b.get("condition", [])
        if not isinstance(condition, list) or not all(isinstance(c, str) for c in condition):
            raise InputError(f"{where}: {label}.condition: expected a list of constraint texts")
        priority = b.get("priority", 0)
        if isinstance(priority, bool) or not isinstance(priority, int):
            raise InputError(f"{where}: {label}.priority: expected an integer")
        branches.append(Branch(
            source=_string(b.get("from"), f"{label}.from", where),
            target=_string(b.get("to"), f"{label}.to", where),
            priority=priority,
            condition=tuple(condition),
            path=_path(_object(b.get("trajectory"), f"{label}.trajectory", where), len(names),
                       f"{label}.trajectory.", where),
            pick_ups=_pick_ups(b.get("pick_ups", []), f"{label}.pick_ups", where),
        ))
    scene = obj.get("scene")
    if scene is not None and not isinstance(scene, str):
        raise InputError(f"{where}: scene: expected a string")
    pick_ups = _pick_ups(obj.get("pick_ups", []), "pick_ups", where)
    return Trajectory(robot, strategy, tuple(names), path.times, path.positions, path.node_times,
                      planner, branches, scene, pick_ups)


def _pick_ups(pick_ups_raw: object, prefix: str, where: str) -> list[PickUp]:
    """The validated pick-up list at ``prefix`` (``pick_ups`` or a branch's)."""
    if not isinstance(pick_ups_raw, list):
        raise InputError(f"{where}: {prefix}: expected a list")
    pick_ups = []
    for i, p in enumerate(pick_ups_raw):
        label = f"{prefix}[{i}]"
        p = _object(p, label, where)
        grasp = _object(p.get("grasp"), f"{label}.grasp", where)
        xyz, rpy = grasp.get("xyz"), grasp.get("rpy", [0.0, 0.0, 0.0])
        if not isinstance(xyz, list) or len(xyz) != 3 or not isinstance(rpy, list) or len(rpy) != 3:
            raise InputError(f"{where}: {label}.grasp: expected {{xyz: [x, y, z], rpy: [r, p, y]}}")
        pose = Pose(tuple(_number(v, f"{label}.grasp.xyz", where) for v in xyz),
                    tuple(_number(v, f"{label}.grasp.rpy", where) for v in rpy))
        pick_ups.append(PickUp(_string(p.get("object"), f"{label}.object", where),
                               _string(p.get("by"), f"{label}.by", where),
                               _number(p.get("time"), f"{label}.time", where), pose))
    return pick_ups


def _path(obj: dict, width: int, prefix: str, where: str) -> TimedPath:
    times = obj.get("times")
    positions = obj.get("positions")
    if not isinstance(times, list) or not times:
        raise InputError(f"{where}: {prefix}times: expected a non-empty list of numbers")
    t = np.array([_number(v, f"{prefix}times", where) for v in times], dtype=float)
    if np.any(np.diff(t) < 0):
        k = int(np.argmax(np.diff(t) < 0)) + 1
        raise InputError(f"{where}: {prefix}times: not non-decreasing at index {k}")
    if not isinstance(positions, list) or len(positions) != len(t):
        raise InputError(f"{where}: {prefix}positions: expected {len(t)} rows (one per time)")
    rows = np.empty((len(t), width))
    for k, row in enumerate(positions):
        if not isinstance(row, list) or len(row) != width:
            raise InputError(f"{where}: {prefix}positions[{k}]: expected {width} numbers (one per joint)")
        rows[k] = [_number(v, f"{prefix}positions[{k}]", where) for v in row]
    node_times_raw = _object(obj.get("node_times", {}), f"{prefix}node_times", where)
    node_times = {str(k): _number(v, f"{prefix}node_times.{k}", where) for k, v in node_times_raw.items()}
    return TimedPath(t, rows, node_times)


def _object(value: object, what: str, where: str) -> dict:
    if not isinstance(value, dict):
        raise InputError(f"{where}: {what}: expected a JSON object")
    return value


def _string(value: object, what: str, where: str) -> str:
    if not isinstance(value, str) or not value:
        raise InputError(f"{where}: {what}: expected a non-empty string")
    return value


def _number(value: object, what: str, where: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise InputError(f"{where}: {what}: expected a finite number, got {value!r}")
    return float(value)
