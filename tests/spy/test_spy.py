"""`pigeon-swarm spy`: the traffic statistics on synthetic timestamps (rate, bandwidth, age, several
senders, silence), decoding of every message type through the shared registry, the swarm panel's
model, the curses view driven headlessly (a fake screen, and the real program inside tmux), the
types jar for lcm-spy, and `spy --once --json` against a real `pigeon-swarm launch --vehicles 4`
inside a private network namespace (as root; otherwise those tests skip and say why)."""

from __future__ import annotations

import curses
import json
import math
import os
import pathlib
import random
import re
import shlex
import shutil
import signal
import subprocess
import sys
import threading
import time

import pytest

from pigeonlcm import cli
from pigeonlcm.cli import spy as spy_cli
from pigeonlcm.messages.sized import sized_message
from pigeonlcm.messages.types import default_registry, filled_example, message_to_dict
from pigeonlcm.spy.channels import SENDER_DECODE_MAX_BYTES, ChannelTraffic, MessageStream
from pigeonlcm.spy.listener import LcmListener, ListenError
from pigeonlcm.spy.model import Traffic
from pigeonlcm.spy.view import SpyView, channel_table

try:
    import pigeon_msgs
except ImportError:  # pragma: no cover - the build generates it
    pigeon_msgs = None

needs_messages = pytest.mark.skipif(pigeon_msgs is None, reason="pigeon_msgs (generated LCM types) is not built")


def registry():
    return default_registry()


def stream_times(rate_hz, start, end, jitter=0.0, seed=1):
    generator = random.Random(seed)
    count = int(round((end - start) * rate_hz))
    return [start + index / rate_hz + generator.uniform(-jitter, jitter) for index in range(count + 1)]


def channel_with(times, size=100, window=2.0, sender=None):
    traffic = ChannelTraffic("TEST", window)
    for receive_time in times:
        traffic.add(receive_time, bytes(size), None, sender)
    return traffic


# ------------------------------------------------------------------------------------------------
# Statistics on synthetic timestamps


def test_a_steady_stream_has_its_rate_bandwidth_and_age():
    times = stream_times(20.0, 100.0, 105.0)
    traffic = channel_with(times, size=142)
    now = times[-1] + 0.01
    assert traffic.rate_hz(now) == pytest.approx(20.0, rel=1e-9)
    assert traffic.bandwidth_bytes_per_second(now) == pytest.approx(20.0 * 142, rel=1e-9)
    assert traffic.age_seconds(now) == pytest.approx(0.01)
    assert traffic.count == len(times) and traffic.total_bytes == 142 * len(times)


@pytest.mark.parametrize("phase", [0.0, 0.3, 0.7, 0.99])
def test_a_1_hz_stream_reads_1_hz_whatever_the_phase_of_the_window(phase):
    times = stream_times(1.0, 10.0, 20.0)
    traffic = channel_with(times, window=2.0)
    assert traffic.rate_hz(times[-1] + phase) == pytest.approx(1.0, rel=1e-9)


def test_a_stream_slower_than_the_window_uses_its_two_newest_messages():
    times = stream_times(0.2, 0.0, 30.0)  # every 5 s, window 2 s
    traffic = channel_with(times, window=2.0)
    assert traffic.rate_hz(times[-1] + 1.0) == pytest.approx(0.2)


def test_a_jittery_250_hz_stream_is_within_one_percent():
    times = stream_times(250.0, 0.0, 3.0, jitter=0.002)
    traffic = channel_with(sorted(times))
    assert traffic.rate_hz(max(times)) == pytest.approx(250.0, rel=0.01)


def test_the_window_follows_a_change_of_rate():
    slow = stream_times(10.0, 0.0, 5.0)
    fast = [slow[-1] + (index + 1) / 40.0 for index in range(120)]  # 3 s at 40 Hz
    traffic = channel_with(slow + fast, window=2.0)
    assert traffic.rate_hz(fast[-1]) == pytest.approx(40.0, rel=1e-9)
    early = channel_with(slow + fast[:20], window=2.0)  # 0.5 s into the fast part: a mixture
    assert 10.0 < early.rate_hz(fast[19]) < 40.0


def test_a_channel_that_stops_decays_then_reads_zero():
    times = stream_times(20.0, 0.0, 4.0)
    traffic = channel_with(times)
    last = times[-1]
    assert traffic.rate_hz(last + 0.05) == pytest.approx(20.0)  # one period of silence is normal
    assert traffic.rate_hz(last + 1.0) < 20.0
    assert traffic.rate_hz(last + 3.0) == pytest.approx(1 / 3.0)  # 1 / silence once the window is empty
    assert traffic.rate_hz(last + 11.0) == 0.0  # its sender forgotten after 10 s
    assert traffic.bandwidth_bytes_per_second(last + 11.0) == 0.0
    assert traffic.age_seconds(last + 11.0) == pytest.approx(11.0)


def test_one_message_has_an_age_but_no_rate_yet():
    traffic = channel_with([5.0])
    assert traffic.rate_hz(5.5) is None and traffic.bandwidth_bytes_per_second(5.5) is None
    assert traffic.age_seconds(5.5) == pytest.approx(0.5)
    assert ChannelTraffic("EMPTY").age_seconds(1.0) is None


def test_senders_sharing_a_channel_add_their_rates():
    """Five 1 Hz senders almost in phase: 5 Hz. Over the merged stream the estimate would be
    (10 - 1) / 1.04 s = 8.7 Hz in a 2 s window."""
    traffic = ChannelTraffic("HEARTBEAT", 2.0)
    events = sorted((second + sender * 0.01, sender) for second in range(20) for sender in range(-1, 4))
    for receive_time, sender in events:
        traffic.add(float(receive_time), bytes(75), None, sender)
    for now in (events[-1][0] + 0.01, events[-1][0] + 0.5):
        assert traffic.rate_hz(now) == pytest.approx(5.0, rel=1e-9)
        assert traffic.bandwidth_bytes_per_second(now) == pytest.approx(5.0 * 75, rel=1e-9)
    assert traffic.as_dict(now)["senders"] == [-1, 0, 1, 2, 3]
    merged = MessageStream(2.0)
    for receive_time, _ in events:
        merged.add(float(receive_time), 75)
    assert merged.rate_and_bandwidth(events[-1][0] + 0.01)[0] == pytest.approx(9 / 1.04)


@needs_messages
def test_a_starved_receiver_measures_the_senders_rate_from_their_stamps():
    """A 1 Hz sender heard by a receiver that stalled for 2.5 s: three messages handled at once,
    then one a second. On the receive times alone the 8 messages span 4.5 s (1.56 Hz); their own
    stamps span 7 s (1.0 Hz). A message without a stamp (an unknown type) falls back to the receive times."""
    message = filled_example(pigeon_msgs.loop_timing_t)
    loop_timing = default_registry().lookup(message.encode())
    stamped, unstamped = ChannelTraffic("LOOP_TIMING_1", 8.0), ChannelTraffic("LOOP_TIMING_1", 8.0)
    for index in range(8):
        receive_time = 2.5 + 0.001 * index if index < 3 else float(index)
        message.utime = 1_700_000_000_000_000 + index * 1_000_000
        data = message.encode()
        stamped.add(receive_time, data, loop_timing, 1)
        unstamped.add(receive_time, data, None, 1)
    assert stamped.rate_hz(7.01) == pytest.approx(1.0, rel=1e-3)
    assert unstamped.rate_hz(7.01) == pytest.approx(7 / 4.5, rel=1e-3)


@needs_messages
def test_a_sender_whose_messages_grow_past_the_decoded_size_stays_one_stream():
    """Vehicle 2's LOOP_TIMING at 1 Hz: 900 bytes, then 4.5 kB once a late wake-up widened its
    histograms (a loaded test run). Its id is read from the encoding, so it is one sender at 1 Hz;
    split into a decoded and an undecoded stream it read 1.3-1.7 Hz."""
    traffic = Traffic(registry(), 9.0)
    message = filled_example(pigeon_msgs.loop_timing_t)
    message.sender_id = 2
    for index in range(8):
        if index == 3:  # the histograms widen
            for statistics in message.loops:
                statistics.wake_latency_bin_count = 500
                statistics.wake_latency_bins = [1] * 500
        message.utime = 1_700_000_000_000_000 + index * 1_000_000
        data = message.encode()
        assert (len(data) > SENDER_DECODE_MAX_BYTES) == (index >= 3)
        traffic.observe("LOOP_TIMING_2", data, float(index))
    entry = traffic.channels["LOOP_TIMING_2"].as_dict(7.01)
    assert entry["senders"] == [2] and entry["rate_hz"] == pytest.approx(1.0, rel=1e-3)


@pytest.mark.parametrize("window", [0.0, -1.0, math.inf, math.nan])
def test_a_bad_window_is_refused(window):
    with pytest.raises(ValueError, match="window_seconds"):
        ChannelTraffic("X", window)


# ------------------------------------------------------------------------------------------------
# Decoding through the shared registry


@needs_messages
def test_every_message_type_is_recognised_and_decoded():
    traffic = Traffic(registry())
    examples = {}
    for index, message_type in enumerate(registry().types):
        data = filled_example(message_type.message_class).encode()
        channel = message_type.short_name.upper()
        traffic.observe(channel, data, 10.0 + index * 0.01)
        examples[channel] = (message_type, data)
    assert len(examples) == len(registry().types) >= 10
    for channel, (message_type, data) in examples.items():
        statistics = traffic.channels[channel]
        assert statistics.type_name == message_type.name
        decoded, problem = statistics.decoded()
        assert problem is None
        assert decoded == message_to_dict(message_type.decode_object(data)) == message_type.decode(data)
    json.dumps(traffic.snapshot(11.0), allow_nan=False)


@needs_messages
def test_unknown_undecodable_and_self_test_messages():
    traffic = Traffic(registry())
    traffic.observe("LCM_SELF_TEST", b"lcm self test" + bytes(3), 1.0)
    traffic.observe("FOREIGN", bytes.fromhex("0123456789abcdef") + bytes(20), 1.0)
    fingerprint = registry().by_name("neighbour_state_t").fingerprint
    traffic.observe("SHORT", fingerprint + bytes(4), 1.1)
    assert "LCM_SELF_TEST" not in traffic.channels and traffic.self_tests == 1
    foreign = traffic.channels["FOREIGN"].as_dict(2.0)
    assert foreign["type"] is None and foreign["fingerprint"] == "0123456789abcdef"
    assert traffic.channels["FOREIGN"].decoded() == (None, "unknown type (fingerprint 0123456789abcdef)")
    short = traffic.channels["SHORT"]
    assert short.undecodable == 1 and short.decoded()[1].startswith("undecodable")
    assert traffic.messages == 2


def _vehicle_messages(vehicle_count=3, flight_time=4.0):
    truth = sized_message(pigeon_msgs.ground_truth_t, vehicle_count=vehicle_count)
    truth.flight_time = flight_time
    truth.flight_state = pigeon_msgs.sensor_sample_t.FLIGHT_FLYING
    for vehicle in range(vehicle_count):
        truth.position[vehicle] = [float(vehicle) * 2.0, -1.0, 2.0]
    states, telemetry, timing = [], [], []
    for vehicle in range(vehicle_count):
        state = pigeon_msgs.neighbour_state_t()
        state.sender_id = vehicle
        state.position = [10.0 + vehicle, 0.0, 1.5]
        state.mode = pigeon_msgs.controller_telemetry_t.MODE_FORMATION
        state.auth_tag = bytes(32)  # lcm-gen 1.3 leaves byte arrays as "" until set
        states.append(state)
        message = sized_message(
            pigeon_msgs.controller_telemetry_t, vehicle_count=vehicle_count, visible_obstacle_count=0
        )
        message.vehicle_id = vehicle
        message.mode = (
            pigeon_msgs.controller_telemetry_t.MODE_FAILSAFE_HOLD
            if vehicle == 2
            else pigeon_msgs.controller_telemetry_t.MODE_FORMATION
        )
        message.sensors_fresh = vehicle != 2
        for other in range(vehicle_count):
            message.neighbour_age[other] = -1.0 if other == vehicle else 0.01 * (other + 1)
        message.neighbour_age[0] = -1.0 if vehicle == 1 else message.neighbour_age[0]  # vehicle 1 never heard 0
        message.rejected_duplicate = vehicle
        telemetry.append(message)
        loops = pigeon_msgs.loop_timing_t()
        loops.auth_tag = bytes(32)
        loops.sender_id = vehicle
        loops.loop_count = 2
        for index, name in enumerate(("rate", "law")):
            loops.loops[index].name = name
            loops.loops[index].periods = 1000 * (index + 1)
            loops.loops[index].overruns = vehicle
            loops.loops[index].wake_latency_p99_us = 500.0 + vehicle
        loops.loops[2].name = "unused"
        timing.append(loops)
    return truth, states, telemetry, timing


@needs_messages
def test_the_swarm_model_from_each_source():
    truth, states, telemetry, timing = _vehicle_messages()
    traffic = Traffic(registry())
    traffic.observe("GROUND_TRUTH", truth.encode(), 10.0)
    for vehicle in range(3):
        traffic.observe("NEIGHBOUR_STATE", states[vehicle].encode(), 10.0)
        traffic.observe(f"TELEMETRY_{vehicle}", telemetry[vehicle].encode(), 10.0)
        traffic.observe(f"LOOP_TIMING_{vehicle}", timing[vehicle].encode(), 10.0)
    plant_timing = pigeon_msgs.loop_timing_t()
    plant_timing.auth_tag = bytes(32)
    plant_timing.sender_id, plant_timing.loop_count = -1, 1
    plant_timing.loops[0].name = "physics"
    traffic.observe("LOOP_TIMING_PLANT", plant_timing.encode(), 10.0)
    heartbeat = pigeon_msgs.heartbeat_t()
    heartbeat.auth_tag = bytes(32)
    heartbeat.process_name, heartbeat.sender_id = "pigeon-vehicle-node", 1
    traffic.observe("HEARTBEAT", heartbeat.encode(), 10.2)

    vehicles = traffic.swarm.vehicles(10.5)
    assert [status.vehicle for status in vehicles] == [0, 1, 2]
    first, second, third = vehicles
    assert first.position == [0.0, -1.0, 2.0] and first.position_source == "GROUND_TRUTH"
    assert first.mode == "formation" and first.mode_source == "TELEMETRY_0"
    assert first.neighbour_ages == [None, pytest.approx(0.02), pytest.approx(0.03)]
    assert second.neighbour_ages == [None, None, pytest.approx(0.03)]  # never heard 0, itself
    assert third.mode == "failsafe_hold" and third.sensors_fresh is False and third.rejected_messages == 2
    assert [loop.name for loop in third.loops] == ["rate", "law"]  # only loop_count entries
    assert third.loops[0].overruns == 2 and third.loops[0].wake_latency_p99_us == 502.0
    assert second.heartbeat_age == pytest.approx(0.3) and first.heartbeat_age is None
    plant = traffic.swarm.plant(10.5)
    assert plant.flight_time == 4.0 and plant.flight_state == "flying" and plant.vehicle_count == 3
    assert plant.smallest_separation == pytest.approx(2.0) and [loop.name for loop in plant.loops] == ["physics"]

    # ground truth gone stale (the plant died), the vehicles still talk: their own states give the positions
    for state in states:
        traffic.observe("NEIGHBOUR_STATE", state.encode(), 11.5)
    later = traffic.swarm.vehicles(12.0)
    assert later[1].position == [11.0, 0.0, 1.5] and later[1].position_source == "NEIGHBOUR_STATE"
    snapshot = traffic.snapshot(10.5)
    json.dumps(snapshot, allow_nan=False)
    assert snapshot["vehicles"][2]["loop_health"]["rate"]["overruns"] == 2
    assert snapshot["plant"]["flight_state"] == "flying"


@needs_messages
def test_neighbour_states_alone_give_positions_and_modes():
    _, states, _, _ = _vehicle_messages()
    traffic = Traffic(registry())
    for state in states:
        traffic.observe("NEIGHBOUR_STATE", state.encode(), 1.0)
    vehicles = traffic.swarm.vehicles(1.1)
    assert [(status.position, status.mode, status.mode_source) for status in vehicles] == [
        ([10.0 + vehicle, 0.0, 1.5], "formation", "NEIGHBOUR_STATE") for vehicle in range(3)
    ]
    assert traffic.swarm.plant(1.1) is None


class FakeLcm:
    """Stands in for the lcm module: each instance's file descriptor is a pipe, and every byte
    written to it is one message for the handler subscribed."""

    class LCM:
        def __init__(self, url):
            if "bad" in url:
                raise OSError("LCM self test failed")
            self.url = url
            self.read_end, self.write_end = os.pipe()

        def subscribe(self, pattern, handler):
            assert pattern == ".*"
            self.handler = handler

        def fileno(self):
            return self.read_end

        def handle_timeout(self, milliseconds):
            assert milliseconds == 0
            self.handler("PIPE", os.read(self.read_end, 1) + bytes(15))
            return 1

        def send(self, count=1):
            os.write(self.write_end, bytes(count))


def test_the_listener_stamps_drains_and_wakes_on_the_keyboard():
    clock_value = [100.0]
    traffic = Traffic(registry())
    listener = LcmListener(["memq://a", "memq://b"], traffic, clock=lambda: clock_value[0], lcm_module=FakeLcm)
    first, second = listener._instances
    first.send(3)
    listener.discard_waiting()  # queued before listening: not counted
    assert traffic.messages == 0
    first.send(2)
    second.send(1)
    clock_value[0] = 101.0
    assert listener.poll(0.5) == []
    assert traffic.channels["PIPE"].count == 3 and traffic.channels["PIPE"].last_time == 101.0
    keyboard_read, keyboard_write = os.pipe()
    os.write(keyboard_write, b"q")
    started = time.monotonic()
    assert listener.poll(5.0, extra_fds=[keyboard_read]) == [keyboard_read]
    assert time.monotonic() - started < 1.0
    started = time.monotonic()
    assert listener.poll(0.2) == [] and 0.15 < time.monotonic() - started < 2.0  # nothing came: the timeout
    with pytest.raises(ListenError, match="cannot open LCM URL 'udpm://bad'.*multicast route"):
        LcmListener(["udpm://bad"], traffic, lcm_module=FakeLcm)


# ------------------------------------------------------------------------------------------------
# The view, headless


class FakeScreen:
    """Enough of a curses window for SpyView.draw: what was written where, with which attribute."""

    def __init__(self, height, width):
        self.height, self.width = height, width
        self.rows = {}
        self.refreshed = 0

    def getmaxyx(self):
        return self.height, self.width

    def erase(self):
        self.rows = {}

    def addnstr(self, row, column, text, limit, attribute=0):
        assert 0 <= row < self.height and column == 0 and len(text[:limit]) <= self.width
        self.rows[row] = (text[:limit], attribute)

    def refresh(self):
        self.refreshed += 1

    def text(self):
        return "\n".join(self.rows.get(row, ("", 0))[0] for row in range(self.height))


def _busy_traffic():
    truth, states, telemetry, timing = _vehicle_messages()
    traffic = Traffic(registry())
    for step in range(100):
        now = step * 0.05
        traffic.observe("GROUND_TRUTH", truth.encode(), now)
        for vehicle in range(3):
            traffic.observe("NEIGHBOUR_STATE", states[vehicle].encode(), now + 0.001 * vehicle)
            traffic.observe(f"TELEMETRY_{vehicle}", telemetry[vehicle].encode(), now + 0.002)
    for vehicle in range(3):
        traffic.observe(f"LOOP_TIMING_{vehicle}", timing[vehicle].encode(), 4.9)
    return traffic


@needs_messages
def test_the_view_shows_the_channel_table_and_reacts_to_keys():
    traffic = _busy_traffic()
    view = SpyView(traffic, "udpm://test")
    screen = FakeScreen(40, 120)
    view.draw(screen, 5.0)
    text = screen.text()
    assert screen.refreshed == 1 and "window 2 s" in screen.rows[0][0]
    assert re.search(r"> GROUND_TRUTH\s+ground_truth_t\s+100\s+20\.0 ", text), text
    assert re.search(r"NEIGHBOUR_STATE\s+neighbour_state_t\s+300\s+60\.0 ", text), text
    assert screen.rows[2][1] == curses.A_REVERSE  # the chosen row
    assert "swarm: 3 vehicle(s)" in text and "failsafe_hold (no sensors)" in text
    assert screen.rows[39][0].startswith("up/down: channel")

    for key in (curses.KEY_DOWN, curses.KEY_DOWN, curses.KEY_DOWN):
        assert view.handle_key(key)
    assert view.selected == "LOOP_TIMING_2"  # GROUND_TRUTH, LOOP_TIMING_0, _1, _2, NEIGHBOUR_STATE, ...
    view.selected = "TELEMETRY_2"
    assert view.handle_key(10)  # Enter: the fields
    view.draw(screen, 5.0)
    text = screen.text()
    assert "TELEMETRY_2  pigeon_msgs.controller_telemetry_t  message 100" in text
    assert re.search(r"^  vehicle_id\s+2$", text, re.M) and re.search(r"^  mode\s+2$", text, re.M)
    assert re.search(r"^  neighbour_age\s+\[0\.01 0\.02 -1\]$", text, re.M), text  # the three of the swarm
    assert "swarm:" not in text
    assert view.handle_key(curses.KEY_UP) and view.selected == "TELEMETRY_1"
    view.draw(screen, 5.0)
    assert "TELEMETRY_1  pigeon_msgs" in screen.text()
    assert view.handle_key(27)  # Esc: back to the swarm
    view.draw(screen, 5.0)
    assert "swarm: 3 vehicle(s)" in screen.text()
    assert view.handle_key(curses.KEY_HOME) and view.selected == "GROUND_TRUTH"
    assert view.handle_key(curses.KEY_END) and view.selected == "TELEMETRY_2"
    assert not view.handle_key(ord("q"))


@needs_messages
def test_the_fields_pane_scrolls_and_small_terminals_do_not_break_the_layout():
    traffic = _busy_traffic()
    view = SpyView(traffic, "udpm://test")
    view.selected = "LOOP_TIMING_0"
    view.handle_key(10)

    def first_field(lines):
        texts = [text for text, _ in lines]
        return next(texts[row + 1] for row, text in enumerate(texts) if text.startswith("LOOP_TIMING_0  pigeon_msgs"))

    first = view.lines(100, 20, 5.0)
    assert first_field(first).split()[0] == "utime"
    view.handle_key(curses.KEY_NPAGE)
    second = view.lines(100, 20, 5.0)
    assert first_field(second).split()[0].startswith("loops[")
    view.handle_key(curses.KEY_PPAGE)
    assert view.lines(100, 20, 5.0) == first
    for width, height in ((1, 1), (10, 3), (30, 6), (80, 12), (200, 60)):
        lines = view.lines(width, height, 5.0)
        assert len(lines) == height and all(len(text) <= width for text, _ in lines)
        view.draw(FakeScreen(height, width), 5.0)
    empty = SpyView(Traffic(registry()), "udpm://nothing")
    assert "(no message yet on udpm://nothing)" in "\n".join(text for text, _ in empty.lines(80, 10, 0.0))
    assert empty.handle_key(curses.KEY_DOWN) and empty.handle_key(10) and not empty.showing_fields


def test_the_choice_is_the_first_row_until_a_key_then_it_stays_with_its_channel():
    traffic = Traffic(default_registry())
    view = SpyView(traffic, "udpm://test")
    traffic.observe("MIDDLE", bytes(16), 1.0)
    traffic.observe("ZULU", bytes(16), 1.0)
    traffic.observe("ALPHA", bytes(16), 1.1)  # sorts first: it is the chosen row now
    assert view.selected_index() == 0 and view.lines(80, 10, 1.2)[2][0].startswith("> ALPHA")
    view.handle_key(curses.KEY_DOWN)
    traffic.observe("ABLE", bytes(16), 1.3)  # the chosen channel keeps the choice
    assert view.selected == "MIDDLE" and view.lines(80, 10, 1.4)[4][0].startswith("> MIDDLE")


def test_the_table_formats_unknown_types_and_missing_rates():
    traffic = ChannelTraffic("ODD")
    traffic.add(1.0, bytes.fromhex("00112233445566770000"), None)
    header, row = channel_table([traffic], 1.5)
    assert row.split() == ["ODD", "?", "0011223344556677", "1", "-", "-", "0.50", "s"]
    assert header.split()[:2] == ["channel", "type"]


# ------------------------------------------------------------------------------------------------
# The command line


def test_spy_is_a_command_and_its_options_are_checked(capsys):
    assert ("spy", "spy") in cli.COMMANDS
    arguments = cli.build_parser().parse_args(["spy", "--once", "--json", "--duration", "3", "--vehicles", "2"])
    assert arguments.func is spy_cli.run and arguments.duration == 3.0 and arguments.vehicles == 2
    assert spy_cli.watched_urls(arguments) == [
        "udpm://239.255.76.67:7667?ttl=0",
        "udpm://239.255.76.67:7668?ttl=0",
        "udpm://239.255.76.67:7700?ttl=0",
        "udpm://239.255.76.67:7701?ttl=0",
    ]
    same = cli.build_parser().parse_args(["spy", "--lcm-url", "memq://", "--monitor-url", "memq://"])
    assert spy_cli.watched_urls(same) == ["memq://"]
    for bad, fragment in (
        (["spy", "--json"], "--json: only with --once"),
        (["spy", "--once", "--vehicle-url-template", "udpm://x:{port}"], "needs --vehicles"),
        (["spy", "--once", "--vehicles", "1", "--vehicle-url-template", "udpm://{nope}"], "--vehicle-url-template"),
    ):
        assert cli.main(bad) == 2
        err = capsys.readouterr().err.strip().splitlines()
        assert len(err) == 1 and err[0].startswith("pigeon-swarm spy: error: ") and fragment in err[0], err
    with pytest.raises(SystemExit):
        cli.build_parser().parse_args(["spy", "--duration", "-1"])


def test_the_live_view_needs_a_terminal(capsys, monkeypatch):
    monkeypatch.setattr(sys, "stdin", open(os.devnull))
    assert cli.main(["spy"]) == 2
    assert "needs a terminal" in capsys.readouterr().err


# ------------------------------------------------------------------------------------------------
# The types jar for lcm-spy


def _built_jar():
    candidates = [os.environ.get("PIGEON_MSGS_JAR", "")]
    if pigeon_msgs is not None:  # a build tree: BUILD/lcmtypes/python/pigeon_msgs -> BUILD/lcmtypes/java
        generated = pathlib.Path(os.path.realpath(pigeon_msgs.__file__)).parent.parent.parent
        candidates.append(str(generated / "java" / "pigeon_msgs.jar"))
    import importlib.resources

    candidates.append(str(importlib.resources.files("pigeonlcm") / "java" / "pigeon_msgs.jar"))
    return next((path for path in candidates if path and os.path.isfile(path)), None)


JAR = _built_jar()
needs_jar = pytest.mark.skipif(
    JAR is None or shutil.which("jar") is None,
    reason="pigeon_msgs.jar is not built (configure found no JDK or no lcm.jar: "
    "apt-get install default-jdk-headless liblcm-java) or `jar` is missing",
)
LCM_JAR = "/usr/share/java/lcm.jar"
JAVA_CHECK = r"""
import java.io.*;
import java.nio.ByteBuffer;
import java.util.Arrays;
// Decodes each hex payload of stdin with the class lcm-spy's type database finds for its fingerprint
// (CLASSPATH scanned as lcm-spy does), encodes it again and says whether the bytes are the same.
public class SpyTypesCheck {
    public static void main(String[] arguments) throws Exception {
        lcm.spy.LCMTypeDatabase database = new lcm.spy.LCMTypeDatabase();
        BufferedReader input = new BufferedReader(new InputStreamReader(System.in));
        for (String line; (line = input.readLine()) != null && !line.isEmpty(); ) {
            byte[] data = new byte[line.length() / 2];
            for (int i = 0; i < data.length; i++) data[i] = (byte) Integer.parseInt(line.substring(2 * i, 2 * i + 2), 16);
            Class<?> type = database.getClassByFingerprint(ByteBuffer.wrap(data, 0, 8).getLong());
            if (type == null) { System.out.println("CHECK none"); continue; }
            Object message = type.getConstructor(byte[].class).newInstance((Object) data);
            ByteArrayOutputStream bytes = new ByteArrayOutputStream();
            ((lcm.lcm.LCMEncodable) message).encode(new DataOutputStream(bytes));
            System.out.println("CHECK " + type.getName() + " " + (Arrays.equals(bytes.toByteArray(), data) ? "same" : "different"));
        }
    }
}
"""


@needs_jar
@needs_messages
def test_the_jar_holds_every_pigeon_msgs_class():
    listing = subprocess.run(["jar", "tf", JAR], capture_output=True, text=True, check=True, timeout=60).stdout.split()
    expected = {f"pigeon_msgs/{message_type.short_name}.class" for message_type in registry().types}
    assert expected <= set(listing), sorted(expected - set(listing))


@needs_jar
@needs_messages
def test_lcm_spys_type_database_decodes_our_messages_with_the_jar(tmp_path):
    if shutil.which("java") is None or not os.path.isfile(LCM_JAR):
        pytest.skip(f"needs java and {LCM_JAR} (apt-get install liblcm-java)")
    source = tmp_path / "SpyTypesCheck.java"
    source.write_text(JAVA_CHECK)
    types = registry().types
    payloads = "".join(filled_example(message_type.message_class).encode().hex() + "\n" for message_type in types)
    checked = subprocess.run(
        ["java", "-cp", LCM_JAR, str(source)],
        input=payloads,
        capture_output=True,
        text=True,
        timeout=60,
        env=dict(os.environ, CLASSPATH=JAR),
        cwd=tmp_path,
    )
    assert checked.returncode == 0, checked.stderr
    results = [line.split()[1:] for line in checked.stdout.splitlines() if line.startswith("CHECK ")]
    assert results == [[message_type.name, "same"] for message_type in types], checked.stdout


# ------------------------------------------------------------------------------------------------
# Against a real launch, inside a network namespace


def _namespace_or_runtime_missing():
    from pigeonlcm.runtime.netns import namespace_unavailable_reason
    from pigeonlcm.runtime.processes import LaunchError, find_executables

    reason = namespace_unavailable_reason()
    if reason is not None:
        return reason
    if pigeon_msgs is None:
        return "pigeon_msgs (generated LCM types) is not built"
    try:
        find_executables()
    except LaunchError as error:
        return f"the runtime's executables are not built: {error}"
    return None


def _child_environment():
    """This interpreter's import path, absolute, for the programs the tests start."""
    return dict(os.environ, PYTHONPATH=os.pathsep.join(os.path.abspath(path) for path in sys.path if path))


LIVE_REASON = _namespace_or_runtime_missing()
needs_live = pytest.mark.skipif(LIVE_REASON is not None, reason=LIVE_REASON or "")
FLIGHT_SECONDS = 22.0
SPY_SECONDS = 8.0
PUBLISH_COMMAND = r"""
import sys, time, lcm, pigeon_msgs
instance = lcm.LCM(sys.argv[1])
for sequence in range(2):  # START is idempotent: the flight goes on unchanged
    time.sleep(1.0)
    command = pigeon_msgs.command_t()
    command.sender_id, command.sequence, command.command, command.target_id = -1, 1000 + sequence, 1, -1
    command.utime = int(time.time() * 1e6)
    command.signature, command.swarm_tag = bytes(64), bytes(32)  # unsigned: the vehicles ignore it, as they do any command not the station's
    instance.publish("COMMAND", command.encode())
"""


@pytest.fixture(scope="module")
def live_launch(tmp_path_factory):
    """`pigeon-swarm launch --vehicles 4` flying in a fresh namespace; yields once it has started."""
    if LIVE_REASON is not None:
        pytest.skip(LIVE_REASON)
    from pigeonlcm.runtime.netns import NetworkNamespace

    out = tmp_path_factory.mktemp("spy-launch")
    with NetworkNamespace() as namespace:
        launcher = namespace.popen(
            [
                sys.executable,
                "-m",
                "pigeonlcm.cli",
                "launch",
                "--vehicles",
                "4",
                "--duration",
                str(FLIGHT_SECONDS),
                "--no-plots",
                "--log",
                "shared",
                "--out",
                str(out),
            ],
            stdout=subprocess.DEVNULL,
            stderr=subprocess.PIPE,
            text=True,
            env=_child_environment(),
        )
        lines = []

        def read_stderr():
            for line in launcher.stderr:
                lines.append(line)

        threading.Thread(target=read_stderr, daemon=True).start()
        deadline = time.monotonic() + 30
        while not any("every process is up" in line for line in lines):
            assert launcher.poll() is None and time.monotonic() < deadline, "".join(lines)
            time.sleep(0.05)
        time.sleep(1.0)  # the first law ticks and loop-timing messages
        yield namespace
        launcher.send_signal(signal.SIGTERM)
        launcher.wait(timeout=30)


def _run_json_spy(namespace, arguments):
    """`spy --once --json` started; returns once it says it is listening."""
    process = namespace.popen(
        [sys.executable, "-m", "pigeonlcm.cli", "spy", "--once", "--json", "--duration", str(SPY_SECONDS), *arguments],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        env=_child_environment(),
    )
    line = process.stderr.readline()
    assert line.startswith("pigeon-swarm spy: listening to "), line + process.stderr.read()
    return process


def _finish(process):
    out, err = process.communicate(timeout=SPY_SECONDS + 30)
    assert process.returncode == 0, err
    return json.loads(out)


# The contract's rates (docs/launch.md): heartbeats come from the plant and each of the 4 vehicles.
TRUE_RATES_HZ = {
    "NEIGHBOUR_STATE": 80.0,
    "GROUND_TRUTH": 50.0,
    "OBSTACLES": 20.0,
    "HEARTBEAT": 5.0,
    "LOOP_TIMING_PLANT": 1.0,
    **{f"TELEMETRY_{vehicle}": 20.0 for vehicle in range(4)},
    **{f"LOOP_TIMING_{vehicle}": 1.0 for vehicle in range(4)},
}
EXPECTED_TYPES = {
    "NEIGHBOUR_STATE": "neighbour_state_t",
    "GROUND_TRUTH": "ground_truth_t",
    "OBSTACLES": "obstacle_list_t",
    "HEARTBEAT": "heartbeat_t",
    "COMMAND": "command_t",
    "LOOP_TIMING_": "loop_timing_t",
    "TELEMETRY_": "controller_telemetry_t",
    "SENSORS_": "sensor_sample_t",
    "MOTORS_": "motor_command_t",
}


def _expected_type(channel):
    return "pigeon_msgs." + next(name for prefix, name in EXPECTED_TYPES.items() if channel.startswith(prefix))


@needs_live
@pytest.mark.netns
def test_spy_once_json_reports_every_shared_channel_at_its_true_rate(live_launch):
    """Over 8 s each 1 Hz sender has sent 8 messages, so its 7 intervals measure it well; those
    channels are held to 10% like the others. COMMAND: the launcher's ALIVE at 1 Hz and two starts sent by the test."""
    from pigeonlcm.runtime.flight_log import expected_channels

    namespace = live_launch
    shared = _run_json_spy(namespace, [])
    vehicles = _run_json_spy(namespace, ["--vehicles", "4"])
    namespace.run(
        [sys.executable, "-c", PUBLISH_COMMAND, "udpm://239.255.76.67:7667?ttl=0"],
        check=True,
        timeout=30,
        env=_child_environment(),
    )
    snapshot, with_vehicles = _finish(shared), _finish(vehicles)

    channels = {entry["channel"]: entry for entry in snapshot["channels"]}
    assert set(channels) == set(expected_channels(4, vehicle_urls=False)), sorted(channels)
    assert snapshot["listened_s"] >= SPY_SECONDS
    for name, entry in channels.items():
        assert entry["type"] == _expected_type(name), entry
        assert entry["undecodable"] == 0
    for name, rate in TRUE_RATES_HZ.items():
        entry = channels[name]
        assert entry["rate_hz"] == pytest.approx(rate, rel=0.10), entry
        assert entry["count"] == pytest.approx(rate * SPY_SECONDS, rel=0.15, abs=1), entry
        assert entry["bandwidth_bps"] == pytest.approx(entry["rate_hz"] * entry["bytes"] / entry["count"], rel=0.05)
        senders = len(entry["senders"]) or 1
        assert entry["age_s"] < senders / rate + 0.25, entry  # at most one period of its senders, plus slack
    blank = sized_message(pigeon_msgs.ground_truth_t, vehicle_count=4)
    size = len(blank.encode())  # sized by the swarm: every message of four vehicles is this long
    assert channels["GROUND_TRUTH"]["bandwidth_bps"] == pytest.approx(50.0 * size, rel=0.10)
    assert channels["NEIGHBOUR_STATE"]["senders"] == [0, 1, 2, 3]
    assert channels["HEARTBEAT"]["senders"] == [-1, 0, 1, 2, 3]
    # the test's two starts and the launcher's ALIVE, once a second (the vehicles' link-loss failsafe)
    assert SPY_SECONDS - 1 <= channels["COMMAND"]["count"] - 2 <= SPY_SECONDS + 1

    assert [vehicle["id"] for vehicle in snapshot["vehicles"]] == [0, 1, 2, 3]
    for vehicle in snapshot["vehicles"]:
        # a vehicle out of the formation here is the flight's problem (the runtime, or a starved
        # machine: failsafe), not spy's: the message says which
        assert vehicle["mode"] == "formation" and vehicle["sensors_fresh"] is True, (
            f"vehicle {vehicle['id']} is not flying the formation: {json.dumps(vehicle)[:600]}"
        )
        assert vehicle["position_source"] == "GROUND_TRUTH" and abs(vehicle["position"][2] - 2.0) < 0.5, vehicle
        ages = vehicle["neighbour_ages_s"]
        assert len(ages) == 4 and ages[vehicle["id"]] is None
        assert all(0 <= age < 0.2 for index, age in enumerate(ages) if index != vehicle["id"]), ages
        assert set(vehicle["loop_health"]) == {"rate", "attitude", "law"}
        # What LOOP_TIMING says, consistent with itself (overruns count the skipped deadlines). Whether
        # the runtime met its deadlines is for the real-time flights with the stall witness
        # (test_launch_real_flights.py): this launch runs without --realtime, on a shared machine.
        law = vehicle["loop_health"]["law"]
        assert law["periods"] > 20 and 0 <= law["skipped"] <= law["overruns"] <= law["periods"], law
    assert snapshot["plant"]["flight_state"] == "flying" and set(snapshot["plant"]["loop_health"]) == {"physics"}
    assert snapshot["plant"]["smallest_separation_m"] > 1.0

    per_vehicle = {entry["channel"]: entry for entry in with_vehicles["channels"]}
    assert len(with_vehicles["urls"]) == 6  # shared, monitor and the four vehicles' own
    for vehicle in range(4):
        for name in (f"SENSORS_{vehicle}", f"MOTORS_{vehicle}"):
            assert per_vehicle[name]["type"] == _expected_type(name)
            assert per_vehicle[name]["rate_hz"] == pytest.approx(250.0, rel=0.10), per_vehicle[name]
            assert per_vehicle[name]["senders"] == [vehicle]


def _tmux(socket, *arguments):
    return subprocess.run(["tmux", "-S", str(socket), *arguments], capture_output=True, text=True, timeout=10)


def _wait_for_screen(socket, pattern, timeout=8.0):
    deadline = time.monotonic() + timeout
    screen = ""
    while time.monotonic() < deadline:
        screen = _tmux(socket, "capture-pane", "-p", "-t", "spy").stdout
        if re.search(pattern, screen, re.M):
            return screen
        time.sleep(0.1)
    raise AssertionError(f"no {pattern!r} on the screen within {timeout} s:\n{screen}")


@needs_live
@pytest.mark.netns
@pytest.mark.skipif(shutil.which("tmux") is None, reason="tmux is not installed (apt-get install tmux)")
def test_the_live_view_in_tmux_shows_the_channels_and_obeys_the_keys(live_launch, tmp_path):
    namespace = live_launch
    socket = tmp_path / "tmux.socket"  # a server of our own, whose socket goes with the test's files
    command = namespace.command(
        ["env", f"PYTHONPATH={_child_environment()['PYTHONPATH']}", sys.executable, "-m", "pigeonlcm.cli", "spy"]
    )
    started = _tmux(socket, "new-session", "-d", "-s", "spy", "-x", "140", "-y", "45", shlex.join(command))
    assert started.returncode == 0, started.stderr
    try:
        # the table (rates are checked by the JSON test: a 2 s window on a loaded 2-core machine
        # wanders more), the swarm panel below it
        screen = _wait_for_screen(
            socket,
            r"^  NEIGHBOUR_STATE\s+neighbour_state_t\s+\d+\s+\d+\.\d "
            r"(.|\n)*^  TELEMETRY_3\s+controller_telemetry_t\s+\d+\s+\d+\.\d ",
            timeout=10.0,
        )
        # The first row is chosen, whichever channel sorts first: COMMAND (the launcher's ALIVE, once a
        # second) sorts before GROUND_TRUTH once the view has heard one, which a slow first capture has.
        rows = re.findall(r"^([> ]) ([A-Z][A-Z0-9_]*)\s+\w+_t\s", screen, re.M)
        assert rows and rows[0][0] == ">" and all(mark == " " for mark, _ in rows[1:]), screen
        assert "GROUND_TRUTH" in [name for _, name in rows], screen
        assert "swarm: 4 vehicle(s)" in screen and re.search(r"^ +3 .*GROUND_TRUTH +formation", screen, re.M)
        assert len(screen.splitlines()[0]) > 80  # the view uses the 140 columns

        _tmux(socket, "send-keys", "-t", "spy", "End", "Enter")
        screen = _wait_for_screen(socket, r"^TELEMETRY_3  pigeon_msgs\.controller_telemetry_t  message \d+")
        assert re.search(r"^> TELEMETRY_3 ", screen, re.M) and re.search(r"^  vehicle_id +3$", screen, re.M)
        _tmux(socket, "send-keys", "-t", "spy", "Up")
        _wait_for_screen(socket, r"^TELEMETRY_2  pigeon_msgs\.controller_telemetry_t")
        _tmux(socket, "send-keys", "-t", "spy", "Escape")
        _wait_for_screen(socket, r"^swarm: 4 vehicle\(s\)")
        _tmux(socket, "send-keys", "-t", "spy", "q")
        deadline = time.monotonic() + 5
        while _tmux(socket, "has-session", "-t", "spy").returncode == 0:
            assert time.monotonic() < deadline, "spy did not quit on q"
            time.sleep(0.1)
    finally:
        _tmux(socket, "kill-server")
