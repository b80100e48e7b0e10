"""Segmentation: nodes at the demonstrator's pauses and at force changes, parameters matter."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from stratgraph_cli.formats.mcap_reader import read_recording
from stratgraph_cli.formats.mcap_writer import McapWriter
from stratgraph_cli.learning.align import dtw_path, match_nodes
from stratgraph_cli.learning.segment import NodeSpan, Segmentation, SegmentationParams, segment, subject_activity
from stratgraph_cli.learning.signals import resample


@pytest.mark.parametrize("task", ["pour_in", "place_beside", "wipe_circle"])
@pytest.mark.parametrize("seed", [11, 12])
def test_nodes_are_found_where_the_generated_motions_end(tmp_path: Path, task_demos, kb, task: str, seed: int) -> None:
    data = task_demos.demonstration(task, seed, kb)
    path = tmp_path / "demo.mcap"
    task_demos.write(path, data, "ros2", "topics")
    seg = segment(resample(read_recording(path)))
    truth = data["nodes"]
    assert len(seg.nodes) == len(truth)
    for node, previous, end in zip(seg.nodes[1:-1], truth, truth[1:-1]):
        # a motion ends, then the pause (the node's interval) begins; a minimum-jerk motion
        # creeps below the still speed for its last tenth or so, so the pause may start a bit early
        assert end - 0.1 - 0.15 * (end - previous) < node.lo < end + 0.15
        assert node.hi > end and node.hi - node.lo > 0.2


def test_the_earlier_threshold_heuristic_stays_available_for_comparison(tmp_path: Path, task_demos, kb) -> None:
    data = task_demos.demonstration("pour_in", 3, kb)
    path = tmp_path / "demo.mcap"
    task_demos.write(path, data, "ros2", "topics")
    signals = resample(read_recording(path))
    assert len(segment(signals, SegmentationParams(method="threshold")).nodes) == len(data["nodes"])
    with pytest.raises(ValueError, match="unknown segmentation method"):
        segment(signals, SegmentationParams(method="dbn"))


def _still_then_move(path: Path, force_step_at: float | None = None) -> None:
    with McapWriter(path, "json") as w:
        for i in range(400):
            t = 0.01 * i
            # still 0-1 s, moves 1-2 s, still 2-2.1 s (a short pause), moves 2.1-3 s, still 3-4 s
            x = np.interp(t, [0, 1, 2, 2.1, 3, 4], [0, 0, 0.3, 0.3, 0.6, 0.6])
            w.write_pose("/bottle/pose", 1000 + t, "world", (x, 0.0, 0.0), (0, 0, 0, 1))
            f = -5.0 if force_step_at is None or t < force_step_at else -15.0
            w.write_wrench("/F1/wrench", 1000 + t, "F1", (0.0, 0.0, f))


def test_a_short_pause_is_a_node_only_if_min_pause_allows(tmp_path: Path) -> None:
    path = tmp_path / "m.mcap"
    _still_then_move(path)
    signals = resample(read_recording(path))
    default = segment(signals)
    assert len(default.nodes) == 2  # the 0.1 s pause is shorter than the 0.4 s minimum motion: merged away
    fine = segment(signals, SegmentationParams(min_pause=0.05, min_segment=0.05, smoothing=0.01, rate=100.0))
    assert len(fine.nodes) == 3
    assert 2.0 <= fine.nodes[1].time <= 2.2


def test_a_force_change_during_a_motion_is_a_contact_node(tmp_path: Path) -> None:
    path = tmp_path / "f.mcap"
    _still_then_move(path, force_step_at=2.6)
    seg = segment(resample(read_recording(path)))
    contact = [n for n in seg.nodes if "force change" in n.cause]
    assert len(contact) == 1 and abs(contact[0].time - 2.6) < 0.05
    assert len(segment(resample(read_recording(path)), SegmentationParams(force_jump=50.0)).nodes) == 2


def test_activity_is_zero_for_a_still_object_and_its_speed_when_moving(tmp_path: Path) -> None:
    path = tmp_path / "m.mcap"
    _still_then_move(path)
    act = subject_activity(resample(read_recording(path)), SegmentationParams())["bottle"]
    times = np.arange(len(act)) * 0.01
    assert np.all(act[(times > 0.1) & (times < 0.8)] < 1e-6)
    assert np.allclose(act[(times > 1.3) & (times < 1.7)], 0.3, atol=0.01)


def test_dtw_aligns_a_demonstration_with_an_extra_node(recordings) -> None:
    signals = [resample(recordings[n]) for n in ("pour_in_1", "pour_in_2", "pour_in_3")]
    segs = [segment(s) for s in signals]
    acts = [subject_activity(s, SegmentationParams()) for s in signals]
    original = list(segs[1].nodes)
    # a spurious node in the middle of a motion of the second demonstration
    mid = (original[2].hi + original[3].lo) / 2
    extra = Segmentation(segs[1].source, original[:3] + [NodeSpan(mid, mid, mid, "spurious")] + original[3:],
                         segs[1].times, segs[1].activity)
    matched, notes = match_nodes([segs[0], extra, segs[2]], acts)
    assert "DTW" in notes[0]
    assert [n.time for n in matched[1]] == [n.time for n in original]


def test_dtw_path_is_monotone_and_matches_shifted_sequences() -> None:
    a = np.array([[0.0], [0.0], [1.0], [2.0], [1.0], [0.0]])
    b = np.array([[0.0], [1.0], [2.0], [2.0], [1.0], [0.0], [0.0]])
    path = dtw_path(a, b)
    assert path[0] == (0, 0) and path[-1] == (len(a) - 1, len(b) - 1)
    assert all(i2 >= i1 and j2 >= j1 for (i1, j1), (i2, j2) in zip(path, path[1:]))
    assert (3, 2) in path or (3, 3) in path  # the peaks are matched


def _strokes(seg: Segmentation) -> list[str]:
    return [n.cause for n in seg.nodes if n.cause.startswith("stroke")]


@pytest.mark.parametrize("seed", [21, 22])
def test_a_free_hand_is_segmented_into_strokes_where_its_path_changes_character(tmp_path: Path, task_demos, kb,
                                                                                seed: int) -> None:
    """A circle is one stroke per motion; a line wiped back and forth stops to reverse: four
    strokes while wiping. Each stroke is a node where it reaches half its top speed and one
    where it falls below it; a subject that is not free gets no stroke nodes."""
    counts = {}
    for task in ("wipe_circle", "wipe_line"):
        path = tmp_path / f"{task}.mcap"
        task_demos.write(path, task_demos.demonstration(task, seed, kb), "ros2", "topics")
        signals = resample(read_recording(path))
        counts[task] = len(_strokes(segment(signals, free=("H1",))))
        assert _strokes(segment(signals)) == []
    # approach, wipe, retreat: 3 strokes of the circle; the line's wipe is 4 strokes
    assert counts == {"wipe_circle": 2 * 3, "wipe_line": 2 * (1 + 4 + 1)}
