"""A MuJoCo model of a robot in a scene: the robot's URDF, its actuators and sensors, the objects.

:func:`build_model` turns a :class:`~stratgraph_cli.world.Robot` and a
:class:`~stratgraph_cli.world.scene.Scene` into a compiled ``mujoco.MjModel`` with the
name tables a controller and a monitor need (:class:`SimModel`):

- the robot from its URDF (MuJoCo's own URDF reader, every link a body, static ones kept
  so that every URDF frame can be read), the cylinders the robot.yaml turns into capsules
  as capsules (the planner's collision shapes), extra robot.yaml frames as sites; mimic
  joints (coupled fingers) follow their joint through an equality constraint;
- one position actuator per non-mimic joint, its force bounded by the URDF's effort
  limit and its target by the joint's position limits; a hand's joints damped as geared
  drives (the effort limit over the velocity limit: at full effort a finger moves at its
  velocity limit at most, so one slipping off an object does not snap shut) (velocity limits are the
  controller's: it never commands a reference faster than the URDF allows); robot
  links are gravity-compensated (as a real arm controller does);
- a force/torque sensor at the site of every ``wrench`` sensor of the robot.yaml;
- every scene object with its knowledge-base primitives: an object the strategy may move
  (bound to a parameter, or held) is a free body with its mass
  (``properties.mass``, kg) and friction (``properties.friction``), held in a hand only by
  contact and friction; the others and the obstacles are static.

The robot does not collide with itself here (the planner checks that); it collides with
every object and obstacle. Units SI (m, kg, s, N); poses are world frame.
"""

from __future__ import annotations

import re
import xml.etree.ElementTree as ElementTree
from dataclasses import dataclass, field

import numpy as np

from stratgraph_cli.errors import RobotError
from stratgraph_cli.pose import Pose

#: Physics step (s).
TIMESTEP = 0.002
#: Default friction (sliding, torsional, rolling) of an object without ``properties.friction``.
DEFAULT_FRICTION = (1.0, 0.005, 0.0001)
#: Density (kg/m³) of an object whose type gives no mass.
DEFAULT_DENSITY = 500.0
#: Position error (rad or m) at which an actuator reaches its effort limit: kp = effort / this.
FULL_EFFORT_ERROR = 0.01
#: rad (or m): a joint's limit constraint acts from this far inside the limit (MuJoCo's
#: limits are soft: one acting only at the limit is overrun by a few µrad)
LIMIT_MARGIN = 0.002
#: The joint limits' constraint time constant (s) and damping ratio: MuJoCo's default (0.02 s)
#: lets a hand's spread joint sag past its stop by 15 µrad under the arm's first motion
LIMIT_SOLREF = (2 * TIMESTEP, 1.0)
#: Iterations of MuJoCo's noslip solver per step (no creep of a held object)
NOSLIP_ITERATIONS = 4
#: Joint damping (N·m·s/rad) at least; a joint's damping is its effort limit over its velocity limit.
MIN_DAMPING = 0.5
#: Collision bits: robot geoms collide with the world, not with each other.
ROBOT_CONTYPE, ROBOT_CONAFFINITY = 1, 2
WORLD_CONTYPE, WORLD_CONAFFINITY = 2, 3


@dataclass
class ObjectOverride:
    """How the simulated object differs from the modelled one: its pose, mass (kg), friction."""

    pose: Pose | None = None
    mass: float | None = None
    friction: float | None = None


@dataclass
class SimModel:
    """A compiled MuJoCo model with the addresses of the robot's joints, actuators and sensors."""

    model: object  #: mujoco.MjModel
    joint_names: tuple[str, ...]  #: the robot's non-mimic joints, in Robot.joint_names order
    qpos: np.ndarray  #: qpos address of each of joint_names
    dof: np.ndarray  #: dof address of each of joint_names
    actuators: np.ndarray  #: actuator id of each of joint_names
    frames: dict[str, int]  #: URDF link or robot.yaml frame → body id (links) or -1 - site id (sites)
    objects: dict[str, int]  #: scene object → body id
    free_objects: tuple[str, ...]  #: the scene objects that move
    sensors: dict[str, tuple[int, int, int]]  #: wrench sensor → (force adr, torque adr, site id)
    sensor_bodies: dict[str, np.ndarray] = field(default_factory=dict)  #: wrench sensor → ids of the bodies it carries
    fingers: dict[str, int] = field(default_factory=dict)  #: fingertip frame → body id of the finger link it ends


def _mujoco():
    try:
        import mujoco
    except ImportError:  # pragma: no cover - the sim extra is missing
        raise RobotError("stratgraph simulate needs MuJoCo: pip install 'stratgraph[sim]'") from None
    return mujoco


def _urdf_text(robot) -> tuple[str, dict[str, tuple[str, float, float]]]:
    """The robot's URDF with MuJoCo's compiler options and resolved mesh paths; and its
    mimic joints (joint → (followed joint, multiplier, offset))."""
    desc = robot.description
    text = desc.urdf.read_text(encoding="utf-8")
    root = ElementTree.fromstring(text)
    mimics: dict[str, tuple[str, float, float]] = {}
    for joint in root.iter("joint"):
        m = joint.find("mimic")
        if m is not None:
            mimics[joint.get("name")] = (m.get("joint"), float(m.get("multiplier", 1.0)), float(m.get("offset", 0.0)))
    for package_dir in desc.package_dirs:
        text = re.sub(r"package://([^/\"]+)/", lambda match: f"{package_dir / match.group(1)}/", text)
    text = text.replace("file://", "")
    options = ('<mujoco><compiler fusestatic="false" discardvisual="true" balanceinertia="true" '
               f'meshdir="{desc.urdf.parent}" strippath="false"/></mujoco>')
    opening = re.search(r"<robot\b[^>]*>", text)
    if opening is None:
        raise RobotError(f"{desc.urdf}: no <robot> element")
    return text[:opening.end()] + options + text[opening.end():], mimics


def _efforts(robot) -> dict[str, float]:
    model = robot.model
    return {model.names[j]: float(model.effortLimit[model.joints[j].idx_v])
            for j in range(1, model.njoints) if model.joints[j].nv > 0}


def _add_robot(mujoco, spec, robot, mimics) -> None:
    """Robot geoms, gravity compensation, capsules, mimic equalities, actuators."""
    capsules = set(robot.description.collision.capsules)
    for body in spec.bodies:
        if body.name == "world":
            continue
        body.gravcomp = 1.0
        for geom in body.geoms:
            geom.contype, geom.conaffinity = ROBOT_CONTYPE, ROBOT_CONAFFINITY
            geom.condim = 4
            if body.name in capsules and geom.type == mujoco.mjtGeom.mjGEOM_CYLINDER:
                geom.type = mujoco.mjtGeom.mjGEOM_CAPSULE
    efforts = _efforts(robot)
    hands = {robot.joint_names[k] for m in robot.manipulators.values() if not m.is_arm for k in m.q_indices}
    speeds = {name: float(v) for name, v in zip(robot.joint_names, robot.velocity_limits) if name in hands}
    for joint in spec.joints:
        joint.armature = 0.01
        joint.margin = LIMIT_MARGIN  # the soft limit pushes back from just inside it, not past it
        joint.solref_limit = LIMIT_SOLREF  # and stiffly (a joint stop, not a spring)
        # a hand's joint is geared: at its effort limit it moves no faster than its velocity limit
        speed = speeds.get(joint.name, float("inf"))
        effort = efforts.get(joint.name) or 10.0
        damping = max(MIN_DAMPING, effort / speed) if np.isfinite(speed) and speed > 0 else MIN_DAMPING
        joint.damping = np.array([damping, 0.0, 0.0])
    for name, (followed, multiplier, offset) in mimics.items():
        eq = spec.add_equality()
        eq.type = mujoco.mjtEq.mjEQ_JOINT
        eq.name1, eq.name2 = name, followed
        eq.data[:5] = [offset, multiplier, 0.0, 0.0, 0.0]
    for k, name in enumerate(robot.joint_names):
        effort = efforts.get(name) or 10.0
        kp = effort / FULL_EFFORT_ERROR
        act = spec.add_actuator()
        act.name = f"act_{name}"
        act.target = name
        act.trntype = mujoco.mjtTrn.mjTRN_JOINT
        act.set_to_position(kp=kp, dampratio=1.0)
        act.forcelimited = mujoco.mjtLimited.mjLIMITED_TRUE
        act.forcerange = [-effort, effort]
        act.ctrllimited = mujoco.mjtLimited.mjLIMITED_TRUE
        act.ctrlrange = [float(robot.lower[k]), float(robot.upper[k])] if np.isfinite(robot.lower[k]) else [-1e3, 1e3]


def _add_frames(spec, robot) -> None:
    """Sites for the robot.yaml's own frames and for every wrench sensor."""
    for name, frame in robot.description.frames.items():
        parent = spec.body(frame.parent)
        if parent is None:
            raise RobotError(f"{robot.path}: frame {name}: no link {frame.parent!r}")
        site = parent.add_site()
        site.name = f"frame_{name}"
        pose = Pose(tuple(frame.xyz), tuple(frame.rpy))
        site.pos = list(pose.xyz)
        site.quat = list(_quat_wxyz(pose.rotation()))
    for name, sensor in robot.sensors.items():
        if sensor.type != "wrench":
            continue
        body = spec.body(sensor.frame)
        if body is None:
            raise RobotError(f"{robot.path}: sensor {name}: frame {sensor.frame!r} is not a link")
        site = body.add_site()
        site.name = f"sensor_{name}"
        for kind, suffix in ((_mujoco().mjtSensor.mjSENS_FORCE, "force"), (_mujoco().mjtSensor.mjSENS_TORQUE, "torque")):
            s = spec.add_sensor()
            s.name = f"{name}_{suffix}"
            s.type = kind
            s.objtype = _mujoco().mjtObj.mjOBJ_SITE
            s.objname = site.name


def _quat_wxyz(rotation: np.ndarray) -> np.ndarray:
    from scipy.spatial.transform import Rotation

    x, y, z, w = Rotation.from_matrix(rotation).as_quat()
    return np.array([w, x, y, z])


def _geom_size(shape: str, size: tuple[float, ...]) -> list[float]:
    """MuJoCo's half sizes of a knowledge-base primitive (full extents; radius, length)."""
    if shape == "box":
        return [s / 2.0 for s in size]
    if shape == "sphere":
        return [size[0], 0.0, 0.0]
    return [size[0], size[1] / 2.0, 0.0]


_SHAPES = {"box": "mjGEOM_BOX", "sphere": "mjGEOM_SPHERE", "cylinder": "mjGEOM_CYLINDER", "capsule": "mjGEOM_CAPSULE"}


def _add_geom(mujoco, body, name: str, shape: str, size, pose: Pose, friction, static: bool):
    geom = body.add_geom()
    geom.name = name
    geom.type = getattr(mujoco.mjtGeom, _SHAPES[shape])
    geom.size = _geom_size(shape, size)
    geom.pos = list(pose.xyz)
    geom.quat = list(_quat_wxyz(pose.rotation()))
    geom.friction = list(friction)
    geom.contype, geom.conaffinity = WORLD_CONTYPE, WORLD_CONAFFINITY
    geom.condim = 3 if static else 4
    return geom


def movable_objects(scene, bound: set[str]) -> set[str]:
    """The scene objects that are free bodies: bound to a strategy parameter or held. An
    object a manipulator may only touch (``allow_contact``, e.g. the table a hand presses
    on) stays where it is."""
    return {name for name, obj in scene.objects.items() if name in bound or obj.held_by}


def _add_objects(mujoco, spec, robot, scene, bound: set[str], overrides: dict[str, ObjectOverride], q0) -> None:
    free = movable_objects(scene, bound)
    for name, obj in scene.objects.items():
        override = overrides.get(name, ObjectOverride())
        pose = override.pose or obj.pose
        if obj.held_by is not None:
            pose = Pose.from_matrix(robot.frame_pose(robot.manipulators[obj.held_by].tip_id, q0) @ obj.grasp.matrix())
        props = obj.type.properties
        friction = list(DEFAULT_FRICTION)
        if override.friction is not None or "friction" in props:
            friction[0] = float(override.friction if override.friction is not None else props["friction"])
        body = spec.worldbody.add_body()
        body.name = f"object_{name}"
        body.pos = list(pose.xyz)
        body.quat = list(_quat_wxyz(pose.rotation()))
        moving = name in free
        geoms = [_add_geom(mujoco, body, f"{name}_{k}", p.shape, p.size, p.pose, friction, not moving)
                 for k, p in enumerate(obj.type.geometry)]
        if moving:
            body.add_freejoint()
            mass = override.mass if override.mass is not None else props.get("mass")
            if mass is not None:
                volume = sum(_volume(p.shape, p.size) for p in obj.type.geometry)
                for geom, p in zip(geoms, obj.type.geometry):
                    geom.mass = float(mass) * _volume(p.shape, p.size) / volume
            else:
                for geom in geoms:
                    geom.density = DEFAULT_DENSITY
    for obstacle in scene.obstacles:
        p = obstacle.primitive
        _add_geom(mujoco, spec.worldbody, f"obstacle_{obstacle.name}", p.shape, p.size, p.pose, DEFAULT_FRICTION, True)


def _volume(shape: str, size) -> float:
    if shape == "box":
        return float(np.prod(size))
    if shape == "sphere":
        return 4.0 / 3.0 * np.pi * size[0] ** 3
    cylinder = np.pi * size[0] ** 2 * size[1]
    return cylinder + (4.0 / 3.0 * np.pi * size[0] ** 3 if shape == "capsule" else 0.0)


def _subtree(model, root: int) -> list[int]:
    return [b for b in range(model.nbody) if _is_below(model, b, root)]


def _is_below(model, body: int, root: int) -> bool:
    while body > 0:
        if body == root:
            return True
        body = int(model.body_parentid[body])
    return root == 0


def build_model(robot, scene, bound: set[str] = frozenset(), overrides: dict[str, ObjectOverride] | None = None,
                q0: np.ndarray | None = None) -> SimModel:
    """The MuJoCo model of ``robot`` in ``scene`` (see the module documentation).

    ``bound`` names the objects the strategy manipulates; ``overrides`` move the real
    objects away from the modelled ones (perturbations); ``q0`` places held objects
    (default: the scene's start)."""
    mujoco = _mujoco()
    text, mimics = _urdf_text(robot)
    try:
        spec = mujoco.MjSpec.from_string(text)
    except Exception as exc:  # MuJoCo's parse error names the element
        raise RobotError(f"{robot.description.urdf}: MuJoCo cannot read it: {exc}") from None
    spec.option.timestep = TIMESTEP
    spec.option.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    spec.option.cone = mujoco.mjtCone.mjCONE_ELLIPTIC
    spec.option.impratio = 10.0
    # MuJoCo's soft contacts let a held object creep in the fingers; the noslip
    # post-solver removes that drift (its documented use: grasping)
    spec.option.noslip_iterations = NOSLIP_ITERATIONS
    _add_robot(mujoco, spec, robot, mimics)
    _add_frames(spec, robot)
    _add_objects(mujoco, spec, robot, scene, set(bound), overrides or {}, scene.start if q0 is None else q0)
    try:
        model = spec.compile()
    except Exception as exc:
        raise RobotError(f"{robot.path}: the MuJoCo model does not compile: {exc}") from None
    return _tables(mujoco, model, robot, scene, set(bound))


def _tables(mujoco, model, robot, scene, bound: set[str]) -> SimModel:
    def jid(name: str) -> int:
        return mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, name)

    names = tuple(robot.joint_names)
    frames: dict[str, int] = {model.body(b).name: b for b in range(1, model.nbody)}
    for name in robot.description.frames:
        frames[name] = -1 - mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE, f"frame_{name}")
    sensors, carried = {}, {}
    for name, sensor in robot.sensors.items():
        if sensor.type != "wrench":
            continue
        force = model.sensor(f"{name}_force")
        torque = model.sensor(f"{name}_torque")
        site = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE, f"sensor_{name}")
        sensors[name] = (int(force.adr[0]), int(torque.adr[0]), site)
        carried[name] = np.array(_subtree(model, int(model.site_bodyid[site])), dtype=int)
    fingers = {tip: int(model.body_parentid[frames[tip]]) for m in robot.manipulators.values()
               for tip in m.fingertips if frames.get(tip, -1) > 0}
    objects = {name: mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, f"object_{name}") for name in scene.objects}
    return SimModel(
        model=model, joint_names=names,
        qpos=np.array([model.jnt_qposadr[jid(n)] for n in names], dtype=int),
        dof=np.array([model.jnt_dofadr[jid(n)] for n in names], dtype=int),
        actuators=np.array([mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_ACTUATOR, f"act_{n}") for n in names], dtype=int),
        frames=frames, objects=objects, free_objects=tuple(sorted(movable_objects(scene, bound))),
        sensors=sensors, sensor_bodies=carried, fingers=fingers)
