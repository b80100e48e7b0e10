"""verify on planned and deliberately broken pour-in trajectories of the kuka-schunk: the
plan is accepted; a tilt out of the bottle's cone, a collision, a joint-limit and a
velocity violation and swapped segments are rejected with what, where and by how much.
Ground truth for every break comes from the scene's own kinematics (Scene.frame_pose,
Scene.collisions), not from the verifier's evaluators."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from stratgraph_cli.verify import robot_checks, verify_trajectory
from stratgraph_cli.verify.sampling import fine_grid

from verify_data import POUR_IN


def _bump(trajectory, joint: str, amplitude: float, start: float, end: float) -> np.ndarray:
    """Add a smooth bump (rad) to one joint over [start, end] s; the mask of samples changed."""
    t = trajectory.times
    mask = (t > start) & (t < end)
    k = trajectory.joint_names.index(joint)
    trajectory.positions[mask, k] += amplitude * np.sin(np.pi * (t[mask] - start) / (end - start)) ** 2
    return mask


def _tilt_deg(scene, q: np.ndarray) -> float:
    """Angle (deg) between the bottle's axis and the world's +z, from the scene's own FK."""
    pose = scene.frame_pose("bottle", None, q)
    axis = pose[:3, :3] @ np.array(scene.object("bottle").type.axis)
    return math.degrees(math.acos(np.clip(axis[2] / np.linalg.norm(axis), -1, 1)))


def _line_of(text: str, after: str, containing: str) -> int:
    lines = text.splitlines()
    start = next(i for i, line in enumerate(lines) if after in line)
    return next(i for i in range(start, len(lines)) if containing in lines[i]) + 1


def test_the_planned_pour_in_is_consistent(planned, tdcsp, robot, scene):
    report = verify_trajectory(planned, tdcsp, robot, scene)
    assert report.consistent and report.exit_code == 0, report.to_dict()["issues"]
    assert report.issues == [] and report.unchecked == []
    assert report.claimed_consistent is True
    assert report.checked_constraints == sum(len(a.constraints) for a in tdcsp.arcs)
    assert set(report.node_times) == set(planned.node_times)
    times = [report.node_times[n] for n in ("s", "above", "tilted", "t")]
    assert times == sorted(times) and times[0] == planned.times[0] and times[-1] == pytest.approx(planned.times[-1])
    assert report.node_times["tilted"] - report.node_times["above"] >= 0.5 - 1e-6
    assert report.samples > 3 * len(planned.times)  # 5 ms grid, finer than the plan's output


def test_claimed_node_times_are_tried_but_not_trusted(trajectory, tdcsp, robot, scene):
    trajectory.node_times["tilted"] = 0.5 * trajectory.node_times["above"]  # before `above`: impossible
    report = verify_trajectory(trajectory, tdcsp, robot, scene)
    assert report.consistent
    assert report.claimed_consistent is False
    assert report.node_times["tilted"] > report.node_times["above"]


def test_the_grid_ends_at_the_last_sample_even_a_hair_past_a_grid_step():
    # a target placed 1 µs into its window at 3 s: the grid point 3.0 gives way to the sample
    grid = fine_grid(np.array([0.0, 1.2, 3.000000999549]), 0.005)
    assert grid[-1] == 3.000000999549 and grid[0] == 0.0
    assert np.all(np.diff(grid) > 1e-6) and len(grid) == 601


def test_claimed_times_at_a_trajectory_end_just_past_a_grid_step_are_consistent(trajectory, tdcsp, robot, scene):
    # slowed down by < 5 ms to end 0.999549 µs past a step of the 5 ms grid, the target's
    # time written to the µs (3.000001 s for an end at 3.000000999549 s: 0.45 ns apart)
    end = trajectory.times[-1]
    stretched = (math.ceil(end / 0.005) * 0.005 + 0.999549e-6) / end
    trajectory.times = trajectory.times * stretched
    trajectory.node_times = {n: t * stretched for n, t in trajectory.node_times.items()}
    trajectory.node_times["t"] = round(trajectory.times[-1], 6)
    report = verify_trajectory(trajectory, tdcsp, robot, scene)
    assert report.consistent and report.claimed_consistent is True


def test_a_tilt_out_of_the_bottles_cone_is_named_with_its_line_and_time(trajectory, tdcsp, robot, scene):
    ready, above = trajectory.node_times["BringOver/cup_ready"], trajectory.node_times["above"]
    # inside the arc cup_ready -> above (bottle upright within 30°)
    start, end = ready + 0.2 * (above - ready), ready + 0.8 * (above - ready)
    untouched = trajectory.positions.copy()
    for joint, amplitude in (("H1_a5", 1.2), ("H1_a6", -1.2), ("H1_a5", -1.2), ("H1_a6", 1.2)):
        trajectory.positions = untouched.copy()
        mask = _bump(trajectory, joint, amplitude, start, end)
        tilts = [_tilt_deg(scene, _full(robot, scene, trajectory, i)) for i in np.flatnonzero(mask)]
        if max(tilts) > 36.0:
            break
    else:
        pytest.fail("no bump tilted the bottle beyond its cone")
    report = verify_trajectory(trajectory, tdcsp, robot, scene)
    assert not report.consistent and report.exit_code == 1
    broken = [i for i in report.issues if i.kind == "constraint" and i.what.startswith("bottle.q in Cone(a0 = 0 deg, a1 = 30 deg")]
    assert broken, report.to_dict()["issues"]
    issue = broken[0]
    assert start <= issue.start <= issue.end <= end
    assert issue.arc == "BringOver/cup_ready -> above"
    line = _line_of(POUR_IN.read_text(), "cup_ready -> above", "bottle.q in Cone")
    assert issue.source.endswith(f"pour_in.sg:{line}")
    # by how much: the largest angle outside the 30° cone, as the scene's FK measures it
    assert math.degrees(issue.amount) == pytest.approx(max(tilts) - 30.0, abs=1.0)
    unplaced = report.first("unplaced")
    assert unplaced is not None and "bottle.q in Cone" in unplaced.detail


def _full(robot, scene, trajectory, i: int) -> np.ndarray:
    q = np.array(scene.start, dtype=float)
    for name, value in zip(trajectory.joint_names, trajectory.positions[i]):
        q[robot.q_index(name)] = value
    return q


def test_an_arm_driven_into_the_scene_is_a_collision_with_the_pair_and_time(trajectory, tdcsp, robot, scene,
                                                                           monkeypatch):
    t_end = trajectory.times[-1]
    start, end = 0.3 * t_end, 0.6 * t_end
    untouched = trajectory.positions.copy()
    for joint, amplitude in (("H1_a2", 1.4), ("H1_a2", -1.4), ("H2_a2", 1.4), ("H1_a1", -1.6), ("H1_a1", 1.6)):
        trajectory.positions = untouched.copy()
        mask = _bump(trajectory, joint, amplitude, start, end)
        configs = [_full(robot, scene, trajectory, i) for i in np.flatnonzero(mask)]
        truth = {tuple(sorted(p)) for q in configs if scene.in_collision(q) for p in scene.collisions(q)}
        if truth:
            break
    else:
        pytest.fail("no bump produced a collision")
    report = verify_trajectory(trajectory, tdcsp, robot, scene)
    assert not report.consistent
    found = [i for i in report.issues if i.kind == "collision"]
    assert found
    reported = {tuple(sorted(i.what.split(" – "))) for i in found}
    # the pairs are named at up to NAMED_PER_RUN checks of a run of colliding checks: with
    # a check at every one, every pair colliding at a sample (and the grid in between) is
    monkeypatch.setattr(robot_checks, "NAMED_PER_RUN", 10**9)
    every = {tuple(sorted(i.what.split(" – "))) for i in verify_trajectory(trajectory, tdcsp, robot, scene).issues
             if i.kind == "collision"}
    assert truth <= every
    assert reported <= every  # the default names some of them, none that does not collide
    for issue in found:
        assert start <= issue.start <= issue.end <= end
        q = np.array(scene.start, dtype=float)  # the configuration at the issue's start, interpolated
        for k, name in enumerate(trajectory.joint_names):
            q[robot.q_index(name)] = np.interp(issue.start, trajectory.times, trajectory.positions[:, k])
        assert tuple(sorted(issue.what.split(" – "))) in {tuple(sorted(p)) for p in scene.collisions(q)}


def test_a_joint_beyond_its_limit_is_reported_with_the_excess(trajectory, tdcsp, robot, scene):
    k = trajectory.joint_names.index("H2_a4")
    upper = robot.upper[robot.q_index("H2_a4")]
    t = trajectory.times
    mask = (t >= 1.0) & (t <= 1.5)
    trajectory.positions[mask, k] = upper + 0.2
    report = verify_trajectory(trajectory, tdcsp, robot, scene)
    assert not report.consistent
    (issue,) = [i for i in report.issues if i.kind == "joint limit"]
    assert issue.what == "H2_a4" and issue.amount == pytest.approx(0.2, abs=1e-6)
    first, last = np.flatnonzero(mask)[[0, -1]]
    # on the grid, the limit is crossed between the last untouched sample and the first moved one
    assert t[first - 1] < issue.start <= t[first] and t[last] <= issue.end < t[last + 1]


def test_a_jump_faster_than_the_velocity_limit_is_reported(trajectory, tdcsp, robot, scene):
    k = trajectory.joint_names.index("H2_a1")
    i = len(trajectory.times) // 3
    trajectory.positions[i, k] += 0.3  # one sample off by 0.3 rad: > 10 rad/s at the plan's step
    report = verify_trajectory(trajectory, tdcsp, robot, scene)
    assert not report.consistent
    issues = [x for x in report.issues if x.kind == "velocity limit"]
    assert {x.what for x in issues} == {"H2_a1"}
    limit = robot.velocity_limits[robot.q_index("H2_a1")]
    t, p = trajectory.times, trajectory.positions[:, k]
    speeds = [abs(p[j + 1] - p[j]) / (t[j + 1] - t[j]) for j in (i - 1, i)]
    (issue,) = issues
    assert issue.start == pytest.approx(t[i - 1]) and issue.end == pytest.approx(t[i + 1])
    assert issue.amount == pytest.approx(max(speeds) - limit, rel=1e-6)


def test_swapped_segments_break_the_order_and_no_node_times_fit(trajectory, tdcsp, robot, scene):
    nodes, t = trajectory.node_times, trajectory.times
    a, b, c = (int(np.argmin(np.abs(t - nodes[n]))) for n in ("above", "tilted", "t"))
    p = trajectory.positions
    # the tilt (above -> tilted) and the way back (tilted -> t) in the other order
    trajectory.positions = np.concatenate([p[:a], p[b:c], p[a:b], p[c:]])
    report = verify_trajectory(trajectory, tdcsp, robot, scene)
    assert not report.consistent and report.node_times is None
    assert report.claimed_consistent is False
    unplaced = report.first("unplaced")
    assert unplaced is not None and unplaced.detail


def test_velocity_constraints_use_the_motion_and_a_force_makes_the_verdict_unverified(planned, robot, scene, tmp_path):
    from stratgraph_cli.lang.compiler import load_tdcsp

    # the bottle's fastest speed, measured on a 1 ms grid (finer than the verifier's 5 ms:
    # the bottle's path is curved between joint-space samples, so chords shorten it)
    grid = np.arange(planned.times[0], planned.times[-1], 0.001)
    joints = np.column_stack([np.interp(grid, planned.times, planned.positions[:, k])
                              for k in range(planned.positions.shape[1])])
    fine = replace(planned, times=grid, positions=joints)
    points = np.array([scene.frame_pose("bottle", None, _full(robot, scene, fine, i))[:3, 3] for i in range(len(grid))])
    fastest = float(np.max(np.linalg.norm(np.diff(points, axis=0), axis=1) / np.diff(grid)))  # m/s

    def strategy(limit: float):
        source = tmp_path / f"speed_{limit:.4f}.sg"
        source.write_text('use Bottle from "objects"\n'
                          "strategy Speed(bottle: Bottle) {\n    start s\n    target t\n"
                          "    s -> t [0 s, 100 s] {\n"
                          f"        bottle.v in Sphere(r0 = 0 mm/s, r1 = {limit * 1000:.1f} mm/s) at world\n"
                          "        F1.f in Sphere(r0 = 0 N, r1 = 10 N) at world\n    }\n}\n")
        return load_tdcsp(source)

    slow_enough = verify_trajectory(planned, strategy(1.5 * fastest), robot, scene)
    # nothing is wrong, but a force cannot be evaluated on a trajectory: unverified, not consistent
    assert not slow_enough.issues and slow_enough.node_times is not None
    assert slow_enough.verdict == "unverified" and not slow_enough.consistent and slow_enough.exit_code == 1
    assert len(slow_enough.unchecked) == 1 and "F1.f" in slow_enough.unchecked[0]
    assert "no force model" in slow_enough.unchecked[0]
    too_fast = verify_trajectory(planned, strategy(0.5 * fastest), robot, scene)
    assert not too_fast.consistent and too_fast.verdict == "inconsistent"
    issue = next(i for i in too_fast.issues if i.kind == "constraint")
    assert issue.what.startswith("bottle.v in Sphere") and issue.unit == "m/s"
    # the excess is at most the fastest speed less the limit: the 1 ms chords fall short of
    # the peak by a hair where a motion speeds up to its end (the last chord ends before
    # it), so the reference is good to 0.1 %, not to the µm/s
    assert 0.0 < issue.amount <= 0.5 * fastest * 1.001


def test_a_path_too_short_for_the_strategys_intervals_is_explained_by_them(planned, robot, scene, tmp_path):
    from stratgraph_cli.lang.compiler import load_tdcsp

    source = tmp_path / "slow.sg"
    source.write_text('use Bottle from "objects"\n'
                      "strategy Slow(bottle: Bottle) {\n    start s\n    target t\n    node m\n"
                      "    s -> m [0 s, 1 s] { }\n    m -> t [100 s, 200 s] { }\n}\n")
    report = verify_trajectory(planned, load_tdcsp(source), robot, scene)
    assert not report.consistent
    detail = report.first("unplaced").detail
    assert "temporal constraints alone" in detail and "m -> t" in detail and "the path's end" in detail
