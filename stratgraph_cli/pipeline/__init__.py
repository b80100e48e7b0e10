"""The pipeline: what a user or a command calls, from a strategy file to a plan, a verdict,
a drawing or a benchmark.

``Strategy``, ``Task``, ``RecordedTask`` and ``load_world`` are the problem
(:mod:`stratgraph_cli.problem`, the layer planning and verification stand on):
``Strategy.load(path, name)`` compiles and expands, ``.lower()`` is its TDCSP,
``Task.create(strategy, robot, scene)`` binds it to a robot and a scene.
``check_paths`` and ``format_file`` are ``check`` and ``fmt``; ``draw``,
``tdcsp_text``, ``Linearised``, ``view_page`` and the rest are the light jobs of the
other commands. The jobs that run the heavy parts (planning, verify, bench, learning,
MuJoCo, the language server) are the modules of :mod:`stratgraph_cli.pipeline.jobs`,
not imported here. The commands (``stratgraph_cli.cli``) import only the pipeline,
``formats``, ``diagnostics`` and ``errors``. See docs/pipeline.md.
"""

from stratgraph_cli.pipeline.authoring import check_strategy_name, knowledge_base, quantity, strategy_source
from stratgraph_cli.pipeline.checking import check_paths, collect_files, declaration_line, format_file, read_source
from stratgraph_cli.pipeline.describe import Linearised, tdcsp_text
from stratgraph_cli.pipeline.drawing import check_drawing, draw
from stratgraph_cli.pipeline.inspect import (load_robot, load_scene_for, robot_description, robot_problems,
                                             scene_problems, view_page)
from stratgraph_cli.problem import RecordedTask, Strategy, Task, load_world

__all__ = [
    "Linearised", "RecordedTask", "Strategy", "Task", "check_drawing", "check_paths", "check_strategy_name",
    "collect_files", "declaration_line", "draw", "format_file", "knowledge_base", "load_robot", "load_scene_for",
    "load_world", "quantity", "read_source", "robot_description", "robot_problems", "scene_problems", "strategy_source",
    "tdcsp_text", "view_page",
]
