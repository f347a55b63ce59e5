"""Who sent a message and its place in that sender's stream, read the same way by the flight
summary, spy and the log tools: from a decoded dict or an lcm-gen object."""

from __future__ import annotations

from typing import Any, Optional

# Field names that identify who sent a message and its place in that sender's stream, first found wins.
SENDER_FIELDS = ("sender_id", "vehicle_id", "source_id", "id")
SEQUENCE_FIELDS = ("sequence", "sequence_number")


def _field(message: Any, name: str) -> Any:
    return message.get(name) if isinstance(message, dict) else getattr(message, name, None)


def _first_integer(message: Any, names: tuple) -> Optional[int]:
    for name in names:
        value = _field(message, name)
        # An array field named like this (obstacle_list_t.id[64]) is no sender id; a boolean is no number.
        if isinstance(value, int) and not isinstance(value, bool):
            return value
    return None


def sender_id(message: Any) -> Optional[int]:
    """The sender id of a decoded message (first of SENDER_FIELDS holding an integer), else None."""
    return _first_integer(message, SENDER_FIELDS)


def sequence_number(message: Any) -> Optional[int]:
    """The sender's sequence number of a decoded message (first of SEQUENCE_FIELDS), else None."""
    return _first_integer(message, SEQUENCE_FIELDS)
