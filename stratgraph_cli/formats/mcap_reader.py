"""Reading demonstrations from MCAP: poses, joint states and wrenches per constrained subject.

:func:`read_recording` returns a :class:`~stratgraph_cli.formats.recording.Recording`
(the message fields come from :mod:`~stratgraph_cli.formats.mcap_messages`, the
subjects from :mod:`~stratgraph_cli.formats.subjects`): for each subject (``bottle``,
``cup``, ``H1``, ``G1``, ``F1``, …) a :class:`Track` with time series of

- poses in the world frame: positions (m) and unit quaternions ``(x, y, z, w)``
  (:meth:`PoseSeries.rotations` gives 3×3 matrices),
- joint values (rad or m) with joint names,
- wrenches: forces (N) and torques (N·m) in the sensor frame.

Times are seconds since the earliest message of the recording; the message header
stamp is used, the MCAP log time only where a message has no (or a zero) stamp.

Supported schemas (see :mod:`stratgraph_cli.formats.mcap_schemas`): ROS 2 CDR
``geometry_msgs/msg/PoseStamped``, ``geometry_msgs/msg/TransformStamped``,
``tf2_msgs/msg/TFMessage``, ``sensor_msgs/msg/JointState``,
``geometry_msgs/msg/WrenchStamped``; protobuf or JSON ``foxglove.PoseInFrame``,
``foxglove.FrameTransform``, ``foxglove.FrameTransforms``, ``foxglove.JointStates``,
``stratgraph.WrenchStamped``.

Which subject a topic or frame is: the ``mapping`` (topic or frame name → subject,
``-`` to ignore), else the topic's last component that is not a generic word
(``/H1/pose`` → ``H1``, ``/bottle/pose`` → ``bottle``) or, for transforms, the child
frame name (``bottle``). A pose whose parent frame is itself a tracked frame is
composed with that frame's pose (interpolated in time); any other parent is the world.
"""

from __future__ import annotations

import contextlib
import io
import json
import os
import struct
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from mcap.exceptions import McapError
from mcap.reader import make_reader
from mcap_protobuf.decoder import DecoderFactory as ProtobufDecoderFactory
from mcap_ros2.decoder import DecoderFactory as Ros2DecoderFactory
from scipy.spatial.transform import Rotation

from stratgraph_cli.errors import InputError
from stratgraph_cli.files import read_bytes
from stratgraph_cli.formats.mcap_chunks import check_chunks
from stratgraph_cli.formats.mcap_messages import (JOINT_SCHEMAS, POSE_SCHEMAS, SUPPORTED_SCHEMAS, TRANSFORM_SCHEMAS,
                                                  field_of, frame_id, joint_values, stamp_ns, transforms,
                                                  wrench_values, xyz, xyzw)
from stratgraph_cli.formats.mcap_schemas import EVENT_SCHEMA
from stratgraph_cli.formats.recording import JointSeries, PoseSeries, Recording, Track, WrenchSeries
from stratgraph_cli.formats.subjects import (IDENTIFIER, IGNORE, ROBOT_JOINT_STATES_TOPIC, frame_subject,
                                            subject_of_topic)

__all__ = ["Recording", "read_recording"]


@dataclass
class _RawPoses:
    parent: str
    source: str
    stamps: list = field(default_factory=list)
    positions: list = field(default_factory=list)
    quaternions: list = field(default_factory=list)


def read_recording(path: str | os.PathLike, mapping: dict[str, str] | None = None) -> Recording:
    """Read a demonstration MCAP into per-subject time series (see module docstring).

    ``mapping`` maps a topic or a frame name to a subject (``-`` ignores it). Raises
    :class:`InputError` naming the file for unreadable, truncated or corrupt files,
    unsupported schemas, empty topics and ambiguous or unnamed subjects.
    """
    p = Path(path)
    mapping = dict(mapping or {})
    data = read_bytes(p)
    if not data.startswith(b"\x89MCAP0\r\n"):
        raise InputError(f"{p}: not an MCAP file (bad magic bytes)")

    decoders = {"cdr": Ros2DecoderFactory(), "protobuf": ProtobufDecoderFactory()}
    poses: dict[str, _RawPoses] = {}          # subject -> raw poses
    joints: dict[str, tuple[str, list, list, list]] = {}
    wrenches: dict[str, tuple[str, str, list, list, list]] = {}
    counts: dict[str, int] = {}
    channel_schema: dict[int, str] = {}
    decoder_cache: dict[int, object] = {}
    try:
        check_chunks(p, data)
        reader = make_reader(io.BytesIO(data))
        summary = reader.get_summary()
        if summary is not None:
            for channel in summary.channels.values():
                schema = summary.schemas.get(channel.schema_id)
                _check_channel(p, channel.topic, schema.name if schema else "", mapping)
                counts.setdefault(channel.topic, 0)
        for schema, channel, message in reader.iter_messages():
            topic = channel.topic
            counts[topic] = counts.get(topic, 0) + 1
            schema_name = schema.name if schema is not None else ""
            if not _check_channel(p, topic, schema_name, mapping):
                continue
            decode = decoder_cache.get(channel.id)
            if decode is None:
                decode = _decoder_for(p, topic, channel.message_encoding, schema, decoders)
                decoder_cache[channel.id] = decode
            try:
                msg = decode(message.data)
            except Exception as exc:  # any decoder failure on a payload is this message's fault
                raise InputError(f"{p}: topic {topic}: cannot decode a {schema_name} message "
                                 f"({type(exc).__name__}: {str(exc).splitlines()[0] if str(exc) else ''})") from None
            try:
                _collect(p, topic, schema_name, msg, message.log_time, mapping, poses, joints, wrenches)
            except (TypeError, ValueError) as exc:
                raise InputError(f"{p}: topic {topic}: malformed {schema_name} message ({exc})") from None
    except InputError:
        raise
    except (McapError, EOFError, ValueError, KeyError, IndexError, struct.error, UnicodeDecodeError) as exc:
        cause = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        raise InputError(f"{p}: truncated or corrupt MCAP ({cause})") from None
    except Exception as exc:  # decoders of third-party schemas raise many kinds
        cause = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        raise InputError(f"{p}: cannot decode MCAP ({type(exc).__name__}: {cause})") from None

    if not counts:
        raise InputError(f"{p}: no topics in the recording")
    for topic, n in counts.items():
        if n == 0 and mapping.get(topic) != IGNORE:
            raise InputError(f"{p}: topic {topic} has no messages (ignore it with --map {topic}=-)")
    if not (poses or joints or wrenches):
        ignored = sorted(topic for topic in counts if mapping.get(topic) == IGNORE)
        left_out = f" (left out: {', '.join(ignored)})" if ignored else ""
        if ROBOT_JOINT_STATES_TOPIC in ignored:  # only learn leaves a whole robot's joints out
            left_out += f"; a robot's joints on {ROBOT_JOINT_STATES_TOPIC} are learned with --robot NAME"
        raise InputError(f"{p}: no poses, joint states or wrenches in the recording{left_out}")

    stamps = [s for raw in poses.values() for s in raw.stamps]
    stamps += [s for (_, _, st, _) in joints.values() for s in st]
    stamps += [s for (_, _, st, _, _) in wrenches.values() for s in st]
    start_ns = int(min(stamps))
    recording = Recording(path=p, start_ns=start_ns)

    world_poses = _resolve_poses(p, poses, mapping, start_ns)
    for subject, series in world_poses.items():
        recording.tracks.setdefault(subject, Track(subject)).pose = series
    for subject, (source, names, st, rows) in joints.items():
        t, order = _times(st, start_ns)
        recording.tracks.setdefault(subject, Track(subject)).joints = JointSeries(
            t, tuple(names), _finite_rows(p, source, "joint position", rows)[order], source)
    for subject, (source, frame, st, forces, torques) in wrenches.items():
        t, order = _times(st, start_ns)
        recording.tracks.setdefault(subject, Track(subject)).wrench = WrenchSeries(
            t, _finite_rows(p, source, "force", forces)[order], _finite_rows(p, source, "torque", torques)[order],
            frame, source)
    return recording


def _finite_rows(p: Path, source: str, what: str, rows: list) -> np.ndarray:
    """``rows`` as a float array; InputError naming the file and topic if a value is NaN or infinite."""
    values = np.asarray(rows, dtype=float)
    if not np.all(np.isfinite(values)):
        raise InputError(f"{p}: {source}: a {what} that is not a finite number")
    return values


def _check_channel(p: Path, topic: str, schema_name: str, mapping: dict[str, str]) -> bool:
    """True if the channel is to be read; InputError for an unsupported schema."""
    if mapping.get(topic) == IGNORE or schema_name == EVENT_SCHEMA:  # events are not recorded quantities
        return False
    if schema_name not in SUPPORTED_SCHEMAS:
        shown = schema_name or "no schema"
        raise InputError(f"{p}: topic {topic} has unsupported schema {shown} "
                         f"(ignore it with --map {topic}=-)")
    return True


def _decoder_for(p: Path, topic: str, encoding: str, schema, decoders):
    if encoding == "json":
        return lambda raw: json.loads(raw)
    factory = decoders.get(encoding)
    with contextlib.redirect_stderr(io.StringIO()):  # the ROS 2 schema parser prints bad lines itself
        decode = factory.decoder_for(encoding, schema) if factory else None
    if decode is None:
        raise InputError(f"{p}: topic {topic}: cannot decode message encoding {encoding!r} "
                         f"with schema encoding {getattr(schema, 'encoding', '?')!r}")
    return decode


def _collect(p, topic, schema, msg, log_time, mapping, poses, joints, wrenches) -> None:
    def stamp(m) -> int:
        return stamp_ns(m) or int(log_time)

    if schema in TRANSFORM_SCHEMAS:
        for ns, parent, child, translation, quat in transforms(schema, msg):
            subject = frame_subject(child, mapping)
            if subject == IGNORE or not subject:
                continue
            if not IDENTIFIER.match(subject):
                raise InputError(f"{p}: frame {child!r} on {topic} is not an identifier; "
                                 f"map it with --map {child}=OBJECT or ignore it with --map {child}=-")
            raw = _pose_buffer(p, poses, subject, parent, f"{topic} (frame {child})")
            raw.stamps.append(ns or int(log_time))
            raw.positions.append(translation)
            raw.quaternions.append(quat)
        return
    subject = subject_of_topic(p, topic, mapping)
    if subject == IGNORE:
        return
    if schema in POSE_SCHEMAS:
        pose = field_of(msg, "pose")
        raw = _pose_buffer(p, poses, subject, frame_id(msg), topic)
        raw.stamps.append(stamp(msg))
        raw.positions.append(xyz(field_of(pose, "position")))
        raw.quaternions.append(xyzw(field_of(pose, "orientation")))
    elif schema in JOINT_SCHEMAS:
        names, values = joint_values(schema, msg)
        if len(names) != len(values):
            raise InputError(f"{p}: topic {topic}: {len(names)} joint names but {len(values)} positions")
        entry = joints.get(subject)
        if entry is None:
            entry = joints[subject] = (topic, names, [], [])
        elif entry[0] != topic:
            raise InputError(f"{p}: subject {subject} has joint states on both {entry[0]} and {topic}")
        index = {n: i for i, n in enumerate(names)}
        missing = [n for n in entry[1] if n not in index]
        if missing:
            raise InputError(f"{p}: topic {topic}: joint {missing[0]} missing from a message")
        entry[2].append(stamp(msg))
        entry[3].append([values[index[n]] for n in entry[1]])
    else:
        force, torque = wrench_values(schema, msg)
        entry = wrenches.get(subject)
        if entry is None:
            entry = wrenches[subject] = (topic, frame_id(msg), [], [], [])
        elif entry[0] != topic:
            raise InputError(f"{p}: subject {subject} has wrenches on both {entry[0]} and {topic}")
        entry[2].append(stamp(msg))
        entry[3].append(force)
        entry[4].append(torque)


def _pose_buffer(p: Path, poses: dict[str, _RawPoses], subject: str, parent: str, source: str) -> _RawPoses:
    raw = poses.get(subject)
    if raw is None:
        raw = poses[subject] = _RawPoses(parent=parent, source=source)
    elif raw.source != source:
        raise InputError(f"{p}: subject {subject} has poses from both {raw.source} and {source}")
    elif raw.parent != parent:
        raise InputError(f"{p}: {source}: parent frame changes from {raw.parent!r} to {parent!r}")
    return raw


def _times(stamps: list[int], start_ns: int) -> tuple[np.ndarray, np.ndarray]:
    """Sorted times (s since start) with duplicates removed, and the order into the raw rows."""
    arr = np.asarray(stamps, dtype=np.int64)
    order = np.argsort(arr, kind="stable")
    arr = arr[order]
    keep = np.ones(len(arr), dtype=bool)
    keep[1:] = arr[1:] != arr[:-1]
    return (arr[keep] - start_ns) * 1e-9, order[keep]


def _resolve_poses(p: Path, poses: dict[str, _RawPoses], mapping: dict[str, str],
                   start_ns: int) -> dict[str, PoseSeries]:
    """World poses: a pose whose parent frame is a tracked subject is composed with it."""
    local: dict[str, PoseSeries] = {}
    for subject, raw in poses.items():
        t, order = _times(raw.stamps, start_ns)
        quats = np.asarray(raw.quaternions, dtype=float)[order]
        with np.errstate(over="ignore", invalid="ignore"):
            norms = np.linalg.norm(quats, axis=1)
        if not np.all(np.isfinite(norms)) or np.any(norms < 1e-9):
            raise InputError(f"{p}: {raw.source}: zero or invalid quaternion")
        positions = _finite_rows(p, raw.source, "position", raw.positions)[order]
        local[subject] = PoseSeries(t, positions, quats / norms[:, None], raw.source)
    parents = {}
    for subject, raw in poses.items():
        parent = frame_subject(raw.parent, mapping) if raw.parent else None
        parents[subject] = parent if parent in poses and parent != subject else None
    resolved: dict[str, PoseSeries] = {}

    def resolve(subject: str, chain: tuple[str, ...]) -> PoseSeries:
        if subject in resolved:
            return resolved[subject]
        if subject in chain:
            raise InputError(f"{p}: frames form a cycle: {' -> '.join(chain + (subject,))}")
        series = local[subject]
        parent = parents[subject]
        if parent is not None:
            base = resolve(parent, chain + (subject,))
            series = _compose(p, base, series)
        resolved[subject] = series
        return series

    for subject in poses:
        resolve(subject, ())
    return resolved


def _compose(p: Path, base: PoseSeries, child: PoseSeries) -> PoseSeries:
    """``child`` (relative to ``base``) in the world, base interpolated at child's times."""
    slack = 0.05  # s: a parent stream may start or end a sample later or earlier
    if len(base.times) > 1 and (child.times[0] < base.times[0] - slack or child.times[-1] > base.times[-1] + slack):
        raise InputError(f"{p}: {child.source}: parent frame {base.source} does not cover its times")
    pos, rot = base.at(child.times)
    world_rot = rot * Rotation.from_quat(child.quaternions)
    return PoseSeries(child.times, pos + rot.apply(child.positions), world_rot.as_quat(),
                      child.source)
