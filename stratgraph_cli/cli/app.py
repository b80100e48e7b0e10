"""The typer application and the mapping of errors to exit codes.

Exit codes: 0 success; 1 the job failed (errors found, no plan found, inconsistent);
2 bad usage or unreadable input. No traceback reaches the user: every
:class:`~stratgraph_cli.errors.StratgraphError` becomes one line on stderr.
"""

from __future__ import annotations

import sys

import typer
from typer.core import TyperGroup

from stratgraph_cli.errors import InputError, JobFailed, StratgraphError

EXIT_OK = 0
EXIT_FAILED = 1
EXIT_USAGE = 2


def fail(message: str, code: int) -> "typer.Exit":
    """Print ``stratgraph: error: message`` on stderr and return an Exit to raise."""
    typer.echo(f"stratgraph: error: {message}", err=True)
    return typer.Exit(code)


class StratgraphGroup(TyperGroup):
    """Top-level command group that turns stratgraph errors into exit codes."""

    def invoke(self, ctx: typer.Context):
        from stratgraph_cli.cli.progress import set_verbosity

        set_verbosity()  # -q and -v are the running command's, never a previous one's
        try:
            return super().invoke(ctx)
        except InputError as exc:
            raise fail(str(exc), EXIT_USAGE) from None
        except JobFailed as exc:
            raise fail(str(exc), EXIT_FAILED) from None
        except StratgraphError as exc:
            raise fail(str(exc), EXIT_FAILED) from None
        except KeyboardInterrupt:
            typer.echo("stratgraph: interrupted", err=True)
            raise typer.Exit(130) from None
        except BrokenPipeError:
            sys.stderr.close()
            raise typer.Exit(EXIT_FAILED) from None


app = typer.Typer(
    cls=StratgraphGroup,
    name="stratgraph",
    help="Manipulation strategies as strategy graphs: check, plan, learn, render, verify.",
    no_args_is_help=True,
    pretty_exceptions_enable=False,
    add_completion=False,
    rich_markup_mode=None,
)


@app.callback()
def _root() -> None:
    """Manipulation strategies as strategy graphs: check, plan, learn, render, verify."""
