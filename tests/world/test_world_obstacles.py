"""Many obstacles: a static tree built once, answering what the pairwise checks answer."""

from __future__ import annotations

import coal
import numpy as np
import pinocchio as pin
import pytest

from stratgraph_cli.world import collision
from stratgraph_cli.world.obstacles import ObstacleTree
from stratgraph_cli.world.phases import held_scene
from stratgraph_cli.world.check import check_scene
from stratgraph_cli.world.scene import load_scene

HEADER = """robot: panda
objects:
  table: {type: Table, pose: {xyz: [0.65, 0.0, -0.75], rpy: [0.0, 0.0, 1.5707963267948966]}}
  glass: {type: Glass, pose: {xyz: [0.5, -0.2, 0.0]}, allow_contact: [G1]}
  bottle: {type: Bottle, held_by: H1, grasp: grasp}
start: {panda_joint1: 0.1126, panda_joint2: -0.6474, panda_joint3: 0.4403, panda_joint4: -2.9218,
        panda_joint5: -2.4421, panda_joint6: 2.3902, panda_joint7: 0.5244, panda_finger_joint1: 0.03}
obstacles:
"""


def _scene_file(tmp_path, count: int, seed: int, radius: tuple[float, float] = (0.25, 1.0),
                sides: tuple[float, float] = (0.01, 0.06)):
    """A scene with ``count`` seeded boxes (``sides`` m) on a ring around the panda, z 0-1.2 m."""
    rng = np.random.default_rng(seed)
    lines = []
    for k in range(count):
        r, a = rng.uniform(*radius), rng.uniform(0.0, 2.0 * np.pi)
        size = rng.uniform(*sides, 3)
        lines.append(f"  - {{name: box{k}, shape: box, size: [{size[0]:.3f}, {size[1]:.3f}, {size[2]:.3f}], "
                     f"pose: {{xyz: [{r * np.cos(a):.4f}, {r * np.sin(a):.4f}, {rng.uniform(0.0, 1.2):.4f}], "
                     f"rpy: [0, 0, {rng.uniform(-3, 3):.3f}]}}}}")
    path = tmp_path / f"obstacles_{count}_{seed}.yaml"
    path.write_text(HEADER + "\n".join(lines) + "\n")
    return path


def _primitives(scene) -> int:
    """Geometries of the scene's objects (table, glass, bottle)."""
    return sum(len(o.type.geometry) for o in scene.objects.values())


def _meets_obstacles(world) -> set[str]:
    """Names of the geometries checked against an obstacle (as pairs, or against the tree)."""
    paired = {world.names[a] for a, b in world.active_pairs if world.names[b].startswith("box")}
    return paired | {world.names[i] for i in world.movers}


def _placement(world, data, index):
    obj = world.geometry.geometryObjects[index]
    return data.oMi[obj.parentJoint] * obj.placement


def _collides(ga, pa, gb, pb) -> bool:
    return bool(coal.collide(ga, coal.Transform3s(pa.rotation, pa.translation), gb,
                             coal.Transform3s(pb.rotation, pb.translation),
                             coal.CollisionRequest(), coal.CollisionResult()))


def _pairwise(world, q) -> list[tuple[str, str]]:
    """Reference: coal.collide on every active pair and every (mover, obstacle) pair, in order."""
    data = world.model.createData()
    pin.forwardKinematics(world.model, data, q)
    hits: list[tuple[str, str]] = []
    for a, b in world.active_pairs:
        if _collides(world.geometry.geometryObjects[a].geometry, _placement(world, data, a),
                     world.geometry.geometryObjects[b].geometry, _placement(world, data, b)):
            hits.append((world.names[a], world.names[b]))
    tree = world.obstacles
    for i, k in world.obstacle_pairs:
        if _collides(world.geometry.geometryObjects[i].geometry, _placement(world, data, i),
                     tree.geometries[k], tree.placements[k]):
            hits.append((world.names[i], tree.names[k]))
    return list(dict.fromkeys(hits))


def test_many_obstacles_are_a_tree_outside_the_geometry_model(tmp_path, panda):
    scene = load_scene(_scene_file(tmp_path, 400, seed=1), panda)
    world = scene.collision_world()
    assert world.obstacles is not None and len(world.obstacles) == 400
    assert world.geometry.ngeoms == panda.geometry.ngeoms + _primitives(scene)  # no obstacle among them
    assert "box7" not in world.names and "box7" in world.shape_names
    movers = {world.names[i] for i in world.movers}
    assert "bottle" in movers and "panda_link5" in movers  # held objects and arm links meet the obstacles
    assert "table" not in movers and "panda_link0" not in movers  # fixed geometry never does


def test_tree_answers_match_pairwise_coal_on_random_configurations(tmp_path, panda):
    scene = load_scene(_scene_file(tmp_path, 100, seed=2), panda)
    world = scene.collision_world()
    assert world.obstacles is not None
    rng = np.random.default_rng(3)
    outcomes, obstacle_hits = set(), 0
    for i in range(30):
        q = panda.clip(scene.start + rng.normal(0.0, 0.5, panda.nq)) if i % 2 else panda.random_configuration(rng)
        reference = _pairwise(world, q)
        assert scene.in_collision(q) == bool(reference)
        assert scene.collisions(q) == reference
        outcomes.add(bool(reference))
        obstacle_hits += any(b.startswith("box") for _, b in reference)
    assert outcomes == {True, False} and obstacle_hits > 0  # obstacles were hit, and missed


@pytest.mark.parametrize("count, configurations", [(60, 40), (400, 15)])
def test_the_clearance_to_the_tree_is_the_least_pairwise_distance(tmp_path, panda, count, configurations):
    # coal's manager-to-manager distance overstated it (0.21 m for a finger 1 mm from a
    # wall); the path check's bounds rest on it
    scene = load_scene(_scene_file(tmp_path, count, seed=8, radius=(0.3, 0.7), sides=(0.03, 0.15)), panda)
    world = scene.collision_world()
    assert world.obstacles is not None
    tree = world.obstacles
    rng = np.random.default_rng(9)
    near = 0
    for i in range(configurations):
        q = panda.clip(scene.start + rng.normal(0.0, 0.4, panda.nq)) if i % 2 else panda.random_configuration(rng)
        data = world.model.createData()
        pin.forwardKinematics(world.model, data, q)
        pin.forwardKinematics(world.model, world.data, q)
        reference = min(
            coal.distance(world.geometry.geometryObjects[m].geometry, coal.Transform3s(p.rotation, p.translation),
                          tree.geometries[k], coal.Transform3s(tree.placements[k].rotation, tree.placements[k].translation),
                          coal.DistanceRequest(), coal.DistanceResult())
            for m in world.movers for p in [_placement(world, data, m)] for k in range(len(tree)))
        assert world.obstacle_clearance() == pytest.approx(reference, abs=1e-9)
        near += reference < 0.05
    assert near >= 3  # close calls among them


def test_tree_and_pairs_give_the_same_answers(tmp_path, panda, monkeypatch):
    path = _scene_file(tmp_path, 120, seed=4)
    tree_scene = load_scene(path, panda)
    assert tree_scene.collision_world().obstacles is not None
    monkeypatch.setattr(collision, "PAIRWISE_OBSTACLES", 10_000)
    pair_scene = load_scene(path, panda)
    assert pair_scene.collision_world().obstacles is None  # every obstacle a pair of the geometry model
    rng = np.random.default_rng(5)
    hits = 0
    for _ in range(60):
        q = panda.random_configuration(rng)
        assert tree_scene.in_collision(q) == pair_scene.in_collision(q)
        assert tree_scene.collisions(q) == pair_scene.collisions(q)  # same pairs, same order
        hits += any(b.startswith("box") for _, b in tree_scene.collisions(q))
    assert hits > 0


def test_a_picked_up_object_meets_the_same_tree(tmp_path, panda):
    scene = load_scene(_scene_file(tmp_path, 100, seed=6, sides=(0.05, 0.2)), panda)
    tip = panda.frame_pose("panda_hand_tcp", scene.start)
    grasp = np.linalg.solve(tip, scene.object_pose("glass", scene.start))  # the glass where it stands, in the tip
    picked = held_scene(scene, "glass", "H1", _pose(grasp))
    assert picked.obstacle_tree() is scene.obstacle_tree()  # built once for every phase
    world = picked.collision_world()
    assert "glass" in {world.names[i] for i in world.movers}
    rng = np.random.default_rng(7)
    glass_hits = 0
    for i in range(20):
        q = panda.clip(scene.start + rng.normal(0.0, 0.6, panda.nq))
        reference = _pairwise(world, q)
        assert picked.collisions(q) == reference and picked.in_collision(q) == bool(reference)
        glass_hits += any(a == "glass" and b.startswith("box") for a, b in reference)
    assert glass_hits > 0


def _pose(matrix):
    from stratgraph_cli.pose import Pose

    return Pose.from_matrix(matrix)


@pytest.mark.parametrize("count", [8, 400])  # obstacles as pairs, and in the tree
def test_moving_world_keeps_the_obstacles_of_moving_geometry(tmp_path, panda, count):
    scene = load_scene(_scene_file(tmp_path, count, seed=7, radius=(0.55, 1.0)), panda)
    world = scene.collision_world()
    arm = panda.manipulator("H1").q_indices[3:]  # joints 4..7 move
    moving = world.moving(arm)
    assert _meets_obstacles(moving) < _meets_obstacles(world)
    assert "panda_link2" in _meets_obstacles(world) and "panda_link2" not in _meets_obstacles(moving)  # rigid
    rng = np.random.default_rng(8)
    base = scene.start
    assert not world.in_collision(base)
    for _ in range(60):
        q = base.copy()
        q[arm] = rng.uniform(panda.lower[arm], panda.upper[arm])
        assert moving.in_collision(q) == world.in_collision(q)


def test_ten_thousand_obstacles_build_and_the_one_in_the_way_is_named(panda):
    q = panda.configuration("home")
    hand = panda.frame_pose("panda_hand_tcp", q)
    rng = np.random.default_rng(9)
    radius, angle = rng.uniform(1.5, 12.0, 10_000), rng.uniform(0.0, 2.0 * np.pi, 10_000)  # out of the arm's reach
    centres = np.column_stack([radius * np.cos(angle), radius * np.sin(angle), rng.uniform(0.0, 1.2, 10_000)])
    names = [f"box{k}" for k in range(10_000)] + ["in_the_way"]
    shapes = [coal.Box(*rng.uniform(0.01, 0.06, 3)) for _ in range(10_000)] + [coal.Box(0.05, 0.05, 0.05)]
    placements = [pin.SE3(np.eye(3), c) for c in centres] + [pin.SE3(np.eye(3), hand[:3, 3].copy())]
    world = collision.CollisionWorld.build(panda.model, panda.geometry, [], ObstacleTree(names, shapes, placements))
    assert len(world.obstacles) == 10_001 and world.geometry.ngeoms == panda.geometry.ngeoms
    assert world.in_collision(q) and not panda.in_collision(q)
    assert {b for _, b in world.collisions(q)} == {"in_the_way"}
    away = q.copy()
    away[0] += 1.5  # the arm swings 1.5 rad about its first joint, away from the box
    assert not world.in_collision(away) and world.collisions(away) == []


def test_scene_check_names_the_obstacle_in_the_way_among_thousands(tmp_path, panda):
    start = load_scene(_scene_file(tmp_path, 0, seed=10), panda).start
    hand = panda.frame_position("panda_hand_tcp", start)
    path = _scene_file(tmp_path, 2_000, seed=10, radius=(1.5, 8.0))
    path.write_text(path.read_text().replace("obstacles:\n", "obstacles:\n  - {name: in_the_way, shape: box, "
                    f"size: [0.05, 0.05, 0.05], pose: {{xyz: [{hand[0]:.4f}, {hand[1]:.4f}, {hand[2]:.4f}]}}}}\n", 1))
    problems = check_scene(load_scene(path, panda))
    assert problems and all("in_the_way" in p for p in problems)


def test_an_obstacle_tree_pickles_as_its_shapes(tmp_path, panda):
    import pickle

    tree = load_scene(_scene_file(tmp_path, 50, seed=11, sides=(0.1, 0.3)), panda).obstacle_tree()
    copy = pickle.loads(pickle.dumps(tree))
    assert copy.names == tree.names and len(copy) == 50
    probe, hit = coal.Sphere(0.4), 0
    for centre in np.random.default_rng(12).uniform(-1.0, 1.0, (20, 3)):
        placement = pin.SE3(np.eye(3), centre)
        assert copy.hits(probe, placement) == tree.hits(probe, placement)
        hit += bool(tree.hits(probe, placement))
    assert 0 < hit < 20


def test_a_tree_of_no_obstacles_is_empty_and_infinitely_far():
    tree = ObstacleTree([], [], [])
    assert len(tree) == 0 and tree.distance_to([], [], []) == float("inf")
