"""Candidate constraints of an arc or node (eq. 2): per subject and quantity the smallest
region over frames, with its margin, kept if informative (see :mod:`~stratgraph_cli.learning.learner`)."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np

from stratgraph_cli.learning.fitting import FitOptions, FittedRegion, fit_best, fit_margins
from stratgraph_cli.learning.result import Learned
from stratgraph_cli.learning.rounding import canonical_cone, rounded_params, rounded_pose
from stratgraph_cli.learning.structure import Demonstrations, Piece
from stratgraph_cli.model.constraints import (
    WORLD,
    ConstrainedObject,
    DomainConstraint,
    FrameRef,
    Quantity,
    RegionKind,
    RegionSpec,
    is_manipulator,
)
from stratgraph_cli.regions import region_from_spec
from stratgraph_cli.regions import fit as region_fit

#: A named region is kept if at most this share of all the demonstrations' samples lie in it.
NAMED_SHARE = 0.5
#: Kinds of a position or velocity region: those whose margin is in the quantity's unit
#: (a cone's is an angle, which does not bound a position's error far from the apex, nor
#: a slow motion's tremor near it).
LENGTH_KINDS = (RegionKind.SPHERE, RegionKind.CUBE, RegionKind.CYLINDER)
#: Quantities fitted with :data:`LENGTH_KINDS` only.
LENGTH_QUANTITIES = (Quantity.POSITION, Quantity.VELOCITY)
#: Solid angle of all directions (sr): the reference volume of an orientation cone.
FULL_SPHERE = 4.0 * math.pi

_SPACE = {Quantity.POSITION: "point", Quantity.ORIENTATION: "direction", Quantity.VELOCITY: "vector",
          Quantity.FORCE: "vector", Quantity.JOINTS: "joints"}


class Candidates(Demonstrations):
    """Fits the candidate constraints of pieces (arcs, nodes) of the demonstrations."""

    def _spread(self, piece: Piece, obj: ConstrainedObject, ref: FrameRef) -> float:
        """Standard deviation (m, rad, N; ddof 1) of the demonstrations' centroids of the
        piece's values: how much the demonstrations differ from one another (0 for one)."""
        if len(piece.parts) < 2:
            return 0.0
        cents = np.array([obs.values(obj, ref)[idx].mean(axis=0) for obs, idx in piece.parts])
        if obj.quantity is Quantity.ORIENTATION:
            units = cents / np.maximum(np.linalg.norm(cents, axis=1, keepdims=True), 1e-12)
            mean = units.mean(axis=0)
            mean /= max(float(np.linalg.norm(mean)), 1e-12)
            dev = np.arccos(np.clip(units @ mean, -1.0, 1.0))
        else:
            dev = np.linalg.norm(cents - cents.mean(axis=0), axis=1)
        return float(np.sqrt(np.sum(dev**2) / (len(dev) - 1)))

    def _fit_options(self, piece: Piece, obj: ConstrainedObject, ref: FrameRef) -> FitOptions:
        """Margins of a region: the stated base margin (``world_margin`` for a world-frame
        position: with nothing related, the placement of the motion varies) plus
        ``spread_factor`` × the spread between the demonstrations (:meth:`_spread`)."""
        key = (piece.where, obj, ref.subject, ref.frame)
        if key not in self._margins:
            fit, extra = self.options.fit, self.options.spread_factor * self._spread(piece, obj, ref)
            if obj.quantity is Quantity.ORIENTATION:
                fit = replace(fit, angle_margin=fit.angle_margin + extra)
            elif obj.quantity is Quantity.FORCE:
                fit = replace(fit, force_margin=fit.force_margin + extra)
            elif obj.quantity is Quantity.JOINTS:
                fit = replace(fit, joint_margin=fit.joint_margin + extra)
            elif obj.quantity is Quantity.VELOCITY:
                fit = replace(fit, speed_margin=fit.speed_margin + extra)
            else:
                base = self.options.world_margin if obj.quantity is Quantity.POSITION and ref.subject is None else fit.margin
                fit = replace(fit, margin=base + extra)
            self._margins[key] = fit
        return self._margins[key]

    def margin_text(self, piece: Piece, obj: ConstrainedObject, ref: FrameRef) -> str:
        """The margin a region of ``obj`` in ``piece`` was fitted with, in words."""
        fit = self._fit_options(piece, obj, ref)
        spread = self._spread(piece, obj, ref)
        if obj.quantity is Quantity.ORIENTATION:
            return f"margin {math.degrees(fit.angle_margin):.1f}° (spread between demonstrations {math.degrees(spread):.1f}°)"
        if obj.quantity is Quantity.FORCE:
            return f"margin {fit.force_margin:.2f} N (spread {spread:.2f} N)"
        if obj.quantity is Quantity.JOINTS:
            return f"margin {math.degrees(fit.joint_margin):.1f}° (spread {math.degrees(spread):.1f}°)"
        if obj.quantity is Quantity.VELOCITY:
            return (f"margin {fit.speed_margin * 1000:.0f} mm/s (spread {spread * 1000:.0f} mm/s), "
                    f"tempo × 1/(1 ± {self.options.time_margin:g})")
        return f"margin {fit.margin * 1000:.1f} mm (spread between demonstrations {spread * 1000:.1f} mm)"

    def _values(self, piece: Piece, obj: ConstrainedObject, ref: FrameRef) -> np.ndarray:
        """The piece's values; a velocity's also scaled to the slowest and fastest tempo the
        arc intervals admit (× 1/(1 ± ``time_margin``)): a motion done faster is the same path."""
        values = piece.values(obj, ref)
        if obj.quantity is not Quantity.VELOCITY:
            return values
        m = self.options.time_margin
        return np.vstack([values, values / (1.0 + m), values / max(1.0 - m, 0.1)])

    def _fit(self, piece: Piece, obj: ConstrainedObject, ref: FrameRef) -> FittedRegion | None:
        values = self._values(piece, obj, ref)
        opts = self._fit_options(piece, obj, ref)
        fits = fit_best(values, _SPACE[obj.quantity], opts, _vector_margin(obj, opts),
                        kinds=LENGTH_KINDS if obj.quantity in LENGTH_QUANTITIES else None)
        return canonical_cone(fits[0]) if fits else None

    def _reference_volume(self, obj: ConstrainedObject, ref: FrameRef) -> float:
        if obj.quantity is Quantity.ORIENTATION:
            return FULL_SPHERE
        key = (obj, ref)
        if key not in self._reference:
            best = self._fit(self.whole, obj, ref)
            self._reference[key] = best.volume if best is not None else math.inf
        return self._reference[key]

    def _spec(self, piece: Piece, obj: ConstrainedObject, ref: FrameRef, fitted: FittedRegion) -> RegionSpec:
        """The fitted region as a RegionSpec with rounded values that still encloses every sample."""
        offset = rounded_pose(fitted.offset) if obj.quantity is not Quantity.JOINTS else fitted.offset
        frame = FrameRef(ref.subject, ref.frame, offset)
        kind = fitted.region.kind
        opts = self._fit_options(piece, obj, ref)
        margins = fit_margins(_SPACE[obj.quantity], opts, _vector_margin(obj, opts))
        values = self._values(piece, obj, frame)
        try:
            region = region_fit(kind, values, **margins)
        except ValueError:  # the rounded frame moved the base above a value: keep the exact frame
            frame = FrameRef(ref.subject, ref.frame, fitted.offset)
            region = fitted.region
        return RegionSpec(kind, rounded_params(region, obj.quantity), frame)

    def _position_candidates(self, piece: Piece, subject: str, done: set[frozenset]) -> list[Learned]:
        """At most one position constraint of ``subject``: a named region that encloses
        every sample if there is one (the smallest), else the smallest learned region."""
        named, learned = [], []
        for point in self._region_frames(subject):
            obj = ConstrainedObject(subject, Quantity.POSITION, point)
            near = False
            for other in self.types:
                if other == subject or frozenset((subject, other)) in self.rigid | done:
                    continue
                for region in self.types[other].regions.values():
                    spec = region.bind(other)
                    geometry = region_from_spec(spec, Quantity.POSITION)
                    if bool(np.all(geometry.contains(piece.values(obj, spec.frame)))):
                        named.append((geometry.volume(), spec, obj))
                # a learned region is expressed in the frame of the other object nearest to the
                # point (any of its frames gives the same region in the world; the nearest
                # carries over best to objects of other sizes), if the point stays near it; only
                # its origin and the frames of its regions (an opening, a surface), which objects
                # of kindred types have too (a glass has no handle)
                reach, frame = min(((float(np.linalg.norm(piece.values(obj, FrameRef(other, f)), axis=1).max()), f)
                                    for f in self._region_frames(other)), key=lambda rf: rf[0])
                if reach <= self.options.proximity:
                    learned.append((obj, FrameRef(other, frame)))
                    near = True
            # nothing to relate to (a hand moving on its own): the world
            if self.options.world_positions or (not near and is_manipulator(subject)):
                learned.append((obj, WORLD))
        if named:
            vol, spec, obj = min(named, key=lambda x: x[0])
            ref = self._reference_volume(obj, spec.frame)
            # a named region is a relation, not a fit: informative if most of the demonstrations lies outside it
            inside = float(np.mean(region_from_spec(spec, Quantity.POSITION).contains(self.whole.values(obj, spec.frame))))
            return [Learned(piece.where, DomainConstraint(obj, spec), vol, ref, inside <= NAMED_SHARE,
                            f"named knowledge-base region encloses every sample; {100 * inside:.0f} % of all "
                            f"samples lie in it (kept if ≤ {100 * NAMED_SHARE:.0f} %)")]
        best = None
        for obj, ref_frame in learned:
            fitted = self._fit(piece, obj, ref_frame)
            if fitted is not None and (best is None or fitted.volume < best[0].volume):
                best = (fitted, obj, ref_frame)
        if best is None:
            return []
        fitted, obj, ref_frame = best
        ref = self._reference_volume(obj, ref_frame)
        spec = self._spec(piece, obj, ref_frame, fitted)
        return [Learned(piece.where, DomainConstraint(obj, spec), fitted.volume, ref,
                        fitted.volume <= self.options.keep_ratio * ref,
                        f"smallest region over frames, {self.margin_text(piece, obj, ref_frame)}")]

    def candidates(self, piece: Piece) -> list[Learned]:
        out: list[Learned] = []
        sig = self.signals[0]
        done: set[frozenset] = set()
        for subject in self.subjects:
            if subject in self.resting:  # the scene places it; the task does not move it
                continue
            if subject in sig.positions and not self._holds_object(subject):
                out += self._simple(piece, ConstrainedObject(subject, Quantity.ORIENTATION), "direction of the axis")
                # where things start is the scene's (a plan starts wherever the scene puts them)
                positions = [] if piece.where == "s" else self._position_candidates(piece, subject, done)
                for c in positions:
                    if c.kept and c.constraint.region.frame.subject:
                        done.add(frozenset((subject, c.constraint.region.frame.subject)))
                out += positions
                if self.options.velocities or (self.options.free_velocities and is_manipulator(subject)):
                    out += self._simple(piece, ConstrainedObject(subject, Quantity.VELOCITY),
                                        "velocity (the shape of a path placed anywhere)")
            if self.options.joints and subject in sig.joints:
                out += self._simple(piece, ConstrainedObject(subject, Quantity.JOINTS))
            if self.options.forces and subject in sig.forces:
                out += self._simple(piece, ConstrainedObject(subject, Quantity.FORCE))
        return out

    def _simple(self, piece: Piece, obj: ConstrainedObject, note: str = "smallest region over frames") -> list[Learned]:
        """The smallest region of a value in the world frame, kept if informative."""
        fitted = self._fit(piece, obj, WORLD)
        if fitted is None:
            return []
        ref = self._reference_volume(obj, WORLD)
        spec = self._spec(piece, obj, WORLD, fitted)
        return [Learned(piece.where, DomainConstraint(obj, spec), fitted.volume, ref,
                        fitted.volume <= self.options.keep_ratio * ref, f"{note}, {self.margin_text(piece, obj, WORLD)}")]


def _vector_margin(obj: ConstrainedObject, opts: FitOptions) -> float | None:
    """The margin of a force (N) or velocity (m/s) region; None for other quantities."""
    return {Quantity.FORCE: opts.force_margin, Quantity.VELOCITY: opts.speed_margin}.get(obj.quantity)
