"""Reading ``robot.yaml``: the validated description of a robot, before any model is built.

A robot.yaml names a URDF (and optionally an SRDF) either by a path relative to the
YAML file or inside an installed package (``{package: example-robot-data, path: ...}``),
its manipulators (arms ``H1..`` with a tip frame, hands ``G1..``), sensors, named
configurations, locked joints and collision overrides. Errors are :class:`RobotError`
with a one-line message naming the file.
"""

from __future__ import annotations

import importlib.metadata
import re
from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path

from stratgraph_cli import resources
from stratgraph_cli.errors import InputError, RobotError
from stratgraph_cli.files import read_text
from stratgraph_cli.world.urdf_collision import check_collision_elements
from stratgraph_cli.world.yaml_input import finite_number, first_key, read_pose, read_yaml_mapping, shown_value

MANIPULATOR_NAME = re.compile(r"^[HG][1-9][0-9]*$")
SENSOR_NAME = re.compile(r"^F[1-9][0-9]*$")
SENSOR_TYPES = ("wrench",)
_TOP_LEVEL_KEYS = {
    "name", "urdf", "srdf", "manipulators", "sensors", "configurations",
    "default_scene", "locked_joints", "collision", "description", "frames",
}


@dataclass(frozen=True)
class ManipulatorSpec:
    """A manipulator as written in robot.yaml: ``H1`` (arm) or ``G1`` (hand)."""

    name: str
    joints: tuple[str, ...]
    tip: str | None = None
    fingertips: tuple[str, ...] = ()


@dataclass(frozen=True)
class FrameSpec:
    """An extra frame of robot.yaml ``frames``, fixed to the URDF frame ``parent`` at
    ``xyz`` (m) and ``rpy`` (rad, URDF roll-pitch-yaw) in it (e.g. a fingertip's pad)."""

    name: str
    parent: str
    xyz: tuple[float, float, float] = (0.0, 0.0, 0.0)
    rpy: tuple[float, float, float] = (0.0, 0.0, 0.0)


@dataclass(frozen=True)
class SensorSpec:
    """A sensor as written in robot.yaml (``F1: {type: wrench, frame: ...}``)."""

    name: str
    type: str
    frame: str


@dataclass(frozen=True)
class CollisionSpec:
    """Collision overrides: links whose cylinders are capsules, extra disabled link pairs."""

    capsules: tuple[str, ...] = ()
    disable: tuple[tuple[str, str], ...] = ()


@dataclass(frozen=True)
class RobotDescription:
    """Everything robot.yaml says, with file references resolved to absolute paths."""

    name: str
    path: Path
    urdf: Path
    srdf: Path | None
    package_dirs: tuple[Path, ...]
    manipulators: dict[str, ManipulatorSpec]
    sensors: dict[str, SensorSpec]
    configurations: dict[str, dict[str, float]]
    locked_joints: dict[str, float] = field(default_factory=dict)
    collision: CollisionSpec = CollisionSpec()
    default_scene: Path | None = None
    frames: dict[str, FrameSpec] = field(default_factory=dict)
    #: The URDF's collision meshes: (where, resolved file), confined as the paths above.
    meshes: tuple[tuple[str, Path], ...] = ()


def resolve_robot_path(name_or_path: str | Path) -> Path:
    """The robot.yaml of a shipped robot name, a robot folder or a robot.yaml path."""
    text = str(name_or_path)
    candidate = Path(text)
    if candidate.is_file():
        return candidate
    if candidate.is_dir() and (candidate / "robot.yaml").is_file():
        return candidate / "robot.yaml"
    shipped = resources.robots_dir() / text / "robot.yaml"
    if "/" not in text and shipped.is_file():
        return shipped
    known = ", ".join(shipped_robot_names()) or "none"
    raise RobotError(f"{text}: no such robot (not a robot.yaml path; shipped robots: {known})")


def shipped_robot_names() -> list[str]:
    """Names of the robots under ``resources.robots_dir()`` that have a robot.yaml."""
    root = resources.robots_dir()
    if not root.is_dir():
        return []
    return sorted(p.parent.name for p in root.glob("*/robot.yaml"))


@lru_cache(maxsize=None)
def _package_root(package: str) -> Path | None:
    """``<prefix>/share/<package>`` of an installed distribution, found via its file list."""
    try:
        dist = importlib.metadata.distribution(package)
    except importlib.metadata.PackageNotFoundError:
        return None
    marker = f"share/{package}/"
    for entry in dist.files or ():
        posix = entry.as_posix()
        index = posix.find(marker)
        if index >= 0:
            return Path(dist.locate_file(posix[: index + len(marker) - 1])).resolve()
    return None


def _resolve_file(value: object, base: Path, key: str, yaml_path: Path) -> Path:
    if isinstance(value, str):
        resolved = inside(base, value, key, yaml_path)
    elif isinstance(value, dict) and set(value) == {"package", "path"}:
        root = _package_root(str(value["package"]))
        if root is None:
            raise RobotError(f"{yaml_path}: {key}: package {shown_value(value['package'])} is not installed")
        resolved = inside(root, str(value["path"]), key, yaml_path, f"package {value['package']}")
    else:
        raise RobotError(f"{yaml_path}: {key}: expected a path or {{package: NAME, path: PATH}}")
    if not resolved.is_file():
        raise RobotError(f"{yaml_path}: {key}: file not found: {resolved}")
    return resolved


def inside(base: Path, relative: str, key: str, yaml_path: Path, folder: str = "the robot's folder") -> Path:
    """``base / relative`` resolved; RobotError if ``relative`` is absolute or leads out of ``base``.

    A robot description names only files in its own folder (or in the package it
    names): a robot.yaml someone hands over cannot make stratgraph read elsewhere.
    """
    shown = shown_value(relative)
    if Path(relative).is_absolute():
        raise RobotError(f"{yaml_path}: {key}: {shown} is an absolute path; paths in a robot description are "
                         f"relative to {folder}")
    resolved = (base / relative).resolve()
    if not resolved.is_relative_to(base.resolve()):
        raise RobotError(f"{yaml_path}: {key}: {shown} leads out of {folder}")
    return resolved


def _package_dirs(text: str, yaml_path: Path) -> tuple[Path, ...]:
    """Folders that resolve ``package://NAME/...`` URIs of the URDF ``text`` (installed packages)."""
    dirs: list[Path] = [yaml_path.parent, yaml_path.parent.parent]
    for name in sorted(set(re.findall(r"package://([^/\"']+)/", text))):
        root = _package_root(name)
        if root is not None:
            dirs.append(root.parent)
    return tuple(dict.fromkeys(dirs))


def _mapping(value: object, what: str, yaml_path: Path) -> dict:
    if value is None:
        return {}
    if not isinstance(value, dict):
        raise RobotError(f"{yaml_path}: {what}: expected a mapping, got {type(value).__name__}")
    return value


def _names(value: object, what: str, yaml_path: Path) -> tuple[str, ...]:
    if value is None:
        return ()
    if not isinstance(value, list) or not all(isinstance(v, str) for v in value):
        raise RobotError(f"{yaml_path}: {what}: expected a list of names")
    return tuple(value)


def _manipulators(raw: object, yaml_path: Path) -> dict[str, ManipulatorSpec]:
    out: dict[str, ManipulatorSpec] = {}
    for name, spec in _mapping(raw, "manipulators", yaml_path).items():
        name = str(name)
        if not MANIPULATOR_NAME.match(name):
            raise RobotError(f"{yaml_path}: manipulators: {name!r} is not H<n> (arm) or G<n> (hand)")
        spec = _mapping(spec, f"manipulators.{name}", yaml_path)
        unknown = set(spec) - {"joints", "tip", "fingertips"}
        if unknown:
            raise RobotError(f"{yaml_path}: manipulators.{name}: unknown key {first_key(unknown)}")
        joints = _names(spec.get("joints"), f"manipulators.{name}.joints", yaml_path)
        if not joints:
            raise RobotError(f"{yaml_path}: manipulators.{name}: needs a non-empty list of joints")
        tip = spec.get("tip")
        if tip is not None and not isinstance(tip, str):
            raise RobotError(f"{yaml_path}: manipulators.{name}.tip: expected a frame name")
        if name.startswith("H") and tip is None:
            raise RobotError(f"{yaml_path}: manipulators.{name}: an arm needs a tip frame")
        fingertips = _names(spec.get("fingertips"), f"manipulators.{name}.fingertips", yaml_path)
        out[name] = ManipulatorSpec(name, joints, tip, fingertips)
    return out


def _sensors(raw: object, yaml_path: Path) -> dict[str, SensorSpec]:
    out: dict[str, SensorSpec] = {}
    for name, spec in _mapping(raw, "sensors", yaml_path).items():
        name = str(name)
        if not SENSOR_NAME.match(name):
            raise RobotError(f"{yaml_path}: sensors: {name!r} is not F<n>")
        spec = _mapping(spec, f"sensors.{name}", yaml_path)
        kind, frame = spec.get("type"), spec.get("frame")
        if kind not in SENSOR_TYPES:
            raise RobotError(f"{yaml_path}: sensors.{name}.type: expected one of {', '.join(SENSOR_TYPES)}, got {shown_value(kind)}")
        if not isinstance(frame, str):
            raise RobotError(f"{yaml_path}: sensors.{name}: needs a frame name")
        out[name] = SensorSpec(name, kind, frame)
    return out


def _joint_values(raw: object, what: str, yaml_path: Path) -> dict[str, float]:
    return {str(j): finite_number(v, f"{what}.{j}", yaml_path, RobotError, "rad or m") for j, v in _mapping(raw, what, yaml_path).items()}


def _collision(raw: object, yaml_path: Path) -> CollisionSpec:
    spec = _mapping(raw, "collision", yaml_path)
    unknown = set(spec) - {"capsules", "disable"}
    if unknown:
        raise RobotError(f"{yaml_path}: collision: unknown key {first_key(unknown)} (expected capsules, disable)")
    pairs = []
    for pair in spec.get("disable") or []:
        if not (isinstance(pair, list) and len(pair) == 2 and all(isinstance(p, str) for p in pair)):
            raise RobotError(f"{yaml_path}: collision.disable: expected pairs of link names, got {shown_value(pair)}")
        pairs.append((pair[0], pair[1]))
    return CollisionSpec(_names(spec.get("capsules"), "collision.capsules", yaml_path), tuple(pairs))


def _frames(raw: object, yaml_path: Path) -> dict[str, FrameSpec]:
    out: dict[str, FrameSpec] = {}
    for name, spec in _mapping(raw, "frames", yaml_path).items():
        what = f"frames.{name}"
        spec = _mapping(spec, what, yaml_path)
        unknown = set(spec) - {"parent", "xyz", "rpy"}
        if unknown:
            raise RobotError(f"{yaml_path}: {what}: unknown key {first_key(unknown)} (expected parent, xyz, rpy)")
        if not isinstance(spec.get("parent"), str):
            raise RobotError(f"{yaml_path}: {what}: needs the name of its parent frame")
        pose = read_pose(spec, what, yaml_path, RobotError, extra=frozenset({"parent"}))
        out[str(name)] = FrameSpec(str(name), spec["parent"], pose.xyz, pose.rpy)
    return out


def _default_scene(name: str, base: Path, yaml_path: Path) -> Path:
    """The scene ``name`` beside the robot.yaml, else in the shipped scenes; never outside those folders."""
    beside = inside(base, name, "default_scene", yaml_path)
    if beside.is_file():
        return beside
    return inside(resources.scenes_dir(), name, "default_scene", yaml_path, "the robot's folder or the shipped scenes")


def read_description(path: str | Path) -> RobotDescription:
    """Parse and validate a robot.yaml (file references resolved, not yet loaded)."""
    yaml_path = Path(path).resolve()
    raw = read_yaml_mapping(yaml_path, _TOP_LEVEL_KEYS, RobotError)
    if "urdf" not in raw:
        raise RobotError(f"{yaml_path}: missing key 'urdf'")
    base = yaml_path.parent
    urdf = _resolve_file(raw["urdf"], base, "urdf", yaml_path)
    srdf = _resolve_file(raw["srdf"], base, "srdf", yaml_path) if raw.get("srdf") is not None else None
    try:
        urdf_text = read_text(urdf)
    except InputError as exc:
        raise RobotError(str(exc)) from None
    package_dirs = _package_dirs(urdf_text, yaml_path)
    folders, folder_name = (base,), "the robot's folder"
    if isinstance(raw["urdf"], dict):  # or in the URDF's package, as the URDF is
        folders += (_package_root(str(raw["urdf"]["package"])),)  # type: ignore[assignment]
        folder_name += f" or package {raw['urdf']['package']}"
    meshes = check_collision_elements(urdf_text, urdf, package_dirs, folders, folder_name)
    default_scene = None
    if raw.get("default_scene") is not None:
        if not isinstance(raw["default_scene"], str):
            raise RobotError(f"{yaml_path}: default_scene: expected a scene file name")
        default_scene = _default_scene(raw["default_scene"], base, yaml_path)
    configurations = {
        str(name): _joint_values(values, f"configurations.{name}", yaml_path)
        for name, values in _mapping(raw.get("configurations"), "configurations", yaml_path).items()
    }
    return RobotDescription(
        name=str(raw.get("name") or base.name),
        path=yaml_path,
        urdf=urdf,
        srdf=srdf,
        package_dirs=package_dirs,
        manipulators=_manipulators(raw.get("manipulators"), yaml_path),
        sensors=_sensors(raw.get("sensors"), yaml_path),
        configurations=configurations,
        locked_joints=_joint_values(raw.get("locked_joints"), "locked_joints", yaml_path),
        collision=_collision(raw.get("collision"), yaml_path),
        default_scene=default_scene,
        frames=_frames(raw.get("frames"), yaml_path),
        meshes=meshes,
    )
