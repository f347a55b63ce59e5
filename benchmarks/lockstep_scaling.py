"""Lockstep cost per vehicle-second and real-time factor as the swarm grows, on 1 and 2 threads.
Reported, never asserted.

Runs build/…/benchmarks/lockstep_scaling_benchmark (a square grid at 3 m spacing flying through
ten poles, ring topology, full cascade, 1 kHz physics, nothing recorded) for each vehicle count,
once range-limited (network range 10 m: each vehicle hears the ~35 within range) and once complete
(every vehicle hears every other, so the cost per vehicle grows with N), and writes the figures as
JSON and a PNG with both curves: the CPU time per vehicle-second (all threads; on a busy machine the
steadier of the two) and the wall-clock real-time factor. Each run is its own process, so its peak
memory is its own; a small swarm is flown several times and its median run reported. The
load average before and after is printed beside the figures: on a shared machine they mean little
without it.

    python benchmarks/lockstep_scaling.py build/bench
    python benchmarks/lockstep_scaling.py build/bench --range-counts 10 100 1000 10000 \\
        --complete-counts 10 100 1000 --threads 1 2 --png docs/figures/lockstep-scaling.png
"""

from __future__ import annotations

import argparse
import json
import math
import os
import pathlib
import subprocess
import sys

VEHICLE_SECONDS_PER_RUN = 5000.0  # about 1 to 3 s of CPU a run on the project's VM


def simulated_seconds(vehicles: int) -> float:
    return max(0.2, min(20.0, VEHICLE_SECONDS_PER_RUN / vehicles))


def repetitions(vehicles: int) -> int:
    """Small swarms fly their 20 s several times, so that every count is timed over about the same
    number of vehicle-seconds (one 10-vehicle run takes some 40 ms, within the machine's jitter)."""
    return max(1, math.ceil(VEHICLE_SECONDS_PER_RUN / (vehicles * simulated_seconds(vehicles))))


def run_case(executable: pathlib.Path, vehicles: int, range_m: str, threads: int) -> dict:
    """The run of median wall time among the repetitions, with how many there were."""
    arguments = [str(executable), str(vehicles), range_m, f"{simulated_seconds(vehicles):g}", str(threads)]
    runs = []
    for _ in range(repetitions(vehicles)):
        output = subprocess.run(arguments, check=True, capture_output=True, text=True).stdout
        runs.append(json.loads(output.strip().splitlines()[-1]))
    runs.sort(key=lambda run: run["wall_s"])
    return {**runs[len(runs) // 2], "repetitions": len(runs)}


def load_average() -> str:
    return " ".join(f"{value:.2f}" for value in os.getloadavg())


def plot(figures: list, path: pathlib.Path, machine: str) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    figure, (cost_axis, speed_axis) = plt.subplots(1, 2, figsize=(10, 4))
    for network, style in (("range 10 m", "-"), ("complete", "--")):
        for threads, marker in ((1, "o"), (2, "s")):
            rows = [row for row in figures if row["network"] == network and row["threads"] == threads]
            if not rows:
                continue
            counts = [row["vehicles"] for row in rows]
            label = f"{network}, {threads} thread{'s' if threads > 1 else ''}"
            cpu_cost = [1e3 * row["cpu_s"] / (row["simulated_s"] * row["vehicles"]) for row in rows]
            cost_axis.plot(counts, cpu_cost, style, marker=marker, label=label)
            speed_axis.plot(counts, [row["real_time_factor"] for row in rows], style, marker=marker, label=label)
    for axis in (cost_axis, speed_axis):
        axis.set_xscale("log")
        axis.set_yscale("log")
        axis.set_xlabel("vehicles N")
        axis.grid(True, which="both", alpha=0.3)
    cost_axis.set_ylabel("CPU ms per vehicle-second (all threads)")
    speed_axis.set_ylabel("real-time factor (wall clock)")
    speed_axis.axhline(1.0, color="grey", linewidth=0.8)
    cost_axis.legend(fontsize=8)
    loads = sorted(float(row["load_average"].split()[0]) for row in figures)
    figure.suptitle(
        f"Lockstep simulator, grid at 3 m through ten poles, 1 kHz physics ({machine}, "
        f"1-min load average {loads[0]:.0f} to {loads[-1]:.0f})",
        fontsize=10,
    )
    figure.tight_layout()
    figure.savefig(path, dpi=110)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("build", type=pathlib.Path, help="a CMake build directory with -DPIGEON_BUILD_BENCHMARKS=ON")
    parser.add_argument("--range-counts", type=int, nargs="+", default=[10, 30, 100, 300, 1000, 3000, 10000])
    parser.add_argument("--complete-counts", type=int, nargs="+", default=[10, 30, 100, 300, 1000])
    parser.add_argument("--threads", type=int, nargs="+", default=[1, 2])
    parser.add_argument("--json", type=pathlib.Path, default=None, help="write the figures here")
    parser.add_argument("--png", type=pathlib.Path, default=None, help="draw the curves here")
    parser.add_argument("--machine", default="the project's 2-core VM", help="named in the figure's title")
    args = parser.parse_args(argv)
    executable = args.build / "benchmarks" / "lockstep_scaling_benchmark"
    if not executable.exists():
        print(f"{executable}: not found (configure with -DPIGEON_BUILD_BENCHMARKS=ON and build)", file=sys.stderr)
        return 2
    print(f"load average before: {load_average()}", flush=True)
    figures = []
    for network, range_m, counts in (
        ("range 10 m", "10", args.range_counts),
        ("complete", "inf", args.complete_counts),
    ):
        for threads in args.threads:
            for vehicles in counts:
                row = run_case(executable, vehicles, range_m, threads)
                row["network"] = network
                row["load_average"] = load_average()
                figures.append(row)
                print(
                    f"{network:10s} threads {threads}  N {vehicles:6d}: {row['real_time_factor']:8.2f}x real time, "
                    f"{row['ms_per_vehicle_second']:.3f} ms per vehicle-second (CPU {row['cpu_s']:.2f} s over "
                    f"{row['wall_s']:.2f} s wall, median of {row['repetitions']}), peak {row['peak_rss_mb']:.0f} MB, "
                    f"load {row['load_average']}",
                    flush=True,
                )
    print(f"load average after: {load_average()}")
    if args.json is not None:
        args.json.write_text(json.dumps(figures, indent=1) + "\n")
    if args.png is not None:
        plot(figures, args.png, args.machine)
        print(f"wrote {args.png}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
