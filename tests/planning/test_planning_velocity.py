"""Velocity constraints (``X.v in R``) are met by the time parameterisation: a speed bound
slows the motions of its arc, the plan passes verify, and the constrained point's speed,
measured from the scene's own kinematics, stays within the bound."""

from __future__ import annotations

import numpy as np
import pytest

from stratgraph_cli.lang.compiler import load_tdcsp
from stratgraph_cli.model.constraints import Quantity
from stratgraph_cli.planning import plan
from stratgraph_cli.bench.judge import refutation
from stratgraph_cli.planning.space import PlanningSpace
from stratgraph_cli.planning.velocity import SLACK, speed_limits
from stratgraph_cli.verify import verify_trajectory

SPEED = 0.1  # m/s

SLOW_REACH = f"""
strategy SlowReach {{
    start s
    target t {{
        H1.r in Sphere(r0 = 0 mm, r1 = 20 mm) at world * Pose(xyz = [400 mm, -150 mm, 450 mm], rpy = [0 deg, 0 deg, 0 deg])
    }}
    s -> t [0 s, 30 s] {{
        H1.v in Sphere(r0 = 0 mm/s, r1 = {SPEED * 1000:g} mm/s) at world
    }}
}}
"""

LEAST_SPEED = SLOW_REACH.replace("r0 = 0 mm/s", "r0 = 50 mm/s")


@pytest.fixture(scope="module")
def slow_reach(tmp_path_factory):
    path = tmp_path_factory.mktemp("velocity") / "slow_reach.sg"
    path.write_text(SLOW_REACH)
    return load_tdcsp(path)


def test_a_speed_bound_compiles_to_a_limit_on_its_arc(slow_reach, panda, panda_scene):
    space = PlanningSpace(slow_reach, panda, panda_scene)
    limits = speed_limits(slow_reach, space)
    (arc,) = [a for a in slow_reach.arcs if any(c.obj.quantity is Quantity.VELOCITY for c in a.constraints)]
    assert list(limits) == [arc.index]
    assert len(limits[arc.index]) == 1


def test_a_least_speed_keeps_its_upper_bound_and_leaves_the_least_speed_to_verify(tmp_path, panda, panda_scene):
    path = tmp_path / "least.sg"
    path.write_text(LEAST_SPEED)
    tdcsp = load_tdcsp(path)
    ((limit,),) = speed_limits(tdcsp, PlanningSpace(tdcsp, panda, panda_scene)).values()
    # slowing down meets the 100 mm/s bound, not the 50 mm/s floor: the region filled down to zero
    assert (limit.region.r0, limit.region.r1) == (0.0, SPEED)
    assert limit.constraint.region.param_dict["r0"] == pytest.approx(0.05)


def test_shortest_time_is_the_fastest_point_speed_over_the_bound(slow_reach, panda, panda_scene):
    space = PlanningSpace(slow_reach, panda, panda_scene)
    (limit,) = next(iter(speed_limits(slow_reach, space).values()))
    a = space.start.copy()
    b = a + np.linspace(0.1, 0.4, len(a))
    need = limit.shortest_time(space.kin, a, b)
    # the hand's positions along the joint-linear motion, finely sampled
    xs = []
    for s in np.linspace(0.0, 1.0, 2001):
        space.kin.update(a + (b - a) * s)
        xs.append(space.kin.placement(limit.point).translation.copy())
    steps = np.linalg.norm(np.diff(xs, axis=0), axis=1) * 2000  # m per unit of the motion
    chord = np.linalg.norm(xs[-1] - xs[0])
    assert need >= SLACK * chord / SPEED  # at least the straight line at the bound
    assert need == pytest.approx(SLACK * steps.max() / SPEED, rel=0.05)  # the fastest stretch sets it


def test_a_planned_reach_keeps_the_hand_within_its_speed_bound(slow_reach, panda, panda_scene):
    trajectory = plan(slow_reach, panda, panda_scene, seed=1, timeout=60, gate=refutation)
    report = verify_trajectory(trajectory, slow_reach, panda, panda_scene)
    assert report.consistent, report.issues
    hand = np.array([panda_scene.frame_pose("H1", None, q)[:3, 3] for q in trajectory.positions])
    speed = np.linalg.norm(np.diff(hand, axis=0), axis=1) / np.diff(trajectory.times)
    assert speed.max() <= SPEED * 1.01
    assert speed.max() >= SPEED * 0.3  # slowed to the bound, not to a crawl
