"""Verification of a trajectory or a recording against a strategy (§VII eq. 3, §IX).

:func:`verify_trajectory` checks a planned trajectory on the check grid of
:mod:`stratgraph_cli.verify.sampling` (a time grid, the samples, and motion steps that
bound how far anything moves between two checks): the start against the scene's, the
pick-ups it claims against the strategy and the scene, the lying objects against their
supports, kinematics and collisions at every grid point (each in the scene of its
pick-up phase), every domain constraint of the TDCSP, joint position and velocity
limits, and a consistent node-time assignment (the claimed node times are tried first,
not trusted). :func:`verify_recording` does the same for a recorded run (joint states
of the robot's joints) or, without robot joints, for a demonstration of recorded
subject poses (and wrenches, joint values), which monitors an execution against a
strategy. The judge shares no code with the planner.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from stratgraph_cli.errors import InputError
from stratgraph_cli.formats.subjects import ROBOT_JOINT_STATES_TOPIC
from stratgraph_cli.model.tdcsp import TDCSP
from stratgraph_cli.verify.cache import IdentityCache
from stratgraph_cli.verify.limits import check_resolution, check_samples
from stratgraph_cli.verify.motion import MotionBound, frame_points, geometry_points, motion_bound
from stratgraph_cli.world.phases import phase_slices, scene_phases
from stratgraph_cli.verify.recorded import RecordedSubjects, recording_grid, recording_traces
from stratgraph_cli.verify.report import Report
from stratgraph_cli.verify.robot_checks import (collision_issues, collision_sweep, joint_limit_issues,
                                                velocity_issues)
from stratgraph_cli.verify.robot_values import RobotConstraints, SubjectFrames
from stratgraph_cli.verify.sampling import DEFAULT_RESOLUTION, check_times, fine_grid
from stratgraph_cli.world.phases import interpolate, robot_columns
from stratgraph_cli.verify.values import ConstraintTrace
from stratgraph_cli.verify.verdict import judge, node_name
from stratgraph_cli.verify.slips import recorded_phases
from stratgraph_cli.verify.world_checks import (pick_up_issues, pick_up_timing_issues, resting_issues,
                                                start_issues)

#: Default subject of the joint states of a recorded run (topic ``/joint_states``).
JOINT_STATES_TOPIC = ROBOT_JOINT_STATES_TOPIC
JOINT_STATES_SUBJECT = "robot"

#: Constraints resolved per (TDCSP, robot, scene), scenes after pick-ups per scene, motion
#: bounds per collision world: the planner's gate verifies every piece it plans against
#: the same objects. An entry is keyed by identity and a content stamp.
_CONSTRAINTS = IdentityCache()
_PHASES = IdentityCache()
_BOUNDS = IdentityCache()


def _tdcsp_stamp(tdcsp: TDCSP) -> tuple:
    return tuple(tdcsp.arcs), tuple(tdcsp.conditions), tuple(tdcsp.parameters.items())


def _scene_stamp(scene) -> tuple:
    return tuple(scene.objects.items()), tuple(scene.bindings.items())


def robot_constraints(tdcsp: TDCSP, robot, scene, origin=None) -> RobotConstraints:
    """The TDCSP's constraints resolved on ``robot`` in ``scene`` (a phase of a run that
    began in ``origin``, default ``scene``; reused while the objects are the same and
    unchanged)."""
    origin = scene if origin is None else origin
    return _CONSTRAINTS.get((tdcsp, robot, scene, origin), (_tdcsp_stamp(tdcsp), _scene_stamp(scene)),
                            lambda: RobotConstraints(tdcsp, robot, scene, origin))


def _scene_phases(scene, pick_ups) -> list:
    """:func:`~stratgraph_cli.world.phases.scene_phases`, reused for the same scene and pick-ups."""
    pick_ups = tuple(pick_ups)
    return _PHASES.get((scene,), (pick_ups, _scene_stamp(scene)), lambda: scene_phases(scene, pick_ups))


def _bound(tdcsp: TDCSP, phases) -> MotionBound:
    """The motion bound of the robot carrying, in any phase, its held objects and the
    frames the constraints read (the points of every phase together: conservative)."""
    robot = phases[0][1].robot
    worlds = tuple(scene.collision_world() for _, scene in phases)

    def build() -> MotionBound:
        own = robot.geometry.ngeoms
        points = []
        for k, (_, scene) in enumerate(phases):
            placed = geometry_points(worlds[k].geometry)
            points += placed if k == 0 else placed[own:]
            points += frame_points(robot.model, [(a.key, a.local) for a in
                                                 robot_constraints(tdcsp, robot, scene).attachments])
        return motion_bound(robot.model, points, robot.lower, robot.upper)

    return _BOUNDS.get((tdcsp, *worlds), (_tdcsp_stamp(tdcsp),), build)


def _finish(report: Report, found: bool) -> None:
    report.consistent = found and not report.issues and not report.unchecked


def verify_trajectory(trajectory, tdcsp: TDCSP, robot, scene, resolution: float = DEFAULT_RESOLUTION,
                      source: str = "<trajectory>", start: np.ndarray | None = None,
                      origin: float | None = None) -> Report:
    """Verify a :class:`~stratgraph_cli.formats.trajectory.Trajectory` of ``robot`` in ``scene``
    against ``tdcsp`` at grid step ``resolution`` (s); the trajectory must begin at
    ``start`` (full configuration; default the scene's start). Node windows count from
    ``origin`` (s on the trajectory's clock; default its first sample): a piece of a
    strategy that begins later, on the strategy's clock, passes 0."""
    return verify_with(trajectory, tdcsp, robot, scene, resolution, source, start, origin=origin)


def verify_with(trajectory, tdcsp: TDCSP, robot, scene, resolution: float, source: str,
                start: np.ndarray | None, inherited: int = 0, origin: float | None = None) -> Report:
    """:func:`verify_trajectory`; the first ``inherited`` pick-ups (in time order) were made
    before the trajectory begins and are checked by the caller (a branch's)."""
    check_resolution(resolution)
    times = np.asarray(trajectory.times, dtype=float)
    check_samples(len(times), source)
    claimed = dict(trajectory.node_times)
    columns = robot_columns(robot, trajectory.joint_names, source)
    samples = np.tile(np.asarray(scene.start, dtype=float), (len(times), 1))
    samples[:, columns] = trajectory.positions
    phases = _scene_phases(scene, trajectory.pick_ups)
    inner = check_times(times, samples, _bound(tdcsp, phases))
    grid = fine_grid(times, resolution, list(claimed.values()), inner, source)
    configs = interpolate(times, samples, grid)
    report = Report(source, tdcsp.strategy, "trajectory", robot.name, str(scene.path), resolution, len(grid),
                    float(grid[0]), float(grid[-1]))
    if trajectory.scene and Path(trajectory.scene).resolve() != Path(scene.path).resolve():
        report.notes.append(f"the trajectory names scene {trajectory.scene}; it is judged in {scene.path}")
    report.notes += _input_notes(trajectory, tdcsp, robot)
    expected = np.asarray(scene.start if start is None else start, dtype=float)
    report.issues += start_issues(robot, expected, columns, trajectory.positions[0], float(times[0]))
    report.issues += resting_issues(scene, float(times[0]))
    frames = SubjectFrames(tdcsp, robot, scene)
    ordered = sorted(trajectory.pick_ups, key=lambda p: p.time)
    for (_, before), pick in list(zip(phases, ordered))[inherited:]:
        inside = times[0] - 1e-9 <= pick.time <= times[-1] + 1e-9
        q = interpolate(times, samples, np.array([pick.time]))[0] if inside else None
        report.issues += pick_up_issues(pick, before, tdcsp, frames, q)
    traces = _phased_traces(report, tdcsp, phases, grid, configs)
    report.issues += joint_limit_issues(robot, grid, configs, columns)
    report.issues += velocity_issues(robot, times, trajectory.positions, columns)
    assignment = judge(report, tdcsp, grid, traces, claimed or None, origin)
    if assignment is not None:
        report.issues += pick_up_timing_issues(ordered[inherited:], tdcsp, frames, assignment, resolution)
    _finish(report, assignment is not None)
    return report


def _input_notes(trajectory, tdcsp: TDCSP, robot) -> list[str]:
    """What the trajectory leaves out or names in vain: joints it has no column for (held
    at the start configuration) and node times of nodes the strategy does not have."""
    notes = []
    given = set(trajectory.joint_names)
    absent = [n for n in robot.joint_names if n not in given and n not in robot.mimic_joints
              and n not in robot.locked_joints]
    if absent:
        notes.append(f"no positions for joint(s) {', '.join(absent[:5])}{' …' if len(absent) > 5 else ''}: "
                     f"judged at the start configuration")
    nodes = {node_name(v) for v in tdcsp.variables}
    unknown = sorted(n for n in trajectory.node_times if n not in nodes)
    if unknown:
        notes.append(f"node_times names {', '.join(unknown[:5])}{' …' if len(unknown) > 5 else ''}, "
                     f"which {tdcsp.strategy} has no node of: ignored")
    return notes


def _phased_traces(report: Report, tdcsp: TDCSP, phases, grid: np.ndarray, configs: np.ndarray,
                   forces: dict[str, np.ndarray] | None = None) -> list[ConstraintTrace]:
    """Constraint traces and collision issues, each grid slice in the scene of its phase."""
    merged: list[ConstraintTrace] | None = None
    for part, scene in phase_slices(grid, phases):
        sliced = {k: v[part] for k, v in (forces or {}).items()}
        compiled = robot_constraints(tdcsp, scene.robot, scene, phases[0][1])
        colliding, tracks = collision_sweep(scene.collision_world(), configs[part], compiled.frames)
        traces = compiled.traces(grid[part], configs[part], tracks, sliced)
        report.issues += collision_issues(scene, grid[part], configs[part], colliding)
        if merged is None:
            merged = traces
            continue
        for into, more in zip(merged, traces):
            if into.distance is not None and more.distance is not None:
                into.distance = np.concatenate([into.distance, more.distance])
            elif more.distance is None:
                into.distance, into.note = None, more.note
    return merged or []


def recording_metadata(path: str | Path) -> dict[str, str]:
    """The ``stratgraph`` metadata record of an MCAP written by ``stratgraph export`` (robot,
    scene, strategy), or an empty dict."""
    from mcap.reader import make_reader

    try:
        with open(path, "rb") as stream:
            for record in make_reader(stream).iter_metadata():
                if record.name == "stratgraph":
                    return dict(record.metadata)
    except Exception:  # an unreadable file is reported by read_recording, naming the cause
        return {}
    return {}


def robot_joint_tracks(recording, robot) -> tuple[list, list[str]]:
    """The recording's joint series of ``robot``'s joints (each cut down to those joints),
    and the names of the recorded joints the robot does not have."""
    from dataclasses import replace

    known = set(robot.joint_names)
    tracks, unknown = [], []
    for track in recording.tracks.values():
        series = track.joints
        if series is None or not known.intersection(series.names):
            continue
        keep = [k for k, name in enumerate(series.names) if name in known]
        unknown += [name for name in series.names if name not in known]
        tracks.append(replace(series, names=tuple(series.names[k] for k in keep), positions=series.positions[:, keep]))
    return tracks, unknown


def verify_recording(recording, tdcsp: TDCSP, kb, robot=None, scene=None, resolution: float | None = DEFAULT_RESOLUTION,
                     source: str | None = None, bindings: dict[str, str] | None = None, pick_ups=()) -> Report:
    """Verify a :class:`~stratgraph_cli.formats.mcap_reader.Recording` against ``tdcsp``.

    With a ``robot`` whose joints the recording has (a recorded run): configurations
    from the joint states (other joints at the scene's start), the checks of
    :func:`verify_trajectory`, forces from recorded wrenches, objects picked up as
    ``pick_ups`` (:class:`~stratgraph_cli.formats.trajectory.PickUp`) says. Otherwise (a
    demonstration): the strategy's parameters are recorded subjects of the same name
    (or as ``bindings`` says: parameter → subject) and constraints are evaluated on
    their poses, wrenches and joint values; ``resolution`` None keeps the recording's rate.
    """
    if resolution is not None:
        check_resolution(resolution)
    source = source or str(recording.path)
    tracks, unknown = robot_joint_tracks(recording, robot) if robot is not None else ([], [])
    if tracks:
        report = _verify_robot_recording(recording, tracks, tdcsp, robot, scene, resolution, source, pick_ups)
        if unknown:
            report.notes.append(f"recorded joints that {robot.name} does not have were ignored: {', '.join(unknown)}")
        return report
    return _verify_subject_recording(recording, tdcsp, kb, dict(bindings or {}), resolution, source, scene)


def _verify_robot_recording(recording, tracks, tdcsp, robot, scene, resolution, source, pick_ups) -> Report:
    lo = max(float(t.times[0]) for t in tracks)
    hi = min(float(t.times[-1]) for t in tracks)
    if hi < lo:
        raise InputError(f"{source}: the joint-state topics do not overlap in time")
    stamps = np.unique(np.concatenate([t.times for t in tracks]))
    stamps = stamps[(stamps >= lo) & (stamps <= hi)]
    check_samples(len(stamps), source)
    resolution = resolution if resolution is not None else DEFAULT_RESOLUTION
    names: list[str] = [name for track in tracks for name in track.names]
    columns = robot_columns(robot, names, source)
    samples = np.tile(np.asarray(scene.start, dtype=float), (len(stamps), 1))
    for track in tracks:
        samples[:, robot_columns(robot, track.names, source)] = interpolate(track.times, track.positions, stamps)
    # the objects where the recording saw them (pushed while lying, slipping or turning in the hand)
    phases = recorded_phases(scene, recording, robot, pick_ups, stamps, samples)
    grid = fine_grid(stamps, resolution, (), check_times(stamps, samples, _bound(tdcsp, phases)), source)
    configs = interpolate(stamps, samples, grid)
    forces = {subject: interpolate(t.wrench.times, t.wrench.forces, grid)
              for subject, t in recording.tracks.items() if t.wrench is not None}
    report = Report(source, tdcsp.strategy, "robot recording", robot.name, str(scene.path), resolution,
                    len(grid), float(grid[0]), float(grid[-1]))
    report.issues += resting_issues(scene, float(grid[0]))
    traces = _phased_traces(report, tdcsp, phases, grid, configs, forces)
    report.issues += joint_limit_issues(robot, grid, configs, columns)
    report.issues += velocity_issues(robot, stamps, samples[:, columns], columns)
    _finish(report, judge(report, tdcsp, grid, traces, None) is not None)
    return report


def _verify_subject_recording(recording, tdcsp, kb, bindings, resolution, source, scene=None) -> Report:
    types = {bindings.get(p, p): t for p, t in tdcsp.parameters.items()}
    for subject in types:
        if subject not in recording.tracks:
            raise InputError(f"{source}: strategy parameter {subject} is not recorded "
                             f"(recorded: {', '.join(recording.tracks) or 'nothing'}; map a topic with --map TOPIC={subject})")
    grid = recording_grid(recording, resolution)
    step = float(np.median(np.diff(grid))) if len(grid) > 1 else (resolution or DEFAULT_RESOLUTION)
    traces = recording_traces(tdcsp, RecordedSubjects(recording, grid, types, kb, scene), bindings)
    report = Report(source, tdcsp.strategy, "subject recording", None, None,
                    resolution if resolution is not None else step, len(grid), float(grid[0]), float(grid[-1]))
    _finish(report, judge(report, tdcsp, grid, traces, None) is not None)
    return report
