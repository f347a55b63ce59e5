"""`pigeon-swarm experiment run --runtime launch` against the real distributed runtime: Fig. 7's two
vehicles, whose slots run straight through the two parked quadrotors, flown once by one process
per vehicle over LCM inside a namespace. The flight must come from those processes (their log and
summary in the run's directory), and its metrics must lie where the lockstep simulator's seeds put
them. Which side each vehicle passes its quadrotor on is decided by noise, so lockstep seeds split
into two outcomes (both to the same side: the shape kept, clearance ~0.71 m; to opposite sides: the
shape opened by ~0.75 m, clearance ~0.48 m); a launched flight is compared with the range of both."""

from __future__ import annotations

import json
import os
import re
import sys

from pigeonlcm.experiments.registry import get_experiment
from pigeonlcm.experiments.runner import LAUNCHER_LOG_NAME, run_experiment
from runtime_availability import needs_runtime, runtime_python_path

EXPERIMENT = "fig07-two-vehicles"
LOCKSTEP_SEEDS = list(range(1, 9))


@needs_runtime
def test_experiment_run_with_the_launch_runtime_flies_the_vehicle_processes(namespace, tmp_path):
    out = tmp_path / "fig07"
    completed = namespace.run(
        [sys.executable, "-m", "pigeonlcm.cli", "experiment", "run", EXPERIMENT, "--runtime", "launch"]
        + ["--seeds", "1", "--quiet", "--check", "--out", str(out)],
        capture_output=True,
        text=True,
        timeout=420,
        env=dict(os.environ, PYTHONPATH=runtime_python_path()),
    )
    assert completed.returncode == 0, completed.stdout + completed.stderr
    assert "paper gains [claim]: success 1.00" in completed.stdout, completed.stdout
    assert "paper gains + safety filter [safety filter]: success 1.00" in completed.stdout, completed.stdout
    # the launcher's progress lines ("t  12.0/50 s | ...") went to its log file, not the terminal
    assert not re.search(r"^t +[\d.]+/", completed.stderr, re.M), completed.stderr
    report = json.loads((out / "metrics.json").read_text())
    assert report["runtime"] == "launch"
    variants = {variant["label"]: variant for variant in report["variants"]}
    assert sorted(variants) == ["paper gains", "paper gains + safety filter"]
    variant = variants["paper gains"]
    (launched,) = variant["runs"]
    assert variant["claim_met"] is True
    (filtered,) = variants["paper gains + safety filter"]["runs"]
    assert filtered["collisions"] == {"vehicle_vehicle": 0, "vehicle_obstacle": 0}

    flight = out / "launch" / EXPERIMENT / "paper-gains" / "seed-1"
    summary = json.loads((flight / "summary.json").read_text())
    vehicles = sorted(p["vehicle"] for p in summary["processes"] if p["role"] == "vehicle")
    assert vehicles == [0, 1] and all(p["exit_status"] == 0 for p in summary["processes"])
    assert summary["completed"] and (flight / "flight.lcmlog").stat().st_size > 0
    assert "every process is up: start" in (flight / LAUNCHER_LOG_NAME).read_text()
    assert launched["min_obstacle_clearance_m"] == summary["metrics"]["min_obstacle_clearance_m"]

    simulated = run_experiment(get_experiment(EXPERIMENT), LOCKSTEP_SEEDS).variants[0].runs

    def span(key):
        values = [run[key] for run in simulated]
        return min(values), max(values)

    # Tolerances as launch against simulate on the paper's square (test_launch_real_flights.py).
    for key, tolerance in (
        ("min_obstacle_clearance_m", 0.03),
        ("min_inter_vehicle_distance_m", 0.05),
        ("final_formation_error_m", 0.025),
        ("max_formation_error_m", 0.05),
    ):
        low, high = span(key)
        assert low - tolerance <= launched[key] <= high + tolerance, (key, launched[key], (low, high))
    assert launched["collisions"] == {"vehicle_vehicle": 0, "vehicle_obstacle": 0}
