"""The plan's timing as executed: each arc's motion slowed to what the arm's controller tracks.

A planned trajectory is timed by the planner, often at the joints' velocity limits (a
150 mm descent in 0.3 s, a lift in 0.1 s). A position-controlled arm lags such a reference
by millimetres — enough to leave the strategy's 10-20 mm regions — and a box held by
friction slips under the lift's acceleration. :func:`retime` stretches the time between
consecutive node times (each arc of the schedule) so that no joint moves faster than
:data:`SPEED_FRACTION` of its velocity limit, never beyond :data:`WINDOW_USE` of the arc's
time window (the upper bound of the intervals of the arcs leaving the node it starts
from) and never shorter than planned. The path's geometry is unchanged: every
constraint the planned configurations keep, the retimed ones keep; node times move, each
within its arc's window. The result is a monotone map from planned to executed time.
"""

from __future__ import annotations

import numpy as np

SPEED_FRACTION = 0.3  #: of each joint's velocity limit, at most, on the retimed path
WINDOW_USE = 0.6  #: of an arc's time window that its retimed motion may take, at most


class TimeMap:
    """Planned time → executed time: piecewise linear through ``breaks`` → ``mapped`` (s),
    slope 1 outside them."""

    def __init__(self, breaks, mapped) -> None:
        self.breaks = np.asarray(breaks, dtype=float)
        self.mapped = np.asarray(mapped, dtype=float)

    def __call__(self, t):
        t = np.asarray(t, dtype=float)
        out = np.interp(t, self.breaks, self.mapped)
        out = np.where(t > self.breaks[-1], self.mapped[-1] + (t - self.breaks[-1]), out)
        out = np.where(t < self.breaks[0], self.mapped[0] + (t - self.breaks[0]), out)
        return out if out.ndim else float(out)

    def factor(self, k: int) -> float:
        """How many times slower segment ``k`` runs than planned."""
        span = self.breaks[k + 1] - self.breaks[k]
        return float((self.mapped[k + 1] - self.mapped[k]) / span) if span > 0 else 1.0


def retime(times, configs, node_times: dict[str, float], windows: dict[str, float], order,
           limits: np.ndarray) -> TimeMap:
    """The :class:`TimeMap` of a path (``times`` s, full ``configs``) whose schedule is
    ``node_times``; ``windows`` gives each node's longest occupation (s), ``order`` the
    nodes' order (for nodes due at the same time), ``limits`` the joints' velocity limits."""
    times, configs = np.asarray(times, dtype=float), np.asarray(configs, dtype=float)
    rank = {v: k for k, v in enumerate(order)}
    schedule = sorted(node_times.items(), key=lambda item: (item[1], rank.get(item[0], 0)))
    breaks = sorted({float(times[0]), *(t for _, t in schedule if times[0] <= t <= times[-1]), float(times[-1])})
    mapped = [breaks[0]]
    speed = np.abs(np.diff(configs, axis=0)) / np.maximum(np.diff(times), 1e-9)[:, None]
    ratio = np.max(speed / limits, axis=1) if len(speed) else np.zeros(0)
    for a, b in zip(breaks[:-1], breaks[1:]):
        span = b - a
        occupied = [n for n, t in schedule if t <= a + 1e-12]
        window = windows.get(occupied[-1]) if occupied else None
        inside = (times[:-1] >= a - 1e-12) & (times[1:] <= b + 1e-12)
        peak = float(np.max(ratio[inside])) if np.any(inside) else 0.0
        factor = max(1.0, peak / SPEED_FRACTION)
        if window is not None and span > 0:
            factor = min(factor, max(1.0, WINDOW_USE * window / span))
        mapped.append(mapped[-1] + factor * span)
    return TimeMap(breaks, mapped)
