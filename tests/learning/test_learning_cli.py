"""``stratgraph learn``: writes a checked strategy next to the input, clear errors, exit codes."""

from __future__ import annotations

import re
import shutil
from pathlib import Path

from typer.testing import CliRunner

import stratgraph_cli.cli.main  # noqa: F401  (registers every command on the app)
from stratgraph_cli.cli.app import app

from learning_data import DEMOS

runner = CliRunner()


def test_learn_writes_a_strategy_next_to_the_input_that_passes_check(tmp_path: Path) -> None:
    demo = tmp_path / "pour_in_1.mcap"
    shutil.copy(DEMOS / "pour_in_1.mcap", demo)
    result = runner.invoke(app, ["learn", str(demo), "--name", "PourLearned", "--explain"])
    assert result.exit_code == 0, result.output
    out = tmp_path / "pour_in_1.sg"
    text = out.read_text()
    assert "strategy PourLearned(bottle: Bottle, cup: Cup)" in text
    assert "bottle.opening.r in cup.opening" in text
    assert "learned strategy PourLearned" in result.stderr
    assert "node n1 at" in result.stderr and "candidates" in result.stderr  # --explain
    checked = runner.invoke(app, ["check", str(out)])
    assert checked.exit_code == 0, checked.output


def test_learn_from_several_demonstrations_with_options(tmp_path: Path) -> None:
    out = tmp_path / "learned.sg"
    mapping = tmp_path / "map.yaml"
    mapping.write_text('"/F1/wrench": "-"\n')
    result = runner.invoke(app, ["learn", str(DEMOS / "pour_in_1.mcap"), str(DEMOS / "pour_in_2.mcap"),
                                 "-o", str(out), "--map-file", str(mapping), "--map", "/G1/joint_states=-",
                                 "--margin", "1cm", "--angle-margin", "5deg", "--optimizer", "nelder-mead"])
    assert result.exit_code == 0, result.output
    text = out.read_text()
    assert "F1.f" not in text and "G1.theta" not in text
    assert "from 2 demonstration(s)" in result.stderr


def test_bad_input_exits_2_with_one_line(tmp_path: Path) -> None:
    missing = runner.invoke(app, ["learn", str(tmp_path / "none.mcap")])
    assert missing.exit_code == 2 and "none.mcap: no such file" in missing.stderr
    cut = tmp_path / "cut.mcap"
    cut.write_bytes((DEMOS / "place_1.mcap").read_bytes()[:5000])
    truncated = runner.invoke(app, ["learn", str(cut)])
    assert truncated.exit_code == 2 and "cut.mcap: truncated or corrupt MCAP" in truncated.stderr
    assert "Traceback" not in truncated.output
    bad = runner.invoke(app, ["learn", str(DEMOS / "place_1.mcap"), "--margin", "5deg"])
    assert bad.exit_code == 2 and "--margin '5deg'" in bad.stderr
    bad_name = runner.invoke(app, ["learn", str(DEMOS / "place_1.mcap"), "--name", "two words"])
    assert bad_name.exit_code == 2 and "--name" in bad_name.stderr
    bad_map = runner.invoke(app, ["learn", str(DEMOS / "place_1.mcap"), "--map", "nothing"])
    assert bad_map.exit_code == 2 and "TOPIC=OBJECT" in bad_map.stderr
    assert not list(tmp_path.glob("*.sg"))


def test_a_strategy_learned_from_demonstrations_plans_on_a_robot(tmp_path: Path) -> None:
    """End to end: learn from the three pour-ins, then plan the result for the panda (§VIII-A)."""
    import json

    learned = tmp_path / "pour.sg"
    demos = [str(DEMOS / f"pour_in_{i}.mcap") for i in (1, 2, 3)]
    # the panda has no wrist force sensor (F1) and no hand joints G1: learn neither
    result = runner.invoke(app, ["learn", *demos, "-o", str(learned), "--no-forces", "--no-joints"])
    assert result.exit_code == 0, result.output
    trajectory = tmp_path / "pour.traj.json"
    planned = runner.invoke(app, ["plan", str(learned), "--robot", "panda", "--seed", "0", "--timeout", "60",
                                  "-o", str(trajectory)])
    assert planned.exit_code == 0, planned.output
    data = json.loads(trajectory.read_text())
    times = data["node_times"]
    assert list(sorted(times, key=times.get)) == ["s", "n1", "n2", "n3", "n4", "t"]


def test_a_dimensioned_option_needs_its_unit_except_zero(tmp_path: Path) -> None:
    out = tmp_path / "o.sg"
    bare = runner.invoke(app, ["learn", str(DEMOS / "place_1.mcap"), "--margin", "5", "-o", str(out)])
    assert bare.exit_code == 2 and "--margin '5': give the length's unit" in bare.stderr and not out.exists()
    zero = runner.invoke(app, ["learn", str(DEMOS / "place_1.mcap"), "--margin", "0", "-o", str(out)])
    assert zero.exit_code == 0, zero.output


def test_an_unwritable_output_exits_2(tmp_path: Path) -> None:
    result = runner.invoke(app, ["learn", str(DEMOS / "place_1.mcap"), "-o", str(tmp_path)])
    assert result.exit_code == 2 and "cannot write" in result.stderr


def test_errors_off_a_terminal_are_exactly_one_line(tmp_path: Path) -> None:
    (tmp_path / "empty.mcap").write_bytes(b"")
    result = runner.invoke(app, ["learn", str(tmp_path / "empty.mcap")])
    assert result.exit_code == 2 and result.stderr.count("\n") == 1 and "not an MCAP file" in result.stderr


def test_every_strategy_learned_from_the_bundled_demonstrations_passes_check(tmp_path: Path) -> None:
    for task, demos in (("pour", ["pour_in_1", "pour_in_2", "pour_in_3"]), ("place", ["place_1"])):
        learned = tmp_path / f"{task}.sg"
        result = runner.invoke(app, ["learn", *[str(DEMOS / f"{d}.mcap") for d in demos], "-o", str(learned)])
        assert result.exit_code == 0, result.output
        checked = runner.invoke(app, ["check", str(learned)])
        assert checked.exit_code == 0 and "0 error(s)" in checked.output, checked.output


def test_a_plan_exported_to_mcap_is_learned_from_its_objects_poses(tmp_path: Path) -> None:
    # `stratgraph export` records the whole robot's joints on /joint_states (no object's
    # name in it) beside the objects' poses on /tf: learn leaves that topic out unless mapped
    from stratgraph_cli import resources

    plan, demo = tmp_path / "pour.json", tmp_path / "pour.mcap"
    planned = runner.invoke(app, ["plan", str(resources.strategies_dir() / "pour_in.sg"), "-n", "PourIn",
                                  "--robot", "panda", "--seed", "0", "-q", "-o", str(plan)])
    assert planned.exit_code == 0, planned.output
    assert runner.invoke(app, ["export", str(plan), "-o", str(demo)]).exit_code == 0
    learned = runner.invoke(app, ["learn", str(demo), "-o", str(tmp_path / "pour.sg")])
    assert learned.exit_code == 0, learned.output
    text = (tmp_path / "pour.sg").read_text()
    assert "bottle.q in Cone" in text and "theta" not in text
    # mapped to the arm, with the robot named: the arm's own 7 joints of the panda's 9
    mapped = runner.invoke(app, ["learn", str(demo), "--map", "/joint_states=H1", "--robot", "panda",
                                 "-o", str(tmp_path / "h1.sg")])
    assert mapped.exit_code == 0, mapped.output
    cube = re.search(r"H1\.theta in Cube\(r = \[([^\]]*)\]", (tmp_path / "h1.sg").read_text())
    assert cube is not None and len(cube.group(1).split(",")) == 7


def test_a_recording_of_the_robots_joints_alone_says_what_was_left_out(tmp_path: Path) -> None:
    from stratgraph_cli.formats.mcap_writer import McapWriter

    demo = tmp_path / "joints.mcap"
    with McapWriter(demo) as writer:
        for k in range(20):
            writer.write_joint_state("/joint_states", 0.05 * k, ["j1", "j2"], [0.01 * k, 0.0])
    result = runner.invoke(app, ["learn", str(demo), "-o", str(tmp_path / "x.sg")])
    assert result.exit_code == 2 and "left out: /joint_states" in result.output
