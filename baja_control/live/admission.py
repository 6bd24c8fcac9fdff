"""What a Foxglove client may ask of the live view on the car: the caps per client.

Every subscribe a client sends can make the live view create a ROS subscription (and every
unsubscribe destroy one), in the executor thread beside the controllers. A client looping
subscribe/unsubscribe would turn that into a CPU load on the car. :class:`Admission` decides,
in the server's thread and before anything reaches the executor, which requests are applied:

- at most ``max_clients`` clients are served at once (a client is served while it holds an
  admitted subscription; the others' subscribes are refused);
- at most ``max_subscriptions`` subscriptions per client;
- subscribes at most ``control_rate_hz`` per client on average, ``control_burst`` at once
  (a token bucket: a client opening the view subscribes every channel in one burst);
- an unsubscribe is always applied for a subscription that was admitted (it only lowers the
  load) and ignored for one that was refused.

Pure: the caller passes the time [s]; counters say what was refused and why.
"""

from __future__ import annotations

from dataclasses import dataclass, field


@dataclass
class _Client:
    tokens: float
    stamp_s: float
    channels: set[int] = field(default_factory=set)


@dataclass
class AdmissionCounters:
    """Requests refused since start, by reason."""

    clients: int = 0  # subscribes of a client beyond max_clients
    subscriptions: int = 0  # subscribes beyond max_subscriptions of the client
    rate: int = 0  # subscribes beyond the client's control message rate

    @property
    def total(self) -> int:
        return self.clients + self.subscriptions + self.rate


class Admission:
    """The caps (module doc); :meth:`subscribe` / :meth:`unsubscribe` say whether to apply."""

    def __init__(self, max_clients: int, max_subscriptions: int, control_rate_hz: float, control_burst: int) -> None:
        self.max_clients = int(max_clients)
        self.max_subscriptions = int(max_subscriptions)
        self.rate_hz = float(control_rate_hz)
        self.burst = float(control_burst)
        self._clients: dict[int, _Client] = {}
        self.refused = AdmissionCounters()

    @property
    def served(self) -> int:
        """Clients holding at least one admitted subscription."""
        return sum(1 for c in self._clients.values() if c.channels)

    def _client(self, client_id: int, now_s: float) -> _Client:
        c = self._clients.get(client_id)
        if c is None:
            self._forget_idle(now_s)
            c = self._clients[client_id] = _Client(self.burst, now_s)
        c.tokens = min(self.burst, c.tokens + max(0.0, now_s - c.stamp_s) * self.rate_hz)
        c.stamp_s = now_s
        return c

    def _forget_idle(self, now_s: float) -> None:
        """Drop clients with no subscription whose bucket has refilled (gone, or quiet long enough)."""
        full_s = self.burst / self.rate_hz if self.rate_hz > 0 else float("inf")
        for cid in [k for k, c in self._clients.items() if not c.channels and now_s - c.stamp_s >= full_s]:
            del self._clients[cid]

    def subscribe(self, client_id: int, channel_id: int, now_s: float) -> bool:
        """True: apply the client's subscribe to ``channel_id``; False: refused (counted)."""
        c = self._client(client_id, now_s)
        if channel_id in c.channels:
            return False  # already admitted: a repeated subscribe changes nothing
        if c.tokens < 1.0:
            self.refused.rate += 1
            return False
        c.tokens -= 1.0
        if not c.channels and self.served >= self.max_clients:
            self.refused.clients += 1
            return False
        if len(c.channels) >= self.max_subscriptions:
            self.refused.subscriptions += 1
            return False
        c.channels.add(channel_id)
        return True

    def unsubscribe(self, client_id: int, channel_id: int) -> bool:
        """True: apply (the subscription was admitted); False: it never was."""
        c = self._clients.get(client_id)
        if c is None or channel_id not in c.channels:
            return False
        c.channels.discard(channel_id)  # the bucket stays: unsubscribing does not refill it
        return True
