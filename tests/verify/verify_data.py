"""Paths the verify tests share (importable by the tests; conftest names clash across folders)."""

from stratgraph_cli import resources

POUR_IN = resources.strategies_dir() / "pour_in.sg"
DEMOS = resources.scenes_dir().parent / "demos"
KITCHEN = resources.scenes_dir() / "kitchen_pour.yaml"
