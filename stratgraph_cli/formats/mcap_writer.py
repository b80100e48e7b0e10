"""Writing poses, transforms, joint states and wrenches to MCAP in one encoding.

``McapWriter(path, encoding)`` is a context manager; the file appears atomically (the
whole recording is assembled in memory and written with
:func:`~stratgraph_cli.files.write_atomic`) when the block ends without an
exception, and nothing is written otherwise.

Encodings (see :mod:`stratgraph_cli.formats.mcap_schemas`): ``ros2`` (CDR,
``geometry_msgs/msg/PoseStamped``, ``tf2_msgs/msg/TFMessage``,
``sensor_msgs/msg/JointState``, ``geometry_msgs/msg/WrenchStamped``), ``protobuf`` and
``json`` (``foxglove.PoseInFrame``, ``foxglove.FrameTransform``, ``foxglove.JointStates``,
``stratgraph.WrenchStamped``). Times are seconds (float) since the Unix epoch or since
any origin the caller chooses; they are stored as nanoseconds in both the message
header and the MCAP log time. Positions m, quaternions (x, y, z, w), joints rad, forces N.
"""

from __future__ import annotations

import io
import json
import os
from collections.abc import Sequence

from mcap.writer import CompressionType
from mcap.writer import Writer as RawWriter
from mcap_protobuf.writer import Writer as ProtobufWriter
from mcap_ros2.writer import Writer as Ros2Writer

from stratgraph_cli.files import write_atomic
from stratgraph_cli.formats.mcap_schemas import EVENT_SCHEMA, json_schema, protobuf_class, ros2_msgdef

ENCODINGS = ("ros2", "protobuf", "json")


def _split_ns(t: float) -> tuple[int, int, int]:
    ns = int(round(t * 1e9))
    if ns < 0:
        raise ValueError(f"negative time {t} s cannot be written to MCAP")
    return ns, ns // 1_000_000_000, ns % 1_000_000_000


def _vec(v: Sequence[float]) -> dict:
    return {"x": float(v[0]), "y": float(v[1]), "z": float(v[2])}


def _quat(q: Sequence[float]) -> dict:
    return {"x": float(q[0]), "y": float(q[1]), "z": float(q[2]), "w": float(q[3])}


class McapWriter:
    """Write a recording to ``path`` in ``encoding`` (``ros2``, ``protobuf`` or ``json``)."""

    def __init__(self, path: str | os.PathLike, encoding: str = "ros2") -> None:
        if encoding not in ENCODINGS:
            raise ValueError(f"unknown MCAP encoding {encoding!r} (use one of {', '.join(ENCODINGS)})")
        self.path = path
        self.encoding = encoding
        self._buffer = io.BytesIO()
        self._schemas: dict[str, object] = {}
        self._channels: dict[str, int] = {}
        self._closed = False
        if encoding == "ros2":
            self._ros2 = Ros2Writer(self._buffer, compression=CompressionType.ZSTD)
        elif encoding == "protobuf":
            self._proto = ProtobufWriter(self._buffer, compression=CompressionType.ZSTD)
        else:
            self._raw = RawWriter(self._buffer, compression=CompressionType.ZSTD)
            self._raw.start(profile="", library="stratgraph")

    # -- context manager ---------------------------------------------------------
    def __enter__(self) -> "McapWriter":
        return self

    def __exit__(self, exc_type, exc, tb) -> None:
        if exc_type is None:
            self.close()
        else:
            self._closed = True

    def close(self) -> None:
        """Finish the MCAP (summary, index) and write the file atomically."""
        if self._closed:
            return
        self._closed = True
        {"ros2": lambda: self._ros2.finish(), "protobuf": lambda: self._proto.finish(),
         "json": lambda: self._raw.finish()}[self.encoding]()
        write_atomic(self.path, self._buffer.getvalue())

    def write_metadata(self, name: str, data: dict[str, str]) -> None:
        """An MCAP metadata record ``name`` with string key/value pairs (e.g. the robot)."""
        raw = {"ros2": lambda: self._ros2._writer, "protobuf": lambda: self._proto._writer,
               "json": lambda: self._raw}[self.encoding]()
        raw.add_metadata(name, {str(k): str(v) for k, v in data.items()})

    # -- one message ---------------------------------------------------------------
    def _emit(self, topic: str, schema_name: str, t: float, ros: dict, fox: dict) -> None:
        ns, sec, nsec = _split_ns(t)
        if self.encoding == "ros2":
            schema = self._schemas.get(schema_name)
            if schema is None:
                schema = self._ros2.register_msgdef(schema_name, ros2_msgdef(schema_name))
                self._schemas[schema_name] = schema
            self._ros2.write_message(topic, schema, ros, log_time=ns, publish_time=ns)
            return
        if self.encoding == "protobuf":
            cls = protobuf_class(schema_name)
            message = cls()
            _fill_protobuf(message, {"timestamp": {"seconds": sec, "nanos": nsec}, **fox})
            self._proto.write_message(topic, message, log_time=ns, publish_time=ns)
            return
        channel = self._channels.get(topic)
        if channel is None:
            schema_id = self._schemas.get(schema_name)
            if schema_id is None:
                schema_id = self._raw.register_schema(schema_name, "jsonschema", json_schema(schema_name))
                self._schemas[schema_name] = schema_id
            channel = self._raw.register_channel(topic, "json", schema_id)
            self._channels[topic] = channel
        body = {"timestamp": {"sec": sec, "nsec": nsec}, **fox}
        self._raw.add_message(channel, log_time=ns, publish_time=ns,
                              data=json.dumps(body, separators=(",", ":")).encode())

    def write_pose(self, topic: str, t: float, frame_id: str, position: Sequence[float],
                   quaternion: Sequence[float]) -> None:
        """A pose (m; quaternion x, y, z, w) of the topic's object in ``frame_id``.

        ``geometry_msgs/msg/PoseStamped`` (ros2) or ``foxglove.PoseInFrame``.
        """
        _, sec, nsec = _split_ns(t)
        pose = {"position": _vec(position), "orientation": _quat(quaternion)}
        self._emit(topic, "geometry_msgs/msg/PoseStamped" if self.encoding == "ros2" else "foxglove.PoseInFrame",
                   t, {"header": {"stamp": {"sec": sec, "nanosec": nsec}, "frame_id": frame_id}, "pose": pose},
                   {"frame_id": frame_id, "pose": pose})

    def write_transform(self, topic: str, t: float, parent_frame_id: str, child_frame_id: str,
                        translation: Sequence[float], quaternion: Sequence[float]) -> None:
        """The pose of ``child_frame_id`` in ``parent_frame_id`` as a transform.

        ``tf2_msgs/msg/TFMessage`` with one transform (ros2) or ``foxglove.FrameTransform``.
        """
        _, sec, nsec = _split_ns(t)
        if self.encoding == "ros2":
            stamped = {"header": {"stamp": {"sec": sec, "nanosec": nsec}, "frame_id": parent_frame_id},
                       "child_frame_id": child_frame_id,
                       "transform": {"translation": _vec(translation), "rotation": _quat(quaternion)}}
            self._emit(topic, "tf2_msgs/msg/TFMessage", t, {"transforms": [stamped]}, {})
        else:
            self._emit(topic, "foxglove.FrameTransform", t, {},
                       {"parent_frame_id": parent_frame_id, "child_frame_id": child_frame_id,
                        "translation": _vec(translation), "rotation": _quat(quaternion)})

    def write_joint_state(self, topic: str, t: float, names: Sequence[str],
                          positions: Sequence[float]) -> None:
        """Joint positions (rad or m) by name: ``sensor_msgs/msg/JointState`` or ``foxglove.JointStates``."""
        if len(names) != len(positions):
            raise ValueError(f"{len(names)} joint names but {len(positions)} positions")
        _, sec, nsec = _split_ns(t)
        self._emit(topic, "sensor_msgs/msg/JointState" if self.encoding == "ros2" else "foxglove.JointStates", t,
                   {"header": {"stamp": {"sec": sec, "nanosec": nsec}, "frame_id": ""},
                    "name": list(names), "position": [float(p) for p in positions],
                    "velocity": [], "effort": []},
                   {"joints": [{"name": n, "position": float(p)} for n, p in zip(names, positions)]})

    def write_wrench(self, topic: str, t: float, frame_id: str, force: Sequence[float],
                     torque: Sequence[float] = (0.0, 0.0, 0.0)) -> None:
        """A force (N) and torque (N·m) in ``frame_id``: ``geometry_msgs/msg/WrenchStamped``
        or ``stratgraph.WrenchStamped``."""
        _, sec, nsec = _split_ns(t)
        self._emit(topic, "geometry_msgs/msg/WrenchStamped" if self.encoding == "ros2" else "stratgraph.WrenchStamped",
                   t, {"header": {"stamp": {"sec": sec, "nanosec": nsec}, "frame_id": frame_id},
                       "wrench": {"force": _vec(force), "torque": _vec(torque)}},
                   {"frame_id": frame_id, "force": _vec(force), "torque": _vec(torque)})

    def write_event(self, topic: str, t: float, kind: str, node: str, detail: str = "") -> None:
        """An execution event (``stratgraph/Event``: kind, node, detail) in JSON, whatever the
        file's encoding (an MCAP channel carries its own)."""
        ns, sec, nsec = _split_ns(t)
        raw = {"ros2": lambda: self._ros2._writer, "protobuf": lambda: self._proto._writer,
               "json": lambda: self._raw}[self.encoding]()
        channel = self._channels.get(topic)
        if channel is None:
            schema_id = raw.register_schema(EVENT_SCHEMA, "jsonschema", json_schema(EVENT_SCHEMA))
            channel = self._channels[topic] = raw.register_channel(topic, "json", schema_id)
        body = {"timestamp": {"sec": sec, "nsec": nsec}, "kind": kind, "node": node, "detail": detail}
        raw.add_message(channel, log_time=ns, publish_time=ns, data=json.dumps(body, separators=(",", ":")).encode())


def _fill_protobuf(message, fields: dict) -> None:
    """Set the fields of a protobuf ``message`` from nested dicts and lists of dicts."""
    for key, value in fields.items():
        if isinstance(value, dict):
            _fill_protobuf(getattr(message, key), value)
        elif isinstance(value, list):
            for item in value:
                _fill_protobuf(getattr(message, key).add(), item)
        else:
            setattr(message, key, value)
