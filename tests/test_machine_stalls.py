"""The stall witness's report as summary.json carries it, and the real witness against a stall
that a test makes itself (SIGSTOP of the witness: to it, its CPUs stopped)."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import time

import pytest

from pigeonlcm.launcher import LaunchError, WITNESS_EXECUTABLE, find_executables
from pigeonlcm.machine_stalls import (DISTURBING_STALL_MS, WITNESS_FILE_NAME, describe_machine_stalls,
                                      read_machine_stalls)


def _report(stalls_per_cpu, largest):
    return {"period_us": 1000.0, "threshold_ms": 10.0, "sched_fifo_priority": 99, "memory_locked": True,
            "problems": [], "monotonic_start_s": 100.0, "monotonic_end_s": 130.0,
            "cpus": [{"cpu": cpu, "wakeups": 30000, "wakeup_latency_us": {"p50": 30.0, "p99": 90.0, "max": largest},
                      "stalls": stalls, "stalls_not_kept": 0} for cpu, stalls in enumerate(stalls_per_cpu)],
            "stall_count": sum(len(stalls) for stalls in stalls_per_cpu), "largest_late_ms": largest / 1e3}


def test_a_report_with_a_long_stall_is_disturbed(tmp_path):
    report = _report([[{"monotonic_s": 113.3, "late_ms": 115.2}],
                      [{"monotonic_s": 105.0, "late_ms": 12.0}, {"monotonic_s": 113.302, "late_ms": 150.5}]], 150500.0)
    (tmp_path / WITNESS_FILE_NAME).write_text(json.dumps(report))
    stalls = read_machine_stalls(str(tmp_path))
    assert stalls["disturbed"] and stalls["stall_count"] == 3 and stalls["largest_ms"] == 150.5
    assert [stall["seconds_after_start"] for stall in stalls["stalls"]] == [5.0, 13.3, 13.302]  # in time order
    assert stalls["witness"] == "SCHED_FIFO 99 thread pinned to each of 2 CPUs, every 1000 us"
    line = describe_machine_stalls(stalls)
    assert "3 of 10 ms or more, largest 150.5 ms" in line and "not the runtime's" in line


def test_short_stalls_do_not_disturb(tmp_path):
    (tmp_path / WITNESS_FILE_NAME).write_text(json.dumps(_report([[{"monotonic_s": 101.0, "late_ms": 12.0}], []],
                                                                 DISTURBING_STALL_MS * 1e3 - 1.0)))
    stalls = read_machine_stalls(str(tmp_path))
    assert not stalls["disturbed"] and "not the runtime's" not in describe_machine_stalls(stalls)


def test_no_witness_and_a_broken_report_are_said_so(tmp_path):
    assert read_machine_stalls(str(tmp_path)) is None
    assert "not measured" in describe_machine_stalls(None)
    (tmp_path / WITNESS_FILE_NAME).write_text('{"cpus": [')
    stalls = read_machine_stalls(str(tmp_path))
    assert WITNESS_FILE_NAME in stalls["error"] and "unreadable" in describe_machine_stalls(stalls)


def _witness() -> str:
    try:
        directory = os.path.dirname(find_executables()["plant"])
    except LaunchError as error:
        pytest.skip(f"the runtime's executables are not built: {error}")
    return os.path.join(directory, WITNESS_EXECUTABLE)


def test_the_witness_sees_a_stall_and_writes_a_whole_report(tmp_path):
    output = tmp_path / WITNESS_FILE_NAME
    process = subprocess.Popen([_witness(), "--output", str(output), "--threshold-ms", "20"],
                               stderr=subprocess.PIPE, text=True)
    time.sleep(0.5)
    process.send_signal(signal.SIGSTOP)  # its threads stop, as they would if the machine stopped
    time.sleep(0.3)
    process.send_signal(signal.SIGCONT)
    time.sleep(0.3)
    assert not output.exists()  # nothing until it ends
    process.send_signal(signal.SIGTERM)
    _, errors = process.communicate(timeout=10)
    assert process.returncode == 0, errors
    report = json.loads(output.read_text())
    assert len(report["cpus"]) == os.cpu_count()
    for cpu in report["cpus"]:
        # Each thread was stopped for about 300 ms: one stall each, then on time again.
        assert [round(stall["late_ms"], -2) for stall in cpu["stalls"]] == [300.0], cpu["stalls"]
        assert cpu["wakeups"] > 500
    stalls = read_machine_stalls(str(tmp_path))
    assert stalls["disturbed"] and stalls["stall_count"] == os.cpu_count() and stalls["threshold_ms"] == 20.0
    assert [path.name for path in tmp_path.iterdir()] == [WITNESS_FILE_NAME]  # no temporary file left


def test_the_witness_refuses_bad_options_and_writes_nothing(tmp_path):
    for arguments, message in ((["--threshold-ms", "0"], "--threshold-ms: 0"),
                               (["--period-us", "5"], "--period-us: 5"),
                               ([], "--output: required")):
        if arguments:
            arguments = ["--output", str(tmp_path / "w.json"), *arguments]
        completed = subprocess.run([_witness(), *arguments], capture_output=True, text=True, timeout=10)
        assert completed.returncode == 2 and message in completed.stderr, completed.stderr
    completed = subprocess.run([_witness(), "--output", str(tmp_path / "missing" / "w.json")],
                               capture_output=True, text=True, timeout=10)
    assert completed.returncode == 2 and "cannot be written" in completed.stderr
    assert list(tmp_path.iterdir()) == []
