"""The demonstration generator is deterministic: it reproduces the shipped files byte for byte."""

from __future__ import annotations

from pathlib import Path

from learning_data import DEMOS


def test_make_demos_reproduces_the_shipped_demonstrations(tmp_path: Path, make_demos) -> None:
    make_demos.main(["--out", str(tmp_path)])
    shipped = sorted(p.name for p in DEMOS.glob("*.mcap"))
    assert shipped == sorted(p.name for p in tmp_path.glob("*.mcap"))
    for name in shipped:
        assert (tmp_path / name).read_bytes() == (DEMOS / name).read_bytes(), name


def test_a_different_seed_gives_different_demonstrations(tmp_path: Path, make_demos) -> None:
    make_demos.main(["--out", str(tmp_path), "--seed", "8"])
    assert (tmp_path / "pour_in_1.mcap").read_bytes() != (DEMOS / "pour_in_1.mcap").read_bytes()
