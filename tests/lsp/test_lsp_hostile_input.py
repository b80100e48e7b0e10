"""Hostile bytes on the server's stdin (docs/limits.md): a huge Content-Length stops it with one
line and exit 2, malformed messages cost one line each on stderr, and it keeps answering."""

from __future__ import annotations

import json
import subprocess

import pytest

from lsp_session import SERVER, WAIT
from stratgraph_cli.lsp.transport import MAX_MESSAGE_BYTES


def frame(body: bytes) -> bytes:
    return b"Content-Length: %d\r\n\r\n" % len(body) + body


def request(msg_id: int, method: str, params: dict | None = None) -> bytes:
    message = {"jsonrpc": "2.0", "id": msg_id, "method": method}
    if params is not None:
        message["params"] = params
    return frame(json.dumps(message).encode())


def responses(stdout: bytes) -> dict[int, dict]:
    """The responses (by id) among the framed messages the server wrote."""
    found, rest = {}, stdout
    while rest:
        head, _, rest = rest.partition(b"\r\n\r\n")
        size = int(next(line for line in head.split(b"\r\n") if line.startswith(b"Content-Length:")).split()[1])
        message, rest = json.loads(rest[:size]), rest[size:]
        if "id" in message and "method" not in message:
            found[message["id"]] = message
    return found


@pytest.mark.parametrize("size", [MAX_MESSAGE_BYTES + 1, 99_999_999_999])
def test_a_message_over_the_limit_stops_the_server_with_one_line(size):
    process = subprocess.Popen(SERVER, stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    try:
        process.stdin.write(b"Content-Length: %d\r\n\r\n{}" % size)
        process.stdin.flush()  # stdin stays open: the server must not wait for the body
        code = process.wait(timeout=WAIT)
        stderr = process.stderr.read().decode()
    finally:
        process.kill()
        process.wait()
    assert code == 2, stderr
    assert "Traceback" not in stderr
    assert stderr.strip().splitlines() == [
        f"stratgraph: error: language server: a message of {size} bytes (Content-Length) is over the limit of "
        f"{MAX_MESSAGE_BYTES} bytes (MAX_MESSAGE_BYTES); the server stops"]


def test_malformed_messages_cost_one_line_each_and_the_server_still_answers():
    hostile = [
        b'Content-Length: 5\r\n\r\n{"a":',  # not JSON
        frame(b"[]"),  # JSON, not an object
        frame(b"{}"),  # an object, not JSON-RPC
        frame(b"[" * 100_000),  # nested too deep for the decoder
        b"Content-Length: " + b"9" * 1_000_000 + b"\r\n\r\n",  # a header line of a megabyte
    ]
    stdin = b"".join(hostile) + request(1, "initialize", {"capabilities": {}}) + request(2, "shutdown") + \
        frame(b'{"jsonrpc": "2.0", "method": "exit"}')
    result = subprocess.run(SERVER, input=stdin, capture_output=True, timeout=WAIT)
    stderr = result.stderr.decode()
    assert "Traceback" not in stderr
    lines = stderr.strip().splitlines()
    assert 4 <= len(lines) <= 8, stderr
    assert all(line.startswith("stratgraph lsp: error: ") and len(line) < 250 for line in lines), stderr
    assert "JSONDecodeError" in lines[0]
    answered = responses(result.stdout)
    assert answered[1]["result"]["serverInfo"]["name"] == "stratgraph"
    assert "capabilities" in answered[1]["result"] and 2 in answered
    assert result.returncode == 0
