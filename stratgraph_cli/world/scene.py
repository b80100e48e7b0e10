"""Scenes: knowledge-base objects, obstacles, a start configuration and parameter bindings.

A scene YAML (SI units: m, rad)::

    robot: panda                      # optional default robot
    objects:
      table:  {type: Table, pose: {xyz: [0.6, 0, -0.75]}}
      box:    {type: Box, pose: {xyz: [0.5, 0, 0]}, allow_contact: [G1]}
      bottle: {type: Bottle, held_by: H1, grasp: grasp}   # or grasp: {xyz, rpy}
    obstacles:
      - {name: wall, shape: box, size: [0.02, 1.0, 1.0], pose: {xyz: [0, -0.6, 0.5]}}
    start: home                       # a named configuration, or {joint: value, ...}
    bind: {bottle: bottle}            # strategy parameter -> scene object

``pose`` is the object's origin in the world; ``grasp`` is the object's pose in the
holding manipulator's tip frame (a name instead of a pose means: the tip coincides
with that frame of the object). A held object moves rigidly with the tip and is not
checked against the hand holding it; ``allow_contact`` lists manipulators whose
links may touch an object (e.g. the hand that is to grasp it). Poses returned are
4×4 matrices (frame → world); Jacobians 6×nv world-aligned at the given point.
"""

from __future__ import annotations

from collections import Counter
from dataclasses import dataclass
from pathlib import Path
from typing import Iterable, Mapping

import numpy as np
import pinocchio as pin

from stratgraph_cli import resources
from stratgraph_cli.errors import InputError, KnowledgeBaseError, RobotError, SceneError
from stratgraph_cli.kb import KnowledgeBase, ObjectType, Primitive, load_knowledge_base
from stratgraph_cli.pose import Pose
from stratgraph_cli.world.collision import CollisionWorld, WorldObject
from stratgraph_cli.world.model import Robot, jacobian_at_point, load_robot
from stratgraph_cli.world.obstacles import ObstacleTree
from stratgraph_cli.world.shapes import coal_shape, se3
from stratgraph_cli.world.yaml_input import finite_number, finite_numbers, first_key, read_pose, read_yaml_mapping, shown_value

_TOP_LEVEL_KEYS = {"robot", "objects", "obstacles", "start", "bind", "description"}
_OBJECT_KEYS = {"type", "pose", "held_by", "grasp", "allow_contact"}
_OBSTACLE_KEYS = {"name", "shape", "size", "pose"}


@dataclass(frozen=True)
class SceneObject:
    """A knowledge-base object in the scene: at ``pose`` (world) or held by ``held_by`` at ``grasp`` (tip frame)."""

    name: str
    type: ObjectType
    pose: Pose | None = None
    held_by: str | None = None
    grasp: Pose | None = None
    allow_contact: tuple[str, ...] = ()

    @property
    def is_held(self) -> bool:
        return self.held_by is not None


@dataclass(frozen=True)
class Obstacle:
    """A primitive obstacle (box, sphere, cylinder, capsule) at ``pose`` in the world."""

    name: str
    primitive: Primitive


class Scene:
    """A loaded scene bound to a robot (see :func:`load_scene`)."""

    def __init__(self, path: Path, robot: Robot, kb: KnowledgeBase, objects: dict[str, SceneObject],
                 obstacles: list[Obstacle], start: np.ndarray, start_name: str | None,
                 bindings: dict[str, str], obstacle_tree: ObstacleTree | None = None) -> None:
        self.path = path
        self.robot = robot
        self.kb = kb
        self.objects = objects
        self.obstacles = obstacles
        self.start = start
        self.start_name = start_name
        self.bindings = bindings
        self._world: CollisionWorld | None = None
        self._obstacle_tree = obstacle_tree
        self._grasp = {name: o.grasp.matrix() for name, o in objects.items() if o.grasp is not None}
        self._pose = {name: o.pose.matrix() for name, o in objects.items() if o.pose is not None}

    # ---- lookup ---------------------------------------------------------------------
    def object(self, name: str) -> SceneObject:
        """The scene object ``name`` (or the object bound to parameter ``name``)."""
        name = self.bindings.get(name, name)
        if name not in self.objects:
            known = ", ".join(self.objects) or "none"
            raise SceneError(f"{self.path}: no object {name!r} in the scene (objects: {known})")
        return self.objects[name]

    def bind_for(self, parameters: Iterable | Mapping[str, str]) -> dict[str, str]:
        """Map each strategy parameter (name) to the name of its scene object.

        ``parameters``: items with ``.name`` (model Parameters), a mapping name → type
        name, or plain names. Types are not required to match: a strategy written for a
        Cup runs with a Glass (a missing frame fails later, naming the frame). A
        parameter not in ``bind`` binds to a scene object of the same name.
        """
        if isinstance(parameters, Mapping):
            names = list(parameters)
        else:
            names = [p if isinstance(p, str) else p.name for p in parameters]
        out: dict[str, str] = {}
        for name in names:
            target = self.bindings.get(name, name if name in self.objects else None)
            if target is None:
                raise SceneError(f"{self.path}: strategy parameter {name!r} is not bound (add `bind: {{{name}: OBJECT}}`)")
            if target not in self.objects:
                raise SceneError(f"{self.path}: bind: {name} -> {target!r}: no such object in the scene")
            out[name] = target
        return out

    # ---- poses and Jacobians ------------------------------------------------------
    def object_pose(self, name: str, q: np.ndarray) -> np.ndarray:
        """4×4 world pose of the origin of object ``name`` at configuration ``q``."""
        obj = self.object(name)
        if obj.held_by is None:
            return self._pose[obj.name]
        tip = self.robot.manipulators[obj.held_by].tip_id
        return self.robot.frame_pose(tip, q) @ self._grasp[obj.name]

    def frame_pose(self, name: str, frame: str | None, q: np.ndarray) -> np.ndarray:
        """4×4 world pose of the named ``frame`` of object ``name`` (None = its origin) at ``q``.

        ``name`` may also be a manipulator (``H1``: its tip frame; ``frame`` then names
        a robot frame or is None).
        """
        if name in self.robot.manipulators:
            manipulator = self.robot.manipulators[name]
            return self.robot.frame_pose(frame if frame is not None else manipulator.tip_id, q)
        return self.object_pose(name, q) @ self._frame_offset(name, frame)

    def _frame_offset(self, name: str, frame: str | None) -> np.ndarray:
        obj = self.object(name)
        try:
            return obj.type.frame(frame).matrix()
        except KeyError as exc:
            raise SceneError(f"{self.path}: {exc.args[0]} (object {obj.name!r})") from None

    def frame_jacobian(self, name: str, frame: str | None, q: np.ndarray) -> np.ndarray:
        """6×nv world-aligned Jacobian of an object's frame (zeros for an object not held)."""
        if name in self.robot.manipulators:
            manipulator = self.robot.manipulators[name]
            return self.robot.frame_jacobian(frame if frame is not None else manipulator.tip_id, q)
        obj = self.object(name)
        if obj.held_by is None:
            return np.zeros((6, self.robot.nv))
        tip_pose, jacobian = self.robot.pose_and_jacobian(self.robot.manipulators[obj.held_by].tip_id, q)
        point = (tip_pose @ self._grasp[obj.name] @ self._frame_offset(name, frame))[:3, 3]
        lever = point - tip_pose[:3, 3]
        return jacobian_at_point(jacobian, lever)

    # ---- collision ------------------------------------------------------------------
    def collision_world(self) -> CollisionWorld:
        """The robot with every object and obstacle of the scene (built once)."""
        if self._world is None:
            self._world = CollisionWorld.build(self.robot.model, self.robot.geometry, self._world_objects(),
                                               self.obstacle_tree())
        return self._world

    def obstacle_tree(self) -> ObstacleTree:
        """The obstacles in one static broad phase (built once; a copy of the scene made
        with ``obstacle_tree=`` this shares it)."""
        if self._obstacle_tree is None:
            shapes = [o.primitive for o in self.obstacles]
            self._obstacle_tree = ObstacleTree([o.name for o in self.obstacles],
                                               [coal_shape(p.shape, p.size) for p in shapes],
                                               [se3(p.pose) for p in shapes])
        return self._obstacle_tree

    def in_collision(self, q: np.ndarray) -> bool:
        """True if the robot at ``q`` collides with itself, the scene or a held object."""
        return self.collision_world().in_collision(q)

    def collisions(self, q: np.ndarray) -> list[tuple[str, str]]:
        """Colliding pairs at ``q`` (robot link or object names)."""
        return self.collision_world().collisions(q)

    def manipulator_joints(self, name: str) -> set[int]:
        """Joint ids moved by a manipulator's joints (their subtrees, mimics included)."""
        model = self.robot.model
        ids: set[int] = set()
        for joint in self.robot.manipulators[name].joints:
            ids.update(model.subtrees[model.getJointId(joint)])
        for mimicking, mimicked in zip(model.mimicking_joints, model.mimicked_joints):
            if mimicked in ids:
                ids.update(model.subtrees[mimicking])
        return ids

    def _manipulator_geometries(self, name: str) -> set[int]:
        """Robot geometry indices of a manipulator's links that its joints do not move: the
        links its joints are mounted on (a hand's palm; the Barrett hand's knuckle of F3)
        and those fixed below them — part of the hand, on the arm's last joint."""
        model, geometry = self.robot.model, self.robot.geometry
        moved = self.manipulator_joints(name)
        mounts = set()
        for joint in self.robot.manipulators[name].joints:
            if model.parents[model.getJointId(joint)] not in moved:  # mounted on a link it does not move
                mounts.add(model.frames[model.getFrameId(joint, pin.FrameType.JOINT)].parentFrame)

        def mounted(frame_id: int) -> bool:
            while frame_id != 0:
                if frame_id in mounts:
                    return True
                frame = model.frames[frame_id]
                if frame.type not in (pin.FrameType.BODY, pin.FrameType.FIXED_JOINT):
                    return False
                frame_id = frame.parentFrame
            return False

        return {i for i, g in enumerate(geometry.geometryObjects)
                if g.parentJoint not in moved and mounted(g.parentFrame)}

    def _world_objects(self) -> list[WorldObject]:
        model = self.robot.model
        out: list[WorldObject] = []
        for obj in self.objects.values():
            ignore: set[int] = set()
            geometries: set[int] = set()
            for manipulator in obj.allow_contact:
                ignore |= self.manipulator_joints(manipulator)
                geometries |= self._manipulator_geometries(manipulator)
            if obj.held_by is not None:
                tip = model.frames[self.robot.manipulators[obj.held_by].tip_id]
                ignore.update(model.subtrees[tip.parentJoint])  # the hand holding it, fingers included
                base = tip.placement * se3(obj.grasp)
                joint, frame = tip.parentJoint, self.robot.manipulators[obj.held_by].tip_id
            else:
                base, joint, frame = se3(obj.pose), 0, 0
            for primitive in obj.type.geometry:
                out.append(WorldObject(obj.name, coal_shape(primitive.shape, primitive.size),
                                       base * se3(primitive.pose), joint, frame, frozenset(ignore),
                                       frozenset(geometries)))
        return out

    def __repr__(self) -> str:
        return f"Scene({self.path.name!r}, robot={self.robot.name!r}, objects={list(self.objects)})"


# ---- loading -------------------------------------------------------------------------
def _mapping(value: object, what: str, path: Path) -> dict:
    if value is None:
        return {}
    if not isinstance(value, dict):
        raise SceneError(f"{path}: {what}: expected a mapping")
    return value


def _manipulator_names(value: object, what: str, robot: Robot, path: Path, arm: bool = False) -> tuple[str, ...]:
    names = [value] if isinstance(value, str) else value
    if not isinstance(names, list) or not all(isinstance(n, str) for n in names):
        raise SceneError(f"{path}: {what}: expected manipulator names")
    for name in names:
        if name not in robot.manipulators:
            known = ", ".join(robot.manipulators) or "none"
            raise SceneError(f"{path}: {what}: robot {robot.name} has no manipulator {name!r} (has {known})")
        if arm and robot.manipulators[name].tip_id < 0:
            raise SceneError(f"{path}: {what}: manipulator {name} has no tip frame to hold an object")
    return tuple(names)


def _scene_object(name: str, raw: object, robot: Robot, kb: KnowledgeBase, path: Path) -> SceneObject:
    spec = _mapping(raw, f"objects.{name}", path)
    unknown = set(spec) - _OBJECT_KEYS
    if unknown:
        raise SceneError(f"{path}: objects.{name}: unknown key {first_key(unknown)}")
    type_name = spec.get("type")
    if not isinstance(type_name, str):
        raise SceneError(f"{path}: objects.{name}: needs a type (a knowledge-base object type)")
    try:
        obj_type = kb.get(type_name)
    except KeyError as exc:
        raise SceneError(f"{path}: objects.{name}: {exc.args[0]}") from None
    allow = _manipulator_names(spec.get("allow_contact", []), f"objects.{name}.allow_contact", robot, path)
    if "held_by" in spec:
        if "pose" in spec:
            raise SceneError(f"{path}: objects.{name}: give either pose or held_by, not both")
        if isinstance(spec["held_by"], list) and len(spec["held_by"]) != 1:
            raise SceneError(f"{path}: objects.{name}.held_by: expected one manipulator name, got {len(spec['held_by'])}")
        (holder,) = _manipulator_names(spec["held_by"], f"objects.{name}.held_by", robot, path, arm=True)
        grasp_raw = spec.get("grasp")
        if isinstance(grasp_raw, str):
            if grasp_raw not in obj_type.frames:
                raise SceneError(f"{path}: objects.{name}.grasp: {type_name} has no frame {grasp_raw!r}")
            grasp = obj_type.frames[grasp_raw].inverse()
        else:
            grasp = read_pose(grasp_raw, f"objects.{name}.grasp", path, SceneError)
        return SceneObject(name, obj_type, None, holder, grasp, allow)
    if "grasp" in spec:
        raise SceneError(f"{path}: objects.{name}: grasp needs held_by")
    if "pose" not in spec:
        raise SceneError(f"{path}: objects.{name}: needs a pose or held_by")
    return SceneObject(name, obj_type, read_pose(spec["pose"], f"objects.{name}.pose", path, SceneError), None, None, allow)


def _obstacle(index: int, raw: object, path: Path) -> Obstacle:
    what = f"obstacles[{index}]"
    spec = _mapping(raw, what, path)
    unknown = set(spec) - _OBSTACLE_KEYS
    if unknown:
        raise SceneError(f"{path}: {what}: unknown key {first_key(unknown)}")
    name = spec.get("name", f"obstacle{index}")
    shape, size = spec.get("shape"), spec.get("size")
    if isinstance(name, (list, dict)) or not isinstance(shape, str):
        raise SceneError(f"{path}: {what}: name and shape are words, got {shown_value(name)} and {shown_value(shape)}")
    if not isinstance(size, list):
        raise SceneError(f"{path}: {what}: size: expected a list of numbers")
    size_values = finite_numbers(size, len(size), f"{what}.size", path, SceneError)
    try:
        coal_shape(str(shape), size_values)
    except ValueError as exc:
        raise SceneError(f"{path}: {what}: {exc}") from None
    return Obstacle(str(name), Primitive(str(shape), size_values, read_pose(spec.get("pose"), f"{what}.pose", path, SceneError)))


def _start(raw: object, robot: Robot, path: Path) -> tuple[np.ndarray, str | None]:
    try:
        if raw is None:
            name = "home" if "home" in robot.configurations else None
            return (robot.configuration(name) if name else robot.configuration_from({})), name
        if isinstance(raw, str):
            return robot.configuration(raw), raw
        if isinstance(raw, dict):
            values = {str(j): finite_number(v, f"start.{j}", path, SceneError, "rad or m") for j, v in raw.items()}
            return robot.configuration_from(values), None
    except RobotError as exc:
        raise SceneError(f"{path}: start: {str(exc).split(': ', 1)[-1]}") from None
    raise SceneError(f"{path}: start: expected a configuration name or a joint map")


def load_scene(path: str | Path, robot: Robot | str | Path | None = None, kb: KnowledgeBase | None = None) -> Scene:
    """Load and validate a scene for ``robot`` (default: the scene's ``robot`` entry).

    ``kb`` defaults to the shipped knowledge base. Raises SceneError (one line, naming
    the file) for anything that does not resolve.
    """
    scene_path = Path(path).resolve()
    raw = read_yaml_mapping(scene_path, _TOP_LEVEL_KEYS, SceneError)
    if robot is None:
        if "robot" in raw and not isinstance(raw["robot"], str):
            raise SceneError(f"{scene_path}: robot: expected a robot's name or robot.yaml path, "
                             f"got {type(raw['robot']).__name__} {str(raw['robot'])[:40]}")
        if not isinstance(raw.get("robot"), str):
            raise SceneError(f"{scene_path}: no robot given and the scene names none (add `robot: NAME`)")
        try:
            robot = load_robot(raw["robot"])
        except InputError as exc:
            raise SceneError(f"{scene_path}: robot: {exc}") from None
    elif not isinstance(robot, Robot):
        robot = load_robot(robot)
    if kb is None:
        try:
            kb = load_knowledge_base()
        except KnowledgeBaseError as exc:
            raise SceneError(f"{scene_path}: knowledge base does not load: {exc}") from None
    objects = {str(n): _scene_object(str(n), spec, robot, kb, scene_path)
               for n, spec in _mapping(raw.get("objects"), "objects", scene_path).items()}
    obstacles_raw = raw.get("obstacles") or []
    if not isinstance(obstacles_raw, list):
        raise SceneError(f"{scene_path}: obstacles: expected a list")
    obstacles = [_obstacle(i, o, scene_path) for i, o in enumerate(obstacles_raw)]
    names = [o.name for o in obstacles] + list(objects)
    uses = Counter(names)
    duplicate = next((n for n in names if uses[n] > 1), None)
    if duplicate is not None:
        raise SceneError(f"{scene_path}: the name {duplicate!r} is used twice (objects and obstacles need unique names)")
    held = {}
    for obj in objects.values():
        if obj.held_by in held:
            raise SceneError(f"{scene_path}: objects.{obj.name}: {obj.held_by} already holds {held[obj.held_by]!r}")
        if obj.held_by:
            held[obj.held_by] = obj.name
    bindings = {}
    for parameter, target in _mapping(raw.get("bind"), "bind", scene_path).items():
        if not isinstance(target, str) or target not in objects:
            raise SceneError(f"{scene_path}: bind.{parameter}: no object {shown_value(target)} in the scene")
        bindings[str(parameter)] = target
    start, start_name = _start(raw.get("start"), robot, scene_path)
    return Scene(scene_path, robot, kb, objects, obstacles, start, start_name, bindings)


def default_scene(robot: Robot) -> Path:
    """Path of the robot's default scene (robot.yaml ``default_scene``); SceneError if none."""
    scene = robot.description.default_scene
    if scene is None:
        raise SceneError(f"{robot.path}: robot {robot.name} has no default_scene; pass --scene FILE")
    if not scene.is_file():
        raise SceneError(f"{robot.path}: default_scene {scene.name} not found in {resources.scenes_dir()}")
    return scene
