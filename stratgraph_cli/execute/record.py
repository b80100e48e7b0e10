"""The recording of one execution: an MCAP that Foxglove shows and ``verify``/``learn`` read.

Topics (ROS 2 CDR unless another encoding is asked for), every
:data:`~stratgraph_cli.execute.run.RECORD_PERIOD`: ``/joint_states`` (every joint of the
robot), ``/tf`` (every scene object's world pose as sensed, child frame = object name, and
each manipulator's tip frame, child frame = ``H1``, ``G1``, … as in a demonstration),
``/F1/wrench`` per wrench sensor (force N and torque N·m on what it carries, world axes,
frame ``world``), and ``/stratgraph/events`` (``stratgraph/Event``: node entries, arc
firings, guarded moves, the failure or success). Times are simulated seconds.

The ``stratgraph`` metadata record names the robot, the strategy, the scene *as
simulated* (a scene YAML written beside the MCAP, ``<name>.scene.yaml``, with the
perturbed objects where they really were) and the pick-ups the execution made (when a
hand lifted an object, and the object's pose in the hand's tip frame then), so that
``stratgraph verify run.mcap`` needs no options and judges the run in the world it ran in.
"""

from __future__ import annotations

import json
import os
from pathlib import Path

import numpy as np
import yaml
from scipy.spatial.transform import Rotation

from stratgraph_cli.files import read_yaml, write_atomic
from stratgraph_cli.formats.mcap_writer import McapWriter
from stratgraph_cli.formats.subjects import ROBOT_JOINT_STATES_TOPIC
from stratgraph_cli.formats.trajectory import PickUp
from stratgraph_cli.pose import Pose

TF_TOPIC = "/tf"
EVENTS_TOPIC = "/stratgraph/events"
WORLD_FRAME = "world"
LIFTED = 0.005  #: m above its first sensed height: an object has been picked up


def scene_as_simulated(scene, execution, path: str | os.PathLike) -> Path:
    """Write the scene with the perturbed objects' real poses to ``path`` (atomically)."""
    raw = read_yaml(scene.path)
    for name, override in execution.overrides.items():
        if override.pose is not None:
            raw["objects"][name]["pose"] = {"xyz": [round(float(v), 9) for v in override.pose.xyz],
                                            "rpy": [round(float(v), 9) for v in override.pose.rpy]}
    text = f"# {Path(scene.path).name} as simulated by stratgraph simulate (perturbed objects moved)\n"
    text += yaml.safe_dump(raw, sort_keys=False)
    write_atomic(path, text.encode())
    return Path(path)


def pick_ups(task, execution) -> list[PickUp]:
    """Objects the execution lifted: the first time each had risen :data:`LIFTED` above its
    first sensed height and touched nothing but the robot (off its support: a box the
    fingers tilt up at one side is not picked up yet), by the hand whose tip was nearest, at
    its pose in that tip's frame then."""
    robot, samples = task.robot, execution.samples
    hands = [m for m in robot.manipulators.values() if m.fingertips and m.tip_id >= 0]
    out = []
    for name, poses in samples.objects.items():
        if not hands or not poses or task.scene.objects[name].held_by is not None:
            continue
        heights = np.array([m[2, 3] for m in poses])
        free = np.logical_not(samples.supported.get(name, [False] * len(poses)))
        lifted = np.flatnonzero((heights > heights[0] + LIFTED) & free)
        if len(lifted) == 0:
            continue
        k = int(lifted[0])
        q = np.asarray(samples.q[k])
        tips = {m.name: robot.frame_pose(m.tip_id, q) for m in hands}
        by = min(tips, key=lambda h: float(np.linalg.norm(tips[h][:3, 3] - poses[k][:3, 3])))
        grasp = Pose.from_matrix(np.linalg.inv(tips[by]) @ poses[k])
        out.append(PickUp(name, by, float(samples.times[k]), grasp))
    return out


def write_recording(task, execution, path: str | os.PathLike, encoding: str = "ros2") -> Path:
    """Write ``execution`` of ``task`` to ``path`` (MCAP) and its simulated scene beside it."""
    path = Path(path)
    scene_file = scene_as_simulated(task.scene, execution, path.with_suffix(".scene.yaml"))
    samples = execution.samples
    names = list(task.robot.joint_names)
    picks = [{"object": p.object, "by": p.by, "time": p.time,
              "grasp": {"xyz": list(p.grasp.xyz), "rpy": list(p.grasp.rpy)}} for p in pick_ups(task, execution)]
    frames = dict(samples.objects)
    for name, m in task.robot.manipulators.items():  # the tips, as the demonstrations' H1, G1 tracks
        if m.tip_id >= 0:
            frames[name] = [task.robot.frame_pose(m.tip_id, np.asarray(q)) for q in samples.q]
    quaternions = {name: Rotation.from_matrix(np.array([m[:3, :3] for m in poses])).as_quat()
                   for name, poses in frames.items()}
    with McapWriter(path, encoding) as writer:
        writer.write_metadata("stratgraph", {
            "robot": task.robot.name, "scene": str(scene_file.resolve()), "strategy": task.tdcsp.strategy,
            "pick_ups": json.dumps(picks), "success": str(execution.success).lower(), "reason": execution.reason,
        })
        for k, t in enumerate(samples.times):
            writer.write_joint_state(ROBOT_JOINT_STATES_TOPIC, t, names, samples.q[k])
            for name, poses in frames.items():
                writer.write_transform(TF_TOPIC, t, WORLD_FRAME, name, poses[k][:3, 3], quaternions[name][k])
            for sensor, forces in samples.forces.items():
                writer.write_wrench(f"/{sensor}/wrench", t, WORLD_FRAME, forces[k], samples.torques[sensor][k])
        for event in execution.events:
            writer.write_event(EVENTS_TOPIC, event.t, event.kind, event.node, event.detail)
    return path
