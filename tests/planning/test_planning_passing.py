"""Velocity constraints at a node instant: the planned path passes the node with one
velocity, inside every region active there — a stop where they all hold zero, else a
motion in their directions — so verify accepts the plan without a gate."""

from __future__ import annotations

import numpy as np
import pytest

from stratgraph_cli.lang.compiler import load_tdcsp
from stratgraph_cli.planning import plan
from stratgraph_cli.planning.passing import PASSING
from stratgraph_cli.verify import verify_trajectory

NODE = """
strategy Passing {{
    start s
    node m {{
        H1.r in Sphere(r0 = 0 mm, r1 = 30 mm) at world * Pose(xyz = [450 mm, 0 mm, 400 mm], rpy = [0 deg, 0 deg, 0 deg])
        {velocity}
    }}
    target t {{
        H1.r in Sphere(r0 = 0 mm, r1 = 30 mm) at world * Pose(xyz = [450 mm, 0 mm, 550 mm], rpy = [0 deg, 0 deg, 0 deg])
    }}
    s -> m [0.5 s, 8 s]
    m -> t [0.5 s, 8 s]
}}
"""
#: sideways (across -y) at most 20 mm/s: a stop meets it
HEADING = ("H1.v in Cylinder(r0 = 0 mm/s, r1 = 20 mm/s, h = 2000 mm/s) at world * "
           "Pose(xyz = [0 mm, 0 mm, 0 mm], rpy = [90 deg, 0 deg, 0 deg])")
#: upwards at 50 mm/s or more, sideways at most 20 mm/s: only a motion meets it
RISING = ("H1.v in Sphere(r0 = 50 mm/s, r1 = 1000 mm/s) at world\n"
          "        H1.v in Cylinder(r0 = 0 mm/s, r1 = 20 mm/s, h = 1000 mm/s) at world")


def _hand_velocity(panda, scene, trajectory, i: int, j: int) -> np.ndarray:
    """The hand's world velocity (m/s) from sample i to sample j."""
    a, b = (scene.frame_pose("H1", None, trajectory.positions[k])[:3, 3] for k in (i, j))
    return (b - a) / (trajectory.times[j] - trajectory.times[i])


@pytest.mark.parametrize("velocity", [HEADING, RISING], ids=["a stop", "a motion"])
def test_a_node_velocity_is_met_without_the_gate(tmp_path, panda, panda_scene, velocity):
    path = tmp_path / "passing.sg"
    path.write_text(NODE.format(velocity=velocity))
    tdcsp = load_tdcsp(path)
    for seed in range(3):
        trajectory = plan(tdcsp, panda, panda_scene, seed=seed, timeout=30)
        report = verify_trajectory(trajectory, tdcsp, panda, panda_scene)
        assert report.consistent, (seed, report.first_issue())
        # the hand has one velocity at m: the same on the way in and on the way out
        i = int(np.argmin(abs(trajectory.times - trajectory.node_times["m"])))
        assert trajectory.times[i + 1] - trajectory.times[i] == pytest.approx(PASSING, abs=1e-9)
        arriving = _hand_velocity(panda, panda_scene, trajectory, i - 1, i)
        leaving = _hand_velocity(panda, panda_scene, trajectory, i, i + 1)
        assert np.allclose(arriving, leaving, atol=1e-3)
        speed = float(np.linalg.norm(leaving))
        if velocity == RISING:
            assert 0.05 <= speed <= 1.0 and np.hypot(*leaving[:2]) <= 0.02
        else:
            assert speed == 0.0  # a stop


def test_at_a_piece_boundary_the_piece_passing_its_start_sets_the_velocity():
    from stratgraph_cli.planning.planner import PieceResult, _assemble

    def piece(times, start):
        times = np.asarray(times, dtype=float)
        configs = np.column_stack((start + times, np.zeros(len(times))))
        return PieceResult(None, times, configs, {}, 0, (0, 0))

    first = piece([0.0, 0.02, 0.5 - 1e-5, 0.5], 0.0)  # a sample 10 µs before its end
    second = piece([0.5, 0.5 + PASSING, 0.52], 0.0)  # passes its start with one velocity
    times, configs, _ = _assemble([first, second])
    assert times.tolist() == [0.0, 0.02, 0.5, 0.5 + PASSING, 0.52]
    assert len(configs) == len(times)
    # without a passing sample after the boundary, every sample of the first piece stays
    times, _, _ = _assemble([first, piece([0.5, 0.52], 0.0)])
    assert times.tolist() == [0.0, 0.02, 0.5 - 1e-5, 0.5, 0.52]


#: m's own region holds a stop (and only slow motions sideways), the arc into m asks for
#: 50 mm/s or more up to m: m is passed with one velocity that meets both
ARRIVING = NODE.format(velocity=HEADING).replace("m -> t [0.5 s, 8 s]", "m -> t [0.2 s, 8 s]").replace(
    "    s -> m [0.5 s, 8 s]\n", """    s -> m [0.2 s, 8 s] {
        H1.v in Sphere(r0 = 50 mm/s, r1 = 1000 mm/s) at world
    }
""")


def test_at_a_piece_boundary_the_arriving_arcs_velocity_holds_without_the_gate(tmp_path, panda, panda_scene):
    from stratgraph_cli.lang.compiler import compile_file
    from stratgraph_cli.model.expand import expand
    from stratgraph_cli.model.lower import lower
    from stratgraph_cli.planning import planning_pieces

    path = tmp_path / "arriving.sg"
    path.write_text(ARRIVING)
    result = compile_file(path)
    graph = expand(result.strategies["Passing"], result.available)
    tdcsp, pieces = lower(graph), planning_pieces(graph)
    assert [(p.start, p.target) for p in pieces] == [("s", "m.out"), ("m", "t.out")]  # cut at m
    for seed in range(3):
        trajectory = plan(tdcsp, panda, panda_scene, seed=seed, timeout=30, pieces=pieces)  # no gate
        report = verify_trajectory(trajectory, tdcsp, panda, panda_scene)
        assert report.consistent, (seed, report.first_issue())


def test_a_sample_just_before_a_passed_node_gives_way_so_the_motion_into_it_keeps_its_velocity(tmp_path, panda,
                                                                                              panda_scene):
    from stratgraph_cli.planning.passing import GIVE_WAY, NodePassing
    from stratgraph_cli.planning.space import PlanningSpace
    from stratgraph_cli.planning.velocity import velocity_constraints

    path = tmp_path / "passing.sg"
    path.write_text(NODE.format(velocity=HEADING))  # m is passed with a stop
    tdcsp = load_tdcsp(path)
    space = PlanningSpace(tdcsp, panda, panda_scene)
    ends = {a.index: (a.source, a.target) for a in tdcsp.arcs}
    passing = NodePassing(space, ends, velocity_constraints(tdcsp, space))
    q0 = space.start.copy()
    step = np.full_like(q0, 0.01)  # rad per 20 ms along one straight joint motion
    t_m = 0.5
    # samples every 20 ms up to m, one of them 150 µs before it (a piece's sampling can
    # leave one that close), and on after m
    stamps = np.array([0.0, 0.02, 0.04, t_m - 1.5e-4, t_m, t_m + 0.02])
    samples = np.array([q0 + step * (t / 0.02) for t in stamps])
    times, rows = passing.through(stamps, samples, {"s": 0.0, "m": t_m, "m.out": t_m, "t": 1.0})
    k = int(np.flatnonzero(np.isclose(times, t_m - PASSING, rtol=0.0, atol=1e-12))[0])
    assert np.all(rows[k] == rows[k + 1])  # the stop: both passing samples at m's configuration
    assert t_m - times[k - 1] >= GIVE_WAY  # the close sample gave way
    into = (rows[k] - rows[k - 1]) / (times[k] - times[k - 1])
    assert np.allclose(into, step / 0.02, rtol=0.01)  # not 7 % faster, as from 150 µs before
