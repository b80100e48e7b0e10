"""Names of the shipped demonstrations the learning tests use (importable by the tests)."""

from pathlib import Path

DEMOS = Path(__file__).resolve().parents[2] / "examples" / "demos"
LEARNING = ("pour_in_1", "pour_in_2", "pour_in_3")
HELD_OUT = "pour_in_4"
OTHER_TASK = "place_1"
