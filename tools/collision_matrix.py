"""An SRDF collision matrix computed like MoveIt's setup assistant, with pinocchio and coal.

Link pairs are disabled when they are

* ``Adjacent``: parent and child in the URDF link tree (links without geometry are
  skipped over, so a finger's proximal link is adjacent to the palm across its
  geometry-less abduction link);
* ``Default``: in collision at the named configuration ``home``;
* ``Always``: in collision in at least 95 % of the first 1000 random configurations;
* ``Never``: never closer than ``NEVER_MARGIN`` in any of the random configurations.

Random configurations (uniform, each joint near a limit with probability 0.3) vary one
sampled group set at a time (e.g. one arm with its hand)
with everything else at ``home``; pairs between different sampled sets (the two arms)
are never disabled as ``Never``, since bimanual tasks bring them together on purpose
and random sampling under-samples such contacts.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from collections import defaultdict
from pathlib import Path

import numpy as np
import pinocchio as pin

NEVER_MARGIN = 0.05   # m: a pair counts as "never" only if it stayed this far apart
ALWAYS_FRACTION = 0.95
EDGE_PROBABILITY = 0.3   # per joint and sample: a value within EDGE_BAND of a limit
EDGE_BAND = 0.1
ALWAYS_SAMPLES = 1000   # the first samples decide "always"; later ones only refute "never"


def load(urdf_path: Path, package_dirs: list[str] | None = None):
    """Pinocchio model (mimic joints coupled) and collision geometry of ``urdf_path``."""
    model = pin.buildModelFromUrdf(str(urdf_path), mimic=True)
    geom = pin.buildGeomFromUrdf(model, str(urdf_path), pin.COLLISION, package_dirs=package_dirs or [])
    return model, geom


def link_tree(urdf_path: Path) -> tuple[dict[str, str], set[str]]:
    """Parent link of every child link, and the set of links that carry collision geometry."""
    root = ET.parse(urdf_path).getroot()
    parent = {j.find("child").get("link"): j.find("parent").get("link") for j in root.iter("joint")}
    with_geometry = {link.get("name") for link in root.iter("link") if link.find("collision") is not None}
    return parent, with_geometry


def adjacent_pairs(urdf_path: Path) -> set[tuple[str, str]]:
    """Pairs of links with geometry that are parent and child once geometry-less links are skipped."""
    parent, with_geometry = link_tree(urdf_path)
    pairs = set()
    for link in with_geometry:
        up = parent.get(link)
        while up is not None and up not in with_geometry:
            up = parent.get(up)
        if up is not None:
            pairs.add(tuple(sorted((link, up))))
    return pairs


def geometry_links(model: pin.Model, geom: pin.GeometryModel) -> list[str]:
    """The URDF link name of each geometry object (its parent frame)."""
    return [model.frames[g.parentFrame].name for g in geom.geometryObjects]


def configuration(model: pin.Model, values: dict[str, float]) -> np.ndarray:
    """Neutral configuration with the named joints set (mimic joints are skipped)."""
    q = pin.neutral(model)
    for name, value in values.items():
        joint = model.joints[model.getJointId(name)]
        if joint.nq == 1:
            q[joint.idx_q] = value
    return q


def _pair_distances(model, data, geom, gdata, q, pair_ids) -> np.ndarray:
    pin.updateGeometryPlacements(model, data, geom, gdata, q)
    out = np.empty(len(pair_ids))
    for k, index in enumerate(pair_ids):
        out[k] = pin.computeDistance(geom, gdata, int(index)).min_distance
    return out


def classify_pairs(urdf_path: Path, home: dict[str, float], sampled_sets: list[list[str]],
                   set_joints: dict[str, list[str]], samples: int, seed: int,
                   package_dirs: list[str] | None = None) -> dict[tuple[str, str], str]:
    """Link pair → reason (Adjacent, Default, Always, Never) for the pairs to disable."""
    model, geom = load(urdf_path, package_dirs)
    data = model.createData()
    links = geometry_links(model, geom)
    reasons: dict[tuple[str, str], str] = {p: "Adjacent" for p in adjacent_pairs(urdf_path)}

    geom.addAllCollisionPairs()
    by_links: dict[tuple[str, str], list[int]] = defaultdict(list)
    for index, cp in enumerate(geom.collisionPairs):
        a, b = links[cp.first], links[cp.second]
        if a != b:
            by_links[tuple(sorted((a, b)))].append(index)
    gdata = pin.GeometryData(geom)

    q_home = configuration(model, home)
    home_dist = _pair_distances(model, data, geom, gdata, q_home, range(len(geom.collisionPairs)))
    for pair, ids in by_links.items():
        if pair not in reasons and min(home_dist[i] for i in ids) <= 0.0:
            reasons[pair] = "Default"

    rng = np.random.default_rng(seed)
    set_of_link = _set_of_link(model, geom, links, sampled_sets, set_joints)
    for group_set in sampled_sets:
        members = [j for g in group_set for j in set_joints[g]]
        candidates = {p: ids for p, ids in by_links.items() if p not in reasons
                      and {set_of_link.get(p[0]), set_of_link.get(p[1])} <= {tuple(group_set), None}
                      and tuple(group_set) in (set_of_link.get(p[0]), set_of_link.get(p[1]))}
        live = {p: list(ids) for p, ids in candidates.items()}
        hits = {p: 0 for p in candidates}
        joints = [model.joints[model.getJointId(n)] for n in members]
        idx_q = [j.idx_q for j in joints]
        lo, hi = model.lowerPositionLimit[idx_q], model.upperPositionLimit[idx_q]
        active_count = -1
        _set_margin(gdata, 0.0)   # the first samples count true collisions ("always")
        for k in range(samples):
            q = q_home.copy()
            q[idx_q] = sample_joints(rng, lo, hi)
            if active_count != len(live):
                _set_active(gdata, [i for ids in live.values() for i in ids], len(geom.collisionPairs))
                active_count = len(live)
            pin.computeCollisions(model, data, geom, gdata, q, False)
            results = gdata.collisionResults
            for pair in list(live):
                if any(results[i].isCollision() for i in live[pair]):
                    hits[pair] += 1
                    if k >= ALWAYS_SAMPLES:   # after the first samples only "never" candidates stay
                        del live[pair]
            if k == ALWAYS_SAMPLES - 1:
                for pair in list(live):
                    if hits[pair] >= ALWAYS_FRACTION * ALWAYS_SAMPLES:
                        reasons[pair] = "Always"
                        del live[pair]
                    elif hits[pair]:
                        del live[pair]
                _set_margin(gdata, NEVER_MARGIN)   # from now on "hit" = closer than the margin
        for pair in live:
            reasons[pair] = "Never"
    return reasons


def sample_joints(rng: np.random.Generator, lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
    """Uniform joint values, with each joint put near one of its limits with probability
    ``EDGE_PROBABILITY``: folded configurations (several joints at their limits, where a
    hand reaches back to its own shoulder) are rare under uniform sampling alone."""
    values = rng.uniform(lo, hi)
    edge = rng.random(len(lo)) < EDGE_PROBABILITY
    near = rng.uniform(0.0, EDGE_BAND, len(lo)) * (hi - lo)
    at_upper = rng.random(len(lo)) < 0.5
    values[edge] = np.where(at_upper, hi - near, lo + near)[edge]
    return values


def _set_margin(gdata: pin.GeometryData, margin: float) -> None:
    for request in gdata.collisionRequests:
        request.security_margin = margin


def _set_active(gdata: pin.GeometryData, active: list[int], n_pairs: int) -> None:
    flags = np.zeros(n_pairs, dtype=bool)
    flags[active] = True
    for index in range(n_pairs):
        gdata.activateCollisionPair(index) if flags[index] else gdata.deactivateCollisionPair(index)


def _set_of_link(model, geom, links, sampled_sets, set_joints) -> dict[str, tuple[str, ...]]:
    """Link → the sampled group set whose joints move it (None: moved by none, e.g. the mount)."""
    out: dict[str, tuple[str, ...]] = {}
    for g, name in zip(geom.geometryObjects, links):
        joint = g.parentJoint
        chain = set()
        while joint > 0:
            chain.add(model.names[joint])
            joint = model.parents[joint]
        for group_set in sampled_sets:
            if chain & {j for grp in group_set for j in set_joints[grp]}:
                out[name] = tuple(group_set)
    return out


def build_srdf(urdf_path: Path, robot_name: str, groups: dict[str, dict], states: dict[str, dict[str, float]],
               samples: int, seed: int, sampled_groups: list[list[str]],
               package_dirs: list[str] | None = None) -> str:
    """SRDF text: groups (``chain`` (base, tip) or ``joints``), group states, disabled pairs."""
    set_joints = {name: _group_joints(urdf_path, spec) for name, spec in groups.items()}
    reasons = classify_pairs(urdf_path, states["home"], sampled_groups, set_joints, samples, seed, package_dirs)
    root = ET.Element("robot", name=robot_name)
    for name, spec in groups.items():
        group = ET.SubElement(root, "group", name=name)
        if "chain" in spec:
            ET.SubElement(group, "chain", base_link=spec["chain"][0], tip_link=spec["chain"][1])
        for joint in spec.get("joints", []):
            ET.SubElement(group, "joint", name=joint)
    for state, values in states.items():
        for name, spec in groups.items():
            el = ET.SubElement(root, "group_state", name=state, group=name)
            for joint in set_joints[name]:
                ET.SubElement(el, "joint", name=joint, value=f"{values[joint]:.6g}")
    counts: dict[str, int] = defaultdict(int)
    for (a, b), reason in sorted(reasons.items()):
        ET.SubElement(root, "disable_collisions", link1=a, link2=b, reason=reason)
        counts[reason] += 1
    tree = ET.ElementTree(root)
    ET.indent(tree, space="  ")
    summary = ", ".join(f"{n} {r}" for r, n in sorted(counts.items()))
    header = (f"generated by tools/collision_matrix.py ({samples} random configurations per arm, seed {seed}, "
              f"never-margin {NEVER_MARGIN} m): {summary}; do not edit")
    return f'<?xml version="1.0"?>\n<!-- {header} -->\n{ET.tostring(root, encoding="unicode")}\n'


def _group_joints(urdf_path: Path, spec: dict) -> list[str]:
    """Independent (non-mimic, non-fixed) joints of a group spec."""
    if "joints" in spec:
        return list(spec["joints"])
    base, tip = spec["chain"]
    root = ET.parse(urdf_path).getroot()
    by_child = {j.find("child").get("link"): j for j in root.iter("joint")}
    names = []
    link = tip
    while link != base:
        joint = by_child[link]
        if joint.get("type") != "fixed" and joint.find("mimic") is None:
            names.append(joint.get("name"))
        link = joint.find("parent").get("link")
    return names[::-1]
