"""The judge's Clearance: a subject's body kept ``d`` from every obstacle, along the check grid.

``X in Clearance(d = D)`` holds at a grid point when the least distance c between a shape
of X's body and an obstacle is at least D (the trace's distance is D − c, m). Its own
reading of the scene, nothing of the planner (docs/regions.md, *Clearance*):

* the body of an object: its knowledge-base shapes where the scene puts it (held: at its
  grasp in the holder's tip frame, lying: at its pose); of a manipulator, the robot's
  collision geometry carried by the joint its tip frame hangs on and the joints below;
* the obstacles: the scene's obstacles and its objects that are not held (the subject
  excepted), in the scene of the phase being checked (an object picked up is no obstacle
  any more); never the robot's links nor held objects; for a lying subject, not what it
  rests on (what its body comes within 2 mm of);
* distances by ``coal.distance`` between the shapes. A pair whose bounding balls are at
  least D apart along the whole grid cannot decide the verdict and is not measured; where
  the balls come closer, the pair is measured at every grid point where they do, so every
  reported shortfall is coal's exact distance.

Between grid points nothing moves more than the grid's 2 mm (:mod:`stratgraph_cli.verify.motion`),
so c cannot fall by more than that between two checks.
"""

from __future__ import annotations

import coal
import numpy as np

from stratgraph_cli.verify.values import Attachment
from stratgraph_cli.world.shapes import coal_shape


def _ball(shape) -> tuple[np.ndarray, float]:
    shape.computeLocalAABB()
    return np.asarray(shape.aabb_center, dtype=float), float(shape.aabb_radius)


def body_of(robot, scene, subject: str, object_name: str, where: str) -> list[tuple[Attachment, object]]:
    """(attachment, coal shape) of the shapes of ``subject``'s body in ``scene`` (see the
    module documentation); ``object_name`` is the scene object bound to it."""
    model = robot.model
    if subject in robot.manipulators:
        tip = int(robot.manipulators[subject].tip_id)
        carried = set(model.subtrees[model.frames[tip].parentJoint])
        out = []
        for obj in robot.geometry.geometryObjects:
            if int(obj.parentJoint) in carried:
                frame = model.frames[obj.parentFrame]
                out.append((Attachment(int(obj.parentFrame), (frame.placement.inverse() * obj.placement).homogeneous),
                            obj.geometry))
        return out
    obj = scene.object(object_name)
    if obj.held_by is not None:
        base = Attachment(int(robot.manipulators[obj.held_by].tip_id), obj.grasp.matrix())
    else:
        base = Attachment(None, obj.pose.matrix())
    return [(base.then(p.pose.matrix()), coal_shape(p.shape, p.size)) for p in obj.type.geometry]


#: What a lying subject's body comes this close to (m) is its support, no obstacle.
SUPPORT_GAP = 0.002


def obstacles_of(scene, skip=(), lying_body=None) -> list[tuple[object, np.ndarray]]:
    """(coal shape, world placement 4×4) of the obstacles of a Clearance in ``scene``: its
    obstacles and every object that is not held, except the objects named in ``skip``
    (the subject; in a demonstration, every recorded subject) and, for a subject lying in
    the scene (``lying_body``: its (shape, world placement) pairs), every obstacle or
    object within :data:`SUPPORT_GAP` of it — what it rests on."""
    groups = [[(coal_shape(o.primitive.shape, o.primitive.size), o.primitive.pose.matrix())] for o in scene.obstacles]
    for name, obj in scene.objects.items():
        if obj.held_by is None and name not in skip:
            groups.append([(coal_shape(p.shape, p.size), obj.pose.matrix() @ p.pose.matrix()) for p in obj.type.geometry])
    if lying_body:
        request = coal.DistanceRequest()
        groups = [g for g in groups if min(coal.distance(a, _transform(pa), b, _transform(pb), request, coal.DistanceResult())
                                           for a, pa in lying_body for b, pb in g) > SUPPORT_GAP]
    return [shape for group in groups for shape in group]


def _transform(m: np.ndarray) -> coal.Transform3s:
    return coal.Transform3s(np.ascontiguousarray(m[:3, :3]), np.ascontiguousarray(m[:3, 3]))


def clearance_values(d: float, body, obstacles, tracks: dict, n: int) -> np.ndarray:
    """Per grid point: D − (least distance c of a body shape to an obstacle) (m), or an
    upper bound of it that is ≤ 0 where c is certainly ≥ D; −inf with nothing to keep
    clear of.

    Between grid points i and i + 1 a shape of the body, a ball of radius r round it,
    moves by at most |Δcentre| + r·θ (θ its rotation angle), and the obstacles stand
    still, so c falls by at most the largest such motion m_i: after an exact c_i ≥ D the
    grid points whose running bound c_i − Σ m stays ≥ D are not measured (the bound is
    their value); every other point is measured exactly, each pair unless the balls of the
    pair are farther apart than the least distance found at that point."""
    out = np.full(n, -np.inf)
    if not body or not obstacles or n == 0:
        return out
    placed = []  # per body shape: its placements (n, 4, 4), ball centres (n, 3), radius
    motion = np.zeros(max(n - 1, 0))
    for attachment, shape in body:
        placements = np.asarray(attachment.placements(tracks, n))
        centre, radius = _ball(shape)
        centres = placements[:, :3, :3] @ centre + placements[:, :3, 3]
        if n > 1:
            turn = np.einsum("nji,njk->nik", placements[:-1, :3, :3], placements[1:, :3, :3])
            angle = np.arccos(np.clip((np.trace(turn, axis1=1, axis2=2) - 1.0) / 2.0, -1.0, 1.0))
            motion = np.maximum(motion, np.linalg.norm(np.diff(centres, axis=0), axis=1) + radius * angle)
        placed.append((shape, placements, centres, radius))
    others = []
    for other, pose in obstacles:
        other_centre, other_radius = _ball(other)
        others.append((other, _transform(pose), pose[:3, :3] @ other_centre + pose[:3, 3], other_radius))
    # the balls' gaps (n, pairs), pair p = (body shape p // J, obstacle p % J)
    body_centres = np.stack([c for _, _, c, _ in placed], axis=1)  # (n, K, 3)
    other_centres = np.array([oc for _, _, oc, _ in others])  # (J, 3)
    radii = np.array([r for *_, r in placed])[:, None] + np.array([r for *_, r in others])[None, :]
    gaps = (np.linalg.norm(body_centres[:, :, None, :] - other_centres[None, None, :, :], axis=3)
            - radii[None]).reshape(n, -1)
    count = len(others)
    request, result = coal.DistanceRequest(), coal.DistanceResult()
    bound = -np.inf  # a lower bound of c at the current point
    for i in range(n):
        if bound >= d:
            out[i] = d - bound
        else:
            row = gaps[i]
            least, transforms = np.inf, {}
            for p in np.argsort(row).tolist():
                if row[p] >= least:
                    break  # no later pair's balls are nearer than the least distance found
                k, j = divmod(p, count)
                if k not in transforms:
                    transforms[k] = _transform(placed[k][1][i])
                result.clear()
                least = min(least, float(coal.distance(placed[k][0], transforms[k], others[j][0], others[j][1],
                                                       request, result)))
            bound = least
            out[i] = d - least
        if i + 1 < n:
            bound -= motion[i]
    return out
