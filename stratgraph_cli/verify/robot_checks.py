"""Checks of a robot motion that do not depend on the strategy: joint position limits,
joint velocity limits and collisions (robot, scene, held objects).

Each finding is an :class:`~stratgraph_cli.verify.report.Issue` with the time span it
covers and, where it has one, by how much the limit is exceeded.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from stratgraph_cli.verify.report import Issue
from stratgraph_cli.verify.sampling import runs

#: Position-limit tolerance (rad or m).
LIMIT_TOLERANCE = 1e-6
#: Relative tolerance on velocity limits (1 %: finite differences of rounded samples).
VELOCITY_TOLERANCE = 0.01


def joint_limit_issues(robot, grid: np.ndarray, configs: np.ndarray, columns: np.ndarray) -> list[Issue]:
    """Spans where a joint of ``columns`` (q indices) is outside its position limits."""
    out = []
    values = configs[:, columns]
    excess = np.maximum(robot.lower[columns] - values, values - robot.upper[columns])
    for k in np.flatnonzero((excess > LIMIT_TOLERANCE).any(axis=0)):
        c = columns[k]
        for a, b in runs(excess[:, k] > LIMIT_TOLERANCE):
            name = robot.joint_names[c]
            out.append(Issue("joint limit", name, float(grid[a]), float(grid[b]), float(excess[a:b + 1, k].max()), "rad",
                             detail=f"limits [{robot.lower[c]:.4g}, {robot.upper[c]:.4g}]"))
    return out


def velocity_issues(robot, times: np.ndarray, positions: np.ndarray, columns: np.ndarray) -> list[Issue]:
    """Spans between consecutive samples where a joint moves faster than its velocity
    limit (by more than :data:`VELOCITY_TOLERANCE`); ``positions`` has one column per
    entry of ``columns`` (q indices). Joints without a limit are not checked."""
    out = []
    if len(times) < 2:
        return out
    model = robot.model
    limits = np.array([float(robot.velocity_limits[model.joints[model.getJointId(robot.joint_names[c])].idx_v])
                       for c in columns])
    checked = np.isfinite(limits) & (limits > 0)
    dt = np.diff(times)[:, None]
    dq = np.abs(np.diff(np.asarray(positions, dtype=float), axis=0))
    with np.errstate(divide="ignore", invalid="ignore"):
        speed = np.where(dt > 0, dq / np.where(dt > 0, dt, 1.0), np.where(dq > 0, np.inf, 0.0))
    fast = speed > np.where(checked, limits, np.inf) * (1 + VELOCITY_TOLERANCE)
    for k in np.flatnonzero(fast.any(axis=0) & checked):
        name, limit = robot.joint_names[columns[k]], limits[k]
        for a, b in runs(fast[:, k]):
            out.append(Issue("velocity limit", name, float(times[a]), float(times[b + 1]),
                             float(speed[a:b + 1, k].max() - limit), "rad/s", detail=f"limit {limit:.4g} rad/s"))
    return out


def colliding_pairs(world, q: np.ndarray) -> list[tuple[str, str]]:
    """Every colliding pair of a CollisionWorld at ``q`` (``world.collisions``: through its
    broad phases, its geometry's and its obstacle tree's), sorted."""
    return sorted(set(world.collisions(q)))


def collision_sweep(world, configs: np.ndarray, frames=()) -> tuple[np.ndarray, dict[int, np.ndarray]]:
    """Per full configuration of ``configs``: does the CollisionWorld ``world`` collide there
    (``world.in_collision``: its broad phases, stopping at the first pair), and the world
    placements (len(configs), 4, 4) of the pinocchio ``frames``, read from the forward
    kinematics the collision check leaves in ``world.data`` (one pass per sample)."""
    model, data = world.model, world.data
    placements = {f: np.empty((len(configs), 4, 4)) for f in sorted(frames)}
    columns = list(placements.items())
    colliding = np.zeros(len(configs), dtype=bool)
    for i, q in enumerate(configs):
        colliding[i] = world.in_collision(q)
        for f, column in columns:
            column[i] = pin.updateFramePlacement(model, data, f).homogeneous
    return colliding, placements


#: Checks per run of colliding checks at which the colliding pairs are named (evenly
#: spread, the run's first and last included): naming every pair at every check costs a
#: pass over all pairs each, which a path through a wall would pay thousands of times.
NAMED_PER_RUN = 20


def collision_issues(scene, grid: np.ndarray, configs: np.ndarray, colliding: np.ndarray | None = None) -> list[Issue]:
    """Spans where a pair (robot link, scene object, held object) is in collision;
    ``colliding`` (per check: any pair?) is :func:`collision_sweep`'s when given. The pairs
    are named at up to :data:`NAMED_PER_RUN` checks of each run of colliding checks, and a
    pair's span runs from the first to the last of those where it collides."""
    world = scene.collision_world()
    if colliding is None:
        colliding = collision_sweep(world, configs)[0]
    hits: dict[tuple[str, str], np.ndarray] = {}
    for a, b in runs(colliding):
        named = np.unique(np.linspace(a, b, min(b - a + 1, NAMED_PER_RUN)).round().astype(int))
        for i in named:
            for pair in colliding_pairs(world, configs[i]):
                key = tuple(sorted(pair))
                mask = hits.setdefault(key, np.zeros(len(grid), dtype=bool))
                mask[i] = True
        for mask in hits.values():  # a pair seen at two named checks of the run collides between them
            inside = np.flatnonzero(mask[a:b + 1])
            if len(inside) > 1:
                mask[a + inside[0]:a + inside[-1] + 1] = True
    out = []
    for pair, mask in hits.items():
        for a, b in runs(mask):
            out.append(Issue("collision", f"{pair[0]} – {pair[1]}", float(grid[a]), float(grid[b])))
    out.sort(key=lambda issue: issue.start)
    return out
