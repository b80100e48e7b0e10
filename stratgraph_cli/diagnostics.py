"""Diagnostics with source spans, and their output formats (text, json, github).

A text diagnostic reads ``path:line:col: error[CODE]: message`` followed by the
source line and a caret underline, as compilers print them. Lines and columns are
1-based; ``end_col`` is exclusive.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from enum import Enum
from functools import lru_cache


class Severity(str, Enum):
    ERROR = "error"
    WARNING = "warning"


@dataclass(frozen=True)
class Span:
    """A range of source text: 1-based line/column, end exclusive, in file ``path``."""

    path: str
    line: int
    col: int
    end_line: int | None = None
    end_col: int | None = None

    def __str__(self) -> str:
        return f"{self.path}:{self.line}:{self.col}"


@dataclass(frozen=True)
class Diagnostic:
    """One finding: a severity, a stable code (e.g. ``E101``), a message and a span."""

    severity: Severity
    code: str
    message: str
    span: Span | None = None
    notes: tuple[str, ...] = field(default=())

    @property
    def is_error(self) -> bool:
        return self.severity is Severity.ERROR

    def to_dict(self) -> dict:
        out: dict = {"severity": self.severity.value, "code": self.code, "message": self.message}
        if self.span is not None:
            out.update(path=self.span.path, line=self.span.line, col=self.span.col,
                       end_line=self.span.end_line, end_col=self.span.end_col)
        if self.notes:
            out["notes"] = list(self.notes)
        return out


def error(code: str, message: str, span: Span | None = None, *notes: str) -> Diagnostic:
    return Diagnostic(Severity.ERROR, code, message, span, tuple(notes))


def warning(code: str, message: str, span: Span | None = None, *notes: str) -> Diagnostic:
    return Diagnostic(Severity.WARNING, code, message, span, tuple(notes))


#: The most characters of a source line shown under a diagnostic, and how many of them
#: come before the column when the line is cut (docs/limits.md).
EXCERPT_WIDTH = 120
EXCERPT_BEFORE = 40


@lru_cache(maxsize=2)
def _source_lines(source: str) -> list[str]:
    return source.splitlines()


def excerpt(text: str, start: int, width: int) -> tuple[str, int, int]:
    """The window of ``text`` shown around 0-based column ``start`` (``…`` where cut), the
    caret's column in it and the caret's width, both kept inside the window."""
    start = min(max(start, 0), len(text))
    if len(text) <= EXCERPT_WIDTH:
        return text, start, max(width, 1)
    lo = max(0, min(start - EXCERPT_BEFORE, len(text) - EXCERPT_WIDTH))
    hi = lo + EXCERPT_WIDTH
    shown = ("…" if lo else "") + text[lo:hi] + ("…" if hi < len(text) else "")
    return shown, start - lo + (1 if lo else 0), max(min(width, hi - start), 1)


def format_text(diag: Diagnostic, source: str | None = None) -> str:
    """Render one diagnostic as text, with (a window of) the source line and a caret when known."""
    head = f"{diag.severity.value}[{diag.code}]: {diag.message}"
    if diag.span is None:
        lines = [head]
    else:
        lines = [f"{diag.span}: {head}"]
        src_lines = _source_lines(source) if source is not None else []
        if 1 <= diag.span.line <= len(src_lines):
            text = src_lines[diag.span.line - 1].expandtabs(1)
            start = max(diag.span.col - 1, 0)
            if diag.span.end_line in (None, diag.span.line) and diag.span.end_col:
                width = diag.span.end_col - diag.span.col
            else:
                width = len(text.rstrip()) - start
            shown, at, width = excerpt(text, start, width)
            gutter = f"{diag.span.line:>4} | "
            lines.append(gutter + shown)
            lines.append(" " * (len(gutter) + at) + "^" * width)
    lines.extend(f"  note: {note}" for note in diag.notes)
    return "\n".join(lines)


def format_github(diag: Diagnostic) -> str:
    """Render one diagnostic as a GitHub Actions workflow command (annotation)."""
    kind = "error" if diag.is_error else "warning"
    msg = f"[{diag.code}] {diag.message}".replace("%", "%25").replace("\r", "%0D").replace("\n", "%0A")
    if diag.span is None:
        return f"::{kind} title={diag.code}::{msg}"
    props = f"file={diag.span.path},line={diag.span.line},col={diag.span.col}"
    if diag.span.end_line is not None:
        props += f",endLine={diag.span.end_line}"
    if diag.span.end_col is not None and diag.span.end_line in (None, diag.span.line):
        props += f",endColumn={diag.span.end_col}"
    return f"::{kind} {props},title={diag.code}::{msg}"


def format_json(diags: list[Diagnostic]) -> str:
    """Render diagnostics as a JSON array of objects (see :meth:`Diagnostic.to_dict`)."""
    return json.dumps([d.to_dict() for d in diags], indent=2)
