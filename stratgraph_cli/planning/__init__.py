"""Planning (§VII): TDCSP-RRT and the plain bidirectional RRT baseline.

``plan(tdcsp, robot, scene, seed, timeout, planner)`` → Trajectory; see
:mod:`stratgraph_cli.planning.planner`.
"""

from stratgraph_cli.model.pieces import branch_tdcsp, planning_pieces
from stratgraph_cli.planning.planner import PLANNERS, plan
from stratgraph_cli.problem.task import MAX_PLANNED_VARIABLES, check_planned_size
from stratgraph_cli.planning.options import Options

__all__ = ["MAX_PLANNED_VARIABLES", "PLANNERS", "Options", "branch_tdcsp", "check_planned_size", "plan",
           "planning_pieces"]
