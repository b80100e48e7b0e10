"""Post-processing mends a sampled path whose straight motions bow off a thin region
between samples (the samples on it): each such motion is bisected at projected midpoints
until the planner's own check passes; a collision is not mended."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from stratgraph_cli.pipeline import Strategy, Task
from stratgraph_cli.planning.path_check import PathCheck
from stratgraph_cli.planning.postprocess import PathTools
from stratgraph_cli.planning.projection import Projector
from stratgraph_cli.planning.space import PlanningSpace

DATA = Path(__file__).parent / "data"


@pytest.fixture(scope="module")
def tools():
    task = Task.create(Strategy.load(DATA / "slab_wall.sg", "SlabWall", check_time=True), None,
                       DATA / "slab_wall.yaml")
    space = PlanningSpace(task.tdcsp, task.robot, task.scene)
    slab = next(a for a in task.tdcsp.arcs if a.node is None)  # s -> t, on the slab (not t's own sphere)
    sets = {slab.index: space.compile_arcs(task.tdcsp)[slab.index]}
    ends = {slab.index: (slab.source, slab.target)}
    return PathTools(space, sets, ends, Projector(space.kin, space.lower, space.upper), check=PathCheck(space))


def _slab(tools):
    (arc,) = tools.sets.values()
    return arc.evaluators


def _nodes(tools, end: float) -> dict[str, float]:
    ((source, target),) = tools.arc_ends.values()
    return {source: 0.0, target: end}


def _bowing_motion(tools) -> tuple[np.ndarray, np.ndarray]:
    """Two collision-free configurations on the slab whose straight motion leaves it."""
    space, slab = tools.space, _slab(tools)
    rng = np.random.default_rng(5)
    for _ in range(200):
        b = tools.projector.project(space.start + rng.normal(0.0, 0.25, space.start.shape), slab)
        if b is None or space.in_collision(b):
            continue
        fault = tools.check.segment_fault(space.start, b, slab)
        if fault is not None and fault != "a collision":
            return space.start.copy(), b
    raise AssertionError("no motion between two slab configurations left the slab")


def test_a_motion_bowing_off_the_slab_is_bisected_until_the_check_passes(tools):
    a, b = _bowing_motion(tools)
    slab, kin = _slab(tools), tools.space.kin
    stamps, samples = np.array([0.0, 5.0]), np.array([a, b])
    assert tools.check.path_fault(stamps, samples, lambda t: slab) is not None
    mended_times, mended, fault = tools.repaired(stamps, samples, _nodes(tools, 5.0), None)
    assert fault is None
    assert tools.check.path_fault(mended_times, mended, lambda t: slab) is None
    assert len(mended) > 2 and np.array_equal(mended[0], a) and np.array_equal(mended[-1], b)
    assert mended_times[0] == 0.0 and mended_times[-1] == 5.0 and np.all(np.diff(mended_times) > 0.0)
    for q in mended[1:-1]:  # every new sample lies on the slab and is free
        kin.update(q)
        assert all(e.distance(kin) <= e.tolerance for e in slab) and not tools.space.in_collision(q)


def test_the_mended_samples_keep_to_the_velocity_limits(tools):
    a, b = _bowing_motion(tools)
    least = tools.space.motion_time(a, b)
    times, mended, fault = tools.repaired(np.array([0.0, 1.05 * least]), np.array([a, b]), _nodes(tools, 1.05 * least),
                                          None)
    assert fault is None and len(mended) > 2  # mended within 5 % of the straight motion's time
    assert all(tools.space.motion_time(p, q) <= (t1 - t0) * (1 + 1e-6)
               for p, q, t0, t1 in zip(mended, mended[1:], times, times[1:]))
    _, unmended, still = tools.repaired(np.array([0.0, 0.5 * least]), np.array([a, b]), _nodes(tools, 0.5 * least),
                                        None)
    assert still is not None and len(unmended) == 2  # too fast to insert a detour: not mended


def test_a_collision_between_samples_is_not_mended(tools):
    space, slab = tools.space, _slab(tools)
    rng = np.random.default_rng(2)
    for _ in range(500):
        b = tools.projector.project(space.start + rng.normal(0.0, 0.6, space.start.shape), slab)
        if b is not None and not space.in_collision(b) and tools.check.segment_fault(space.start, b, slab) == "a collision":
            break
    else:
        pytest.skip("no colliding motion between slab configurations drawn")
    stamps, samples = np.array([0.0, 5.0]), np.array([space.start, b])
    times, kept, fault = tools.repaired(stamps, samples, _nodes(tools, 5.0), None)
    assert fault is not None and "collision" in fault[0]
    assert np.array_equal(kept, samples) and np.array_equal(times, stamps)
