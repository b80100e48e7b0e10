"""A robot's recorded joints as the subjects a strategy is learned from (kinesthetic teaching).

A demonstration recorded on the robot itself — guided by hand, teleoperated, or a plan
written by ``stratgraph export`` or ``simulate`` — holds the whole robot's joint values
(``/joint_states``) rather than the hands' poses a tracker gives. :func:`with_manipulators`
turns the joint series of subject :data:`ROBOT_SUBJECT` into the tracks a tracked
demonstration has: every arm's tip pose (``H1``: forward kinematics, world frame = the
robot's base, m and unit quaternions) and every hand's joint values (``G1``: its joints
in the robot description's order, rad).
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
from scipy.spatial.transform import Rotation

from stratgraph_cli.errors import InputError
from stratgraph_cli.formats.recording import JointSeries, PoseSeries, Recording, Track
from stratgraph_cli.world.model import Robot
from stratgraph_cli.world.phases import full_configurations

#: The subject whose joint series is the whole robot's (``learn --robot`` maps
#: ``/joint_states`` to it; ``--map TOPIC=robot`` names another topic).
ROBOT_SUBJECT = "robot"


def with_manipulators(recording: Recording, robot: Robot) -> tuple[Recording, list[str]]:
    """(the recording with the robot's joint series replaced by its manipulators' tracks,
    notes). Joints the robot does not have are left out (noted); a manipulator some of
    whose joints were not recorded gets no track; a track the recording already has for a
    manipulator (e.g. a tracked ``/H1/pose``) is kept and not computed. A joint series
    recorded for a manipulator itself (``--map /joint_states=G1``) keeps only its joints
    (one that names none of the robot's joints, a tracked hand's, stays as it is).
    InputError when the recording has neither (or none of the robot's joints)."""
    where = str(recording.path)
    tracks = dict(recording.tracks)
    notes: list[str] = []
    for name, track in tracks.items():  # a tracked hand's own joints (other names) stay as they are
        if name in robot.manipulators and track.joints is not None and set(track.joints.names) & set(robot.joint_names):
            tracks[name] = replace(track, joints=_own_joints(track.joints, robot, name, where))
    whole = tracks.pop(ROBOT_SUBJECT, None)
    if whole is None or whole.joints is None:
        if any(name in robot.manipulators and track.joints is not None for name, track in tracks.items()):
            return Recording(recording.path, recording.start_ns, tracks), notes
        raise InputError(f"{where}: no joint states of robot {robot.name} (the topic /joint_states, "
                         f"or --map TOPIC={ROBOT_SUBJECT})")
    series, robot_joints = whole.joints, set(robot.joint_names)
    known = [k for k, joint in enumerate(series.names) if joint in robot_joints]
    if not known:
        raise InputError(f"{where}: {series.source}: none of its joints is a joint of robot {robot.name} "
                         f"(it has {', '.join(series.names[:4])}{', ...' if len(series.names) > 4 else ''})")
    if len(known) < len(series.names):
        others = [joint for joint in series.names if joint not in robot_joints]
        notes.append(f"{series.source}: {len(others)} joint(s) not of robot {robot.name} left out ({', '.join(others)})")
    names = tuple(series.names[k] for k in known)
    base = robot.configuration("home") if "home" in robot.configurations else robot.configuration_from({})
    configs = full_configurations(robot, base, names, series.times, series.positions[:, known], series.times, where)
    recorded = set(names)
    for name, manipulator in robot.manipulators.items():
        if name in tracks:
            notes.append(f"{name}: the recording's own track kept (not computed from {series.source})")
            continue
        missing = [joint for joint in manipulator.joints if joint not in recorded]
        if missing:
            notes.append(f"{name}: not learned, joint(s) {', '.join(missing)} not recorded")
            continue
        if manipulator.is_arm:
            if manipulator.tip_id >= 0:
                tracks[name] = Track(name, pose=_tip_poses(robot, manipulator.tip_id, series.times, configs,
                                                           series.source))
        else:
            tracks[name] = Track(name, joints=JointSeries(series.times, manipulator.joints,
                                                          configs[:, manipulator.q_indices], series.source))
    return Recording(recording.path, recording.start_ns, tracks), notes


def _own_joints(series: JointSeries, robot: Robot, name: str, where: str) -> JointSeries:
    """``series`` cut down to manipulator ``name``'s joints, in its order."""
    joints = robot.manipulators[name].joints
    index = {joint: k for k, joint in enumerate(series.names)}
    missing = [joint for joint in joints if joint not in index]
    if missing:
        raise InputError(f"{where}: {series.source}: mapped to {name}, but joint(s) {', '.join(missing)} "
                         f"of {name} on robot {robot.name} are not recorded")
    return JointSeries(series.times, joints, series.positions[:, [index[j] for j in joints]], series.source)


def _tip_poses(robot: Robot, frame: int, times: np.ndarray, configs: np.ndarray, source: str) -> PoseSeries:
    """World poses of pinocchio frame ``frame`` at each configuration (a row of ``configs``)."""
    poses = np.array([robot.frame_pose(frame, q) for q in configs])
    quaternions = Rotation.from_matrix(poses[:, :3, :3]).as_quat()
    return PoseSeries(times, poses[:, :3, 3].copy(), quaternions, f"{source} (forward kinematics)")
