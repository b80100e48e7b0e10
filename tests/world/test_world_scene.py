"""Scenes: loading, validation errors, held objects following the hand, bindings."""

from __future__ import annotations

from pathlib import Path

import coal
import numpy as np
import pinocchio as pin
import pytest

from stratgraph_cli.errors import SceneError
from stratgraph_cli.world.check import check_scene
from stratgraph_cli.world.scene import default_scene, load_scene
from stratgraph_cli.world import load_robot

SCENE = """
robot: panda
objects:
  table: {type: Table, pose: {xyz: [0.65, 0.0, -0.75], rpy: [0.0, 0.0, 1.5707963267948966]}}
  box: {type: Box, pose: {xyz: [0.5, 0.2, 0.0]}, allow_contact: [G1]}
  bottle: {type: Bottle, held_by: H1, grasp: grasp}
obstacles:
  - {name: post, shape: cylinder, size: [0.05, 0.6], pose: {xyz: [0.3, -0.4, 0.3]}}
start: home
bind: {bottle: bottle, cup: box}
"""


@pytest.fixture(scope="module")
def panda():
    return load_robot("panda")


@pytest.fixture(scope="module")
def scene(panda, tmp_path_factory):
    path = tmp_path_factory.mktemp("scene") / "scene.yaml"
    path.write_text(SCENE)
    return load_scene(path, panda)


def _write(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "bad.yaml"
    path.write_text(text)
    return path


def test_scene_contents(scene, panda):
    assert set(scene.objects) == {"table", "box", "bottle"}
    assert scene.objects["bottle"].held_by == "H1" and scene.objects["bottle"].is_held
    assert [o.name for o in scene.obstacles] == ["post"]
    np.testing.assert_array_equal(scene.start, panda.configuration("home"))
    assert scene.bind_for(["bottle", "cup"]) == {"bottle": "bottle", "cup": "box"}
    assert scene.bind_for({"table": "Table"}) == {"table": "table"}  # unbound name = object name


def test_held_object_follows_the_tip(scene, panda):
    rng = np.random.default_rng(4)
    grasp = scene.objects["bottle"].type.frames["grasp"].matrix()
    world = scene.collision_world()
    data, geometry_data = world.model.createData(), pin.GeometryData(world.geometry)
    bottle_geoms = [i for i, n in enumerate(world.names) if n == "bottle"]
    body = scene.objects["bottle"].type.geometry[0].pose.matrix()
    for _ in range(10):
        q = panda.random_configuration(rng)
        tip = panda.frame_pose("panda_hand_tcp", q).copy()
        # the tip coincides with the bottle's grasp frame
        np.testing.assert_allclose(scene.frame_pose("bottle", "grasp", q), tip, atol=1e-12)
        np.testing.assert_allclose(scene.object_pose("bottle", q), tip @ np.linalg.inv(grasp), atol=1e-12)
        pin.updateGeometryPlacements(world.model, data, world.geometry, geometry_data, q)
        np.testing.assert_allclose(geometry_data.oMg[bottle_geoms[0]].homogeneous,
                                   tip @ np.linalg.inv(grasp) @ body, atol=1e-12)


def test_held_object_jacobian_matches_finite_differences(scene, panda):
    q = panda.random_configuration(np.random.default_rng(5))
    jacobian = scene.frame_jacobian("bottle", "opening", q)
    eps = 1e-6
    for i in range(panda.nq):
        dq = np.zeros(panda.nq)
        dq[i] = eps
        plus = scene.frame_pose("bottle", "opening", q + dq)[:3, 3]
        minus = scene.frame_pose("bottle", "opening", q - dq)[:3, 3]
        np.testing.assert_allclose(jacobian[:3, i], (plus - minus) / (2 * eps), atol=1e-6)
    assert not scene.frame_jacobian("box", "top", q).any()  # a placed object does not move


def test_held_object_is_not_checked_against_its_hand(scene, panda):
    world = scene.collision_world()
    q = scene.start.copy()
    q[panda.q_index("panda_finger_joint1")] = 0.0  # fingers closed: they overlap the bottle
    data, geometry_data = world.model.createData(), pin.GeometryData(world.geometry)
    pin.updateGeometryPlacements(world.model, data, world.geometry, geometry_data, q)
    bottle = [i for i, n in enumerate(world.names) if n == "bottle"]
    fingers = [i for i, n in enumerate(world.names) if n in ("panda_leftfinger", "panda_rightfinger", "panda_hand")]
    overlap = False
    for b in bottle:
        for f in fingers:
            ga, gb = world.geometry.geometryObjects[b].geometry, world.geometry.geometryObjects[f].geometry
            ta, tb = geometry_data.oMg[b], geometry_data.oMg[f]
            overlap |= coal.collide(ga, coal.Transform3s(ta.rotation, ta.translation),
                                    gb, coal.Transform3s(tb.rotation, tb.translation),
                                    coal.CollisionRequest(), coal.CollisionResult()) > 0
            assert (b, f) not in world.active_pairs and (f, b) not in world.active_pairs
    assert overlap  # the geometry really touches; the pair is excluded on purpose
    assert not any("bottle" in pair for pair in scene.collisions(q))


def test_held_object_collides_with_the_table(scene, panda):
    rng = np.random.default_rng(6)
    # the tip 2 cm above the table top, pointing down: the lying bottle (radius 3.5 cm) cuts the top
    target = np.array([[1.0, 0.0, 0.0, 0.45], [0.0, -1.0, 0.0, 0.0], [0.0, 0.0, -1.0, 0.02], [0, 0, 0, 1]])
    q = panda.ik("H1", target, scene.start, rng)
    assert q is not None
    pairs = {frozenset(p) for p in scene.collisions(q)}
    assert frozenset(("bottle", "table")) in pairs
    assert scene.in_collision(q) and panda.in_collision(q, scene)
    assert not panda.in_collision(q)  # no self-collision: it is the held bottle


def test_allow_contact_excludes_the_hand_only(scene):
    world = scene.collision_world()
    names = world.names
    pairs = {frozenset((names[a], names[b])) for a, b in world.active_pairs}
    assert frozenset(("box", "panda_leftfinger")) not in pairs
    assert frozenset(("box", "panda_link5")) in pairs
    assert frozenset(("table", "post")) not in pairs  # static against static is never checked
    assert frozenset(("bottle", "post")) in pairs


def test_start_collision_is_reported(tmp_path):
    path = _write(tmp_path, SCENE.replace("pose: {xyz: [0.3, -0.4, 0.3]}", "pose: {xyz: [0.3, 0.0, 0.5]}"))
    problems = check_scene(load_scene(path))
    assert any("post" in p and "collision" in p for p in problems)


def test_a_hand_without_a_tip_frame_cannot_hold_an_object(tmp_path):
    path = _write(tmp_path, "robot: baxter\nobjects:\n  box: {type: Box, held_by: G1, grasp: {xyz: [0.0, 0.0, 0.0]}}\n")
    with pytest.raises(SceneError) as info:
        load_scene(path)
    assert "objects.box.held_by: manipulator G1 has no tip frame" in str(info.value)


@pytest.mark.parametrize("edit, message", [
    (("type: Box", "type: Boxx"), "unknown object type 'Boxx'"),
    (("held_by: H1", "held_by: H7"), "no manipulator 'H7'"),
    (("xyz: [0.5, 0.2, 0.0]", "xyz: [0.5, 0.2]"), "objects.box.pose.xyz: expected a list of 3 numbers"),
    (("rpy: [0.0, 0.0, 1.5707963267948966]", "rpy: [0.0, .nan, 0.0]"), "expected finite numbers"),
    (("grasp: grasp", "grasp: handle"), "Bottle has no frame 'handle'"),
    (("start: home", "start: ready"), "no configuration 'ready'"),
    (("start: home", "start: {panda_joint9: 0.1}"), "no joint 'panda_joint9'"),
    (("start: home", "start: {panda_joint1: .inf}"), "start.panda_joint1: expected a number (rad or m), got inf"),
    (("shape: cylinder", "shape: cone"), "unknown shape 'cone'"),
    (("size: [0.05, 0.6]", "size: [0.05]"), "cylinder needs 2 positive size value(s)"),
    (("cup: box", "cup: mug"), "bind.cup: no object 'mug'"),
    (("robot: panda", "robot: panda\nlights: on"), "unknown key 'lights'"),
    (("  box: {", "  post: {"), "the name 'post' is used twice"),
    (("objects:", "objects: ["), "bad.yaml:"),
    (("robot: panda", "robot: pandaa"), "robot: pandaa: no such robot"),
])
def test_bad_scenes_give_one_line_scene_errors(tmp_path, edit, message):
    path = _write(tmp_path, SCENE.replace(*edit))
    with pytest.raises(SceneError) as info:
        load_scene(path)
    text = str(info.value)
    assert message in text and str(path) in text and "\n" not in text


def test_unbound_parameter_is_an_error(scene):
    with pytest.raises(SceneError, match="strategy parameter 'glass' is not bound"):
        scene.bind_for(["bottle", "glass"])


def test_default_scene_of_a_robot(panda):
    assert default_scene(panda).name == "panda_pour.yaml"
    assert load_scene(default_scene(panda), panda).objects["bottle"].held_by == "H1"
