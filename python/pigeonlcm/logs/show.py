"""`pigeon-swarm log show`: decoded messages as an aligned text table or as JSON lines."""

from __future__ import annotations

import json
from typing import Any, Dict, List, Optional, Sequence, TextIO

from pigeonlcm.logs.events import DecodedEvent
from pigeonlcm.messages.formatting import format_value
from pigeonlcm.messages.types import (
    LCM_SELF_TEST_LABEL,
    fingerprint_hex,
    json_compatible,
)


class MessageTable:
    """Writes decoded events as aligned text: a header whenever the type changes, one row per
    message with the log time, the channel and the chosen top-level fields. Columns are as wide as
    the header and the first row of each block (later rows widen them when needed)."""

    def __init__(
        self,
        stream: TextIO,
        origin_timestamp: Optional[int],
        fields: Optional[Sequence[str]] = None,
        max_items: int = 6,
    ) -> None:
        self._stream = stream
        self._origin = origin_timestamp
        self._fields = list(fields) if fields else None
        self._max_items = max_items
        self._current_type: Optional[str] = "\0"
        self._pending_header: Optional[List[str]] = None
        self._widths: List[int] = []

    def write(self, decoded: DecodedEvent) -> None:
        event = decoded.event
        if self._origin is None:
            self._origin = event.timestamp
        time_cell = f"{(event.timestamp - self._origin) / 1e6:.6f}"
        if decoded.message is None:
            why = decoded.error or (
                LCM_SELF_TEST_LABEL if decoded.self_test else f"unknown type, fingerprint {fingerprint_hex(event.data)}"
            )
            self._block(None, [])
            self._row([time_cell, event.channel, f"({len(event.data)} bytes: {why})"])
            return
        names = [name for name in decoded.message if self._fields is None or name in self._fields]
        self._block(decoded.type_name, names)
        self._row([time_cell, event.channel] + [format_value(decoded.message[name], self._max_items) for name in names])

    def _block(self, type_name: Optional[str], names: List[str]) -> None:
        if type_name == self._current_type:
            return
        self._current_type = type_name
        self._stream.write(f"# {type_name if type_name is not None else 'not decoded'}\n")
        self._pending_header = ["t_s", "channel"] + (names if type_name is not None else ["data"])
        self._widths = []

    def _row(self, cells: List[str]) -> None:
        if self._pending_header is not None:
            header, self._pending_header = self._pending_header, None
            self._widths = [max(len(name), len(cell)) for name, cell in zip(header, cells)]
            self._line(header)
        self._line(cells)

    def _line(self, cells: List[str]) -> None:
        parts = []
        for index, cell in enumerate(cells):
            if index < len(self._widths):
                self._widths[index] = max(self._widths[index], len(cell))
                cell = cell.ljust(self._widths[index])
            parts.append(cell)
        self._stream.write("  ".join(parts).rstrip() + "\n")


def event_as_json(decoded: DecodedEvent, origin_timestamp: int, fields: Optional[Sequence[str]] = None) -> str:
    event = decoded.event
    record: Dict[str, Any] = {
        "t_s": (event.timestamp - origin_timestamp) / 1e6,
        "timestamp_us": event.timestamp,
        "event_number": event.event_number,
        "channel": event.channel,
        "type": decoded.type_name,
    }
    if decoded.message is not None:
        message = decoded.message
        if fields:
            message = {name: value for name, value in message.items() if name in fields}
        record["message"] = json_compatible(message)
    else:
        record["fingerprint"] = fingerprint_hex(event.data)
        record["data_length"] = len(event.data)
        if decoded.self_test:
            record["note"] = LCM_SELF_TEST_LABEL
        if decoded.error is not None:
            record["error"] = decoded.error
    return json.dumps(record, allow_nan=False, ensure_ascii=False)
