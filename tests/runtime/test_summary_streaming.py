"""The flight summary reads its log in one pass, keeping no decoded message but the last of each stream
(flight_tracks.py): on a short launched, authenticated log its figures are those of the way it read
logs before, reproduced here from every decoded message (the reference): the ground-truth arrays,
the telemetry's statistics and held arrays, the sequence counts, the copies the flight binding
drops, and the metrics in summary.json."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from launcher_run import REALTIME, LauncherRun, keygen
from pigeonlcm.messages.event_log import read_log
from pigeonlcm.runtime.channel_counts import MAX_SEQUENCE_GAP
from pigeonlcm.runtime.flight_binding import FlightBinding
from pigeonlcm.runtime.flight_log import Decoder, flight_result, read_flight_log
from pigeonlcm.runtime.flight_summary import telemetry_statistics
from pigeonlcm.runtime.flight_tracks import FAILSAFE_MODES, FLIGHT_WAITING, NO_OBSTACLE_CLEARANCE
from pigeonlcm.runtime.netns import NetworkNamespace
from pigeonlcm.scenario import Scenario
from runtime_availability import needs_runtime

VEHICLES = 4


@pytest.fixture(scope="module")
def launched(tmp_path_factory):
    out = tmp_path_factory.mktemp("streamed-summary")
    keys = keygen(out / "keys")
    with NetworkNamespace() as namespace:
        run = LauncherRun(
            namespace,
            ["--vehicles", str(VEHICLES), "--duration", "4", "--no-plots", "--key-dir", keys, *REALTIME]
            + ["--out", str(out / "run")],
        )
        code = run.finish(timeout=180)
    assert code == 0, run.stderr
    return out


class DigestBinding(FlightBinding):
    """The flight binding as it was: a copy is any message whose bytes it took before."""

    def is_copy(self, channel, data, message, utime):
        return self.is_copy_of_bytes(channel, data)


def binding_of(summary, cls):
    described = summary["flight_binding"]
    offsets = {name: int(round(value * 1000.0)) for name, value in described["clock_offsets_ms"].items()}
    return cls(int(described["launch_utime"]), offsets, int(round(described["margin_ms"] * 1000.0)))


def reference_sequence_statistics(numbers):
    """The loss figures from every sequence number, as channel_counts computed them before."""
    distinct = sorted(set(numbers))
    best_start, best_end, start = 0, 1, 0
    for index in range(1, len(distinct) + 1):
        if index == len(distinct) or distinct[index] - distinct[index - 1] > MAX_SEQUENCE_GAP:
            if index - start > best_end - best_start:
                best_start, best_end = start, index
            start = index
    run = distinct[best_start:best_end]
    return run[-1] - run[0] + 1, len(run), len(numbers) - len(distinct)


def reference_ground_truth(path, count):
    """GROUND_TRUTH as the summary read it before: every message kept, then ordered."""
    decoder = Decoder()
    messages = [decoder.decode(event.data) for event in read_log(path) if event.channel == "GROUND_TRUTH"]
    flying = [m for m in messages if int(m.flight_state) != FLIGHT_WAITING and math.isfinite(m.flight_time)]
    waiting = [m for m in messages if int(m.flight_state) == FLIGHT_WAITING]
    kept = []
    for message in ([waiting[-1]] if waiting else []) + sorted(flying, key=lambda m: m.flight_time):
        if not kept or message.flight_time > kept[-1].flight_time:
            kept.append(message)

    def stack(name):
        return np.stack([np.asarray(getattr(message, name), dtype=float)[:count] for message in kept])

    clearances = stack("obstacle_clearance")
    clearances[clearances >= NO_OBSTACLE_CLEARANCE] = np.inf
    times = np.array([message.flight_time for message in kept])
    return times, stack("position"), stack("velocity"), stack("roll_pitch_yaw"), stack("reference_position"), clearances


def reference_telemetry(messages, vehicle):
    ages, heard, modes, failsafe, in_failsafe = [], set(), {}, [], False
    for message in messages:
        count = int(message.vehicle_count)
        age = np.asarray(message.neighbour_age, dtype=float)[:count]
        heard.update(int(other) for other in np.flatnonzero(age >= 0.0))
        age = np.delete(age, vehicle) if 0 <= vehicle < count else age
        ages.append(age[age >= 0.0])
        modes[int(message.mode)] = modes.get(int(message.mode), 0) + 1
        if int(message.mode) in FAILSAFE_MODES and not in_failsafe:
            failsafe.append(float(message.flight_time))
        in_failsafe = int(message.mode) in FAILSAFE_MODES
    return np.concatenate(ages), heard, modes, failsafe


def held(messages, times, value):
    """value(message) of the last telemetry (in flight-time order) at or before each time; 0 before the first."""
    ordered = sorted(messages, key=lambda message: message.flight_time)
    sample_times = np.array([message.flight_time for message in ordered])
    indices = np.searchsorted(sample_times, times, side="right") - 1
    values = np.array([value(ordered[max(index, 0)]) for index in indices], dtype=float)
    values[indices < 0] = 0.0
    return values


@needs_runtime
def test_the_streamed_summary_gives_the_figures_of_every_message_kept(launched):
    from pigeonlcm import _core
    from pigeonlcm.runtime.flight_summary import _json_ready, percentiles

    log = str(launched / "run" / "flight.lcmlog")
    summary = json.loads((launched / "run" / "summary.json").read_text())
    keys = _core.load_authentication_keys(str(launched / "keys"), True)
    flight = read_flight_log(log, VEHICLES, keys, binding_of(summary, FlightBinding), keep_telemetry=True)
    before = read_flight_log(log, VEHICLES, keys, binding_of(summary, DigestBinding))

    # The same messages taken as with the digests of every message; the sequence figures as from
    # every number kept.
    statistics = {name: counter.statistics() for name, counter in flight.channels.items()}
    assert statistics == {name: counter.statistics() for name, counter in before.channels.items()}
    assert statistics == summary["channels"]
    assert statistics["GROUND_TRUTH"]["received"] > 150 and statistics["TELEMETRY_3"]["received"] > 60
    for name, counter in flight.channels.items():
        sent = received = 0
        for numbers in counter.sequences.values():
            every = [value for first, last in numbers.runs() for value in range(first, last + 1)]
            assert len(every) == numbers.distinct
            run_sent, run_received, _ = reference_sequence_statistics(every)
            sent, received = sent + run_sent, received + run_received
        if counter.sequences:
            assert (statistics[name]["sent"], statistics[name]["received"]) == (sent, received), name

    # The ground truth: the arrays of every message kept, then ordered.
    unbound = read_flight_log(log, VEHICLES)
    streamed = (
        unbound.times,
        unbound.positions,
        unbound.velocities,
        unbound.roll_pitch_yaw,
        unbound.reference_positions,
        unbound.obstacle_clearances,
    )
    for array, reference in zip(streamed, reference_ground_truth(log, VEHICLES)):
        assert np.array_equal(array, reference)

    # The telemetry: its statistics and the arrays flight_result holds between its 20 Hz ticks.
    scenario = Scenario.from_file(launched / "run" / "scenario.yaml")
    result = flight_result(flight, scenario)
    filtered_steps = 0
    for vehicle in range(VEHICLES):
        messages = flight.telemetry_messages[vehicle]
        ages, heard, modes, failsafe = reference_telemetry(messages, vehicle)
        track = flight.telemetry[vehicle]
        assert track.samples == len(messages) > 60 and track.last is messages[-1]
        assert track.heard == heard and dict(track.modes) == modes and track.failsafe_times == failsafe
        entry = summary["vehicles"][str(vehicle)]
        figures = telemetry_statistics(track, vehicle)
        # from a histogram of 0.1 % bins (runtime/quantile_histogram.py): within half a bin
        exact, binned = percentiles(ages, 1000.0), figures["neighbour_age_ms"]
        assert (binned["max"], binned["samples"]) == (exact["max"], exact["samples"])
        assert (binned["p50"], binned["p99"]) == (
            pytest.approx(exact["p50"], rel=5e-4),
            pytest.approx(exact["p99"], rel=5e-4),
        )
        assert {key: _json_ready(figures[key]) for key in figures} == {key: entry[key] for key in figures}
        for array, value in (
            (result.detected_obstacles, lambda m: m.detected_obstacle_count),
            (result.collision_active, lambda m: m.collision_active_count),
            (result.safety_corrections, lambda m: m.safety_correction),
        ):
            assert np.array_equal(array[:, vehicle], held(messages, flight.times, value))
        for axis in range(3):

            def commanded(message, axis=axis):
                return (message.safe_acceleration if message.safety_enabled else message.acceleration)[axis]

            held_commands = held(messages, flight.times, commanded)
            assert np.array_equal(result.commanded_accelerations[:, vehicle, axis], held_commands)
        filtered_steps += sum(1 for message in messages if message.safety_enabled)
    assert result.safety_totals["steps"] == filtered_steps

    # The launcher's summary is this reading's: its metrics those of the same arrays.
    metrics = _json_ready(result.metrics)
    if not summary["success_conditions"]["every_vehicle_nominal"]:
        metrics["success"] = False
    assert metrics == summary["metrics"]
