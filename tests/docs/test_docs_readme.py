"""The README is a short front door whose commands work as written."""

from __future__ import annotations

import re

from doc_pages import ROOT, fenced_blocks, shell_commands

README = ROOT / "README.md"
PREREQUISITES = "sudo apt-get install -y python3-venv graphviz"
MAIN_JOB = ("python3 -m venv .venv && .venv/bin/pip install . && "
            ".venv/bin/stratgraph plan library/strategies/pour_in.sg --robot kuka-schunk && "
            ".venv/bin/stratgraph verify PourIn.traj.json library/strategies/pour_in.sg")
TESTS = "python3 -m venv .venv && .venv/bin/pip install -e '.[test]' && .venv/bin/python -m pytest"
LOCKED = ".venv/bin/pip install -r requirements.lock && .venv/bin/pip install --no-deps ."
WALK_THROUGH = "## Five minutes with stratgraph"
LINK = re.compile(r"\]\((?P<target>[^)\s]+)\)")


def _text() -> str:
    return README.read_text(encoding="utf-8")


def _walk_through(text: str) -> str:
    """The README's walk-through section, up to the next ``##`` heading."""
    section = text.split(WALK_THROUGH + "\n", 1)[1]
    return section.split("\n## ", 1)[0]


def test_readme_opens_with_the_prerequisites_the_main_job_and_the_tests_each_in_its_own_block():
    sh_blocks = [b.body.strip() for b in fenced_blocks(_text()) if b.language == "sh"]
    assert sh_blocks[:3] == [PREREQUISITES, MAIN_JOB, TESTS]


def test_readme_says_why_there_is_a_venv_and_how_to_install_the_locked_versions():
    text = _text()
    assert "PEP 668" in text.split(MAIN_JOB, 1)[0]
    assert LOCKED in text
    assert (ROOT / "requirements.lock").is_file()


def test_readme_is_a_front_door_under_300_lines():
    assert len(_text().splitlines()) < 300


def test_readme_walk_through_runs_in_an_empty_folder(page_runner):
    blocks = fenced_blocks(_walk_through(_text()))
    ran, folder = page_runner("README.md", blocks)
    verbs = [command.split()[1] for command in ran]
    for verb in ("check", "render", "plan", "verify", "export"):
        assert verb in verbs, f"the walk-through never runs stratgraph {verb}"
    assert any("--robot panda" in command for command in ran if command.startswith("stratgraph plan "))
    assert (folder / "over_glass.html").stat().st_size > 0


def test_readme_walk_through_runs_only_stratgraph_and_its_python_api():
    commands = [c for b in fenced_blocks(_walk_through(_text())) if b.language == "sh"
                for c in shell_commands(b.body)]
    assert commands and all(c.startswith(("stratgraph ", "python ")) for c in commands)


def test_every_relative_link_of_the_readme_points_at_a_file_of_the_repository():
    targets = [m["target"].split("#", 1)[0] for m in LINK.finditer(_text())]
    local = [t for t in targets if t and "://" not in t]
    assert local
    missing = [t for t in local if not (ROOT / t).exists()]
    assert not missing, missing
