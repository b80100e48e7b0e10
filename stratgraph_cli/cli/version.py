"""``stratgraph version``: print the installed version."""

from __future__ import annotations

import typer

from stratgraph_cli import __version__
from stratgraph_cli.cli.app import app


@app.command()
def version() -> None:
    """Print the stratgraph version."""
    typer.echo(__version__)
