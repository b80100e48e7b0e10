"""Learning strategies from demonstrations (§VI): segmentation, eq. 2 region fitting,
symbolic binding, several demonstrations, and checking a recording against a strategy."""

from stratgraph_cli.learning.accept import Acceptance, check_demonstration
from stratgraph_cli.learning.fitting import FitOptions, fit_best, fit_minimal
from stratgraph_cli.learning.learner import LearnOptions, LearnResult, learn
from stratgraph_cli.learning.segment import SegmentationParams, segment

__all__ = [
    "Acceptance",
    "FitOptions",
    "LearnOptions",
    "LearnResult",
    "SegmentationParams",
    "check_demonstration",
    "fit_best",
    "fit_minimal",
    "learn",
    "segment",
]
