"""Parameters of the live_view node (``/live_view`` in a parameter file)."""

from __future__ import annotations

from dataclasses import dataclass

from baja_control.live.channels import MAX_RATE_HZ, live_topics, parse_topic_rates
from baja_control.live.host import is_loopback_host
from baja_control.params import Params, param


@dataclass(frozen=True)
class LiveViewParams(Params):
    host: str = param(
        "127.0.0.1",
        unit="",
        source="assumption: loopback only, the pit connects through an SSH tunnel (docs/live_view.md); "
        "any other address is reachable from the car's network and logs a warning",
    )
    port: int = param(
        8765,
        unit="",
        lo=0,
        hi=65535,
        source="Foxglove's default WebSocket port (foxglove-sdk); 0 = any free port (tests)",
    )
    max_rate_hz: float = param(
        25.0,
        unit="Hz",
        lo=0.1,
        hi=MAX_RATE_HZ,
        source="assumption: a quarter of the 100 Hz sample rate (seed Ch. 4.4.1) is smooth "
        "on a plot and keeps the view's cost far below the controller's",
    )
    topic_rates: str = param(
        "",
        unit="",
        source="user choice: per-topic rates overriding max_rate_hz, 'topic=Hz,topic=Hz' "
        "(e.g. 'sim/truth_block=5'); 0 leaves a topic out",
    )
    include_clock: bool = param(False, unit="", source="assumption: /clock (sim time only) is not worth a channel")
    message_backlog: int = param(
        64,
        unit="1",
        lo=1,
        hi=4096,
        source="assumption: messages buffered per client before the oldest is dropped "
        "(2.5 s of one 25 Hz channel): a slow pit link loses samples, never memory",
    )

    max_clients: int = param(
        4,
        unit="1",
        lo=1,
        hi=64,
        source="assumption: the pit's laptops (one engineer, one driver coach, spares); each served "
        "client costs the car a copy of every forwarded message; also the TCP connections taken at "
        "once (further ones are closed at accept)",
    )
    handshake_timeout_s: float = param(
        5.0,
        unit="s",
        lo=0.1,
        hi=60.0,
        source="assumption: a WebSocket handshake over an SSH tunnel takes well under a second; a "
        "connection whose server has not answered by then is closed and frees its slot",
    )
    connection_buffer_bytes: int = param(
        262144,
        unit="B",
        lo=4096,
        hi=16777216,
        source="assumption: bytes buffered per direction of a connection in the TCP front (about 1 s "
        "of every channel at 25 Hz); a full buffer stops reading that side (backpressure), never "
        "grows",
    )
    refusal_log_period_s: float = param(
        10.0,
        unit="s",
        lo=0.1,
        hi=3600.0,
        source="assumption: at most one warning line per period about refused connections (each "
        "refusal is logged at DEBUG): a connection flood does not flood the log",
    )
    max_subscriptions_per_client: int = param(
        32,
        unit="1",
        lo=1,
        hi=1024,
        source="assumption: every channel of the mapping (14 with the default topics) with room for "
        "a namespaced second car; a client asking for more is refused",
    )
    control_rate_hz: float = param(
        5.0,
        unit="Hz",
        lo=0.1,
        hi=1000.0,
        source="assumption: subscribes per client per second on average; a person clicking channels "
        "in Foxglove makes a few a second, a loop thousands",
    )
    control_burst: int = param(
        32,
        unit="1",
        lo=1,
        hi=1024,
        source="assumption: subscribes a client may send at once (opening a layout subscribes every "
        "channel it shows in one go); beyond it control_rate_hz applies",
    )

    def validate(self) -> None:
        is_loopback_host(self.host, "host")
        parse_topic_rates(self.topic_rates, live_topics(self.include_clock))
