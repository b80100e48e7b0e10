"""A simulated run's MCAP: what it holds, that verify judges it (forces from the recorded
wrench) and that the recording reader (learn's) reads it."""

from __future__ import annotations

import json

import numpy as np
import pytest
from mcap.reader import make_reader

from stratgraph_cli import resources
from stratgraph_cli.execute import execute, write_recording
from stratgraph_cli.formats.mcap_reader import read_recording
from stratgraph_cli.pipeline import RecordedTask
from stratgraph_cli.verify import JOINT_STATES_SUBJECT, JOINT_STATES_TOPIC, recording_metadata, verify_recording


@pytest.fixture(scope="module")
def recorded(force_grasp, tmp_path_factory):
    task, trajectory = force_grasp
    run = execute(task, trajectory)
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
    assert metadata["robot"] == "ur5-barrett" and metadata["strategy"] == "ForceGrasp"
    assert metadata["success"] == str(run.success).lower()
    recording = read_recording(path, {JOINT_STATES_TOPIC: JOINT_STATES_SUBJECT})
    assert {"box", "F1", "H1", "G1", JOINT_STATES_SUBJECT} <= set(recording.tracks)
    np.testing.assert_allclose(recording.tracks["F1"].wrench.forces[-1], run.samples.forces["F1"][-1], atol=1e-6)


def test_verify_judges_the_simulated_run_with_the_forces_it_recorded(recorded):
    task, run, path = recorded
    metadata = recording_metadata(path)
    strategy = resources.strategies_dir() / "force_grasp.sg"
    loaded = RecordedTask.load(path, strategy, metadata, {JOINT_STATES_TOPIC: JOINT_STATES_SUBJECT})
    report = verify_recording(loaded.recording, loaded.tdcsp, loaded.kb, loaded.robot, loaded.scene, 0.005,
                              str(path), loaded.bindings, loaded.pick_ups)
    document = report.to_dict()
    # the force condition is evaluated on the recorded wrench, not left unchecked
    condition = next(c for c in document["conditions"] if c["from"] == "descending")
    assert "unchecked" not in condition
    # a run the executor calls failed is not one the judge calls consistent
    if not run.success:
        assert not report.consistent
    assert loaded.scene.path != task.scene.path  # the scene as simulated, written beside the MCAP
