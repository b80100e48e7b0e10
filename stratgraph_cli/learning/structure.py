"""The demonstrations of one task as learning sees them: typed subjects, rigid holds,
subjects at rest and free manipulators, on a common time grid (SI units)."""

from __future__ import annotations

import math
from dataclasses import dataclass
from itertools import combinations

import numpy as np

from stratgraph_cli.formats.mcap_reader import Recording
from stratgraph_cli.kb import KnowledgeBase, ObjectType
from stratgraph_cli.learning.options import LearnOptions
from stratgraph_cli.learning.signals import Observer, Signals, resample
from stratgraph_cli.model.constraints import ConstrainedObject, FrameRef, is_manipulator


@dataclass
class Piece:
    """Samples of one arc or node across recordings: (observer, indices) pairs."""

    where: str
    parts: list[tuple[Observer, np.ndarray]]

    def values(self, obj: ConstrainedObject, ref: FrameRef) -> np.ndarray:
        return np.vstack([obs.values(obj, ref)[idx] for obs, idx in self.parts])


class Demonstrations:
    """The resampled demonstrations of one task and what is structural in them: the
    typed subjects, rigid holds, subjects at rest, free manipulators (nothing held)."""

    def __init__(self, recordings: list[Recording], kb: KnowledgeBase, options: LearnOptions) -> None:
        self.options = options
        subjects = [set(r.tracks) for r in recordings]
        common = set.intersection(*subjects)
        self.notes: list[str] = []
        for r, s in zip(recordings, subjects):
            if s - common:
                self.notes.append(f"{r.path}: ignoring {', '.join(sorted(s - common))} (not in every demonstration)")
        self.types: dict[str, ObjectType] = {}
        lower = {name.lower(): t for name, t in kb.types.items()}
        for subject in sorted(common):
            if is_manipulator(subject):
                continue
            t = lower.get(subject.lower())
            if t is None:
                self.notes.append(f"ignoring {subject}: no knowledge-base type named like it "
                                  f"(map its topic to a typed name, e.g. --map TOPIC=bottle)")
            else:
                self.types[subject] = t
        self.subjects = [s for s in sorted(common) if s in self.types or is_manipulator(s)]
        frames = {s: {name: pose.matrix() for name, pose in t.frames.items()} for s, t in self.types.items()}
        axes = {s: np.asarray(t.axis, dtype=float) for s, t in self.types.items()}
        self.signals: list[Signals] = [resample(r, options.rate) for r in recordings]
        for sig in self.signals:
            for series in (sig.positions, sig.rotations, sig.joints, sig.forces):
                for s in [s for s in series if s not in self.subjects]:
                    del series[s]
        self.observers = [Observer(sig, frames, axes) for sig in self.signals]
        self.whole = Piece("whole", [(obs, np.arange(len(sig.times))) for obs, sig in zip(self.observers, self.signals)])
        self._reference: dict = {}
        self._margins: dict = {}
        self.rigid = self._rigid_pairs()
        self.resting = {s for s in self.subjects if self._at_rest(s)}
        self.free = tuple(s for s in self.subjects if is_manipulator(s) and s in self.signals[0].positions
                          and s not in self.resting and not self._holds_object(s))
        if self.resting:
            self.notes.append(f"{', '.join(sorted(self.resting))} at rest in every demonstration: no constraints "
                              f"of their own (a region may still be relative to them)")

    # -- structure ---------------------------------------------------------------
    def _rigid_pairs(self) -> set[frozenset]:
        pairs = set()
        posed = [s for s in self.subjects if s in self.signals[0].positions]
        for a, b in combinations(posed, 2):
            dist, ang = 0.0, 0.0
            for sig in self.signals:
                ra, rb = sig.rotations[a], sig.rotations[b]
                rel = np.einsum("nji,nj->ni", ra, sig.positions[b] - sig.positions[a])
                dist = max(dist, float(np.max(np.linalg.norm(rel - rel.mean(axis=0), axis=1))))
                rrel = np.einsum("nji,njk->nik", ra, rb)
                mean = rrel.mean(axis=0)
                u, _, vt = np.linalg.svd(mean)
                cos = (np.einsum("nij,ij->n", rrel, u @ vt) - 1.0) / 2.0
                ang = max(ang, float(np.max(np.arccos(np.clip(cos, -1.0, 1.0)))))
            if dist <= self.options.rigid_distance and ang <= self.options.rigid_angle:
                pairs.add(frozenset((a, b)))
                self.notes.append(f"{a} and {b} move rigidly together (spread {dist * 1000:.1f} mm, "
                                  f"{math.degrees(ang):.1f}°): a hold, no constraints between them")
        return pairs

    def _at_rest(self, subject: str) -> bool:
        """Does ``subject`` move less than the rigid-hold spread in every demonstration?"""
        for sig in self.signals:
            if subject not in sig.positions:
                return False
            pos, rot = sig.positions[subject], sig.rotations[subject]
            turn = np.arccos(np.clip((np.einsum("nij,ij->n", rot, rot[0]) - 1.0) / 2.0, -1.0, 1.0))
            if (float(np.max(np.linalg.norm(pos - pos[0], axis=1))) > 2 * self.options.rigid_distance
                    or float(turn.max()) > self.options.rigid_angle):
                return False
        return True

    def _holds_object(self, subject: str) -> bool:
        return is_manipulator(subject) and any(subject in p and (set(p) - {subject}) & set(self.types) for p in self.rigid)

    def _region_frames(self, subject: str) -> list[str | None]:
        """The subject's origin and the frames its knowledge-base regions are in."""
        t = self.types.get(subject)
        frames: list[str | None] = [None]
        if t is not None:
            for region in t.regions.values():
                if region.frame is not None and region.frame not in frames:
                    frames.append(region.frame)
        return frames
