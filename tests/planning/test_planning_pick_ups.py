"""Pick-ups: the planner picks a lying object up only with the hand within reach of it.

At the start of a piece that constrains a lying object's pose, the manipulator allowed to
touch it takes it — but only when the geometry its own joints move (the fingers) is within
``PICK_UP_REACH`` (9 mm) of the object; verify allows 10 mm. Otherwise the piece fails at
once and the piece before is planned again, to end elsewhere. Row C (the force grasp on
ur5-barrett) with seeds 5 and 48 ended its descent 10.x mm from the box before this rule,
which the judge refuted.
"""

from __future__ import annotations

import numpy as np
import pytest

from stratgraph_cli import resources
from stratgraph_cli.lang.compiler import compile_file
from stratgraph_cli.model.constraints import is_manipulator
from stratgraph_cli.model.expand import expand
from stratgraph_cli.model.lower import lower
from stratgraph_cli.planning import plan, planning_pieces
from stratgraph_cli.planning.protocol import SearchFailed
from stratgraph_cli.planning.space import PICK_UP_REACH, PlanningSpace
from stratgraph_cli.verify.world_checks import REACH, _reach
from stratgraph_cli.world import load_robot
from stratgraph_cli.world.scene import load_scene


@pytest.fixture(scope="module")
def force_grasp():
    result = compile_file(resources.strategies_dir() / "force_grasp.sg")
    assert result.diagnostics == []
    graph = expand(result.strategies["ForceGrasp"], result.available)
    robot = load_robot("ur5-barrett")
    return graph, lower(graph), robot, load_scene(resources.scenes_dir() / "force_grasp.yaml", robot)


def test_the_planners_reach_is_the_verifiers_measure_and_keeps_inside_it(force_grasp):
    """The planner's own reach (planning code) and verify's (its own code) agree, near
    the box and far from it; the planner's limit lies inside verify's."""
    _, tdcsp, robot, scene = force_grasp
    space = PlanningSpace(tdcsp, robot, scene)
    hand = robot.manipulators["G1"]
    rng = np.random.default_rng(0)
    trajectory = plan(tdcsp, robot, scene, seed=0, timeout=40, pieces=planning_pieces(force_grasp[0]))
    at_pick_up = trajectory.positions[int(np.argmin(np.abs(trajectory.times - trajectory.pick_ups[0].time)))]
    configurations = [at_pick_up[space.active_q]] + [space.random_configuration(rng) for _ in range(5)]
    for q in configurations:
        own = space.reach("box", "G1", q)
        assert own == pytest.approx(_reach(scene, "box", hand, space.kin.full(q)), abs=1e-9)
    assert space.reach("box", "G1", configurations[0]) <= PICK_UP_REACH < REACH


@pytest.mark.parametrize("seed", [5, 48, 1, 2])
def test_every_pick_up_of_a_plan_and_its_branches_is_within_reach(force_grasp, seed):
    graph, tdcsp, robot, scene = force_grasp
    trajectory = plan(tdcsp, robot, scene, seed=seed, timeout=40, pieces=planning_pieces(graph))
    hand = robot.manipulators["G1"]
    paths = [(trajectory.times, trajectory.positions, trajectory.pick_ups)]
    paths += [(b.path.times, b.path.positions, b.pick_ups) for b in trajectory.branches]
    assert trajectory.pick_ups and trajectory.branches
    for times, positions, pick_ups in paths:
        for pick_up in pick_ups:
            if not times[0] <= pick_up.time <= times[-1]:
                continue  # a branch lists the nominal path's earlier pick-ups too
            q = positions[int(np.argmin(np.abs(times - pick_up.time)))]
            assert _reach(scene, pick_up.object, hand, q) <= REACH, (seed, pick_up)


def test_a_first_piece_that_would_pick_up_out_of_reach_fails_at_once_saying_so(force_grasp):
    """The piece that takes the box, planned from the scene's start (the hand far above
    the box): nothing earlier can be planned again, so the plan fails with the cause."""
    graph, tdcsp, robot, scene = force_grasp
    pieces = planning_pieces(graph)
    space = PlanningSpace(tdcsp, robot, scene)
    taking = next(p for p in pieces if any(not is_manipulator(c.obj.subject) and c.obj.quantity.value in ("r", "q")
                                           for a in p.arcs for c in a.constraints))  # the box's own pose
    with pytest.raises(SearchFailed) as failed:
        plan(tdcsp, robot, scene, seed=0, timeout=10, pieces=[taking])
    assert failed.value.kind == "pick-up-out-of-reach"
    assert "G1 is" in str(failed.value) and "mm from box" in str(failed.value)
    assert space.reach("box", "G1", space.start) > REACH
