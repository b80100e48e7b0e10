"""Atomic writes: complete content or the old content, with ordinary permissions."""

from __future__ import annotations

import os
import stat

import pytest

from stratgraph_cli.errors import InputError
from stratgraph_cli.files import read_text, write_atomic


def test_a_new_file_gets_the_umask_permissions(tmp_path):
    old = os.umask(0o022)
    try:
        write_atomic(tmp_path / "out.txt", "hello")
    finally:
        os.umask(old)
    assert stat.S_IMODE((tmp_path / "out.txt").stat().st_mode) == 0o644
    assert (tmp_path / "out.txt").read_text() == "hello"


def test_replacing_a_file_keeps_its_permissions(tmp_path):
    target = tmp_path / "out.bin"
    target.write_bytes(b"old")
    target.chmod(0o600)
    write_atomic(target, b"new")
    assert target.read_bytes() == b"new"
    assert stat.S_IMODE(target.stat().st_mode) == 0o600


def test_a_failed_write_leaves_the_old_content_and_no_temporary_file(tmp_path, monkeypatch):
    target = tmp_path / "out.txt"
    target.write_text("old")

    def broken_fsync(fd):
        raise OSError("disk full")

    monkeypatch.setattr(os, "fsync", broken_fsync)
    with pytest.raises(OSError):
        write_atomic(target, "new")
    assert target.read_text() == "old"
    assert [p.name for p in tmp_path.iterdir()] == ["out.txt"]


def test_reading_a_missing_or_binary_file_is_an_input_error(tmp_path):
    with pytest.raises(InputError, match="no such file"):
        read_text(tmp_path / "missing.sg")
    (tmp_path / "bin.sg").write_bytes(b"\xff\xfe")
    with pytest.raises(InputError, match="not UTF-8"):
        read_text(tmp_path / "bin.sg")


@pytest.mark.parametrize("where", ["/proc/out.svg", "folder"])
def test_an_unwritable_path_is_a_one_line_input_error(tmp_path, where):
    target = tmp_path / where if where == "folder" else where
    if where == "folder":
        target.mkdir()
    with pytest.raises(InputError, match=r"cannot write: ") as caught:
        write_atomic(target, "data")
    assert str(target) in str(caught.value) and "\n" not in str(caught.value)


def test_missing_parent_folders_are_created(tmp_path):
    target = tmp_path / "a" / "b" / "out.txt"
    write_atomic(target, "data")
    assert target.read_text() == "data"


def test_reading_bytes_of_a_folder_or_missing_file_is_an_input_error(tmp_path):
    from stratgraph_cli.files import read_bytes
    with pytest.raises(InputError, match="is a directory"):
        read_bytes(tmp_path)
    with pytest.raises(InputError, match="no such file"):
        read_bytes(tmp_path / "missing.mcap")
    (tmp_path / "x.bin").write_bytes(b"\xff")
    assert read_bytes(tmp_path / "x.bin") == b"\xff"


def test_a_file_over_the_input_limit_is_refused_by_its_size_before_it_is_read(tmp_path, monkeypatch):
    from stratgraph_cli import files
    from stratgraph_cli.files import read_bytes
    big = tmp_path / "big.mcap"
    big.touch()
    os.truncate(big, files.MAX_INPUT_BYTES + 1)  # sparse: nothing is written
    opened = []
    monkeypatch.setattr(type(big), "open", lambda self, *a, **k: opened.append(self))
    with pytest.raises(InputError, match=r"big\.mcap: 1073741825 bytes, over the limit of 1073741824 bytes") as caught:
        read_bytes(big)
    assert "\n" not in str(caught.value) and not opened


@pytest.mark.skipif(not os.path.exists("/dev/zero"), reason="no /dev/zero")
def test_a_device_without_end_is_read_up_to_the_limit_only(tmp_path):
    # before, a link to /dev/zero named as a trajectory ended in a MemoryError traceback
    from stratgraph_cli.files import read_bytes, read_text
    zero = tmp_path / "zero.json"
    zero.symlink_to("/dev/zero")
    with pytest.raises(InputError, match=r"zero\.json: more than 4096 bytes, over the limit on an input file"):
        read_bytes(zero, limit=4096)
    with pytest.raises(InputError, match="more than 4096 bytes"):
        read_text(zero, limit=4096)
    (tmp_path / "small.txt").write_text("x" * 4096)
    assert read_text(tmp_path / "small.txt", limit=4096) == "x" * 4096  # the limit itself is allowed


# ---- YAML: one safe, bounded loader -------------------------------------------------
from stratgraph_cli import files  # noqa: E402
from stratgraph_cli.files import YamlError, compose_yaml, load_yaml, read_yaml  # noqa: E402


def billion_laughs(levels: int = 9) -> str:
    """A YAML alias chain: level k is a list of ten aliases of level k-1 (10**levels values)."""
    lines = ["l0: &l0 [lol, lol, lol, lol, lol, lol, lol, lol, lol, lol]"]
    for k in range(1, levels + 1):
        lines.append(f"l{k}: &l{k} [" + ", ".join([f"*l{k - 1}"] * 10) + "]")
    return "\n".join(lines) + "\n"


def test_plain_yaml_loads_to_plain_data_with_merge_keys():
    data = load_yaml("base: &b {x: 1}\nuse: {<<: *b, y: [1, 2.5, text, null, true]}\n")
    assert data == {"base": {"x": 1}, "use": {"x": 1, "y": [1, 2.5, "text", None, True]}}


def test_an_alias_chain_is_refused_naming_the_limit_and_never_printing_the_value():
    with pytest.raises(YamlError) as caught:
        load_yaml(billion_laughs(), "bomb.yaml")
    message = str(caught.value)
    assert message.startswith("bomb.yaml:") and f"more than {files.MAX_YAML_ALIAS_VALUES} values" in message
    assert "lol" not in message and "\n" not in message


def test_a_few_aliases_are_fine():
    assert load_yaml(billion_laughs(2))["l2"][9][9][9] == "lol"


@pytest.mark.parametrize("opener, closer", [("[", "]"), ("{a: ", "}"), ("- ", "")])
def test_nesting_deeper_than_the_limit_is_one_error_not_a_recursion_error(opener, closer):
    depth = 20_000
    text = opener * depth + "1" + closer * depth if opener != "- " else "".join(
        "  " * i + "-\n" for i in range(200)) + "  " * 200 + "1\n"
    with pytest.raises(YamlError, match=f"nested more than {files.MAX_YAML_DEPTH} levels"):
        load_yaml(text, "deep.yaml")


def test_nesting_at_the_limit_loads():
    depth = files.MAX_YAML_DEPTH
    assert load_yaml("[" * depth + "]" * depth) is not None


def test_a_document_over_the_size_limit_is_refused_before_parsing(monkeypatch):
    monkeypatch.setattr(files, "MAX_YAML_BYTES", 1000)
    with pytest.raises(YamlError, match="over the limit of 1000 bytes"):
        load_yaml("a: " + "x" * 2000)


def test_duplicate_keys_are_an_error_naming_line_and_key():
    with pytest.raises(YamlError, match=r"^s.yaml:3:1: duplicate key 'a'"):
        load_yaml("a: 1\nb: 2\na: 3\n", "s.yaml")
    assert compose_yaml("a: 1\na: 3\n", duplicate_keys=True) is not None


@pytest.mark.parametrize("text, cause", [
    ("a: &x [*x]\n", "contains it"),
    ("a: *nothing\n", "names no anchor"),
    ("a: 1\n---\nb: 2\n", "one YAML document"),
    ("a: !!python/object/apply:os.system [ls]\n", "not valid YAML"),
    ("n: " + "7" * 5000 + "\n", "cannot be read"),
    ("a: [1\n", "not valid YAML"),
])
def test_hostile_or_broken_yaml_is_one_line_error(text, cause):
    with pytest.raises(YamlError, match=cause) as caught:
        load_yaml(text, "h.yaml")
    assert "\n" not in str(caught.value) and len(str(caught.value)) < 200


def test_read_yaml_raises_the_error_type_it_is_given(tmp_path):
    from stratgraph_cli.errors import SceneError

    path = tmp_path / "s.yaml"
    path.write_text(billion_laughs())
    with pytest.raises(SceneError, match="limit on aliases"):
        read_yaml(path, SceneError)


# ---- symlinks, FIFOs and devices: followed or written in place, never replaced -----
import threading  # noqa: E402


def test_a_symlink_is_followed_the_link_stays_and_its_target_gets_the_content(tmp_path):
    real = tmp_path / "real.sg"
    real.write_text("old")
    real.chmod(0o640)
    link = tmp_path / "link.sg"
    link.symlink_to("real.sg")
    write_atomic(link, "new")
    assert link.is_symlink() and os.readlink(link) == "real.sg"
    assert real.read_text() == "new" and stat.S_IMODE(real.stat().st_mode) == 0o640
    assert sorted(p.name for p in tmp_path.iterdir()) == ["link.sg", "real.sg"]


def test_a_symlink_chain_into_another_folder_writes_the_last_target_there(tmp_path):
    (tmp_path / "data").mkdir()
    (tmp_path / "links").mkdir()
    real = tmp_path / "data" / "out.json"
    real.write_text("old")
    middle = tmp_path / "links" / "middle.json"
    middle.symlink_to(real)
    first = tmp_path / "first.json"
    first.symlink_to(middle)
    write_atomic(first, "new")
    assert first.is_symlink() and middle.is_symlink() and real.read_text() == "new"
    assert [p.name for p in (tmp_path / "data").iterdir()] == ["out.json"]  # the temporary file was beside it


def test_a_dangling_symlink_creates_its_target(tmp_path):
    link = tmp_path / "link.txt"
    link.symlink_to(tmp_path / "sub" / "made.txt")
    write_atomic(link, "data")
    assert link.is_symlink() and (tmp_path / "sub" / "made.txt").read_text() == "data"


def test_a_symlink_loop_is_a_one_line_input_error(tmp_path):
    (tmp_path / "a").symlink_to(tmp_path / "b")
    (tmp_path / "b").symlink_to(tmp_path / "a")
    with pytest.raises(InputError, match="cannot write: ") as caught:
        write_atomic(tmp_path / "a", "data")
    assert "\n" not in str(caught.value)


def test_a_fifo_is_written_into_and_stays_a_fifo(tmp_path):
    fifo = tmp_path / "out.json"
    os.mkfifo(fifo)
    received: list[bytes] = []
    reader = threading.Thread(target=lambda: received.append(fifo.read_bytes()), daemon=True)
    reader.start()
    write_atomic(fifo, "through the pipe\n")
    reader.join(timeout=10)
    assert received == [b"through the pipe\n"]
    assert stat.S_ISFIFO(fifo.lstat().st_mode)
    assert [p.name for p in tmp_path.iterdir()] == ["out.json"]


def test_a_symlink_to_a_character_device_writes_into_the_device(tmp_path):
    link = tmp_path / "null"
    link.symlink_to("/dev/null")
    write_atomic(link, "discarded")
    assert link.is_symlink() and stat.S_ISCHR(os.stat("/dev/null").st_mode)
    assert [p.name for p in tmp_path.iterdir()] == ["null"]
