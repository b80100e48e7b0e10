"""The problem a plan or a judgement is about: a strategy file compiled, expanded and
lowered (:class:`Strategy`), bound to a robot and a scene (:class:`Task`), or to a
recording (:class:`RecordedTask`).

``Strategy.load(path, name)`` compiles a ``.sg`` file and expands the strategy's
sub-strategies (errors raise :class:`~stratgraph_cli.errors.LanguageError`, warnings
stay in ``.diagnostics``); ``.lower()`` is its TDCSP. ``Task.create(strategy, robot,
scene)`` adds the robot and the scene (by shipped name or path; a scene defaults to
the robot's, a robot to the scene's ``robot:`` key) with the parameters bound to scene
objects. Planning, verification, the bench, the peers, execution and learning take
these; users and the commands reach them through :mod:`stratgraph_cli.pipeline`.
See docs/pipeline.md.
"""

from stratgraph_cli.problem.recorded import RecordedTask
from stratgraph_cli.problem.strategy import Strategy
from stratgraph_cli.problem.task import Task, load_world

__all__ = ["RecordedTask", "Strategy", "Task", "load_world"]
