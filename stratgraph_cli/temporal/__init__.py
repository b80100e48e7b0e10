"""The temporal engine (§III): interval unions, the TCSP/DTP model, AC-3 and the
planner's restriction updates (Figs. 7–8), simple temporal problems and a complete
solver for disjunctive temporal problems.

Knows nothing of text, robots or the planner; reads the TDCSP dataclass only in
:meth:`TemporalProblem.from_tdcsp`.
"""

from stratgraph_cli.temporal.ac3 import (
    DEFAULT_EPSILON,
    Restrictions,
    ac3,
    by_name,
    initial_restrictions,
    may_be_active,
    remove_inconsistent_values,
    restrict_at,
    revise,
    revise_target,
)
from stratgraph_cli.temporal.intervals import EMPTY, EVERYTHING, NONNEGATIVE, IntervalUnion
from stratgraph_cli.temporal.network import MinimalNetwork, minimal_network
from stratgraph_cli.temporal.problem import INVERTED_ORIGIN, Constraint, Disjunct, TemporalProblem
from stratgraph_cli.temporal.solver import Solution, check_tdcsp, solve

__all__ = [
    "DEFAULT_EPSILON", "EMPTY", "EVERYTHING", "INVERTED_ORIGIN", "NONNEGATIVE",
    "Constraint", "Disjunct", "IntervalUnion", "MinimalNetwork", "Restrictions", "Solution", "TemporalProblem",
    "ac3", "by_name", "check_tdcsp", "initial_restrictions", "minimal_network", "may_be_active", "remove_inconsistent_values",
    "restrict_at", "revise", "revise_target", "solve",
]
