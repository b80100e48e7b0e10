"""Leave-one-out evaluation of learning: does a learned strategy accept its own task and
reject every other task?

For each task with demonstrations d_1..d_n and each held-out d_i, a strategy is learned
from k ∈ ``sizes`` demonstrations of the rest (d_{i+1}, d_{i+2}, … cyclically); it
must *accept* d_i and *reject* demonstration i of every other task. The judge is
``stratgraph verify`` (:func:`stratgraph_cli.verify.verify_recording`) on the strategy
as written (``.sg`` text compiled back through :class:`stratgraph_cli.pipeline.Strategy`),
which shares nothing with the learner but the strategy text. A recording the verifier
cannot judge (it raises) counts as *unverified*, neither accepted nor rejected.
"""

from __future__ import annotations

import re
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from stratgraph_cli.errors import InputError
from stratgraph_cli.formats.mcap_reader import Recording
from stratgraph_cli.kb import KnowledgeBase
from stratgraph_cli.lang.emit import emit_source
from stratgraph_cli.learning.learner import LearnOptions, learn

SIZES = (1, 2, 3, 6)
_INDEXED = re.compile(r"^(?P<task>.+?)_(?P<k>[0-9]+)$")


@dataclass(frozen=True)
class Verdict:
    """One check: a strategy of ``task`` learned from ``size`` demonstrations, held out
    ``held_out``, judged on a demonstration of ``against`` (``task`` itself: must accept)."""

    task: str
    size: int
    held_out: int
    against: str
    accepted: bool | None  # None: unverified
    reason: str

    @property
    def correct(self) -> bool:
        return self.accepted is (self.against == self.task)


def group_by_task(paths: list[Path]) -> dict[str, list[Path]]:
    """``pour_in_1.mcap, pour_in_2.mcap, place_1.mcap`` → {pour_in: [...], place: [...]} (sorted by index)."""
    tasks: dict[str, list[tuple[int, Path]]] = {}
    for p in paths:
        m = _INDEXED.match(p.stem)
        if m is None:
            raise InputError(f"{p}: --evaluate needs files named <task>_<index>.mcap")
        tasks.setdefault(m["task"], []).append((int(m["k"]), p))
    return {t: [p for _, p in sorted(v)] for t, v in sorted(tasks.items())}


def judge(text: str, recording: Recording, kb: KnowledgeBase) -> tuple[bool | None, str]:
    """The verifier's verdict on ``recording`` against the strategy source ``text``."""
    from stratgraph_cli.problem import Strategy
    from stratgraph_cli.verify import verify_recording

    try:
        strategy = Strategy.from_text(text, "learned.sg", kb=kb)
        report = verify_recording(recording, strategy.lower(), kb, resolution=None)
    except InputError as exc:
        return None, f"unverified: {exc}"
    if report.consistent:
        return True, "consistent"
    first = next(iter(report.issues), None)
    return False, (first.detail or first.what) if first is not None else "inconsistent"


def evaluate(demos: dict[str, list[Recording]], kb: KnowledgeBase, options: LearnOptions = LearnOptions(),
             sizes: tuple[int, ...] = SIZES, held_out: int | None = None,
             progress: Callable[[str], None] | None = None) -> list[Verdict]:
    """Every verdict of the leave-one-out evaluation (module docstring); ``held_out``
    limits it to the first that many held-out demonstrations of each task."""
    verdicts: list[Verdict] = []
    for task, recs in demos.items():
        n = len(recs)
        for i in range(n if held_out is None else min(n, held_out)):
            for size in sizes:
                if size > n - 1:
                    continue
                training = [recs[(i + j) % n] for j in range(1, size + 1)]
                if progress is not None:
                    progress(f"{task}: held out {i + 1}, learning from {size}")
                try:
                    result = learn(training, kb, options=options)
                    text = emit_source([result.graph], result.uses)
                except (InputError, ValueError) as exc:
                    verdicts += [Verdict(task, size, i + 1, other, None, f"learning failed: {exc}") for other in demos]
                    continue
                for other, others in demos.items():
                    recording = recs[i] if other == task else others[i % len(others)]
                    accepted, reason = judge(text, recording, kb)
                    verdicts.append(Verdict(task, size, i + 1, other, accepted, reason))
    return verdicts


#: z of a two-sided 95 % interval.
Z95 = 1.959964


def wilson(hits: int, total: int, z: float = Z95) -> tuple[float, float]:
    """Wilson score interval (share, 0–1) of a binomial rate ``hits / total``."""
    if total == 0:
        return 0.0, 1.0
    p = hits / total
    centre = (p + z * z / (2 * total)) / (1 + z * z / total)
    half = z / (1 + z * z / total) * (p * (1 - p) / total + z * z / (4 * total * total)) ** 0.5
    return max(0.0, centre - half), min(1.0, centre + half)


def _rate(hits: int, total: int) -> str:
    """``17/18 (94 %, 95 % CI 74–99 %)``: the rate with its Wilson interval."""
    if not total:
        return "–"
    lo, hi = wilson(hits, total)
    return f"{hits}/{total} ({100.0 * hits / total:.0f} %, 95 % CI {100 * lo:.0f}–{100 * hi:.0f} %)"


def table(verdicts: list[Verdict]) -> list[str]:
    """Markdown: per task and training size the held-out acceptance and other-task rejection,
    then the learning curve over all tasks."""
    tasks = sorted({v.task for v in verdicts})
    sizes = sorted({v.size for v in verdicts})
    lines = ["| task | training demos | held-out accepted | other tasks rejected | unverified |",
             "|---|---|---|---|---|"]
    for task in tasks:
        for size in sizes:
            rows = [v for v in verdicts if v.task == task and v.size == size]
            own = [v for v in rows if v.against == task]
            other = [v for v in rows if v.against != task]
            lines.append(f"| {task} | {size} | {_rate(sum(v.accepted is True for v in own), len(own))} | "
                         f"{_rate(sum(v.accepted is False for v in other), len(other))} | "
                         f"{sum(v.accepted is None for v in rows)} |")
    lines += ["", "| training demos | held-out accepted | other tasks rejected |", "|---|---|---|"]
    for size in sizes:
        own = [v for v in verdicts if v.size == size and v.against == v.task]
        other = [v for v in verdicts if v.size == size and v.against != v.task]
        lines.append(f"| {size} | {_rate(sum(v.accepted is True for v in own), len(own))} | "
                     f"{_rate(sum(v.accepted is False for v in other), len(other))} |")
    return lines


def confusions(verdicts: list[Verdict], size: int) -> list[str]:
    """The wrong verdicts at ``size`` training demonstrations, with the verifier's reason."""
    return [f"{v.task} (held out {v.held_out}) vs {v.against}: {'accepted' if v.accepted else 'rejected' if v.accepted is False else 'unverified'}"
            f" — {v.reason}" for v in verdicts if v.size == size and not v.correct]
