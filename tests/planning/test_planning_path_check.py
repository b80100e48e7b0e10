"""The planner checks its paths as finely as the judge: the joint levers bound how far any
collision geometry moves, a collision between two collision-free samples is found, a
slab-constrained plan passes verify with no gate at all (post-processing never turns a
valid path into an invalid one), and every failure names its kind."""

from __future__ import annotations

import re
import time
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

from stratgraph_cli import resources
from stratgraph_cli.errors import PlanningFailed
from stratgraph_cli.pipeline import Strategy, Task
from stratgraph_cli.planning import plan
from stratgraph_cli.planning.path_check import MOTION_STEP, BoundingBalls, CheckTimeout, PathCheck, straight_runs
from stratgraph_cli.planning.protocol import FAILURES, failure_kind
from stratgraph_cli.planning.space import PlanningSpace
from stratgraph_cli.verify import verify_trajectory

DATA = Path(__file__).parent / "data"


@pytest.fixture(scope="module")
def slab_wall():
    return Task.create(Strategy.load(DATA / "slab_wall.sg", "SlabWall", check_time=True), None,
                       DATA / "slab_wall.yaml")


@pytest.fixture(scope="module")
def check(slab_wall):
    return PathCheck(PlanningSpace(slab_wall.tdcsp, slab_wall.robot, slab_wall.scene))


def _geometry_centres(space: PlanningSpace, q: np.ndarray) -> np.ndarray:
    world = space.world
    data, gdata = world.model.createData(), pin.GeometryData(world.geometry)
    pin.updateGeometryPlacements(world.model, data, world.geometry, gdata, space.kin.full(q))
    return np.array([gdata.oMg[i].translation for i in range(world.geometry.ngeoms)])


def test_levers_bound_how_far_every_collision_geometry_moves(check):
    space = check.space
    rng = np.random.default_rng(3)
    for _ in range(50):
        a = space.random_configuration(rng)
        b = np.clip(a + rng.normal(0.0, 0.2, a.shape), space.lower, space.upper)
        moved = np.linalg.norm(_geometry_centres(space, b) - _geometry_centres(space, a), axis=1).max()
        assert moved <= float(np.abs(b - a) @ check.levers) + 1e-9
    assert check.steps(a, b) >= float(np.abs(b - a) @ check.levers) / MOTION_STEP


@pytest.mark.parametrize("robot", ["panda", "ur5-barrett", "baxter"])
def test_no_pairs_distance_changes_more_than_its_pair_lever_along_a_segment(robot):
    # each pair is bounded by the levers of the joints that move one body and not the
    # other, for that body alone: the path check's closing bounds rest on it
    from stratgraph_cli.planning.levers import pair_levers

    task = Task.create(Strategy.load(DATA / "slab_wall.sg", "SlabWall", check_time=True), robot)
    space = PlanningSpace(task.tdcsp, task.robot, task.scene)
    world = space.world.moving(space.active_q)
    rows = pair_levers(space, world.geometry)
    rng = np.random.default_rng(13)
    tight = 0
    for _ in range(25):
        a = space.random_configuration(rng)
        b = np.clip(a + rng.normal(0.0, 0.2, a.shape), space.lower, space.upper)
        bound = rows @ np.abs(b - a)
        pin.computeDistances(world.model, world.data, world.geometry, world.geometry_data, space.kin.full(a))
        start = np.array([r.min_distance for r in world.geometry_data.distanceResults])
        for s in (0.5, 1.0):
            pin.computeDistances(world.model, world.data, world.geometry, world.geometry_data,
                                 space.kin.full(a + (b - a) * s))
            now = np.array([r.min_distance for r in world.geometry_data.distanceResults])
            free = (start > 0) & (now > 0)  # (a distance inside a shape is no clearance)
            assert (np.abs(now - start)[free] <= bound[free] * s + 1e-9).all()
            tight += int((np.abs(now - start)[free] > 0.5 * bound[free] * s).sum())
    assert tight > 0  # and the bounds are no vacuous ones


def _colliding_segment(space: PlanningSpace, only: str | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Two free ends about 0.2 rad apart whose straight motion collides in between (with
    the shape named ``only`` and nothing else, when given)."""
    rng = np.random.default_rng(0)
    for _ in range(20000):
        a = space.random_configuration(rng)
        b = np.clip(a + rng.normal(0.0, 0.1, a.shape), space.lower, space.upper)
        if space.in_collision(a) or space.in_collision(b):
            continue
        steps = np.linspace(0.0, 1.0, 400)[1:-1]
        if not any(space.in_collision(a + (b - a) * s) for s in steps[::10]):
            continue  # a coarse look first: most random motions are free
        between = (a + (b - a) * s for s in steps)
        hits = [space.world.collisions(space.kin.full(q)) for q in between if space.in_collision(q)]
        if hits and (only is None or all(only in pair for found in hits for pair in found)):
            return a, b
    pytest.fail("no such pair found")


def test_a_collision_between_two_collision_free_samples_is_found(check):
    a, b = _colliding_segment(check.space)
    assert check.segment_fault(a, b, ()) == "a collision"
    fault, when = check.path_fault(np.array([0.0, 1.0]), np.array([a, b]), lambda t: ())
    assert fault.startswith("a collision between") and 0.0 < when < 1.0


def test_a_collision_with_an_obstacle_of_the_tree_between_two_samples_is_found(tmp_path):
    # past 16 obstacles the scene's obstacles are one coal tree, not pairs of the geometry model
    far = "".join(f"  - {{name: pebble{k}, shape: box, size: [0.01, 0.01, 0.01], pose: {{xyz: [3.0, {k * 0.1}, 0.0]}}}}\n"
                  for k in range(20))
    scene = tmp_path / "crowded.yaml"
    scene.write_text(DATA.joinpath("slab_wall.yaml").read_text().replace("obstacles:\n", "obstacles:\n" + far))
    task = Task.create(Strategy.load(DATA / "slab_wall.sg", "SlabWall", check_time=True), None, scene)
    space = PlanningSpace(task.tdcsp, task.robot, task.scene)
    assert space.world.obstacles is not None and len(space.world.obstacles) == 21
    check = PathCheck(space)
    a, b = _colliding_segment(space, only="wall")
    assert check.segment_fault(a, b, ()) == "a collision"
    times = np.linspace(0.0, 1.0, 5)
    fault, when = check.path_fault(times, a + np.outer(times, b - a), lambda t: ())
    assert fault.startswith("a collision") and 0.0 < when < 1.0


def _crowded_check(tmp_path) -> PathCheck:
    """The slab-and-wall scene with 20 far pebbles: its obstacles are one coal tree."""
    far = "".join(f"  - {{name: pebble{k}, shape: box, size: [0.01, 0.01, 0.01], pose: {{xyz: [3.0, {k * 0.1}, 0.0]}}}}\n"
                  for k in range(20))
    scene = tmp_path / "crowded.yaml"
    scene.write_text(DATA.joinpath("slab_wall.yaml").read_text().replace("obstacles:\n", "obstacles:\n" + far))
    task = Task.create(Strategy.load(DATA / "slab_wall.sg", "SlabWall", check_time=True), None, scene)
    return PathCheck(PlanningSpace(task.tdcsp, task.robot, task.scene))


def _segments_through_contact(space: PlanningSpace, rng: np.random.Generator):
    """Collision-free segment ends (a, b) whose straight motion passes near a colliding
    configuration: c ± d + e for a colliding c, d ~ N(0, 0.1 rad), e ~ N(0, 0.03 rad),
    so some segments collide and the others miss it narrowly."""
    while True:
        c = space.random_configuration(rng)
        if not space.in_collision(c):
            continue
        d, e = rng.normal(0.0, 0.1, c.shape), rng.normal(0.0, 0.03, c.shape)
        a, b = (np.clip(c + s * d + e, space.lower, space.upper) for s in (1.0, -1.0))
        if not (space.in_collision(a) or space.in_collision(b)):
            yield a, b


def _random_segments(space: PlanningSpace, rng: np.random.Generator):
    """Collision-free segment ends (a, b): a uniform, b ~ a + N(0, 0.15 rad)."""
    while True:
        a = space.random_configuration(rng)
        b = np.clip(a + rng.normal(0.0, 0.15, a.shape), space.lower, space.upper)
        if not (space.in_collision(a) or space.in_collision(b)):
            yield a, b


@pytest.mark.parametrize("obstacles", ["pairs", "tree"])
@pytest.mark.parametrize("draw, certified_needed, found_needed",
                         [(_random_segments, 60, 0), (_segments_through_contact, 200, 30)],
                         ids=["random", "through-contact"])
def test_no_judge_step_of_a_certified_segment_collides(check, obstacles, draw, certified_needed, found_needed,
                                                       tmp_path):
    # the certification (bounds, conservative advancement near contact) never lets
    # through a segment that collides at one of the judge's own steps; segments drawn
    # through contact test it where it matters (random ones collide once in ~900)
    if obstacles == "tree":
        check = _crowded_check(tmp_path)
        assert check.space.world.obstacles is not None
    space = check.space
    found = certified = 0
    for a, b in draw(space, np.random.default_rng(21)):
        n = check.steps(a, b)
        hit = any(space.in_collision(a + (b - a) * (s / n)) for s in range(1, n))
        fault = check.segment_fault(a, b, ())
        if hit:
            assert fault == "a collision"
            found += 1
        elif fault is None:
            certified += 1
        if certified >= certified_needed and found >= found_needed:
            break


def test_samples_on_one_straight_motion_are_checked_as_one_segment(check, slab_wall):
    space = check.space
    slab = next(iter(space.compile_arcs(slab_wall.tdcsp).values())).evaluators
    q = space.start.copy()
    far = q.copy()
    far[0] += 0.4
    times = np.linspace(0.0, 1.0, 11)
    line = q + np.outer(times, far - q)
    assert straight_runs(times, line, lambda t: slab) == ([0, 10], [tuple(slab)])
    bent = line.copy()
    bent[5, 3] += 0.01  # a sample off the line: the runs meet there
    assert straight_runs(times, bent, lambda t: slab)[0] == [0, 4, 5, 6, 10]
    # the constraints change at 0.5 s: two runs, each under its own
    ends, active = straight_runs(times, line, lambda t: slab if t < 0.5 else ())
    assert ends == [0, 5, 10] and active == [tuple(slab), ()]


def test_a_path_leaving_the_slab_between_samples_is_refused(check, slab_wall):
    space = check.space
    slab = next(iter(space.compile_arcs(slab_wall.tdcsp).values())).evaluators
    q = space.start.copy()
    bent = q.copy()
    bent[3] += 0.3  # the elbow: the hand leaves the slab's 403 mm height
    assert check.point_fault(q, slab) is None  # the start is on the slab
    assert check.path_fault(np.array([0.0, 0.5, 1.0]), np.array([q, bent, q]), lambda t: slab) is not None


@pytest.mark.parametrize("seed", [1, 4])
def test_a_slab_plan_over_a_wall_passes_verify_without_a_gate(slab_wall, seed):
    # with the search's coarse edge checks, these seeds' fingers grazed the wall between samples
    trajectory = plan(slab_wall.tdcsp, slab_wall.robot, slab_wall.scene, seed=seed, timeout=60,
                      pieces=slab_wall.pieces)
    report = verify_trajectory(trajectory, slab_wall.tdcsp, slab_wall.robot, slab_wall.scene)
    assert report.verdict != "inconsistent", report.first_issue()


def _failure(tmp_path: Path, target: str, arc: str, timeout: float = 1.5) -> PlanningFailed:
    source = DATA.joinpath("slab_wall.sg").read_text()
    source = source.replace("xyz = [383 mm, 262 mm, 403 mm]", target).replace("xyz = [450 mm, 0 mm, 403 mm]", arc)
    path = tmp_path / "problem.sg"
    path.write_text(source)
    task = Task.create(Strategy.load(path, "SlabWall", check_time=True), None, DATA / "slab_wall.yaml")
    with pytest.raises(PlanningFailed) as failed:
        plan(task.tdcsp, task.robot, task.scene, seed=0, timeout=timeout, pieces=task.pieces)
    return failed.value


def test_a_goal_out_of_reach_fails_as_no_goal_projection(tmp_path):
    failure = _failure(tmp_path, "xyz = [3000 mm, 0 mm, 403 mm]", "xyz = [450 mm, 0 mm, 403 mm]")
    assert failure_kind(failure) == "no-goal-projection"


def test_a_start_off_the_slab_fails_as_no_start_projection(tmp_path):
    failure = _failure(tmp_path, "xyz = [383 mm, 262 mm, 403 mm]", "xyz = [450 mm, 0 mm, 803 mm]")
    assert failure_kind(failure) == "no-start-projection"
    assert "violates" in str(failure)
    assert "within the timeout" not in str(failure)  # refused at once, not for want of time


def test_every_failure_kind_is_explained():
    assert set(FAILURES) >= {"no-start-projection", "no-goal-projection", "tree-stalled", "connect-timeout",
                             "time-window-infeasible"}
    assert all(FAILURES.values())


def test_bounding_balls_never_overstate_a_pairs_distance():
    task = Task.create(resources.strategies_dir() / "pour_in.sg", "kuka-schunk")  # two arms, 3847 moving pairs
    space = PlanningSpace(task.tdcsp, task.robot, task.scene)
    world = space.world.moving(space.active_q)
    balls = BoundingBalls(world)
    pairs = np.arange(len(world.geometry.collisionPairs))
    rng = np.random.default_rng(5)
    for _ in range(20):
        full = space.kin.full(space.random_configuration(rng))
        pin.computeDistances(world.model, world.data, world.geometry, world.geometry_data, full)
        exact = np.array([r.min_distance for r in world.geometry_data.distanceResults])
        bound = balls.lower_bounds(world.data, pairs)
        assert (bound <= exact + 1e-9).all()
        assert (bound > 0.5 * exact).mean() > 0.3  # and are no vacuous bounds


def test_the_check_stops_at_its_deadline(check):
    space = check.space
    q = space.start.copy()
    bent = q.copy()
    bent[3] += 0.3
    times = np.linspace(0.0, 1.0, 50)
    path = q + np.outer(np.sin(np.pi * times), bent - q)
    with pytest.raises(CheckTimeout):
        check.path_fault(times, path, lambda t: (), deadline=time.monotonic() - 1.0)
    assert check.path_fault(times, path, lambda t: (), deadline=time.monotonic() + 60.0) is None


def test_a_plan_whose_check_outlasts_the_timeout_fails_as_check_timeout(slab_wall, monkeypatch):
    # the search is quick here; the check then finds the clock past the deadline
    started = time.monotonic()
    real = PathCheck.path_fault

    def late(self, times, configs, evaluators_at, deadline=None):
        return real(self, times, configs, evaluators_at, deadline=started)  # as if the deadline had passed
    monkeypatch.setattr(PathCheck, "path_fault", late)
    with pytest.raises(PlanningFailed) as failed:
        plan(slab_wall.tdcsp, slab_wall.robot, slab_wall.scene, seed=1, timeout=60, pieces=slab_wall.pieces)
    assert failure_kind(failed.value) == "check-timeout"
    assert "timeout passed while it was checked" in str(failed.value)


def test_a_goal_inside_an_obstacle_fails_naming_what_its_goal_samples_collide_with(tmp_path):
    # the target's sphere lies inside the wall: goal samples project onto it, and every
    # one is in collision there; the reason counts them and names the pair
    path = tmp_path / "into_wall.sg"
    path.write_text("strategy IntoWall() {\n    start s\n    target t {\n"
                    "        H1.r in Sphere(r0 = 0 mm, r1 = 20 mm) at world * Pose(xyz = [600 mm, 0 mm, 200 mm], "
                    "rpy = [0 deg, 0 deg, 0 deg])\n    }\n    s -> t [0 s, 30 s]\n}\n")
    task = Task.create(Strategy.load(path, "IntoWall", check_time=True), None, DATA / "slab_wall.yaml")
    with pytest.raises(PlanningFailed) as failed:
        plan(task.tdcsp, task.robot, task.scene, seed=0, timeout=1.5, pieces=task.pieces)
    assert failure_kind(failed.value) == "no-goal-projection"
    found = re.search(r"\((\d+) goal samples; (\d+) projections onto the constraints converged, retries near a "
                      r"colliding one included, (\d+) of them in collision; of the first (\d+): (\S+) with (\S+) in (\d+)",
                      failed.value.reason)
    assert found, failed.value.reason
    samples, converged, colliding, first, link, obstacle, times = found.groups()
    assert int(samples) > 0 and int(colliding) == int(converged) > 0
    assert int(first) == min(int(colliding), 20) and 0 < int(times) <= int(first)
    assert obstacle == "wall" and link.startswith("panda_")
    # the extensions that collided, driven into the wall by the goal roots' direction, likewise
    extensions = re.search(r"(\d+) extensions collided \(of the first (\d+): \S+ with (\S+) in (\d+)", failed.value.reason)
    assert extensions, failed.value.reason
    assert int(extensions.group(2)) == min(int(extensions.group(1)), 20) and extensions.group(3) == "wall"
