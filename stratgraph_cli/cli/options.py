"""The options every command spells the same way (docs/cli.md, "Conventions").

``-r/--robot``, ``-s/--scene``, ``-n/--name`` (a strategy's name), ``-o/--output`` (a
file written; ``-o -`` is stdout: :func:`write_output`, :func:`staged_output`), ``--format`` (text, json or github), ``--seed``, ``--timeout``,
``-q/--quiet`` and ``-v/--verbose`` are made here, so that a command cannot spell
one differently. Old spellings stay for one release as hidden options: :func:`deprecated`
warns on stderr and hands their value to the new option.
"""

from __future__ import annotations

import os
import sys
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from enum import Enum
from pathlib import Path
from typing import TYPE_CHECKING

import typer

from stratgraph_cli.errors import InputError, StratgraphError

if TYPE_CHECKING:
    from rich.console import Console


#: The bench's bounds, as ``stratgraph_cli.bench.experiment`` has them (the CLI may not import
#: it at start-up; tests/bench/test_bench_limits.py asserts they agree): runs per experiment
#: and planner, problems ``--generate`` draws, and runs a sitting plans in all.
MAX_RUNS = 10_000
MAX_COUNT = 10_000
MAX_PLANNED_RUNS = 200_000


class Format(str, Enum):
    """Every report format: ``text`` for people, ``json`` for programs, ``github`` annotations."""

    text = "text"
    json = "json"
    github = "github"


class TextOrJson(str, Enum):
    """The formats of a command whose report has no place in a file to annotate."""

    text = "text"
    json = "json"


class TextOrGithub(str, Enum):
    """The formats of ``ci`` (a log for people or annotations for GitHub)."""

    text = "text"
    github = "github"


def robot_option(help: str) -> typer.models.OptionInfo:
    return typer.Option(None, "-r", "--robot", metavar="NAME|PATH", help=help)


def scene_option(help: str) -> typer.models.OptionInfo:
    return typer.Option(None, "-s", "--scene", metavar="FILE", help=help)


def name_option(help: str) -> typer.models.OptionInfo:
    return typer.Option(None, "-n", "--name", metavar="NAME", help=help)


def output_option(help: str, required: bool = False) -> typer.models.OptionInfo:
    return typer.Option(... if required else None, "-o", "--output", metavar="FILE", help=help)


#: The ``-o`` value that means standard output, as in every Unix tool. A file named ``-``
#: is ``-o $PWD/-`` (``./-`` reaches the command as ``-``).
STDOUT = "-"


def is_stdout(path: str | os.PathLike | None) -> bool:
    """Does the output ``path`` mean standard output (``-o -``)?"""
    return path is not None and os.fspath(path) == STDOUT


def refuse_stdout(path: str | os.PathLike | None, option: str, why: str) -> None:
    """InputError (exit 2) ``OPTION -: WHY; give a file`` when ``path`` is ``-``."""
    if is_stdout(path):
        raise InputError(f"{option} -: {why}; give a file")


def write_output(path: str | os.PathLike, data: str | bytes) -> None:
    """``data`` written atomically to ``path``, or for ``-`` as bytes to stdout, flushed
    (``sys.stdout.buffer`` when there is one: binary-safe, whatever stdout's encoding)."""
    if not is_stdout(path):
        from stratgraph_cli.formats import write_atomic

        write_atomic(path, data)
        return
    payload = data.encode("utf-8") if isinstance(data, str) else data
    sys.stdout.flush()  # anything already written in text goes first
    buffer = getattr(sys.stdout, "buffer", None)
    if buffer is None:
        sys.stdout.write(payload.decode("utf-8", "replace"))
        sys.stdout.flush()
    else:
        buffer.write(payload)
        buffer.flush()


@contextmanager
def staged_output(path: str | os.PathLike, suffix: str) -> Iterator[Path]:
    """The file a writer that takes a path (and may choose its format by the suffix) writes
    ``path``'s content to: ``path`` itself, or for ``-`` a temporary ``stdout{suffix}`` whose
    bytes go to stdout when the block ends without an exception (nothing when it fails)."""
    if not is_stdout(path):
        yield Path(path)
        return
    import tempfile

    with tempfile.TemporaryDirectory(prefix="stratgraph-stdout-") as folder:
        staged = Path(folder) / f"stdout{suffix}"
        try:
            yield staged
        except StratgraphError as exc:  # its message names the output as the user gave it
            if exc.args and isinstance(exc.args[0], str):
                exc.args = (exc.args[0].replace(str(staged), "-o -"), *exc.args[1:])
            raise
        write_output(STDOUT, staged.read_bytes())


def wrote(path: str | os.PathLike) -> None:
    """``wrote PATH`` on stderr (nothing with ``-q``, nor for stdout: the output is there)."""
    if not is_stdout(path):
        from stratgraph_cli.cli.progress import say

        say(f"wrote {path}")


def format_option(help: str = "text, json or github; default: json when -o names a .json file, else text."
                  ) -> typer.models.OptionInfo:
    return typer.Option(None, "--format", help=help)


def seed_option(help: str) -> typer.models.OptionInfo:
    """--seed: a non-negative integer (numpy's generators take no negative seed)."""
    return typer.Option(0, "--seed", min=0, help=help)


def timeout_option(default: float | None, help: str) -> typer.models.OptionInfo:
    return typer.Option(default, "--timeout", metavar="SECONDS", help=help)


def quiet_option() -> typer.models.OptionInfo:
    return typer.Option(False, "-q", "--quiet", help="Print no progress or notes on stderr (warnings and errors still).")


def verbose_option(help: str) -> typer.models.OptionInfo:
    return typer.Option(False, "-v", "--verbose", help=help)


def hidden_option(*names: str, flag: bool = False) -> typer.models.OptionInfo:
    """An old spelling kept for one release, left out of ``--help`` and docs/cli.md."""
    return typer.Option(False if flag else None, *names, hidden=True)


def deprecated(new_value, old_value, old: str, new: str, *, unset=None):
    """The value of an option given as ``new_value`` or by its old spelling ``old_value``.

    Using ``old`` prints ``warning: OLD is deprecated, use NEW`` on stderr; giving both
    different values is an InputError. ``unset`` is the value of an option not given.
    """
    if old_value is None or old_value is False:
        return new_value
    typer.echo(f"warning: {old} is deprecated, use {new}", err=True)
    if new_value != unset and new_value != old_value:
        raise InputError(f"{old} and {new} are both given, with different values: give only {new}")
    return old_value


def report_format(chosen: Enum | None, output: Path | None, json_flag: bool = False,
                  default: str = "text") -> str:
    """The report format: ``--format``, else the old ``--json`` flag (with its warning), else
    json when ``-o`` names a ``.json`` file, else ``default``."""
    if json_flag:
        typer.echo("warning: --json is deprecated, use --format json", err=True)
        if chosen is not None and chosen.value != "json":
            raise InputError(f"--json and --format {chosen.value} say different things: give only --format")
        return "json"
    if chosen is not None:
        return chosen.value
    if output is not None and output.suffix.lower() == ".json":
        return "json"
    return default


class Report:
    """A command's report: each line on stdout as it comes, or (``output`` given) kept and
    written atomically to ``output`` by :meth:`close`, with ``wrote FILE`` on stderr
    (``-o -``: the same bytes on stdout, at the end)."""

    def __init__(self, output: Path | None) -> None:
        self.output = output
        self._lines: list[str] = []

    def line(self, text: str) -> None:
        if self.output is None:
            typer.echo(text)
        else:
            self._lines.append(text)

    def close(self) -> None:
        if self.output is None:
            return
        text = "\n".join(self._lines)
        write_output(self.output, text if text.endswith("\n") else text + "\n")
        wrote(self.output)


def emit(text: str, output: Path | None) -> None:
    """A report on stdout, or written atomically to ``output`` (``wrote FILE`` on stderr; ``-``: stdout)."""
    report = Report(output)
    report.line(text)
    report.close()


def rich_report(output: Path | None, draw: Callable[["Console"], None], width: int = 160,
                err: bool = False) -> None:
    """Tables drawn by ``draw(console)``: on stdout (stderr with ``err``; ``width`` columns
    when it is not a terminal, so names stay on one line), or as plain text into ``output``
    (``-``: that text on stdout)."""
    import io

    from rich.console import Console

    if output is None:
        console = Console(stderr=err)
        draw(console if console.is_terminal else Console(stderr=err, width=width))
        return
    text = io.StringIO()
    draw(Console(file=text, width=width))
    emit(text.getvalue(), output)
