"""Learning strategies from demonstrations (§VI): segmentation, eq. 2 region fitting,
symbolic binding, several demonstrations, and checking a recording against a strategy."""

from stratgraph_cli.learning.accept import Acceptance, check_demonstration
from stratgraph_cli.learning.evaluate import evaluate as evaluate_demonstrations, group_by_task, table as evaluation_table
from stratgraph_cli.learning.fitting import FitOptions, fit_best, fit_minimal
from stratgraph_cli.learning.kinesthetic import ROBOT_SUBJECT, with_manipulators
from stratgraph_cli.learning.learner import LearnOptions, LearnResult, learn
from stratgraph_cli.learning.optimize import METHODS as OPTIMIZERS
from stratgraph_cli.learning.segment import SegmentationParams, segment

__all__ = [
    "Acceptance",
    "FitOptions",
    "LearnOptions",
    "LearnResult",
    "OPTIMIZERS",
    "ROBOT_SUBJECT",
    "SegmentationParams",
    "check_demonstration",
    "evaluate_demonstrations",
    "evaluation_table",
    "fit_best",
    "fit_minimal",
    "group_by_task",
    "learn",
    "segment",
    "with_manipulators",
]
