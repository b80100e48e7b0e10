"""Entry point of the ``stratgraph`` command: imports every command module, runs the app."""

from __future__ import annotations

from stratgraph_cli.cli.app import app

# Command modules register themselves on ``app`` when imported (one module per command).
# Keep this list in the order commands should appear in ``stratgraph --help``.
COMMAND_MODULES: list[str] = [
    "version",
    "check", "fmt", "lower",
    "robot",
    "scene",
    "view",
    "render",
    "linearise",
    "plan",
    "learn",
    "verify",
    "export",
    "tcsp",
    "bench",
]


def _load_commands() -> None:
    import importlib

    for name in COMMAND_MODULES:
        importlib.import_module(f"stratgraph_cli.cli.{name}")


_load_commands()


def main() -> None:
    """Run the stratgraph command line."""
    app()


if __name__ == "__main__":
    main()
