"""What a distributed run (`pigeon-swarm launch`) flew, read back from its LCM event log: the same
metrics as `simulate` (metrics.py, on the plant's GROUND_TRUTH), the same plots (plots.py) and
trajectories.npz, and the runtime's own figures: per vehicle and loop the wake-up latency and
compute time percentiles and the overruns (LOOP_TIMING_<I>), neighbour-state ages and rejected
messages (TELEMETRY_<I>), stale motor commands (GROUND_TRUTH), and per channel the messages sent,
received and lost, counted from the senders' sequence numbers. All of it goes to DIR/summary.json
(docs/launch.md describes every key).

Messages are decoded by their LCM fingerprint (message_types.py, over the generated pigeon_msgs of
lcmtypes/*.lcm) and the log is read by lcm_log.py, so a malformed or foreign message is counted,
never fatal, and a log cut short by an unclean stop is read up to its last complete event. This
module and launcher.py are the places of the Python runtime side that know the messages' fields."""

from __future__ import annotations

import json
import math
import os
import re
from collections import defaultdict
from dataclasses import dataclass, field
from typing import Any, Dict, List, Optional, Tuple

import numpy as np

from pigeonlcm.lcm_log import read_log
from pigeonlcm.machine_stalls import read_machine_stalls
from pigeonlcm.metrics import compute_metrics
from pigeonlcm.scenario import Scenario

SUMMARY_FILE_NAME = "summary.json"
LOG_FILE_NAME = "flight.lcmlog"
LOOP_RATES_HZ = {"rate": 250, "attitude": 50, "law": 20, "physics": 1000}
VEHICLE_LOOPS = ("rate", "attitude", "law")
PER_VEHICLE_CHANNEL = re.compile(r"^[A-Z_]+?_(?P<id>\d+)$")
# command_t's codes (lcmtypes/command_t.lcm); ids of the senders that are not vehicles.
COMMAND_START, COMMAND_LAND, COMMAND_STOP = 1, 2, 3
COMMAND_NAMES = {COMMAND_START: "start", COMMAND_LAND: "land", COMMAND_STOP: "stop"}
LAUNCHER_SENDER_ID = -1
FLIGHT_WAITING = 0  # sensor_sample_t.FLIGHT_WAITING: the plant's physics frozen before COMMAND start
NO_OBSTACLE_CLEARANCE = 1e8  # ground_truth_t.obstacle_clearance is 1e9 when there are no obstacles
TELEMETRY_COUNTERS = ("neighbour_messages_accepted", "rejected_non_finite", "rejected_unknown_sender",
                      "rejected_duplicate", "rejected_older_sequence", "rejected_malformed", "law_inputs_rejected",
                      "sensor_samples_received", "sensor_samples_rejected", "sensor_silence_episodes",
                      "obstacle_lists_received")
REJECTION_COUNTERS = ("rejected_non_finite", "rejected_unknown_sender", "rejected_duplicate",
                      "rejected_older_sequence", "rejected_malformed")
# controller_telemetry_t.MODE_*: the failsafe's two modes, and the one a vehicle flies normally in.
MODE_FORMATION, FAILSAFE_MODES = 1, (2, 3)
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
    """Decodes an LCM payload into its generated object (message_types' registry of pigeon_msgs),
    or None: an unknown fingerprint or bytes that do not decode as the type."""

    def __init__(self) -> None:
        from pigeonlcm.message_types import default_registry

        self.registry = default_registry()

    def decode(self, data: bytes) -> Optional[Any]:
        from pigeonlcm.message_types import MessageDecodeError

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
    return {int(getattr(controller_telemetry_t, name)): name[len("MODE_"):].lower()
            for name in dir(controller_telemetry_t) if name.startswith("MODE_")}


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


def _sender_key(message: Any) -> Optional[int]:
    for name in ("sender_id", "vehicle_id"):
        value = getattr(message, name, None)
        if value is not None:
            return int(value)
    return None


# -------------------------------------------------------------------------------------------------
# Reading a log


@dataclass
class ChannelCounter:
    """Messages of one channel: decoded, undecodable, and per sender the sequence numbers seen."""

    type_name: Optional[str] = None
    events: int = 0
    undecodable: int = 0
    non_finite: int = 0  # screened messages (SCREENED_TYPES) with a NaN or infinity: not the sender's
    sequences: Dict[Any, List[int]] = field(default_factory=lambda: defaultdict(list))

    def statistics(self) -> Dict[str, Any]:
        """sent: per sender, the last sequence number seen minus the first plus one; received: the
        distinct sequence numbers in the log; lost: the difference. Losses before a sender's first
        logged message cannot be seen. Without sequence numbers only what was logged is known."""
        result: Dict[str, Any] = {"type": self.type_name, "logged": self.events, "undecodable": self.undecodable,
                                  "non_finite": self.non_finite}
        if not self.sequences:
            result.update(sent=None, received=self.events - self.undecodable - self.non_finite, lost=None,
                          duplicates=0, senders=0)
            return result
        sent = received = duplicates = 0
        for numbers in self.sequences.values():
            distinct = len(set(numbers))
            sent += max(numbers) - min(numbers) + 1
            received += distinct
            duplicates += len(numbers) - distinct
        result.update(sent=sent, received=received, lost=sent - received, duplicates=duplicates,
                      senders=len(self.sequences))
        return result


@dataclass
class FlightLog:
    """What one log holds; the arrays are over the ground-truth samples of the flight."""

    times: np.ndarray                       # (T,) s, the plant's flight clock (the scenario's t)
    positions: np.ndarray                   # (T, N, 3) m
    velocities: np.ndarray                  # (T, N, 3) m/s
    roll_pitch_yaw: np.ndarray              # (T, N, 3) rad
    reference_positions: np.ndarray         # (T, N, 3) m, c_i(t) as the plant evaluates it
    obstacle_clearances: np.ndarray         # (T, N) m (FCL, by the plant); +inf without obstacles
    obstacle_times: np.ndarray              # (S,) s
    obstacle_centres: np.ndarray            # (S, K, 3) m
    last_truth: Optional[Any]               # the last ground_truth_t (its cumulative motor counters)
    telemetry: Dict[int, List[Any]]         # vehicle -> its controller_telemetry_t, in log order
    loop_timing: Dict[int, Any]             # sender id (-1 the plant) -> its last loop_timing_t
    channels: Dict[str, ChannelCounter]
    neighbour_latencies: np.ndarray         # s, NEIGHBOUR_STATE's arrival at the logger minus its utime
    commands: List[Tuple[int, int, str]]    # (log timestamp us, sender id, command)
    heartbeats: Dict[Tuple[str, int], int]  # (process name, sender id) -> count
    realtime: Dict[int, Dict[str, Any]]     # sender id (-1 the plant) -> real-time settings by its last heartbeat

    @property
    def vehicle_count(self) -> int:
        return int(self.positions.shape[1])


def read_flight_log(path: str, vehicle_count: Optional[int] = None) -> FlightLog:
    """Reads an LCM event log of a run. vehicle_count: how many vehicles to take from the ground
    truth (default: as many as the plant published)."""
    decoder = Decoder()
    channels: Dict[str, ChannelCounter] = defaultdict(ChannelCounter)
    truth: List[Any] = []
    obstacles: List[Any] = []
    telemetry: Dict[int, List[Any]] = defaultdict(list)
    loop_timing: Dict[int, Any] = {}
    latencies: List[float] = []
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
        kind = type(message).__name__
        counter.type_name = counter.type_name or kind
        if kind in SCREENED_TYPES and not _finite(message):
            counter.non_finite += 1  # a forged or corrupted input: the vehicles drop it too
            continue
        sequence = getattr(message, "sequence", None)
        if sequence is not None:
            counter.sequences[_sender_key(message)].append(int(sequence))
        if kind == "ground_truth_t":
            truth.append(message)
        elif kind == "obstacle_list_t":
            obstacles.append(message)
        elif kind == "controller_telemetry_t":
            telemetry[int(message.vehicle_id)].append(message)
        elif kind == "loop_timing_t":
            loop_timing[int(message.sender_id)] = message
        elif kind == "neighbour_state_t" and event.channel == "NEIGHBOUR_STATE":
            # utime is when the sender's sensor sample arrived; the logger stamps the arrival here.
            latency = (event.timestamp - int(message.utime)) * 1e-6
            if 0.0 <= latency < 10.0:  # both CLOCK_REALTIME on one host; else another host's clock
                latencies.append(latency)
        elif kind == "command_t":
            commands.append((int(event.timestamp), int(message.sender_id),
                             COMMAND_NAMES.get(int(message.command), str(message.command))))
        elif kind == "heartbeat_t":
            heartbeats[(str(message.process_name), int(message.sender_id))] += 1
            realtime[int(message.sender_id)] = realtime_settings(message)

    arrays = _ground_truth_arrays(truth, vehicle_count)
    obstacle_times, obstacle_centres = _obstacle_arrays(obstacles)
    return FlightLog(*arrays, obstacle_times=obstacle_times, obstacle_centres=obstacle_centres,
                     last_truth=truth[-1] if truth else None, telemetry=dict(telemetry), loop_timing=loop_timing,
                     channels=dict(channels), neighbour_latencies=np.asarray(latencies, dtype=float),
                     commands=commands, heartbeats=dict(heartbeats), realtime=realtime)


def realtime_settings(heartbeat: Any) -> Dict[str, Any]:
    """What of --realtime took effect in the process that sent this heartbeat_t."""
    return {"sched_fifo_priority": int(heartbeat.sched_priority), "memory_locked": bool(heartbeat.memory_locked),
            "cpu": int(heartbeat.cpu), "cpu_dma_latency_us": int(heartbeat.cpu_dma_latency_us)}


def _flight_samples(messages: List[Any]) -> List[Any]:
    """Samples of the flight in time order, one per time: the waiting phase before COMMAND start
    (physics frozen, flight_time 0) contributes only its last sample, as t = 0."""
    flying = [m for m in messages if int(m.flight_state) != FLIGHT_WAITING and math.isfinite(m.flight_time)]
    waiting = [m for m in messages if int(m.flight_state) == FLIGHT_WAITING]
    samples = ([waiting[-1]] if waiting else []) + sorted(flying, key=lambda m: m.flight_time)
    kept: List[Any] = []
    for message in samples:
        if not kept or message.flight_time > kept[-1].flight_time:
            kept.append(message)
    return kept


def _ground_truth_arrays(messages: List[Any], vehicle_count: Optional[int]):
    kept = _flight_samples(messages)
    count = vehicle_count if vehicle_count is not None else (int(kept[0].vehicle_count) if kept else 0)
    if not kept:
        empty = np.zeros((0, count, 3))
        return np.zeros(0), empty, empty.copy(), empty.copy(), empty.copy(), np.zeros((0, count))

    def stack(name: str) -> np.ndarray:
        return np.stack([np.asarray(getattr(message, name), dtype=float)[:count] for message in kept])

    clearances = stack("obstacle_clearance")
    clearances[clearances >= NO_OBSTACLE_CLEARANCE] = np.inf
    return (np.array([message.flight_time for message in kept], dtype=float), stack("position"), stack("velocity"),
            stack("roll_pitch_yaw"), stack("reference_position"), clearances)


def _obstacle_arrays(messages: List[Any]):
    kept = sorted((m for m in messages if math.isfinite(m.flight_time)), key=lambda m: m.flight_time)
    if not kept:
        return np.zeros(0), np.zeros((0, 0, 3))
    count = int(kept[0].obstacle_count)
    return (np.array([message.flight_time for message in kept], dtype=float),
            np.stack([np.asarray(message.centre, dtype=float)[:count].reshape(count, 3) for message in kept]))


def _hold(sample_times: np.ndarray, times: np.ndarray, values: np.ndarray, before: float) -> np.ndarray:
    """values (S, ...) at sample_times, held (zero-order) at times (T,); `before` where none came yet."""
    values = np.asarray(values, dtype=float)
    if len(values) == 0:
        return np.full((len(times),) + values.shape[1:], before)
    indices = np.searchsorted(sample_times, times, side="right") - 1
    held = values[np.clip(indices, 0, len(values) - 1)].copy()
    held[indices < 0] = before
    return held


# -------------------------------------------------------------------------------------------------
# The runtime's own figures


def percentiles(values: Any, scale: float = 1.0) -> Dict[str, Optional[float]]:
    """p50, p99 and max of the finite values, times scale (None without any)."""
    values = np.asarray(values, dtype=float).ravel()
    values = values[np.isfinite(values)]
    if values.size == 0:
        return {"p50": None, "p99": None, "max": None, "samples": 0}
    return {"p50": float(np.percentile(values, 50)) * scale, "p99": float(np.percentile(values, 99)) * scale,
            "max": float(values.max()) * scale, "samples": int(values.size)}


def loop_statistics(message: Any) -> Dict[str, Dict[str, Any]]:
    """Per loop of one loop_timing_t (cumulative since the process started): wake-up latency and
    compute time p50/p99/max in microseconds, periods, overruns, skipped deadlines and the
    overrun fraction."""
    result = {}
    for statistics in message.loops[:int(message.loop_count)]:
        periods, overruns = int(statistics.periods), int(statistics.overruns)
        result[str(statistics.name)] = {
            "period_us": float(statistics.period_us),
            "wakeup_latency_us": {"p50": statistics.wake_latency_p50_us, "p99": statistics.wake_latency_p99_us,
                                  "max": statistics.wake_latency_max_us},
            "compute_us": {"p50": statistics.compute_p50_us, "p99": statistics.compute_p99_us,
                           "max": statistics.compute_max_us},
            "periods": periods,
            "overruns": overruns,
            "skipped": int(statistics.skipped),
            "overrun_fraction": overruns / periods if periods else None,
        }
    return result


def telemetry_statistics(messages: List[Any], vehicle: int) -> Dict[str, Any]:
    """Of one vehicle's telemetry: the ages of its neighbours' states over the flight (ms; ages of
    neighbours never heard are left out), the modes it flew in (ticks per mode) and its final
    counters (accepted and rejected messages, sensor health)."""
    names = mode_names()
    ages = []
    modes: Dict[str, int] = defaultdict(int)
    failsafe_times: List[float] = []
    in_failsafe = False
    for message in messages:
        count = int(message.vehicle_count)
        age = np.asarray(message.neighbour_age, dtype=float)[:count]
        age = np.delete(age, vehicle) if 0 <= vehicle < count else age
        ages.append(age[age >= 0.0])
        mode = int(message.mode)
        modes[names.get(mode, str(mode))] += 1
        if mode in FAILSAFE_MODES and not in_failsafe:
            failsafe_times.append(float(message.flight_time))
        in_failsafe = mode in FAILSAFE_MODES
    last = messages[-1] if messages else None
    return {
        "telemetry_samples": len(messages),
        "neighbour_age_ms": percentiles(np.concatenate(ages) if ages else np.zeros(0), 1000.0),
        "modes": dict(modes),
        # Entries into the failsafe (hold or descend) seen at the law's 20 Hz ticks, the first one's
        # flight time, and the mode of the last telemetry (None without any).
        "failsafe": {"episodes": len(failsafe_times), "first_time_s": failsafe_times[0] if failsafe_times else None},
        "final_mode": names.get(int(last.mode), str(last.mode)) if last is not None else None,
        "counters": {name: int(getattr(last, name)) for name in TELEMETRY_COUNTERS} if last is not None else {},
        "rejected_messages": sum(int(getattr(last, name)) for name in REJECTION_COUNTERS) if last is not None else None,
    }


# -------------------------------------------------------------------------------------------------
# Metrics and plots, as simulate's


def flight_result(flight: FlightLog, scenario: Scenario, seed: Optional[int] = None,
                  vehicles: Optional[List[int]] = None):
    """A SimulationResult of the flown run, so that metrics.py and plots.py apply unchanged.
    vehicles: only these (ids, ascending). The law's avoidance telemetry (detected obstacles,
    neighbours within R_c) comes from TELEMETRY_<I>, held between its 20 Hz samples."""
    from pigeonlcm.simulation import SimulationResult

    times = flight.times
    count = flight.vehicle_count
    obstacle_count = len(scenario.obstacles)
    static_centres = np.array([tuple(spec.center) + (0.0,) * (3 - len(spec.center)) for spec in scenario.obstacles],
                              dtype=float).reshape(obstacle_count, 3)
    if flight.obstacle_centres.ndim == 3 and flight.obstacle_centres.shape[1] == obstacle_count and obstacle_count:
        centres = _hold(flight.obstacle_times, times, flight.obstacle_centres, np.nan)
        centres = np.where(np.isnan(centres), static_centres[None], centres)
    else:
        centres = np.repeat(static_centres[None], len(times), axis=0)

    detected = np.zeros((len(times), count), dtype=np.int64)
    collision = np.zeros((len(times), count), dtype=np.int64)
    accelerations = np.zeros((len(times), count, 3))
    for vehicle, messages in flight.telemetry.items():
        if not 0 <= vehicle < count or not messages:
            continue
        ordered = sorted(messages, key=lambda message: message.flight_time)
        sample_times = np.array([message.flight_time for message in ordered], dtype=float)
        detected[:, vehicle] = _hold(sample_times, times, [m.detected_obstacle_count for m in ordered], 0.0)
        collision[:, vehicle] = _hold(sample_times, times, [m.collision_active_count for m in ordered], 0.0)
        accelerations[:, vehicle] = _hold(sample_times, times, [m.acceleration for m in ordered], 0.0)

    selected = list(range(count)) if vehicles is None else list(vehicles)
    result = SimulationResult(
        scenario=scenario, seed=scenario.seed if seed is None else seed, times=times,
        positions=flight.positions[:, selected], velocities=flight.velocities[:, selected],
        roll_pitch_yaw=flight.roll_pitch_yaw[:, selected], reference_positions=flight.reference_positions[:, selected],
        obstacle_centres=centres, obstacle_clearances=flight.obstacle_clearances[:, selected],
        detected_obstacles=detected[:, selected], collision_active=collision[:, selected],
        commanded_accelerations=accelerations[:, selected])
    if len(times):
        result.metrics = compute_metrics(
            result.times, result.positions, result.velocities, result.reference_positions,
            result.obstacle_clearances if obstacle_count else None, result.detected_obstacles,
            result.collision_active, vehicle_radius=scenario.vehicle_radius())
    return result


def summarise(log_path: str, scenario: Scenario, directory: str, seed: Optional[int] = None,
              processes: Optional[List[Dict[str, Any]]] = None, completed: bool = True,
              end_reason: str = "", plots: bool = True, vehicle_urls_logged: bool = True) -> Dict[str, Any]:
    """Reads the log; writes summary.json, metrics.json, trajectories.npz and the plots into
    directory; returns the summary. processes: what the launcher knows of its children (name, role,
    vehicle, exit status, died_during_flight); vehicles whose process died during the flight are
    left out of `surviving_metrics`."""
    from pigeonlcm.plots import save_plots
    from pigeonlcm.simulation import law_parameter

    flight = read_flight_log(log_path, scenario.vehicle_count)
    processes = list(processes or [])
    failed = sorted({int(process["vehicle"]) for process in processes
                     if process.get("vehicle") is not None and process.get("died_during_flight")})
    plant_timing = flight.loop_timing.get(-1)
    summary: Dict[str, Any] = {
        "scenario": scenario.name,
        "vehicle_count": scenario.vehicle_count,
        "duration_s": scenario.duration_s,
        "seed": scenario.seed if seed is None else seed,
        "completed": bool(completed),
        "end_reason": end_reason,
        "flown_seconds": float(flight.times[-1]) if len(flight.times) else 0.0,
        "ground_truth_samples": int(len(flight.times)),
        "metrics": None,
        "failed_vehicles": failed,
        "surviving_metrics": None,
        "vehicles": {},
        "plant": {"loops": loop_statistics(plant_timing) if plant_timing is not None else None,
                  "realtime": flight.realtime.get(-1)},
        "channels": {name: counter.statistics() for name, counter in sorted(flight.channels.items())},
        "missing_channels": sorted(set(expected_channels(scenario.vehicle_count, vehicle_urls_logged))
                                   - set(flight.channels)),
        "neighbour_state_latency_ms": percentiles(flight.neighbour_latencies, 1000.0),
        "commands": [{"log_utime": utime, "sender_id": sender, "command": name}
                     for utime, sender, name in flight.commands],
        "processes": processes,
        "machine_stalls": read_machine_stalls(directory),
    }
    truth = flight.last_truth
    for vehicle in range(scenario.vehicle_count):
        timing = flight.loop_timing.get(vehicle)
        entry = {"loops": loop_statistics(timing) if timing is not None else None,
                 "realtime": flight.realtime.get(vehicle),
                 **telemetry_statistics(flight.telemetry.get(vehicle, []), vehicle)}
        if truth is not None and vehicle < int(truth.vehicle_count):
            entry["plant"] = {"stale_motor_episodes": int(truth.stale_motor_episodes[vehicle]),
                              "motor_commands_received": int(truth.motor_commands_received[vehicle]),
                              "motor_commands_rejected": int(truth.motor_commands_rejected[vehicle]),
                              "final_motor_state": int(truth.motor_state[vehicle])}
        summary["vehicles"][str(vehicle)] = entry
    summary.update(flight_health(summary["vehicles"], flight, failed))
    if len(flight.times):
        result = flight_result(flight, scenario, seed)
        if not summary["success_conditions"]["every_vehicle_nominal"]:
            result.metrics["success"] = False  # metrics.json too: a grounded swarm is no success
        summary["metrics"] = result.metrics
        surviving = [vehicle for vehicle in range(flight.vehicle_count) if vehicle not in failed]
        if failed and surviving:
            summary["surviving_metrics"] = flight_result(flight, scenario, seed, surviving).metrics
        write_json(os.path.join(directory, "metrics.json"), result.metrics)
        np.savez_compressed(os.path.join(directory, "trajectories.npz"), **result.arrays())
        if plots:
            save_plots(result, directory, collision_trigger_distance=law_parameter(scenario, "R_c"),
                       avoidance_radius=law_parameter(scenario, "R_o"))
    metrics_success = bool(summary["metrics"] and summary["metrics"].get("success"))
    summary["success_conditions"]["metrics"] = metrics_success
    summary["success"] = bool(completed) and metrics_success and summary["success_conditions"]["every_vehicle_nominal"]
    write_json(os.path.join(directory, SUMMARY_FILE_NAME), summary)
    return summary


def flight_health(vehicles: Dict[str, Dict[str, Any]], flight: FlightLog, failed: List[int]) -> Dict[str, Any]:
    """Which vehicles flew the whole flight normally. Adds to each vehicle entry `final_height_m`
    (ground truth), `on_ground_at_end` and `nominal`: no failsafe episode, last telemetry in
    MODE_FORMATION, airborne at the end and its process alive. Returns the summary's
    `nominal_vehicles`, `failsafe_vehicles`, `not_nominal` (vehicle -> reasons) and
    `success_conditions`."""
    nominal, failsafe, not_nominal = [], [], {}
    for key, entry in vehicles.items():
        vehicle = int(key)
        height = (float(flight.positions[-1, vehicle, 2])
                  if len(flight.times) and vehicle < flight.vehicle_count else None)
        entry["final_height_m"] = height
        entry["on_ground_at_end"] = height is not None and height < ON_GROUND_HEIGHT
        reasons = []
        if entry["failsafe"]["episodes"]:
            failsafe.append(vehicle)
            reasons.append(f"failsafe {entry['failsafe']['episodes']}x from t = {entry['failsafe']['first_time_s']:.1f} s")
        if entry["final_mode"] is None:
            reasons.append("no telemetry")
        elif entry["final_mode"] != mode_names().get(MODE_FORMATION, str(MODE_FORMATION)):
            reasons.append(f"final mode {entry['final_mode']}")
        if entry["on_ground_at_end"]:
            reasons.append(f"on the ground at the end (z = {height:.2f} m)")
        if vehicle in failed:
            reasons.append("process died")
        entry["nominal"] = not reasons
        if reasons:
            not_nominal[key] = reasons
        else:
            nominal.append(vehicle)
    return {"nominal_vehicles": nominal, "failsafe_vehicles": failsafe, "not_nominal": not_nominal,
            "success_conditions": {"every_vehicle_nominal": not not_nominal}}


def write_json(path: str, data: Any) -> None:
    """data as indented JSON, written atomically; non-finite numbers become null."""
    temporary = f"{path}.tmp{os.getpid()}"
    with open(temporary, "w", encoding="utf-8") as stream:
        json.dump(_json_ready(data), stream, indent=2, allow_nan=False)
        stream.write("\n")
    os.replace(temporary, path)


def _json_ready(value: Any) -> Any:
    if isinstance(value, dict):
        return {str(key): _json_ready(item) for key, item in value.items()}
    if isinstance(value, (list, tuple)):
        return [_json_ready(item) for item in value]
    if isinstance(value, (bool, np.bool_)):
        return bool(value)
    if isinstance(value, np.integer):
        return int(value)
    if isinstance(value, (float, np.floating)):
        return float(value) if math.isfinite(value) else None
    return value


def format_runtime_table(summary: Dict[str, Any]) -> str:
    """The loop health of a summary as a text table, one row per vehicle and loop."""
    rows = [("vehicle", "loop", "wake p50/p99/max us", "compute p50/p99/max us", "overruns/periods",
             "neighbour age p99 ms", "rejected")]

    def show(value: Optional[float]) -> str:
        return "-" if value is None else f"{value:.0f}"

    for vehicle, data in summary.get("vehicles", {}).items():
        for loop, stats in (data.get("loops") or {}).items():
            wake, compute = stats["wakeup_latency_us"], stats["compute_us"]
            age = data.get("neighbour_age_ms", {}).get("p99")
            last = loop == "law"
            rows.append((vehicle, f"{loop} {1e6 / stats['period_us']:.0f} Hz" if stats["period_us"] else loop,
                         "/".join(show(wake[key]) for key in ("p50", "p99", "max")),
                         "/".join(show(compute[key]) for key in ("p50", "p99", "max")),
                         f"{stats['overruns']}/{stats['periods']}",
                         f"{age:.1f}" if last and age is not None else "",
                         "" if not last or data.get("rejected_messages") is None else str(data["rejected_messages"])))
    widths = [max(len(row[column]) for row in rows) for column in range(len(rows[0]))]
    return "\n".join("  ".join(cell.ljust(width) for cell, width in zip(row, widths)).rstrip() for row in rows)
