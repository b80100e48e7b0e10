"""A library's CI manifest: which strategies must stay plannable on which robots and scenes.

::

    # examples/ci/library.yaml
    timeout: 20          # s per plan (default 30)
    runs: 1              # seeds 0 .. runs-1 per check (default 1)
    plan:
      - strategy: ../../library/strategies/d2_bypass.sg   # relative to the manifest, or shipped
        name: D2_1                                        # default: the file's last strategy
        robots: [kuka-schunk]                             # shipped names or robot.yaml paths
        scenes: [d2_table.yaml]                           # beside the manifest, or shipped

Every entry is planned on every robot × scene it lists; each such check becomes an
:class:`~stratgraph_cli.bench.experiment.Experiment` (planner TDCSP-RRT), so the bench's
jobs, executors and bundles run it. Problems are InputErrors naming the manifest and field.
"""

from __future__ import annotations

from pathlib import Path

from stratgraph_cli import resources
from stratgraph_cli.bench.experiment import MAX_PLANNED_RUNS, MAX_RUNS, Experiment
from stratgraph_cli.errors import InputError
from stratgraph_cli.files import read_yaml

_TOP = {"timeout", "runs", "plan"}
_ENTRY = {"strategy", "name", "robots", "scenes"}


def _find(manifest: Path, where: str, value: object, shipped: Path) -> Path:
    if not isinstance(value, str) or not value:
        raise InputError(f"{manifest}: {where} must be a file name, got {value!r}")
    given = Path(value)
    for candidate in ([given] if given.is_absolute() else [manifest.parent / given, shipped / given]):
        if candidate.is_file():
            return candidate.resolve()
    raise InputError(f"{manifest}: {where}: no file {value!r} beside the manifest or in {shipped}")


def _robot(manifest: Path, value: object) -> str:
    if not isinstance(value, str) or not value:
        raise InputError(f"{manifest}: robots must be robot names or paths, got {value!r}")
    beside = manifest.parent / value
    return str(beside.resolve()) if ("/" in value or value.endswith(".yaml")) and beside.exists() else value


def _last_strategy(path: Path) -> str:
    """The name of the last strategy declared in ``path`` (its stem when none parses)."""
    from stratgraph_cli.files import read_text
    from stratgraph_cli.lang.parser import parse_source

    declared = parse_source(read_text(path), str(path)).source.strategies
    return declared[-1].name.text if declared else path.stem


def _names(manifest: Path, where: str, value: object) -> list:
    if not isinstance(value, list) or not value:
        raise InputError(f"{manifest}: {where} must be a non-empty list")
    return value


def load_manifest(path: str | Path) -> tuple[list[Experiment], int]:
    """The checks of a manifest (one experiment per strategy × robot × scene) and runs per check."""
    manifest = Path(path)
    data = read_yaml(manifest)
    if not isinstance(data, dict) or "plan" not in data:
        raise InputError(f"{manifest}: a CI manifest is a mapping with a `plan:` list")
    unknown = sorted(set(data) - _TOP)
    if unknown:
        raise InputError(f"{manifest}: unknown field `{unknown[0]}` (expected {', '.join(sorted(_TOP))})")
    timeout = data.get("timeout", 30)
    if isinstance(timeout, bool) or not isinstance(timeout, (int, float)) or not timeout > 0:
        raise InputError(f"{manifest}: `timeout` must be a positive number of seconds, got {timeout!r}")
    runs = data.get("runs", 1)
    if isinstance(runs, bool) or not isinstance(runs, int) or runs < 1:
        raise InputError(f"{manifest}: `runs` must be a positive integer, got {runs!r}")
    if runs > MAX_RUNS:
        raise InputError(f"{manifest}: `runs` is {runs}, over the limit of {MAX_RUNS} runs per check")
    checks: list[Experiment] = []
    seen: set[str] = set()
    for k, entry in enumerate(_names(manifest, "`plan`", data["plan"])):
        where = f"plan[{k}]"
        if not isinstance(entry, dict) or "strategy" not in entry or set(entry) - _ENTRY:
            raise InputError(f"{manifest}: {where} must be {{strategy, name, robots, scenes}}")
        strategy = _find(manifest, f"{where}.strategy", entry["strategy"], resources.strategies_dir())
        name = entry.get("name")
        if name is not None and not isinstance(name, str):
            raise InputError(f"{manifest}: {where}.name must be a strategy name, got {name!r}")
        label_name = name or _last_strategy(strategy)  # parsed once per entry, not per robot and scene
        for robot in _names(manifest, f"{where}.robots", entry.get("robots")):
            for scene in _names(manifest, f"{where}.scenes", entry.get("scenes")):
                if (len(checks) + 1) * runs > MAX_PLANNED_RUNS:
                    raise InputError(f"{manifest}: {where}: more than {MAX_PLANNED_RUNS} runs in all (checks times "
                                     "`runs`, the limit of a manifest)")
                scene_path = _find(manifest, f"{where}.scenes", scene, resources.scenes_dir())
                label = f"{label_name}@{Path(str(robot)).name}/{scene_path.stem}"
                if label in seen:
                    raise InputError(f"{manifest}: the check {label} is listed twice")
                seen.add(label)
                checks.append(Experiment(label, label, "table", strategy, name, _robot(manifest, robot), scene_path,
                                         float(timeout), runs, ("tdcsp-rrt",), path=manifest.resolve()))
    return checks, runs
