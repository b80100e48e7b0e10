"""A trajectory as an MCAP recording, viewable in Foxglove and readable by ``stratgraph verify``.

Topics (ROS 2 CDR by default): ``/joint_states`` (``sensor_msgs/msg/JointState``, every
joint of the trajectory at every sample) and ``/tf`` (``tf2_msgs/msg/TFMessage``: the
pose of every scene object, child frame = object name, parent ``world``, at every
sample — held objects move with the hand, objects picked up follow the trajectory's
``pick_ups``). A metadata record ``stratgraph`` names the robot, the scene, the
strategy and the pick-ups (JSON), so that ``verify`` needs no options to read it back.
Times are the trajectory's (s from its start).
"""

from __future__ import annotations

import json
import os

import numpy as np
from scipy.spatial.transform import Rotation

from stratgraph_cli.formats.mcap_writer import McapWriter
from stratgraph_cli.formats.subjects import ROBOT_JOINT_STATES_TOPIC
from stratgraph_cli.world.phases import full_configurations, phase_slices, scene_phases

TF_TOPIC = "/tf"
WORLD_FRAME = "world"


def object_poses(trajectory, robot, scene) -> dict[str, np.ndarray]:
    """World poses (N, 4, 4) of every scene object at the trajectory's sample times."""
    times = np.asarray(trajectory.times, dtype=float)
    configs = full_configurations(robot, scene.start, trajectory.joint_names, times, trajectory.positions, times,
                                  "trajectory")
    out = {name: np.zeros((len(times), 4, 4)) for name in scene.objects}
    for part, phase in phase_slices(times, scene_phases(scene, trajectory.pick_ups)):
        for i in range(part.start, part.stop):
            for name in phase.objects:
                out[name][i] = phase.object_pose(name, configs[i])
    return out


def export_mcap(trajectory, robot, scene, path: str | os.PathLike, encoding: str = "ros2") -> None:
    """Write ``trajectory`` of ``robot`` in ``scene`` as MCAP to ``path`` (atomically)."""
    poses = object_poses(trajectory, robot, scene)
    quaternions = {name: Rotation.from_matrix(m[:, :3, :3]).as_quat() for name, m in poses.items()}
    names = list(trajectory.joint_names)
    with McapWriter(path, encoding) as writer:
        writer.write_metadata("stratgraph", {
            "robot": trajectory.robot, "scene": str(scene.path), "strategy": trajectory.strategy,
            "pick_ups": json.dumps(trajectory.to_dict().get("pick_ups", [])),
        })
        for i, (t, row) in enumerate(zip(trajectory.times, trajectory.positions)):
            writer.write_joint_state(ROBOT_JOINT_STATES_TOPIC, float(t), names, row)
            for name, m in poses.items():
                writer.write_transform(TF_TOPIC, float(t), WORLD_FRAME, name, m[i, :3, 3], quaternions[name][i])
