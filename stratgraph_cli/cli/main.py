"""The application with every command registered (for tests and Python callers).

``from stratgraph_cli.cli.main import app`` gives the full ``stratgraph`` command
group; the console command itself starts through :func:`stratgraph_cli.cli.commands.run`,
which imports only the command it runs.
"""

from __future__ import annotations

from stratgraph_cli.cli.app import app
from stratgraph_cli.cli.commands import load_commands, run

load_commands()

__all__ = ["app", "main"]


def main() -> None:
    """Run the stratgraph command line with every command loaded."""
    app()


if __name__ == "__main__":
    run()
