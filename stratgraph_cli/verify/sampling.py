"""The fine time grid of a verification and joint positions interpolated on it.

A trajectory is checked at a uniform grid of ``resolution`` seconds from its first to
its last sample, merged with its own sample times and the node times it claims (so
neither a waypoint nor a claimed node time falls between grid points). Joint values
are interpolated linearly between samples, the motion an executor performs between
waypoints.
"""

from __future__ import annotations

import numpy as np

from stratgraph_cli.errors import InputError

#: Default grid step (s).
DEFAULT_RESOLUTION = 0.005


def fine_grid(times: np.ndarray, resolution: float = DEFAULT_RESOLUTION, extra: list[float] = ()) -> np.ndarray:
    """Sorted unique times (s): a uniform grid over ``[times[0], times[-1]]``, the
    samples ``times`` and the ``extra`` times inside that span."""
    if not resolution > 0:
        raise InputError(f"--resolution: expected a positive number of seconds, got {resolution}")
    t0, t1 = float(times[0]), float(times[-1])
    count = int(np.floor((t1 - t0) / resolution + 1e-9)) + 1
    uniform = t0 + resolution * np.arange(count)
    inside = [float(t) for t in extra if t0 <= t <= t1]
    grid = np.unique(np.concatenate([uniform, np.asarray(times, dtype=float), np.asarray(inside, dtype=float)]))
    # drop grid points a hair away from a sample or node time (floating-point duplicates)
    keep = np.concatenate([[True], np.diff(grid) > 1e-6])
    return grid[keep]


def interpolate(times: np.ndarray, positions: np.ndarray, grid: np.ndarray) -> np.ndarray:
    """Rows of ``positions`` (one per time) linearly interpolated at the ``grid`` times."""
    if len(times) == 1:
        return np.repeat(positions[:1], len(grid), axis=0)
    return np.column_stack([np.interp(grid, times, positions[:, k]) for k in range(positions.shape[1])])


def robot_columns(robot, joint_names, where: str) -> np.ndarray:
    """Indices in the robot's configuration vector of ``joint_names``; InputError naming
    the first joint the robot does not have."""
    known = set(robot.joint_names)
    missing = [n for n in joint_names if n not in known]
    if missing:
        raise InputError(f"{where}: joint {missing[0]!r} is not a joint of robot {robot.name}")
    return np.array([robot.q_index(n) for n in joint_names], dtype=int)


def full_configurations(robot, base: np.ndarray, joint_names, times: np.ndarray, positions: np.ndarray,
                        grid: np.ndarray, where: str) -> np.ndarray:
    """Robot configurations (len(grid), nq) at the grid: the named joints interpolated,
    every other joint at its value in ``base`` (the scene's start)."""
    columns = robot_columns(robot, joint_names, where)
    out = np.tile(np.asarray(base, dtype=float), (len(grid), 1))
    out[:, columns] = interpolate(times, positions, grid)
    return out


def runs(mask: np.ndarray) -> list[tuple[int, int]]:
    """Maximal index ranges [a, b] (inclusive) where ``mask`` holds."""
    idx = np.flatnonzero(mask)
    if idx.size == 0:
        return []
    breaks = np.flatnonzero(np.diff(idx) > 1)
    starts = np.concatenate([[idx[0]], idx[breaks + 1]])
    ends = np.concatenate([idx[breaks], [idx[-1]]])
    return [(int(a), int(b)) for a, b in zip(starts, ends)]
