"""Collision geometry: the robot's coal model from its URDF, and a world of robot + scene.

The robot's collision pairs are all pairs of geometries on different joints, minus
adjacent (parent–child) links, minus the SRDF's ``disable_collisions``, minus
robot.yaml's ``collision.disable``. A :class:`CollisionWorld` adds scene geometry to a
copy of that model — lying objects on the universe, held objects on the joint of the
holding tip, a few obstacles — and checks a configuration with broad-phase managers,
answering exactly what pairwise checks of the active pairs would answer; many
obstacles go into a static tree of their own (:mod:`stratgraph_cli.world.obstacles`),
so that building a world is linear in their number, not quadratic.
"""

from __future__ import annotations

import math

from dataclasses import dataclass, field
from pathlib import Path
from typing import Protocol

import coal
import numpy as np
import pinocchio as pin

from stratgraph_cli.errors import RobotError
from stratgraph_cli.world.description import RobotDescription
from stratgraph_cli.world.obstacles import ObstacleTree, shape_ball


@dataclass(frozen=True)
class WorldObject:
    """A scene geometry for a :class:`CollisionWorld`.

    ``placement`` is the pose of the shape in the frame of ``parent_joint`` (0 = world).
    ``ignore_joints`` are robot joints whose geometry is never checked against it (the
    hand holding it, or a hand allowed to touch it); ``ignore_geometries`` robot geometry
    indices never checked against it (a hand's palm: fixed to the wrist, on an arm joint
    whose other geometry is checked).
    """

    name: str
    geometry: coal.CollisionGeometry
    placement: pin.SE3
    parent_joint: int = 0
    parent_frame: int = 0
    ignore_joints: frozenset[int] = field(default_factory=frozenset)
    ignore_geometries: frozenset[int] = field(default_factory=frozenset)


def link_of_geometry(model: pin.Model, geom: pin.GeometryModel, index: int) -> str:
    """Name of the link (body frame) a robot geometry object belongs to."""
    return model.frames[geom.geometryObjects[index].parentFrame].name


def parent_link(model: pin.Model, frame_id: int) -> int | None:
    """Frame id of the parent link (body frame) of a body frame, None for the root."""
    current = model.frames[frame_id].parentFrame
    while current != 0:
        if model.frames[current].type == pin.FrameType.BODY:
            return current
        current = model.frames[current].parentFrame
    return None


def _apply_capsules(model: pin.Model, geom: pin.GeometryModel, links: tuple[str, ...], where: Path) -> None:
    """Replace the cylinders of the named links by capsules of the same radius and length."""
    for link in links:
        found = False
        for obj in geom.geometryObjects:
            if model.frames[obj.parentFrame].name == link and isinstance(obj.geometry, coal.Cylinder):
                obj.geometry = coal.Capsule(obj.geometry.radius, 2.0 * obj.geometry.halfLength)
                found = True
        if not found:
            raise RobotError(f"{where}: collision.capsules: link {link!r} has no cylinder collision geometry")


def pair_indices(geometry: pin.GeometryModel) -> tuple[np.ndarray, np.ndarray]:
    """(lower, higher) geometry index of each collision pair, in the order of
    ``geometry.collisionPairs`` (read off its symmetric pair mapping, without a Python loop
    over the pairs; a pair added as (3, 2) reads (2, 3))."""
    mapping = np.asarray(geometry.collisionPairMapping)
    rows, cols = np.nonzero(np.triu(mapping >= 0, 1))
    first, second = np.empty(len(rows), dtype=int), np.empty(len(rows), dtype=int)
    order = mapping[rows, cols]
    first[order], second[order] = rows, cols
    return first, second


def _remove_pairs(geom: pin.GeometryModel, drop) -> None:
    pairs = [(cp.first, cp.second) for cp in geom.collisionPairs]  # copy: the C++ vector changes below
    for first, second in pairs:
        if drop(first, second):
            geom.removeCollisionPair(pin.CollisionPair(first, second))


def build_robot_geometry(desc: RobotDescription, model: pin.Model) -> pin.GeometryModel:
    """The robot's collision model with its filtered collision pairs (see module doc)."""
    try:
        geom = pin.buildGeomFromUrdf(model, str(desc.urdf), pin.GeometryType.COLLISION,
                                     package_dirs=[str(p) for p in desc.package_dirs])
    except (RuntimeError, ValueError) as exc:
        raise RobotError(f"{desc.urdf}: cannot load collision geometry: {str(exc).splitlines()[0]}") from None
    _apply_capsules(model, geom, desc.collision.capsules, desc.path)
    geom.addAllCollisionPairs()
    links = [geom.geometryObjects[i].parentFrame for i in range(geom.ngeoms)]
    parents = {f: parent_link(model, f) for f in set(links)}

    def adjacent(a: int, b: int) -> bool:
        la, lb = links[a], links[b]
        return la == lb or parents[la] == lb or parents[lb] == la

    _remove_pairs(geom, adjacent)
    if desc.srdf is not None:
        try:
            pin.removeCollisionPairs(model, geom, str(desc.srdf))
        except (RuntimeError, ValueError) as exc:
            raise RobotError(f"{desc.srdf}: cannot read disable_collisions: {str(exc).splitlines()[0]}") from None
    if desc.collision.disable:
        names = {model.frames[f].name for f in links}
        for a, b in desc.collision.disable:
            for link in (a, b):
                if not model.existFrame(link):
                    raise RobotError(f"{desc.path}: collision.disable: unknown link {link!r}")
        disabled = {frozenset(p) for p in desc.collision.disable if p[0] in names and p[1] in names}
        _remove_pairs(geom, lambda a, b: frozenset((model.frames[links[a]].name, model.frames[links[b]].name)) in disabled)
    return geom


#: Up to this many obstacles are pairs of the pinocchio geometry model, checked in its one
#: broad phase (the cheapest for a few: a query of the tree costs about 5 µs more, as much
#: as 16 obstacles' pairs on the panda, docs/bench/obstacles.md); more go into an
#: :class:`~stratgraph_cli.world.obstacles.ObstacleTree` built once.
PAIRWISE_OBSTACLES = 16


class CollisionWorld:
    """Robot geometry plus scene objects and obstacles, checked at a configuration with a broad phase.

    Build one with :meth:`build`. Active pairs: the robot's own pairs; every scene
    object against every robot geometry on another joint that it does not ignore;
    scene objects against each other unless both are fixed to the same joint (e.g. two
    objects lying in the world); every obstacle against every geometry on a joint other
    than the universe (:attr:`movers`). :attr:`geometry` holds the robot, the objects and
    up to :data:`PAIRWISE_OBSTACLES` obstacles, checked with coal's sweep-and-prune
    (SSaP), which measured faster than the dynamic AABB tree on every shipped robot;
    more obstacles stay out of it, in :attr:`obstacles` (a tree built once), and the
    movers are checked against that tree.
    """

    def __init__(self, model: pin.Model, geometry: pin.GeometryModel, names: list[str],
                 obstacles: ObstacleTree | None = None, movers: tuple[int, ...] = ()) -> None:
        self.model = model
        self.data = model.createData()
        self.geometry = geometry
        self.names = names
        self.geometry_data = pin.GeometryData(self.geometry)
        self.manager = pin.BroadPhaseManager_SSaPCollisionManager(self.model, self.geometry, self.geometry_data)
        # every pair's result cleared, assigned in one copy in C++ before :meth:`collisions`
        # (clearing 4713 results one by one from Python took 3 ms on the kuka-schunk)
        self._cleared = coal.StdVec_CollisionResult()
        self._cleared.extend(coal.CollisionResult() for _ in range(len(self.geometry_data.collisionResults)))
        self.obstacles = obstacles if obstacles is not None and len(obstacles) else None
        self._balls: tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray] | None = None  # see _touching_balls
        self.movers = movers if self.obstacles is not None else ()
        if self.movers:  # the movers' own geometry model, data and tree, updated per query
            self._movers = pin.GeometryModel()
            for i in self.movers:
                obj = geometry.geometryObjects[i]
                self._movers.addGeometryObject(
                    pin.GeometryObject(obj.name, obj.parentJoint, obj.parentFrame, obj.placement, obj.geometry))
            self._movers_data = pin.GeometryData(self._movers)
            self._movers_manager = pin.BroadPhaseManager_DynamicAABBTreeCollisionManager(
                self.model, self._movers, self._movers_data)
            self._movers_tree = self._movers_manager.getManager()
            self._mover_shapes = [o.geometry for o in self._movers.geometryObjects]
            self._mover_balls = [shape_ball(shape) for shape in self._mover_shapes]

    @classmethod
    def build(cls, model: pin.Model, robot_geometry: pin.GeometryModel, objects: list[WorldObject] = (),
              obstacles: ObstacleTree | None = None) -> "CollisionWorld":
        """The world of the robot (its filtered pairs), ``objects`` and static ``obstacles``."""
        geometry = robot_geometry.copy()
        n_robot = robot_geometry.ngeoms
        names = [link_of_geometry(model, robot_geometry, i) for i in range(n_robot)]
        robot_joints = [robot_geometry.geometryObjects[i].parentJoint for i in range(n_robot)]
        objects = list(objects)
        tree = obstacles
        if obstacles is not None and len(obstacles) <= PAIRWISE_OBSTACLES:
            objects += [WorldObject(name, g, p) for name, g, p in
                        zip(obstacles.names, obstacles.geometries, obstacles.placements)]
            tree = None
        added: list[tuple[int, WorldObject]] = []
        for obj in objects:
            index = geometry.addGeometryObject(
                pin.GeometryObject(f"scene/{obj.name}/{len(added)}", obj.parent_joint, obj.parent_frame,
                                   obj.placement, obj.geometry))
            names.append(obj.name)
            for i in range(n_robot):
                if (robot_joints[i] != obj.parent_joint and robot_joints[i] not in obj.ignore_joints
                        and i not in obj.ignore_geometries):
                    geometry.addCollisionPair(pin.CollisionPair(i, index))
            for other_index, other in added:
                if other.parent_joint != obj.parent_joint and other.name != obj.name:
                    geometry.addCollisionPair(pin.CollisionPair(other_index, index))
            added.append((index, obj))
        movers = tuple(i for i in range(geometry.ngeoms) if geometry.geometryObjects[i].parentJoint != 0)
        return cls(model, geometry, names, tree, movers)

    def moving(self, q_indices: np.ndarray) -> "CollisionWorld":
        """A world checking only the pairs whose relative pose changes when the joints at
        ``q_indices`` move (mimic joints follow their joint).

        The other pairs are rigid with respect to each other while only those joints
        move: check them once (e.g. with :meth:`in_collision` on the start) and use the
        returned world in a planner's inner loop.
        """
        model = self.model
        wanted = {int(i) for i in q_indices}
        moving = {j for j in range(1, model.njoints) if model.joints[j].nq > 0 and model.joints[j].idx_q in wanted}
        moving |= {a for a, b in zip(model.mimicking_joints, model.mimicked_joints) if b in moving}
        support = [frozenset(model.supports[j]) & moving for j in range(model.njoints)]
        geometry = self.geometry.copy()
        joints = [obj.parentJoint for obj in geometry.geometryObjects]
        ids: dict[frozenset, int] = {}  # geometries on joints with one moving support move rigidly together
        rigid = np.array([ids.setdefault(support[j], len(ids)) for j in joints], dtype=int)
        checked = (np.asarray(geometry.collisionPairMapping) >= 0) & (rigid[:, None] != rigid[None, :])
        geometry.setCollisionPairs(checked, True)  # symmetric: its upper triangle
        movers = tuple(i for i in self.movers if support[joints[i]])  # an obstacle's support is empty
        return CollisionWorld(model, geometry, list(self.names), self.obstacles, movers)

    @property
    def active_pairs(self) -> list[tuple[int, int]]:
        """Indices of the pairs of :attr:`geometry` that are checked."""
        return [(cp.first, cp.second) for cp in self.geometry.collisionPairs]

    @property
    def obstacle_pairs(self) -> list[tuple[int, int]]:
        """(geometry index, obstacle index) of the pairs checked against :attr:`obstacles`."""
        count = len(self.obstacles) if self.obstacles is not None else 0
        return [(i, k) for k in range(count) for i in self.movers]

    def in_collision(self, q: np.ndarray) -> bool:
        """True if any active pair collides at configuration ``q`` (stops at the first).

        Leaves the forward kinematics of ``q`` in :attr:`data` (``oMi``) either way."""
        if pin.computeCollisions(self.model, self.data, self.manager, q, True):
            return True
        return self._movers_meet_obstacles()

    def _movers_meet_obstacles(self) -> bool:
        """True if a mover, placed by the forward kinematics in :attr:`data`, collides
        with an obstacle of the tree."""
        if not self.movers:
            return False
        pin.updateGeometryPlacements(self.model, self.data, self._movers, self._movers_data)
        self._movers_manager.update(False)
        return self.obstacles.collides_with(self._movers_tree)

    def obstacle_clearance(self) -> float:
        """Least distance (m) between a mover, placed by the forward kinematics in
        :attr:`data`, and the obstacles of the tree (inf without a tree)."""
        if not self.movers:
            return math.inf
        pin.updateGeometryPlacements(self.model, self.data, self._movers, self._movers_data)
        return self.obstacles.distance_to(self._mover_shapes, self._mover_balls, list(self._movers_data.oMg))

    def colliding_pairs(self, q: np.ndarray) -> list[tuple[int, int]]:
        """Every colliding pair at ``q`` as indices of :meth:`shapes` (a tree obstacle k is
        ``ngeoms + k``), in the order of :attr:`active_pairs` then :attr:`obstacle_pairs`."""
        self.geometry_data.collisionResults = self._cleared  # the broad phase sets those it visits
        pin.computeCollisions(self.model, self.data, self.manager, q, False)
        pairs, results = self.geometry.collisionPairs, self.geometry_data.collisionResults
        found = [(pairs[k].first, pairs[k].second) for k in self._touching_balls() if results[k].isCollision()]
        if self._movers_meet_obstacles():
            count = self.geometry.ngeoms
            found += [(i, count + k) for k, i in sorted(
                (k, i) for i in self.movers
                for k in self.obstacles.hits(self.geometry.geometryObjects[i].geometry, self.geometry_data.oMg[i]))]
        return found

    def _touching_balls(self) -> list[int]:
        """Indices of the collision pairs whose shapes' bounding balls touch at the placements
        in :attr:`geometry_data` (only those can collide): reading every pair's result from
        Python took 2.5 ms of the 2.8 a call to :meth:`colliding_pairs` cost on the kuka-schunk."""
        if self._balls is None:
            balls = [shape_ball(obj.geometry) for obj in self.geometry.geometryObjects]
            pairs = self.geometry.collisionPairs
            self._balls = (np.array([centre for centre, _ in balls]).reshape(-1, 3), np.array([r for _, r in balls]),
                           np.array([cp.first for cp in pairs], dtype=int), np.array([cp.second for cp in pairs], dtype=int))
        local, radii, first, second = self._balls
        centres = np.array([pose.act(c) for pose, c in zip(self.geometry_data.oMg, local)]).reshape(-1, 3)
        gaps = np.linalg.norm(centres[first] - centres[second], axis=1) - radii[first] - radii[second]
        return np.flatnonzero(gaps <= 1e-6).tolist()

    def collisions(self, q: np.ndarray) -> list[tuple[str, str]]:
        """Every colliding pair at ``q`` as (name, name): robot link names or scene object
        names, in the order of :attr:`active_pairs` then :attr:`obstacle_pairs`."""
        names = self.shape_names
        found: list[tuple[str, str]] = []
        for i, j in self.colliding_pairs(q):
            pair = (names[i], names[j])
            if pair not in found:
                found.append(pair)
        return found

    @property
    def shape_names(self) -> list[str]:
        """Names of :meth:`shapes`: those of :attr:`geometry`, then the tree's obstacles."""
        return list(self.names) + (list(self.obstacles.names) if self.obstacles is not None else [])

    def shapes(self) -> list[coal.CollisionGeometry]:
        """Every shape of the world (local frame): those of :attr:`geometry`, then the tree's obstacles."""
        own = [obj.geometry for obj in self.geometry.geometryObjects]
        return own + (list(self.obstacles.geometries) if self.obstacles is not None else [])

    def placements(self, q: np.ndarray) -> list[pin.SE3]:
        """World placement of each of :meth:`shapes` at configuration ``q``."""
        pin.updateGeometryPlacements(self.model, self.data, self.geometry, self.geometry_data, q)
        own = [self.geometry_data.oMg[i].copy() for i in range(self.geometry.ngeoms)]
        return own + (list(self.obstacles.placements) if self.obstacles is not None else [])


class CollisionScene(Protocol):
    """What a robot is checked in: anything that gives its collision world (a scene)."""

    def collision_world(self) -> CollisionWorld:
        """The robot with the scene's objects and obstacles."""
