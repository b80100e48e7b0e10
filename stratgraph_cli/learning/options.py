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
    spread_factor: float = 2.0      # margins grow by this × the spread between demonstrations
    velocities: bool = False
    free_velocities: bool = True    # velocities of a manipulator moving with nothing to hold (its path's shape)
    forces: bool = True
    joints: bool = True
    rigid_distance: float = 0.01    # m: relative position spread of a rigid hold
    rigid_angle: float = math.radians(5)
    rate: float | None = None       # Hz of the common grid (default: the recording's rate)
