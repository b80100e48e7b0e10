"""The verdict of a verification: findings, node times, JSON and a rich text rendering.

An :class:`Issue` is one finding over a time span (s): a violated domain constraint
(with its source line and the arc it belongs to, by how much it is left: the largest
signed distance outside its region), a joint position or velocity limit exceeded, a
colliding pair, a temporal constraint the claimed node times break, the node no
consistent assignment could place, a start away from the scene's start configuration,
a pick-up the strategy and the scene do not allow, or a lying object sunk into its
support.

The verdict is ``consistent`` (a consistent node-time assignment exists, nothing was
found, every constraint was evaluated), ``inconsistent`` (something was found), or
``unverified`` (nothing was found, but some constraint could not be evaluated: a
force without a force model); only ``consistent`` exits 0.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field
from pathlib import Path

#: Kinds of findings, in the order a report lists them.
KINDS = ("start", "pick-up", "resting", "unplaced", "constraint", "temporal", "joint limit", "velocity limit",
         "collision")
_TIMED = re.compile(r" at -?[0-9.]+ s$")

#: The verdicts, in the order of :attr:`Report.verdict`.
VERDICTS = ("consistent", "inconsistent", "unverified")


@dataclass
class Issue:
    """One finding: ``kind`` (see :data:`KINDS`), ``what`` (constraint text, joint, pair,
    node), the span [start, end] (s), ``amount`` outside the limit in ``unit``."""

    kind: str
    what: str
    start: float | None = None
    end: float | None = None
    amount: float | None = None
    unit: str = ""
    source: str | None = None
    arc: str | None = None
    detail: str = ""

    def to_dict(self) -> dict:
        out = {"kind": self.kind, "what": self.what, "start": self.start, "end": self.end}
        if self.amount is not None:
            out["amount"] = self.amount if math.isfinite(self.amount) else None
            out["unit"] = self.unit
        for key in ("source", "arc", "detail"):
            value = getattr(self, key)
            if value:
                out[key] = value
        return out


@dataclass
class Report:
    """What :func:`stratgraph_cli.verify.verify_trajectory` and friends return.

    ``consistent``: a consistent node-time assignment exists, no issue was found and
    every constraint was evaluated (``unchecked`` is empty); see :attr:`verdict`.
    ``node_times`` is that assignment (strategy nodes, s);
    ``claimed`` the node times the input claims (if any) and ``claimed_consistent``
    whether they are themselves consistent.
    """

    source: str
    strategy: str
    mode: str  # "trajectory", "robot recording" or "subject recording"
    robot: str | None
    scene: str | None
    resolution: float
    samples: int  # points checked: the time grid and (with a robot) the motion steps
    start: float
    end: float
    consistent: bool = False
    node_times: dict[str, float] | None = None
    claimed: dict[str, float] | None = None
    claimed_consistent: bool | None = None
    issues: list[Issue] = field(default_factory=list)
    unchecked: list[str] = field(default_factory=list)
    checked_constraints: int = 0
    #: conditional arcs: from, to, priority, condition texts, and "holds" (spans, s) or "unchecked"
    conditions: list[dict] = field(default_factory=list)
    #: remarks on the input that do not change the verdict (e.g. ignored recorded joints)
    notes: list[str] = field(default_factory=list)

    @property
    def verdict(self) -> str:
        """``consistent``, ``inconsistent`` (an issue) or ``unverified`` (no issue, but a
        constraint or condition that could not be evaluated)."""
        if self.consistent:
            return "consistent"
        if self.issues or self.node_times is None:
            return "inconsistent"
        return "unverified"

    @property
    def exit_code(self) -> int:
        return 0 if self.consistent else 1

    def first(self, kind: str) -> Issue | None:
        return next((i for i in self.issues if i.kind == kind), None)

    def first_issue(self, digits: int = 3) -> str:
        """Why the verdict is not ``consistent``, in one line: the first issue's kind, what,
        where (s, unless ``what`` names its own time) and why; else the first constraint
        not evaluated; "" when consistent."""
        if self.consistent:
            return ""
        if not self.issues:
            return f"unverified: {self.unchecked[0]}" if self.unchecked else "no consistent node times"
        issue = self.issues[0]
        timed = _TIMED.search(issue.what) is not None  # e.g. a pick-up names its own time
        where = f" at {issue.start:.{digits}f} s" if issue.start is not None and not timed else ""
        why = f": {issue.detail}" if issue.detail else ""
        return f"{issue.kind} {issue.what}{where}{why}"

    def to_dict(self) -> dict:
        return {
            "format": "stratgraph.verify/1",
            "source": self.source,
            "strategy": self.strategy,
            "mode": self.mode,
            "robot": self.robot,
            "scene": self.scene,
            "resolution": self.resolution,
            "samples": self.samples,
            "span": [self.start, self.end],
            "consistent": self.consistent,
            "verdict": self.verdict,
            "node_times": self.node_times,
            "claimed_node_times": self.claimed,
            "claimed_consistent": self.claimed_consistent,
            "checked_constraints": self.checked_constraints,
            "unchecked": list(self.unchecked),
            "issues": [i.to_dict() for i in sorted(self.issues, key=_order)],
            "conditions": self.conditions,
            "notes": list(self.notes),
        }


def _order(issue: Issue) -> tuple:
    return (KINDS.index(issue.kind) if issue.kind in KINDS else len(KINDS),
            issue.start if issue.start is not None else -1.0)


def times_text(union) -> str:
    """An IntervalUnion of times as ``0.000–1.695 s, 2.000 s``."""
    parts = [f"{lo:.3f} s" if hi - lo < 5e-7 else f"{lo:.3f}–{hi:.3f} s" for lo, hi in union]
    return ", ".join(parts) or "no time"


def _span(issue: Issue) -> str:
    if issue.start is None:
        return ""
    if issue.end is None or abs(issue.end - issue.start) < 5e-7:
        return f"{issue.start:.3f} s"
    return f"{issue.start:.3f}–{issue.end:.3f} s"


def amount_text(issue: Issue) -> str:
    """``issue.amount`` in the unit people read (mm, degrees, N)."""
    if issue.amount is None:
        return ""
    if not math.isfinite(issue.amount):
        return "∞"
    if issue.unit == "m":
        return f"{issue.amount * 1000:.1f} mm"
    if issue.unit == "rad":
        return f"{math.degrees(issue.amount):.2f}°"
    if issue.unit == "rad/s":
        return f"{math.degrees(issue.amount):.1f}°/s"
    return f"{issue.amount:.4g} {issue.unit}"


def render(report: Report, console) -> None:
    """Print ``report`` on a rich ``console``: a summary, the node times, the issues."""
    from rich.table import Table

    verdict = {"consistent": "[green]consistent[/green]", "inconsistent": "[red]NOT consistent[/red]",
               "unverified": "[yellow]unverified[/yellow] (some constraints could not be evaluated)"}[report.verdict]
    where = f" on {report.robot}" if report.robot else ""
    steps = " and the motion steps" if report.robot else ""
    console.print(f"{report.source}: {report.strategy}{where} ({report.mode}, {report.start:.3f}–{report.end:.3f} s, "
                  f"{report.samples} points checked: a {report.resolution * 1000:g} ms grid{steps}): {verdict}")
    if report.node_times:
        table = Table(title="node times", show_header=True)
        table.add_column("node")
        table.add_column("time", justify="right")
        if report.claimed:
            table.add_column("claimed", justify="right")
        for name, t in sorted(report.node_times.items(), key=lambda item: item[1]):
            row = [name, f"{t:.3f} s"]
            if report.claimed:
                claimed = report.claimed.get(name)
                row.append("" if claimed is None else f"{claimed:.3f} s")
            table.add_row(*row)
        console.print(table)
    if report.claimed and report.claimed_consistent is False:
        console.print("the node times claimed by the input are not consistent", style="yellow")
    for issue in report.issues:
        if issue.kind == "unplaced":
            console.print(f"[red]no consistent node times[/red] (node {issue.what} cannot be placed): {issue.detail}")
    listed = sorted((i for i in report.issues if i.kind != "unplaced"), key=_order)
    if listed:
        table = Table(title=f"{len(listed)} issue{'s' if len(listed) != 1 else ''}")
        for column in ("kind", "what", "when", "by", "where", "source"):
            table.add_column(column)
        for issue in listed:
            place = "; ".join(p for p in (issue.arc and f"arc {issue.arc}", issue.detail) if p)
            source = Path(issue.source.rsplit(":", 1)[0]).name + ":" + issue.source.rsplit(":", 1)[1] if issue.source else ""
            table.add_row(issue.kind, issue.what, _span(issue), amount_text(issue), place, source)
        console.print(table)
    for cond in report.conditions:
        head = f"condition {cond['from']} -> {cond['to']} (priority {cond['priority']})"
        if "unchecked" in cond:
            console.print(f"{head}: not checked ({cond['unchecked']})", style="yellow")
        else:
            spans = times_text((a, b) for a, b in cond["holds"])
            console.print(f"{head}: holds at {spans}" if cond["holds"] else f"{head}: never holds")
    for note in report.unchecked:
        console.print(f"not checked: {note}", style="yellow")
    for note in report.notes:
        console.print(f"note: {note}", style="dim")
