"""A URDF's joint limits and mesh files: inverted limits, meshes outside the robot's folder,
and a file that is no mesh are one-line errors naming the cause."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

from stratgraph_cli.errors import RobotError
from stratgraph_cli.world import load_robot, read_description

URDF = """<?xml version="1.0"?>
<robot name="two">
  <link name="base"><collision><geometry>{shape}</geometry></collision></link>
  <link name="tool"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="tool"/>
    <axis xyz="0 0 1"/><limit lower="{lower}" upper="{upper}" velocity="1" effort="10"/></joint>
</robot>
"""
ROBOT = "name: two\nurdf: {urdf}\nmanipulators:\n  H1: {{tip: tool, joints: [j1]}}\n"
STL = """solid t
facet normal 0 0 1
outer loop
vertex 0 0 0
vertex 0.1 0 0
vertex 0 0.1 0
endloop
endfacet
endsolid t
"""
BOX = '<box size="0.1 0.1 0.1"/>'


def _robot(folder: Path, shape: str = BOX, lower: str = "-1", upper: str = "1", urdf: str = "two.urdf") -> Path:
    folder.mkdir(parents=True, exist_ok=True)
    (folder / urdf).parent.mkdir(parents=True, exist_ok=True)
    (folder / urdf).write_text(URDF.format(shape=shape, lower=lower, upper=upper))
    (folder / "robot.yaml").write_text(ROBOT.format(urdf=urdf))
    return folder / "robot.yaml"


def _mesh(filename: str) -> str:
    return f'<mesh filename="{filename}"/>'


def _cli(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "stratgraph_cli", *args], capture_output=True, text=True,
                          timeout=120, env={**os.environ, "NO_COLOR": "1"})


# ---- joint limits ---------------------------------------------------------------------
def test_an_inverted_joint_limit_is_refused_when_loading(tmp_path):
    with pytest.raises(RobotError, match=r"two.urdf: joint j1: lower limit 1 is above its upper limit -1$"):
        load_robot(_robot(tmp_path, lower="1", upper="-1"))


def test_robot_check_reports_an_inverted_limit_in_one_line(tmp_path):
    done = _cli("robot", "check", str(_robot(tmp_path, lower="1", upper="-1")))
    assert done.returncode == 2 and "Traceback" not in done.stderr
    assert done.stderr.strip().splitlines() == [
        f"stratgraph: error: {tmp_path / 'two.urdf'}: joint j1: lower limit 1 is above its upper limit -1"]


def test_equal_limits_are_a_joint_that_cannot_move_not_an_error(tmp_path):
    robot = load_robot(_robot(tmp_path, lower="0.5", upper="0.5"))
    assert robot.lower[0] == robot.upper[0] == 0.5


# ---- mesh files -----------------------------------------------------------------------
def test_a_mesh_in_the_robot_folder_loads_and_is_listed(tmp_path):
    (tmp_path / "meshes").mkdir()
    (tmp_path / "meshes" / "m.stl").write_text(STL)
    path = _robot(tmp_path, _mesh("meshes/m.stl"), urdf="urdf/two.urdf")  # relative to the robot's folder
    desc = read_description(path)
    assert [p for _, p in desc.meshes] == [(tmp_path / "meshes" / "m.stl").resolve()]
    assert load_robot(path).geometry.ngeoms == 1


def test_a_package_mesh_beside_the_robot_folder_loads(tmp_path):
    (tmp_path / "two" / "meshes").mkdir(parents=True)
    (tmp_path / "two" / "meshes" / "m.stl").write_text(STL)
    assert load_robot(_robot(tmp_path / "two", _mesh("package://two/meshes/m.stl"))).geometry.ngeoms == 1


@pytest.mark.parametrize("filename, cause", [
    ("/etc/passwd", "mesh '/etc/passwd' is an absolute path; mesh paths in a robot description are relative to "
                    "the robot's folder or package://PACKAGE/PATH"),
    ("http://example.com/m.stl", "mesh 'http://example.com/m.stl' is a http:// URI, which is not opened; mesh "
                                 "paths in a robot description are relative to"),
    ("file:///etc/passwd", "mesh 'file:///etc/passwd' is a file:// URI, which is not opened"),
    ("../outside.stl", "mesh '../outside.stl' leads out of the robot's folder"),
    ("package://two/../outside.stl", "mesh 'package://two/../outside.stl' leads out of package two"),
    ("package://../outside.stl", "mesh 'package://../outside.stl' is not package://PACKAGE/PATH"),
    ("missing.stl", "mesh 'missing.stl': file not found in the robot's folder"),
    ("package://nowhere/m.stl", "mesh 'package://nowhere/m.stl': file not found in package nowhere"),
])
def test_a_mesh_outside_the_robot_folder_is_refused_before_it_is_opened(tmp_path, filename, cause):
    (tmp_path / "outside.stl").write_text(STL)  # a readable mesh: only the path is wrong
    path = _robot(tmp_path / "two", _mesh(filename))
    with pytest.raises(RobotError) as info:
        read_description(path)
    message = str(info.value)
    assert message.startswith(f"{tmp_path / 'two' / 'two.urdf'}: link 'base': collision 1: {cause}")
    assert "\n" not in message


def test_a_relative_mesh_found_only_beside_the_robot_folder_is_refused(tmp_path):
    (tmp_path / "m.stl").write_text(STL)  # pinocchio would look beside the robot's folder next
    with pytest.raises(RobotError, match=r"mesh 'm.stl' leads out of the robot's folder"):
        read_description(_robot(tmp_path / "two", _mesh("m.stl")))


def test_a_symlink_out_of_the_robot_folder_is_refused(tmp_path):
    (tmp_path / "outside.stl").write_text(STL)
    (tmp_path / "two").mkdir()
    (tmp_path / "two" / "m.stl").symlink_to(tmp_path / "outside.stl")
    with pytest.raises(RobotError, match=r"mesh 'm.stl' leads out of the robot's folder"):
        read_description(_robot(tmp_path / "two", _mesh("m.stl")))


def test_a_file_that_is_no_mesh_is_named_in_the_error(tmp_path):
    (tmp_path / "bad.stl").write_text("this is not a mesh\n")
    path = _robot(tmp_path, _mesh("bad.stl"))
    with pytest.raises(RobotError) as info:
        load_robot(path)
    assert str(info.value) == (f"{tmp_path / 'two.urdf'}: link 'base': collision 1: mesh {tmp_path / 'bad.stl'} "
                               "could not be read as a mesh")
    done = _cli("robot", "check", str(path))
    assert done.returncode == 2 and "assimp" not in done.stderr and "Traceback" not in done.stderr
    assert "could not be read as a mesh" in done.stderr
