"""Runs the C++ benchmarks of a build directory and the plain-numpy law for comparison, and prints
the figures as ratios measured in this one run (reported, never asserted).

    python benchmarks/run_benchmarks.py build/bench
"""

from __future__ import annotations

import json
import pathlib
import platform
import subprocess
import sys
import time

import numpy as np

REPOSITORY = pathlib.Path(__file__).resolve().parent.parent
sys.path.insert(0, str(REPOSITORY / "tests"))

from law_reference import reference_law_step  # noqa: E402  (the tests' slow reference of the law)


def run_cpp(build: pathlib.Path, name: str, *arguments: str) -> list[dict]:
    executable = build / "benchmarks" / name
    output = subprocess.run([str(executable), *arguments], check=True, capture_output=True, text=True).stdout
    return [json.loads(line) for line in output.splitlines() if line.startswith("{")]


def numpy_law_nanoseconds() -> float:
    from pigeonlcm import _core

    parameters = _core.LawParameters()
    k = np.arange(10)
    neighbours = np.zeros((10, 4, 3))
    neighbours[:, 0] = np.c_[0.4 * k - 2.0, 0.3 * (k % 3), np.full(10, 2.0)]
    neighbours[:, 1] = np.c_[np.ones(10), 0.1 * k, np.zeros(10)]
    neighbours[:, 2] = np.c_[0.5 * k - 2.0, np.zeros(10), np.full(10, 2.0)]
    consensus = k % 2 == 0
    obstacles = np.c_[1.0 + 0.3 * k, 0.8 * (k % 5) - 1.6, np.zeros(10), np.full(10, 0.25)]
    arguments = (
        parameters,
        np.array([0.0, 0.0, 2.0]),
        np.array([1.2, 0.0, 0.0]),
        np.array([0.1, 0.1, 2.0]),
        np.array([1.0, 0.0, 0.0]),
        np.zeros(3),
        neighbours,
        consensus,
        obstacles,
    )
    best = float("inf")
    for _ in range(5):
        start = time.process_time_ns()
        for _ in range(2000):
            reference_law_step(*arguments)
        best = min(best, (time.process_time_ns() - start) / 2000)
    return best


def main() -> int:
    build = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else "build/bench")
    print(
        f"machine: {platform.machine()}, {platform.processor() or 'cpu'}, "
        f"{subprocess.run(['nproc'], capture_output=True, text=True).stdout.strip()} cores"
    )
    law = run_cpp(build, "law_step_benchmark")[0]
    numpy_ns = numpy_law_nanoseconds()
    print(
        f"law step, 10 neighbours + 10 obstacles: C++ {law['best_ns'] / 1000:.2f} us (median "
        f"{law['median_ns'] / 1000:.2f}), plain numpy {numpy_ns / 1000:.1f} us: "
        f"{numpy_ns / law['best_ns']:.0f}x faster (budget 5 us)"
    )
    for row in run_cpp(build, "lockstep_benchmark"):
        print(
            f"lockstep, {row['vehicles']:4d} vehicles, 10 obstacles, full cascade, 1 kHz: "
            f"{row['real_time_factor']:8.1f}x real time on one core "
            f"({row['vehicle_steps_per_s']:.3g} vehicle-steps/s)"
        )
    for name in ("plant_step_benchmark", "geometry_benchmark"):
        if (build / "benchmarks" / name).exists():
            print(subprocess.run([str(build / "benchmarks" / name)], capture_output=True, text=True).stdout.strip())
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
