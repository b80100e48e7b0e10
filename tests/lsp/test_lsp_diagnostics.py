"""Diagnostics as you type: the codes, ranges, messages and notes ``stratgraph check`` reports,
all of them at once, updated on every change."""

import json
import subprocess
import sys

import pytest
from lsprotocol import types

from lsp_session import STRATEGIES, change_document, open_document

pytestmark = pytest.mark.asyncio(loop_scope="module")

BROKEN = """use Cup, Bottle from "objects"

strategy Broken(cup: Cup) {
    start s
    target t
    s -> t [0 s, 5 s] {
        cup.r in Sphere(r0 = 10 mm, r1 = 5 mm) at world
        cup.q in Cone(a0 = 0 deg, a1 = 20 mm, h = 1) at world
        cup.r in Spher(r0 = 0 mm, r1 = 5 mm) at world
    }
}

strategy AlsoBroken(bottle: Bottle) {
    start s
    target t
    s -> t [0 s, 5 s] {
        bottle.opening.r in bottle.rim
    }
    node lost
}
"""

INCONSISTENT = """use Cup from "objects"

strategy Inconsistent(cup: Cup) {
    start s
    target t
    node m
    s -> m [3 s, 4 s]
    m -> t [3 s, 4 s]
    s -> t [0 s, 5 s]
}
"""


def check_json(path) -> list[dict]:
    """What ``stratgraph check --format json`` reports for ``path``."""
    done = subprocess.run([sys.executable, "-m", "stratgraph_cli", "check", "--format", "json", str(path)],
                          capture_output=True, text=True, timeout=120)
    assert done.returncode in (0, 1), done.stderr
    return json.loads(done.stdout)


def expected_lsp(entry: dict) -> tuple:
    end_line = entry["end_line"] if entry["end_line"] is not None else entry["line"]
    end_col = entry["end_col"] if entry["end_col"] is not None else entry["col"] + 1
    message = entry["message"] + "".join(f"\nnote: {n}" for n in entry.get("notes", []))
    severity = types.DiagnosticSeverity.Error if entry["severity"] == "error" else types.DiagnosticSeverity.Warning
    return (entry["code"], severity, message, (entry["line"] - 1, entry["col"] - 1), (end_line - 1, end_col - 1))


def as_tuple(d: types.Diagnostic) -> tuple:
    return (d.code, d.severity, d.message, (d.range.start.line, d.range.start.character),
            (d.range.end.line, d.range.end.character))


async def test_a_broken_file_shows_every_diagnostic_check_prints(client, tmp_path):
    path = tmp_path / "broken.sg"
    path.write_text(BROKEN, encoding="utf-8")
    shown = await open_document(client, path)
    expected = [expected_lsp(e) for e in check_json(path)]
    assert len(expected) >= 5  # r1 < r0, a unit, an unknown region type and region, a lost node
    assert [as_tuple(d) for d in shown] == expected
    assert all(d.source == "stratgraph" for d in shown)


async def test_windows_line_ends_give_the_same_places(client, tmp_path):
    crlf, lf = tmp_path / "crlf.sg", tmp_path / "lf.sg"
    crlf.write_bytes(BROKEN.replace("\n", "\r\n").encode("utf-8"))
    lf.write_text(BROKEN, encoding="utf-8")
    shown = await open_document(client, crlf, BROKEN.replace("\n", "\r\n"))
    assert [as_tuple(d) for d in shown] == [expected_lsp(e) for e in check_json(crlf)]
    assert [as_tuple(d) for d in shown] == [expected_lsp(e) for e in check_json(lf)]


async def test_ranges_count_utf16_code_units_as_lsp_clients_do(client, tmp_path):
    path = tmp_path / "emoji.sg"
    text = 'use Cup from "\U0001F600.yaml"\n'
    path.write_text(text, encoding="utf-8")
    shown = await open_document(client, path, text)
    [entry] = [e for e in check_json(path) if e["code"] == "E103"]
    [diag] = [d for d in shown if d.code == "E103"]
    assert entry["end_col"] - entry["col"] == len('"\U0001F600.yaml"') == 8  # characters
    assert diag.range.end.character - diag.range.start.character == 9  # the emoji is two UTF-16 units


async def test_the_temporal_check_runs_as_in_check(client, tmp_path):
    path = tmp_path / "inconsistent.sg"
    path.write_text(INCONSISTENT, encoding="utf-8")
    shown = await open_document(client, path)
    assert [d.code for d in shown] == ["E310"]
    assert [as_tuple(d) for d in shown] == [expected_lsp(e) for e in check_json(path)]
    assert "note:" in shown[0].message


async def test_a_syntax_error_and_the_errors_of_other_strategies_are_shown_together(client, tmp_path):
    path = tmp_path / "typing.sg"
    text = BROKEN.replace("    node lost\n", "    node lost ->\n")
    path.write_text(text, encoding="utf-8")
    shown = await open_document(client, path, text)
    assert [as_tuple(d) for d in shown] == [expected_lsp(e) for e in check_json(path)]
    assert any(d.code.startswith("E0") for d in shown) and len({d.range.start.line for d in shown}) >= 3


async def test_diagnostics_follow_the_edits(client, tmp_path):
    path = tmp_path / "edited.sg"
    first = await open_document(client, path, BROKEN)
    assert first
    fixed = (STRATEGIES / "pour_in.sg").read_text(encoding="utf-8")
    assert await change_document(client, path, fixed.replace("pour_in", "x"), version=2) == []
    edited = fixed.replace("d = 150 mm", "d = 150 mx", 1)
    again = await change_document(client, path, edited, version=3)
    assert len(again) == edited.count("150 mx") == 1
    line = edited.splitlines()[again[0].range.start.line]
    assert line[again[0].range.start.character:again[0].range.end.character] == "mx"
    assert "mx" in again[0].message


@pytest.mark.parametrize("name", sorted(p.name for p in STRATEGIES.glob("*.sg")))
async def test_library_files_are_clean(client, name):
    assert await open_document(client, STRATEGIES / name) == []
