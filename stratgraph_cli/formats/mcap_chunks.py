"""The bound on what an MCAP file's chunks decompress to, checked before any is.

A chunk's data is compressed (zstd or lz4), and a few kilobytes can claim gigabytes: an
all-zero gigabyte compresses to 33 KB with zstd. :func:`check_chunks` reads every chunk
record without decompressing it and refuses the file when a chunk would decompress to
more than :data:`MAX_CHUNK_BYTES`, by the largest of what the chunk record, the zstd
frame header and the lz4 frame header say (an lz4 frame without a size: 255 times its
compressed length, lz4's largest ratio).
"""

from __future__ import annotations

import io
from pathlib import Path

import lz4.frame
import zstandard
from mcap.records import Chunk
from mcap.stream_reader import StreamReader

from stratgraph_cli.errors import InputError

#: Largest uncompressed chunk (bytes) of a recording; writers use about 1 MiB.
MAX_CHUNK_BYTES = 256 * 2**20
#: lz4's largest compression ratio (a frame that does not state its size).
LZ4_RATIO = 255


def uncompressed_size(chunk: Chunk) -> int:
    """The most bytes ``chunk`` can decompress to, by its record and its frame header."""
    size = int(chunk.uncompressed_size)
    if chunk.compression == "zstd":
        size = max(size, zstandard.frame_content_size(chunk.data))  # -1: not stated
    elif chunk.compression == "lz4":
        stated = lz4.frame.get_frame_info(chunk.data)["content_size"]  # 0: not stated
        size = max(size, stated if stated else LZ4_RATIO * len(chunk.data))
    return size


def check_chunks(path: Path, data: bytes) -> None:
    """InputError naming ``path`` when a chunk of the MCAP ``data`` would decompress to
    more than :data:`MAX_CHUNK_BYTES` (McapError and friends for a corrupt file)."""
    for record in StreamReader(io.BytesIO(data), emit_chunks=True).records:
        if isinstance(record, Chunk):
            size = uncompressed_size(record)
            if size > MAX_CHUNK_BYTES:
                raise InputError(f"{path}: a chunk decompresses to {size} bytes, over the limit of "
                                 f"{MAX_CHUNK_BYTES} bytes (MAX_CHUNK_BYTES)")
