"""A message's sender id read from its place in the encoding, without decoding the rest: spy's way
for messages too large to decode on arrival. The place is found once per type, by encoding an
example twice with only that field changed, and only when nothing but scalars come before it (a
string, an array or a struct may change its length)."""

from __future__ import annotations

import struct
from functools import cache
from typing import Optional, Tuple

from pigeonlcm.messages.sender import SENDER_FIELDS
from pigeonlcm.messages.types import MessageType, filled_example


def sender_id_location(message_type: MessageType) -> Optional[Tuple[int, str]]:
    """(byte offset, struct format) of the type's sender id (the first of SENDER_FIELDS that is an
    integer field) in its encoding, or None."""
    return _locate_sender_id(message_type.message_class)


def peek_sender_id(message_type: MessageType, data: bytes) -> Optional[int]:
    """The sender id read from the encoding; None for a type without a place for it, or bytes too
    short for it."""
    location = sender_id_location(message_type)
    if location is None or len(data) < location[0] + struct.calcsize(location[1]):
        return None
    return struct.unpack_from(location[1], data, location[0])[0]


# Markers for finding a sender id's bytes, widest first: an integer field too narrow for one
# refuses to encode it.
_SENDER_MARKERS = ((0x1122334455667788, ">q"), (0x12345678, ">i"), (0x1234, ">h"), (0x5A, ">b"))


@cache
def _locate_sender_id(message_class: type) -> Optional[Tuple[int, str]]:
    try:
        example = filled_example(message_class)
    except ValueError:
        return None
    slots = list(message_class.__slots__)
    name = next(
        (
            field
            for field in SENDER_FIELDS
            if field in slots
            and isinstance(getattr(example, field), int)
            and not isinstance(getattr(example, field), bool)
        ),
        None,
    )
    # Only scalars before it (a string, an array or a struct may change its length).
    if name is None or not all(
        isinstance(getattr(example, field), (int, float)) for field in slots[: slots.index(name)]
    ):
        return None
    setattr(example, name, 0)
    zero = example.encode()
    for marker, layout in _SENDER_MARKERS:
        setattr(example, name, marker)
        try:
            marked = example.encode()
        except (struct.error, OverflowError, ValueError):
            continue
        changed = [index for index, (a, b) in enumerate(zip(zero, marked)) if a != b]
        if len(marked) != len(zero) or len(changed) != struct.calcsize(layout):
            return None
        return changed[0], layout
    return None
