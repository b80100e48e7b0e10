"""Execution of planned strategies in MuJoCo (issue 20): model, sensing, monitor, control loop.

``execute(task, trajectory, overrides)`` runs one execution and returns an
:class:`~stratgraph_cli.execute.run.Execution` (success or the failure's reason, the node
entries and arc firings, what was sensed); :mod:`stratgraph_cli.execute.mjcf` builds the
MuJoCo model, :mod:`stratgraph_cli.execute.monitor` decides which conditional arc fires.
MuJoCo is imported on first use (the ``sim`` extra). See docs/execute.md.
"""

from stratgraph_cli.execute.mjcf import ObjectOverride
from stratgraph_cli.execute.run import Event, Execution, execute

__all__ = ["Event", "Execution", "ObjectOverride", "execute"]
