"""The options every command spells the same way (docs/cli.md, "Conventions").

``-r/--robot``, ``-s/--scene``, ``-n/--name`` (a strategy's name), ``-o/--output`` (a
file written), ``--format`` (text, json or github), ``--seed``, ``--timeout``,
``-q/--quiet`` and ``-v/--verbose`` are made here, so that a command cannot spell
one differently. Old spellings stay for one release as hidden options: :func:`deprecated`
warns on stderr and hands their value to the new option.
"""

from __future__ import annotations

from collections.abc import Callable
from enum import Enum
from pathlib import Path
from typing import TYPE_CHECKING

import typer

from stratgraph_cli.errors import InputError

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
    written atomically to ``output`` by :meth:`close`, with ``wrote FILE`` on stderr."""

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
        from stratgraph_cli.cli.progress import say
        from stratgraph_cli.formats import write_atomic

        text = "\n".join(self._lines)
        write_atomic(self.output, text if text.endswith("\n") else text + "\n")
        say(f"wrote {self.output}")


def emit(text: str, output: Path | None) -> None:
    """A report on stdout, or written atomically to ``output`` (``wrote FILE`` on stderr)."""
    report = Report(output)
    report.line(text)
    report.close()


def rich_report(output: Path | None, draw: Callable[["Console"], None], width: int = 160) -> None:
    """Tables drawn by ``draw(console)``: on stdout (``width`` columns when stdout is not a
    terminal, so names stay on one line), or as plain text into ``output``."""
    import io

    from rich.console import Console

    if output is None:
        console = Console()
        draw(console if console.is_terminal else Console(width=width))
        return
    text = io.StringIO()
    draw(Console(file=text, width=width))
    emit(text.getvalue(), output)
