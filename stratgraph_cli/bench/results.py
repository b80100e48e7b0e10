"""The results file of a benchmark: JSON Lines, appended run by run, read back for resume and report.

Each line is one record (a JSON object with a ``type``):

- ``bench``: a sitting started: format, package version, settings, and the keys of
  every run it planned (in table order);
- ``experiment``: an experiment's content hash (:attr:`~stratgraph_cli.bench.bundle.Bundle.digest`)
  and its fields (name, title, paper numbers, goal, ...), so a report needs no other file;
- ``run``: one finished run: its key, the experiment's hash, the package version, the result.

A line is written, flushed and fsynced as soon as its run finishes, so a crash loses at
most the runs in flight. A torn last line (a crash mid-write) is ignored on read and cut
off before the next append. A run's key names the experiment hash, planner, seed,
timeout and OMPL range; ``--resume`` skips the keys already in the file.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import os
import types
import typing
from dataclasses import dataclass, field
from importlib import metadata
from pathlib import Path

from stratgraph_cli.bench.experiment import Experiment, PaperNumbers
from stratgraph_cli.errors import InputError
from stratgraph_cli.files import CannotWrite, parse_json
from stratgraph_cli.planning.protocol import Job, RunResult

FORMAT = "stratgraph.bench.results/1"
#: Longest line (characters) a results file may have: a run record is about 1 kB, a
#: ``bench`` record 26 characters per planned run (16 MB: 600,000 runs).
MAX_LINE = 16 * 1024 * 1024


@dataclass
class BenchRun(RunResult):
    """A run as the bench records it: the planner's :class:`RunResult`, whether it was the
    first run of its experiment in its worker process (``cold``: the task was loaded for
    it, ``load_time`` s; the planner's and the scene's caches were empty), and the judge's
    wall time (``judge_time`` s, outside ``time``); None where it does not apply."""

    cold: bool | None = None
    load_time: float | None = None
    judge_time: float | None = None


def package_version() -> str:
    """The installed stratgraph version ("unknown" outside an installed package)."""
    try:
        return metadata.version("stratgraph")
    except metadata.PackageNotFoundError:
        return "unknown"


def run_key(experiment_hash: str, job: Job) -> str:
    """The identity of a run: same key, same run (whatever machine ran it)."""
    text = json.dumps([experiment_hash, job.experiment, job.planner, job.seed, job.timeout, job.ompl_range])
    return hashlib.sha256(text.encode()).hexdigest()[:24]


def experiment_record(experiment: Experiment, experiment_hash: str) -> dict:
    """The ``experiment`` line of ``experiment``."""
    fields = {f.name: getattr(experiment, f.name) for f in dataclasses.fields(experiment)}
    fields.update(strategy_file=str(experiment.strategy_file), scene=str(experiment.scene),
                  path=None if experiment.path is None else str(experiment.path), planners=list(experiment.planners),
                  paper={p: dataclasses.asdict(n) for p, n in experiment.paper.items()})
    return {"type": "experiment", "hash": experiment_hash, "experiment": fields}


def _experiment(fields: dict) -> Experiment:
    known = {f.name for f in dataclasses.fields(Experiment)}
    values = {k: v for k, v in fields.items() if k in known}
    values.update(strategy_file=Path(values["strategy_file"]), scene=Path(values["scene"]),
                  path=None if values.get("path") is None else Path(values["path"]),
                  planners=tuple(values["planners"]),
                  paper={p: PaperNumbers(**n) for p, n in (values.get("paper") or {}).items()})
    return Experiment(**values)


def run_record(key: str, experiment_hash: str, result: RunResult) -> dict:
    """The ``run`` line of one finished run."""
    return {"type": "run", "key": key, "hash": experiment_hash, "version": package_version(),
            "run": result.to_dict()}


def _json_kinds(hint) -> tuple[type, ...]:
    """The Python types of the JSON values an annotation accepts (``float | None``: int,
    float, None — a float may be written as an int; ``list[str]``: list)."""
    options = typing.get_args(hint) if isinstance(hint, types.UnionType) or typing.get_origin(hint) is typing.Union \
        else (hint,)
    kinds: list[type] = []
    for option in options:
        kinds += [int, float] if option is float else [typing.get_origin(option) or option]
    return tuple(kinds)


#: The JSON value types each field of a run accepts, from its type annotation.
_RUN_KINDS = {name: _json_kinds(hint) for name, hint in typing.get_type_hints(BenchRun).items()}


def _run(fields: dict) -> BenchRun:
    """The run of a ``run`` record's fields; ValueError for a field whose value is not of
    its annotated type (a ``time`` that is a string, a ``cpu_time`` that is ``true``), so a
    report never meets one."""
    values = {}
    for f in dataclasses.fields(BenchRun):
        if f.name not in fields:
            continue
        value, kinds = fields[f.name], _RUN_KINDS[f.name]
        if isinstance(value, bool) and bool not in kinds or not isinstance(value, kinds):
            raise ValueError(f"its {f.name} is {json.dumps(value)[:40]}, not {f.type}")
        values[f.name] = value
    return BenchRun(**values)


class ResultsWriter:
    """Appends records to a results file, one durable line each (flush + fsync)."""

    def __init__(self, path: Path, fresh: bool = False) -> None:
        self.path = Path(path)
        try:
            if not fresh and self.path.is_file():
                _cut_torn_tail(self.path)
            self._file = open(self.path, "w" if fresh else "a", encoding="utf-8")
        except OSError as exc:
            raise CannotWrite(f"{self.path}: cannot write the results file: {exc.strerror or exc}") from None

    def write(self, record: dict) -> None:
        self._file.write(json.dumps(record, separators=(",", ":"), ensure_ascii=False) + "\n")
        self._file.flush()
        os.fsync(self._file.fileno())

    def close(self) -> None:
        self._file.close()

    def __enter__(self) -> "ResultsWriter":
        return self

    def __exit__(self, *exc) -> None:
        self.close()


def _cut_torn_tail(path: Path) -> None:
    """Drop a last line that has no newline (a write cut short), so appends start clean."""
    with open(path, "rb+") as f:
        data = f.read()
        if data and not data.endswith(b"\n"):
            f.truncate(data.rfind(b"\n") + 1)


@dataclass
class Results:
    """What a results file holds: the latest sitting's plan and settings, each
    experiment's latest description, and every run by key (the first line of a key wins)."""

    planned: list[str] = field(default_factory=list)
    settings: dict = field(default_factory=dict)
    experiments: dict[str, tuple[str, Experiment]] = field(default_factory=dict)  #: name → (hash, experiment)
    runs: dict[str, dict] = field(default_factory=dict)  #: key → run line
    parsed: dict[str, BenchRun] = field(default_factory=dict)  #: key → the run of that line
    versions: set[str] = field(default_factory=set)

    @property
    def complete(self) -> bool:
        """Every run of the latest sitting's plan is in the file."""
        return all(k in self.runs for k in self.planned)

    def missing(self) -> int:
        return sum(1 for k in self.planned if k not in self.runs)

    def ordered(self) -> tuple[list[Experiment], list[BenchRun]]:
        """The experiments and the runs of their current hashes, in the planned order
        (runs outside the plan follow, in file order)."""
        current = {h for h, _ in self.experiments.values()}
        order = {k: i for i, k in enumerate(self.planned)}
        lines = sorted((line for line in self.runs.values() if line["hash"] in current),
                       key=lambda line: order.get(line["key"], len(order)))
        return [e for _, e in self.experiments.values()], [self.parsed[line["key"]] for line in lines]


def read_results(path: str | os.PathLike) -> Results:
    """Parse a results file line by line; InputError for an unreadable file, a line longer
    than :data:`MAX_LINE` or a damaged line that is not the last (a torn last line is ignored)."""
    path = Path(path)
    out = Results()
    try:
        with path.open(encoding="utf-8", newline="\n") as lines:
            for number, line in enumerate(iter(lambda: lines.readline(MAX_LINE + 1), ""), 1):
                if len(line) > MAX_LINE:  # read no further: memory stays bounded
                    raise InputError(f"{path}:{number}: a line of more than {MAX_LINE} characters "
                                     "(the limit on a results record)")
                _read_line(out, path, number, line)
    except FileNotFoundError:
        raise InputError(f"{path}: no such results file") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise InputError(f"{path}: cannot read the results file: {exc}") from None
    return out


def _read_line(out: Results, path: Path, number: int, line: str) -> None:
    """Add the record on line ``number`` to ``out``; a line without its newline is the
    last, torn by a crash mid-write, and ignored when it does not parse."""
    if not line.strip():
        return
    try:
        record = parse_json(line)
        kind = record["type"]
    except (ValueError, KeyError, TypeError):
        if not line.endswith("\n"):
            return
        raise InputError(f"{path}:{number}: not a results record (expected a JSON object with a type)") from None
    try:
        _add(out, kind, record)
    except (KeyError, TypeError, ValueError, AttributeError, IndexError) as exc:  # a field of another shape
        raise InputError(f"{path}:{number}: a damaged {kind} record ({type(exc).__name__}: {exc})") from None


def _add(out: Results, kind: str, record: dict) -> None:
    if kind == "bench":
        if record["format"] != FORMAT:
            raise ValueError(f"format {record['format']!r}, expected {FORMAT!r}")
        out.planned, out.settings = list(record["planned"]), dict(record.get("settings") or {})
    elif kind == "experiment":
        experiment = _experiment(record["experiment"])
        out.experiments.pop(experiment.name, None)  # re-inserted last: table order follows the latest sitting
        out.experiments[experiment.name] = (record["hash"], experiment)
    elif kind == "run":
        run = _run(record["run"])  # the fields checked now, not at report time
        if record["key"] not in out.runs:
            out.runs[record["key"]], out.parsed[record["key"]] = record, run
        out.versions.add(record["version"])
    else:
        raise ValueError(f"unknown record type {kind!r}")


def bench_record(planned: list[str], settings: dict) -> dict:
    """The ``bench`` line of a sitting."""
    return {"type": "bench", "format": FORMAT, "version": package_version(), "settings": settings,
            "planned": planned}
