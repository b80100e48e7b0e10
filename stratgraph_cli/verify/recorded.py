"""Constraint values of a demonstration: recorded subject poses, joint values and wrenches.

Without a robot model the subjects are what the recording saw: every track with poses
is a placement track (world poses of the subject's frame, linearly interpolated, rotations
by slerp), a subject's named frame composes the knowledge-base frame of its type (the
strategy parameter's type), joint values and forces are the recorded ones. The grid is
uniform at ``1 / resolution`` Hz (default: the recording's median rate) over the span
every timed series covers; a series of one sample is held constant. Velocities are
differentiated after a Gaussian smoothing of :data:`VELOCITY_SMOOTHING` (recorded
positions are noisy).
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from stratgraph_cli.errors import InputError
from stratgraph_cli.model.constraints import FrameRef, Quantity, RegionKind
from stratgraph_cli.model.tdcsp import TDCSP
from stratgraph_cli.verify.limits import check_grid_size
from stratgraph_cli.world.phases import interpolate
from stratgraph_cli.verify.clearance import clearance_values, obstacles_of
from stratgraph_cli.world.shapes import coal_shape
from stratgraph_cli.verify.values import (Attachment, ConstraintTrace, axis_values, in_frame, keyed_constraints,
                                           point_values, rotation_values, signed_distance, velocity_values)

#: Smoothing (s, Gaussian σ) of recorded positions before differentiating them.
VELOCITY_SMOOTHING = 0.03


def recording_grid(recording, resolution: float | None) -> np.ndarray:
    """The uniform grid (s) of a demonstration (see the module documentation)."""
    series = [s for tr in recording.tracks.values() for s in (tr.pose, tr.joints, tr.wrench) if s is not None]
    timed = [s for s in series if len(s.times) > 1]
    if not timed:
        raise InputError(f"{recording.path}: no topic has more than one sample")
    lo = max(float(s.times[0]) for s in timed)
    hi = min(float(s.times[-1]) for s in timed)
    if hi - lo <= 0.0:
        raise InputError(f"{recording.path}: the topics do not overlap in time")
    step = resolution if resolution is not None else 1.0 / float(np.median([1.0 / np.median(np.diff(s.times))
                                                                            for s in timed]))
    count = check_grid_size(hi - lo, step, 0, str(recording.path))
    return lo + np.arange(count) * step


class RecordedSubjects:
    """The placement tracks, joint values and forces of a recording on ``grid``, with the
    knowledge-base frames and axes of the strategy's typed subjects."""

    def __init__(self, recording, grid: np.ndarray, types: dict[str, str], kb, scene=None) -> None:
        self.source = str(recording.path)
        #: where a Clearance finds its obstacles (the scene the demonstration was made in)
        self.scene = scene
        self.grid = grid
        self.tracks: dict[str, np.ndarray] = {}
        self.joints: dict[str, np.ndarray] = {}
        self.forces: dict[str, np.ndarray] = {}
        for subject, track in recording.tracks.items():
            if track.pose is not None:
                positions, rotations = track.pose.at(grid)
                m = np.zeros((len(grid), 4, 4))
                m[:, :3, :3] = rotations.as_matrix()
                m[:, :3, 3] = positions
                m[:, 3, 3] = 1.0
                self.tracks[subject] = m
            if track.joints is not None:
                self.joints[subject] = interpolate(track.joints.times, track.joints.positions, grid)
            if track.wrench is not None:
                self.forces[subject] = interpolate(track.wrench.times, track.wrench.forces, grid)
        self.types = {}
        for subject, type_name in types.items():
            try:
                self.types[subject] = kb.get(type_name)
            except KeyError:
                raise InputError(f"no knowledge-base type {type_name!r} (for {subject})") from None

    def attachment(self, subject: str, frame: str | None) -> Attachment:
        if subject not in self.tracks:
            raise InputError(f"{self.source}: no pose recorded for {subject}")
        if frame is None:
            return Attachment(subject, np.eye(4))
        kind = self.types.get(subject)
        if kind is None or frame not in kind.frames:
            raise InputError(f"{self.source}: {subject} has no frame {frame!r}")
        return Attachment(subject, kind.frames[frame].matrix())

    def region_frame(self, ref: FrameRef) -> Attachment:
        if ref.is_world:
            return Attachment(None, ref.offset.matrix())
        if ref.start:  # the frame where the subject was at the recording's first grid time
            first = self.attachment(ref.subject, ref.frame).placements(self.tracks, len(self.grid))[0]
            return Attachment(None, first @ ref.offset.matrix())
        return self.attachment(ref.subject, ref.frame).then(ref.offset.matrix())

    def axis(self, subject: str) -> np.ndarray:
        kind = self.types.get(subject)
        return np.asarray(kind.axis if kind is not None else (0.0, 0.0, 1.0), dtype=float)

    def values(self, c) -> np.ndarray:
        """The values (n, k) of constraint ``c`` (subjects already bound) on the grid."""
        obj, n, q = c.obj, len(self.grid), c.obj.quantity
        if c.region.kind is RegionKind.CLEARANCE:
            return self.clearance(c)
        if q is Quantity.POSITION:
            return point_values(self.attachment(obj.subject, obj.frame), self.region_frame(c.region.frame),
                                self.tracks, n)
        if q is Quantity.ORIENTATION:
            point, frame = self.attachment(obj.subject, obj.frame), self.region_frame(c.region.frame)
            if c.region.kind is RegionKind.CUBE:
                return rotation_values(point, frame, self.tracks, n)
            return axis_values(point, self.axis(obj.subject), frame, self.tracks, n)
        if q is Quantity.VELOCITY:
            return velocity_values(self.attachment(obj.subject, obj.frame), self.region_frame(c.region.frame),
                                   self.tracks, self.grid, VELOCITY_SMOOTHING)
        if q is Quantity.FORCE:
            if obj.subject not in self.forces:
                raise InputError(f"{self.source}: no wrench recorded for {obj.subject}")
            raw = self.forces[obj.subject]
        else:
            if obj.subject not in self.joints:
                raise InputError(f"{self.source}: no joint states recorded for {obj.subject}")
            raw = self.joints[obj.subject]
            if obj.indices is not None:
                if max(obj.indices) >= raw.shape[1]:
                    raise InputError(f"{self.source}: {obj} selects joint {max(obj.indices)} of {raw.shape[1]}")
                raw = raw[:, list(obj.indices)]
            return raw
        return in_frame(raw, self.region_frame(c.region.frame).placements(self.tracks, n))


    def clearance(self, c) -> np.ndarray:
        """D − the least distance of the recorded subject's knowledge-base shapes (on its pose
        track) to the scene's obstacles and lying objects that are not recorded subjects,
        as (n, 1); InputError without a scene (a demonstration records no obstacles)."""
        subject = c.obj.subject
        if self.scene is None:
            raise InputError(f"{self.source}: a Clearance needs the scene's obstacles, which a demonstration does "
                             "not record (give the scene it was made in)")
        kind = self.types.get(subject)
        if kind is None or subject not in self.tracks:
            raise InputError(f"{self.source}: no pose and shape recorded for {subject}")
        body = [(Attachment(subject, p.pose.matrix()), coal_shape(p.shape, p.size)) for p in kind.geometry]
        obstacles = obstacles_of(self.scene, set(self.tracks))
        return clearance_values(float(c.region.param("d")), body, obstacles, self.tracks, len(self.grid))[:, None]


def _bound(c, bindings: dict[str, str]):
    obj = replace(c.obj, subject=bindings.get(c.obj.subject, c.obj.subject))
    frame = c.region.frame
    if frame.subject is not None:
        frame = replace(frame, subject=bindings.get(frame.subject, frame.subject))
    return replace(c, obj=obj, region=replace(c.region, frame=frame))


def recording_traces(tdcsp: TDCSP, subjects: RecordedSubjects, bindings: dict[str, str]) -> list[ConstraintTrace]:
    """Traces of every domain constraint of ``tdcsp`` (arcs and conditions) on a
    demonstration, strategy parameters bound to recorded subjects by ``bindings``; a
    constraint whose data is not recorded is not evaluated (the note says why)."""
    traces = []
    for key, c in keyed_constraints(tdcsp):
        bound = _bound(c, bindings)
        try:
            values = subjects.values(bound)
        except InputError as exc:
            traces.append(ConstraintTrace(key, c, None, str(exc).split(": ", 1)[-1]))
            continue
        distance = values[:, 0] if c.region.kind is RegionKind.CLEARANCE else signed_distance(c, values)
        traces.append(ConstraintTrace(key, c, distance))
    return traces
