"""Checking a URDF's collision elements before urdfdom reads them.

urdfdom drops a collision element it cannot parse (a NaN radius, a box without a
size) with a message on stderr, and accepts a negative radius; pinocchio then builds
a model with fewer geometries and no word of it. Here every ``<collision>`` of every
link is read first: each names one shape with finite, positive sizes (m), a mesh's
scale is finite and non-zero, and an ``<origin>`` is finite. A mesh file is found as
pinocchio finds it (in the robot's folder, then beside it, then in installed packages);
a relative one must lie in the robot's folder (or the package of its URDF), a
``package://PACKAGE/PATH`` one in that package; absolute paths and other URIs are
refused, as in robot.yaml. Anything else is a :class:`RobotError` naming the file, the
link and the cause.
"""

from __future__ import annotations

import math
import os
import xml.etree.ElementTree as ElementTree
from pathlib import Path

from stratgraph_cli.errors import RobotError

#: Shape element -> its attributes that are lengths (m): (attribute, number of values).
_SIZES = {"box": (("size", 3),), "cylinder": (("radius", 1), ("length", 1)), "sphere": (("radius", 1),),
          "capsule": (("radius", 1), ("length", 1))}


def check_collision_elements(text: str, urdf: Path, package_dirs: tuple[Path, ...] = (),
                             folders: tuple[Path, ...] = (), folder_name: str = "the robot's folder",
                             ) -> tuple[tuple[str, Path], ...]:
    """Raise RobotError for the first collision element of ``text`` (the URDF at ``urdf``)
    that is not sound; return each collision mesh as (where, resolved file). Mesh files
    are looked for as pinocchio does (see :func:`_mesh_file`)."""
    try:
        root = ElementTree.fromstring(text)
    except ElementTree.ParseError as exc:
        raise RobotError(f"{urdf}: not a loadable URDF: not well-formed XML ({exc})") from None
    meshes: list[tuple[str, Path]] = []
    for link in root.iter("link"):
        name = link.get("name", "?")
        for number, collision in enumerate(link.findall("collision"), start=1):
            where = f"{urdf}: link {name!r}: collision {number}"
            _check_origin(collision.find("origin"), where)
            filename = _check_geometry(collision.find("geometry"), where)
            if filename is not None:
                meshes.append((where, _mesh_file(filename, package_dirs, folders, folder_name, where)))
    return tuple(meshes)


def _search_dirs(package_dirs: tuple[Path, ...]) -> list[Path]:
    """pinocchio's folders for mesh files: the given ones, then ROS's (ROS_PACKAGE_PATH, AMENT_PREFIX_PATH/share)."""
    ros = [Path(d) for d in os.environ.get("ROS_PACKAGE_PATH", "").split(os.pathsep) if d]
    ros += [Path(d) / "share" for d in os.environ.get("AMENT_PREFIX_PATH", "").split(os.pathsep) if d]
    return list(package_dirs) + ros


def _mesh_file(filename: str, package_dirs: tuple[Path, ...], folders: tuple[Path, ...], folder_name: str,
               where: str) -> Path:
    """The file pinocchio opens for a mesh ``filename`` (the first search folder that has
    it); RobotError unless it lies in ``folders`` (a relative path) or in the package a
    ``package://PACKAGE/PATH`` names. Absolute paths and other URIs are refused."""
    shown = repr(filename if len(filename) <= 40 else filename[:40] + "...")
    scheme, uri, rest = filename.partition("://")
    if (uri and scheme not in ("package", "model")) or (not uri and Path(filename).is_absolute()):
        what = f"a {scheme}:// URI, which is not opened" if uri else "an absolute path"
        raise RobotError(f"{where}: mesh {shown} is {what}; mesh paths in a robot description are "
                         "relative to the robot's folder or package://PACKAGE/PATH")
    if uri:
        package, _, inner = rest.partition("/")
        if package in ("", ".", "..") or not inner:
            raise RobotError(f"{where}: mesh {shown} is not package://PACKAGE/PATH")
        roots, name = [d / package for d in _search_dirs(package_dirs)], f"package {package}"
    else:
        roots, inner, name = _search_dirs(package_dirs), filename, folder_name
    for root in roots:
        candidate = root / inner
        if candidate.exists():  # the first folder that has it, as pinocchio picks
            resolved = candidate.resolve()
            allowed = [root] if uri else folders
            if not any(resolved.is_relative_to(f.resolve()) for f in allowed):
                raise RobotError(f"{where}: mesh {shown} leads out of {name}")
            return _a_file(resolved, shown, where)
    raise RobotError(f"{where}: mesh {shown}: file not found in {name}" + ("" if not uri else
                     " (a package is looked for in the robot's folder, beside it and among installed ones)"))


def _a_file(path: Path, shown: str, where: str) -> Path:
    if not path.is_file():
        raise RobotError(f"{where}: mesh {shown}: not a file: {path}")
    return path


def unreadable_mesh(meshes: tuple[tuple[str, Path], ...]) -> RobotError | None:
    """The error for the first of ``meshes`` (from :func:`check_collision_elements`) that
    coal cannot read as a mesh, or None (called only once loading has failed)."""
    import coal

    for where, path in meshes:
        try:
            coal.MeshLoader().load(str(path))
        except (RuntimeError, ValueError, MemoryError):
            return RobotError(f"{where}: mesh {path} could not be read as a mesh")
    return None


def _numbers(raw: str | None, count: int, what: str, where: str) -> tuple[float, ...]:
    """``count`` finite numbers of a space-separated attribute; RobotError otherwise."""
    if raw is None:
        raise RobotError(f"{where}: {what} is missing")
    parts = raw.split()
    shown = raw if len(raw) <= 40 else raw[:40] + "..."
    try:
        values = tuple(float(p) for p in parts)
    except ValueError:
        raise RobotError(f"{where}: {what} {shown!r} is not {count} number(s)") from None
    if len(values) != count:
        raise RobotError(f"{where}: {what} {shown!r} is not {count} number(s)")
    if not all(math.isfinite(v) for v in values):
        raise RobotError(f"{where}: {what} {shown!r} is not finite")
    return values


def _check_origin(origin: ElementTree.Element | None, where: str) -> None:
    if origin is None:
        return
    for attribute in ("xyz", "rpy"):
        if origin.get(attribute) is not None:
            _numbers(origin.get(attribute), 3, f"origin {attribute}", where)


def _check_geometry(geometry: ElementTree.Element | None, where: str) -> str | None:
    """Check one ``<geometry>``; the mesh's filename if it is a mesh, else None."""
    if geometry is None:
        raise RobotError(f"{where}: has no <geometry>")
    shapes = list(geometry)
    if len(shapes) != 1:
        raise RobotError(f"{where}: <geometry> holds {len(shapes)} shapes, expected one")
    shape = shapes[0]
    if shape.tag == "mesh":
        if not shape.get("filename"):
            raise RobotError(f"{where}: mesh has no filename")
        if shape.get("scale") is not None:
            scale = _numbers(shape.get("scale"), 3, "mesh scale", where)
            if 0.0 in scale:
                raise RobotError(f"{where}: mesh scale {shape.get('scale')!r} has a zero factor")
        return shape.get("filename")
    if shape.tag not in _SIZES:
        raise RobotError(f"{where}: unknown shape <{shape.tag}> (expected box, cylinder, sphere, capsule or mesh)")
    for attribute, count in _SIZES[shape.tag]:
        values = _numbers(shape.get(attribute), count, f"{shape.tag} {attribute}", where)
        if any(v <= 0.0 for v in values):
            raise RobotError(f"{where}: {shape.tag} {attribute} {shape.get(attribute)!r} must be positive (m)")
    return None
