"""Per-channel traffic statistics of `pigeon-swarm spy` over a sliding window: per sender the
receive times and sizes, per channel the type by fingerprint, count, rate, bandwidth and age of
the last message. Times are arguments (seconds on a monotonic clock), so tests use synthetic ones."""

from __future__ import annotations

import math
import struct
from collections import Counter, deque
from typing import Any, Deque, Dict, Optional, Tuple

from pigeonlcm.messages.types import MessageDecodeError, MessageType, fingerprint_hex

DEFAULT_WINDOW_SECONDS = 2.0
# A message this old no longer gives a vehicle's position when a fresher source exists.
STALE_SECONDS = 1.0
# How many batches of waiting messages one poll handles at most before it lets the caller redraw.
MAX_MESSAGES_PER_POLL = 5000
# Messages up to this size are decoded on arrival for their sender id (a few microseconds); of the
# larger ones (ground truth, obstacles, loop timing: 1-24 kB) it is read from its place in the
# encoding when the type has a fixed one (messages/sender_location.py).
SENDER_DECODE_MAX_BYTES = 2048
MAX_SENDERS_PER_CHANNEL = 256
# A sender silent this long (or five windows, if longer) no longer counts in its channel's rate.
FORGET_SENDER_SECONDS = 10.0


def checked_window(window_seconds: float) -> float:
    if not (isinstance(window_seconds, (int, float)) and math.isfinite(window_seconds) and window_seconds > 0):
        raise ValueError(f"window_seconds: {window_seconds!r}: expected a positive finite number of seconds")
    return float(window_seconds)


def sender_stamp_seconds(message_type: Optional[MessageType], data: bytes) -> Optional[float]:
    """The sender's own time stamp of a message, in seconds: the int64 `utime` every pigeon_msgs
    type has as its first field, read without decoding the rest; None for other types."""
    if message_type is None or message_type.field_names[:1] != ("utime",) or len(data) < 16:
        return None
    if not isinstance(message_type.template.get("utime"), int):
        return None
    return struct.unpack_from(">q", data, 8)[0] * 1e-6


class MessageStream:
    """The receive times, sizes and sender stamps of one sender's messages on one channel: those
    within the window, plus at most the two newest older ones, so that a stream slower than the
    window (or one that went silent) still has a rate.

    Rate: with two or more messages in the window, (messages - 1) / (newest - oldest) over them;
    with fewer, the same over the two newest messages ever. The span is measured on the sender's
    stamps when every message used has one and they increase (a receiver starved for a moment
    handles the queued messages at once, and their receive times would make the rate look higher),
    on the receive times otherwise. It is lengthened by the silence since the newest message
    beyond one mean interval, so a stream that stops decays towards zero instead of keeping its
    old rate. Bandwidth: that rate times the mean size of the same messages."""

    def __init__(self, window_seconds: float) -> None:
        self.window_seconds = window_seconds
        self.last_time = -math.inf
        self._recent: Deque[Tuple[float, int, Optional[float]]] = deque()

    def add(self, receive_time: float, size: int, sender_stamp: Optional[float] = None) -> None:
        self.last_time = receive_time
        self._recent.append((receive_time, size, sender_stamp))
        self._expire(receive_time)

    def _expire(self, now: float) -> None:
        cutoff = now - self.window_seconds
        recent = self._recent
        while len(recent) > 2 and recent[2][0] < cutoff:
            recent.popleft()

    def rate_and_bandwidth(self, now: float) -> Optional[Tuple[float, float]]:
        """(messages per second, bytes per second); None before the second message."""
        self._expire(now)
        cutoff = now - self.window_seconds
        used = [entry for entry in self._recent if entry[0] >= cutoff]
        if len(used) < 2:
            used = list(self._recent)[-2:]
        if len(used) < 2:
            return None
        intervals = len(used) - 1
        stamps = [stamp for _, _, stamp in used]
        if None not in stamps and all(later > earlier for earlier, later in zip(stamps, stamps[1:])):
            span = stamps[-1] - stamps[0]
        else:
            span = used[-1][0] - used[0][0]
        span += max(0.0, (now - used[-1][0]) - span / intervals)
        if not span > 0:
            return None
        rate = intervals / span
        return rate, rate * sum(size for _, size, _ in used) / len(used)


class ChannelTraffic:
    """One channel's traffic: counts, the newest message (kept as bytes) and one MessageStream per
    sender. A channel that several senders share (NEIGHBOUR_STATE, HEARTBEAT) has the sum of their
    rates: estimating over the merged stream would be biased when each sender has sent only a few
    messages in the window (five 1 Hz heartbeats in phase over 2 s look like 8 Hz). Messages whose
    sender is not known share one stream. Bandwidth counts the LCM message bytes, without the
    channel name and the UDP/LCM framing."""

    def __init__(self, channel: str, window_seconds: float = DEFAULT_WINDOW_SECONDS) -> None:
        self.channel = channel
        self.window_seconds = checked_window(window_seconds)
        self.count = 0
        self.total_bytes = 0
        self.undecodable = 0
        self.first_time: Optional[float] = None
        self.last_time: Optional[float] = None
        self.last_data: bytes = b""
        self.last_type: Optional[MessageType] = None
        self.type_counts: Counter = Counter()  # type name (or "unknown:<fingerprint>") -> messages
        self.streams: Dict[Optional[int], MessageStream] = {}
        # with --key-dir, on NEIGHBOUR_STATE, OBSTACLES and COMMAND: messages by verdict
        # ("authentic", "unauthenticated", "bad tag"); empty otherwise
        self.authentication: Counter = Counter()

    def add(
        self, receive_time: float, data: bytes, message_type: Optional[MessageType], sender: Optional[int] = None
    ) -> None:
        self.count += 1
        self.total_bytes += len(data)
        if self.first_time is None:
            self.first_time = receive_time
        self.last_time = receive_time
        self.last_data = data
        self.last_type = message_type
        self.type_counts[message_type.name if message_type is not None else f"unknown:{fingerprint_hex(data)}"] += 1
        if sender is not None and sender not in self.streams and len(self.streams) >= MAX_SENDERS_PER_CHANNEL:
            sender = None
        stream = self.streams.get(sender)
        if stream is None:
            stream = self.streams[sender] = MessageStream(self.window_seconds)
        stream.add(receive_time, len(data), sender_stamp_seconds(message_type, data))

    def _forget_silent(self, now: float) -> None:
        limit = max(FORGET_SENDER_SECONDS, 5 * self.window_seconds)
        for sender in [key for key, stream in self.streams.items() if now - stream.last_time > limit]:
            del self.streams[sender]

    def rate_and_bandwidth(self, now: float) -> Tuple[Optional[float], Optional[float]]:
        """Messages and bytes per second, summed over the senders heard lately (None before any
        sender's second message; 0 once every sender has been silent for long)."""
        self._forget_silent(now)
        if self.count and not self.streams:
            return 0.0, 0.0
        estimates = [stream.rate_and_bandwidth(now) for stream in self.streams.values()]
        known = [estimate for estimate in estimates if estimate is not None]
        if not known:
            return None, None
        return sum(rate for rate, _ in known), sum(bandwidth for _, bandwidth in known)

    def rate_hz(self, now: float) -> Optional[float]:
        return self.rate_and_bandwidth(now)[0]

    def bandwidth_bytes_per_second(self, now: float) -> Optional[float]:
        return self.rate_and_bandwidth(now)[1]

    def age_seconds(self, now: float) -> Optional[float]:
        """Seconds since the newest message (None before the first)."""
        return None if self.last_time is None else max(0.0, now - self.last_time)

    @property
    def type_name(self) -> Optional[str]:
        return self.last_type.name if self.last_type is not None else None

    def decoded(self) -> Tuple[Optional[Dict[str, Any]], Optional[str]]:
        """The newest message as a plain dict, or (None, why not)."""
        if self.last_time is None:
            return None, "no message yet"
        if self.last_type is None:
            return None, f"unknown type (fingerprint {fingerprint_hex(self.last_data)})"
        try:
            return self.last_type.decode(self.last_data), None
        except MessageDecodeError as error:
            return None, f"undecodable: {error}"

    def as_dict(self, now: float) -> Dict[str, Any]:
        rate, bandwidth = self.rate_and_bandwidth(now)
        return {
            "channel": self.channel,
            "type": self.type_name,
            "fingerprint": fingerprint_hex(self.last_data),
            "types": dict(self.type_counts),
            "count": self.count,
            "bytes": self.total_bytes,
            "rate_hz": rate,
            "bandwidth_bps": bandwidth,
            "age_s": self.age_seconds(now),
            "senders": sorted(sender for sender in self.streams if sender is not None),
            "undecodable": self.undecodable,
            "authentication": dict(self.authentication) or None,
        }
