"""Obstacles in a row go into the tree in a fixed shuffled order, with unchanged answers."""

from __future__ import annotations

import coal
import numpy as np
import pinocchio as pin

from stratgraph_cli.world import obstacles
from stratgraph_cli.world.obstacles import ObstacleTree, insertion_order

ROW = 2_000


def _row(count: int = ROW):
    """``count`` 1 cm boxes in a row along x, 1 mm apart (sorted positions: the worst order)."""
    names = [f"o{k}" for k in range(count)]
    shapes = [coal.Box(0.01, 0.01, 0.01) for _ in range(count)]
    placements = [pin.SE3(np.eye(3), np.array([5.0 + 0.001 * k, 0.0, 0.0])) for k in range(count)]
    return names, shapes, placements


def _brute_hits(shapes, placements, probe, at) -> list[int]:
    t = coal.Transform3s(at.rotation, at.translation)
    return [k for k, (g, p) in enumerate(zip(shapes, placements))
            if coal.collide(probe, t, g, coal.Transform3s(p.rotation, p.translation),
                            coal.CollisionRequest(), coal.CollisionResult())]


def test_the_insertion_order_is_a_fixed_permutation_far_from_sorted():
    order = insertion_order(ROW)
    assert sorted(order) == list(range(ROW)) and order == insertion_order(ROW)
    rising = sum(b > a for a, b in zip(order, order[1:]))
    assert 0.4 * ROW < rising < 0.6 * ROW  # sorted input, registered as given, would rise every step
    assert insertion_order(0) == [] and insertion_order(1) == [0]


def test_a_row_of_obstacles_is_registered_shuffled_not_in_file_order(monkeypatch):
    registered: list[float] = []

    class Recording(coal.DynamicAABBTreeCollisionManager):
        def registerObject(self, obj):  # noqa: N802 (coal's name)
            registered.append(float(obj.getTranslation()[0]))
            super().registerObject(obj)

    monkeypatch.setattr(obstacles.coal, "DynamicAABBTreeCollisionManager", Recording)
    tree = ObstacleTree(*_row())
    assert len(registered) == ROW and sorted(registered) == [p.translation[0] for p in tree.placements]
    assert registered != sorted(registered)
    assert [float(tree.placements[k].translation[0]) for k in insertion_order(ROW)] == registered


def test_a_row_of_obstacles_answers_what_pairwise_coal_answers():
    names, shapes, placements = _row()
    tree = ObstacleTree(names, shapes, placements)
    rng = np.random.default_rng(3)
    hit = 0
    for x in np.concatenate([rng.uniform(4.9, 7.1, 40), [4.98, 7.02]]):  # inside, beyond both ends
        at = pin.SE3(np.eye(3), np.array([x, rng.uniform(-0.01, 0.01), 0.0]))
        probe = coal.Sphere(0.003)
        expected = _brute_hits(shapes, placements, probe, at)
        assert tree.hits(probe, at) == expected
        movers = coal.DynamicAABBTreeCollisionManager()
        obj = coal.CollisionObject(probe, coal.Transform3s(at.rotation, at.translation))
        obj.computeAABB()
        movers.registerObject(obj)
        movers.setup()
        assert tree.collides_with(movers) == bool(expected)
        hit += bool(expected)
    assert 10 < hit < 42


def test_the_tree_does_not_depend_on_the_order_of_the_file():
    names, shapes, placements = _row(500)
    reverse = ObstacleTree(names[::-1], shapes[::-1], placements[::-1])
    forward = ObstacleTree(names, shapes, placements)
    for x in np.linspace(4.99, 5.51, 60):
        at = pin.SE3(np.eye(3), np.array([x, 0.0, 0.0]))
        probe = coal.Box(0.002, 0.002, 0.002)
        assert ({forward.names[k] for k in forward.hits(probe, at)}
                == {reverse.names[k] for k in reverse.hits(probe, at)})
