"""A message's sender id read from its place in the encoding (messages/sender_location.py), as spy
does for messages too large to decode on arrival: the decoded id for every type that has such a
place, whatever the lengths of its arrays; no place for a type with a string or an array before it."""

from __future__ import annotations

import pytest

from pigeonlcm.messages.sender import sender_id
from pigeonlcm.messages.sender_location import peek_sender_id, sender_id_location
from pigeonlcm.messages.types import default_registry, filled_example

pytest.importorskip("pigeon_msgs")

TYPES = default_registry().types


@pytest.mark.parametrize("message_type", TYPES, ids=lambda message_type: message_type.short_name)
def test_the_peeked_sender_id_is_the_decoded_one(message_type):
    location = sender_id_location(message_type)
    for variant in range(3):  # arrays of variable length get 2, 3 and 4 entries
        try:
            message = filled_example(message_type.message_class, variant)
        except ValueError:
            pytest.skip(f"{message_type.name}: no example (an array without its count field)")
        data = message.encode()
        decoded = sender_id(message_type.decode_object(data))
        if location is None:
            assert peek_sender_id(message_type, data) is None
        else:
            assert decoded is not None and peek_sender_id(message_type, data) == decoded
    assert peek_sender_id(message_type, message_type.fingerprint) is None  # too short


def test_where_the_id_has_a_place_and_where_not():
    registry = default_registry()
    assert sender_id_location(registry.by_name("loop_timing_t")) == (16, ">i")  # after fingerprint and utime
    assert sender_id_location(registry.by_name("neighbour_state_t")) == (16, ">i")
    assert sender_id_location(registry.by_name("heartbeat_t")) is None  # its process name comes first
    assert sender_id_location(registry.by_name("ground_truth_t")) is None  # the plant's: no sender field
