"""Execution of planned strategies in MuJoCo (issue 20): model, sensing, monitor, control loop.

``execute(task, trajectory, overrides)`` runs one execution and returns an
:class:`~stratgraph_cli.execute.run.Execution` (success or the failure's reason, the node
entries and arc firings, what was sensed); :mod:`stratgraph_cli.execute.mjcf` builds the
MuJoCo model, :mod:`stratgraph_cli.execute.monitor` decides which conditional arc fires,
:mod:`stratgraph_cli.execute.record` writes the MCAP, :mod:`stratgraph_cli.execute.trials`
runs perturbed trials through an executor. MuJoCo is imported on first use (the ``sim``
extra). See docs/execute.md.
"""

from stratgraph_cli.execute.contact import touchable
from stratgraph_cli.execute.margin import ANGLE, MARGIN, inset
from stratgraph_cli.execute.mjcf import ObjectOverride
from stratgraph_cli.execute.perturb import Perturbation, draw, parse_perturbation
from stratgraph_cli.execute.record import write_recording
from stratgraph_cli.execute.run import Event, Execution, execute
from stratgraph_cli.execute.trials import (Summary, TrialJob, TrialResult, check_executable, check_simulator, run_trial,
                                           run_trials, summarise)

# The commands (stratgraph_cli.cli) import execution through this package only.
__all__ = ["ANGLE", "MARGIN", "Event", "Execution", "ObjectOverride", "Perturbation", "Summary", "TrialJob",
           "TrialResult", "check_executable", "check_simulator", "draw", "execute", "inset", "parse_perturbation",
           "run_trial", "run_trials", "summarise", "touchable", "write_recording"]
