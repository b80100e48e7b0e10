"""A scene's static obstacles in one coal broad phase, built once.

Obstacles never move, are never held and may touch nothing: each is checked against
every geometry that moves with a joint (robot links off the base, held objects) and
against nothing fixed. An :class:`ObstacleTree` keeps their coal collision objects (world
placements, m) in a dynamic AABB tree, so building it is O(N log N) and a query costs
about log N per moving geometry, however many obstacles there are. The tree is grown one
insertion at a time (coal's Python binding cannot take a list), in a fixed shuffled
order: inserted in sorted order (obstacles in a row) it degenerates and building is N².
"""

from __future__ import annotations

import coal
import numpy as np
import pinocchio as pin
from scipy.spatial import cKDTree


def shape_ball(shape: coal.CollisionGeometry) -> tuple[np.ndarray, float]:
    """(centre in the shape's own frame, radius) (m) of a ball that holds a coal shape: its
    local bounding box's centre and half-diagonal."""
    shape.computeLocalAABB()
    return np.asarray(shape.aabb_center, dtype=float), float(shape.aabb_radius)


#: Seed of the order obstacles go into the tree: fixed, so every build is the same tree.
INSERTION_SEED = 0


def insertion_order(count: int) -> list[int]:
    """The indices 0..count-1 in the fixed pseudo-random order the tree is grown in."""
    return np.random.default_rng(INSERTION_SEED).permutation(count).tolist()


class ObstacleTree:
    """Named static shapes at world placements, in a coal ``DynamicAABBTreeCollisionManager``."""

    def __init__(self, names: list[str], geometries: list[coal.CollisionGeometry], placements: list[pin.SE3]) -> None:
        self.names = tuple(names)
        self.geometries = tuple(geometries)
        self.placements = tuple(placements)
        self._objects = [coal.CollisionObject(g, coal.Transform3s(p.rotation, p.translation))
                         for g, p in zip(geometries, placements)]  # the tree holds raw pointers to these
        self.manager = coal.DynamicAABBTreeCollisionManager()
        for obj in self._objects:
            obj.computeAABB()
        for k in insertion_order(len(self._objects)):
            self.manager.registerObject(self._objects[k])
        self.manager.setup()
        boxes = [obj.getAABB() for obj in self._objects]
        lower = np.array([b.min_ for b in boxes], dtype=float).reshape(-1, 3)
        upper = np.array([b.max_ for b in boxes], dtype=float).reshape(-1, 3)
        self._bounds = [np.ascontiguousarray(a[:, k]) for a in (lower, upper) for k in range(3)]  # per axis
        self._callback = coal.CollisionCallBackDefault()
        self._callback.data.request.enable_contact = False  # a yes/no answer: no contact points
        self._result = self._callback.data.result
        self._transforms = [coal.Transform3s(p.rotation, p.translation) for p in placements]
        self._lower, self._upper = lower, upper
        self._centres = cKDTree(0.5 * (lower + upper))  # the obstacles' box centres ...
        self._reach = float(0.5 * np.linalg.norm(upper - lower, axis=1).max(initial=0.0))  # ... the widest box's half-diagonal

    def __len__(self) -> int:
        return len(self.names)

    def __reduce__(self):
        """Pickled as its shapes; the tree is built again (coal's objects do not pickle)."""
        return ObstacleTree, (list(self.names), list(self.geometries), list(self.placements))

    def collides_with(self, movers: coal.DynamicAABBTreeCollisionManager) -> bool:
        """True if any object of ``movers`` (updated to its current placements) collides
        with an obstacle; stops at the first such pair."""
        self.manager.collide(movers, self._callback)  # the manager initialises the callback
        return self._result.isCollision()

    def distance_to(self, shapes: list[coal.CollisionGeometry], balls: list[tuple[np.ndarray, float]],
                    placements: list[pin.SE3]) -> float:
        """Least distance (m) between a shape of ``shapes`` at its world ``placement`` and
        an obstacle; 0 or less when they touch. ``balls`` holds each shape's bounding ball
        (centre in the shape's frame, radius). Obstacles are measured in the order of the
        signed gap between a shape's ball and an obstacle's bounding box (a lower bound:
        containers penetrate at least as deep) until that gap exceeds the least distance
        found; only obstacles whose bounding ball comes that close are looked at (a k-d
        tree of their centres). coal's manager-to-manager distance overstated it, by 0.2 m
        for a finger 1 mm from a wall."""
        if not shapes or not len(self.geometries):
            return float("inf")
        centres = np.array([p.act(c) for p, (c, _) in zip(placements, balls)])
        radii = np.array([r for _, r in balls])
        _, first = self._centres.query(centres)  # per shape, the obstacle whose centre is nearest
        best = min(self._measured(shapes, placements, m, int(k)) for m, k in enumerate(first))
        near = self._centres.query_ball_point(centres, max(best, 0.0) + radii + self._reach)
        shape_of = np.repeat(np.arange(len(shapes)), [len(k) for k in near])
        obstacle = np.fromiter((k for ks in near for k in ks), dtype=int, count=len(shape_of))
        if not len(obstacle):
            return best
        c = centres[shape_of]
        beyond = np.maximum(self._lower[obstacle] - c, c - self._upper[obstacle])  # per axis, outside the box (< 0: in)
        gap = (np.linalg.norm(np.maximum(beyond, 0.0), axis=1) + np.minimum(beyond.max(axis=1), 0.0)
               - radii[shape_of])
        for j in np.argsort(gap).tolist():
            if gap[j] >= best:
                break
            best = min(best, self._measured(shapes, placements, int(shape_of[j]), int(obstacle[j])))
        return best

    def _measured(self, shapes, placements, m: int, k: int) -> float:
        """coal's distance (m) of shape ``m`` at its placement to obstacle ``k``."""
        p = placements[m]
        return coal.distance(shapes[m], coal.Transform3s(p.rotation, p.translation), self.geometries[k],
                             self._transforms[k], coal.DistanceRequest(), coal.DistanceResult())

    def hits(self, geometry: coal.CollisionGeometry, placement: pin.SE3) -> list[int]:
        """Indices of the obstacles that ``geometry`` at world ``placement`` collides with,
        in index order (the tree first says whether there is any; then candidates by
        bounding box, and coal's narrow phase on each)."""
        transform = coal.Transform3s(placement.rotation, placement.translation)
        probe = coal.CollisionObject(geometry, transform)
        probe.computeAABB()
        self.manager.collide(probe, self._callback)
        if not self._result.isCollision():
            return []
        box = probe.getAABB()
        low, high = np.asarray(box.min_), np.asarray(box.max_)
        x0, y0, z0, x1, y1, z1 = self._bounds
        overlap = ((x0 <= high[0]) & (y0 <= high[1]) & (z0 <= high[2])
                   & (x1 >= low[0]) & (y1 >= low[1]) & (z1 >= low[2]))
        out = []
        for k in np.flatnonzero(overlap):
            p = self.placements[k]
            if coal.collide(geometry, transform, self.geometries[k], coal.Transform3s(p.rotation, p.translation),
                            coal.CollisionRequest(), coal.CollisionResult()):
                out.append(int(k))
        return out
