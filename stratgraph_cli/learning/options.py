"""Parameters of learning (:func:`stratgraph_cli.learning.learner.learn`), SI units."""

from __future__ import annotations

import math
from dataclasses import dataclass

from stratgraph_cli.learning.fitting import FitOptions
from stratgraph_cli.learning.segment import SegmentationParams


@dataclass(frozen=True)
class LearnOptions:
    """Parameters of :func:`learn` (SI units)."""

    segmentation: SegmentationParams = SegmentationParams()
    fit: FitOptions = FitOptions()
    time_margin: float = 0.3        # arc intervals: observed durations × (1 ∓ margin)
    keep_ratio: float = 0.25        # informative: volume ≤ keep_ratio × reference volume
    proximity: float = 0.3          # m: relative positions only between objects this close
    world_positions: bool = False
    world_margin: float = 0.01      # m: base margin of world-frame position regions
    spread_factor: float | None = None  # margins grow by this × the spread between demonstrations
                                        # (None: the 95 % prediction factor for their number, prediction_factor)
    velocities: bool = False
    free_velocities: bool = True    # velocities of a manipulator moving with nothing to hold (its path's shape)
    forces: bool = True
    joints: bool = True
    rigid_distance: float = 0.01    # m: relative position spread of a rigid hold
    rigid_angle: float = math.radians(5)
    rate: float | None = None       # Hz of the common grid (default: the recording's rate)

    def factor(self, count: int) -> float:
        """The multiple of the spread between ``count`` demonstrations added to a margin."""
        return prediction_factor(count) if self.spread_factor is None else self.spread_factor


def prediction_factor(count: int) -> float:
    """t(0.975, n − 1) · √(1 + 1/n): a new value drawn like ``count`` = n observed ones lies
    within this many sample standard deviations of their mean with 95 % probability (the
    two-sided normal prediction interval). 12.7 · 1.22 = 15.6 for 2 demonstrations, 4.97 for
    3, 2.78 for 6: few demonstrations say little about how far the next one may differ.
    0 for one demonstration (no spread to scale)."""
    if count < 2:
        return 0.0
    from scipy.special import stdtrit

    return float(stdtrit(count - 1, 0.975)) * math.sqrt(1.0 + 1.0 / count)

