"""Completion from the text before the cursor (it rarely parses while one types).

After ``x.``: the regions, frames and quantities of ``x``'s object type; after
``x.frame.``: quantities; after a number: units; after ``in``: region kinds (as
snippets) and subjects; after ``at``: ``world`` and subjects; in a strategy's
parameter list and in ``use``: object types; after ``a -> b :``: strategies; inside a
region's parentheses: its parameters; elsewhere: keywords, region kinds, types,
strategies and parameters.
"""

from __future__ import annotations

import re

from lsprotocol import types

from stratgraph_cli.highlight import vocabulary
from stratgraph_cli.lang.constraint_check import QUANTITIES, QUANTITY_WORDS, REGION_KINDS, REGION_PARAMETERS
from stratgraph_cli.lang.parser import normalise_line_ends
from stratgraph_cli.model.units import UNITS
from stratgraph_cli.lsp.analysis import Analysis
from stratgraph_cli.model.constraints import FINGERTIPS, is_hand, is_manipulator

Kind = types.CompletionItemKind
_NAME = r"[A-Za-z_][A-Za-z0-9_]*"
_AFTER_FRAME = re.compile(rf"\b({_NAME})\.({_NAME})\.(\w*)$")
_AFTER_SUBJECT = re.compile(rf"\b({_NAME})\.(\w*)$")
_AFTER_NUMBER = re.compile(r"(?<![\w.])[+-]?[0-9]+(?:\.[0-9]+)?(?:[eE][+-]?[0-9]+)?\s*[A-Za-z/]*$")
_AFTER_IN = re.compile(r"\bin\s+(\w*)$")
_AFTER_AT = re.compile(r"\bat\s+(\w*)$")
_IN_USE = re.compile(r"^\s*use\s+[\w\s,]*$")
_AFTER_CALL_COLON = re.compile(rf"->\s*{_NAME}[^:{{]*:\s*(\w*)$")
_IN_PARAMETERS = re.compile(rf"\bstrategy\s+{_NAME}\s*\([^)]*:\s*(\w*)$")
_IN_REGION = re.compile(r"\b(" + "|".join(REGION_KINDS) + r")\s*\(([^()]*)$")
_HEADER = re.compile(rf"\bstrategy\s+({_NAME})\s*\(([^)]*)\)")
_PARAM = re.compile(rf"({_NAME})\s*:\s*({_NAME})")
#: A region kind's snippet: its parameters with the units they are usually written in.
_SNIPPET_UNITS = {"r0": "mm", "r1": "mm", "h": "mm", "a0": "deg", "a1": "deg"}


def completions(analysis: Analysis, text: str, line: int, col: int) -> list[types.CompletionItem]:
    """Completion items at 1-based ``line``/``col`` of ``text`` (the document now)."""
    lines = normalise_line_ends(text).split("\n")
    prefix = lines[line - 1][: col - 1] if line - 1 < len(lines) else ""
    before = "\n".join(lines[: line - 1] + [prefix])
    params = _parameters(before)
    if m := _AFTER_FRAME.search(prefix):
        return _quantities()
    if m := _AFTER_SUBJECT.search(prefix):
        return _members(analysis, m.group(1), params)
    if _AFTER_NUMBER.search(prefix):
        return [types.CompletionItem(u, kind=Kind.Unit, detail=UNITS[u][0].value) for u in vocabulary.units()]
    if m := _IN_REGION.search(prefix):
        given = set(re.findall(rf"({_NAME})\s*=", m.group(2)))
        return [types.CompletionItem(p, kind=Kind.Field, insert_text=f"{p} = ", detail=f"{m.group(1)} parameter")
                for p in REGION_PARAMETERS[REGION_KINDS[m.group(1)]] if p not in given]
    if _AFTER_IN.search(prefix):
        return _region_kinds() + _subjects(params)
    if _AFTER_AT.search(prefix):
        return [types.CompletionItem("world", kind=Kind.Constant, detail="the world frame")] + _subjects(params)
    if _IN_USE.search(prefix) or _IN_PARAMETERS.search(prefix):
        return _types(analysis, every=_IN_USE.search(prefix) is not None)
    if _AFTER_CALL_COLON.search(prefix):
        return _strategies(analysis)
    return (_keywords() + _region_kinds() + _types(analysis, every=False) + _strategies(analysis)
            + _subjects(params))


def _parameters(before: str) -> dict[str, str]:
    """Parameter name → type name of the strategy header last written before the cursor."""
    headers = list(_HEADER.finditer(before))
    return dict(_PARAM.findall(headers[-1].group(2))) if headers else {}


def _quantities() -> list[types.CompletionItem]:
    return [types.CompletionItem(q, kind=Kind.EnumMember, detail=QUANTITY_WORDS[quantity])
            for q, quantity in QUANTITIES.items()]


def _members(analysis: Analysis, subject: str, params: dict[str, str]) -> list[types.CompletionItem]:
    items = _quantities()
    if is_hand(subject):
        items.append(types.CompletionItem(FINGERTIPS, kind=Kind.Property, detail="every fingertip frame of the hand"))
    obj_type = analysis.types.get(params.get(subject, ""))
    if obj_type is None or is_manipulator(subject):
        return items
    regions = [types.CompletionItem(name, kind=Kind.Field, detail=f"{r.kind.value} region of {obj_type.name}")
               for name, r in obj_type.regions.items()]
    frames = [types.CompletionItem(name, kind=Kind.Property, detail=f"frame of {obj_type.name}")
              for name in obj_type.frames if name not in obj_type.regions]
    return regions + frames + items


def _region_kinds() -> list[types.CompletionItem]:
    items = []
    for name, kind in REGION_KINDS.items():
        args = ", ".join(f"{p} = ${{{i}}}" + (f" {_SNIPPET_UNITS[p]}" if p in _SNIPPET_UNITS else "")
                         if p != "r" else f"r = [${{{i}}} mm]"
                         for i, p in enumerate(REGION_PARAMETERS[kind], start=1))
        n = len(REGION_PARAMETERS[kind]) + 1
        items.append(types.CompletionItem(name, kind=Kind.Constructor, detail="region (Table I)",
                                          insert_text=f"{name}({args}) at ${{{n}:world}}",
                                          insert_text_format=types.InsertTextFormat.Snippet))
    return items


def _subjects(params: dict[str, str]) -> list[types.CompletionItem]:
    return [types.CompletionItem(name, kind=Kind.Variable, detail=type_name) for name, type_name in params.items()]


def _types(analysis: Analysis, every: bool) -> list[types.CompletionItem]:
    """Object types the file uses; with ``every``, all of the knowledge base's (for ``use``)."""
    names = dict(analysis.types)
    if every:
        names.update(analysis.kb_types)
    return [types.CompletionItem(name, kind=Kind.Class, detail="object type") for name in sorted(names)]


def _strategies(analysis: Analysis) -> list[types.CompletionItem]:
    known = {**analysis.result.available, **analysis.result.strategies}
    return [types.CompletionItem(name, kind=Kind.Function, detail="strategy(" + ", ".join(
        f"{p.name}: {p.type_name}" for p in graph.parameters) + ")") for name, graph in sorted(known.items())]


def _keywords() -> list[types.CompletionItem]:
    return [types.CompletionItem(k, kind=Kind.Keyword) for k in vocabulary.keywords()]
