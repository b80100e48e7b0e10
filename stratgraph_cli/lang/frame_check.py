"""Type checking of where a region is placed: ``at world``, ``at cup.opening``,
``at start(bottle)``, composed with ``* Pose(xyz = [...], rpy = [...])``.

A layer of :class:`~stratgraph_cli.lang.constraint_check.ConstraintChecker` (it needs
``subject_type``, the parameters' types and the manipulators).
"""

from __future__ import annotations

from stratgraph_cli.lang import codes, syntax
from stratgraph_cli.lang.quantities import Checker, suggest
from stratgraph_cli.model.constraints import FINGERTIPS, ConstrainedObject, FrameRef, Quantity, is_hand
from stratgraph_cli.model.units import Dimension
from stratgraph_cli.pose import IDENTITY, Pose


class FrameChecker(Checker):
    """Region frames and poses of one strategy block."""

    def placement(self, fe: syntax.FrameExpr, obj: ConstrainedObject) -> FrameRef | None:
        if obj.quantity is Quantity.JOINTS:
            self.err(codes.PLACED_JOINT_REGION, "a region on joint values lives in joint space and takes no 'at'",
                     fe.span)
            return None
        subject = frame = None
        if not fe.is_world:
            subject_name = fe.parts[0]
            obj_type = self.subject_type(subject_name)
            if obj_type is False:
                return None
            subject = subject_name.text
            if len(fe.parts) == 2:
                frame_name = fe.parts[1]
                if obj_type is None:
                    message = (f"'{subject}.{FINGERTIPS}' are several frames; a region is placed in one frame "
                               f"(e.g. at {'H' + subject[1:] if is_hand(subject) else subject})"
                               if frame_name.text == FINGERTIPS else
                               f"manipulator '{subject}' has no named frames in a strategy")
                    self.err(codes.UNKNOWN_FRAME, message, frame_name.span)
                    return None
                if frame_name.text not in obj_type.frames:
                    self.err(codes.UNKNOWN_FRAME, f"object type {obj_type.name} has no frame '{frame_name.text}'",
                             frame_name.span, f"its frames: {', '.join(obj_type.frames) or 'none'}",
                             *suggest(frame_name.text, obj_type.frames))
                    return None
                frame = frame_name.text
        offset = IDENTITY
        for call in fe.poses:
            pose = self.pose(call)
            if pose is None:
                return None
            offset = pose if offset.is_identity else offset.compose(pose)
        return FrameRef(subject, frame, offset, start=fe.start)

    def pose(self, call: syntax.Call) -> Pose | None:
        if call.name.text != "Pose":
            self.err(codes.BAD_VALUE_SHAPE, f"a frame is composed with Pose(xyz = [...], rpy = [...]), "
                     f"not {call.name.text}(...)", call.name.span)
            return None
        parts = {"xyz": (0.0, 0.0, 0.0), "rpy": (0.0, 0.0, 0.0)}
        seen = set()
        ok = True
        for arg in call.arguments:
            pname = arg.name.text
            if pname not in parts or pname in seen:
                self.err(codes.UNKNOWN_REGION_PARAMETER,
                         f"Pose takes xyz and rpy once each, not '{pname}'" if pname not in parts
                         else f"'{pname}' is given twice", arg.name.span)
                ok = False
                continue
            seen.add(pname)
            value = arg.value
            if not isinstance(value, syntax.Vector) or len(value.items) != 3:
                self.err(codes.BAD_VALUE_SHAPE, f"Pose {pname} is a list of three values", value.span)
                ok = False
                continue
            dims = (Dimension.LENGTH,) if pname == "xyz" else (Dimension.ANGLE,)
            items = [self.quantity(q, dims, f"Pose {pname}") for q in value.items]
            if any(v is None for v in items):
                ok = False
                continue
            parts[pname] = tuple(items)
        return Pose(parts["xyz"], parts["rpy"]) if ok else None
