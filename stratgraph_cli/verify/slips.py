"""An object where the recording saw it: pushed while it lies, slipping or turning in the hand.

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
was seen, to within those tolerances. Likewise a lying object that the recording sees
away from where it lies in the scene (a finger closing on a box pushes it before it is
picked up) lies from then on where it was seen (:func:`recorded_phases`). A recording
without the object's pose is judged as before.
"""

from __future__ import annotations

import numpy as np

from stratgraph_cli.formats.trajectory import PickUp
from stratgraph_cli.pose import Pose
from stratgraph_cli.world.phases import held_scene, interpolate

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


def _pushes(recording, scene, pick_ups, stamps: np.ndarray) -> list[tuple[float, str, np.ndarray]]:
    """(time, object, recorded pose) wherever a lying object with a recorded pose is seen
    away from where it lay before (the scene's pose, then the last one seen), up to its
    first pick-up."""
    out = []
    for name, obj in scene.objects.items():
        track = recording.tracks.get(name)
        if obj.held_by is not None or obj.pose is None or track is None or track.pose is None:
            continue
        first = min((p.time for p in pick_ups if p.object == name), default=np.inf)
        times = track.pose.times[(track.pose.times >= stamps[0]) & (track.pose.times <= stamps[-1])
                                 & (track.pose.times < first)]
        if len(times) == 0:
            continue
        positions, rotations = track.pose.at(times)
        lying = obj.pose.matrix()
        for t, position, rotation in zip(times, positions, rotations.as_matrix()):
            seen = np.eye(4)
            seen[:3, :3], seen[:3, 3] = rotation, position
            offset, angle = _departure(lying, seen)
            if offset > SLIP_POSITION or angle > SLIP_ANGLE:
                lying = seen
                out.append((float(t), name, seen))
    return out


def _moved(scene, name: str, pose: np.ndarray):
    """A copy of ``scene`` with lying object ``name`` at ``pose``."""
    import dataclasses

    from stratgraph_cli.world.scene import Scene

    objects = dict(scene.objects)
    objects[name] = dataclasses.replace(objects[name], pose=Pose.from_matrix(pose))
    return Scene(scene.path, scene.robot, scene.kb, objects, scene.obstacles, scene.start, scene.start_name,
                 scene.bindings, obstacle_tree=scene.obstacle_tree())


def recorded_phases(scene, recording, robot, pick_ups, stamps: np.ndarray, samples: np.ndarray) -> list:
    """(from time s, scene) pairs in time order, as :func:`~stratgraph_cli.world.phases.scene_phases`
    gives for ``pick_ups``, with the objects where the recording saw them: a lying object
    pushed away lies where it was seen, a held one slipping or turning is held at the grasp
    the recording shows (:func:`regrasps`)."""
    events = [(t, 0, name, pose) for t, name, pose in _pushes(recording, scene, pick_ups, stamps)]
    events += [(p.time, 1, p, None) for p in regrasps(recording, robot, pick_ups, stamps, samples)]
    phases = [(-np.inf, scene)]
    for t, kind, what, pose in sorted(events, key=lambda e: (e[0], e[1])):
        if kind == 0:
            phases.append((t, _moved(phases[-1][1], what, pose)))
        else:
            phases.append((t, held_scene(phases[-1][1], what.object, what.by, what.grasp)))
    return phases
