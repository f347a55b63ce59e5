"""A distributed run's LCM event log read back (`pigeon-swarm launch`): every message decoded by its
fingerprint (messages/types.py) and counted per channel and sender, a malformed or foreign message
counted, never fatal, a log cut short read up to its last complete event (messages/event_log.py);
and the plant's GROUND_TRUTH turned into the SimulationResult that `simulate` would give. One pass,
each message reduced as it is read (flight_tracks.py, flight_record.py): no decoded message is kept
but the last of each stream, the metrics are accumulated sample by sample, and the stored record
stays within the scenario's record_budget_mb, so the memory does not grow with the flight but by
two numbers per ground-truth sample. This
module, flight_summary.py and launcher.py are the places of the Python runtime side that know the
messages' fields."""

from __future__ import annotations

import math
import re
from collections import defaultdict
from dataclasses import dataclass
from typing import Any, Dict, List, Optional, Tuple

import numpy as np

from pigeonlcm.messages.event_log import read_log
from pigeonlcm.messages.sender import sender_id
from pigeonlcm.runtime.channel_counts import ChannelCounter
from pigeonlcm.runtime.flight_record import FlightRecord
from pigeonlcm.runtime.flight_tracks import FAILSAFE_MODES as FAILSAFE_MODES  # the launcher's and bus.py's too
from pigeonlcm.runtime.flight_tracks import FLIGHT_WAITING as FLIGHT_WAITING
from pigeonlcm.runtime.flight_tracks import HELD_TELEMETRY, GroundTruthTrack, ObstacleTrack, TelemetryTrack
from pigeonlcm.runtime.quantile_histogram import QuantileHistogram
from pigeonlcm.scenario import Scenario

SUMMARY_FILE_NAME = "summary.json"
LOG_FILE_NAME = "flight.lcmlog"
LOOP_RATES_HZ = {"rate": 250, "attitude": 50, "law": 20, "physics": 1000}
VEHICLE_LOOPS = ("rate", "attitude", "law")
PER_VEHICLE_CHANNEL = re.compile(r"^[A-Z_]+?_(?P<id>\d+)$")
OLDER_VERSION = re.compile(r"_v\d+_t$")
# command_t's codes (lcmtypes/command_t.lcm); ids of the senders that are not vehicles.
COMMAND_START, COMMAND_LAND, COMMAND_STOP, COMMAND_ALIVE = 1, 2, 3, 4
COMMAND_NAMES = {COMMAND_START: "start", COMMAND_LAND: "land", COMMAND_STOP: "stop", COMMAND_ALIVE: "alive"}
LAUNCHER_SENDER_ID = -1
TELEMETRY_COUNTERS = (
    "neighbour_messages_accepted",
    "rejected_non_finite",
    "rejected_unknown_sender",
    "rejected_duplicate",
    "rejected_older_sequence",
    "rejected_malformed",
    "law_inputs_rejected",
    "sensor_samples_received",
    "sensor_samples_rejected",
    "sensor_silence_episodes",
    "obstacle_lists_received",
    "rejected_unauthenticated",
    "rejected_bad_tag",
    "rejected_replay",
    "rejected_rate_limited",
    "signature_checks",
    "station_silence_episodes",
)
REJECTION_COUNTERS = (
    "rejected_non_finite",
    "rejected_unknown_sender",
    "rejected_duplicate",
    "rejected_older_sequence",
    "rejected_malformed",
    "rejected_unauthenticated",
    "rejected_bad_tag",
    "rejected_replay",
    "rejected_rate_limited",
)
# The shared channels, and who may send on them unauthenticated: vehicles of the roster on
# NEIGHBOUR_STATE, the launcher (-1) and the plant (-2) on COMMAND. With the flight's keys every
# channel of the runtime is checked (_core.is_authenticated_channel: the monitor and vehicle links too).
AUTHENTICATED_CHANNELS = ("NEIGHBOUR_STATE", "OBSTACLES", "COMMAND")
COMMAND_SENDERS = (-1, -2)
# controller_telemetry_t.MODE_*: the one a vehicle flies normally in (FAILSAFE_MODES: flight_tracks.py).
MODE_FORMATION = 1
ON_GROUND_HEIGHT = 0.1  # m: a vehicle lower than this at the end is on the ground (the vehicles' landed height)


def expected_channels(vehicle_count: int, vehicle_urls: bool = True) -> List[str]:
    """Every channel a complete run puts in its log (vehicle_urls: with each vehicle's own URL)."""
    channels = ["NEIGHBOUR_STATE", "OBSTACLES", "GROUND_TRUTH", "COMMAND", "HEARTBEAT", "LOOP_TIMING_PLANT"]
    for vehicle in range(vehicle_count):
        channels += [f"TELEMETRY_{vehicle}", f"LOOP_TIMING_{vehicle}"]
        if vehicle_urls:
            channels += [f"SENSORS_{vehicle}", f"MOTORS_{vehicle}"]
    return channels


# -------------------------------------------------------------------------------------------------
# Decoding


class Decoder:
    """Decodes an LCM payload into its generated object (the registry of messages/types.py, of pigeon_msgs),
    or None: an unknown fingerprint or bytes that do not decode as the type."""

    def __init__(self) -> None:
        from pigeonlcm.messages.types import default_registry

        self.registry = default_registry()

    def decode(self, data: bytes) -> Optional[Any]:
        from pigeonlcm.messages.types import MessageDecodeError

        message_type = self.registry.lookup(data)
        if message_type is None:
            return None
        try:
            return message_type.decode_object(data)
        except MessageDecodeError:
            return None


def mode_names() -> Dict[int, str]:
    """controller_telemetry_t's MODE_* constants by value ("formation", "failsafe_hold", ...)."""
    try:
        from pigeon_msgs import controller_telemetry_t
    except ImportError:
        return {}
    return {
        int(getattr(controller_telemetry_t, name)): name[len("MODE_") :].lower()
        for name in dir(controller_telemetry_t)
        if name.startswith("MODE_")
    }


# The hot-path inputs that the vehicles and the plant screen for non-finite values.
SCREENED_TYPES = ("neighbour_state_t", "sensor_sample_t", "motor_command_t")


def _finite(message: Any) -> bool:
    for name in message.__slots__:
        value = getattr(message, name)
        if isinstance(value, float) and not math.isfinite(value):
            return False
        if isinstance(value, (list, tuple)) and value and isinstance(value[0], float):
            if not all(math.isfinite(item) for item in value):
                return False
    return True


# -------------------------------------------------------------------------------------------------
# Reading a log


@dataclass
class FlightLog:
    """What one log holds; the arrays are over the stored ground-truth samples of the flight (every
    stored_sample_stride-th of them and the last, within the record budget)."""

    times: np.ndarray  # (T,) s, the plant's flight clock (the scenario's t)
    positions: np.ndarray  # (T, N, 3) m
    velocities: np.ndarray  # (T, N, 3) m/s
    roll_pitch_yaw: np.ndarray  # (T, N, 3) rad
    reference_positions: np.ndarray  # (T, N, 3) m, c_i(t) as the plant evaluates it
    obstacle_clearances: np.ndarray  # (T, N) m (FCL, by the plant); +inf without obstacles
    obstacle_centres: np.ndarray  # (T, K, 3) m, the OBSTACLES lists held at the times; NaN before the first
    held_telemetry: Dict[str, np.ndarray]  # HELD_TELEMETRY column -> (T, N), each vehicle's telemetry held
    ground_truth_samples: int  # samples of the flight, stored or not
    stored_sample_stride: int
    metrics: Dict[str, Optional[Dict[str, Any]]]  # metric group -> the core's metrics of every sample
    metric_vehicles: Dict[str, List[int]]  # metric group -> its vehicle ids
    last_truth: Optional[Any]  # the last ground_truth_t (its cumulative motor counters)
    telemetry: Dict[int, TelemetryTrack]  # vehicle -> what its controller_telemetry_t gave
    loop_timing: Dict[int, Any]  # sender id (-1 the plant) -> its last loop_timing_t
    channels: Dict[str, ChannelCounter]
    neighbour_latencies: QuantileHistogram  # s, NEIGHBOUR_STATE's arrival at the logger minus its utime
    # vehicle -> every controller_telemetry_t in log order; only with read_flight_log(keep_telemetry=True)
    telemetry_messages: Dict[int, List[Any]]
    commands: List[Tuple[int, int, str]]  # (log timestamp us, sender id, command)
    heartbeats: Dict[Tuple[str, int], int]  # (process name, sender id) -> count
    realtime: Dict[int, Dict[str, Any]]  # sender id (-1 the plant) -> real-time settings by its last heartbeat

    @property
    def vehicle_count(self) -> int:
        return int(self.positions.shape[1])


def read_flight_log(
    path: str,
    vehicle_count: Optional[int] = None,
    keys: Any = None,
    binding: Any = None,
    keep_telemetry: bool = False,
    scenario: Optional[Scenario] = None,
    metric_groups: Optional[Dict[str, List[int]]] = None,
) -> FlightLog:
    """Reads an LCM event log of a run. vehicle_count: how many vehicles to take from the ground
    truth (default: as many as the plant published), also the roster of NEIGHBOUR_STATE's senders.
    keys (the core's AuthenticationKeys): on the authenticated channels only authentic messages
    count (obstacles, commands, sequence numbers); without keys only senders of the roster do.
    binding (flight_binding.FlightBinding, with keys): of those only this flight's own count.
    keep_telemetry: also keep every decoded telemetry message (memory by the flight's length).
    scenario: the flown one (its record_budget_mb, vehicle radius and obstacles); metric_groups:
    name -> vehicle ids whose metrics to accumulate over every sample (with a scenario; `all` for
    the whole swarm is always there)."""
    decoder = Decoder()
    channels: Dict[str, ChannelCounter] = defaultdict(ChannelCounter)
    obstacles = ObstacleTrack()
    telemetry: Dict[int, TelemetryTrack] = {}
    records: List[FlightRecord] = []

    def on_sample(row: np.ndarray) -> None:
        if not records:
            records.append(_flight_record(truth.vehicle_count or 0, telemetry, obstacles, scenario, metric_groups))
        records[0](row)

    truth = GroundTruthTrack(vehicle_count, on_sample)
    telemetry_messages: Dict[int, List[Any]] = defaultdict(list)
    loop_timing: Dict[int, Any] = {}
    latencies = QuantileHistogram()
    commands: List[Tuple[int, int, str]] = []
    heartbeats: Dict[Tuple[str, int], int] = defaultdict(int)
    realtime: Dict[int, Dict[str, Any]] = {}

    for event in read_log(path):  # complete events; a torn last one (an unclean stop) is left out
        counter = channels[event.channel]
        counter.events += 1
        message = decoder.decode(event.data)
        if message is None:
            counter.undecodable += 1
            continue
        # An older version of a type (an older log) is read as the type; fields it lacks are not used here.
        kind = OLDER_VERSION.sub("_t", type(message).__name__)
        counter.type_name = counter.type_name or kind
        if kind in SCREENED_TYPES and not _finite(message):
            counter.non_finite += 1  # a forged or corrupted input: the vehicles drop it too
            continue
        if _checked_channel(event.channel, keys) and not _from_the_flight(
            event.channel, event.data, message, keys, vehicle_count, counter
        ):
            continue
        if keys is not None and binding is not None and not binding.admits(event.channel, event.data, message):
            counter.not_this_flight += 1
            continue
        sequence = getattr(message, "sequence", None)
        if sequence is not None:
            counter.sequences[sender_id(message)].add(int(sequence))
        if kind == "ground_truth_t":
            truth.add(message)
        elif kind == "obstacle_list_t":
            obstacles.add(message)
        elif kind == "controller_telemetry_t":
            vehicle = int(message.vehicle_id)
            if vehicle not in telemetry:
                telemetry[vehicle] = TelemetryTrack(vehicle)
            telemetry[vehicle].add(message)
            if keep_telemetry:
                telemetry_messages[vehicle].append(message)
        elif kind == "loop_timing_t":
            loop_timing[int(message.sender_id)] = message
        elif kind == "neighbour_state_t" and event.channel == "NEIGHBOUR_STATE":
            # utime is when the sender's sensor sample arrived; the logger stamps the arrival here.
            latency = (event.timestamp - int(message.utime)) * 1e-6
            if 0.0 <= latency < 10.0:  # both CLOCK_REALTIME on one host; else another host's clock
                latencies.add(latency)
        elif kind == "command_t":
            commands.append(
                (
                    int(event.timestamp),
                    int(message.sender_id),
                    COMMAND_NAMES.get(int(message.command), str(message.command)),
                )
            )
        elif kind == "heartbeat_t":
            heartbeats[(str(message.process_name), int(message.sender_id))] += 1
            realtime[int(message.sender_id)] = realtime_settings(message)

    truth.finish()
    count = truth.vehicle_count or 0
    recorded = records[0].finish() if records else {"columns": None, "metrics": {}, "stride": 1}
    columns = recorded["columns"] or _empty_columns(count, obstacles.count or 0)
    return FlightLog(
        times=columns["times"],
        positions=columns["positions"],
        velocities=columns["velocities"],
        roll_pitch_yaw=columns["roll_pitch_yaw"],
        reference_positions=columns["reference_positions"],
        obstacle_clearances=columns["obstacle_clearances"],
        obstacle_centres=columns["obstacle_centres"],
        held_telemetry={name: columns[name] for name in HELD_TELEMETRY},
        ground_truth_samples=records[0].samples if records else 0,
        stored_sample_stride=int(recorded["stride"]),
        metrics=recorded["metrics"],
        metric_vehicles=records[0].groups if records else {},
        last_truth=truth.last,
        telemetry=telemetry,
        loop_timing=loop_timing,
        channels=dict(channels),
        neighbour_latencies=latencies,
        telemetry_messages=dict(telemetry_messages),
        commands=commands,
        heartbeats=dict(heartbeats),
        realtime=realtime,
    )


def _flight_record(
    vehicle_count: int,
    telemetry: Dict[int, TelemetryTrack],
    obstacles: ObstacleTrack,
    scenario: Optional[Scenario],
    metric_groups: Optional[Dict[str, List[int]]],
) -> FlightRecord:
    from pigeonlcm.scenario.parameters import default

    if scenario is None:
        return FlightRecord(vehicle_count, telemetry, obstacles, default("record_budget_mb"))
    groups = {"all": list(range(vehicle_count)), **(metric_groups or {})}
    groups = {
        name: [vehicle for vehicle in vehicles if 0 <= vehicle < vehicle_count] for name, vehicles in groups.items()
    }
    settings = {"vehicle_radius": scenario.vehicle_radius()}
    return FlightRecord(
        vehicle_count, telemetry, obstacles, scenario.record_budget_mb, groups, settings, bool(scenario.obstacles)
    )


def _empty_columns(vehicle_count: int, obstacle_count: int) -> Dict[str, np.ndarray]:
    empty = {"times": np.zeros(0), "obstacle_centres": np.zeros((0, obstacle_count, 3))}
    for name in ("positions", "velocities", "roll_pitch_yaw", "reference_positions"):
        empty[name] = np.zeros((0, vehicle_count, 3))
    for name in ("obstacle_clearances", *HELD_TELEMETRY):
        empty[name] = np.zeros((0, vehicle_count))
    return empty


def _checked_channel(channel: str, keys: Any) -> bool:
    if keys is None:
        return channel in AUTHENTICATED_CHANNELS
    from pigeonlcm import _core

    return bool(_core.is_authenticated_channel(channel))


def _from_the_flight(
    channel: str, data: bytes, message: Any, keys: Any, vehicle_count: Optional[int], counter: ChannelCounter
) -> bool:
    """Whether a message of an authenticated channel is the flight's own (counted on counter if not)."""
    if keys is not None:
        from pigeonlcm import _core

        verdict = _core.verify_message(keys, channel, data)
        if channel == "NEIGHBOUR_STATE":
            counter.verdicts_by_sender[sender_id(message)][verdict] += 1
        if verdict != "authentic":
            counter.not_authentic += 1
            return False
        return True
    sender = sender_id(message)
    if channel == "NEIGHBOUR_STATE" and sender is not None and vehicle_count is not None:
        roster = 0 <= sender < vehicle_count
    elif channel == "COMMAND":
        roster = sender in COMMAND_SENDERS
    else:
        roster = True
    if not roster:
        counter.foreign_sender += 1
    return roster


def realtime_settings(heartbeat: Any) -> Dict[str, Any]:
    """What of --realtime took effect in the process that sent this heartbeat_t."""
    return {
        "sched_fifo_priority": int(heartbeat.sched_priority),
        "memory_locked": bool(heartbeat.memory_locked),
        "cpu": int(heartbeat.cpu),
        "cpu_dma_latency_us": int(heartbeat.cpu_dma_latency_us),
    }


# -------------------------------------------------------------------------------------------------
# Metrics and plots, as simulate's


def flight_result(flight: FlightLog, scenario: Scenario, seed: Optional[int] = None, group: str = "all"):
    """A SimulationResult of the flown run, so that analysis/metrics.py and analysis/plots.py apply
    unchanged; its metrics those the log's reading accumulated over every sample for the metric
    group (read_flight_log(scenario=..., metric_groups=...)), else computed from the stored arrays.
    group: "all", or a group of read_flight_log's metric_groups (only those vehicles). The law's
    avoidance telemetry (detected obstacles, neighbours within R_c) comes from TELEMETRY_<I>, held
    between its 20 Hz samples."""
    from pigeonlcm.analysis.simulation_result import SimulationResult

    times = flight.times
    obstacle_count = len(scenario.obstacles)
    static_centres = np.array(
        [tuple(spec.center) + (0.0,) * (3 - len(spec.center)) for spec in scenario.obstacles], dtype=float
    ).reshape(obstacle_count, 3)
    if flight.obstacle_centres.ndim == 3 and flight.obstacle_centres.shape[1] == obstacle_count and obstacle_count:
        centres = np.where(np.isnan(flight.obstacle_centres), static_centres[None], flight.obstacle_centres)
    else:
        centres = np.repeat(static_centres[None], len(times), axis=0)
    held = flight.held_telemetry
    totals = {"steps": 0, "acted_steps": 0, "relaxed_steps": 0, "relaxed_episodes": 0, "correction_sum": 0.0}
    for vehicle, track in flight.telemetry.items():
        if 0 <= vehicle < flight.vehicle_count and track.samples:
            for name, value in track.filter_totals.items():
                totals[name] += value
            totals["relaxed_episodes"] += track.relaxed_episodes
    accelerations = np.stack([held["commanded_x"], held["commanded_y"], held["commanded_z"]], axis=2)

    # Every vehicle: the arrays themselves (a list index would copy each of them).
    selected: Any = slice(None) if group == "all" else list(flight.metric_vehicles[group])
    result = SimulationResult(
        scenario=scenario,
        seed=scenario.seed if seed is None else seed,
        times=times,
        positions=flight.positions[:, selected],
        velocities=flight.velocities[:, selected],
        roll_pitch_yaw=flight.roll_pitch_yaw[:, selected],
        reference_positions=flight.reference_positions[:, selected],
        obstacle_centres=centres,
        obstacle_clearances=flight.obstacle_clearances[:, selected],
        detected_obstacles=held["detected"][:, selected].astype(np.int64),
        collision_active=held["collision"][:, selected].astype(np.int64),
        commanded_accelerations=accelerations[:, selected],
        safety_acted=held["safety_acted"][:, selected].astype(np.int64),
        safety_active_constraints=held["safety_active_constraints"][:, selected].astype(np.int64),
        safety_corrections=held["safety_correction"][:, selected],
        safety_relaxed=held["safety_relaxed"][:, selected].astype(np.int64),
        safety_totals=totals,
        run_metrics=flight.metrics.get(group),
        stored_sample_stride=flight.stored_sample_stride,
    )
    result.metrics = result.compute_metrics()
    return result
