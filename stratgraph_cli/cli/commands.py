"""The list of command modules, and the launcher that imports only the one it runs.

Each command lives in ``stratgraph_cli/cli/<name>.py`` and registers itself on the
typer ``app`` when imported; the module is named like the command. Importing every
part (pinocchio, scipy, …) costs more than a ``stratgraph check`` of a library, so
:func:`run` imports just the module of the command on the command line, and all of
them only when it needs the full list (``--help``, an unknown command).
"""

from __future__ import annotations

import importlib
import sys
from collections.abc import Iterable, Sequence

#: Command modules in the order commands appear in ``stratgraph --help``.
COMMAND_MODULES: list[str] = [
    "check", "fmt", "lower", "render", "linearise", "tcsp",
    "robot", "scene", "view",
    "plan", "verify", "export", "simulate",
    "learn",
    "bench", "ci",
    "lsp",
    "version",
]


def load_commands(names: Iterable[str] | None = None) -> None:
    """Import the command modules ``names`` (default: all), registering their commands."""
    for name in COMMAND_MODULES if names is None else names:
        importlib.import_module(f"stratgraph_cli.cli.{name}")


def invoked_command(argv: Sequence[str]) -> str | None:
    """The command module an argument vector invokes, or None if it names none of them."""
    for arg in argv:
        if arg.startswith("-"):
            continue  # a top-level option such as --help
        return arg if arg in COMMAND_MODULES else None
    return None


def run() -> None:
    """Entry point of the ``stratgraph`` command."""
    from stratgraph_cli.cli.app import app

    name = invoked_command(sys.argv[1:])
    load_commands(None if name is None else [name])
    app()
