"""OMPL as a peer planner: RRTConnect on ProjectedStateSpace or AtlasStateSpace.

A *single-arc problem* is a planning piece (:func:`stratgraph_cli.model.pieces.planning_pieces`)
whose motion is under one constraint set: its start's node constraints (held at the
start already), one arc with domain constraints C from the start to the target, and the
target's node constraints G. OMPL plans it in the planner's own active joint space with

* C stated as OMPL's constrained-planning tutorials state constraints
  (:mod:`stratgraph_cli.peers.ompl_formulation`): a thin region as an equality (a slab
  is its centre plane, a narrow cone its axis, a fixed orientation log3 = 0), a region
  with volume as a dead-zone row (``projected``) or a validity condition (``atlas``);
  a piece with no equality in the atlas variant is planned in the plain joint space
  with C as a validity condition (an atlas needs a manifold);
* the same collision checker (:meth:`PlanningSpace.in_collision`);
* OMPL's default tolerance, projection iterations, delta, lambda and atlas parameters
  (as ``ConstrainedPlanningCommon.py``); RRTConnect with OMPL's automatic range
  (``projected``: 20 % of the space's extent) or the atlas's rho_s (``atlas``, as the
  tutorial sets it), unless a range is given (``Job.ompl_range``, ``--ompl-range``);
* a goal configuration in C ∧ G on the equality manifold, drawn by projecting random
  configurations (half near the start, half uniform, as TDCSP-RRT draws its goal
  roots) with the planner's :class:`~stratgraph_cli.planning.projection.Projector`
  (seeded), then onto the equalities (Gauss-Newton), collision free. Its time counts
  in OMPL's time, as goal sampling counts in TDCSP-RRT's.

Pieces are planned one after the other, each from the end of the previous one.
Temporal constraints are not OMPL's business and are not checked; OMPL's paths are
not time-parameterised, so they are not verified (``verified`` is None): OMPL's own
exact solution counts as a success (which favours the peer). For a like-for-like
figure a solved path is then held, outside OMPL's time, to the check TDCSP-RRT's paths
must pass before they leave the planner — collisions and the path constraints on the
straight joint motions between OMPL's states at the judge's resolution
(:class:`~stratgraph_cli.planning.path_check.PathCheck`) — its fault and CPU time
reported as ``check_fault`` and ``check_cpu``.

Needs the optional extra ``peers`` (``pip install ompl``; OMPL ≥ 2.0's nanobind
bindings on PyPI).
"""

from __future__ import annotations

import re
import time as wallclock

import numpy as np

from stratgraph_cli.errors import InputError, PlanningFailed
from stratgraph_cli.model.tdcsp import SPLIT_SUFFIX, TDCSP
from stratgraph_cli.peers.ompl_formulation import formulate, ompl_constraint, onto_equalities
from stratgraph_cli.problem import Task
from stratgraph_cli.planning.evaluation import ConstraintEvaluator
from stratgraph_cli.planning.kinematics import Kinematics
from stratgraph_cli.planning.path_check import PathCheck
from stratgraph_cli.planning.projection import Projector
from stratgraph_cli.planning.protocol import Job, RunResult, SearchFailed, failure_kind
from stratgraph_cli.planning.space import PlanningSpace

#: Bound used for joints without finite limits (rad).
UNBOUNDED_JOINT = 2 * np.pi
#: Probability that a goal sample starts near the piece's start, and the spreads (rad).
GOAL_NEAR_START = 0.5
GOAL_SPREADS = (0.1, 0.3, 1.0)
#: The constrained state spaces of the peer.
VARIANTS = ("projected", "atlas")


def require_ompl():
    """The ``ompl`` modules (base, geometric, util), or an InputError saying why not."""
    try:
        from ompl import base, geometric, util
    except ImportError as exc:
        raise InputError(f"--peer ompl: the OMPL Python bindings cannot be imported ({exc}); "
                         "install them with pip install 'stratgraph[peers]' (PyPI package ompl >= 2.0)") from None
    if not hasattr(base, "ProjectedStateSpace") or not hasattr(geometric, "RRTConnect"):
        raise InputError("--peer ompl: the installed ompl lacks ProjectedStateSpace or RRTConnect "
                         "(needs ompl >= 2.0 from PyPI)")
    return base, geometric, util


def single_arc(piece: TDCSP) -> tuple[list, list] | None:
    """(path constraints C, goal constraints G) of a single-arc piece, else None."""
    arcs = list(piece.arcs)
    if arcs and arcs[0].source == piece.start and arcs[0].target == piece.start + SPLIT_SUFFIX:
        start_out = arcs.pop(0).target
    else:
        start_out = piece.start
    goal: list = []
    if arcs and piece.target.endswith(SPLIT_SUFFIX) and arcs[-1].target == piece.target:
        goal = list(arcs.pop().constraints)
        end = piece.target[: -len(SPLIT_SUFFIX)]
    else:
        end = piece.target
    if len(arcs) != 1 or arcs[0].source != start_out or arcs[0].target != end:
        return None
    return list(arcs[0].constraints), goal


class _Peer:
    """OMPL on the pieces of one problem (see the module documentation)."""

    def __init__(self, task: Task, seed: int, ob, og, rrt_range: float | None = None,
                 variant: str = "projected", interpolate: bool = False) -> None:
        if variant not in VARIANTS:
            raise InputError(f"OMPL peer: unknown variant {variant!r} (known: {', '.join(VARIANTS)})")
        self.ob, self.og = ob, og
        self.range = rrt_range
        self.variant = variant
        self.space = PlanningSpace(task.tdcsp, task.robot, task.scene)
        self.rng = np.random.default_rng(seed)
        self.projector = Projector(self.space.kin, self.space.lower, self.space.upper)
        self.states = 0  #: tree vertices of every OMPL search (reported as iterations)
        #: per solved piece, its path interpolated by OMPL (``interpolate``; else None), and
        #: the CPU time (s) the interpolations took
        self.interpolated: list[np.ndarray] | None = [] if interpolate else None
        self.interpolating = 0.0

    def _plannable(self, constraints) -> tuple[ConstraintEvaluator, ...]:
        return tuple(e for e in (self.space.compile(c) for c in constraints) if e.plannable)

    def goal(self, start: np.ndarray, evaluators, deadline: float) -> np.ndarray:
        """A collision-free configuration meeting every evaluator, on the equalities of
        their thin regions: projected samples, drawn like TDCSP-RRT's goal roots — half
        near ``start`` (normal, σ = 0.1, 0.3 or 1 rad), half uniform in the joint limits."""
        space = self.space
        form = formulate(evaluators)
        while wallclock.monotonic() < deadline:
            if self.rng.random() < GOAL_NEAR_START:
                sigma = float(self.rng.choice(GOAL_SPREADS))
                seed = np.clip(start + self.rng.normal(0.0, sigma, len(start)), space.lower, space.upper)
            else:
                seed = space.random_configuration(self.rng)
            q = self.projector.project(seed, evaluators)
            if q is not None and form.equalities:
                q = onto_equalities(space.kin, form, q, space.lower, space.upper)
                if q is not None:
                    space.kin.update(q)
                    if not all(e.satisfied(space.kin) for e in evaluators):
                        q = None
            if q is not None and not space.in_collision(q):
                return q
        raise SearchFailed("no goal configuration found in time", "no collision-free goal configuration",
                           "no-goal-projection")

    def _state_space(self, ambient, path_evaluators):
        """(state space, space information, constraint or None, evaluators the validity
        checker tests) of this variant for the path constraints."""
        ob = self.ob
        form = formulate(tuple(path_evaluators))
        dead_zone = form.volumes if self.variant == "projected" else ()
        if not form.equalities and not dead_zone:
            return ambient, ob.SpaceInformation(ambient), None, form.checked("atlas")
        kin = self.space.kin  # the constraint's own kinematics: it caches its last update
        constraint = ompl_constraint(ob, Kinematics(kin.model, kin.active_q, kin.active_v, kin.q_full),
                                     form.equalities, dead_zone)
        if self.variant == "atlas":
            state_space = ob.AtlasStateSpace(ambient, constraint)
        else:
            state_space = ob.ProjectedStateSpace(ambient, constraint)
        info = ob.ConstrainedSpaceInformation(state_space)
        state_space.setup()
        return state_space, info, constraint, form.checked(self.variant)

    def plan_piece(self, start: np.ndarray, path_evaluators, goal: np.ndarray, deadline: float) -> np.ndarray:
        """OMPL's path (configurations, rows) from ``start`` to ``goal`` under ``path_evaluators``."""
        ob, og = self.ob, self.og
        space = self.space
        dof = len(start)
        ambient = ob.RealVectorStateSpace(dof)
        bounds = ob.RealVectorBounds(dof)
        for k in range(dof):
            lo, hi = space.lower[k], space.upper[k]
            bounds.setLow(k, float(lo) if np.isfinite(lo) else -UNBOUNDED_JOINT)
            bounds.setHigh(k, float(hi) if np.isfinite(hi) else UNBOUNDED_JOINT)
        ambient.setBounds(bounds)
        state_space, info, constraint, checked = self._state_space(ambient, path_evaluators)

        def valid(s) -> bool:
            q = np.fromiter((s[i] for i in range(dof)), float, dof)
            if checked:
                space.kin.update(q)
                if not all(e.satisfied(space.kin) for e in checked):
                    return False
            return not space.in_collision(q)

        setup = og.SimpleSetup(info)
        setup.setStateValidityChecker(valid)
        a, b = state_space.allocState(), state_space.allocState()
        _assign(a, start)
        _assign(b, goal)
        if constraint is not None and self.variant == "atlas":
            state_space.anchorChart(a)
            state_space.anchorChart(b)
        setup.setStartAndGoalStates(a, b)
        planner = og.RRTConnect(info)
        if self.range is not None:
            planner.setRange(self.range)
        elif constraint is not None and self.variant == "atlas":
            planner.setRange(state_space.getRho_s())
        setup.setPlanner(planner)
        setup.setup()
        remaining = deadline - wallclock.monotonic()
        if remaining <= 0:
            raise SearchFailed("timeout before OMPL started", "timeout", "connect-timeout")
        status = setup.solve(remaining)
        name = str(status)
        data = ob.PlannerData(info)
        planner.getPlannerData(data)
        self.states += data.numVertices()
        if not setup.haveExactSolutionPath():
            kind = "no-start-projection" if "start" in name.lower() else "connect-timeout"
            raise SearchFailed(f"OMPL: {name}", f"OMPL: {name}", kind)
        path = setup.getSolutionPath()
        rows = np.array([[path.getState(i)[k] for k in range(dof)] for i in range(path.getStateCount())])
        if self.interpolated is not None:  # on the manifold, at OMPL's resolution, as OMPL's demos output it
            checking = wallclock.process_time()
            path.interpolate()
            self.interpolated.append(np.array([[path.getState(i)[k] for k in range(dof)]
                                               for i in range(path.getStateCount())]))
            self.interpolating += wallclock.process_time() - checking
        del constraint
        return rows


def _assign(state, values: np.ndarray) -> None:
    if hasattr(state, "copy") and not hasattr(state, "__setitem__"):
        state.copy([float(v) for v in values])
    else:
        for k, v in enumerate(values):
            state[k] = float(v)


_SEEDED: list[int] = []


def _seed_once(ou, seed: int) -> None:
    """Seed OMPL's own generators; OMPL takes a seed only before its first sample, so once
    per process: a run's OMPL sampling is reproducible when it is its worker's first."""
    if not _SEEDED:
        ou.RNG.setSeed(seed + 1)  # OMPL wants seeds > 0
        _SEEDED.append(seed)


def run_peer(job: Job, task: Task) -> RunResult:
    """The bench's OMPL peer (``--peer ompl``): the projected variant, ``job.ompl_range``."""
    return run_variant(job, task, "projected", job.ompl_range)


def run_variant(job: Job, task: Task, variant: str, rrt_range: float | None) -> RunResult:
    """One OMPL run (``variant`` of :data:`VARIANTS`, RRTConnect range rad or None: the
    tutorial's) on a problem whose pieces are all single-arc problems.

    A problem with another piece is reported with status ``skipped`` (not counted).
    """
    ob, og, ou = require_ompl()
    ou.setLogLevel(ou.LogLevel.LOG_NONE)
    _seed_once(ou, job.seed)
    parts = [single_arc(p) for p in task.pieces]
    if any(p is None for p in parts):
        k = next(i for i, p in enumerate(parts) if p is None)
        why = (f"not a single-arc problem: piece {k + 1} ({task.pieces[k].start} -> {task.pieces[k].target}) "
               "has several constrained arcs")
        return RunResult(job.experiment, job.planner, job.seed, 0.0, 0, False, None, why, "skipped")
    started, cpu = wallclock.monotonic(), wallclock.process_time()
    deadline = started + job.timeout
    peer = _Peer(task, job.seed, ob, og, rrt_range, variant, interpolate=True)
    q = peer.space.start.copy()
    constraints = []
    try:
        for path, goal in parts:
            constraints.append(peer._plannable(path))
            target = peer.goal(q, peer._plannable(path + goal), deadline)
            q = peer.plan_piece(q, constraints[-1], target, deadline)[-1]
    except PlanningFailed as exc:
        return RunResult(job.experiment, job.planner, job.seed, wallclock.monotonic() - started, peer.states,
                         False, None, exc.reason or str(exc), "failed", wallclock.process_time() - cpu,
                         failure=failure_kind(exc))
    elapsed, used = wallclock.monotonic() - started, wallclock.process_time() - cpu - peer.interpolating
    checking = wallclock.process_time()
    fault = check_paths(peer.space, list(zip(peer.interpolated, constraints)))
    return RunResult(job.experiment, job.planner, job.seed, elapsed, peer.states, True, None, "", "ok", used,
                     check_fault=fault, check_cpu=wallclock.process_time() - checking + peer.interpolating)


def check_paths(space: PlanningSpace, paths: list[tuple[np.ndarray, tuple]]) -> str:
    """The first fault of OMPL's interpolated piece paths (states as rows, each piece under
    its path constraints, straight joint motions between the states) under the planner's
    own check at the judge's resolution, "" when none."""
    check = PathCheck(space)
    for k, (rows, evaluators) in enumerate(paths):
        found = check.path_fault(np.arange(len(rows), dtype=float), rows, lambda t, e=evaluators: e)
        if found is not None:
            why = re.sub(r" (at|between) [0-9.]+ s( and [0-9.]+ s)?$", "", found[0])
            return f"piece {k + 1} ({len(rows)} states): {why} near state {found[1]:.1f}"
    return ""
