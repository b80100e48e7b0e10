"""What the judge lets a hand touch: ``allow_contact: [G1]`` exempts the whole hand G1 —
the links its joints move and the palm they are mounted on (with the Barrett hand's F3
knuckle, fixed to it) — and nothing of the arm it is fixed to."""

from __future__ import annotations

import numpy as np
import pytest
import yaml

from stratgraph_cli import resources
from stratgraph_cli.world import load_robot
from stratgraph_cli.world.scene import load_scene


def _scene_with_box_at_palm(tmp_path, allow):
    robot = load_robot("ur5-barrett")
    q = robot.configuration("home")
    palm = robot.frame_pose("G1_palm", q)
    centre = palm[:3, 3] + palm[:3, 2] * 0.036 - np.array([0.0, 0.0, 0.04])  # box's origin is its bottom
    raw = yaml.safe_load((resources.scenes_dir() / "force_grasp.yaml").read_text())
    raw["objects"]["box"]["pose"] = {"xyz": [float(v) for v in centre], "rpy": [0.0, 0.0, 0.0]}
    raw["objects"]["box"]["allow_contact"] = allow
    path = tmp_path / f"box_at_palm_{len(allow)}.yaml"
    path.write_text(yaml.safe_dump(raw))
    return load_scene(path, robot), q


@pytest.mark.parametrize("allow", [[], ["G1"]])
def test_a_hand_allowed_to_touch_an_object_touches_it_with_its_palm_too(tmp_path, allow):
    scene, q = _scene_with_box_at_palm(tmp_path, allow)
    pairs = scene.collisions(q)
    touching = {a for a, b in pairs if b == "box"} | {b for a, b in pairs if a == "box"}
    hand = {"G1_palm", "G1_f3_knuckle"}
    if allow:
        assert not touching & hand, touching
    else:
        assert hand <= touching, touching
    # the arm's links (the sensor's body, on the same joint as the palm) are never exempt
    assert "F1_body" in touching, touching


def _turned(run, pick_time: float, angle: float):
    """``run`` with the box recorded turned by ``angle`` (rad, about its x axis through its
    centre) in the hand from 0.2 s after its pick-up on, everything else as executed."""
    import copy

    from scipy.spatial.transform import Rotation

    turned = copy.deepcopy(run)
    turn = np.eye(4)
    turn[:3, :3] = Rotation.from_rotvec([angle, 0.0, 0.0]).as_matrix()
    centre = np.eye(4)
    centre[2, 3] = 0.04
    for k, t in enumerate(turned.samples.times):
        if t > pick_time + 0.2:
            turned.samples.objects["box"][k] = turned.samples.objects["box"][k] @ centre @ turn @ np.linalg.inv(centre)
    return turned


def _judge(task, run, path):
    from stratgraph_cli.execute import write_recording
    from stratgraph_cli.pipeline import RecordedTask
    from stratgraph_cli.verify import JOINT_STATES_SUBJECT, JOINT_STATES_TOPIC, recording_metadata, verify_recording

    path = write_recording(task, run, path)
    loaded = RecordedTask.load(path, str(resources.strategies_dir() / "force_grasp_barrett.sg"),
                               recording_metadata(path), {JOINT_STATES_TOPIC: JOINT_STATES_SUBJECT})
    return verify_recording(loaded.recording, loaded.tdcsp, loaded.kb, loaded.robot, loaded.scene, 0.005,
                            str(path), loaded.bindings, loaded.pick_ups).to_dict()


def test_the_judge_sees_a_lying_box_pushed_away_from_under_the_hand(force_grasp, tmp_path):
    """The same run recorded as executed (accepted) and with the box recorded 25 mm aside
    while the fingers close, before its pick-up (refuted: the hand is then outside its
    20 mm cylinder about the box). A judge that takes a lying box where the scene puts it
    accepts both."""
    import copy

    from stratgraph_cli.execute import execute
    from stratgraph_cli.execute.record import pick_ups

    task, trajectory = force_grasp
    run = execute(task, trajectory)
    (pick,) = pick_ups(task, run)
    touched = next(e.t for e in run.events if e.kind == "enter" and e.node == "touched")
    pushed = copy.deepcopy(run)
    for k, t in enumerate(pushed.samples.times):
        if touched + 0.1 < t < pick.time - 0.05:
            pushed.samples.objects["box"][k] = pushed.samples.objects["box"][k].copy()
            pushed.samples.objects["box"][k][0, 3] += 0.025
    assert _judge(task, run, tmp_path / "as_executed.mcap")["verdict"] == "consistent"
    report = _judge(task, pushed, tmp_path / "pushed.mcap")
    assert report["verdict"] == "inconsistent"
    assert any("H1.r in Cylinder(r0 = 0 mm, r1 = 20 mm" in (i.get("what") or "") for i in report["issues"]), \
        report["issues"][:3]


def test_the_judge_sees_a_held_box_turn_in_the_hand(force_grasp, tmp_path):
    """The same run recorded twice: as executed (accepted), and with the box recorded turned
    by 25 deg in the hand after its pick-up (refuted: the lift's cone allows 15 deg). A judge
    carrying the box rigidly from its pick-up accepts both."""
    from stratgraph_cli.execute import execute, write_recording
    from stratgraph_cli.execute.record import pick_ups
    from stratgraph_cli.pipeline import RecordedTask
    from stratgraph_cli.verify import JOINT_STATES_SUBJECT, JOINT_STATES_TOPIC, recording_metadata, verify_recording
    from stratgraph_cli.verify.slips import regrasps

    task, trajectory = force_grasp
    run = execute(task, trajectory)
    assert run.success, run.reason
    (pick,) = pick_ups(task, run)
    verdicts = {}
    for name, angle in (("as executed", 0.0), ("turned", np.radians(25.0))):
        path = write_recording(task, _turned(run, pick.time, angle), tmp_path / f"{name.replace(' ', '_')}.mcap")
        loaded = RecordedTask.load(path, str(resources.strategies_dir() / "force_grasp_barrett.sg"),
                                   recording_metadata(path), {JOINT_STATES_TOPIC: JOINT_STATES_SUBJECT})
        report = verify_recording(loaded.recording, loaded.tdcsp, loaded.kb, loaded.robot, loaded.scene, 0.005,
                                  str(path), loaded.bindings, loaded.pick_ups).to_dict()
        verdicts[name] = report
        joints = loaded.recording.tracks[JOINT_STATES_SUBJECT].joints
        stamps = joints.times
        from stratgraph_cli.world.phases import full_configurations
        configs = full_configurations(loaded.robot, loaded.scene.start, joints.names, stamps, joints.positions, stamps,
                                      "test")
        regrasped = regrasps(loaded.recording, loaded.robot, loaded.pick_ups, stamps, configs)
        if angle:
            assert len(regrasped) > len(loaded.pick_ups)  # the turn seen: new grasps from the recording
    assert verdicts["as executed"]["verdict"] == "consistent", verdicts["as executed"]["issues"][:2]
    assert verdicts["turned"]["verdict"] == "inconsistent"
    assert any("object.q in Cone" in (i.get("what") or "") + (i.get("detail") or "")
               for i in verdicts["turned"]["issues"]), verdicts["turned"]["issues"][:3]
