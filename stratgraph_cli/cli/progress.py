"""Progress on stderr: rich's live display on a terminal, plain unwrapped lines elsewhere.

When stderr is not a terminal (a pipe, a CI log), a progress line is written as it is
(no wrapping at 80 columns, no control characters): the latest status once the job has
run :data:`PLAIN_AFTER` seconds (a job done or failed sooner prints only its result, so
an error stays one line), then at most one every :data:`PLAIN_EVERY` seconds (every
:data:`VERBOSE_EVERY` seconds with ``-v``). ``-q`` silences progress and notes, never
warnings or errors.
"""

from __future__ import annotations

import sys
import threading
import time
from dataclasses import dataclass

import typer

#: Seconds a job runs before its first plain status line (0: at its first update).
PLAIN_AFTER = 1.0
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


def bench_progress_options() -> dict:
    """Keywords of the bench's progress display for the running command: with ``-q``, no
    display and no lines."""
    return {"terminal": False, "echo": lambda line: None} if VERBOSITY.quiet else {}


class Status:
    """The current state of a long job: ``with Status("planning X") as status: status.update(...)``."""

    def __init__(self, text: str) -> None:
        self.text = text
        self._live = None
        self._last = float("-inf")
        self._started = 0.0
        self._timer: threading.Timer | None = None
        self._lock = threading.Lock()

    def __enter__(self) -> "Status":
        if VERBOSITY.quiet:
            return self
        if on_terminal():
            from rich.console import Console

            self._live = Console(stderr=True).status(self.text)
            self._live.__enter__()
        else:
            self._started = time.monotonic()
            if PLAIN_AFTER > 0:  # the latest text, once the job has run PLAIN_AFTER s
                self._timer = threading.Timer(PLAIN_AFTER, self._first_line)
                self._timer.daemon = True
                self._timer.start()
        return self

    def _first_line(self) -> None:
        with self._lock:
            if self._timer is not None and self._last == float("-inf"):
                self._last = time.monotonic()
                say(self.text)

    def update(self, text: str) -> None:
        """Show ``text`` (on a terminal at once; elsewhere as the module docstring says)."""
        if VERBOSITY.quiet:
            return
        if self._live is not None:
            self._live.update(text)
            return
        with self._lock:
            self.text = text
            now = time.monotonic()
            if now - self._started < PLAIN_AFTER:
                return  # the timer shows it if the job is still running then
            if now - self._last >= (VERBOSE_EVERY if VERBOSITY.verbose else PLAIN_EVERY):
                self._last = now
                say(text)

    def __exit__(self, *exc) -> None:
        with self._lock:
            if self._timer is not None:
                self._timer.cancel()
                self._timer = None
        if self._live is not None:
            self._live.__exit__(*exc)
