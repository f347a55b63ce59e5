"""A long distributed flight's log and the launcher's memory (issue 24). Printed, never asserted.

It flies `pigeon-swarm launch --vehicles N --duration S --log shared --realtime --key-dir KEYS` in a
network namespace of its own (defaults: 8 vehicles, 600 s) and prints

- the log's size, its bytes per second of flight and per message of each channel, beside what each
  message took before its type was sized by its content (ground_truth_t version 2, obstacle_list_t
  version 2, controller_telemetry_t version 3: the same content in 64 fixed slots; loop_timing_t
  version 2: every histogram's 1001 bins);
- the launcher's peak resident memory (VmHWM of its process, polled until it exits; the summary
  of the log runs inside it at the end);
- the summary's own peak memory on the first quarter, half and the whole of the log, each in a
  new process (summarise_flight, plots included, the flight's keys and binding), and a straight
  line through them extrapolated to a flight of one hour, with the log's size at that length.

    sudo .venv/bin/python benchmarks/long_flight_benchmark.py                 # 8 vehicles, 10 minutes
    sudo .venv/bin/python benchmarks/long_flight_benchmark.py --duration 60   # a quick look
    sudo .venv/bin/python benchmarks/long_flight_benchmark.py --summarise-only DIR   # a DIR flown before
    sudo .venv/bin/python benchmarks/long_flight_benchmark.py --no-extrapolation     # the flight alone
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import textwrap
import time
from collections import defaultdict
from typing import Optional

import numpy as np

from pigeonlcm.messages.event_log import LogWriter, read_log
from pigeonlcm.runtime.netns import NetworkNamespace, namespace_unavailable_reason

# Each changed type, and the fixed-slot version logs held before.
BEFORE_TYPES = {
    "pigeon_msgs.ground_truth_t": "ground_truth_v2_t",
    "pigeon_msgs.obstacle_list_t": "obstacle_list_v2_t",
    "pigeon_msgs.controller_telemetry_t": "controller_telemetry_v3_t",
    "pigeon_msgs.loop_timing_t": "loop_timing_v2_t",  # 3 loops of 1001 bins each, whatever was in use
}
SUMMARISE = textwrap.dedent("""
    import dataclasses, json, resource, sys
    from pigeonlcm import _core
    from pigeonlcm.runtime.flight_binding import FlightBinding
    from pigeonlcm.runtime.flight_summary import summarise_flight
    from pigeonlcm.scenario import Scenario
    log, run_directory, keys_directory, out, budget = sys.argv[1:6]
    summary = json.load(open(run_directory + "/summary.json"))
    described = summary["flight_binding"]
    offsets = {name: int(round(value * 1000.0)) for name, value in described["clock_offsets_ms"].items()}
    binding = FlightBinding(int(described["launch_utime"]), offsets, int(round(described["margin_ms"] * 1000.0)))
    keys = _core.load_authentication_keys(keys_directory, True)
    scenario = Scenario.from_file(run_directory + "/scenario.yaml")
    if budget != "scenario":
        scenario = dataclasses.replace(scenario, record_budget_mb=float(budget))
    again = summarise_flight(log, scenario, out, keys=keys, binding=binding, authentication=summary["authentication"])
    print(json.dumps({"peak_kb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss,
                      "ground_truth_samples": again["ground_truth_samples"],
                      "stored_sample_stride": again["stored_sample_stride"],
                      "record_budget_mb": scenario.record_budget_mb,
                      "metrics": again["metrics"]}))
""")


def peak_kb(pid: int) -> int:
    try:
        with open(f"/proc/{pid}/status") as stream:
            for line in stream:
                if line.startswith("VmHWM:"):
                    return int(line.split()[1])
    except OSError:
        pass
    return 0


def fly(arguments, out: str, keys: str) -> dict:
    with NetworkNamespace() as namespace:
        command = [sys.executable, "-m", "pigeonlcm.cli", "launch", "--vehicles", str(arguments.vehicles)]
        command += ["--duration", str(arguments.duration), "--log", "shared", "--realtime", "--key-dir", keys]
        command += ["--out", out]
        started = time.monotonic()
        # Its output into a file, read after: a pipe read only at the end fills and stops the launcher.
        with open(out + ".stderr", "w") as stderr:
            process = namespace.popen(command, stdout=subprocess.DEVNULL, stderr=stderr)
            peak = 0
            while process.poll() is None:
                peak = max(peak, peak_kb(process.pid))
                time.sleep(0.5)
    if process.returncode not in (0, 1):  # 1: a vehicle not nominal, reported by the summary
        with open(out + ".stderr") as stream:
            sys.exit(f"launch exited with {process.returncode}:\n{stream.read()[-4000:]}")
    return {"launcher_peak_kb": peak, "wall_s": time.monotonic() - started}


def channel_sizes(log: str):
    """Per channel: messages, bytes of their payloads, and the type of the first."""
    from pigeonlcm.messages.types import default_registry

    registry = default_registry()
    counts, sizes, types = defaultdict(int), defaultdict(int), {}
    for event in read_log(log):
        counts[event.channel] += 1
        sizes[event.channel] += len(event.data)
        if event.channel not in types:
            found = registry.lookup(event.data)
            types[event.channel] = found.name if found else "?"
    return counts, sizes, types


def before_size(type_name: str, after: float) -> float:
    """What a message of this channel took before: the fixed size of the older version, or the same."""
    import pigeon_msgs

    older = BEFORE_TYPES.get(type_name)
    if older is None:
        return after
    message = getattr(pigeon_msgs, older)()
    message.auth_tag = bytes(32)
    return float(len(message.encode()))


def prefix(log: str, seconds: float, path: str) -> None:
    """The events of the log's first `seconds` (by log time) into path."""
    with LogWriter(path) as writer:
        first = None
        for event in read_log(log):
            first = event.timestamp if first is None else first
            if event.timestamp - first > seconds * 1e6:
                break
            writer.write_event(event, keep_event_number=True)


def summarise(log: str, run: str, keys: str, budget_mb: Optional[float]) -> dict:
    budget = "scenario" if budget_mb is None else repr(budget_mb)
    with tempfile.TemporaryDirectory() as out:
        completed = subprocess.run(
            [sys.executable, "-c", SUMMARISE, log, run, keys, out, budget], capture_output=True, text=True, check=False
        )
    if completed.returncode != 0:
        sys.exit(f"summary failed:\n{completed.stderr[-4000:]}")
    return json.loads(completed.stdout.strip().splitlines()[-1])


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--vehicles", type=int, default=8)
    parser.add_argument("--duration", type=float, default=600.0)
    parser.add_argument("--summarise-only", metavar="DIR", help="a directory this benchmark flew before")
    parser.add_argument("--no-extrapolation", action="store_true", help="no summaries of parts of the log")
    parser.add_argument(
        "--record-budget-mb",
        type=float,
        default=None,
        help="the summaries' record budget (default: the scenario's record_budget_mb)",
    )
    arguments = parser.parse_args()
    reason = namespace_unavailable_reason()
    if reason and not arguments.summarise_only:
        sys.exit(f"needs network namespaces: {reason}")

    directory = arguments.summarise_only or tempfile.mkdtemp(prefix="long-flight-")
    run, keys = os.path.join(directory, "run"), os.path.join(directory, "keys")
    flown = {}
    if not arguments.summarise_only:
        subprocess.run([sys.executable, "-m", "pigeonlcm.cli", "keygen", keys], check=True, capture_output=True)
        flown = fly(arguments, run, keys)
        with open(os.path.join(directory, "flown.json"), "w") as stream:
            json.dump(flown, stream)
    elif os.path.exists(os.path.join(directory, "flown.json")):
        with open(os.path.join(directory, "flown.json")) as stream:
            flown = json.load(stream)
    log = os.path.join(run, "flight.lcmlog")
    summary = json.load(open(os.path.join(run, "summary.json")))
    flight_s = float(summary["flown_seconds"])
    log_bytes = os.path.getsize(log)
    print(f"{summary['vehicle_count']} vehicles, {flight_s:.0f} s flown, success {summary['success']}, in {directory}")
    print(
        f"log: {log_bytes / 1e6:.1f} MB ({log_bytes / flight_s / 1e3:.1f} kB/s of flight; 1 hour: {log_bytes / flight_s * 3600 / 1e9:.2f} GB)"
    )
    if flown:
        print(f"launcher peak memory (VmHWM, the summary included): {flown['launcher_peak_kb'] / 1024:.0f} MB")

    counts, sizes, types = channel_sizes(log)
    print(f"{'channel':<20} {'type':<36} {'messages':>9} {'bytes/msg':>10} {'before':>9}")
    total_before = 0.0
    for channel in sorted(counts, key=lambda name: -sizes[name]):
        after = sizes[channel] / counts[channel]
        before = before_size(types[channel], after)
        total_before += before * counts[channel]
        print(f"{channel:<20} {types[channel]:<36} {counts[channel]:>9} {after:>10.0f} {before:>9.0f}")
    print(
        f"payloads {sum(sizes.values()) / 1e6:.1f} MB; the same messages at their sizes before: {total_before / 1e6:.1f} MB"
    )

    if arguments.no_extrapolation:
        return 0
    peaks, strides = [], []
    for fraction in (0.25, 0.5, 1.0):
        path = log if fraction == 1.0 else os.path.join(directory, f"prefix-{fraction}.lcmlog")
        if fraction < 1.0:
            prefix(log, fraction * flight_s, path)
        measured = summarise(path, run, keys, arguments.record_budget_mb)
        peaks.append((measured["ground_truth_samples"] / 50.0, measured["peak_kb"] / 1024.0))
        strides.append(measured["stored_sample_stride"])
        print(
            f"summary of the first {fraction:.0%}: {peaks[-1][0]:.0f} s of flight, peak {peaks[-1][1]:.0f} MB "
            f"(record budget {measured['record_budget_mb']:g} MB, every {strides[-1]}. sample stored)"
        )
        if fraction < 1.0:
            os.remove(path)
    seconds, megabytes = np.array(peaks).T
    slope, intercept = np.polyfit(seconds, megabytes, 1)
    if max(strides) == 1:
        print(
            f"summary peak below the record budget: {intercept:.0f} MB + {slope * 60:.1f} MB per minute of flight "
            "(beyond the budget the record stops growing)"
        )
    else:
        print(f"summary peak with the record at its budget: {megabytes.min():.0f}-{megabytes.max():.0f} MB")
    return 0


if __name__ == "__main__":
    sys.exit(main())
