"""Reading and atomically writing files: nothing is lost if a write is interrupted."""

from __future__ import annotations

import json
import os
import stat
import sys
import tempfile
import typing
from pathlib import Path

from stratgraph_cli.collector import collector_paused
from stratgraph_cli.errors import InputError


class CannotWrite(InputError, OSError):
    """An output path that cannot be written: an input error (exit 2) and an OSError."""


def write_atomic(path: str | os.PathLike, data: str | bytes) -> None:
    """Write ``data`` to ``path`` via a temporary file in the same folder and a rename.

    Either the old content or the complete new content is on disk, never a part.
    A symlink is followed: its final target is replaced, the link stays. A path that
    is a device, FIFO or socket is written directly (never replaced by a file).
    Missing parent folders are created. A path that cannot be written raises
    :class:`CannotWrite` ("PATH: cannot write: cause").
    """
    target = Path(path)
    payload = data.encode("utf-8") if isinstance(data, str) else data
    try:
        final = Path(os.path.realpath(target))
        try:
            mode = final.stat().st_mode
        except FileNotFoundError:
            mode = None
        if mode is not None and not stat.S_ISREG(mode) and not stat.S_ISDIR(mode):
            _write_directly(final, payload)
            return
        final.parent.mkdir(parents=True, exist_ok=True)
        _write_via_temporary(final, payload)
    except OSError as exc:
        raise CannotWrite(f"{target}: cannot write: {exc.strerror or exc}") from None


def _write_directly(target: Path, payload: bytes) -> None:
    """Write ``payload`` into a device, FIFO or socket in place (no rename)."""
    with open(target, "wb") as handle:
        handle.write(payload)
        handle.flush()


def _write_via_temporary(target: Path, payload: bytes) -> None:
    """Write ``payload`` to a temporary file beside ``target`` and rename it over ``target``."""
    fd, tmp = tempfile.mkstemp(prefix=f".{target.name}.", suffix=".tmp", dir=target.parent)
    try:
        os.fchmod(fd, _mode_for(target))
        with os.fdopen(fd, "wb") as handle:
            handle.write(payload)
            handle.flush()
            os.fsync(handle.fileno())
        os.replace(tmp, target)
    except BaseException:
        try:
            os.unlink(tmp)
        except FileNotFoundError:
            pass
        raise


def _mode_for(target: Path) -> int:
    """The permission bits of the file being replaced, else 0o666 less the umask."""
    try:
        return target.stat().st_mode & 0o7777
    except FileNotFoundError:
        umask = os.umask(0)
        os.umask(umask)
        return 0o666 & ~umask


#: Most bytes any input file may have (a recording, a trajectory, a source): more is
#: refused before it is read — a regular file by its size, a device or pipe after this much.
MAX_INPUT_BYTES = 1024 * 1024 * 1024


def read_bytes(path: str | os.PathLike, limit: int = MAX_INPUT_BYTES) -> bytes:
    """Read a file's bytes, at most ``limit`` of them; raise :class:`InputError` with a
    one-line cause otherwise (a link to ``/dev/zero`` ends at the limit, not in a MemoryError)."""
    p = Path(path)
    try:
        info = p.stat()
        size = info.st_size if stat.S_ISREG(info.st_mode) else 0  # a device or pipe: by reading
        if size > limit:
            raise InputError(f"{p}: {size} bytes, over the limit of {limit} bytes on an input file")
        with p.open("rb") as handle:
            return read_stream(handle, str(p), limit)
    except FileNotFoundError:
        raise InputError(f"{p}: no such file") from None
    except IsADirectoryError:
        raise InputError(f"{p}: is a directory, expected a file") from None
    except OSError as exc:
        raise InputError(f"{p}: cannot read: {exc.strerror or exc}") from None


def standard_input() -> typing.BinaryIO:
    """Standard input as a binary stream; :class:`InputError` when the process has none
    (started with it closed, ``<&-``: Python then sets ``sys.stdin`` to None)."""
    if sys.stdin is None:
        raise InputError("<stdin>: no standard input (it is closed)")
    return sys.stdin.buffer


def read_stream(handle: typing.BinaryIO, name: str, limit: int = MAX_INPUT_BYTES) -> bytes:
    """The bytes of an open binary stream ``name`` (a file, a device, standard input), at
    most ``limit`` of them; :class:`InputError` when there are more."""
    data = handle.read(limit + 1)
    if len(data) > limit:
        raise InputError(f"{name}: more than {limit} bytes, over the limit on an input file")
    return data


def read_text(path: str | os.PathLike, limit: int = MAX_INPUT_BYTES) -> str:
    """Read a UTF-8 text file of at most ``limit`` bytes; raise :class:`InputError` with a
    one-line cause otherwise."""
    p = Path(path)
    raw = read_bytes(p, limit)
    try:
        return raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise InputError(f"{p}: not UTF-8 text (invalid byte at offset {exc.start})") from None


# ---- JSON ----------------------------------------------------------------------------
def parse_json(text: str) -> object:
    """``text`` parsed as JSON. Anything that is not JSON within the decoder's limits raises
    ValueError: a syntax error (``json.JSONDecodeError``), a number past Python's digit
    limit, or nesting past the recursion limit (``nested too deeply``)."""
    try:
        return json.loads(text)
    except RecursionError:
        raise ValueError("nested too deeply") from None


# ---- YAML ----------------------------------------------------------------------------
#: Limits of every YAML document stratgraph reads (scene, robot.yaml, object files, ...).
MAX_YAML_BYTES = 16 * 1024 * 1024
#: Collections (mappings and lists) nested inside each other.
MAX_YAML_DEPTH = 100
#: Values reached through aliases (``*name``), counted as if each alias were expanded:
#: a "billion laughs" chain is refused long before it is built or printed.
MAX_YAML_ALIAS_VALUES = 10_000


class YamlError(InputError):
    """A YAML document that is not valid, too large, or over a limit: ``WHERE:LINE:COL: cause``."""

    def __init__(self, where: str, line: int, col: int, cause: str) -> None:
        self.line, self.col, self.cause = line, col, cause
        super().__init__(f"{where}:{line}:{col}: {cause}")


def compose_yaml(text: str, where: str = "<string>", duplicate_keys: bool = False):
    """The node tree (``yaml.nodes``) of one YAML document, or None for an empty one.

    Safe and bounded: only the standard tags, at most :data:`MAX_YAML_BYTES` of text,
    :data:`MAX_YAML_DEPTH` nested collections and :data:`MAX_YAML_ALIAS_VALUES` values
    behind aliases; a duplicate key in a mapping is an error unless ``duplicate_keys``.
    Built from the event stream without recursion. Raises :class:`YamlError`.
    """
    import yaml

    size = len(text.encode("utf-8", errors="surrogatepass"))
    if size > MAX_YAML_BYTES:
        raise YamlError(where, 1, 1, f"YAML document of {size} bytes is over the limit of {MAX_YAML_BYTES} bytes")
    loader_type = getattr(yaml, "CSafeLoader", yaml.SafeLoader)
    try:
        with collector_paused():
            return _Composer(where, duplicate_keys).compose(yaml.parse(text, Loader=loader_type))
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        cause = " ".join(p for p in (exc.context, exc.problem) if p) or "invalid YAML"
        line, col = (mark.line + 1, mark.column + 1) if mark is not None else (1, 1)
        if "maximum nesting depth" in cause:  # libyaml's own depth limit, met while scanning ahead
            raise YamlError(where, line, col, _too_deep()) from None
        raise YamlError(where, line, col, f"not valid YAML ({cause})") from None
    except yaml.YAMLError as exc:
        raise YamlError(where, 1, 1, f"not valid YAML ({str(exc).splitlines()[0]})") from None


#: YAML 1.2 floats with an exponent (``1e-1``, ``5E2``, ``-3e+4``, ``.5e3``), which PyYAML's
#: YAML 1.1 resolver leaves as strings; a quoted ``'1e-1'`` stays a string.
YAML12_EXPONENT_FLOAT = r"^[-+]?(?:[0-9]+(?:\.[0-9]*)?|\.[0-9]+)[eE][-+]?[0-9]+$"
_RESOLVER = None


def _resolver_type():
    """PyYAML's safe resolver (standard tags only), also reading YAML 1.2 exponent floats."""
    global _RESOLVER
    if _RESOLVER is None:
        import re

        from yaml.resolver import Resolver

        class Yaml12FloatResolver(Resolver):
            """PyYAML's resolver, with :data:`YAML12_EXPONENT_FLOAT` as ``!!float`` too."""

        Yaml12FloatResolver.add_implicit_resolver("tag:yaml.org,2002:float", re.compile(YAML12_EXPONENT_FLOAT),
                                                  list("-+.0123456789"))
        _RESOLVER = Yaml12FloatResolver
    return _RESOLVER


def _too_deep() -> str:
    return f"YAML nested more than {MAX_YAML_DEPTH} levels deep (the limit on nesting)"


class _Composer:
    """Builds ``yaml.nodes`` from parser events with an explicit stack, checking the limits."""

    def __init__(self, where: str, duplicate_keys: bool) -> None:
        from yaml import events, nodes

        self.ev, self.nodes = events, nodes  # looked up once: a scene may hold 10^5 events
        self.where = where
        self.duplicate_keys = duplicate_keys
        self.resolver = _resolver_type()()
        self.anchors: dict = {}
        self.sizes: dict[int, int] = {}  # id(anchored node) -> values in it, aliases expanded
        self.values = 0  # values so far, aliases expanded
        self.alias_values = 0

    def fail(self, mark, cause: str):
        line, col = (mark.line + 1, mark.column + 1) if mark is not None else (1, 1)
        return YamlError(self.where, line, col, cause)

    def compose(self, events):
        ev = self.ev
        ends = (ev.SequenceEndEvent, ev.MappingEndEvent)
        opens = (ev.SequenceStartEvent, ev.MappingStartEvent)
        skipped = (ev.StreamStartEvent, ev.StreamEndEvent, ev.DocumentEndEvent)
        scalar_event, scalar_node, resolve = ev.ScalarEvent, self.nodes.ScalarNode, self.resolver.resolve
        root = None
        documents = 0
        stack: list = []  # (node, items, values before it if anchored) of the open collections
        for event in events:
            if type(event) is scalar_event and event.anchor is None:  # most events: inline
                tag = event.tag
                if tag is None or tag == "!":
                    tag = resolve(scalar_node, event.value, event.implicit)
                node = scalar_node(tag, event.value, event.start_mark, event.end_mark, style=event.style or None)
                self.values += 1
                if stack:
                    stack[-1][1].append(node)
                else:
                    root = node
                continue
            if isinstance(event, ev.DocumentStartEvent):
                documents += 1
                if documents > 1:
                    raise self.fail(event.start_mark, "expected one YAML document, found more")
                continue
            if isinstance(event, skipped):
                continue
            if isinstance(event, ends):
                node, items, before = stack.pop()
                node.end_mark = event.end_mark
                node.value = items if isinstance(event, ev.SequenceEndEvent) else self.pairs(node, items)
                if before is not None:
                    self.sizes[id(node)] = self.values - before
                self.attach(stack, node)
                root = node if not stack else root
                continue
            node = self.start(event, stack)
            if isinstance(event, opens):
                if len(stack) >= MAX_YAML_DEPTH:
                    raise self.fail(event.start_mark, _too_deep())
                stack.append((node, [], None if event.anchor is None else self.values - 1))
                continue
            self.attach(stack, node)
            root = node if not stack else root
        return root

    def start(self, event, stack):
        """The node an event opens (a scalar, an alias's target, or an empty collection)."""
        ev, nodes = self.ev, self.nodes
        MappingNode, ScalarNode, SequenceNode = nodes.MappingNode, nodes.ScalarNode, nodes.SequenceNode

        if isinstance(event, ev.AliasEvent):
            if event.anchor not in self.anchors:
                raise self.fail(event.start_mark, f"alias *{event.anchor} names no anchor before it")
            node = self.anchors[event.anchor]
            if id(node) not in self.sizes:
                raise self.fail(event.start_mark, f"alias *{event.anchor} refers to a value that contains it")
            self.values += self.sizes[id(node)]
            self.alias_values += self.sizes[id(node)]
            if self.alias_values > MAX_YAML_ALIAS_VALUES:
                raise self.fail(event.start_mark, f"YAML aliases expand to more than {MAX_YAML_ALIAS_VALUES} "
                                "values (the limit on aliases)")
            return node
        if isinstance(event, ev.ScalarEvent):
            tag = event.tag
            if tag is None or tag == "!":
                tag = self.resolver.resolve(ScalarNode, event.value, event.implicit)
            node = ScalarNode(tag, event.value, event.start_mark, event.end_mark, style=event.style or None)
            if event.anchor is not None:
                self.sizes[id(node)] = 1
        else:
            kind = SequenceNode if isinstance(event, ev.SequenceStartEvent) else MappingNode
            tag = event.tag
            if tag is None or tag == "!":
                tag = self.resolver.resolve(kind, None, event.implicit)
            node = kind(tag, [], event.start_mark, event.end_mark, flow_style=event.flow_style)
        self.values += 1
        if event.anchor is not None:
            self.anchors[event.anchor] = node
        return node

    def attach(self, stack, node) -> None:
        if stack:
            stack[-1][1].append(node)

    def pairs(self, mapping, items: list) -> list:
        """(key, value) pairs of a mapping's items; a repeated scalar key is an error."""
        ScalarNode = self.nodes.ScalarNode

        pairs = list(zip(items[0::2], items[1::2]))
        if not self.duplicate_keys:
            seen: set = set()
            for key, _value in pairs:
                if isinstance(key, ScalarNode):
                    if (key.tag, key.value) in seen:
                        raise self.fail(key.start_mark, f"duplicate key {_shown(key.value)} in a mapping")
                    seen.add((key.tag, key.value))
        return pairs


def _shown(text: str, limit: int = 40) -> str:
    """``text`` quoted, cut to ``limit`` characters (an error never prints a whole document)."""
    return repr(text if len(text) <= limit else text[:limit] + "...")


def load_yaml(text: str, where: str = "<string>") -> object:
    """The plain data (dicts, lists, scalars) of one YAML document; :class:`YamlError` otherwise.

    Composed by :func:`compose_yaml` (every limit, duplicate keys refused), then built
    with PyYAML's safe constructor.
    """
    import yaml

    root = compose_yaml(text, where)
    if root is None:
        return None
    try:
        with collector_paused():
            return yaml.constructor.SafeConstructor().construct_document(root)
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        line, col = (mark.line + 1, mark.column + 1) if mark is not None else (1, 1)
        raise YamlError(where, line, col, f"not valid YAML ({exc.problem or exc.context})") from None
    except (ValueError, TypeError, OverflowError) as exc:  # e.g. an integer of 5,000 digits
        raise YamlError(where, 1, 1, f"a value cannot be read ({str(exc).splitlines()[0][:80]})") from None


def read_yaml(path: str | os.PathLike, error: type[InputError] = InputError) -> object:
    """The document of a UTF-8 YAML file (:func:`load_yaml`); ``error`` naming file, line and cause otherwise."""
    try:
        return load_yaml(read_text(path, MAX_YAML_BYTES), str(path))
    except InputError as exc:
        if type(exc) is error:
            raise
        raise error(str(exc)) from None
