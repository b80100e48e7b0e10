"""The check grid of a verification (joint positions are interpolated onto it by
:mod:`stratgraph_cli.world.phases`, which the exporters share).

A trajectory is checked at the union of: a uniform grid of ``resolution`` seconds from
its first to its last sample (where node times are placed), its own sample times and
the node times it claims (so neither a waypoint nor a claimed node time falls between
grid points), and the motion steps of :mod:`stratgraph_cli.verify.motion` (each segment
between samples cut so that no point of the robot or a held object moves more than
2 mm, no frame turns more than 0.01 rad, between two checks). Joint values are
interpolated linearly between samples, the motion an executor performs between
waypoints. The sizes are bounded by :mod:`stratgraph_cli.verify.limits`.
"""

from __future__ import annotations

import numpy as np

from stratgraph_cli.errors import InputError
from stratgraph_cli.verify.limits import check_grid_size, check_resolution

#: Default grid step (s).
DEFAULT_RESOLUTION = 0.005
#: Grid points closer than this (s) are one (floating-point duplicates of a sample or node time).
DUPLICATE = 1e-6


def fine_grid(times: np.ndarray, resolution: float = DEFAULT_RESOLUTION, extra: list[float] = (),
              inner: np.ndarray | None = None, where: str = "<trajectory>") -> np.ndarray:
    """Sorted unique times (s): a uniform grid over ``[times[0], times[-1]]``, the
    samples ``times``, the ``extra`` times inside that span and the ``inner`` check times
    (:func:`check_times`). A uniform point within :data:`DUPLICATE` of one of the others
    gives way to it, so the grid ends at the last sample. InputError naming the limit
    when too large."""
    check_resolution(resolution)
    times = np.asarray(times, dtype=float)
    t0, t1 = float(times[0]), float(times[-1])
    inner = np.zeros(0) if inner is None else np.asarray(inner, dtype=float)
    count = check_grid_size(t1 - t0, resolution, len(inner) + len(times) + len(extra), where)
    exact = np.unique(np.concatenate([times, np.asarray([t for t in extra if t0 <= t <= t1], dtype=float), inner]))
    uniform = t0 + resolution * np.arange(count)
    after = np.searchsorted(exact, uniform).clip(1, len(exact) - 1)
    near = np.minimum(np.abs(exact[after - 1] - uniform), np.abs(exact[after] - uniform)) <= DUPLICATE
    grid = np.unique(np.concatenate([exact, uniform[~near]]))
    keep = np.concatenate([[True], np.diff(grid) > DUPLICATE])
    return grid[keep]


def check_times(times: np.ndarray, configs: np.ndarray, bound) -> np.ndarray:
    """The motion checks (s) inside the segments between the samples ``times`` at full
    configurations ``configs``: each segment cut into the equal steps of
    :func:`~stratgraph_cli.verify.motion.motion_steps` (``bound`` a MotionBound).
    InputError naming MAX_GRID_POINTS before more checks than that are made."""
    from stratgraph_cli.verify.limits import MAX_GRID_POINTS
    from stratgraph_cli.verify.motion import MOTION_STEP, motion_steps

    times = np.asarray(times, dtype=float)
    dt = np.diff(times)
    steps = np.where(dt > 0, motion_steps(configs, bound), 1)
    inner = float(np.sum(steps - 1.0))  # a float: no overflow on an absurd jump
    if inner > MAX_GRID_POINTS:
        raise InputError(f"the motion needs {inner:.4g} checks to keep every point within {MOTION_STEP * 1000:g} mm "
                         f"between checks, more than the limit of {MAX_GRID_POINTS} (limit MAX_GRID_POINTS)")
    segment = np.repeat(np.arange(len(steps)), steps - 1)
    first = np.concatenate([[0], np.cumsum(steps - 1)[:-1]]) if len(steps) else np.zeros(0, dtype=np.int64)
    k = np.arange(len(segment)) - np.repeat(first, steps - 1) + 1
    return times[segment] + dt[segment] * k / steps[segment]


def runs(mask: np.ndarray) -> list[tuple[int, int]]:
    """Maximal index ranges [a, b] (inclusive) where ``mask`` holds."""
    idx = np.flatnonzero(mask)
    if idx.size == 0:
        return []
    breaks = np.flatnonzero(np.diff(idx) > 1)
    starts = np.concatenate([[idx[0]], idx[breaks + 1]])
    ends = np.concatenate([idx[breaks], [idx[-1]]])
    return [(int(a), int(b)) for a, b in zip(starts, ends)]
