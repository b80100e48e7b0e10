"""`stratgraph verify` and `stratgraph export` from the command line: verdicts, JSON, exit codes."""

from __future__ import annotations

import json

from typer.testing import CliRunner

from stratgraph_cli.cli.main import app
from stratgraph_cli.formats.trajectory import save_trajectory

from verify_data import DEMOS, KITCHEN, POUR_IN

runner = CliRunner()

def _verify(*args: str):
    return runner.invoke(app, ["verify", *args, str(POUR_IN)])

def test_a_planned_trajectory_and_its_mcap_export_verify(planned, tmp_path):
    source = tmp_path / "pour.traj.json"
    save_trajectory(planned, source)
    text = _verify(str(source))
    assert text.exit_code == 0, text.output
    assert "consistent" in text.output and "tilted" in text.output
    report = json.loads(_verify(str(source), "--format", "json").output)
    assert report["consistent"] and report["robot"] == "kuka-schunk" and report["issues"] == []
    assert set(report["node_times"]) == set(planned.node_times)
    run = tmp_path / "pour.mcap"
    assert runner.invoke(app, ["export", str(source), "-o", str(run)]).exit_code == 0
    from_mcap = json.loads(_verify(str(run), "--format", "json").output)  # robot and scene from the MCAP's metadata
    assert from_mcap["consistent"] and from_mcap["mode"] == "robot recording"

def test_a_trajectory_of_a_strategy_the_file_lacks_is_judged_against_the_last_with_a_note(planned, tmp_path):
    import dataclasses

    source = tmp_path / "renamed.traj.json"
    save_trajectory(dataclasses.replace(planned, strategy="Nope"), source)
    report = json.loads(_verify(str(source), "--format", "json").output)
    assert report["strategy"] == "PourIn"
    assert any("strategy Nope, which pour_in.sg does not define" in n for n in report["notes"])
    as_planned = tmp_path / "pour.traj.json"
    save_trajectory(planned, as_planned)
    assert json.loads(_verify(str(as_planned), "--format", "json").output)["notes"] == []


def test_a_broken_trajectory_exits_1_with_the_issue_in_the_json(trajectory, tmp_path):
    k = trajectory.joint_names.index("H1_a4")
    trajectory.positions[10:20, k] = -3.0  # far below the limit
    source = tmp_path / "broken.json"
    save_trajectory(trajectory, source)
    result = _verify(str(source), "--format", "json")
    assert result.exit_code == 1
    issues = json.loads(result.output)["issues"]
    assert any(i["kind"] == "joint limit" and i["what"] == "H1_a4" for i in issues)
    assert _verify(str(source)).exit_code == 1

def test_demonstrations_verify_on_their_subject_poses():
    # the demonstrations were made in the kitchen scene, whose obstacles the cup's Clearance needs
    scene = ("--scene", str(KITCHEN), "--map", "cup=mug")
    ok = _verify(str(DEMOS / "pour_in_4.mcap"), "--format", "json", *scene)
    assert ok.exit_code == 0, ok.output
    assert json.loads(ok.output)["mode"] == "subject recording"
    blind = _verify(str(DEMOS / "pour_in_4.mcap"), "--format", "json")  # no scene: no obstacles to measure
    assert blind.exit_code == 1
    report = json.loads(blind.output)
    assert not report["consistent"] and len(report["unchecked"]) == 1 and "Clearance" in report["unchecked"][0]
    other = _verify(str(DEMOS / "place_1.mcap"))
    assert other.exit_code == 1 and "bottle.opening.r in cup.opening" in other.output

def test_bad_input_exits_2_with_a_one_line_cause(tmp_path, planned):
    missing = _verify(str(tmp_path / "none.json"))
    assert missing.exit_code == 2 and "no such file" in missing.output
    odd = tmp_path / "pour.txt"
    odd.write_text("{}")
    assert _verify(str(odd)).exit_code == 2
    source = tmp_path / "pour.json"
    save_trajectory(planned, source)
    bad = _verify(str(source), "--resolution", "0")
    assert bad.exit_code == 2 and "--resolution" in bad.output
    unmapped = _verify(str(DEMOS / "pour_in_1.mcap"), "--map", "/cup/pose=-")
    assert unmapped.exit_code == 2 and "strategy parameter cup is not recorded" in unmapped.output
    renamed = _verify(str(DEMOS / "pour_in_1.mcap"), "--map", "/cup/pose=mug", "--format", "json")
    assert renamed.exit_code == 2 and "cup" in renamed.output
    corrupt = tmp_path / "x.mcap"
    corrupt.write_bytes(b"not an mcap")
    assert _verify(str(corrupt)).exit_code == 2
    assert "Traceback" not in missing.output + bad.output + unmapped.output


def test_a_trajectory_without_a_joint_or_with_an_unknown_node_is_judged_with_a_note_each(planned, tmp_path):
    import dataclasses

    k = planned.joint_names.index("H1_a4")
    partial = dataclasses.replace(planned, joint_names=tuple(n for n in planned.joint_names if n != "H1_a4"),
                                  positions=planned.positions[:, [j for j in range(len(planned.joint_names))
                                                                  if j != k]],
                                  node_times={**planned.node_times, "bogus": 0.5})
    source = tmp_path / "partial.traj.json"
    save_trajectory(partial, source)
    notes = json.loads(_verify(str(source), "--format", "json").output)["notes"]
    assert any(n.startswith("no positions for joint(s) H1_a4: judged at the start configuration") for n in notes)
    assert any(n.startswith("node_times names bogus, which PourIn has no node of: ignored") for n in notes)
