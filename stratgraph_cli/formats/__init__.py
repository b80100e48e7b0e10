"""Formats: trajectory and recording readers and writers (JSON, CSV, MCAP, HTML)."""

from stratgraph_cli.files import write_atomic  # every output is written through it (replaced whole or not at all)

__all__ = ["write_atomic"]
