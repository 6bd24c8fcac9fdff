"""A minimal Foxglove WebSocket protocol client (``foxglove.websocket.v1`` / ``foxglove.sdk.v1``), stdlib only.

Enough of RFC 6455 (handshake, masked client frames, fragmented and control frames) and of the
Foxglove protocol (serverInfo, advertise, subscribe/unsubscribe, binary message data) to check
what the live_view node serves, from a test or a measurement script. Loopback use only.
"""

from __future__ import annotations

import base64
import hashlib
import json
import os
import select
import socket
import struct
import time
from dataclasses import dataclass
from typing import Any

#: What the client offers, in order: the original protocol name and the one foxglove-sdk 0.30
#: servers answer with (same JSON ops and binary message data); the server picks one.
SUBPROTOCOLS = ("foxglove.websocket.v1", "foxglove.sdk.v1")
_GUID = "258EAFA5-E914-47DA-95CA-C5AB0DC85B11"  # RFC 6455, section 1.3
_OP_CONT, _OP_TEXT, _OP_BINARY, _OP_CLOSE, _OP_PING, _OP_PONG = 0x0, 0x1, 0x2, 0x8, 0x9, 0xA
MESSAGE_DATA = 0x01  # the Foxglove server's binary opcode for a channel's message


@dataclass(frozen=True)
class MessageData:
    subscription_id: int
    log_time_ns: int
    payload: bytes


class FoxgloveClient:
    """One connection to a Foxglove WebSocket server (blocking socket with a timeout)."""

    def __init__(self, host: str, port: int, timeout_s: float = 10.0) -> None:
        self.sock = socket.create_connection((host, port), timeout=timeout_s)
        key = base64.b64encode(os.urandom(16)).decode()
        self.sock.sendall(
            (
                f"GET / HTTP/1.1\r\nHost: {host}:{port}\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n"
                f"Sec-WebSocket-Key: {key}\r\nSec-WebSocket-Version: 13\r\nSec-WebSocket-Protocol: "
                f"{', '.join(SUBPROTOCOLS)}\r\n\r\n"
            ).encode()
        )
        head = b""
        while b"\r\n\r\n" not in head:
            chunk = self.sock.recv(4096)
            if not chunk:
                raise ConnectionError(f"server closed during the handshake: {head!r}")
            head += chunk
        head, _, self._buf = head.partition(b"\r\n\r\n")
        lines = head.decode("latin-1").split("\r\n")
        if " 101 " not in lines[0] + " ":
            raise ConnectionError(f"handshake refused: {lines[0]}")
        headers = {k.strip().lower(): v.strip() for k, _, v in (line.partition(":") for line in lines[1:])}
        accept = base64.b64encode(hashlib.sha1((key + _GUID).encode()).digest()).decode()
        if headers.get("sec-websocket-accept") != accept:
            raise ConnectionError(f"bad Sec-WebSocket-Accept {headers.get('sec-websocket-accept')!r}")
        #: The subprotocol the server chose.
        self.subprotocol = headers.get("sec-websocket-protocol", "")
        if self.subprotocol not in SUBPROTOCOLS:
            raise ConnectionError(f"server chose subprotocol {self.subprotocol!r}; offered {SUBPROTOCOLS}")
        self.channels: dict[int, dict[str, Any]] = {}  # advertised channels by id
        self.server_info: dict[str, Any] | None = None

    # -- RFC 6455 frames ----------------------------------------------------------------------
    def _read(self, n: int) -> bytes:
        while len(self._buf) < n:
            chunk = self.sock.recv(max(65536, n - len(self._buf)))
            if not chunk:
                raise ConnectionError("server closed the connection")
            self._buf += chunk
        out, self._buf = self._buf[:n], self._buf[n:]
        return out

    def _frame(self) -> tuple[bool, int, bytes]:
        b0, b1 = self._read(2)
        n = b1 & 0x7F
        if n == 126:
            n = struct.unpack("!H", self._read(2))[0]
        elif n == 127:
            n = struct.unpack("!Q", self._read(8))[0]
        mask = self._read(4) if b1 & 0x80 else b""
        data = self._read(n)
        if mask:
            data = bytes(c ^ mask[i % 4] for i, c in enumerate(data))
        return bool(b0 & 0x80), b0 & 0x0F, data

    def _send(self, opcode: int, data: bytes) -> None:
        mask = os.urandom(4)
        n = len(data)
        head = bytes([0x80 | opcode])
        if n < 126:
            head += bytes([0x80 | n])
        elif n < 1 << 16:
            head += bytes([0x80 | 126]) + struct.pack("!H", n)
        else:
            head += bytes([0x80 | 127]) + struct.pack("!Q", n)
        self.sock.sendall(head + mask + bytes(c ^ mask[i % 4] for i, c in enumerate(data)))

    def recv(self) -> tuple[int, bytes]:
        """The next data message (opcode TEXT or BINARY, payload), answering pings on the way."""
        opcode, parts = None, []
        while True:
            fin, op, data = self._frame()
            if op == _OP_PING:
                self._send(_OP_PONG, data)
                continue
            if op == _OP_PONG:
                continue
            if op == _OP_CLOSE:
                raise ConnectionError(f"server sent close {data!r}")
            if op != _OP_CONT:
                opcode = op
            parts.append(data)
            if fin:
                return int(opcode or 0), b"".join(parts)

    # -- Foxglove protocol --------------------------------------------------------------------
    def send_json(self, obj: dict[str, Any]) -> None:
        self._send(_OP_TEXT, json.dumps(obj).encode())

    def subscribe(self, subscription_id: int, channel_id: int) -> None:
        self.send_json({"op": "subscribe", "subscriptions": [{"id": subscription_id, "channelId": channel_id}]})

    def unsubscribe(self, subscription_id: int) -> None:
        self.send_json({"op": "unsubscribe", "subscriptionIds": [subscription_id]})

    def poll(self) -> MessageData | dict[str, Any] | None:
        """One message: MessageData for binary message data, the JSON object for a text message
        (serverInfo and advertise are also kept in ``server_info`` / ``channels``)."""
        op, data = self.recv()
        if op == _OP_TEXT:
            obj: dict[str, Any] = json.loads(data)
            if obj.get("op") == "serverInfo":
                self.server_info = obj
            elif obj.get("op") == "advertise":
                for ch in obj["channels"]:
                    self.channels[int(ch["id"])] = ch
            elif obj.get("op") == "unadvertise":
                for cid in obj["channelIds"]:
                    self.channels.pop(int(cid), None)
            return obj
        if op == _OP_BINARY and data and data[0] == MESSAGE_DATA:
            sub, t = struct.unpack_from("<IQ", data, 1)
            return MessageData(sub, t, data[13:])
        return None

    def collect(self, seconds: float) -> list[MessageData]:
        """Every message data frame that arrives within ``seconds`` (other messages are handled as by poll)."""
        out: list[MessageData] = []
        deadline = time.monotonic() + seconds
        while (left := deadline - time.monotonic()) > 0:
            if not self._buf and not select.select([self.sock], [], [], min(left, 0.1))[0]:
                continue
            m = self.poll()  # a frame started: the rest follows at once (blocking, with the timeout)
            if isinstance(m, MessageData):
                out.append(m)
        return out

    def wait_channels(self, topics: set[str], timeout_s: float) -> dict[str, dict[str, Any]]:
        """Read until every topic of ``topics`` is advertised; {topic: channel}."""
        deadline = time.monotonic() + timeout_s
        while not topics <= {c["topic"] for c in self.channels.values()}:
            if time.monotonic() > deadline:
                raise TimeoutError(f"channels advertised: {sorted(c['topic'] for c in self.channels.values())}")
            self.poll()
        return {c["topic"]: c for c in self.channels.values()}

    def close(self) -> None:
        try:
            self._send(_OP_CLOSE, struct.pack("!H", 1000))
        except OSError:
            pass
        self.sock.close()
