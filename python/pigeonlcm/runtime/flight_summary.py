"""The flight summary of a distributed run (`pigeon-swarm launch`), written to DIR/summary.json
(docs/launch.md describes every key) from its log (flight_log.py): the same metrics as `simulate`
(analysis/metrics.py, on the plant's GROUND_TRUTH), the same plots and trajectories.npz, and the
runtime's own figures: per vehicle and loop the wake-up latency and compute time percentiles and
the overruns (LOOP_TIMING_<I>), neighbour-state ages and rejected messages (TELEMETRY_<I>), stale
motor commands (GROUND_TRUTH), and per channel the messages sent, received and lost, counted from
the senders' sequence numbers. Not a log's info (logs/info.py), which any LCM log has."""

from __future__ import annotations

import json
import math
import os
from collections import defaultdict
from typing import Any, Dict, List, Optional, TextIO

import numpy as np

from pigeonlcm.runtime.flight_log import (
    MODE_FORMATION,
    ON_GROUND_HEIGHT,
    REJECTION_COUNTERS,
    SUMMARY_FILE_NAME,
    TELEMETRY_COUNTERS,
    FlightLog,
    expected_channels,
    flight_result,
    mode_names,
    read_flight_log,
)
from pigeonlcm.runtime.flight_tracks import TelemetryTrack
from pigeonlcm.runtime.machine_stalls import describe_machine_stalls, read_machine_stalls
from pigeonlcm.scenario import Scenario

# -------------------------------------------------------------------------------------------------
# The runtime's own figures


def percentiles(values: Any, scale: float = 1.0) -> Dict[str, Optional[float]]:
    """p50, p99 and max of the finite values, times scale (None without any)."""
    values = np.asarray(values, dtype=float).ravel()
    values = values[np.isfinite(values)]
    if values.size == 0:
        return {"p50": None, "p99": None, "max": None, "samples": 0}
    return {
        "p50": float(np.percentile(values, 50)) * scale,
        "p99": float(np.percentile(values, 99)) * scale,
        "max": float(values.max()) * scale,
        "samples": int(values.size),
    }


def loop_statistics(message: Any) -> Dict[str, Dict[str, Any]]:
    """Per loop of one loop_timing_t (cumulative since the process started): wake-up latency and
    compute time p50/p99/max in microseconds, periods, overruns, skipped deadlines and the
    overrun fraction."""
    result = {}
    for statistics in message.loops[: int(message.loop_count)]:
        periods, overruns = int(statistics.periods), int(statistics.overruns)
        result[str(statistics.name)] = {
            "period_us": float(statistics.period_us),
            "wakeup_latency_us": {
                "p50": statistics.wake_latency_p50_us,
                "p99": statistics.wake_latency_p99_us,
                "max": statistics.wake_latency_max_us,
            },
            "compute_us": {
                "p50": statistics.compute_p50_us,
                "p99": statistics.compute_p99_us,
                "max": statistics.compute_max_us,
            },
            "periods": periods,
            "overruns": overruns,
            "skipped": int(statistics.skipped),
            "overrun_fraction": overruns / periods if periods else None,
        }
    return result


def telemetry_statistics(track: Optional[TelemetryTrack], vehicle: int) -> Dict[str, Any]:
    """Of one vehicle's telemetry (flight_tracks.TelemetryTrack; None: it sent none): the ages of
    its neighbours' states over the flight (ms; ages of neighbours never heard are left out), the
    modes it flew in (ticks per mode) and its final counters (accepted and rejected messages,
    sensor health)."""
    names = mode_names()
    last = track.last if track is not None else None
    failsafe_times = track.failsafe_times if track is not None else []
    modes: Dict[str, int] = defaultdict(int)
    for mode, ticks in track.modes.items() if track is not None else ():
        modes[names.get(mode, str(mode))] += ticks
    return {
        "telemetry_samples": track.samples if track is not None else 0,
        "neighbour_age_ms": track.neighbour_ages.percentiles(1000.0) if track is not None else percentiles(np.zeros(0)),
        # the roster's other vehicles whose state it never accepted (by every telemetry's ages)
        "never_heard": [
            other for other in range(int(last.vehicle_count)) if other != vehicle and other not in track.heard
        ]
        if last is not None
        else None,
        "modes": dict(modes),
        # Entries into the failsafe (hold or descend) seen at the law's 20 Hz ticks, the first one's
        # flight time, and the mode of the last telemetry (None without any).
        "failsafe": {"episodes": len(failsafe_times), "first_time_s": failsafe_times[0] if failsafe_times else None},
        "final_mode": names.get(int(last.mode), str(last.mode)) if last is not None else None,
        # getattr's 0: telemetry of version 1 (an older log) has no authentication counters
        "counters": {name: int(getattr(last, name, 0)) for name in TELEMETRY_COUNTERS} if last is not None else {},
        "rejected_messages": sum(int(getattr(last, name, 0)) for name in REJECTION_COUNTERS)
        if last is not None
        else None,
        "authentication_enabled": bool(getattr(last, "authentication_enabled", False)) if last is not None else None,
    }


def summarise_flight(
    log_path: str,
    scenario: Scenario,
    directory: str,
    seed: Optional[int] = None,
    processes: Optional[List[Dict[str, Any]]] = None,
    completed: bool = True,
    end_reason: str = "",
    plots: bool = True,
    vehicle_urls_logged: bool = True,
    authentication: Optional[Dict[str, Any]] = None,
    keys: Any = None,
    hosts: Optional[Dict[str, Any]] = None,
    findings: Optional[List[str]] = None,
    binding: Any = None,
) -> Dict[str, Any]:
    """Reads the log; writes summary.json, metrics.json, trajectories.npz and the plots into
    directory; returns the summary. processes: what the launcher knows of its children (name, role,
    vehicle, exit status, died_during_flight); vehicles whose process died during the flight are
    left out of `surviving_metrics`. authentication: FlightKeys.describe() of the flight; keys: its
    AuthenticationKeys, with which only authentic messages count on the authenticated channels.
    hosts: HostNetwork.describe() of a flight on several hosts (None on one). findings: what the
    launcher found wrong with the keys while it flew (a process whose heartbeats never verified).
    binding: the launcher's FlightBinding (flight_binding.py), so that with keys only this flight's
    own authentic messages count (a recording of another flight with the same keys does not)."""
    from pigeonlcm.analysis.plots import save_plots
    from pigeonlcm.scenario.conversion import law_parameter

    processes = list(processes or [])
    failed = sorted(
        {
            int(process["vehicle"])
            for process in processes
            if process.get("vehicle") is not None and process.get("died_during_flight")
        }
    )
    surviving = [vehicle for vehicle in range(scenario.vehicle_count) if vehicle not in failed]
    flight = read_flight_log(
        log_path, scenario.vehicle_count, keys, binding, scenario=scenario, metric_groups={"surviving": surviving}
    )
    # Vehicles the launcher found alive but silent (no heartbeat): vehicle -> flight time it noticed.
    silent = {
        int(process["vehicle"]): float(process["heartbeat_lost_at"])
        for process in processes
        if process.get("vehicle") is not None and process.get("heartbeat_lost_at") is not None
    }
    plant_timing = flight.loop_timing.get(-1)
    summary: Dict[str, Any] = {
        "scenario": scenario.name,
        "vehicle_count": scenario.vehicle_count,
        "duration_s": scenario.duration_s,
        "seed": scenario.seed if seed is None else seed,
        "completed": bool(completed),
        "end_reason": end_reason,
        "authentication": authentication,
        "flight_binding": binding.describe() if binding is not None and keys is not None else None,
        "flown_seconds": float(flight.times[-1]) if len(flight.times) else 0.0,
        "ground_truth_samples": int(flight.ground_truth_samples),
        "stored_sample_stride": int(flight.stored_sample_stride),
        "metrics": None,
        "failed_vehicles": failed,
        "surviving_metrics": None,
        "vehicles": {},
        "plant": {
            "loops": loop_statistics(plant_timing) if plant_timing is not None else None,
            "realtime": flight.realtime.get(-1),
        },
        "channels": {name: counter.statistics() for name, counter in sorted(flight.channels.items())},
        "missing_channels": sorted(
            set(expected_channels(scenario.vehicle_count, vehicle_urls_logged)) - set(flight.channels)
        ),
        "neighbour_state_latency_ms": flight.neighbour_latencies.percentiles(1000.0),
        "commands": [
            {"log_utime": utime, "sender_id": sender, "command": name} for utime, sender, name in flight.commands
        ],
        "processes": processes,
        "machine_stalls": read_machine_stalls(directory),
        "hosts": hosts,
    }
    truth = flight.last_truth
    for vehicle in range(scenario.vehicle_count):
        timing = flight.loop_timing.get(vehicle)
        entry = {
            "loops": loop_statistics(timing) if timing is not None else None,
            "realtime": flight.realtime.get(vehicle),
            **telemetry_statistics(flight.telemetry.get(vehicle), vehicle),
        }
        if truth is not None and vehicle < int(truth.vehicle_count):
            entry["plant"] = {
                "stale_motor_episodes": int(truth.stale_motor_episodes[vehicle]),
                "motor_commands_received": int(truth.motor_commands_received[vehicle]),
                "motor_commands_rejected": int(truth.motor_commands_rejected[vehicle]),
                "final_motor_state": int(truth.motor_state[vehicle]),
            }
        summary["vehicles"][str(vehicle)] = entry
    summary["authentication_problems"] = list(findings or []) + wrong_key_suspects(flight, scenario.vehicle_count)
    summary["clock_offsets_ms"] = clock_offsets(flight, scenario.vehicle_count)
    summary.update(flight_health(summary["vehicles"], flight, failed, silent))
    summary["hearing"] = hearing(summary["vehicles"], hosts)
    if len(flight.times):
        result = flight_result(flight, scenario, seed)
        if not summary["success_conditions"]["every_vehicle_nominal"]:
            result.metrics["success"] = False  # metrics.json too: a grounded swarm is no success
        summary["metrics"] = result.metrics
        if failed and surviving:
            summary["surviving_metrics"] = flight_result(flight, scenario, seed, "surviving").metrics
        write_json(os.path.join(directory, "metrics.json"), result.metrics)
        np.savez_compressed(os.path.join(directory, "trajectories.npz"), **result.arrays())
        if plots:
            save_plots(
                result,
                directory,
                collision_trigger_distance=law_parameter(scenario, "R_c"),
                avoidance_radius=law_parameter(scenario, "R_o"),
            )
    metrics_success = bool(summary["metrics"] and summary["metrics"].get("success"))
    summary["success_conditions"]["metrics"] = metrics_success
    summary["success"] = bool(completed) and metrics_success and summary["success_conditions"]["every_vehicle_nominal"]
    write_json(os.path.join(directory, SUMMARY_FILE_NAME), summary)
    return summary


# A sender of the roster none of whose states verified, after at least this many: flying with
# another swarm key (or none), not a forger beside the genuine vehicle (whose own states verify).
WRONG_KEY_MIN_STATES = 5
CLOCK_OFFSET_WARNING_MS = 500.0


def wrong_key_suspects(flight: FlightLog, vehicle_count: int) -> List[str]:
    """ "vehicle 3: 20 of 20 states with bad tags - wrong swarm key?" for each such sender."""
    counter = flight.channels.get("NEIGHBOUR_STATE")
    found = []
    for sender, verdicts in sorted((counter.verdicts_by_sender if counter else {}).items(), key=lambda item: item[0]):
        total = sum(verdicts.values())
        if not isinstance(sender, int) or not 0 <= sender < vehicle_count or verdicts.get("authentic", 0):
            continue
        if total >= WRONG_KEY_MIN_STATES and verdicts.get("bad tag", 0):
            found.append(f"vehicle {sender}: {verdicts['bad tag']} of {total} states with bad tags - wrong swarm key?")
        elif total >= WRONG_KEY_MIN_STATES:
            found.append(f"vehicle {sender}: {total} states without a tag - flying with --no-auth?")
    for vehicle in range(vehicle_count):
        telemetry = flight.channels.get(f"TELEMETRY_{vehicle}")
        if telemetry is not None and not telemetry.sequences and telemetry.not_authentic >= WRONG_KEY_MIN_STATES:
            found.append(
                f"vehicle {vehicle}: {telemetry.not_authentic} of {telemetry.events} telemetry messages with bad "
                "tags - wrong swarm key?"
            )
    return found


def clock_offsets(flight: FlightLog, vehicle_count: int) -> Dict[str, Any]:
    """Each vehicle's stream clock against its neighbours' wall clocks, as they measured it
    (telemetry's neighbour_clock_offset_ms, the median over the others' last telemetry; the
    smallest one-way delay included), and a warning for those off by more than 0.5 s."""
    measured: Dict[int, List[float]] = defaultdict(list)
    for vehicle, track in flight.telemetry.items():
        last = track.last
        offsets = getattr(last, "neighbour_clock_offset_ms", None)
        if offsets is None:
            continue
        for other in range(min(vehicle_count, len(offsets))):
            if other != vehicle and math.isfinite(offsets[other]):
                measured[other].append(float(offsets[other]))
    medians = {str(vehicle): float(np.median(values)) for vehicle, values in sorted(measured.items())}
    warnings = [
        f"vehicle {vehicle}: its clock is {abs(offset) / 1000.0:.2f} s {'ahead of' if offset > 0 else 'behind'} "
        "its neighbours' (freshness is judged per stream on each sender's clock; docs/security.md)"
        for vehicle, offset in medians.items()
        if abs(offset) > CLOCK_OFFSET_WARNING_MS
    ]
    return {"by_vehicle": medians, "warnings": warnings}


def flight_health(
    vehicles: Dict[str, Dict[str, Any]],
    flight: FlightLog,
    failed: List[int],
    silent: Optional[Dict[int, float]] = None,
) -> Dict[str, Any]:
    """Which vehicles flew the whole flight normally. Adds to each vehicle entry `final_height_m`
    (ground truth), `on_ground_at_end` and `nominal`: no failsafe episode, last telemetry in
    MODE_FORMATION, airborne at the end, its process alive and never without heartbeats (silent:
    vehicle -> the flight time the launcher found its heartbeat missing). Returns the summary's
    `nominal_vehicles`, `failsafe_vehicles`, `not_nominal` (vehicle -> reasons) and
    `success_conditions`."""
    nominal, failsafe, not_nominal = [], [], {}
    for key, entry in vehicles.items():
        vehicle = int(key)
        height = (
            float(flight.positions[-1, vehicle, 2]) if len(flight.times) and vehicle < flight.vehicle_count else None
        )
        entry["final_height_m"] = height
        entry["on_ground_at_end"] = height is not None and height < ON_GROUND_HEIGHT
        reasons = []
        if entry["failsafe"]["episodes"]:
            failsafe.append(vehicle)
            reasons.append(
                f"failsafe {entry['failsafe']['episodes']}x from t = {entry['failsafe']['first_time_s']:.1f} s"
            )
        if entry["final_mode"] is None:
            reasons.append("no telemetry")
        elif entry["final_mode"] != mode_names().get(MODE_FORMATION, str(MODE_FORMATION)):
            reasons.append(f"final mode {entry['final_mode']}")
        if entry["on_ground_at_end"]:
            reasons.append(f"on the ground at the end (z = {height:.2f} m)")
        if vehicle in failed:
            reasons.append("process died")
        if silent and vehicle in silent:
            reasons.append(f"no heartbeat at t = {silent[vehicle]:.1f} s")
        entry["nominal"] = not reasons
        if reasons:
            not_nominal[key] = reasons
        else:
            nominal.append(vehicle)
    return {
        "nominal_vehicles": nominal,
        "failsafe_vehicles": failsafe,
        "not_nominal": not_nominal,
        "success_conditions": {"every_vehicle_nominal": not not_nominal},
    }


def hearing(vehicles: Dict[str, Dict[str, Any]], hosts: Optional[Dict[str, Any]] = None) -> Dict[str, Any]:
    """Who heard whom, by the vehicles' own telemetry: `every_vehicle_heard_every_other`,
    `never_heard` (vehicle -> the others it never accepted a state of; a vehicle without telemetry
    heard nobody) and, on several hosts, `pairs_across_hosts` (ordered pairs of vehicles on
    different hosts) and `heard_across_hosts` (of them, those where the first heard the second)."""
    never = {key: entry["never_heard"] for key, entry in vehicles.items() if entry.get("never_heard") != []}
    never = {key: value if value is not None else "no telemetry" for key, value in never.items()}
    result: Dict[str, Any] = {"every_vehicle_heard_every_other": not never, "never_heard": never}
    if hosts is not None:
        host_of = {vehicle: entry["host"] for entry in hosts["hosts"] for vehicle in entry["vehicles"]}
        pairs = [(i, j) for i in host_of for j in host_of if host_of[i] != host_of[j]]
        deaf = {(int(key), j) for key, value in never.items() for j in (value if isinstance(value, list) else host_of)}
        result["pairs_across_hosts"] = len(pairs)
        result["heard_across_hosts"] = sum(1 for pair in pairs if pair not in deaf)
    return result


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
    rows = [
        (
            "vehicle",
            "loop",
            "wake p50/p99/max us",
            "compute p50/p99/max us",
            "overruns/periods",
            "neighbour age p99 ms",
            "rejected",
        )
    ]

    def show(value: Optional[float]) -> str:
        return "-" if value is None else f"{value:.0f}"

    for vehicle, data in summary.get("vehicles", {}).items():
        for loop, stats in (data.get("loops") or {}).items():
            wake, compute = stats["wakeup_latency_us"], stats["compute_us"]
            age = data.get("neighbour_age_ms", {}).get("p99")
            last = loop == "law"
            rows.append(
                (
                    vehicle,
                    f"{loop} {1e6 / stats['period_us']:.0f} Hz" if stats["period_us"] else loop,
                    "/".join(show(wake[key]) for key in ("p50", "p99", "max")),
                    "/".join(show(compute[key]) for key in ("p50", "p99", "max")),
                    f"{stats['overruns']}/{stats['periods']}",
                    f"{age:.1f}" if last and age is not None else "",
                    "" if not last or data.get("rejected_messages") is None else str(data["rejected_messages"]),
                )
            )
    widths = [max(len(row[column]) for row in rows) for column in range(len(rows[0]))]
    return "\n".join("  ".join(cell.ljust(width) for cell, width in zip(row, widths)).rstrip() for row in rows)


def print_summary(summary: Dict[str, Any], stream: TextIO) -> None:
    from pigeonlcm.analysis.metrics import format_metrics_table

    if summary.get("metrics"):
        stream.write(format_metrics_table(summary["metrics"]) + "\n")
    stream.write(format_runtime_table(summary) + "\n")
    latency = summary.get("neighbour_state_latency_ms") or {}
    if latency.get("p50") is not None:
        stream.write(
            f"NEIGHBOUR_STATE age on arrival at the logger p50 {latency['p50']:.3f} ms, p99 {latency['p99']:.3f} ms\n"
        )
    lost = {name: data["lost"] for name, data in summary.get("channels", {}).items() if data.get("lost")}
    stream.write("messages lost: " + (", ".join(f"{name} {count}" for name, count in lost.items()) or "none") + "\n")
    stream.write(describe_machine_stalls(summary.get("machine_stalls")) + "\n")
