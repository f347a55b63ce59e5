"""The stall witness's report as summary.json carries it, the real witness against a stall that a
test makes itself (SIGSTOP of the witness: to it, its CPUs stopped), and the witness against the
kernel's real-time throttling, which it must not take for the machine's stall."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time

import pytest

from pigeonlcm.runtime.machine_stalls import (
    DISTURBING_RATE_PERIOD_SHARE,
    DISTURBING_STALL_MS,
    WITNESS_FILE_NAME,
    deadlines_the_stalls_explain,
    describe_machine_stalls,
    read_machine_stalls,
)
from pigeonlcm.runtime.processes import WITNESS_EXECUTABLE, LaunchError, find_executables


def _report(stalls_per_cpu, largest):
    return {
        "period_us": 1000.0,
        "threshold_ms": 10.0,
        "sched_fifo_priority": 0,
        "memory_locked": True,
        "scheduling": "SCHED_DEADLINE 50 us every 1000 us, not pinned",
        "problems": [],
        "monotonic_start_s": 100.0,
        "monotonic_end_s": 130.0,
        "cpus": [
            {
                "cpu": cpu,
                "wakeups": 30000,
                "wakeup_latency_us": {"p50": 30.0, "p99": 90.0, "max": largest},
                "stalls": stalls,
                "stalls_not_kept": 0,
            }
            for cpu, stalls in enumerate(stalls_per_cpu)
        ],
        "stall_count": sum(len(stalls) for stalls in stalls_per_cpu),
        "largest_late_ms": largest / 1e3,
    }


def test_the_stalls_excuse_only_the_deadlines_they_span(tmp_path):
    stalls = [{"monotonic_s": 101.0, "late_ms": 12.0}, {"monotonic_s": 102.0, "late_ms": 30.0}]
    (tmp_path / WITNESS_FILE_NAME).write_text(
        json.dumps(_report([stalls, [{"monotonic_s": 110.0, "late_ms": 120.0}]], 120e3))
    )
    report = read_machine_stalls(str(tmp_path))
    # ceil(L / period) + 1 per stall: 4 ms periods (3 + 1) + (8 + 1) + (30 + 1); of 50 ms periods,
    # only the stalls of at least 25 ms count, (1 + 1) + (3 + 1)
    assert deadlines_the_stalls_explain(report, 4.0) == 44
    assert deadlines_the_stalls_explain(report, 50.0, shortest_ms=25.0) == 6
    assert deadlines_the_stalls_explain(None, 4.0) == 0
    assert deadlines_the_stalls_explain({"error": "unreadable"}, 4.0) == 0


def test_a_report_with_a_long_stall_is_disturbed(tmp_path):
    report = _report(
        [
            [{"monotonic_s": 113.3, "late_ms": 115.2}],
            [{"monotonic_s": 105.0, "late_ms": 12.0}, {"monotonic_s": 113.302, "late_ms": 150.5}],
        ],
        150500.0,
    )
    (tmp_path / WITNESS_FILE_NAME).write_text(json.dumps(report))
    stalls = read_machine_stalls(str(tmp_path))
    assert stalls["disturbed"] and stalls["stall_count"] == 3 and stalls["largest_ms"] == 150.5
    assert [stall["seconds_after_start"] for stall in stalls["stalls"]] == [5.0, 13.3, 13.302]  # in time order
    assert stalls["witness"] == "2 threads, SCHED_DEADLINE 50 us every 1000 us, not pinned"
    line = describe_machine_stalls(stalls)
    assert "3 of 10 ms or more, largest 150.5 ms" in line and "not the runtime's" in line


def test_short_stalls_do_not_disturb_unless_they_add_up(tmp_path):
    # 30 s of flight has 7500 rate periods; a 39 ms stall overruns 10 of them (0.13 %).
    one = [{"monotonic_s": 101.0, "late_ms": DISTURBING_STALL_MS - 1.0}]
    (tmp_path / WITNESS_FILE_NAME).write_text(json.dumps(_report([one, one], (DISTURBING_STALL_MS - 1.0) * 1e3)))
    stalls = read_machine_stalls(str(tmp_path))
    assert not stalls["disturbed"] and "not the runtime's" not in describe_machine_stalls(stalls)
    assert stalls["stalled_rate_period_share"] == pytest.approx(10 / 7500)
    # Four such stalls on one thread overrun 40 periods, 0.53 %: more than half the 1 % budget.
    (tmp_path / WITNESS_FILE_NAME).write_text(json.dumps(_report([one * 4, []], (DISTURBING_STALL_MS - 1.0) * 1e3)))
    stalls = read_machine_stalls(str(tmp_path))
    assert stalls["disturbed"] and stalls["stalled_rate_period_share"] >= DISTURBING_RATE_PERIOD_SHARE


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
    process = subprocess.Popen(
        [_witness(), "--output", str(output), "--threshold-ms", "20"], stderr=subprocess.PIPE, text=True
    )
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
    for arguments, message in (
        (["--threshold-ms", "0"], "--threshold-ms: 0"),
        (["--period-us", "5"], "--period-us: 5"),
        ([], "--output: required"),
    ):
        if arguments:
            arguments = ["--output", str(tmp_path / "w.json"), *arguments]
        completed = subprocess.run([_witness(), *arguments], capture_output=True, text=True, timeout=10)
        assert completed.returncode == 2 and message in completed.stderr, completed.stderr
    completed = subprocess.run(
        [_witness(), "--output", str(tmp_path / "missing" / "w.json")], capture_output=True, text=True, timeout=10
    )
    assert completed.returncode == 2 and "cannot be written" in completed.stderr
    assert list(tmp_path.iterdir()) == []


SPINNER = """
import os, sys, time
os.sched_setaffinity(0, {int(sys.argv[1])})
os.sched_setscheduler(0, os.SCHED_FIFO, os.sched_param(80))
end = time.monotonic() + float(sys.argv[2])
while time.monotonic() < end:
    pass
"""


def _rt_throttling_reason():
    if os.geteuid() != 0:
        return "needs root for SCHED_FIFO and SCHED_DEADLINE"
    try:
        with open("/proc/sys/kernel/sched_rt_runtime_us", encoding="ascii") as stream:
            if int(stream.read()) < 0:
                return "real-time throttling is off on this kernel (sched_rt_runtime_us = -1)"
    except OSError as error:
        return f"sched_rt_runtime_us: {error}"
    return None


@pytest.mark.skipif(_rt_throttling_reason() is not None, reason=_rt_throttling_reason() or "")
def test_the_witness_does_not_take_real_time_throttling_for_a_machine_stall(tmp_path):
    # SCHED_FIFO threads spinning on every CPU (an overloaded runtime) get the kernel's real-time
    # throttling: every SCHED_FIFO thread waits ~50 ms each second, a pinned FIFO 99 witness too.
    # The SCHED_DEADLINE witness, exempt from it, runs on through those 50 ms.
    witness = _witness()
    reports = {"fifo": tmp_path / "fifo.json", "deadline": tmp_path / "deadline.json"}
    witnesses = [
        subprocess.Popen(
            [witness, "--output", str(reports["fifo"]), "--duration", "9", "--sched-fifo", "99", "--mlockall"],
            stderr=subprocess.DEVNULL,
        ),
        subprocess.Popen(
            [
                witness,
                "--output",
                str(reports["deadline"]),
                "--duration",
                "9",
                "--sched-deadline",
                "--sched-fifo",
                "99",
                "--mlockall",
            ],
            stderr=subprocess.DEVNULL,
        ),
    ]
    time.sleep(1.0)
    spinners = [subprocess.Popen([sys.executable, "-c", SPINNER, str(cpu), "6.5"]) for cpu in range(os.cpu_count())]
    for process in spinners + witnesses:
        assert process.wait(timeout=30) == 0
    fifo, deadline = (json.loads(reports[name].read_text()) for name in ("fifo", "deadline"))
    assert deadline["scheduling"].startswith("SCHED_DEADLINE") and deadline["problems"] == []
    throttled = [
        stall["monotonic_s"] for cpu in fifo["cpus"] for stall in cpu["stalls"] if 40.0 <= stall["late_ms"] <= 60.0
    ]
    assert len(throttled) >= 2, fifo  # the throttling happened
    deadline_stalls = [stall["monotonic_s"] for cpu in deadline["cpus"] for stall in cpu["stalls"]]
    # A stall of the host itself would stop both witnesses; the throttling stops only the FIFO one.
    unseen = [when for when in throttled if all(abs(when - other) > 0.06 for other in deadline_stalls)]
    assert len(unseen) >= 2, (throttled, deadline_stalls)
