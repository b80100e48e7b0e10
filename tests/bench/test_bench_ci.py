"""`stratgraph ci MANIFEST`: a library's strategies are checked, then planned on the manifest's robots and scenes."""

from __future__ import annotations

from pathlib import Path

import pytest

from stratgraph_cli.bench.manifest import load_manifest
from stratgraph_cli.errors import InputError

from bench_data import run

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "ci" / "library.yaml"

REACH = """\
# A reach of the Panda's hand to a point {x} mm in front of it.
strategy Reach() {{
    start s
    target t {{
        H1.r in Sphere(r0 = 0 mm, r1 = 20 mm) at world * Pose(xyz = [{x} mm, 0 mm, 400 mm], rpy = [0 deg, 0 deg, 0 deg])
    }}
    s -> t [0 s, 5 s]
}}
"""


def _manifest(tmp_path: Path, x_mm: int) -> Path:
    (tmp_path / "reach.sg").write_text(REACH.format(x=x_mm))
    path = tmp_path / "ci.yaml"
    path.write_text("timeout: 2\nplan:\n  - {strategy: reach.sg, robots: [panda], scenes: [panda_constrained.yaml]}\n")
    return path


def test_the_example_manifest_names_checks_that_exist():
    checks, runs = load_manifest(EXAMPLE)
    assert runs == 1 and len(checks) == 3
    assert all(c.strategy_file.is_file() and c.scene.is_file() for c in checks)
    assert {c.name for c in checks} >= {"PandaBox@panda/panda_constrained", "D2_1@kuka-schunk/d2_table"}


def test_a_plannable_strategy_passes(tmp_path):
    result = run("ci", _manifest(tmp_path, 450))
    assert result.exit_code == 0, result.output
    assert "ok    Reach@panda/panda_constrained" in result.output


def test_an_unplannable_strategy_is_a_github_error_on_its_declaration_line(tmp_path):
    manifest = _manifest(tmp_path, 3000)  # 3 m away: out of the Panda's reach
    result = run("ci", manifest, "--format", "github")
    assert result.exit_code == 1
    (annotation,) = [line for line in result.output.splitlines() if line.startswith("::error")]
    assert f"file={tmp_path / 'reach.sg'},line=2," in annotation
    assert "Reach@panda/panda_constrained: 1 of 1 run(s) failed; seed 0:" in annotation


def test_a_strategy_that_does_not_compile_is_reported_and_not_planned(tmp_path):
    manifest = _manifest(tmp_path, 450)
    (tmp_path / "reach.sg").write_text(REACH.format(x=450).replace("start s", "start s s2"))
    result = run("ci", manifest, "--format", "github")
    assert result.exit_code == 1 and "::error file=" in result.output
    assert "[0/" not in result.output and "[1/1]" not in result.output  # nothing was planned


@pytest.mark.parametrize("text, message", [
    ("plan: []\n", "`plan` must be a non-empty list"),
    ("plan:\n  - {strategy: nowhere.sg, robots: [panda], scenes: [panda_constrained.yaml]}\n", "no file 'nowhere.sg'"),
    ("plan:\n  - {strategy: d2_bypass.sg, robots: [panda]}\n", "scenes must be a non-empty list"),
    ("timeout: 0\nplan: []\n", "`timeout` must be a positive number"),
    ("plans: []\n", "`plan:` list"),
])
def test_bad_manifests_are_one_line_input_errors(tmp_path, text, message):
    path = tmp_path / "ci.yaml"
    path.write_text(text)
    with pytest.raises(InputError, match=message):
        load_manifest(path)
    result = run("ci", path)
    assert result.exit_code == 2 and message.replace("\\", "") in result.output and "Traceback" not in result.output


#: The Panda's hand rising from m with a least speed (two pieces), shared with the planner's gate test.
FLOOR = Path(__file__).resolve().parents[1] / "data" / "rising_from_m.sg"


def test_ci_plans_as_plan_does_with_verify_gating_every_found_path(tmp_path):
    from stratgraph_cli.bench.runs import run_job
    from stratgraph_cli.planning.protocol import Job
    from stratgraph_cli.resources import scenes_dir

    (tmp_path / "floor.sg").write_text(FLOOR.read_text())
    scene = str(scenes_dir() / "panda_constrained.yaml")
    # with seed 8 the bench's planner, with its own checks only, returns a path the judge refutes
    ungated = run_job(Job("floor", "tdcsp-rrt", 8, 3.0, str(tmp_path / "floor.sg"), None, "panda", scene))
    assert ungated.solved and ungated.verified is False and ungated.reason.startswith("judge: unplaced t"), ungated
    manifest = tmp_path / "ci.yaml"
    manifest.write_text("timeout: 3\nruns: 9\nplan:\n  - {strategy: floor.sg, robots: [panda], scenes: [panda_constrained.yaml]}\n")
    result = run("ci", manifest)
    # ci's planner has verify as its gate: a path it refutes is not returned for the judge
    assert "judge:" not in result.output, result.output
    assert result.exit_code == 0 or "verify: unplaced t" in result.output, result.output
