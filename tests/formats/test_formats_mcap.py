"""MCAP reading and writing: every encoding round-trips, mapping rules, clear errors."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from mcap.writer import Writer as RawWriter
from mcap_ros2.writer import Writer as Ros2Writer

from stratgraph_cli.errors import InputError
from stratgraph_cli.formats.mcap_reader import read_recording
from stratgraph_cli.formats.subjects import default_subject, parse_mapping
from stratgraph_cli.formats.mcap_schemas import ros2_msgdef
from stratgraph_cli.formats.mcap_writer import ENCODINGS, McapWriter

DEMOS = Path(__file__).resolve().parents[2] / "examples" / "demos"
T0 = 1_700_000_000.0


def _write_sample(path: Path, encoding: str, n: int = 50) -> dict:
    """Poses (topics and transforms), joint states and wrenches with known values."""
    rng = np.random.default_rng(3)
    pos = rng.normal(size=(n, 3))
    quat = rng.normal(size=(n, 4))
    quat /= np.linalg.norm(quat, axis=1, keepdims=True)
    joints = rng.normal(size=(n, 2))
    force = rng.normal(size=(n, 3))
    with McapWriter(path, encoding) as w:
        for i in range(n):
            t = T0 + 0.01 * i
            w.write_pose("/bottle/pose", t, "world", pos[i], quat[i])
            w.write_transform("/tf", t, "world", "cup", pos[i] + 1.0, quat[i])
            w.write_joint_state("/G1/joint_states", t, ["a", "b"], joints[i])
            w.write_wrench("/F1/wrench", t, "F1", force[i], -force[i])
    return {"pos": pos, "quat": quat, "joints": joints, "force": force}


def _same_rotation(q1: np.ndarray, q2: np.ndarray) -> bool:
    return bool(np.allclose(np.abs(np.sum(q1 * q2, axis=1)), 1.0, atol=1e-9))


@pytest.mark.parametrize("encoding", ENCODINGS)
def test_every_encoding_reads_back_what_was_written(tmp_path: Path, encoding: str) -> None:
    path = tmp_path / f"x_{encoding}.mcap"
    truth = _write_sample(path, encoding)
    rec = read_recording(path)
    assert set(rec.subjects) == {"bottle", "cup", "G1", "F1"}
    bottle, cup = rec.tracks["bottle"].pose, rec.tracks["cup"].pose
    assert np.allclose(bottle.positions, truth["pos"])
    assert _same_rotation(bottle.quaternions, truth["quat"])
    assert np.allclose(cup.positions, truth["pos"] + 1.0)
    assert np.allclose(bottle.times, 0.01 * np.arange(50), atol=1e-6)
    js = rec.tracks["G1"].joints
    assert js.names == ("a", "b") and np.allclose(js.positions, truth["joints"])
    wr = rec.tracks["F1"].wrench
    assert np.allclose(wr.forces, truth["force"]) and np.allclose(wr.torques, -truth["force"])
    assert wr.frame == "F1"


def test_ros2_and_foxglove_encodings_read_back_equal(tmp_path: Path) -> None:
    recs = []
    for encoding in ENCODINGS:
        _write_sample(tmp_path / f"{encoding}.mcap", encoding)
        recs.append(read_recording(tmp_path / f"{encoding}.mcap"))
    first = recs[0]
    for other in recs[1:]:
        assert first.start_ns == other.start_ns
        for subject in first.subjects:
            a, b = first.tracks[subject], other.tracks[subject]
            for name in ("pose", "joints", "wrench"):
                sa, sb = getattr(a, name), getattr(b, name)
                assert (sa is None) == (sb is None)
                if sa is not None:
                    assert np.allclose(sa.times, sb.times)
            if a.pose is not None:
                assert np.allclose(a.pose.positions, b.pose.positions)
                assert _same_rotation(a.pose.quaternions, b.pose.quaternions)


def test_header_stamps_are_preferred_over_log_times(tmp_path: Path) -> None:
    path = tmp_path / "stamps.mcap"
    with open(path, "wb") as f:
        w = Ros2Writer(f)
        schema = w.register_msgdef("geometry_msgs/msg/PoseStamped", ros2_msgdef("geometry_msgs/msg/PoseStamped"))
        for i in range(5):
            msg = {"header": {"stamp": {"sec": 100, "nanosec": i * 100_000_000}, "frame_id": "world"},
                   "pose": {"position": {"x": float(i), "y": 0.0, "z": 0.0},
                            "orientation": {"x": 0.0, "y": 0.0, "z": 0.0, "w": 1.0}}}
            # logged late and irregularly: the header says when the pose was measured
            w.write_message("/H1/pose", schema, msg, log_time=(200 + i * i) * 1_000_000_000)
        w.finish()
    rec = read_recording(path)
    assert np.allclose(rec.tracks["H1"].pose.times, [0.0, 0.1, 0.2, 0.3, 0.4])
    assert rec.start_ns == 100 * 1_000_000_000


def test_default_subjects_come_from_topic_and_frame_names() -> None:
    assert default_subject("/H1/pose") == "H1"
    assert default_subject("/bottle/pose") == "bottle"
    assert default_subject("/robot/G1/joint_states") == "G1"
    assert default_subject("/tf") is None


def test_mapping_overrides_and_ignores_topics_and_frames(tmp_path: Path) -> None:
    path = tmp_path / "m.mcap"
    _write_sample(path, "ros2")
    rec = read_recording(path, {"/bottle/pose": "glass", "cup": "mug", "/F1/wrench": "-"})
    assert set(rec.subjects) == {"glass", "mug", "G1"}


def test_a_transform_whose_parent_is_tracked_is_composed_into_the_world(tmp_path: Path) -> None:
    path = tmp_path / "tf.mcap"
    s = np.sqrt(0.5)
    with McapWriter(path, "protobuf") as w:
        for i in range(10):
            t = T0 + 0.1 * i
            # the hand at x = i cm, turned 90° about z; the bottle 10 cm along the hand's x
            w.write_transform("/tf", t, "world", "H1", (0.01 * i, 0.0, 0.0), (0.0, 0.0, s, s))
            w.write_transform("/tf", t, "H1", "bottle", (0.1, 0.0, 0.0), (0.0, 0.0, 0.0, 1.0))
    rec = read_recording(path)
    expected = np.column_stack([0.01 * np.arange(10), np.full(10, 0.1), np.zeros(10)])
    assert np.allclose(rec.tracks["bottle"].pose.positions, expected, atol=1e-9)


def test_parse_mapping_reads_options_and_yaml(tmp_path: Path) -> None:
    f = tmp_path / "map.yaml"
    f.write_text('"/a/pose": bottle\nframe_x: "-"\n')
    assert parse_mapping(["/b=cup", "/a/pose=glass"], f) == {"/a/pose": "glass", "frame_x": "-", "/b": "cup"}
    with pytest.raises(InputError, match="TOPIC=OBJECT"):
        parse_mapping(["/a/pose"])
    with pytest.raises(InputError, match="not an object name"):
        parse_mapping(["/a=two words"])
    f.write_text("- just\n- a list\n")
    with pytest.raises(InputError, match="map.yaml: expected a YAML mapping"):
        parse_mapping([], f)


def test_truncated_and_corrupt_files_are_input_errors_naming_the_file(tmp_path: Path) -> None:
    good = tmp_path / "good.mcap"
    _write_sample(good, "ros2", n=200)
    data = good.read_bytes()
    cut = tmp_path / "cut.mcap"
    cut.write_bytes(data[: len(data) // 2])
    with pytest.raises(InputError, match=r"cut\.mcap: truncated or corrupt MCAP"):
        read_recording(cut)
    garbage = tmp_path / "garbage.mcap"
    garbage.write_bytes(data[:8] + bytes(range(256)) * 8)
    with pytest.raises(InputError, match=r"garbage\.mcap: (truncated or corrupt|cannot decode)"):
        read_recording(garbage)
    text = tmp_path / "text.mcap"
    text.write_text("hello")
    with pytest.raises(InputError, match=r"text\.mcap: not an MCAP file"):
        read_recording(text)
    with pytest.raises(InputError, match=r"missing\.mcap: no such file"):
        read_recording(tmp_path / "missing.mcap")


def test_unknown_schema_is_an_error_unless_the_topic_is_ignored(tmp_path: Path) -> None:
    raw = tmp_path / "raw.mcap"
    with open(raw, "wb") as f:
        w = RawWriter(f)
        w.start()
        sid = w.register_schema("sensor_msgs/msg/Image", "jsonschema", b"{}")
        cid = w.register_channel("/camera/image", "json", sid)
        w.add_message(cid, log_time=1, publish_time=1, data=b"{}")
        pid = w.register_schema("foxglove.PoseInFrame", "jsonschema", b"{}")
        pc = w.register_channel("/cup/pose", "json", pid)
        for i in range(3):
            w.add_message(pc, log_time=i + 1, publish_time=i + 1,
                          data=b'{"frame_id":"world","pose":{"position":{"x":1},"orientation":{"w":1}}}')
        w.finish()
    with pytest.raises(InputError, match=r"raw\.mcap: topic /camera/image has unsupported schema sensor_msgs/msg/Image"):
        read_recording(raw)
    rec = read_recording(raw, {"/camera/image": "-"})
    assert rec.subjects == ["cup"]
    assert np.allclose(rec.tracks["cup"].pose.positions[:, 0], 1.0)


def test_empty_topic_is_an_error(tmp_path: Path) -> None:
    path = tmp_path / "empty.mcap"
    with open(path, "wb") as f:
        w = RawWriter(f)
        w.start()
        sid = w.register_schema("foxglove.PoseInFrame", "jsonschema", b"{}")
        w.register_channel("/bottle/pose", "json", sid)
        w.finish()
    with pytest.raises(InputError, match=r"empty\.mcap: topic /bottle/pose has no messages"):
        read_recording(path)


def test_writer_is_atomic(tmp_path: Path) -> None:
    path = tmp_path / "keep.mcap"
    _write_sample(path, "protobuf", n=5)
    before = path.read_bytes()
    with pytest.raises(RuntimeError):
        with McapWriter(path, "protobuf") as w:
            w.write_pose("/x/pose", T0, "world", (0, 0, 0), (0, 0, 0, 1))
            raise RuntimeError("interrupted")
    assert path.read_bytes() == before
    assert [p.name for p in tmp_path.iterdir()] == ["keep.mcap"]
    with pytest.raises(ValueError, match="unknown MCAP encoding"):
        McapWriter(tmp_path / "y.mcap", "ros1")


@pytest.mark.parametrize("name", ["pour_in_1", "pour_in_2", "pour_in_3", "pour_in_4", "place_1"])
def test_shipped_demonstrations_have_four_tracked_objects_at_100_hz(name: str) -> None:
    rec = read_recording(DEMOS / f"{name}.mcap")
    assert {"bottle", "cup", "H1", "H2", "G1", "F1"} <= set(rec.subjects)
    for subject in ("bottle", "cup", "H1", "H2"):
        assert np.allclose(np.diff(rec.tracks[subject].pose.times), 0.01, atol=1e-6)
    assert (DEMOS / f"{name}.mcap").stat().st_size < 700_000


def test_transform_stamped_and_foxglove_frame_transforms_are_read(tmp_path: Path) -> None:
    ros = tmp_path / "ts.mcap"
    with open(ros, "wb") as f:
        w = Ros2Writer(f)
        schema = w.register_msgdef("geometry_msgs/msg/TransformStamped",
                                   ros2_msgdef("geometry_msgs/msg/TransformStamped"))
        for i in range(3):
            w.write_message("/mocap/cup", schema, {
                "header": {"stamp": {"sec": 5, "nanosec": i * 10_000_000}, "frame_id": "world"},
                "child_frame_id": "cup",
                "transform": {"translation": {"x": 0.1 * i, "y": 0.0, "z": 0.0},
                              "rotation": {"x": 0.0, "y": 0.0, "z": 0.0, "w": 1.0}}}, log_time=1)
        w.finish()
    rec = read_recording(ros)
    assert rec.subjects == ["cup"] and np.allclose(rec.tracks["cup"].pose.positions[:, 0], [0.0, 0.1, 0.2])
    fox = tmp_path / "ft.mcap"
    with open(fox, "wb") as f:
        w = RawWriter(f)
        w.start()
        sid = w.register_schema("foxglove.FrameTransforms", "jsonschema", b"{}")
        cid = w.register_channel("/tf", "json", sid)
        for i in range(3):
            body = ('{"transforms": [{"timestamp": {"sec": 7, "nsec": %d}, "parent_frame_id": "world", '
                    '"child_frame_id": "bottle", "translation": {"x": 0, "y": %g, "z": 0}, '
                    '"rotation": {"w": 1}}]}') % (i * 10_000_000, 0.5 * i)
            w.add_message(cid, log_time=1, publish_time=1, data=body.encode())
        w.finish()
    rec = read_recording(fox)
    assert np.allclose(rec.tracks["bottle"].pose.positions[:, 1], [0.0, 0.5, 1.0])
    assert np.allclose(rec.tracks["bottle"].pose.times, [0.0, 0.01, 0.02])


def test_a_message_that_does_not_decode_names_its_topic(tmp_path: Path) -> None:
    path = tmp_path / "bad_payload.mcap"
    with open(path, "wb") as f:
        w = RawWriter(f)
        w.start()
        sid = w.register_schema("foxglove.PoseInFrame", "jsonschema", b"{}")
        cid = w.register_channel("/bottle/pose", "json", sid)
        w.add_message(cid, log_time=1, publish_time=1, data=b"{not json")
        w.finish()
    with pytest.raises(InputError, match=r"bad_payload\.mcap: topic /bottle/pose: cannot decode a foxglove\.PoseInFrame message"):
        read_recording(path)


def _json_pose_file(path: Path, position: object, orientation: object = None) -> Path:
    import json
    with open(path, "wb") as f:
        w = RawWriter(f)
        w.start()
        sid = w.register_schema("foxglove.PoseInFrame", "jsonschema", b"{}")
        cid = w.register_channel("/bottle/pose", "json", sid)
        for i in range(3):
            message = {"timestamp": {"sec": i, "nsec": 0}, "frame_id": "world",
                       "pose": {"position": position,
                                "orientation": orientation or {"x": 0, "y": 0, "z": 0, "w": 1}}}
            w.add_message(cid, log_time=i, publish_time=i, data=json.dumps(message).encode())
        w.finish()
    return path


@pytest.mark.parametrize("position, message", [
    ("x", r"topic /bottle/pose: malformed foxglove\.PoseInFrame message"),
    ({"x": float("nan"), "y": 0, "z": 0}, r"/bottle/pose: a position that is not a finite number"),
    ({"x": "far", "y": 0, "z": 0}, r"topic /bottle/pose: malformed foxglove\.PoseInFrame message"),
])
def test_a_json_message_with_wrong_or_non_finite_values_is_an_input_error(tmp_path: Path, position, message) -> None:
    path = _json_pose_file(tmp_path / "odd.mcap", position)
    with pytest.raises(InputError, match=r"odd\.mcap: " + message):
        read_recording(path)


def test_pose_series_at_interpolates_holds_ends_and_single_samples() -> None:
    from scipy.spatial.transform import Rotation

    from stratgraph_cli.formats.recording import PoseSeries
    quats = Rotation.from_euler("z", [[0.0], [90.0]], degrees=True).as_quat()
    series = PoseSeries(np.array([0.0, 1.0]), np.array([[0.0, 0.0, 0.0], [1.0, 2.0, 0.0]]), quats, "/x")
    positions, rotations = series.at(np.array([-1.0, 0.5, 2.0]))
    assert np.allclose(positions, [[0, 0, 0], [0.5, 1.0, 0], [1, 2, 0]])
    assert np.allclose(rotations.as_euler("xyz", degrees=True)[:, 2], [0.0, 45.0, 90.0])
    single = PoseSeries(np.array([0.3]), np.array([[1.0, 2.0, 3.0]]), quats[1:], "/y")
    positions, rotations = single.at(np.array([0.0, 5.0]))
    assert np.allclose(positions, [[1, 2, 3]] * 2) and np.allclose(rotations.as_quat(), [quats[1]] * 2)


def test_a_quaternion_too_large_to_normalise_is_an_input_error(tmp_path: Path) -> None:
    path = _json_pose_file(tmp_path / "huge.mcap", {"x": 0, "y": 0, "z": 0},
                           {"x": 1e300, "y": 1e300, "z": 0, "w": 1})
    with pytest.raises(InputError, match=r"huge\.mcap: /bottle/pose: zero or invalid quaternion"):
        read_recording(path)


def test_a_corrupt_ros2_schema_prints_nothing_but_the_error(tmp_path: Path, capsys) -> None:
    path = tmp_path / "schema.mcap"
    with open(path, "wb") as f:
        w = RawWriter(f)
        w.start()
        msgdef = ros2_msgdef("geometry_msgs/msg/PoseStamped")
        cut = msgdef.index("=====") + 20
        broken = msgdef[:cut] + "H" + msgdef[cut + 1:]  # a separator line that is not one any more
        sid = w.register_schema("geometry_msgs/msg/PoseStamped", "ros2msg", broken.encode())
        cid = w.register_channel("/bottle/pose", "cdr", sid)
        w.add_message(cid, log_time=1, publish_time=1, data=b"\x00\x01\x00\x00")
        w.finish()
    with pytest.raises(InputError, match=r"schema\.mcap: "):
        read_recording(path)
    assert capsys.readouterr().err == ""


@pytest.mark.parametrize("compression", ["zstd", "lz4"])
def test_a_chunk_that_decompresses_past_the_limit_is_refused_before_it_is(tmp_path: Path, monkeypatch,
                                                                          compression: str) -> None:
    from mcap.writer import CompressionType

    from stratgraph_cli.formats import mcap_chunks

    monkeypatch.setattr(mcap_chunks, "MAX_CHUNK_BYTES", 2**20)  # 1 MiB here, 256 MiB in use
    path = tmp_path / "bomb.mcap"
    with open(path, "wb") as f:
        w = RawWriter(f, compression=getattr(CompressionType, compression.upper()), chunk_size=2**23)
        w.start()
        sid = w.register_schema("foxglove.PoseInFrame", "jsonschema", b"{}")
        cid = w.register_channel("/bottle/pose", "json", sid)
        w.add_message(cid, log_time=0, data=bytes(3 * 2**20), publish_time=0)  # 3 MiB of zeros
        w.finish()
    assert path.stat().st_size < 2**18  # a small file
    with pytest.raises(InputError, match=r"bomb\.mcap: a chunk decompresses to \d+ bytes, over the limit of 1048576"):
        read_recording(path)
