"""Framing on the grader-child socket: 4-byte length, 1-byte kind (J = JSON, B = bytes), payload.
"""
from __future__ import annotations

import json
import socket
import struct
import time


_FRAME = struct.Struct(">IB")
MAX_FRAME = 96 << 20


def send_frame(sock, kind, payload):
    sock.sendall(_FRAME.pack(len(payload), ord(kind)) + payload)


def send_json(sock, obj):
    send_frame(sock, "J", json.dumps(obj, allow_nan=False, separators=(",", ":")).encode("utf-8"))


def _recv_exact(sock, n, deadline):
    chunks, got = [], 0
    while got < n:
        remaining = None if deadline is None else deadline - time.monotonic()
        if remaining is not None and remaining <= 0:
            raise TimeoutError
        sock.settimeout(remaining)
        try:
            chunk = sock.recv(min(n - got, 1 << 20))
        except socket.timeout:
            raise TimeoutError from None
        except OSError as exc:
            raise EOFError(str(exc)) from None
        if not chunk:
            raise EOFError("connection closed")
        chunks.append(chunk)
        got += len(chunk)
    return b"".join(chunks)


def recv_frame(sock, deadline=None, max_bytes=MAX_FRAME):
    """Return ``(kind, payload)``; raises ``EOFError``, ``TimeoutError`` or ``ValueError`` (garbage)."""
    size, kind = _FRAME.unpack(_recv_exact(sock, _FRAME.size, deadline))
    if size > max_bytes or kind not in (ord("J"), ord("B")):
        raise ValueError("malformed frame")
    return chr(kind), _recv_exact(sock, size, deadline)


def recv_json(sock, deadline=None, max_bytes=MAX_FRAME):
    kind, payload = recv_frame(sock, deadline, max_bytes)
    if kind != "J":
        raise ValueError("expected a JSON frame")
    obj = json.loads(payload, parse_constant=lambda name: (_ for _ in ()).throw(ValueError(name)))
    if not isinstance(obj, dict):
        raise ValueError("expected a JSON object")
    return obj
