"""verify on MCAP: an exported run gives the verdict of its trajectory JSON; demonstrations
of the pour-in are checked on their recorded subject poses against the library's pour-in
and against the strategy learned from them, a demonstration of another task is rejected."""

from __future__ import annotations

import numpy as np
import pytest

from stratgraph_cli.formats.export_mcap import export_mcap
from stratgraph_cli.formats.mcap_reader import read_recording
from stratgraph_cli.kb import load_knowledge_base
from stratgraph_cli.model.lower import lower
from stratgraph_cli.verify import verify_recording, verify_trajectory
from stratgraph_cli.verify.verifier import JOINT_STATES_SUBJECT, JOINT_STATES_TOPIC, recording_metadata

from verify_data import DEMOS


@pytest.fixture(scope="module")
def kb():
    return load_knowledge_base()


def _run(path):
    return read_recording(path, {JOINT_STATES_TOPIC: JOINT_STATES_SUBJECT})


def test_an_exported_run_verifies_like_its_json(planned, trajectory, tdcsp, robot, scene, kb, tmp_path):
    path = tmp_path / "run.mcap"
    export_mcap(planned, robot, scene, path)
    assert recording_metadata(path)["robot"] == "kuka-schunk"
    from_json = verify_trajectory(planned, tdcsp, robot, scene)
    from_mcap = verify_recording(_run(path), tdcsp, kb, robot, scene)
    assert from_mcap.mode == "robot recording"
    assert from_json.consistent and from_mcap.consistent
    # the node times found on the recording (no times claimed there) hold for the JSON too
    assert set(from_mcap.node_times) == set(from_json.node_times)
    trajectory.node_times = dict(from_mcap.node_times)
    assert verify_trajectory(trajectory, tdcsp, robot, scene).claimed_consistent is True


def test_a_broken_run_is_rejected_from_mcap_as_from_json(trajectory, tdcsp, robot, scene, kb, tmp_path):
    k = trajectory.joint_names.index("H2_a4")
    t = trajectory.times
    trajectory.positions[(t >= 1.0) & (t <= 1.5), k] = robot.upper[robot.q_index("H2_a4")] + 0.2
    path = tmp_path / "broken.mcap"
    export_mcap(trajectory, robot, scene, path)
    from_json = verify_trajectory(trajectory, tdcsp, robot, scene)
    from_mcap = verify_recording(_run(path), tdcsp, kb, robot, scene)
    assert not from_json.consistent and not from_mcap.consistent
    kinds = lambda report: {(i.kind, i.what) for i in report.issues if i.kind in ("joint limit", "velocity limit")}
    assert kinds(from_mcap) == kinds(from_json) and ("joint limit", "H2_a4") in kinds(from_mcap)


@pytest.mark.parametrize("name", ["pour_in_1", "pour_in_4"])
def test_pour_in_demonstrations_are_consistent_with_the_library_pour_in(name, tdcsp, kb, scene):
    # in the kitchen they were made in: the cup's Clearance is measured to its obstacles
    report = verify_recording(read_recording(DEMOS / f"{name}.mcap"), tdcsp, kb, scene=scene)
    assert report.mode == "subject recording" and report.robot is None
    assert report.consistent, report.to_dict()["issues"]
    times = report.node_times
    assert times["s"] < times["above"] < times["tilted"] < times["t"]
    assert times["tilted"] - times["above"] >= 0.5 - 1e-6


def test_a_demonstration_of_another_task_is_rejected_naming_the_opening(tdcsp, kb):
    report = verify_recording(read_recording(DEMOS / "place_1.mcap"), tdcsp, kb)
    assert not report.consistent
    unplaced = report.first("unplaced")
    assert unplaced.what == "above" and "bottle.opening.r in cup.opening" in unplaced.detail
    (issue,) = [i for i in report.issues if i.kind == "constraint"]
    assert issue.what == "bottle.opening.r in cup.opening" and issue.amount > 0.05  # m outside at best


def test_a_demonstration_verifies_against_the_strategy_learned_from_it(kb):
    from stratgraph_cli.learning import learn

    demo = read_recording(DEMOS / "pour_in_1.mcap")
    learned = lower(learn([demo], kb).graph)
    report = verify_recording(demo, learned, kb)
    assert report.consistent, report.to_dict()["issues"]
    assert report.checked_constraints == sum(len(a.constraints) for a in learned.arcs)
    other = verify_recording(read_recording(DEMOS / "place_1.mcap"), learned, kb)
    assert not other.consistent and other.first("unplaced") is not None


def test_forces_are_checked_on_recorded_wrenches(kb, tmp_path):
    """A force condition (F1.f) on a demonstration with a wrist wrench: held, then broken."""
    from stratgraph_cli.lang.compiler import load_tdcsp

    source = tmp_path / "press.sg"
    source.write_text('use Bottle from "objects"\n'
                      "strategy Press(bottle: Bottle) {\n    start s\n    target t\n"
                      "    s -> t [0 s, 60 s] {\n        F1.f in Sphere(r0 = 0 N, r1 = 50 N) at world\n    }\n}\n")
    tdcsp = load_tdcsp(source)
    demo = read_recording(DEMOS / "pour_in_1.mcap")
    forces = np.linalg.norm(demo.tracks["F1"].wrench.forces, axis=1)
    assert verify_recording(demo, tdcsp, kb).consistent == bool(forces.max() <= 50.0)
    tight = tmp_path / "tight.sg"
    tight.write_text(source.read_text().replace("r1 = 50 N", f"r1 = {0.5 * forces.max():.3f} N"))
    report = verify_recording(demo, load_tdcsp(tight), kb)
    assert not report.consistent
    assert any(i.what.startswith("F1.f in Sphere") for i in report.issues if i.kind == "constraint")


def test_conditions_of_conditional_arcs_are_monitored_on_a_recording(kb, tmp_path):
    """§IX: when the condition of a conditional arc holds along a recorded execution."""
    from stratgraph_cli.lang.compiler import load_tdcsp

    demo = read_recording(DEMOS / "pour_in_1.mcap")
    wrench = demo.tracks["F1"].wrench
    norm = np.linalg.norm(wrench.forces, axis=1)
    threshold = float(np.percentile(norm, 80))
    source = tmp_path / "monitor.sg"
    source.write_text('use Bottle from "objects"\n'
                      "strategy Monitor(bottle: Bottle) {\n    start s\n    target t\n    node a, b\n"
                      "    s -> a [0 s, 60 s] { }\n    a -> b [0 s, 60 s] { }\n    b -> t [0 s, 60 s] { }\n"
                      f"    cond a -> b priority 3 when {{ F1.f in Sphere(r0 = {threshold:.4f} N, r1 = 1000 N) at world }}\n}}\n")
    report = verify_recording(demo, load_tdcsp(source), kb)
    assert report.consistent
    (cond,) = report.conditions
    assert (cond["from"], cond["to"], cond["priority"]) == ("a", "b", 3)
    assert cond["holds"]
    for lo, hi in cond["holds"]:
        middle = 0.5 * (lo + hi)
        force = np.linalg.norm([np.interp(middle, wrench.times, wrench.forces[:, k]) for k in range(3)])
        assert force >= threshold - 1e-3
    outside = [t for t in np.linspace(0, demo.duration, 50)
               if not any(lo - 0.01 <= t <= hi + 0.01 for lo, hi in cond["holds"])]
    assert all(np.linalg.norm([np.interp(t, wrench.times, wrench.forces[:, k]) for k in range(3)]) < threshold + 1e-3
               for t in outside)


def test_recorded_joints_the_robot_lacks_are_ignored_with_a_note(planned, tdcsp, robot, scene, kb, tmp_path):
    from stratgraph_cli.formats.mcap_writer import McapWriter

    path = tmp_path / "run.mcap"
    names = [*planned.joint_names, "conveyor"]
    with McapWriter(path, "ros2") as writer:
        for t, row in zip(planned.times, planned.positions):
            writer.write_joint_state("/joint_states", 50.0 + float(t), names, [*row, 0.3 * float(t)])
    report = verify_recording(_run(path), tdcsp, kb, robot, scene)
    assert report.mode == "robot recording" and report.consistent, report.to_dict()["issues"]
    assert report.notes and "conveyor" in report.notes[0]
