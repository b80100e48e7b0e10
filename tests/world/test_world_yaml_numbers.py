"""YAML 1.2 exponent floats (``1e-1``) are numbers in every YAML file; quoted, they stay strings."""

from __future__ import annotations

import pytest

from stratgraph_cli.errors import SceneError
from stratgraph_cli.files import load_yaml
from stratgraph_cli.world import read_description
from stratgraph_cli.world.scene import load_scene

SCENE = """robot: panda
start: {{panda_joint1: {joint1}, panda_joint2: -0.6474, panda_joint3: 0.4403, panda_joint4: -2.9218,
        panda_joint5: -2.4421, panda_joint6: 2.3902, panda_joint7: 0.5244, panda_finger_joint1: 0.03}}
obstacles:
  - {{name: wall, shape: box, size: [{side}, 1, 1], pose: {{xyz: [3, 0, 0]}}}}
"""


@pytest.mark.parametrize("text, value", [("1e-1", 0.1), ("5E2", 500.0), ("-3e+4", -30000.0), (".5e3", 500.0),
                                         ("1.5e-3", 0.0015), ("+2e0", 2.0)])
def test_exponent_floats_are_numbers(text, value):
    loaded = load_yaml(f"a: {text}\nb: [{text}]\n")
    assert loaded == {"a": value, "b": [value]} and isinstance(loaded["a"], float)


@pytest.mark.parametrize("text", ["'1e-1'", '"5e-2"', "1e", "e5", "1.2.3e4", "1e-1x"])
def test_quoted_or_malformed_exponents_stay_strings(text):
    assert isinstance(load_yaml(f"a: {text}\n")["a"], str)


def test_yaml_11_numbers_read_as_before():
    assert load_yaml("[1, 1.0, 0x1f, 1_000, .inf, 12]") == [1, 1.0, 31, 1000, float("inf"), 12]


def test_a_scene_with_exponent_numbers_loads_them(tmp_path, panda):
    path = tmp_path / "scene.yaml"
    path.write_text(SCENE.format(joint1="1e-1", side="5e-2"))
    scene = load_scene(path, panda)
    assert scene.start[panda.q_index("panda_joint1")] == pytest.approx(0.1)
    assert scene.obstacles[0].primitive.size == pytest.approx((0.05, 1.0, 1.0))


def test_a_quoted_exponent_in_a_scene_is_still_refused(tmp_path, panda):
    path = tmp_path / "scene.yaml"
    path.write_text(SCENE.format(joint1="'1e-1'", side="5e-2"))
    with pytest.raises(SceneError, match=r"start.panda_joint1: expected a number \(rad or m\), got '1e-1'"):
        load_scene(path, panda)
    path.write_text(SCENE.format(joint1="1e-1", side="'5e-2'"))
    with pytest.raises(SceneError, match=r"size: expected finite numbers, got '5e-2'"):
        load_scene(path, panda)


def test_a_huge_exponent_is_refused_as_not_finite(tmp_path, panda):
    path = tmp_path / "scene.yaml"
    path.write_text(SCENE.format(joint1="1e400", side="5e-2"))
    with pytest.raises(SceneError, match=r"expected a number \(rad or m\), got inf"):
        load_scene(path, panda)


def test_robot_yaml_reads_exponent_numbers(tmp_path):
    (tmp_path / "two.urdf").write_text("""<?xml version="1.0"?>
<robot name="two"><link name="base"/><link name="tool"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="tool"/>
    <axis xyz="0 0 1"/><limit lower="-2" upper="2" velocity="1" effort="10"/></joint></robot>
""")
    (tmp_path / "robot.yaml").write_text("name: two\nurdf: two.urdf\nmanipulators:\n  H1: {tip: tool, joints: [j1]}\n"
                                         "configurations:\n  home: {j1: 25e-2}\n")
    assert read_description(tmp_path / "robot.yaml").configurations["home"] == {"j1": 0.25}
