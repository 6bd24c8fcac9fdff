"""Virtual CAN between processes: a loopback socketcand server hosting the simulated boards.

There is no ``vcan`` here, and python-can's ``virtual`` bus links only the buses of one
process; the car graph's rehearsal runs every car process as its own OS process. The car's
nodes open python-can's ``socketcand`` interface (``bus.interface: socketcand``, ``bus.host``
loopback, ``bus.port``); this module is the server side of that protocol (ASCII over TCP,
``rawmode``: ``< frame ID SEC.USEC DATA >`` from the server, ``< send ID DLC B0 B1 ... >``
from a client), bound to 127.0.0.1 only. Each channel (``can0``, ``can1``) is one bus: a
frame sent by a client reaches the other clients and the devices of its channel. The
devices here are the desk side's simulated damper board
(:class:`baja_sim.hardware.sim_board.SimBoard`) and a looping player of a recorded drive as
logger frames (:class:`LoopingLogger`), each on a :class:`HubBus`.

Faults (the soak bench's; :meth:`CanHub.fault`): ``busoff CHANNEL on|off`` (a bus-off error
frame to the clients, then every frame of the channel dropped until ``off``, when a
"restarted" error frame follows, as SocketCAN's ``restart-ms`` does); ``detach CHANNEL
on|off`` (the device unplugged: it neither sends nor receives); ``logger_silent on|off``;
``clock_step SECONDS`` (the logger's clock jumps). A client asks for them on a connection
that never opened a channel: ``< baja fault busoff can0 on >`` (answered ``< ok >``).
"""

from __future__ import annotations

import queue
import socket
import threading
import time
from collections.abc import Callable
from typing import Any

#: SocketCAN error classes (linux/can/error.h) as the car's drivers read them.
CAN_ERR_BUSOFF = 0x040
CAN_ERR_RESTARTED = 0x100
#: How long the server waits after a client's ``rawmode`` before sending it frames [s]: the
#: python-can client reads each handshake reply with one recv and compares it exactly.
HANDSHAKE_QUIET_S = 0.2
MAX_LINE_CHARS = 200
FAULTS = ("busoff", "detach", "logger_silent", "clock_step")


class HubError(Exception):
    pass


def frame_text(msg: Any, now_s: float) -> str:
    """A frame as the server sends it (rawmode)."""
    if msg.is_error_frame:
        return f"< error {msg.arbitration_id:08X} {now_s:.6f} >"
    ident = f"{msg.arbitration_id:08X}" if msg.is_extended_id else f"{msg.arbitration_id:03X}"
    return f"< frame {ident} {now_s:.6f} {bytes(msg.data).hex().upper()} >"


def parse_send(body: str) -> Any:
    """``send ID DLC B...`` (the inside of ``< ... >``) -> can.Message; HubError if malformed."""
    import can

    parts = body.split()
    if len(parts) < 3 or parts[0] != "send":
        raise HubError(f"not a send: {body[:60]!r}")
    try:
        ident = int(parts[1], 16)
        dlc = int(parts[2], 16)
        data = bytes(int(b, 16) for b in parts[3:])
    except ValueError:
        raise HubError(f"bad numbers in {body[:60]!r}") from None
    if dlc != len(data) or dlc > 8 or not 0 <= ident < (1 << 29) or any(b > 255 for b in data):
        raise HubError(f"bad frame {body[:60]!r}")
    return can.Message(arbitration_id=ident, data=data, is_extended_id=len(parts[1]) != 3, is_rx=True)


class HubBus:
    """A device's end of one hub channel, with the python-can calls the simulated boards use."""

    def __init__(self, hub: CanHub, channel: str) -> None:
        self.hub, self.channel = hub, channel
        self._q: queue.Queue[Any] = queue.Queue(maxsize=10_000)

    def _deliver(self, msg: Any) -> None:
        try:
            self._q.put_nowait(msg)
        except queue.Full:  # a device that stopped reading: drop, as a full CAN controller would
            pass

    def send(self, msg: Any, timeout: float | None = None) -> None:
        self.hub.from_device(self, msg)

    def recv(self, timeout: float | None = None) -> Any:
        try:
            if timeout is not None and timeout <= 0.0:
                return self._q.get_nowait()
            return self._q.get(timeout=timeout)
        except queue.Empty:
            return None

    def shutdown(self) -> None:
        self.hub.remove_device(self)


class _Client:
    def __init__(self, sock: socket.socket) -> None:
        self.sock = sock
        self.lock = threading.Lock()
        self.channel: str | None = None
        self.live = False  # rawmode done and quiet period over

    def write(self, text: str) -> bool:
        try:
            with self.lock:
                self.sock.sendall(text.encode("ascii"))
            return True
        except OSError:
            return False


class CanHub:
    """The server and its channels (see the module doc). ``port=0``: any free port (:attr:`port`)."""

    def __init__(self, host: str = "127.0.0.1", port: int = 0, clock: Callable[[], float] = time.time) -> None:
        if host not in ("127.0.0.1", "::1"):
            raise HubError(f"host {host!r}: the hub serves loopback only (127.0.0.1 or ::1)")
        self._clock = clock
        self._lock = threading.Lock()
        self._clients: list[_Client] = []
        self._devices: list[HubBus] = []
        self.busoff: set[str] = set()
        self.detached: set[str] = set()
        self.on_fault: Callable[[str, list[str]], None] | None = None
        #: Frames per channel: delivered, dropped (bus-off or detached) [1].
        self.stats: dict[str, dict[str, int]] = {}
        family = socket.AF_INET6 if ":" in host else socket.AF_INET
        self._server = socket.socket(family, socket.SOCK_STREAM)
        self._server.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        self._server.bind((host, port))
        self._server.listen(8)
        self.host, self.port = host, int(self._server.getsockname()[1])
        self._stop = threading.Event()
        self._threads = [threading.Thread(target=self._accept, name="can_hub_accept", daemon=True)]
        self._threads[0].start()

    # -- devices ---------------------------------------------------------------------------
    def bus(self, channel: str) -> HubBus:
        b = HubBus(self, channel)
        with self._lock:
            self._devices.append(b)
        return b

    def remove_device(self, bus: HubBus) -> None:
        with self._lock:
            if bus in self._devices:
                self._devices.remove(bus)

    def _count(self, channel: str, what: str) -> None:
        s = self.stats.setdefault(channel, {"delivered": 0, "dropped": 0})
        s[what] += 1

    def from_device(self, bus: HubBus, msg: Any) -> None:
        ch = bus.channel
        if ch in self.busoff or ch in self.detached:
            self._count(ch, "dropped")
            return
        self._count(ch, "delivered")
        text = frame_text(msg, self._clock())
        with self._lock:
            clients = [c for c in self._clients if c.live and c.channel == ch]
            others = [d for d in self._devices if d.channel == ch and d is not bus]
        for c in clients:
            c.write(text)
        for d in others:
            d._deliver(msg)

    def _from_client(self, client: _Client, msg: Any) -> None:
        ch = client.channel
        if ch is None:
            return
        if ch in self.busoff:
            self._count(ch, "dropped")
            return
        self._count(ch, "delivered")
        text = frame_text(msg, self._clock())
        with self._lock:
            clients = [c for c in self._clients if c.live and c.channel == ch and c is not client]
            devices = [d for d in self._devices if d.channel == ch and ch not in self.detached]
        for c in clients:
            c.write(text)
        for d in devices:
            d._deliver(msg)

    # -- faults ----------------------------------------------------------------------------
    def error_frame(self, channel: str, error_class: int) -> None:
        import can

        msg = can.Message(arbitration_id=error_class, is_error_frame=True, is_extended_id=True, data=b"\x00")
        text = frame_text(msg, self._clock())
        with self._lock:
            clients = [c for c in self._clients if c.live and c.channel == channel]
        for c in clients:
            c.write(text)

    def fault(self, words: list[str]) -> None:
        """Apply one fault command (see the module doc); HubError if malformed."""
        if not words or words[0] not in FAULTS:
            raise HubError(f"fault {words!r}: expected one of {list(FAULTS)}")
        kind = words[0]
        if kind in ("busoff", "detach"):
            if len(words) != 3 or words[2] not in ("on", "off"):
                raise HubError(f"fault {words!r}: expected '{kind} CHANNEL on|off'")
            target = self.busoff if kind == "busoff" else self.detached
            if words[2] == "on":
                target.add(words[1])  # no frame passes from here on; then the controller's error frame
                if kind == "busoff":
                    self.error_frame(words[1], CAN_ERR_BUSOFF)
            else:
                target.discard(words[1])
                if kind == "busoff":
                    self.error_frame(words[1], CAN_ERR_RESTARTED)
        elif self.on_fault is not None:
            self.on_fault(kind, words[1:])
        else:
            raise HubError(f"fault {kind}: no device handles it")

    # -- server ----------------------------------------------------------------------------
    def _accept(self) -> None:
        self._server.settimeout(0.2)
        while not self._stop.is_set():
            try:
                sock, _addr = self._server.accept()
            except TimeoutError:
                continue
            except OSError:
                break
            sock.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
            client = _Client(sock)
            t = threading.Thread(target=self._serve, args=(client,), name="can_hub_client", daemon=True)
            t.start()

    def _serve(self, client: _Client) -> None:
        with self._lock:
            self._clients.append(client)
        buf = ""
        try:
            client.write("< hi >")
            while not self._stop.is_set():
                try:
                    data = client.sock.recv(4096)
                except OSError:
                    break
                if not data:
                    break
                buf += data.decode("ascii", errors="replace")
                while True:
                    start = buf.find("<")
                    end = buf.find(">", start + 1)
                    if start < 0:
                        buf = ""
                        break
                    if end < 0:
                        if len(buf) - start > MAX_LINE_CHARS:
                            buf = ""
                        else:
                            buf = buf[start:]
                        break
                    body = buf[start + 1 : end].strip()
                    buf = buf[end + 1 :]
                    self._command(client, body)
        finally:
            with self._lock:
                if client in self._clients:
                    self._clients.remove(client)
            try:
                client.sock.close()
            except OSError:
                pass

    def _command(self, client: _Client, body: str) -> None:
        words = body.split()
        if not words:
            return
        if words[0] == "send":
            try:
                self._from_client(client, parse_send(body))
            except HubError:
                client.write("< error bad send >")
        elif words[0] == "open" and len(words) == 2 and client.channel is None:
            client.channel = words[1]
            client.write("< ok >")
        elif words[0] == "rawmode" and client.channel is not None:
            client.write("< ok >")
            threading.Timer(HANDSHAKE_QUIET_S, lambda: setattr(client, "live", True)).start()
        elif words[0] == "baja" and len(words) >= 2 and words[1] == "fault" and client.channel is None:
            try:
                self.fault(words[2:])
                client.write("< ok >")
            except HubError as exc:
                client.write(f"< error {str(exc)[:100]} >")
        else:
            client.write("< error unknown command >")

    def close(self) -> None:
        self._stop.set()
        try:
            self._server.close()
        except OSError:
            pass
        with self._lock:
            clients = list(self._clients)
        for c in clients:
            try:
                c.sock.shutdown(socket.SHUT_RDWR)
            except OSError:
                pass
        for t in self._threads:
            t.join(timeout=1.0)


def send_fault(port: int, words: list[str], host: str = "127.0.0.1", timeout_s: float = 5.0) -> None:
    """Ask the hub at ``host``:``port`` for one fault; HubError with its answer if refused."""
    with socket.create_connection((host, port), timeout=timeout_s) as s:
        f = s.makefile("rb")
        if f.read(6) != b"< hi >":
            raise HubError("the hub did not greet")
        s.sendall(f"< baja fault {' '.join(words)} >".encode("ascii"))
        answer = b""
        while not answer.endswith(b">"):
            c = f.read(1)
            if not c:
                break
            answer += c
        if answer.strip() != b"< ok >":
            raise HubError(f"fault {words}: {answer.decode('ascii', 'replace')}")
