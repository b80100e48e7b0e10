"""Progress on stderr: rich's live display on a terminal, plain unwrapped lines elsewhere.

When stderr is not a terminal (a pipe, a CI log), a progress line is written as it is
(no wrapping at 80 columns, no control characters): the first update at once, then at
most one every :data:`PLAIN_EVERY` seconds for a running status (every :data:`VERBOSE_EVERY`
seconds with ``-v``). ``-q`` silences progress and notes, never warnings or errors.
"""

from __future__ import annotations

import sys
import time
from dataclasses import dataclass

import typer

#: Seconds between two plain status lines of one running job.
PLAIN_EVERY = 5.0
#: The same with ``-v/--verbose``.
VERBOSE_EVERY = 1.0


@dataclass
class Verbosity:
    """What the running command was asked to say: ``-q`` (nothing but warnings and
    errors) or ``-v`` (more detail); reset before every command (cli/app.py)."""

    quiet: bool = False
    verbose: bool = False


VERBOSITY = Verbosity()


def set_verbosity(quiet: bool = False, verbose: bool = False) -> None:
    """Set the running command's ``-q``/``-v`` (cli/app.py resets both before each command)."""
    VERBOSITY.quiet, VERBOSITY.verbose = quiet, verbose and not quiet


def on_terminal() -> bool:
    """Is stderr a terminal (rich progress) rather than a pipe or file (plain lines)?"""
    return sys.stderr.isatty()


def say(line: str) -> None:
    """One plain note on stderr, unwrapped (nothing with ``-q``)."""
    if not VERBOSITY.quiet:
        typer.echo(line, err=True)


def detail(line: str) -> None:
    """A note shown only with ``-v/--verbose``."""
    if VERBOSITY.verbose:
        typer.echo(line, err=True)


def warn(line: str) -> None:
    """``warning: line`` on stderr, shown with ``-q`` too."""
    typer.echo(f"warning: {line}", err=True)


class Status:
    """The current state of a long job: ``with Status("planning X") as status: status.update(...)``."""

    def __init__(self, text: str) -> None:
        self.text = text
        self._live = None
        self._last = float("-inf")

    def __enter__(self) -> "Status":
        if VERBOSITY.quiet:
            return self
        if on_terminal():
            from rich.console import Console

            self._live = Console(stderr=True).status(self.text)
            self._live.__enter__()
        return self

    def update(self, text: str) -> None:
        """Show ``text`` (on a terminal at once; elsewhere if PLAIN_EVERY s have passed)."""
        if VERBOSITY.quiet:
            return
        if self._live is not None:
            self._live.update(text)
            return
        now = time.monotonic()
        if now - self._last >= (VERBOSE_EVERY if VERBOSITY.verbose else PLAIN_EVERY):
            self._last = now
            say(text)

    def __exit__(self, *exc) -> None:
        if self._live is not None:
            self._live.__exit__(*exc)
