"""A held object where the recording saw it: a slip or a turn in the hand is a new grasp.

The judge places an object picked up at its claimed grasp in the holder's tip frame from
the pick-up on (a rigid hold). A recorded run (``stratgraph simulate``, a real robot
with a tracked object) also records the object's world pose (``/tf``): an object held by
friction turns or slips in the fingers, and a judge that carries it rigidly judges a box
it does not see — a box turned past its cone in the lift passes, and one that slipped
down is found in the table. :func:`regrasps` reads the held object's recorded poses:
where the recorded pose departs from the carried one by more than
:data:`SLIP_POSITION` or :data:`SLIP_ANGLE`, the object is held from then on at the grasp
the recording shows (the object's recorded pose in the tip frame there) — a pick-up of
the object already held, so that every later sample is judged with the object where it
was seen, to within those tolerances. A recording without the object's pose is judged
as before.
"""

from __future__ import annotations

import numpy as np

from stratgraph_cli.formats.trajectory import PickUp
from stratgraph_cli.pose import Pose
from stratgraph_cli.world.phases import interpolate

#: How far (m) and how much (rad) a recorded held object may lie from where the claimed
#: grasp carries it before the judge takes a new grasp from the recording.
SLIP_POSITION = 0.002
SLIP_ANGLE = np.radians(1.0)


def _departure(a: np.ndarray, b: np.ndarray) -> tuple[float, float]:
    turn = a[:3, :3].T @ b[:3, :3]
    angle = float(np.arccos(np.clip((np.trace(turn) - 1.0) / 2.0, -1.0, 1.0)))
    return float(np.linalg.norm(a[:3, 3] - b[:3, 3])), angle


def regrasps(recording, robot, pick_ups, stamps: np.ndarray, samples: np.ndarray) -> list[PickUp]:
    """``pick_ups`` with a new grasp wherever a held object's recorded pose departs from the
    carried one (see the module documentation); ``samples`` are the robot's configurations
    at ``stamps`` (s)."""
    ordered = sorted(pick_ups, key=lambda p: p.time)
    out = list(ordered)
    for k, pick in enumerate(ordered):
        track = recording.tracks.get(pick.object)
        manipulator = robot.manipulators.get(pick.by)
        if track is None or track.pose is None or manipulator is None or manipulator.tip_id < 0:
            continue
        end = next((p.time for p in ordered[k + 1:] if p.object == pick.object), np.inf)
        times = track.pose.times[(track.pose.times > pick.time) & (track.pose.times < end)
                                 & (track.pose.times >= stamps[0]) & (track.pose.times <= stamps[-1])]
        if len(times) == 0:
            continue
        positions, rotations = track.pose.at(times)
        matrices = rotations.as_matrix()
        configs = interpolate(stamps, samples, times)
        grasp = pick.grasp.matrix()
        for t, position, rotation, q in zip(times, positions, matrices, configs):
            tip = robot.frame_pose(manipulator.tip_id, q)
            seen = np.eye(4)
            seen[:3, :3], seen[:3, 3] = rotation, position
            offset, angle = _departure(tip @ grasp, seen)
            if offset > SLIP_POSITION or angle > SLIP_ANGLE:
                grasp = np.linalg.solve(tip, seen)
                out.append(PickUp(pick.object, pick.by, float(t), Pose.from_matrix(grasp)))
    return sorted(out, key=lambda p: p.time)
