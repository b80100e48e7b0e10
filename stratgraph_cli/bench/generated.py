"""The experiment kind ``generated``: problems of :mod:`stratgraph_cli.bench.generate`
written once into a folder beside the experiment file and loaded back from there, each an
experiment of kind ``peer``."""

from __future__ import annotations

import json
from pathlib import Path

from stratgraph_cli.bench.families import FAMILIES
from stratgraph_cli.bench.generate import TIME_LIMIT, Problem, generate_problem
from stratgraph_cli.errors import InputError
from stratgraph_cli.files import parse_json, read_text, write_atomic


def load_problem(folder: Path) -> Problem:
    """A generated problem back from its folder (``problem.json``)."""
    path = Path(folder) / "problem.json"
    try:
        data = parse_json(read_text(path))
        witness = data.get("witness", {})
        return Problem(data["family"], int(data["seed"]), data["robot"], data["strategy"], Path(folder),
                       tuple(data["joints"]), tuple(tuple(c) for c in data["configurations"]),
                       tuple(witness.get("times", ())), tuple(tuple(c) for c in witness.get("configurations", ())),
                       tuple(witness.get("nodes", ())))
    except json.JSONDecodeError as exc:
        raise InputError(f"{path}:{exc.lineno}:{exc.colno}: not valid JSON: {exc.msg} (delete the folder to "
                         "generate the problem again)") from None
    except (KeyError, IndexError, TypeError, ValueError, AttributeError) as exc:
        why = f"no field `{exc.args[0]}`" if isinstance(exc, KeyError) else f"{type(exc).__name__}: {exc}"
        raise InputError(f"{path}: not a generated problem ({why}; delete the folder to generate the problem "
                         "again)") from None


#: Fields of an experiment file of kind ``generated``.
GENERATED_FIELDS = {"name", "title", "kind", "family", "count", "seed", "timeout"}


def generated_experiments(path: Path, data: dict) -> list[Path]:
    """The experiment files of an experiment of kind ``generated``::

        name: families
        kind: generated
        family: all        # cone | slab | box | cone-slab | two-arc | all
        count: 20
        seed: 1000
        timeout: 10        # s per run (default 10)

    Its problems are generated (once) into the folder ``<name>/`` beside ``path``; each
    is an experiment of kind ``peer`` (one run, TDCSP-RRT; ``--peer ompl`` adds OMPL).
    InputError naming the file and the field for a bad one."""
    unknown = sorted(set(data) - GENERATED_FIELDS)
    if unknown:
        raise InputError(f"{path}: unknown field `{unknown[0]}` (expected {', '.join(sorted(GENERATED_FIELDS))})")
    family, count, seed = data.get("family", "all"), data.get("count"), data.get("seed", 0)
    timeout = data.get("timeout", TIME_LIMIT)
    name = data.get("name")
    if not isinstance(name, str) or not name.replace("-", "").replace("_", "").isalnum():
        raise InputError(f"{path}: `name` must be a word (letters, digits, - _), got {name!r}")
    if family not in (*FAMILIES, "all"):
        raise InputError(f"{path}: `family` must be one of {', '.join(FAMILIES)}, all; got {family!r}")
    for key, value in (("count", count), ("seed", seed)):
        if isinstance(value, bool) or not isinstance(value, int) or value < (1 if key == "count" else 0):
            raise InputError(f"{path}: `{key}` must be a {'positive' if key == 'count' else 'non-negative'} "
                             f"integer, got {value!r}")
    if isinstance(timeout, bool) or not isinstance(timeout, (int, float)) or not 0 < timeout < 1e6:
        raise InputError(f"{path}: `timeout` must be a positive number of seconds, got {timeout!r}")
    folder = Path(path).parent / name
    families = FAMILIES if family == "all" else (family,)
    out = []
    try:
        for k in range(count):
            problem_folder = folder / f"{families[k % len(families)]}-{seed + k}"
            problem = (load_problem(problem_folder) if (problem_folder / "problem.json").is_file()
                       else generate_problem(families[k % len(families)], seed + k, folder))
            text = problem.experiment_file.read_text()
            wanted = text.replace(f"timeout: {TIME_LIMIT:g}\n", f"timeout: {timeout:g}\n")
            if wanted != text:
                write_atomic(problem.experiment_file, wanted)
            out.append(problem.experiment_file)
    except OSError as exc:
        raise InputError(f"{folder}: cannot write the generated problems there ({exc.strerror or exc})") from None
    return out
