"""How many vehicles the distributed runtime flies in real time on this machine, and the LCM
one-hop latency of neighbour state. Reported, never asserted.

For each vehicle count N (ascending) it runs `pigeon-swarm launch --vehicles N` on the default
scenario (the paper's square, grown to an N-gon with the square's 5 m spacing) inside a private
network namespace, and reads the run's summary.json:

- real time: the plant's flight clock reached the duration with no skipped physics deadline, the
  flight took no more wall time than its duration plus 2 %, every vehicle flew in formation mode
  throughout (no sensor-silence failsafe), and the neighbours' states stayed fresh (age at the law's
  tick p99 < 100 ms, the tests' budget): loops that keep time on stale data are not real time;
- overruns: of every vehicle's three loops together (rate 250 Hz, attitude 50 Hz, law 20 Hz), the
  fraction of periods whose body ended after the next deadline; the plant's 1 kHz physics loop is
  reported beside it, and so are the CPU cores the runtime used (the user + system time of the
  plant, the vehicles and the logger over the flight's wall time), the CPU time of one vehicle
  process per second of flight (`veh ms/s`), the 1-minute load average after the flight, and the
  messages the logger missed.

The largest N that is real time with fewer than 0.1 % vehicle-loop overruns is the answer. With
--realtime the launcher's stall witness (SCHED_DEADLINE) runs too; a count whose flight the machine
itself disturbed (summary machine_stalls.disturbed) is flown again (--flights-when-disturbed, default 3 in all), and
every flight is printed with the largest stall the witness saw. While a
run flies, a probe publishes a neighbour_state_t-sized message on channel LATENCY_PROBE at 20 Hz with
its send time in utime; the logger's receive timestamps give the one-hop latency (send to kernel
receive on the loopback, under the load of the run) next to NEIGHBOUR_STATE's own age on arrival.

    sudo .venv/bin/python benchmarks/runtime_scaling.py                      # 4 8 16 24 32 40 48
    sudo .venv/bin/python benchmarks/runtime_scaling.py --counts 32 --duration 30 --realtime
    sudo .venv/bin/python benchmarks/runtime_scaling.py --counts 32 --duration 30 --realtime --no-auth

Flights are authenticated (launch's default, docs/security.md) unless --no-auth.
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

import numpy as np

from pigeonlcm.runtime.bus import DEFAULT_LCM_URL
from pigeonlcm.runtime.flight_log import LOG_FILE_NAME
from pigeonlcm.runtime.flight_summary import percentiles
from pigeonlcm.runtime.netns import NetworkNamespace, namespace_unavailable_reason

OVERRUN_BUDGET = 0.001
WALL_TIME_SLACK = 0.02
NEIGHBOUR_AGE_BUDGET_MS = 100.0

PROBE = textwrap.dedent("""
    import sys, time, lcm, pigeon_msgs
    bus = lcm.LCM(sys.argv[1])
    deadline = time.monotonic() + float(sys.argv[2])
    sequence = 0
    message = pigeon_msgs.neighbour_state_t()
    message.sender_id, message.auth_tag = -9, bytes(32)
    while time.monotonic() < deadline:
        message.sequence = sequence
        message.utime = int(time.time() * 1e6)
        bus.publish("LATENCY_PROBE", message.encode())
        sequence += 1
        time.sleep(0.05)
""")


def python_path() -> str:
    import pigeon_msgs
    import pigeonlcm

    entries = [os.path.dirname(os.path.dirname(module.__file__)) for module in (pigeonlcm, pigeon_msgs)]
    if os.environ.get("PYTHONPATH"):
        entries.append(os.environ["PYTHONPATH"])
    return os.pathsep.join(dict.fromkeys(entries))


def probe_latencies(log_path: str) -> np.ndarray:
    import pigeon_msgs
    from pigeonlcm.messages.event_log import read_log

    latencies = []
    for event in read_log(log_path):
        if event.channel == "LATENCY_PROBE":
            latencies.append((event.timestamp - pigeon_msgs.neighbour_state_t.decode(event.data).utime) * 1e-6)
    return np.asarray(latencies)


def fly(count: int, duration: float, realtime: bool, log: str, directory: str, authenticate: bool = True) -> dict:
    environment = dict(os.environ, PYTHONPATH=python_path())
    arguments = [
        sys.executable,
        "-m",
        "pigeonlcm.cli",
        "launch",
        "--vehicles",
        str(count),
        "--duration",
        str(duration),
        "--no-plots",
        "--log",
        log,
        "--out",
        directory,
    ]
    if realtime:
        arguments.append("--realtime")
    if not authenticate:
        arguments.append("--no-auth")
    flight_wall_time = None
    with NetworkNamespace() as namespace:
        launcher = namespace.popen(
            arguments, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True, env=environment
        )
        flight_started = None
        probe = None
        lines = []
        for line in launcher.stderr:
            lines.append(line)
            if "every process is up: start" in line and probe is None:
                flight_started = time.monotonic()
                probe = namespace.popen([sys.executable, "-c", PROBE, DEFAULT_LCM_URL, str(duration)], env=environment)
            if "ended:" in line and flight_started is not None:
                flight_wall_time = time.monotonic() - flight_started
        code = launcher.wait()
        if probe is not None:
            probe.wait()
    summary_path = os.path.join(directory, "summary.json")
    if not os.path.exists(summary_path):
        return {"vehicles": count, "error": f"launcher exited {code} without a summary: {''.join(lines[-5:])}"}
    summary = json.load(open(summary_path))
    periods = overruns = 0
    worst_wake_p99 = worst_compute_p99 = 0.0
    for data in summary["vehicles"].values():
        for loop in (data["loops"] or {}).values():
            periods += loop["periods"]
            overruns += loop["overruns"]
            worst_wake_p99 = max(worst_wake_p99, loop["wakeup_latency_us"]["p99"] or 0.0)
            worst_compute_p99 = max(worst_compute_p99, loop["compute_us"]["p99"] or 0.0)
    physics = (summary["plant"]["loops"] or {}).get("physics", {})
    ages = [
        data["neighbour_age_ms"]["p99"]
        for data in summary["vehicles"].values()
        if data["neighbour_age_ms"]["p99"] is not None
    ]
    lost = sum(channel["lost"] or 0 for channel in summary["channels"].values())
    sent = sum(channel["sent"] or 0 for channel in summary["channels"].values())
    wall = flight_wall_time
    # The plant's, the vehicles' and the logger's CPU time (the launcher reaps them with wait4), not the witness's.
    cpu_seconds = sum(process["cpu_seconds"] or 0.0 for process in summary["processes"] if process["role"] != "witness")
    vehicle_cpu_seconds = sum(
        process["cpu_seconds"] or 0.0 for process in summary["processes"] if process["role"] == "vehicle"
    )
    in_formation = all(set(data["modes"]) <= {"waiting", "formation"} for data in summary["vehicles"].values())
    fresh = bool(ages) and max(ages) < NEIGHBOUR_AGE_BUDGET_MS
    reasons = [
        text
        for failed, text in (
            (
                summary["flown_seconds"] < duration - 0.05,
                f"flew {summary['flown_seconds']:.1f} s; the launcher said: "
                + " | ".join(line.strip() for line in lines if line.startswith("pigeon-swarm launch:"))[-600:],
            ),
            (physics.get("skipped", 1) != 0, f"plant skipped {physics.get('skipped')} physics deadlines"),
            (wall is None or wall > duration * (1 + WALL_TIME_SLACK) + 1.0, f"took {wall} s of wall time"),
            (
                not in_formation,
                "a vehicle left formation mode: "
                + ", ".join(
                    f"{vehicle} {sorted(data['modes'])}"
                    for vehicle, data in summary["vehicles"].items()
                    if not set(data["modes"]) <= {"waiting", "formation"}
                ),
            ),
            (not fresh, f"neighbour age p99 {max(ages) if ages else None} ms"),
        )
        if failed
    ]
    real_time = not reasons
    fraction = overruns / periods if periods else None
    probe = percentiles(probe_latencies(os.path.join(directory, LOG_FILE_NAME)), 1000.0)
    return {
        "vehicles": count,
        "exit_code": code,
        "real_time": bool(real_time),
        "not_real_time_because": reasons,
        "cpu_cores_used": cpu_seconds / wall if wall else None,
        "cpu_seconds": {process["name"]: process["cpu_seconds"] for process in summary["processes"]},
        # CPU time of one vehicle process per second of flight (its whole life over the flight's wall
        # time): what a vehicle costs, less dependent on the machine's load than real-time verdicts.
        "vehicle_cpu_ms_per_vehicle_second": 1000.0 * vehicle_cpu_seconds / count / wall if wall else None,
        "load_average_after": os.getloadavg()[0],
        "flight_wall_time_s": wall,
        "flown_s": summary["flown_seconds"],
        "vehicle_loop_overrun_fraction": fraction,
        "vehicle_loop_overruns": overruns,
        "vehicle_loop_periods": periods,
        "worst_wake_p99_us": worst_wake_p99,
        "worst_compute_p99_us": worst_compute_p99,
        "plant_physics_overrun_fraction": physics.get("overrun_fraction"),
        "plant_physics_wake_p99_us": (physics.get("wakeup_latency_us") or {}).get("p99"),
        "plant_physics_skipped": physics.get("skipped"),
        "neighbour_age_p99_ms": max(ages) if ages else None,
        "messages_lost": lost,
        "messages_sent": sent,
        "one_hop_latency_ms": probe,
        "neighbour_state_age_on_arrival_ms": summary["neighbour_state_latency_ms"],
        "min_separation_m": (summary["metrics"] or {}).get("min_inter_vehicle_distance_m"),
        "collisions": (summary["metrics"] or {}).get("collisions"),
        "machine_stalls": summary.get("machine_stalls"),
        "machine_disturbed": bool((summary.get("machine_stalls") or {}).get("disturbed")),
        "passes": bool(real_time) and fraction is not None and fraction < OVERRUN_BUDGET,
    }


def show(value, pattern="{:.3f}") -> str:
    return "-" if value is None else pattern.format(value)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--counts", type=int, nargs="+", default=[4, 8, 16, 24, 32, 40, 48])
    parser.add_argument("--duration", type=float, default=20.0, help="seconds of flight per count")
    parser.add_argument("--realtime", action="store_true", help="pass --realtime (SCHED_FIFO, mlockall)")
    parser.add_argument(
        "--log",
        choices=("all", "shared"),
        default="all",
        help="what the logger records (launch --log): all URLs, or the shared one only",
    )
    parser.add_argument("--keep-going", action="store_true", help="try every count even after one fails")
    parser.add_argument(
        "--flights-when-disturbed",
        type=int,
        default=3,
        metavar="K",
        help="with --realtime: fly a count up to K times while the stall witness says the machine "
        "itself disturbed (machine_stalls.disturbed; every flight is printed; default 3)",
    )
    parser.add_argument(
        "--no-auth", action="store_true", help="fly unauthenticated (launch --no-auth), to compare the cost"
    )
    parser.add_argument("--json", metavar="FILE", help="also write the results as JSON")
    arguments = parser.parse_args()
    reason = namespace_unavailable_reason()
    if reason:
        print(f"runtime_scaling: {reason}", file=sys.stderr)
        return 2
    print(
        f"{os.cpu_count()} cores, load average {os.getloadavg()[0]:.1f}; {arguments.duration:g} s per run; "
        f"{'--realtime' if arguments.realtime else 'ordinary scheduling'}; "
        f"{'unauthenticated' if arguments.no_auth else 'authenticated'}; logging {arguments.log}; overrun budget "
        f"{OVERRUN_BUDGET:.1%} of the vehicles' loop periods"
    )
    print(
        f"{'N':>3} {'real time':>9} {'overruns':>9} {'wake p99':>9} {'compute p99':>11} {'plant ovr':>9} "
        f"{'cores':>5} {'veh ms/s':>8} {'load':>5} {'age p99':>8} {'lost':>6} {'hop p50/p99 ms':>15} {'arrival age p50/p99 ms':>22} "
        f"{'min sep':>7} {'machine stall':>13}"
    )
    results = []
    largest = None
    for count in sorted(arguments.counts):
        for _ in range(max(arguments.flights_when_disturbed, 1)):
            with tempfile.TemporaryDirectory(prefix=f"scaling-{count}-") as directory:
                result = fly(
                    count, arguments.duration, arguments.realtime, arguments.log, directory, not arguments.no_auth
                )
            results.append(result)
            report(count, result)
            if not result.get("machine_disturbed"):
                break
        if result.get("passes"):
            largest = count
        elif not arguments.keep_going:
            break
    print(
        f"largest N in real time with < {OVERRUN_BUDGET:.1%} overruns: {largest if largest is not None else 'none'}"
        " (judged on the last flight of each count)"
    )
    if arguments.json:
        with open(arguments.json, "w", encoding="utf-8") as stream:
            json.dump({"duration_s": arguments.duration, "results": results, "largest": largest}, stream, indent=2)
    return 0


def report(count: int, result: dict) -> None:
    if "error" in result:
        print(f"{count:>3} {result['error']}")
        return
    hop, arrival = result["one_hop_latency_ms"], result["neighbour_state_age_on_arrival_ms"]
    print(
        f"{count:>3} {'yes' if result['real_time'] else 'no':>9} "
        f"{show(result['vehicle_loop_overrun_fraction'], '{:.3%}'):>9} "
        f"{show(result['worst_wake_p99_us'], '{:.0f} us'):>9} "
        f"{show(result['worst_compute_p99_us'], '{:.0f} us'):>11} "
        f"{show(result['plant_physics_overrun_fraction'], '{:.2%}'):>9} "
        f"{show(result['cpu_cores_used'], '{:.2f}'):>5} "
        f"{show(result['vehicle_cpu_ms_per_vehicle_second'], '{:.1f}'):>8} {result['load_average_after']:>5.1f} "
        f"{show(result['neighbour_age_p99_ms'], '{:.1f}'):>8} {result['messages_lost']:>6} "
        f"{show(hop['p50'])}/{show(hop['p99']):>7} {show(arrival['p50']):>13}/{show(arrival['p99']):>8} "
        f"{show(result['min_separation_m'], '{:.2f}'):>7} "
        f"{show((result['machine_stalls'] or {}).get('largest_ms'), '{:.0f} ms'):>13}",
        flush=True,
    )
    for reason in result["not_real_time_because"]:
        print(f"      not real time: {reason}")
    if result["machine_disturbed"]:
        print("      the machine itself stopped (stall witness): flown again unless this was the last flight")


if __name__ == "__main__":
    sys.exit(main())
