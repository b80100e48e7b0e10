"""Profile the TDCSP-RRT hot loop: where the time of one extension goes.

    python benchmarks/planning_profile.py [--robot kuka-schunk] [--runs 5] [--timeout 30]
    python benchmarks/planning_profile.py --problem plane --runs 10   # the Panda slab problem
    python benchmarks/planning_profile.py --problem orientation       # the Panda pointing down
    python benchmarks/planning_profile.py --cprofile 25     # also the top functions by own time

Plans the library's pour-in (linearised) on the robot's default scene, or (``--problem``)
one of the Panda constrained-planning problems of examples/experiments/panda_constrained.sg
(a 2 mm slab, or the hand pointing down within 10 deg, past a post), with seeds
0..runs-1 and the verifier as the gate (``--no-gate``: none). The functions an
extension calls are wrapped with exclusive timers (time
inside a wrapped function minus the time of wrapped functions it calls), so the total
splits without overlap into kinematics (pinocchio FK and Jacobians), constraint
evaluation (distances and gradient rows), projection (its own linear algebra),
collision checks (coal broad phase), temporal restrictions (Fig. 6, Fig. 7/8 + AC-3),
goal tests (validity along the path and the complete temporal solver), IK sampling,
post-processing, the planner's own path check at judge resolution, the final gate (``stratgraph verify`` on every piece and the joined
trajectory; the evaluations and kinematics it calls count in their own parts), and the
planner's own overhead (everything else). It also counts the Newton projections that
succeed and fail, with their iterations. The wrappers cost
about half a microsecond per call. Every time is CPU time of the process
(``time.process_time``), so a busy machine does not inflate the parts.

*Overhead per extension*: every pinocchio and coal call (forward kinematics, frame
placements, Jacobians, collision checks) is timed on its own, and the time of
``ConstrainedExtend`` (projection, collision checks, restrictions) is split into the
time spent inside those calls and the rest (the Python around them); the ratio of
the two is what issue 15 bounds (≤ 2). The timers cost time of their own (two clock
reads and a wrapper per timed call, 20-60 µs per extension), which the instrumented
split counts as Python; so the seeds are first planned with nothing timed but each
extension as a whole, and the bound is taken with that time less the native time the
instrumented run (the same seeds, the same extensions) measures inside the calls.
That pair of runs is a *round*; ``--rounds`` (3) repeats it, each round's ratio is
printed, and the bound is read off the median round (a round whose machine was
disturbed comes out off by up to 50 %, in either direction). Each round also pairs the
runs per seed: every seed planned with nothing timed but the extension and, right after,
with only the pinocchio + coal calls inside it timed, so that a host whose speed drifts
between two runs of all seeds slows both parts alike (the *paired* ratio, printed
beside the other).
"""

from __future__ import annotations

import argparse
import cProfile
import functools
import pstats
import statistics
import time
from collections import defaultdict
from pathlib import Path

import pinocchio as pin

from stratgraph_cli import resources
from stratgraph_cli.bench.judge import refutation
from stratgraph_cli.errors import PlanningFailed
from stratgraph_cli.world.scene import default_scene, load_scene
from stratgraph_cli.lang.compiler import compile_file
from stratgraph_cli.model.expand import expand
from stratgraph_cli.model.lower import lower
from stratgraph_cli.planning import evaluation, plan, planning_pieces
from stratgraph_cli.pipeline import Strategy, Task
from stratgraph_cli.planning.kinematics import Kinematics
from stratgraph_cli.planning.path_check import PathCheck
from stratgraph_cli.planning.postprocess import PathTools
from stratgraph_cli.planning.projection import Projector
from stratgraph_cli.planning.rrt import TDCSPRRT
from stratgraph_cli.planning.space import PlanningSpace
from stratgraph_cli.planning.timeline import Timeline
from stratgraph_cli.world.model import Robot, load_robot

#: CPU time of this process (s): on a shared machine wall time counts other processes' turns
CLOCK = time.process_time
TOTALS: dict[str, float] = defaultdict(float)
CALLS: dict[str, int] = defaultdict(int)
#: The planner's gate: verify's verdict, timed when the profile is instrumented.
GATE = refutation
_STACK: list[float] = []  # time spent in wrapped children of each open frame


def _timed(category: str, fn):
    @functools.wraps(fn)
    def wrapper(*args, **kwargs):
        _STACK.append(0.0)
        start = CLOCK()
        try:
            return fn(*args, **kwargs)
        finally:
            elapsed = CLOCK() - start
            children = _STACK.pop()
            TOTALS[category] += elapsed - children
            CALLS[category] += 1
            if _STACK:
                _STACK[-1] += elapsed
    return wrapper


def _instrument() -> list[tuple[object, str, object]]:
    """Wrap the timed functions; returns (owner, name, original) of each, for :func:`_restore`."""
    targets = [
        ("kinematics (pinocchio FK, Jacobians)", Kinematics, ("update", "jacobian")),
        ("collision (coal broad phase)", PlanningSpace, ("in_collision",)),
        ("projection (own linear algebra)", Projector, ("_newton", "_rgd")),
        ("temporal restrictions (Fig. 6-8, AC-3)", Timeline, ("constraints", "candidates", "restrict", "initial")),
        ("goal tests (path validity, solver)", TDCSPRRT, ("goal_test",)),
        ("IK sampling", Robot, ("ik",)),
        ("post-processing", PathTools, ("shortcut", "retime", "sample")),
        ("path check at judge resolution", PathCheck, ("path_fault",)),
        ("planner's own overhead", TDCSPRRT, ("solve",)),
    ]
    for cls in (evaluation.PositionEvaluator, evaluation.DirectionConeEvaluator, evaluation.RotationCubeEvaluator,
                evaluation.JointEvaluator):
        targets.append(("constraint evaluation", cls, ("distance", "distance_and_row")))
    saved = [(cls, name, getattr(cls, name)) for _, cls, names in targets for name in names]
    saved += [(Projector, "_newton", Projector._newton), (TDCSPRRT, "extend", TDCSPRRT.extend)]
    saved += [(pin, name, getattr(pin, name)) for name in NATIVE_CALLS]
    for category, cls, names in targets:
        for name in names:
            setattr(cls, name, _timed(category, getattr(cls, name)))
    global GATE
    GATE = _timed("final gate (verify)", refutation)
    newton = Projector._newton

    def projected(self, *args, **kwargs):  # Newton projections: how many fail, and their iterations
        before = self.iterations
        out = newton(self, *args, **kwargs)
        outcome = "failed" if out is None else "succeeded"
        CALLS[f"newton {outcome}"] += 1
        CALLS[f"newton iterations when {outcome}"] += self.iterations - before
        return out

    Projector._newton = projected
    extend = TDCSPRRT.extend

    def counted(self, *args, **kwargs):
        CALLS["extensions"] += 1
        NATIVE["open"] += 1
        start = CLOCK()
        try:
            return extend(self, *args, **kwargs)
        finally:
            NATIVE["open"] -= 1
            NATIVE["extension"] += CLOCK() - start

    TDCSPRRT.extend = counted
    for name in NATIVE_CALLS:
        setattr(pin, name, _native(getattr(pin, name)))
    return saved


def _restore(saved: list[tuple[object, str, object]]) -> None:
    """Undo :func:`_instrument` (the originals, in reverse order)."""
    global GATE
    GATE = refutation
    for owner, name, original in reversed(saved):
        setattr(owner, name, original)


#: pinocchio / coal functions the planner calls, timed inside extensions.
NATIVE_CALLS = ("forwardKinematics", "computeJointJacobians", "updateFramePlacements", "getFrameJacobian",
                "computeCollisions", "computeDistances")
NATIVE: dict[str, float] = defaultdict(float)  # "extension": s in extend; "native": s in NATIVE_CALLS within it


def _plain_extensions(tdcsp, robot, scene, pieces, args) -> tuple[float, int]:
    """(CPU s inside ConstrainedExtend, extensions) of the seeds planned with nothing
    else timed."""
    extend = TDCSPRRT.extend
    spent = [0.0, 0]
    TDCSPRRT.extend = _timing(extend, spent)
    try:
        _plan_seeds(tdcsp, robot, scene, pieces, args, None if args.no_gate else refutation)
    finally:
        TDCSPRRT.extend = extend
    return spent[0], spent[1]


def _timing(extend, spent: list):
    """``extend`` adding its CPU time to ``spent[0]`` and counting its calls in ``spent[1]``."""
    def timed(self, *a, **k):
        start = CLOCK()
        try:
            return extend(self, *a, **k)
        finally:
            spent[0] += CLOCK() - start
            spent[1] += 1
    return timed


def _paired_ratio(tdcsp, robot, scene, pieces, args) -> tuple[float, float, float]:
    """(Python µs, native µs per extension, overhead / native) with each seed planned twice
    in a row: with nothing timed but the extension, then with only the pinocchio + coal
    calls inside it timed (their brackets' own cost taken off). The two runs of a seed make
    the same extensions and follow each other within a fraction of a second, so a machine
    whose speed drifts (a shared host) slows both alike."""
    extend = TDCSPRRT.extend
    spent = [0.0, 0]
    timed = _timing(extend, spent)

    def opened(self, *a, **k):
        NATIVE["open"] += 1
        try:
            return extend(self, *a, **k)
        finally:
            NATIVE["open"] -= 1

    inner = _bracket_cost()
    natives = [(name, getattr(pin, name), _native(getattr(pin, name))) for name in NATIVE_CALLS]
    NATIVE.clear()
    gate = None if args.no_gate else refutation
    try:
        for seed in range(args.runs):
            TDCSPRRT.extend = timed
            _plan_seeds(tdcsp, robot, scene, pieces, args, gate, seeds=[seed])
            TDCSPRRT.extend = opened
            for name, _, wrapped in natives:
                setattr(pin, name, wrapped)
            _plan_seeds(tdcsp, robot, scene, pieces, args, gate, seeds=[seed])
            for name, original, _ in natives:
                setattr(pin, name, original)
    finally:
        TDCSPRRT.extend = extend
        for name, original, _ in natives:
            setattr(pin, name, original)
    extensions = max(spent[1], 1)
    native = NATIVE["native"] - inner * NATIVE["native calls"]
    own = spent[0] - native
    return 1e6 * own / extensions, 1e6 * native / extensions, own / max(native, 1e-12)


def _plan_seeds(tdcsp, robot, scene, pieces, args, gate, seeds=None) -> tuple[int, list[float], list[float]]:
    """(plans solved, CPU s and wall s of each) of ``seeds`` (default 0 .. runs-1)."""
    solved, times, walls = 0, [], []
    for seed in (range(args.runs) if seeds is None else seeds):
        start, wall = CLOCK(), time.perf_counter()
        try:
            plan(tdcsp, robot, scene, seed=seed, timeout=args.timeout, pieces=pieces, gate=gate)
            solved += 1
        except PlanningFailed:
            pass
        times.append(CLOCK() - start)
        walls.append(time.perf_counter() - wall)
    return solved, times, walls


def _bracket_cost(calls: int = 100_000, repeats: int = 5) -> float:
    """CPU s one timed bracket of :func:`_native` adds around a call that does nothing:
    the largest of ``repeats`` estimates (the more is taken off the native time, the
    higher the overhead ratio comes out: the conservative side)."""
    saved = dict(NATIVE)
    nothing = _native(lambda: None)
    costs = []
    for _ in range(repeats):
        NATIVE["open"], NATIVE["native"] = 1, 0.0
        for _ in range(calls):
            nothing()
        costs.append(NATIVE["native"] / calls)
    NATIVE.clear()
    NATIVE.update(saved)
    return max(costs)


def _native(fn):
    def wrapper(*args, **kwargs):
        if not NATIVE["open"]:
            return fn(*args, **kwargs)
        start = CLOCK()
        try:
            return fn(*args, **kwargs)
        finally:
            NATIVE["native"] += CLOCK() - start
            NATIVE["native calls"] += 1
    return wrapper


#: --problem: (strategy file, strategy, scene) of the Panda constrained-planning problems.
PROBLEMS = {
    "plane": ("examples/experiments/panda_constrained.sg", "PandaPlane", "examples/scenes/panda_constrained.yaml"),
    "orientation": ("examples/experiments/panda_constrained.sg", "PandaOrientation",
                    "examples/scenes/panda_constrained.yaml"),
}
ROOT = Path(__file__).resolve().parent.parent


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--robot", default="kuka-schunk")
    parser.add_argument("--problem", choices=["pour-in", *PROBLEMS], default="pour-in")
    parser.add_argument("--no-gate", action="store_true", help="plan without the verifier as the gate")
    parser.add_argument("--runs", type=int, default=5)
    parser.add_argument("--timeout", type=float, default=30.0)
    parser.add_argument("--rounds", type=int, default=3,
                        help="rounds of the plain and the instrumented run; the ratio is the median round's")
    parser.add_argument("--verbose", action="store_true", help="the split of every round, not only the first")
    parser.add_argument("--cprofile", type=int, default=0, metavar="N",
                        help="run once more under cProfile and list the N functions with most own time")
    args = parser.parse_args()
    if args.problem == "pour-in":
        result = compile_file(resources.strategies_dir() / "pour_in.sg")
        graph = expand(result.strategies["PourIn"], result.available)
        tdcsp, pieces = lower(graph), planning_pieces(graph)
        robot = load_robot(args.robot)
        scene = load_scene(default_scene(robot), robot)
    else:
        source, name, scene_file = PROBLEMS[args.problem]
        task = Task.create(Strategy.load(ROOT / source, name, check_time=True), None, ROOT / scene_file)
        tdcsp, pieces, robot, scene = task.tdcsp, task.pieces, task.robot, task.scene
    ratios, same_run = [], []
    for round_ in range(1, args.rounds + 1):
        plain = _plain_extensions(tdcsp, robot, scene, pieces, args)
        for table in (TOTALS, CALLS, NATIVE):
            table.clear()
        saved = _instrument()
        try:
            ratio = _instrumented_round(tdcsp, robot, scene, pieces, args, plain, round_)
        finally:
            _restore(saved)
        if ratio is not None:
            ratios.append(ratio)
        python_us, native_us, paired = _paired_ratio(tdcsp, robot, scene, pieces, args)
        same_run.append(paired)
        print(f"per extension, each seed planned plain and then with the native calls timed: Python "
              f"{python_us:.1f} µs, pinocchio + coal {native_us:.1f} µs: overhead / native = {paired:.2f}")
    if ratios:
        print(f"overhead / native, nothing timed but the extension: median {statistics.median(ratios):.2f} of "
              f"{len(ratios)} rounds ({', '.join(f'{r:.2f}' for r in ratios)})")
    print(f"overhead / native, the runs paired per seed: median {statistics.median(same_run):.2f} of "
          f"{len(same_run)} rounds ({', '.join(f'{r:.2f}' for r in same_run)})")
    if args.cprofile:
        profiler = cProfile.Profile()
        profiler.enable()
        try:
            plan(tdcsp, robot, scene, seed=0, timeout=args.timeout, pieces=pieces, gate=None if args.no_gate else GATE)
        except PlanningFailed:
            pass
        profiler.disable()
        pstats.Stats(profiler).sort_stats("tottime").print_stats(args.cprofile)


def _instrumented_round(tdcsp, robot, scene, pieces, args, plain: tuple[float, int], round_: int) -> float | None:
    """Plan the seeds instrumented, print the split, and return the round's overhead /
    native ratio against ``plain`` (CPU s in extensions, extensions; None: the runs differ)."""
    gate = None if args.no_gate else GATE
    solved, times, walls = _plan_seeds(tdcsp, robot, scene, pieces, args, gate)
    total = sum(times)  # CPU s
    extensions = CALLS["extensions"]
    TOTALS["setup (compiling constraints, pieces)"] = total - sum(TOTALS.values())
    print(f"round {round_}: {robot.name}: {args.problem}, {solved}/{args.runs} solved, {total:.2f} s CPU in plan() "
          f"({sum(walls):.2f} s wall; a busy machine shows as wall > CPU), median {sorted(times)[len(times) // 2]:.2f} s "
          f"CPU, {sorted(walls)[len(walls) // 2]:.2f} s wall, {extensions} extensions")
    if round_ == 1 or args.verbose:
        print(f"{'part':40s} {'CPU s':>8s} {'share':>7s} {'µs/extension':>13s} {'calls':>9s}")
        for label, value in sorted(TOTALS.items(), key=lambda item: -item[1]):
            print(f"{label:40s} {value:8.3f} {100 * value / total:6.1f}% {1e6 * value / max(extensions, 1):13.1f} "
                  f"{CALLS.get(label, ''):>9}")
    inside = NATIVE["native"]
    rest = NATIVE["extension"] - inside
    print(f"per extension: {1e6 * NATIVE['extension'] / max(extensions, 1):.1f} µs, of which pinocchio + coal calls "
          f"{1e6 * inside / max(extensions, 1):.1f} µs ({NATIVE['native calls'] / max(extensions, 1):.1f} calls) and "
          f"Python around them {1e6 * rest / max(extensions, 1):.1f} µs: overhead / native = {rest / max(inside, 1e-12):.2f}"
          " (instrumented: the timers' own cost counts as Python)")
    plain_time, plain_count = plain
    ratio = None
    if plain_count == extensions:
        native = inside - _bracket_cost() * NATIVE["native calls"]  # less the clock reads inside each bracket
        own = plain_time - native
        ratio = own / max(native, 1e-12)
        print(f"per extension, nothing timed but the extension: {1e6 * plain_time / max(extensions, 1):.1f} µs, less "
              f"the pinocchio + coal calls {1e6 * native / max(extensions, 1):.1f} µs (their timed brackets less a "
              f"bracket's own cost): Python {1e6 * own / max(extensions, 1):.1f} µs, overhead / native = {ratio:.2f}")
    else:
        print(f"(the plain run made {plain_count} extensions, the instrumented {extensions}: no plain ratio)")
    for outcome in ("succeeded", "failed"):
        n = CALLS.get(f"newton {outcome}", 0)
        print(f"Newton projections {outcome}: {n}, {CALLS.get(f'newton iterations when {outcome}', 0) / max(n, 1):.1f} "
              f"iterations each")
    return ratio


if __name__ == "__main__":
    main()
