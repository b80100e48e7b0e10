"""Benchmark experiments (``examples/experiments/*.yaml``): loading and validation.

An experiment names one planning problem of Table II (or of the generalisation and
OMPL-peer suites): a strategy (file and name), a robot, a scene, a time limit per run,
the number of runs, the planners to run, and the paper's numbers to compare against::

    name: D2.1
    title: bypass a point, orientation fixed
    kind: table                    # table | generalisation | peer
    strategy: {file: d2_bypass.sg, name: D2_1}
    robot: kuka-schunk
    scene: d2_table.yaml
    timeout: 20                    # s per run
    runs: 20
    planners: [tdcsp-rrt, rrt]
    paper: {tdcsp-rrt: {median: 1.12, success: 99}, rrt: {median: ">= 20", success: 0}}
    goal: {success: 90}            # optional: the success rate (%) the row must reach

A relative strategy file is looked up beside the experiment file, then in the shipped
strategy library; a relative scene beside the experiment file, then in the shipped
scenes. Every problem is reported as an :class:`~stratgraph_cli.errors.InputError`
naming the file and the field.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field
from pathlib import Path

from stratgraph_cli import resources
from stratgraph_cli.resources import experiments_dir
from stratgraph_cli.errors import InputError
from stratgraph_cli.files import read_yaml

KINDS = ("table", "generalisation", "peer")
PLANNER_NAMES = ("tdcsp-rrt", "rrt")
_FIELDS = {"name", "title", "kind", "strategy", "robot", "scene", "timeout", "runs", "planners", "paper", "goal"}
_AT_LEAST = re.compile(r"^\s*>=\s*([0-9.]+)\s*$")


@dataclass(frozen=True)
class PaperNumbers:
    """One planner's numbers in Table II: median time (s), ``at_least`` for "≥ 20",
    success rate (%); None where the paper gives none ("-")."""

    median: float | None = None
    at_least: bool = False
    success: float | None = None

    def median_text(self) -> str:
        if self.median is None:
            return "-"
        return f"≥ {self.median:g}" if self.at_least else f"{self.median:g}"

    def success_text(self) -> str:
        return "-" if self.success is None else f"{self.success:g}"


#: Runs per experiment and planner: ``--runs``, an experiment's ``runs:``, a CI manifest's ``runs:``.
MAX_RUNS = 10_000
#: Problems ``stratgraph bench --generate`` draws (``--count``).
MAX_COUNT = 10_000
#: Runs one bench sitting or CI manifest plans in all (each is held in memory; ~400 bytes).
MAX_PLANNED_RUNS = 200_000


@dataclass(frozen=True)
class Experiment:
    """A validated experiment; paths are absolute."""

    name: str
    title: str
    kind: str
    strategy_file: Path
    strategy_name: str | None
    robot: str
    scene: Path
    timeout: float
    runs: int
    planners: tuple[str, ...]
    paper: dict[str, PaperNumbers] = field(default_factory=dict)
    goal_success: float | None = None
    path: Path | None = None


def _fail(path: Path, message: str) -> InputError:
    return InputError(f"{path}: {message}")


def _number(path: Path, key: str, value, positive: bool = True) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise _fail(path, f"`{key}` must be a number, got {value!r}")
    if positive and value <= 0:
        raise _fail(path, f"`{key}` must be positive, got {value!r}")
    return float(value)


def _paper(path: Path, value) -> dict[str, PaperNumbers]:
    if value is None:
        return {}
    if not isinstance(value, dict):
        raise _fail(path, "`paper` must map planner names to {median, success}")
    out = {}
    for planner, numbers in value.items():
        if planner not in PLANNER_NAMES:
            raise _fail(path, f"`paper`: unknown planner {planner!r} (expected {', '.join(PLANNER_NAMES)})")
        if not isinstance(numbers, dict) or set(numbers) - {"median", "success"}:
            raise _fail(path, f"`paper.{planner}` must be {{median: S, success: PERCENT}}")
        median, at_least = numbers.get("median"), False
        if isinstance(median, str):
            m = _AT_LEAST.match(median)
            if m is None:
                raise _fail(path, f"`paper.{planner}.median` must be a number, \">= N\" or null, got {median!r}")
            median, at_least = float(m.group(1)), True
        elif median is not None:
            median = _number(path, f"paper.{planner}.median", median)
        success = numbers.get("success")
        if success is not None:
            success = _number(path, f"paper.{planner}.success", success, positive=False)
            if not 0 <= success <= 100:
                raise _fail(path, f"`paper.{planner}.success` must be a percentage, got {success!r}")
        out[planner] = PaperNumbers(median, at_least, success)
    return out


def _locate(path: Path, key: str, value, shipped: Path) -> Path:
    if not isinstance(value, str) or not value:
        raise _fail(path, f"`{key}` must be a file name, got {value!r}")
    given = Path(value)
    for candidate in ([given] if given.is_absolute() else [path.parent / given, shipped / given]):
        if candidate.is_file():
            return candidate.resolve()
    raise _fail(path, f"`{key}`: no file {value!r} beside the experiment or in {shipped}")


def load_experiment(path: Path) -> Experiment:
    """Load and validate one experiment file; raises InputError with a one-line cause."""
    path = Path(path)
    data = read_yaml(path)
    if not isinstance(data, dict):
        raise _fail(path, "an experiment must be a mapping")
    unknown = sorted(set(data) - _FIELDS)
    if unknown:
        raise _fail(path, f"unknown field `{unknown[0]}` (expected {', '.join(sorted(_FIELDS))})")
    for key in ("name", "strategy", "robot", "scene", "timeout", "runs"):
        if key not in data:
            raise _fail(path, f"missing field `{key}`")
    name = data["name"]
    if not isinstance(name, str) or not re.fullmatch(r"[A-Za-z0-9][A-Za-z0-9._-]*", name):
        raise _fail(path, f"`name` must be a word (letters, digits, . _ -), got {name!r}")
    kind = data.get("kind", "table")
    if kind not in KINDS:
        raise _fail(path, f"`kind` must be one of {', '.join(KINDS)}, got {kind!r}")
    strategy = data["strategy"]
    if not isinstance(strategy, dict) or "file" not in strategy or set(strategy) - {"file", "name"}:
        raise _fail(path, "`strategy` must be {file: FILE.sg, name: NAME}")
    strategy_name = strategy.get("name")
    if strategy_name is not None and not isinstance(strategy_name, str):
        raise _fail(path, f"`strategy.name` must be a strategy name, got {strategy_name!r}")
    robot = data["robot"]
    if not isinstance(robot, str) or not robot:
        raise _fail(path, f"`robot` must be a robot name or path, got {robot!r}")
    runs = data["runs"]
    if isinstance(runs, bool) or not isinstance(runs, int) or runs < 1:
        raise _fail(path, f"`runs` must be a positive integer, got {runs!r}")
    if runs > MAX_RUNS:
        raise _fail(path, f"`runs` is {runs}, over the limit of {MAX_RUNS} runs")
    planners = data.get("planners", list(PLANNER_NAMES))
    if not isinstance(planners, list) or not planners or any(p not in PLANNER_NAMES for p in planners):
        raise _fail(path, f"`planners` must be a list of {', '.join(PLANNER_NAMES)}, got {planners!r}")
    goal = data.get("goal")
    if goal is not None and (not isinstance(goal, dict) or set(goal) != {"success"}):
        raise _fail(path, "`goal` must be {success: PERCENT}")
    return Experiment(
        name=name,
        title=str(data.get("title", name)),
        kind=kind,
        strategy_file=_locate(path, "strategy.file", strategy["file"], resources.strategies_dir()),
        strategy_name=strategy_name,
        robot=robot,
        scene=_locate(path, "scene", data["scene"], resources.scenes_dir()),
        timeout=_number(path, "timeout", data["timeout"]),
        runs=runs,
        planners=tuple(dict.fromkeys(planners)),
        paper=_paper(path, data.get("paper")),
        goal_success=None if goal is None else _number(path, "goal.success", goal["success"], positive=False),
        path=path.resolve(),
    )


def available_experiments(folder: Path | None = None) -> dict[str, Path]:
    """Experiment name → file for every ``*.yaml`` in ``folder`` (default: the shipped ones)."""
    folder = folder or experiments_dir()
    out: dict[str, Path] = {}
    for path in sorted(folder.glob("*.yaml")):
        try:
            data = read_yaml(path)
        except InputError:
            data = None
        name = data.get("name") if isinstance(data, dict) else None
        out[name if isinstance(name, str) else path.stem] = path
    return out


def load_experiments(path: Path) -> list[Experiment]:
    """The experiment of a file, or the problems of an experiment of kind ``generated``
    (:func:`stratgraph_cli.bench.generated.generated_experiments`)."""
    data = read_yaml(path)
    if isinstance(data, dict) and data.get("kind") == "generated":
        from stratgraph_cli.bench.generated import generated_experiments

        count = data.get("count")
        if isinstance(count, int) and not isinstance(count, bool) and count > MAX_COUNT:
            raise InputError(f"{path}: `count` is {count}, over the limit of {MAX_COUNT} problems")

        return [load_experiment(p) for p in generated_experiments(Path(path), data)]
    return [load_experiment(path)]


#: ``--generate``'s names of the generator as a whole (every family in turn), as #15 calls it.
ALL_FAMILIES = ("all", "panda-constrained")


def check_generate(family: str, count: int, seed: int) -> None:
    """InputError naming the option for a bad ``stratgraph bench --generate`` request."""
    from stratgraph_cli.bench.families import FAMILIES

    if family not in (*FAMILIES, *ALL_FAMILIES):
        raise InputError(f"--generate: expected one of {', '.join((*FAMILIES, *ALL_FAMILIES))}, got {family!r}")
    if count < 1:
        raise InputError(f"--count: expected a positive number of problems, got {count}")
    if count > MAX_COUNT:
        raise InputError(f"--count: {count} problems is over the limit of {MAX_COUNT}")
    if seed < 0:
        raise InputError(f"--seed: expected a non-negative seed for generated problems, got {seed}")


def generate_experiments(family: str, count: int, seed: int, folder: Path) -> list[Path]:
    """The experiment files of ``count`` generated problems (``stratgraph bench
    --generate``): family ``family`` (or every family in turn, :data:`ALL_FAMILIES`),
    problem k from seed ``seed + k``, generated once into ``folder`` (kept: the same seed
    loads the same problem again)."""
    from stratgraph_cli.bench.generated import generated_experiments

    check_generate(family, count, seed)
    data = {"name": folder.name, "kind": "generated", "family": "all" if family in ALL_FAMILIES else family,
            "count": count, "seed": seed}
    return generated_experiments(folder.parent / f"{folder.name}.yaml", data)


def resolve_experiments(selectors: list[str], folder: Path | None = None) -> list[Experiment]:
    """Experiments by name (from ``folder``) or by path (a ``generated`` one: its
    problems); none selected means every experiment in ``folder`` of kind table or
    generalisation."""
    known = available_experiments(folder)
    if not selectors:
        loaded = [load_experiment(p) for p in known.values()]
        return [e for e in loaded if e.kind != "peer"]
    out = []
    for selector in selectors:
        candidate = Path(selector)
        if selector in known:
            out.extend(load_experiments(known[selector]))
        elif candidate.suffix in (".yaml", ".yml") or candidate.exists():
            if not candidate.is_file():
                raise InputError(f"{candidate}: no such experiment file")
            out.extend(load_experiments(candidate))
        else:
            names = ", ".join(known) or "none"
            raise InputError(f"{selector}: no experiment of that name (known: {names})")
    return out
