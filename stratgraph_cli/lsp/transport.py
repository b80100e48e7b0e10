"""What the language server reads from its client, bounded (docs/limits.md): a message over
``MAX_MESSAGE_BYTES`` stops the server, and pygls' logs are one line each on stderr."""

from __future__ import annotations

import logging
import sys
from typing import BinaryIO

#: The largest message body read (the ``Content-Length`` of one message), as the file limit.
MAX_MESSAGE_BYTES = 16 * 1024 * 1024
#: The longest header line read; a longer line is read in pieces, none of which is a header.
MAX_HEADER_BYTES = 1024
#: The most characters of one log line.
MAX_LOG_CHARS = 200


class BoundedInput:
    """The client's stream as pygls reads it (``readline``, ``read``), with both bounded:
    a body over the limit is not read, and pygls sees the end of input."""

    def __init__(self, stream: BinaryIO) -> None:
        self.stream = stream
        self.refused: int | None = None  # the Content-Length refused, if one was

    def readline(self) -> bytes:
        return self.stream.readline(MAX_HEADER_BYTES)

    def read(self, size: int) -> bytes:
        if size > MAX_MESSAGE_BYTES:
            self.refused = size
            return b""
        return self.stream.read(size)


def refusal(size: int) -> str:
    """The one line saying why the server stopped at a message of ``size`` bytes."""
    return (f"language server: a message of {size} bytes (Content-Length) is over the limit of {MAX_MESSAGE_BYTES} "
            "bytes (MAX_MESSAGE_BYTES); the server stops")


class OneLineFormatter(logging.Formatter):
    """``stratgraph lsp: LEVEL: message[: cause]``: the first line of the message and the last
    line of its traceback (the exception), cut to ``MAX_LOG_CHARS``; never a whole traceback."""

    def format(self, record: logging.LogRecord) -> str:
        lines = [line for line in record.getMessage().splitlines() if line.strip()] or [""]
        text = lines[0] if len(lines) == 1 else f"{lines[0]}: {lines[-1].strip()}"  # pygls puts tracebacks in
        if record.exc_info and record.exc_info[1] is not None:
            exc = record.exc_info[1]
            cause = (str(exc).splitlines() or [""])[0]
            text += f": {type(exc).__name__}: {cause}" if cause else f": {type(exc).__name__}"
        if len(text) > MAX_LOG_CHARS:
            text = text[:MAX_LOG_CHARS - 1] + "…"
        return f"stratgraph lsp: {record.levelname.lower()}: {text}"


def quiet_logs(stream=None) -> None:
    """Send pygls' warnings and errors to stderr as one line each (no tracebacks)."""
    handler = logging.StreamHandler(stream or sys.stderr)
    handler.setFormatter(OneLineFormatter())
    logger = logging.getLogger("pygls")
    logger.handlers[:] = [handler]
    logger.setLevel(logging.WARNING)
    logger.propagate = False
