"""Kinesthetic teaching: a strategy learned from the robot's own recorded joints
(``learn --robot``): its arms' tip poses by forward kinematics, its hands' joints."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

import stratgraph_cli.cli.main  # noqa: F401  (registers every command on the app)
from stratgraph_cli.cli.app import app
from stratgraph_cli.errors import InputError
from stratgraph_cli.formats.mcap_reader import read_recording
from stratgraph_cli.formats.mcap_writer import McapWriter
from stratgraph_cli.learning.kinesthetic import ROBOT_SUBJECT, with_manipulators
from stratgraph_cli.world import load_robot

runner = CliRunner()
ROBOT = "ur5-barrett"
#: arm joint offsets (rad) from home to the pause, and from there to the end
TO_PAUSE = np.array([0.6, 0.3, -0.4, 0.1, 0.0, 0.3])
TO_END = np.array([0.5, -0.2, 0.3, 0.0, 0.2, -0.2])


@pytest.fixture(scope="module")
def robot():
    return load_robot(ROBOT)


def keyframes(robot, k: int, to_pause=TO_PAUSE) -> list[tuple[float, np.ndarray]]:
    """(time s, configuration) of demonstration k: still at home, a motion to a pause of
    0.8 s, a motion to the end (the fingers closing on the way), still again."""
    arm, hand = robot.manipulators["H1"], robot.manipulators["G1"]
    rng = np.random.default_rng(k)
    home = robot.configuration("home")
    pause = home.copy()
    pause[arm.q_indices] += to_pause + rng.normal(0.0, 0.02, 6)
    end = pause.copy()
    end[arm.q_indices] += TO_END + rng.normal(0.0, 0.02, 6)
    end[hand.q_indices[1:]] += 0.8
    return [(0.0, home), (0.6, home), (2.4 + 0.1 * k, pause), (3.2 + 0.1 * k, pause), (5.0 + 0.2 * k, end),
            (5.8 + 0.2 * k, end)]


def write_demo(path: Path, robot, keys, names=None) -> None:
    """The robot's joints at 50 Hz along ``keys`` (smooth in each segment) on /joint_states."""
    names = list(robot.joint_names) if names is None else names
    columns = [robot.q_index(n) for n in names]
    with McapWriter(path) as writer:
        writer.write_metadata("stratgraph", {"robot": robot.name})
        for t in np.arange(0.0, keys[-1][0] + 1e-9, 0.02):
            for (ta, qa), (tb, qb) in zip(keys, keys[1:]):
                if ta <= t <= tb:
                    s = 0.5 - 0.5 * np.cos(np.pi * (t - ta) / (tb - ta))
                    q = qa + (qb - qa) * s
                    break
            writer.write_joint_state("/joint_states", float(t), names, q[columns])


def test_the_robots_joints_become_its_arms_tip_poses_and_its_hands_joints(tmp_path: Path, robot) -> None:
    demo = tmp_path / "reach_1.mcap"
    keys = keyframes(robot, 0)
    write_demo(demo, robot, keys)
    recording, notes = with_manipulators(read_recording(demo, {"/joint_states": ROBOT_SUBJECT}), robot)
    assert set(recording.tracks) == {"H1", "G1"} and notes == []
    pose = recording.tracks["H1"].pose
    k = int(np.argmin(abs(pose.times - 2.8)))  # in the pause
    expected = robot.frame_pose(robot.manipulators["H1"].tip, keys[2][1])
    assert np.allclose(pose.positions[k], expected[:3, 3], atol=1e-9)
    assert np.allclose(pose.rotations()[k], expected[:3, :3], atol=1e-9)
    hand = recording.tracks["G1"].joints
    assert hand.names == robot.manipulators["G1"].joints
    assert np.allclose(hand.positions[-1], keys[-1][1][robot.manipulators["G1"].q_indices])


def test_missing_and_foreign_joints_are_said_and_a_tracked_pose_is_kept(tmp_path: Path, robot) -> None:
    demo = tmp_path / "arm_only.mcap"
    arm = list(robot.manipulators["H1"].joints)
    write_demo(demo, robot, keyframes(robot, 0), names=arm)
    recording, notes = with_manipulators(read_recording(demo, {"/joint_states": ROBOT_SUBJECT}), robot)
    assert set(recording.tracks) == {"H1"}
    assert any(note.startswith("G1: not learned, joint(s) G1_f1_spread") for note in notes)
    with McapWriter(tmp_path / "foreign.mcap") as writer:
        for t in range(5):
            writer.write_joint_state("/joint_states", 0.1 * t, ["panda_joint1"], [0.1 * t])
    with pytest.raises(InputError, match="none of its joints is a joint of robot ur5-barrett"):
        with_manipulators(read_recording(tmp_path / "foreign.mcap", {"/joint_states": ROBOT_SUBJECT}), robot)


def test_a_learned_strategy_accepts_its_demonstrations_and_rejects_another_motion(tmp_path: Path, robot) -> None:
    demos = []
    for k in range(3):
        demos.append(tmp_path / f"reach_{k + 1}.mcap")
        write_demo(demos[-1], robot, keyframes(robot, k))
    learned = tmp_path / "reach.sg"
    result = runner.invoke(app, ["learn", *map(str, demos), "--robot", ROBOT, "-o", str(learned)])
    assert result.exit_code == 0, result.output
    text = learned.read_text()
    assert "H1.r in" in text and "H1.q in" in text and "G1.theta in" in text
    assert not re.search(r"\d\.\d{5,} deg", text)  # every frame written to 0.1° (or a few decimals more)
    # the summary names the hand's joint region without a frame (joint values have none)
    assert "G1.theta in Cube;" in result.stderr and "G1.theta in Cube at" not in result.stderr
    assert runner.invoke(app, ["check", str(learned)]).exit_code == 0
    # the judge computes the hand's poses from the recorded joints itself
    for demo in demos:
        judged = runner.invoke(app, ["verify", str(demo), str(learned)])
        assert judged.exit_code == 0 and "consistent" in judged.output, judged.output
    other = tmp_path / "elsewhere.mcap"
    write_demo(other, robot, keyframes(robot, 0, to_pause=TO_PAUSE * [-1, 1, 1, 1, 1, 1]))  # panned the other way
    judged = runner.invoke(app, ["verify", str(other), str(learned)])
    assert judged.exit_code == 1 and "NOT consistent" in judged.output and "collision" not in judged.output, judged.output


def test_without_robot_the_joints_are_left_out_with_a_hint(tmp_path: Path, robot) -> None:
    demo = tmp_path / "reach.mcap"
    write_demo(demo, robot, keyframes(robot, 0))
    result = runner.invoke(app, ["learn", str(demo), "-o", str(tmp_path / "x.sg")])
    assert result.exit_code == 2 and "learned with --robot NAME" in result.stderr
    wrong = runner.invoke(app, ["learn", str(demo), "--robot", "panda", "-o", str(tmp_path / "x.sg")])
    assert wrong.exit_code == 2 and "none of its joints is a joint of robot panda" in wrong.stderr
    assert not (tmp_path / "x.sg").exists()


def test_a_tracked_hands_own_joints_stay_as_recorded(tmp_path: Path, robot) -> None:
    demo = tmp_path / "mixed.mcap"
    keys = keyframes(robot, 0)
    names = list(robot.joint_names)
    with McapWriter(demo) as writer:
        for t in np.arange(0.0, 1.0, 0.02):
            writer.write_joint_state("/joint_states", float(t), names, keys[0][1])
            writer.write_joint_state("/G1/joint_states", float(t), ["glove_index"], [0.1 * t])
    recording, notes = with_manipulators(read_recording(demo, {"/joint_states": ROBOT_SUBJECT}), robot)
    assert recording.tracks["G1"].joints.names == ("glove_index",)
    assert "G1: the recording's own track kept (not computed from /joint_states)" in notes
    assert recording.tracks["H1"].pose is not None
