"""Hypothesis strategies for the fuzzing harness: every kind of file stratgraph reads.

Strategy files come from the grammar (``grammar/stratgraph.lark``: use lines, strategies
with parameters, node declarations with windows and blocks, arcs with disjunctive
intervals, calls and blocks, conditional arcs, comments, any line-end convention) and
as mutants of those. YAML, JSON and MCAP inputs are a valid base document with hostile
edits: wrong kinds, non-finite and huge numbers, alias chains, deep nesting, duplicate
keys, truncation and flipped bytes.
"""

from __future__ import annotations

import json
from pathlib import Path

from hypothesis import strategies as st


CONSTRAINTS = [
    "bottle.q in Cone(a0 = 0 deg, a1 = 30 deg, h = 1) at world",
    "cup.r in Sphere(r0 = 300 mm, r1 = 2000 mm) at world",
    "bottle.opening.r in cup.opening",
    "bottle.opening.r in Sphere(r0 = 150 mm, r1 = 2000 mm) at cup.opening",
    "H1.r in Cube(r = [10 mm, 10 mm, 5 mm]) at world * Pose(xyz = [0 m, 0.1 m, 0 m], rpy = [0 deg, 0 deg, 90 deg])",
    "H1.theta[0..2] in Sphere(r0 = 0 deg, r1 = 10 deg)",
    "G1.fingertips.r in Sphere(r0 = 0 mm, r1 = 50 mm) at bottle",
    "cup in Clearance(d = 150 mm)",
    "bottle.r in Sphere(r0 = 0 mm, r1 = 20 mm) at start(bottle)",
    "bottle.q in Cone(a0 = 0 deg, a1 = 10 deg, h = 1) at start(bottle.opening) * Pose(xyz = [0 mm, 0 mm, 5 mm], rpy = [0 deg, 0 deg, 0 deg])",
]
UNITS = ["ms", "s"]
COMMENTS = ["# a comment", "#", "# -> { } [ ] not code", '# "quoted"', "# ünïcode ✓"]
LINE_ENDS = {"lf": "\n", "crlf": "\r\n", "cr": "\r"}


@st.composite
def bound(draw, allow_inf: bool = False) -> tuple[float, str]:
    if allow_inf and draw(st.booleans()):
        return float("inf"), "inf"
    value = draw(st.integers(0, 5000))
    unit = draw(st.sampled_from(UNITS))
    return value * (1e-3 if unit == "ms" else 1.0), f"{value} {unit}"


@st.composite
def intervals(draw) -> str:
    """``[lo, hi] | ...`` with each lo <= hi, written in ms or s."""
    out = []
    for _ in range(draw(st.integers(1, 3))):
        (lo, lo_text), (hi, hi_text) = draw(bound()), draw(bound(allow_inf=True))
        if lo > hi:
            (lo, lo_text), (hi, hi_text) = (hi, hi_text), (lo, lo_text)
        out.append(f"[{lo_text}, {hi_text}]")
    return " | ".join(out)


@st.composite
def block(draw, indent: str) -> str:
    items = draw(st.lists(st.sampled_from(CONSTRAINTS), max_size=3))
    if not items:
        return draw(st.sampled_from(["", " {}"]))
    inner = "".join(f"{indent}    {c}\n" for c in items)
    return " {\n" + inner + indent + "}"


@st.composite
def strategy_text(draw, name: str, callable_names: list[str]) -> str:
    """One ``strategy`` block whose graph is valid: a chain s -> n1 -> ... -> t plus forward arcs."""
    inner = [f"n{i}" for i in range(draw(st.integers(0, 5)))]
    order = ["s", *inner, "t"]
    lines = [f"strategy {name}(bottle: Bottle, cup: Cup) {{"]
    lines.append("    start s" + draw(block("    ")))
    window = f" at {draw(intervals())}" if draw(st.booleans()) else ""
    lines.append(f"    target t{window}" + draw(block("    ")))
    if inner:
        lines.append("    node " + ", ".join(inner))
    arcs = list(zip(order, order[1:]))
    extra = draw(st.lists(st.tuples(st.integers(0, len(order) - 1), st.integers(0, len(order) - 1)), max_size=4))
    arcs += [(order[i], order[j]) for i, j in extra if i < j]
    for a, b in arcs:
        text = f"    {a} -> {b}"
        if draw(st.booleans()):
            text += " " + draw(intervals())
        if callable_names and draw(st.integers(0, 4)) == 0:
            text += f" : {draw(st.sampled_from(callable_names))}(bottle = bottle, cup = cup)"
        else:
            text += draw(block("    "))
        lines.append(text)
    if inner and len(arcs) == len(order) - 1 and draw(st.booleans()):  # a chain: every inner node is a cut node
        back = draw(st.integers(1, len(inner)))
        source = order[draw(st.integers(back + 1, len(order) - 1))]
        lines.append(f"    cond {source} -> {order[back]} priority {draw(st.integers(0, 9))} when {{\n"
                     f"        {CONSTRAINTS[0]}\n    }}")
    lines.append("}")
    return "\n".join(lines)


@st.composite
def sg_file(draw) -> str:
    """A whole ``.sg`` file from the grammar, valid, with comments and one line-end convention."""
    names = [f"S{i}" for i in range(draw(st.integers(1, 3)))]
    parts = ['use Cup, Bottle from "objects"']
    for i, name in enumerate(names):
        parts.append(draw(strategy_text(name, names[:i])))
    lines = "\n\n".join(parts).split("\n")
    out = []
    for line in lines:
        if draw(st.integers(0, 6)) == 0:
            out.append(draw(st.sampled_from(COMMENTS)))
        if line.strip() and draw(st.integers(0, 6)) == 0:
            line += "  " + draw(st.sampled_from(COMMENTS))
        out.append(line)
    end = LINE_ENDS[draw(st.sampled_from(sorted(LINE_ENDS)))]
    return end.join(out) + end


MUTANT_TOKENS = ["{", "}", "(", ")", "[", "]", ",", "->", ":", "=", "|", "*", ".", "..", "in", "at", "world", "inf",
                 "start", "target", "node", "cond", "priority", "when", "use", "strategy", "Sphere", "Cone", "5 mm",
                 "1e999 s", "-3 s", "#", "\n", "\r", "\r\n", '"', "\x00", "é", "mm/s", "\t", "S0(bottle = cup)"]


@st.composite
def mutant(draw, text_strategy=None) -> str:
    """A text of ``text_strategy`` (default: :func:`sg_file`) with 1-4 random edits."""
    text = draw(text_strategy if text_strategy is not None else sg_file())
    for _ in range(draw(st.integers(1, 4))):
        i = draw(st.integers(0, len(text)))
        j = draw(st.integers(i, min(len(text), i + 40)))
        kind = draw(st.sampled_from(["delete", "insert", "duplicate", "truncate", "line ends"]))
        if kind == "delete":
            text = text[:i] + text[j:]
        elif kind == "insert":
            text = text[:i] + draw(st.sampled_from(MUTANT_TOKENS)) + text[i:]
        elif kind == "duplicate":
            text = text[:j] + text[i:j] + text[j:]
        elif kind == "truncate":
            text = text[:i]
        else:
            text = text[:i] + text[i:j].replace("\n", draw(st.sampled_from(["\r", "\r\n", "\n\r"]))) + text[j:]
    return text


# ---- YAML -----------------------------------------------------------------------------
def alias_chain(levels: int) -> str:
    """A YAML flow value behind an alias chain of 10**levels numbers (anchors defined inline)."""
    text = "&a0 [1, 1, 1, 1, 1, 1, 1, 1, 1, 1]"
    for k in range(1, levels + 1):
        text = f"[{text}, " + ", ".join([f"*a{k - 1}"] * 9) + "]"
        text = f"&a{k} " + text
    return text


HOSTILE_VALUES = [".nan", ".inf", "-.inf", "1e400", "7" * 5000, "[]", "{}", "null", "~", "[1, 2]", "[H1, H2]",
                  "'text'", "!!binary aGVsbG8=", "!!python/object/apply:os.system [ls]", "*undefined",
                  "[" * 300 + "]" * 300, "{a: " * 300 + "1" + "}" * 300, "2001-12-14", "0x1F", "0o17", "yes"]


@st.composite
def hostile_value(draw) -> str:
    return draw(st.one_of(st.sampled_from(HOSTILE_VALUES), st.integers(1, 6).map(alias_chain),
                          st.floats(allow_nan=True, allow_infinity=True).map(repr),
                          st.text(alphabet=st.characters(blacklist_categories=["Cs"]), max_size=8).map(json.dumps)))


SCENE = """robot: panda
objects:
  table: {type: Table, pose: {xyz: [0.65, 0.0, -0.75], rpy: [0.0, 0.0, 1.5707963267948966]}}
  glass: {type: Glass, pose: {xyz: [0.5, -0.2, 0.0]}}
  bottle: {type: Bottle, held_by: H1, grasp: grasp}
obstacles:
  - {name: wall, shape: box, size: [1.4, 0.02, 0.8], pose: {xyz: [0.5, -0.65, 0.4]}}
start: home
bind: {bottle: bottle, cup: glass}
"""


@st.composite
def yaml_edit(draw, base: str) -> str:
    """``base`` with a value, key or line replaced, repeated or removed."""
    lines = base.split("\n")
    for _ in range(draw(st.integers(1, 3))):
        index = draw(st.integers(0, len(lines) - 1))
        line = lines[index]
        kind = draw(st.sampled_from(["value", "value", "duplicate line", "delete line", "truncate", "tab"]))
        if kind == "value" and ":" in line:
            tokens = [p for p in line.replace("[", " ").replace("]", " ").replace(",", " ").split() if p]
            target = draw(st.sampled_from(tokens)) if tokens else ""
            if target and target in line:
                line = line.replace(target, draw(hostile_value()), 1)
        elif kind == "duplicate line":
            lines.insert(index, line)
        elif kind == "delete line":
            line = ""
        elif kind == "truncate":
            line = line[: draw(st.integers(0, len(line)))]
        else:
            line = "\t" + line
        lines[index] = line
    return "\n".join(lines)


def scene_yaml() -> st.SearchStrategy[str]:
    return yaml_edit(SCENE)


ROBOT_YAML = """name: two-link
urdf: two_link.urdf
manipulators:
  H1: {tip: tool, joints: [j1, j2]}
configurations:
  home: {j1: 0.3, j2: -0.6}
collision:
  capsules: [upper]
  disable: [[base, lower]]
frames:
  pad: {parent: tool, xyz: [0, 0, 0.01], rpy: [0, 0, 0]}
"""
URDF = """<?xml version="1.0"?>
<robot name="two_link">
  <link name="base"><collision><geometry><box size="0.2 0.2 0.1"/></geometry></collision></link>
  <link name="upper"><collision><origin xyz="0 0 0.25" rpy="0 0 0"/><geometry><cylinder radius="0.04" length="0.5"/></geometry></collision></link>
  <link name="lower"><collision><origin xyz="0 0 0.2"/><geometry><sphere radius="0.03"/></geometry></collision></link>
  <link name="tool"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="upper"/><origin xyz="0 0 0.05"/>
    <axis xyz="0 1 0"/><limit lower="-2" upper="2" velocity="1" effort="10"/></joint>
  <joint name="j2" type="revolute"><parent link="upper"/><child link="lower"/><origin xyz="0 0 0.5"/>
    <axis xyz="0 1 0"/><limit lower="-2.5" upper="2.5" velocity="1" effort="10"/></joint>
  <joint name="jt" type="fixed"><parent link="lower"/><child link="tool"/><origin xyz="0 0 0.4"/></joint>
</robot>
"""
URDF_VALUES = ["nan", "-0.04", "0", "inf", "", "1 2", "0.1 0.1", "nan 0.1 0.1", "abc", "1e999", "-1 -1 -1"]


@st.composite
def urdf_text(draw) -> str:
    """The two-link URDF with one attribute value of a collision element replaced, or a shape emptied."""
    text = URDF
    attributes = ['size="0.2 0.2 0.1"', 'radius="0.04"', 'length="0.5"', 'radius="0.03"', 'xyz="0 0 0.25"',
                  'rpy="0 0 0"']
    for _ in range(draw(st.integers(0, 2))):
        attribute = draw(st.sampled_from(attributes))
        key = attribute.split("=")[0]
        text = text.replace(attribute, f'{key}="{draw(st.sampled_from(URDF_VALUES))}"', 1)
    if draw(st.integers(0, 5)) == 0:
        text = text.replace('<box size="0.2 0.2 0.1"/>', draw(st.sampled_from(["<box/>", "", "<mesh/>",
                                                                              '<mesh filename="x.stl" scale="nan 1 1"/>'])))
    if draw(st.integers(0, 7)) == 0:
        text = text[: draw(st.integers(0, len(text)))]
    return text


def robot_yaml() -> st.SearchStrategy[str]:
    return yaml_edit(ROBOT_YAML)


def write_robot(folder: Path, robot: str, urdf: str = URDF) -> Path:
    folder.mkdir(parents=True, exist_ok=True)
    (folder / "two_link.urdf").write_text(urdf, encoding="utf-8")
    (folder / "robot.yaml").write_text(robot, encoding="utf-8")
    return folder / "robot.yaml"


# ---- JSON -----------------------------------------------------------------------------
JSON_HOSTILE = ["NaN", "Infinity", "-Infinity", "1e999", "9" * 5000, "null", "true", '"1"', "[]", "{}", "-1", "0",
                "1e-320", "[" * 5000 + "]" * 5000, '{"a": ' * 2000 + "1" + "}" * 2000]


@st.composite
def tcsp_json(draw) -> str:
    """A temporal problem (DESIGN.md format) with random disjuncts and, sometimes, hostile values."""
    variables = [f"x{i}" for i in range(draw(st.integers(0, 6)))]
    constraints = []
    for _ in range(draw(st.integers(0, 8))):
        disjuncts = []
        for _ in range(draw(st.integers(1, 3))):
            lo = draw(st.one_of(st.none(), st.integers(-10, 10)))
            hi = draw(st.one_of(st.none(), st.integers(-10, 20)))
            if variables and draw(st.booleans()):
                disjuncts.append({"from": draw(st.sampled_from(variables)), "to": draw(st.sampled_from(variables)),
                                  "lo": lo, "hi": hi})
            elif variables:
                disjuncts.append({"var": draw(st.sampled_from(variables)), "lo": lo, "hi": hi})
        constraints.append({"disjuncts": disjuncts})
    text = json.dumps({"variables": variables, "constraints": constraints})
    return draw(json_edit(text))


@st.composite
def json_edit(draw, text: str) -> str:
    """``text`` with up to two of its numbers, strings or brackets replaced by hostile JSON, or truncated."""
    for _ in range(draw(st.integers(0, 2))):
        spots = [i for i, c in enumerate(text) if c in '0123456789"[{n']
        if not spots:
            break
        i = draw(st.sampled_from(spots))
        j = i + 1
        while j < len(text) and text[j] not in ",]}:":
            j += 1
        text = text[:i] + draw(st.sampled_from(JSON_HOSTILE)) + text[j:]
    if draw(st.integers(0, 9)) == 0:
        text = text[: draw(st.integers(0, len(text)))]
    return text


def panda_trajectory(samples: int = 5) -> dict:
    """A well-formed trajectory document for the panda's pour-in (not a good plan; the reader doesn't care)."""
    from stratgraph_cli.world import load_robot

    robot = load_robot("panda")
    start = [0.1126, -0.6474, 0.4403, -2.9218, -2.4421, 2.3902, 0.5244, 0.03]
    return {"format": "stratgraph.trajectory/1", "robot": "panda", "strategy": "PourIn",
            "joint_names": list(robot.joint_names), "times": [0.1 * i for i in range(samples)],
            "positions": [start for _ in range(samples)], "node_times": {"s": 0.0, "t": 0.1 * (samples - 1)},
            "planner": {"name": "fuzz", "seed": 0, "wall_time": 0.0, "iterations": 0, "tree_sizes": []},
            "branches": [], "pick_ups": []}


@st.composite
def trajectory_json(draw, base: dict) -> str:
    """``base`` (a trajectory document) with hostile edits in its JSON text."""
    document = json.loads(json.dumps(base))
    if draw(st.integers(0, 3)) == 0:  # one extra sample far in the future
        document["times"].append(draw(st.sampled_from([1e7, 1e300, -1.0, 0.0])))
        document["positions"].append(document["positions"][-1])
    return draw(json_edit(json.dumps(document)))


# ---- MCAP -----------------------------------------------------------------------------
DEMO = Path(__file__).resolve().parents[2] / "examples" / "demos" / "place_1.mcap"


def demo_recording() -> bytes:
    """A shipped demonstration (a place task recorded as MCAP)."""
    return DEMO.read_bytes()


@st.composite
def mcap_bytes(draw, base: bytes) -> bytes:
    """``base`` truncated, with byte ranges flipped, zeroed or set to 0xff, or with a chunk duplicated."""
    data = bytearray(base)
    for _ in range(draw(st.integers(1, 4))):
        i = draw(st.integers(0, len(data)))
        j = draw(st.integers(i, min(len(data), i + 64)))
        kind = draw(st.sampled_from(["flip", "zero", "ff", "truncate", "duplicate", "delete"]))
        if kind == "flip":
            data[i:j] = bytes(b ^ 0x5A for b in data[i:j])
        elif kind == "zero":
            data[i:j] = bytes(j - i)
        elif kind == "ff":
            data[i:j] = b"\xff" * (j - i)
        elif kind == "truncate":
            del data[i:]
        elif kind == "duplicate":
            data[j:j] = data[i:j]
        else:
            del data[i:j]
    return bytes(data)
