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
from stratgraph_cli.regions import Sphere, region_from_spec
from stratgraph_cli.regions import fit as region_fit

#: A named region is kept if at most this share of all the demonstrations' samples lie in it.
NAMED_SHARE = 0.5
#: Kinds of a position or velocity region: those whose margin is in the quantity's unit
#: (a cone's is an angle, which does not bound a position's error far from the apex, nor
#: a slow motion's tremor near it).
LENGTH_KINDS = (RegionKind.SPHERE, RegionKind.CUBE, RegionKind.CYLINDER)
#: Quantities fitted with :data:`LENGTH_KINDS` only.
LENGTH_QUANTITIES = (Quantity.POSITION, Quantity.VELOCITY)
#: Extra decimals tried in turn for a learned region's frame (0.1 mm and 0.1° first) when
#: the rounded frame no longer lets the region enclose every sample; then the exact frame.
ROUNDING_REFINEMENTS = (0, 1, 2, 3)
#: Below a Cylinder's or Cone's base by at most this (m, m/s) a value counts as on it: a
#: hundredth of verify's tolerances (0.1 mm, 1 mm/s), never more than the rounding moves.
BASE_SLACK = 1e-6
#: Phases at which the demonstrations of a piece are compared (:meth:`Candidates._spread`).
PHASES = 25
#: Solid angle of all directions (sr): the reference volume of an orientation cone.
FULL_SPHERE = 4.0 * math.pi

_SPACE = {Quantity.POSITION: "point", Quantity.ORIENTATION: "direction", Quantity.VELOCITY: "vector",
          Quantity.FORCE: "vector", Quantity.JOINTS: "joints"}


class Candidates(Demonstrations):
    """Fits the candidate constraints of pieces (arcs, nodes) of the demonstrations."""

    def _spread(self, piece: Piece, obj: ConstrainedObject, ref: FrameRef) -> float:
        """How much the demonstrations differ from one another in the piece (m, rad, N;
        0 for one): each demonstration's values at :data:`PHASES` evenly spaced phases of
        the piece (the same share of its duration), at each phase the standard deviation
        (ddof 1) of the demonstrations' distances from their mean, and the largest over
        the phases. (The spread of whole-piece centroids hides where the demonstrations
        differ most: a transit from where the scene put an object to a place related to
        another agrees at its end and differs at its start.)"""
        if len(piece.parts) < 2:
            return 0.0
        stack = _phased(piece, obj, ref)
        if obj.quantity is Quantity.ORIENTATION:
            units = stack / np.maximum(np.linalg.norm(stack, axis=2, keepdims=True), 1e-12)
            mean = units.mean(axis=0)
            mean /= np.maximum(np.linalg.norm(mean, axis=1, keepdims=True), 1e-12)
            dev = np.arccos(np.clip(np.einsum("kpn,pn->kp", units, mean), -1.0, 1.0))
        else:
            dev = np.linalg.norm(stack - stack.mean(axis=0), axis=2)
        return float(np.max(np.sqrt(np.sum(dev**2, axis=0) / (len(dev) - 1))))

    def _fit_options(self, piece: Piece, obj: ConstrainedObject, ref: FrameRef) -> FitOptions:
        """Margins of a region: the stated base margin (``world_margin`` for a world-frame
        position: with nothing related, the placement of the motion varies) plus
        ``options.factor(n)`` × the spread between the n demonstrations (:meth:`_spread`;
        by default the 95 % prediction factor, :func:`~stratgraph_cli.learning.options.prediction_factor`)."""
        key = (piece.where, obj, ref.subject, ref.frame)
        if key not in self._margins:
            fit, extra = self.options.fit, self.options.factor(len(piece.parts)) * self._spread(piece, obj, ref)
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

    def relation_frame(self, obj: ConstrainedObject, other: str) -> str | None:
        """The frame of ``other`` every learned region of ``obj`` relative to it is in: of
        its origin and the frames of its regions (an opening, a surface: frames that objects
        of kindred types have too; a glass has no handle), the one nearest to the point where
        the point comes closest to ``other`` (per demonstration, summed). Any frame gives the
        same region in the world; one frame for all pieces keeps the regions of consecutive
        nodes and arcs overlapping as they did in the demonstrations when ``other`` is an
        object of another size (an arc's region in the cup's opening and its target's in the
        cup's bottom would part on a taller glass), and the frame of the closest approach
        (a pour's opening, a placement's bottom) carries the relation over best."""
        key = ("relation", obj, other)
        if key not in self._margins:
            frames = self._region_frames(other)
            total = dict.fromkeys(frames, 0.0)
            for obs, idx in self.whole.parts:
                dist = {f: np.linalg.norm(obs.values(obj, FrameRef(other, f))[idx], axis=1) for f in frames}
                closest = int(np.argmin(np.min(np.stack(list(dist.values())), axis=0)))
                for f in frames:
                    total[f] += float(dist[f][closest])
            self._margins[key] = min(frames, key=lambda f: total[f])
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
        kind = fitted.region.kind
        opts = self._fit_options(piece, obj, ref)
        margins = fit_margins(_SPACE[obj.quantity], opts, _vector_margin(obj, opts))
        offsets = ([fitted.offset] if obj.quantity is Quantity.JOINTS else
                   [rounded_pose(fitted.offset, finer) for finer in ROUNDING_REFINEMENTS])
        for offset in offsets:
            frame = FrameRef(ref.subject, ref.frame, offset)
            values = self._values(piece, obj, frame)
            if kind in (RegionKind.CYLINDER, RegionKind.CONE) and values.shape[1] == 3:
                # a value the rounding moved below the base by a hair (the fitted base
                # touches a sample) is put back on it
                low = values[:, 2]
                values = np.column_stack((values[:, :2], np.where((low < 0.0) & (low >= -BASE_SLACK), 0.0, low)))
            try:
                region = region_fit(kind, values, **margins)
            except ValueError:  # the rounded frame moved the base above a value: round finer
                continue
            return RegionSpec(kind, rounded_params(region, obj.quantity), frame)
        return RegionSpec(kind, rounded_params(fitted.region, obj.quantity),
                          FrameRef(ref.subject, ref.frame, fitted.offset))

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
                # a learned region is expressed in the relation's frame of the other object
                # (:meth:`relation_frame`), if the point stays near it
                frame = self.relation_frame(obj, other)
                reach = float(np.linalg.norm(piece.values(obj, FrameRef(other, frame)), axis=1).max())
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
        """The smallest region of a value in the world frame, kept if informative; for a
        velocity also its speed floor (:meth:`_speed_floor`)."""
        fitted = self._fit(piece, obj, WORLD)
        if fitted is None:
            return []
        ref = self._reference_volume(obj, WORLD)
        spec = self._spec(piece, obj, WORLD, fitted)
        out = [Learned(piece.where, DomainConstraint(obj, spec), fitted.volume, ref,
                       fitted.volume <= self.options.keep_ratio * ref, f"{note}, {self.margin_text(piece, obj, WORLD)}")]
        if obj.quantity is Quantity.VELOCITY:
            out += self._speed_floor(piece, obj, spec)
        return out

    def _speed_floor(self, piece: Piece, obj: ConstrainedObject, best: RegionSpec) -> list[Learned]:
        """A motion that never stops: the speed shell (a Sphere about the origin) when its
        inner radius is > 0. The smallest region of one kind is a box or a cylinder about the
        plane of motion, which holds speed 0: a path that stops on the way (a line wiped back
        and forth) would fit a circle's. Kept beside the smallest region: the constraint is
        their intersection. Its bounds are the slowest and fastest speed of every sample at
        every admitted tempo (× 1/(1 ± ``time_margin``)), each widened by the base speed
        margin + ``options.factor(n)`` × the spread (ddof 1) of that bound over the
        demonstrations: of their slowest speeds for r0, of their fastest for r1."""
        if best.kind is RegionKind.SPHERE and dict(best.params).get("r0", 0.0) > 0.0:
            return []  # the smallest region is this shell already
        m = self.options.time_margin
        slow, fast = [], []
        for obs, idx in piece.parts:
            speed = np.linalg.norm(obs.values(obj, WORLD)[idx], axis=1)
            slow.append(float(speed.min()) / (1.0 + m))
            fast.append(float(speed.max()) / max(1.0 - m, 0.1))
        spread = (lambda v: float(np.std(v, ddof=1)) if len(v) > 1 else 0.0)  # noqa: E731
        base, factor = self.options.fit.speed_margin, self.options.factor(len(piece.parts))
        low, high = base + factor * spread(slow), base + factor * spread(fast)
        r0, r1 = min(slow) - low, max(fast) + high
        if r0 <= 0.0:
            return []
        params = rounded_params(Sphere(r0, r1), obj.quantity)
        if dict(params)["r0"] <= 0.0:
            return []
        spec = RegionSpec(RegionKind.SPHERE, params, WORLD)
        shell = region_from_spec(spec, obj.quantity)
        return [Learned(piece.where, DomainConstraint(obj, spec), shell.volume(), self._reference_volume(obj, WORLD),
                        True, f"speed floor (the motion never stops in it: every sample at least "
                        f"{dict(params)['r0'] * 1000:.0f} mm/s), margins {low * 1000:.0f} mm/s below the slowest "
                        f"(spread of the demonstrations' slowest {spread(slow) * 1000:.0f} mm/s), {high * 1000:.0f} mm/s "
                        f"above the fastest, tempo × 1/(1 ± {m:g})")]

def _phased(piece: Piece, obj: ConstrainedObject, ref: FrameRef) -> np.ndarray:
    """(demonstrations, :data:`PHASES`, n): each demonstration's values at evenly spaced
    phases of the piece (nearest samples)."""
    phased = []
    for obs, idx in piece.parts:
        vals = obs.values(obj, ref)[idx]
        phased.append(vals[np.rint(np.linspace(0, len(vals) - 1, PHASES)).astype(int)])
    return np.stack(phased)


def _vector_margin(obj: ConstrainedObject, opts: FitOptions) -> float | None:
    """The margin of a force (N) or velocity (m/s) region; None for other quantities."""
    return {Quantity.FORCE: opts.force_margin, Quantity.VELOCITY: opts.speed_margin}.get(obj.quantity)
