"""Collision queries: the broad phase against coal's pairwise checks, pair filtering, held objects."""

from __future__ import annotations

import coal
import numpy as np
import pinocchio as pin
import pytest

from stratgraph_cli.world.collision import link_of_geometry, pair_indices


def _pairwise(world, q, indices: bool = False):
    """Reference answer: coal.collide on every active pair, placements from pinocchio FK
    (pairs of names, or of geometry indices)."""
    data = world.model.createData()
    pin.forwardKinematics(world.model, data, q)
    hits = set()
    for a, b in world.active_pairs:
        placements = []
        for index in (a, b):
            obj = world.geometry.geometryObjects[index]
            placements.append(data.oMi[obj.parentJoint] * obj.placement)
        request, result = coal.CollisionRequest(), coal.CollisionResult()
        ga, gb = world.geometry.geometryObjects[a].geometry, world.geometry.geometryObjects[b].geometry
        if coal.collide(ga, coal.Transform3s(placements[0].rotation, placements[0].translation),
                        gb, coal.Transform3s(placements[1].rotation, placements[1].translation), request, result):
            hits.add((a, b) if indices else (world.names[a], world.names[b]))
    return hits


def test_self_collision_matches_pairwise_coal(panda):
    rng = np.random.default_rng(7)
    world = panda.collision_world()
    colliding = 0
    for _ in range(150):
        q = panda.random_configuration(rng)
        reference = _pairwise(world, q)
        assert panda.in_collision(q) == bool(reference)
        assert set(panda.collisions(q)) == reference
        colliding += bool(reference)
    assert 0 < colliding < 150  # both outcomes were exercised


def test_scene_collision_matches_pairwise_coal(panda, panda_scene):
    rng = np.random.default_rng(8)
    world = panda_scene.collision_world()
    outcomes = set()
    for _ in range(150):
        q = panda.random_configuration(rng)
        reference = _pairwise(world, q)
        assert panda.in_collision(q, panda_scene) == bool(reference)
        assert set(panda_scene.collisions(q)) == reference
        outcomes.add(bool(reference))
    assert outcomes == {True, False}


def test_adjacent_and_srdf_pairs_are_not_checked(panda):
    model, geom = panda.model, panda.geometry
    pairs = {frozenset((link_of_geometry(model, geom, cp.first), link_of_geometry(model, geom, cp.second)))
             for cp in geom.collisionPairs}
    assert frozenset(("panda_link3", "panda_link4")) not in pairs  # parent-child
    assert frozenset(("panda_link0", "panda_link2")) not in pairs  # SRDF "Never"
    assert frozenset(("panda_leftfinger", "panda_rightfinger")) not in pairs  # SRDF "Default"
    assert frozenset(("panda_link1", "panda_link5")) in pairs
    assert frozenset(("panda_link2", "panda_hand")) in pairs
    assert all(len(p) == 2 for p in pairs)  # no link is checked against itself


def test_two_arms_with_held_objects_match_pairwise_coal():
    from stratgraph_cli import resources
    from stratgraph_cli.world.scene import load_scene

    scene = load_scene(resources.scenes_dir() / "kitchen_pour.yaml")
    robot, world = scene.robot, scene.collision_world()
    names = world.names
    pairs = {frozenset((names[a], names[b])) for a, b in world.active_pairs}
    assert frozenset(("H1_link4", "H2_link4")) in pairs  # arm against arm
    assert frozenset(("bottle", "mug")) in pairs  # held object against held object
    assert frozenset(("bottle", "H2_link5")) in pairs  # held object against the other arm
    rng = np.random.default_rng(9)
    outcomes = set()
    for i in range(40):
        q = scene.start + rng.normal(0.0, 0.4, robot.nq) if i % 2 else robot.random_configuration(rng)
        reference = _pairwise(world, q)
        assert scene.in_collision(q) == bool(reference)
        outcomes.add(bool(reference))
    assert outcomes == {True, False}


def test_moving_world_drops_only_rigid_pairs(panda, panda_scene):
    world = panda_scene.collision_world()
    arm = panda.manipulator("H1").q_indices[3:]  # joints 4..7 move, 1..3 and the fingers stay
    moving = world.moving(arm)
    assert 0 < len(moving.active_pairs) < len(world.active_pairs)
    names = moving.names
    kept = {frozenset((names[a], names[b])) for a, b in moving.active_pairs}
    assert frozenset(("panda_link1", "table")) not in kept  # rigid while joints 4..7 move
    assert frozenset(("panda_link1", "panda_link5")) in kept
    rng = np.random.default_rng(10)
    base = panda_scene.start
    for _ in range(100):
        q = base.copy()
        q[arm] = rng.uniform(panda.lower[arm], panda.upper[arm])
        assert moving.in_collision(q) == world.in_collision(q)  # the start is collision-free


def test_pair_indices_are_the_collision_pairs_in_their_order(panda, panda_scene):
    world = panda_scene.collision_world()
    for geometry in (world.geometry, world.moving(panda.manipulator("H1").q_indices[3:]).geometry):
        first, second = pair_indices(geometry)
        assert list(zip(first.tolist(), second.tolist())) == [(cp.first, cp.second) for cp in geometry.collisionPairs]
    scrambled = pin.GeometryModel()
    for obj in world.geometry.geometryObjects[:4]:
        scrambled.addGeometryObject(obj)
    for a, b in ((2, 3), (0, 1), (3, 1)):  # not in the mapping's row order, the last one reversed
        scrambled.addCollisionPair(pin.CollisionPair(a, b))
    assert [p.tolist() for p in pair_indices(scrambled)] == [[2, 0, 1], [3, 1, 3]]


@pytest.mark.parametrize("scene_name", ["baxter_pour.yaml", "force_grasp.yaml", "d3_table.yaml"])
def test_shipped_scene_collisions_match_pairwise_coal(scene_name):
    from stratgraph_cli import resources
    from stratgraph_cli.world.scene import load_scene

    scene = load_scene(resources.scenes_dir() / scene_name)
    world, rng = scene.collision_world(), np.random.default_rng(15)
    for i in range(16):
        q = scene.robot.clip(scene.start + rng.normal(0.0, 0.3, scene.robot.nq)) if i % 2 else scene.robot.random_configuration(rng)
        assert scene.in_collision(q) == bool(_pairwise(world, q))


def test_the_pairs_named_at_a_configuration_do_not_depend_on_earlier_queries(panda, panda_scene):
    # the broad phase sets only the results of the pairs it visits: collisions() starts from
    # every result cleared, so a pair colliding at an earlier configuration (named by
    # collisions() or hit by in_collision's stop at the first) is not named again where it is free
    rng = np.random.default_rng(21)
    world = panda_scene.collision_world()
    colliding = [q for q in (panda.random_configuration(rng) for _ in range(60)) if _pairwise(world, q)]
    free = panda_scene.start.copy()
    assert colliding and not _pairwise(world, free)
    for q in colliding:
        panda_scene.in_collision(q)
        assert panda_scene.collisions(free) == []
        assert set(panda_scene.collisions(q)) == _pairwise(world, q)
        assert panda_scene.collisions(free) == []


def test_colliding_pairs_are_every_pair_coal_finds_colliding_in_the_order_of_the_pairs():
    # the kuka-schunk with both hands and what they hold: 4713 pairs, of which colliding_pairs
    # reads only those whose bounding balls touch
    from stratgraph_cli import resources
    from stratgraph_cli.world.scene import load_scene

    scene = load_scene(resources.scenes_dir() / "kitchen_pour.yaml")
    world, rng = scene.collision_world(), np.random.default_rng(4)
    index = {(cp.first, cp.second): k for k, cp in enumerate(world.geometry.collisionPairs)}
    many = 0
    for _ in range(30):
        q = scene.robot.clip(scene.start + rng.normal(0.0, 0.6, scene.robot.nq))
        found = world.colliding_pairs(q)
        assert set(found) == _pairwise(world, q, indices=True) and len(set(found)) == len(found)
        assert [index[p] for p in found] == sorted(index[p] for p in found)
        many += len(found) > 3
    assert many  # configurations with several colliding pairs were among them
