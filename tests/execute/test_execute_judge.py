"""What the judge lets a hand touch: ``allow_contact: [G1]`` exempts the whole hand G1 —
the links its joints move and the palm they are mounted on (with the Barrett hand's F3
knuckle, fixed to it) — and nothing of the arm it is fixed to."""

from __future__ import annotations

import numpy as np
import pytest
import yaml

from stratgraph_cli import resources
from stratgraph_cli.world import load_robot
from stratgraph_cli.world.scene import load_scene


def _scene_with_box_at_palm(tmp_path, allow):
    robot = load_robot("ur5-barrett")
    q = robot.configuration("home")
    palm = robot.frame_pose("G1_palm", q)
    centre = palm[:3, 3] + palm[:3, 2] * 0.036 - np.array([0.0, 0.0, 0.04])  # box's origin is its bottom
    raw = yaml.safe_load((resources.scenes_dir() / "force_grasp.yaml").read_text())
    raw["objects"]["box"]["pose"] = {"xyz": [float(v) for v in centre], "rpy": [0.0, 0.0, 0.0]}
    raw["objects"]["box"]["allow_contact"] = allow
    path = tmp_path / f"box_at_palm_{len(allow)}.yaml"
    path.write_text(yaml.safe_dump(raw))
    return load_scene(path, robot), q


@pytest.mark.parametrize("allow", [[], ["G1"]])
def test_a_hand_allowed_to_touch_an_object_touches_it_with_its_palm_too(tmp_path, allow):
    scene, q = _scene_with_box_at_palm(tmp_path, allow)
    pairs = scene.collisions(q)
    touching = {a for a, b in pairs if b == "box"} | {b for a, b in pairs if a == "box"}
    hand = {"G1_palm", "G1_f3_knuckle"}
    if allow:
        assert not touching & hand, touching
    else:
        assert hand <= touching, touching
    # the arm's links (the sensor's body, on the same joint as the palm) are never exempt
    assert "F1_body" in touching, touching
