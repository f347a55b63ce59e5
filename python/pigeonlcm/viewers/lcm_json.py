"""LCM messages as JSON records with their JSON Schemas, as the MCAP export writes them and the
live bridge serves them (one conversion, so both show the same channels and schemas): every
message on its channel's topic with the schema of its type (messages/json_schema.py), log time
and publish time; what cannot be decoded as pigeonlcm.RawLcmMessage with a note; and after each
GROUND_TRUTH message the well-known Foxglove messages of that instant (foxglove_scene.py)."""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from typing import Any, Dict, List

from pigeonlcm.logs.events import decode_event
from pigeonlcm.messages.event_log import LogEvent
from pigeonlcm.messages.json_schema import JSON_SCHEMA_DIALECT, message_json_schema
from pigeonlcm.messages.types import MessageType, TypeRegistry, fingerprint_hex, json_compatible
from pigeonlcm.viewers.foxglove_scene import WELL_KNOWN_SCHEMAS, well_known_messages
from pigeonlcm.viewers.swarm_frames import SceneSettings, SwarmFrame, SwarmFrameBuilder

RAW_SCHEMA_NAME = "pigeonlcm.RawLcmMessage"
RAW_SCHEMA = {
    "$schema": JSON_SCHEMA_DIALECT,
    "title": RAW_SCHEMA_NAME,
    "description": "An LCM message the export could not decode, kept as its bytes",
    "type": "object",
    "properties": {
        "fingerprint": {"type": "string", "pattern": "^([0-9a-f]{2})*$", "description": "its first 8 bytes, hex"},
        "data": {"type": "string", "pattern": "^([0-9a-f]{2})*$", "description": "the whole message, hex"},
        "note": {"type": "string", "description": "why it is not decoded"},
    },
    "required": ["fingerprint", "data", "note"],
    "additionalProperties": False,
}


def _hex(value: Any) -> str:
    if isinstance(value, (bytes, bytearray)):
        return bytes(value).hex()
    raise TypeError(f"{type(value).__name__} is not JSON serialisable")


def encode_json(message: Any) -> bytes:
    """The message's JSON as json_compatible writes it; the C encoder does the work unless the
    message holds a non-finite number (then json_compatible spells it)."""
    try:
        text = json.dumps(message, allow_nan=False, separators=(",", ":"), default=_hex)
    except ValueError:
        text = json.dumps(json_compatible(message), allow_nan=False, separators=(",", ":"))
    return text.encode("utf-8")


MAX_TIME_NS = 2**64 - 1  # MCAP times are unsigned 64-bit nanoseconds


def _publish_time_ns(message: Dict[str, Any], log_time_ns: int) -> int:
    """The sender's utime (us since the epoch) in ns, else the log time (also for a utime that
    does not fit MCAP's unsigned 64-bit nanoseconds)."""
    utime = message.get("utime")
    if isinstance(utime, int) and not isinstance(utime, bool) and 0 < utime * 1000 <= MAX_TIME_NS:
        return utime * 1000
    return log_time_ns


def _sequence(message: Dict[str, Any], event_number: int) -> int:
    sequence = message.get("sequence")
    return sequence if isinstance(sequence, int) and not isinstance(sequence, bool) and sequence >= 0 else event_number


@dataclass
class JsonRecord:
    topic: str
    schema_name: str
    schema: Dict[str, Any]
    data: bytes  # the message's JSON
    log_time_ns: int
    publish_time_ns: int
    sequence: int = 0
    metadata: Dict[str, str] = field(default_factory=dict)


class LcmJsonConverter:
    """Feed it the LCM messages in order (convert); it returns the records to write or serve.
    unknown: the unknown fingerprints seen ({fingerprint: {count, channels}}); raw_messages: how
    many records were RawLcmMessage."""

    def __init__(self, registry: TypeRegistry, settings: SceneSettings) -> None:
        self.registry = registry
        self.settings = settings
        self.unknown: Dict[str, Dict[str, Any]] = {}
        self.raw_messages = 0
        self._schemas: Dict[str, Dict[str, Any]] = {}
        self._builder = SwarmFrameBuilder()

    def schema_of(self, message_type: MessageType) -> Dict[str, Any]:
        schema = self._schemas.get(message_type.name)
        if schema is None:
            schema = self._schemas[message_type.name] = message_json_schema(message_type)
        return schema

    def convert(self, event: LogEvent) -> List[JsonRecord]:
        decoded = decode_event(event, self.registry)
        log_time = event.timestamp * 1000
        if decoded.message is None:
            note = _raw_note(decoded, self.unknown)
            raw = {"fingerprint": fingerprint_hex(event.data), "data": bytes(event.data).hex(), "note": note}
            self.raw_messages += 1
            return [
                JsonRecord(
                    event.channel,
                    RAW_SCHEMA_NAME,
                    RAW_SCHEMA,
                    encode_json(raw),
                    log_time,
                    log_time,
                    event.event_number,
                    {"note": note},
                )
            ]
        assert decoded.message_type is not None
        message = decoded.message
        records = [
            JsonRecord(
                event.channel,
                decoded.message_type.name,
                self.schema_of(decoded.message_type),
                encode_json(message),
                log_time,
                _publish_time_ns(message, log_time),
                _sequence(message, event.event_number),
            )
        ]
        frame = self._builder.add(event.channel, message, log_time)
        if frame is not None:
            records.extend(self.well_known(frame))
        return records

    def well_known(self, frame: SwarmFrame) -> List[JsonRecord]:
        records = []
        for topic, message in well_known_messages(frame, self.settings):
            schema = WELL_KNOWN_SCHEMAS[topic]
            records.append(
                JsonRecord(
                    topic,
                    schema["title"],
                    {"$schema": JSON_SCHEMA_DIALECT, **schema},
                    encode_json(message),
                    frame.log_time_ns,
                    frame.log_time_ns,
                )
            )
        return records


def _raw_note(decoded, unknown: Dict[str, Dict[str, Any]]) -> str:
    if decoded.self_test:
        return "LCM's self-test packet (no message type)"
    if decoded.message_type is None:
        fingerprint = fingerprint_hex(decoded.event.data)
        entry = unknown.setdefault(fingerprint, {"count": 0, "channels": []})
        entry["count"] += 1
        if decoded.event.channel not in entry["channels"]:
            entry["channels"].append(decoded.event.channel)
        return f"unknown fingerprint {fingerprint}: no known type (add its lcm-gen package with --types)"
    return f"does not decode as {decoded.message_type.name}: {decoded.error}"
