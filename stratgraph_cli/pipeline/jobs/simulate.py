"""Executions of a plan in MuJoCo, perturbed, on an executor: what ``simulate`` runs.

The parts are :mod:`stratgraph_cli.execute` (model, monitor, control loop, trials) and
the bench's executors (a local pool or a Dask cluster); see docs/execute.md.
"""

from stratgraph_cli.bench import make_executor
from stratgraph_cli.execute.approach import APPROACH_SEED_STEP, clear_approach
from stratgraph_cli.execute import (TrialJob, check_executable, check_simulator, inset, parse_perturbation, run_trials, summarise,
                                    touchable)

__all__ = ["APPROACH_SEED_STEP", "TrialJob", "check_executable", "check_simulator", "clear_approach", "inset", "make_executor",
           "parse_perturbation", "run_trials", "summarise", "touchable"]
