"""Message schemas written and read by the MCAP reader and writer (no ROS installation).

Three encodings are supported:

- ``ros2``: CDR messages with ``ros2msg`` schemas (``geometry_msgs/msg/PoseStamped``,
  ``tf2_msgs/msg/TFMessage``, ``sensor_msgs/msg/JointState``,
  ``geometry_msgs/msg/WrenchStamped``); the definitions below are the standard ROS 2
  ones, concatenated with their dependencies as ``ros2 bag`` stores them.
- ``protobuf`` and ``json``: the Foxglove schemas ``foxglove.PoseInFrame``,
  ``foxglove.FrameTransform``, ``foxglove.FrameTransforms`` and ``foxglove.JointStates``
  (Foxglove's field names;
  the descriptors travel in each file, so field numbers need not match Foxglove's). Foxglove has no wrench schema;
  wrenches are written as ``stratgraph.WrenchStamped`` with fields ``timestamp``,
  ``frame_id``, ``force`` (Vector3, N) and ``torque`` (Vector3, N·m).

Protobuf classes are built at run time in a private descriptor pool, so an installed
``foxglove-schemas-protobuf`` package can neither clash with nor be required by them.
"""

from __future__ import annotations

import json
from functools import lru_cache

from google.protobuf import descriptor_pb2, timestamp_pb2
from google.protobuf.descriptor_pool import DescriptorPool
from google.protobuf.message_factory import GetMessageClass

SEPARATOR = "=" * 80

_ROS_TYPES = {
    "builtin_interfaces/Time": "int32 sec\nuint32 nanosec",
    "std_msgs/Header": "builtin_interfaces/Time stamp\nstring frame_id",
    "geometry_msgs/Point": "float64 x\nfloat64 y\nfloat64 z",
    "geometry_msgs/Vector3": "float64 x\nfloat64 y\nfloat64 z",
    "geometry_msgs/Quaternion": "float64 x 0\nfloat64 y 0\nfloat64 z 0\nfloat64 w 1",
    "geometry_msgs/Pose": "geometry_msgs/Point position\ngeometry_msgs/Quaternion orientation",
    "geometry_msgs/Transform": "geometry_msgs/Vector3 translation\ngeometry_msgs/Quaternion rotation",
    "geometry_msgs/Wrench": "geometry_msgs/Vector3 force\ngeometry_msgs/Vector3 torque",
    "geometry_msgs/TransformStamped": (
        "std_msgs/Header header\nstring child_frame_id\ngeometry_msgs/Transform transform"
    ),
}

_ROS_MESSAGES = {
    "geometry_msgs/msg/PoseStamped": (
        "std_msgs/Header header\ngeometry_msgs/Pose pose",
        ["std_msgs/Header", "builtin_interfaces/Time", "geometry_msgs/Pose",
         "geometry_msgs/Point", "geometry_msgs/Quaternion"],
    ),
    "geometry_msgs/msg/TransformStamped": (
        _ROS_TYPES["geometry_msgs/TransformStamped"],
        ["std_msgs/Header", "builtin_interfaces/Time", "geometry_msgs/Transform",
         "geometry_msgs/Vector3", "geometry_msgs/Quaternion"],
    ),
    "tf2_msgs/msg/TFMessage": (
        "geometry_msgs/TransformStamped[] transforms",
        ["geometry_msgs/TransformStamped", "std_msgs/Header", "builtin_interfaces/Time",
         "geometry_msgs/Transform", "geometry_msgs/Vector3", "geometry_msgs/Quaternion"],
    ),
    "sensor_msgs/msg/JointState": (
        "std_msgs/Header header\nstring[] name\nfloat64[] position\nfloat64[] velocity\n"
        "float64[] effort",
        ["std_msgs/Header", "builtin_interfaces/Time"],
    ),
    "geometry_msgs/msg/WrenchStamped": (
        "std_msgs/Header header\ngeometry_msgs/Wrench wrench",
        ["std_msgs/Header", "builtin_interfaces/Time", "geometry_msgs/Wrench",
         "geometry_msgs/Vector3"],
    ),
}


def ros2_msgdef(datatype: str) -> str:
    """The full ``ros2msg`` schema text of ``datatype`` with its dependencies."""
    main, deps = _ROS_MESSAGES[datatype]
    parts = [main]
    for dep in deps:
        parts.append(f"{SEPARATOR}\nMSG: {dep}\n{_ROS_TYPES[dep]}")
    return "\n".join(parts) + "\n"


# --- Foxglove protobuf ------------------------------------------------------------

_F = descriptor_pb2.FieldDescriptorProto
_PROTO_MESSAGES: dict[str, list[tuple[str, int, int, str | None, bool]]] = {
    # name -> [(field, number, type, type_name, repeated)]
    "Vector3": [("x", 1, _F.TYPE_DOUBLE, None, False), ("y", 2, _F.TYPE_DOUBLE, None, False),
                ("z", 3, _F.TYPE_DOUBLE, None, False)],
    "Quaternion": [("x", 1, _F.TYPE_DOUBLE, None, False), ("y", 2, _F.TYPE_DOUBLE, None, False),
                   ("z", 3, _F.TYPE_DOUBLE, None, False), ("w", 4, _F.TYPE_DOUBLE, None, False)],
    "Pose": [("position", 1, _F.TYPE_MESSAGE, ".foxglove.Vector3", False),
             ("orientation", 2, _F.TYPE_MESSAGE, ".foxglove.Quaternion", False)],
    "PoseInFrame": [("timestamp", 1, _F.TYPE_MESSAGE, ".google.protobuf.Timestamp", False),
                    ("frame_id", 2, _F.TYPE_STRING, None, False),
                    ("pose", 3, _F.TYPE_MESSAGE, ".foxglove.Pose", False)],
    "FrameTransform": [("timestamp", 1, _F.TYPE_MESSAGE, ".google.protobuf.Timestamp", False),
                       ("parent_frame_id", 2, _F.TYPE_STRING, None, False),
                       ("child_frame_id", 3, _F.TYPE_STRING, None, False),
                       ("translation", 4, _F.TYPE_MESSAGE, ".foxglove.Vector3", False),
                       ("rotation", 5, _F.TYPE_MESSAGE, ".foxglove.Quaternion", False)],
    "FrameTransforms": [("transforms", 1, _F.TYPE_MESSAGE, ".foxglove.FrameTransform", True)],
    "JointState": [("name", 1, _F.TYPE_STRING, None, False),
                   ("position", 2, _F.TYPE_DOUBLE, None, False),
                   ("velocity", 3, _F.TYPE_DOUBLE, None, False),
                   ("acceleration", 4, _F.TYPE_DOUBLE, None, False),
                   ("effort", 5, _F.TYPE_DOUBLE, None, False)],
    "JointStates": [("timestamp", 1, _F.TYPE_MESSAGE, ".google.protobuf.Timestamp", False),
                    ("joints", 2, _F.TYPE_MESSAGE, ".foxglove.JointState", True)],
}
_STRATGRAPH_PROTO = {
    "WrenchStamped": [("timestamp", 1, _F.TYPE_MESSAGE, ".google.protobuf.Timestamp", False),
                      ("frame_id", 2, _F.TYPE_STRING, None, False),
                      ("force", 3, _F.TYPE_MESSAGE, ".foxglove.Vector3", False),
                      ("torque", 4, _F.TYPE_MESSAGE, ".foxglove.Vector3", False)],
}


def _file_proto(name: str, package: str, messages: dict, deps: list[str]):
    fd = descriptor_pb2.FileDescriptorProto(name=name, package=package, syntax="proto3")
    fd.dependency.extend(deps)
    for msg_name, fields in messages.items():
        msg = fd.message_type.add(name=msg_name)
        for field, number, ftype, type_name, repeated in fields:
            f = msg.field.add(name=field, number=number, type=ftype,
                              label=_F.LABEL_REPEATED if repeated else _F.LABEL_OPTIONAL)
            if type_name:
                f.type_name = type_name
    return fd


@lru_cache(maxsize=1)
def _proto_pool() -> DescriptorPool:
    pool = DescriptorPool()
    ts = descriptor_pb2.FileDescriptorProto()
    timestamp_pb2.DESCRIPTOR.CopyToProto(ts)
    pool.Add(ts)
    pool.Add(_file_proto("foxglove/schemas.proto", "foxglove", _PROTO_MESSAGES,
                         ["google/protobuf/timestamp.proto"]))
    pool.Add(_file_proto("stratgraph/schemas.proto", "stratgraph", _STRATGRAPH_PROTO,
                         ["google/protobuf/timestamp.proto", "foxglove/schemas.proto"]))
    return pool


def protobuf_class(full_name: str) -> type:
    """The protobuf message class of ``foxglove.X`` or ``stratgraph.WrenchStamped``."""
    return GetMessageClass(_proto_pool().FindMessageTypeByName(full_name))


# --- Foxglove JSON Schema ---------------------------------------------------------

_NUM = {"type": "number"}
_TIME = {"type": "object", "properties": {"sec": {"type": "integer"}, "nsec": {"type": "integer"}}}
_VEC = {"type": "object", "properties": {"x": _NUM, "y": _NUM, "z": _NUM}}
_QUAT = {"type": "object", "properties": {"x": _NUM, "y": _NUM, "z": _NUM, "w": _NUM}}
_STR = {"type": "string"}
#: What an execution did (``stratgraph simulate``): JSON in any file, not a recorded quantity.
EVENT_SCHEMA = "stratgraph/Event"
_JSON_SCHEMAS = {
    "foxglove.PoseInFrame": {"timestamp": _TIME, "frame_id": _STR, "pose": {
        "type": "object", "properties": {"position": _VEC, "orientation": _QUAT}}},
    "foxglove.FrameTransform": {"timestamp": _TIME, "parent_frame_id": _STR,
                                "child_frame_id": _STR, "translation": _VEC, "rotation": _QUAT},
    "foxglove.JointStates": {"timestamp": _TIME, "joints": {"type": "array", "items": {
        "type": "object", "properties": {"name": _STR, "position": _NUM, "velocity": _NUM,
                                         "acceleration": _NUM, "effort": _NUM}}}},
    "stratgraph.WrenchStamped": {"timestamp": _TIME, "frame_id": _STR, "force": _VEC,
                                 "torque": _VEC},
    EVENT_SCHEMA: {"timestamp": _TIME, "kind": _STR, "node": _STR, "detail": _STR},
}


def json_schema(full_name: str) -> bytes:
    """The JSON Schema (as bytes) of a Foxglove (or stratgraph) message name."""
    schema = {"title": full_name, "type": "object", "properties": _JSON_SCHEMAS[full_name]}
    return json.dumps(schema, sort_keys=True).encode()
