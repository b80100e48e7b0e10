"""A simulated run's MCAP: what it holds, that verify judges it with the same verdicts as
the executor (a successful run's recording consistent, a failed one's not; forces from
the recorded wrench) and that the recording reader (learn's) reads it."""

from __future__ import annotations

import json

import numpy as np
import pytest
from mcap.reader import make_reader

from stratgraph_cli import resources
from stratgraph_cli.execute import ObjectOverride, execute, write_recording
from stratgraph_cli.execute.record import pick_ups
from stratgraph_cli.formats.mcap_reader import read_recording
from stratgraph_cli.pipeline import RecordedTask
from stratgraph_cli.pose import Pose
from stratgraph_cli.verify import JOINT_STATES_SUBJECT, JOINT_STATES_TOPIC, recording_metadata, verify_recording

FORCE_GRASP = str(resources.strategies_dir() / "force_grasp_barrett.sg")


def _judged(path):
    loaded = RecordedTask.load(path, FORCE_GRASP, recording_metadata(path), {JOINT_STATES_TOPIC: JOINT_STATES_SUBJECT})
    report = verify_recording(loaded.recording, loaded.tdcsp, loaded.kb, loaded.robot, loaded.scene, 0.005,
                              str(path), loaded.bindings, loaded.pick_ups)
    return loaded, report


@pytest.fixture(scope="module")
def recorded(force_grasp, tmp_path_factory):
    task, trajectory = force_grasp
    box = task.scene.objects["box"]
    moved = Pose((box.pose.xyz[0] + 0.012, box.pose.xyz[1] - 0.015, box.pose.xyz[2]), box.pose.rpy)
    run = execute(task, trajectory, {"box": ObjectOverride(pose=moved)})
    path = write_recording(task, run, tmp_path_factory.mktemp("sim") / "run.mcap")
    return task, run, path


def test_the_recording_holds_joints_objects_wrenches_and_events(recorded):
    task, run, path = recorded
    with open(path, "rb") as stream:
        reader = make_reader(stream)
        topics = {c.topic for c in reader.get_summary().channels.values()}
        events = [json.loads(m.data) for _, c, m in reader.iter_messages(topics=["/stratgraph/events"])]
    assert {"/joint_states", "/tf", "/F1/wrench", "/stratgraph/events"} <= topics
    assert [(e["kind"], e["node"]) for e in events] == [(e.kind, e.node) for e in run.events]
    metadata = recording_metadata(path)
    assert metadata["robot"] == "ur5-barrett" and metadata["strategy"] == "ForceGraspBarrett"
    assert metadata["success"] == str(run.success).lower()
    recording = read_recording(path, {JOINT_STATES_TOPIC: JOINT_STATES_SUBJECT})
    assert {"box", "F1", "H1", "G1", JOINT_STATES_SUBJECT} <= set(recording.tracks)
    np.testing.assert_allclose(recording.tracks["F1"].wrench.forces[-1], run.samples.forces["F1"][-1], atol=1e-6)


def test_verify_accepts_the_recording_of_a_successful_run_with_the_forces_it_recorded(recorded):
    task, run, path = recorded
    assert run.success, run.reason
    assert [f"{f.source} -> {f.target}" for f in run.firings] == ["descending -> touched"]
    loaded, report = _judged(path)
    document = report.to_dict()
    assert report.consistent, document["issues"][:3]
    # the force condition is evaluated on the recorded wrench, and held when the arc fired
    condition = next(c for c in document["conditions"] if c["from"] == "descending")
    fired = run.firings[0].t
    assert any(a - 0.02 <= fired <= b + 0.02 for a, b in condition["holds"]), condition
    assert loaded.scene.path != task.scene.path  # the scene as simulated, written beside the MCAP
    assert np.allclose(loaded.scene.objects["box"].pose.xyz, run.overrides["box"].pose.xyz)


def test_verify_rejects_the_recording_of_a_failed_run(force_grasp, tmp_path):
    task, trajectory = force_grasp
    box = task.scene.objects["box"]
    # a box too heavy to lift: the executor fails in grasped, and so does the judge
    run = execute(task, trajectory, {"box": ObjectOverride(pose=box.pose, mass=200.0, friction=2.0)})
    assert not run.success
    _, report = _judged(write_recording(task, run, tmp_path / "failed.mcap"))
    assert not report.consistent


def test_a_pick_up_is_when_the_object_has_left_its_support(recorded):
    task, run, _ = recorded
    (pick,) = pick_ups(task, run)
    samples = run.samples
    k = samples.times.index(pick.time)
    # touching only the hand then, resting on the table after the first step
    assert not samples.supported["box"][k] and all(samples.supported["box"][1:10])
    assert samples.objects["box"][k][2, 3] > samples.objects["box"][0][2, 3] + 0.005
