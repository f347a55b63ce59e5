"""The model behind `pigeon-swarm spy`, independent of the terminal: Traffic, everything heard, fed
by the LCM listener (listener.py): per-channel statistics over a sliding window (channels.py) and
the swarm panel's state (swarm.py). Every method takes the time as an argument (seconds on a
monotonic clock), so the statistics are tested on synthetic timestamps; only `LcmListener` reads
the clock.

Messages are recognised and decoded by the registry of messages/types.py (the fingerprints of
pigeon_msgs). Those up to 2 kB (all but ground truth, obstacles and loop timing) are decoded on
arrival for their sender id, a few microseconds each; of the larger ones the sender id is read
from its place in the encoding (messages/sender_location.py) and only a channel's newest payload is
kept, as bytes, and decoded when the view or a snapshot asks for it."""

from __future__ import annotations

from typing import Any, Dict, List

from pigeonlcm.messages.sender import sender_id
from pigeonlcm.messages.sender_location import peek_sender_id
from pigeonlcm.messages.types import MessageDecodeError, TypeRegistry, is_lcm_self_test, json_compatible
from pigeonlcm.spy.channels import DEFAULT_WINDOW_SECONDS, SENDER_DECODE_MAX_BYTES, ChannelTraffic, checked_window
from pigeonlcm.spy.swarm import SwarmModel


class Traffic:
    """Everything spy has heard: the channels' statistics and the swarm's state."""

    def __init__(
        self, registry: TypeRegistry, window_seconds: float = DEFAULT_WINDOW_SECONDS, keys: Any = None
    ) -> None:
        self.registry = registry
        self.keys = keys  # the core's AuthenticationKeys (--key-dir): tags checked on the authenticated channels
        self.window_seconds = checked_window(window_seconds)
        self.channels: Dict[str, ChannelTraffic] = {}
        self.swarm = SwarmModel(registry)
        self.messages = 0
        self.self_tests = 0

    def observe(self, channel: str, data: bytes, receive_time: float) -> None:
        if is_lcm_self_test(channel, data):
            self.self_tests += 1
            return
        self.messages += 1
        message_type = self.registry.lookup(data)
        traffic = self.channels.get(channel)
        if traffic is None:
            traffic = self.channels[channel] = ChannelTraffic(channel, self.window_seconds)
        decoded = sender = None
        if message_type is not None and len(data) <= SENDER_DECODE_MAX_BYTES:
            try:
                decoded = message_type.decode_object(data)
            except MessageDecodeError:
                traffic.undecodable += 1
            else:
                sender = sender_id(decoded)
        elif message_type is not None:
            # Read where the type keeps it, so that a sender whose messages grow past the size
            # decoded on arrival (loop timing's histograms widen as a flight goes) stays one stream.
            sender = peek_sender_id(message_type, data)
        traffic.add(receive_time, data, message_type, sender)
        if self.keys is not None:
            from pigeonlcm import _core

            if _core.is_authenticated_channel(channel):
                traffic.authentication[_core.verify_message(self.keys, channel, bytes(data))] += 1
        self.swarm.observe(channel, receive_time, data, message_type, decoded)

    def sorted_channels(self) -> List[ChannelTraffic]:
        return [self.channels[name] for name in sorted(self.channels)]

    def total_rate_hz(self, now: float) -> float:
        return sum(traffic.rate_hz(now) or 0.0 for traffic in self.channels.values())

    def total_bandwidth_bytes_per_second(self, now: float) -> float:
        return sum(traffic.bandwidth_bytes_per_second(now) or 0.0 for traffic in self.channels.values())

    def snapshot(self, now: float, **extra: Any) -> Dict[str, Any]:
        """Everything as one JSON-compatible dict (the `--once --json` output; docs/spy.md)."""
        plant = self.swarm.plant(now)
        snapshot = dict(extra)
        snapshot.update(
            {
                "window_s": self.window_seconds,
                "messages": self.messages,
                "channels": [traffic.as_dict(now) for traffic in self.sorted_channels()],
                "vehicles": [status.as_dict() for status in self.swarm.vehicles(now)],
                "plant": plant.as_dict() if plant is not None else None,
            }
        )
        return json_compatible(snapshot)
