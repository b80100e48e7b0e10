"""Strategies learned from recorded demonstrations, and their leave-one-out evaluation:
what ``learn`` runs (:mod:`stratgraph_cli.learning`; docs/learning.md)."""

from stratgraph_cli.learning import (OPTIMIZERS, ROBOT_SUBJECT, FitOptions, LearnOptions, SegmentationParams,
                                     evaluate_demonstrations, evaluation_table, group_by_task, learn,
                                     with_manipulators)

__all__ = ["OPTIMIZERS", "ROBOT_SUBJECT", "FitOptions", "LearnOptions", "SegmentationParams",
           "evaluate_demonstrations", "evaluation_table", "group_by_task", "learn", "with_manipulators"]
