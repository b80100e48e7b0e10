"""The pipeline: the one sequence from a strategy file to what planning and verification need.

``Strategy.load(path, name)`` compiles a ``.sg`` file and expands the strategy's
sub-strategies (errors raise :class:`~stratgraph_cli.errors.LanguageError`, warnings
stay in ``.diagnostics``); ``.lower()`` is its TDCSP. ``Task.create(strategy, robot,
scene)`` adds the robot and the scene (by shipped name or path; a scene defaults to
the robot's, a robot to the scene's ``robot:`` key) with the parameters bound to
scene objects. ``check_paths`` and ``format_file`` are ``check`` and ``fmt``. Planning,
verification and the parts above take these; :mod:`stratgraph_cli.pipeline.jobs` (not
imported here) runs the parts for the commands, which import only the pipeline,
``formats``, ``diagnostics`` and ``errors``. See docs/pipeline.md.
"""

from stratgraph_cli.pipeline.authoring import check_strategy_name, knowledge_base, quantity, strategy_source
from stratgraph_cli.pipeline.checking import check_paths, collect_files, declaration_line, format_file
from stratgraph_cli.pipeline.describe import Linearised, tdcsp_text
from stratgraph_cli.pipeline.drawing import check_drawing, draw
from stratgraph_cli.pipeline.inspect import (load_robot, load_scene_for, robot_description, robot_problems,
                                             scene_problems, view_page)
from stratgraph_cli.pipeline.recorded import RecordedTask
from stratgraph_cli.pipeline.strategy import Strategy
from stratgraph_cli.pipeline.task import Task, load_world

__all__ = [
    "Linearised", "RecordedTask", "Strategy", "Task", "check_drawing", "check_paths", "check_strategy_name",
    "collect_files", "declaration_line", "draw", "format_file", "knowledge_base", "load_robot", "load_scene_for",
    "load_world", "quantity", "robot_description", "robot_problems", "scene_problems", "strategy_source",
    "tdcsp_text", "view_page",
]
