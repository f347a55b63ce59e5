"""The launcher's failure paths with the real processes (the stand-in versions are in
test_launch.py): the plant killed mid-flight, a vehicle stopped (SIGSTOP) long enough to miss its
heartbeats, and a plant that never sends the end-of-flight COMMAND "stop" (stopped just before the
scenario's end). Each must end the launch with status 1 and say in summary.json what happened."""

from __future__ import annotations

import os
import signal
import time

from launcher_run import REALTIME, LauncherRun, process_id_in, summary_of
from pigeonlcm.runtime.launcher import HEARTBEAT_TIMEOUT_S
from pigeonlcm.runtime.processes import EXECUTABLES
from runtime_availability import needs_runtime


def start(namespace, out, duration: float, *extra: str) -> LauncherRun:
    """Two vehicles of the paper's square for duration s, once every process is up."""
    arguments = ["--vehicles", "2", "--duration", str(duration), "--no-plots", "--stop-grace", "1", *REALTIME]
    run = LauncherRun(namespace, [*arguments, *extra, "--out", str(out)])
    run.wait_for("every process is up: start", timeout=60)
    return run


def processes_by_name(summary: dict) -> dict:
    return {process["name"]: process for process in summary["processes"]}


@needs_runtime
def test_the_plant_killed_mid_flight_ends_the_launch_as_a_failure(namespace, tmp_path):
    out = tmp_path / "out"
    run = start(namespace, out, 20)
    time.sleep(3.0)
    pid = process_id_in(namespace, EXECUTABLES["plant"])
    os.kill(pid, signal.SIGKILL)
    killed = time.monotonic()
    reported = run.wait_for(rf"plant \(pid {pid}\) killed by SIGKILL at t = \d", timeout=10)
    assert run.finish(timeout=60) == 1, run.stderr
    assert reported - killed < 2.0
    assert "ended: the plant ended" in run.stderr
    summary = summary_of(out)
    assert not summary["completed"] and summary["end_reason"] == "the plant ended"
    assert summary["success"] is False and summary["flown_seconds"] < 10.0
    plant = processes_by_name(summary)["plant"]
    assert plant["died_during_flight"] and plant["exit_status"] == -signal.SIGKILL
    for vehicle in ("vehicle 0", "vehicle 1"):  # they were stopped, not lost
        assert processes_by_name(summary)[vehicle]["exit_status"] == 0, summary["processes"]


@needs_runtime
def test_a_vehicle_that_misses_its_heartbeats_is_reported_and_fails_the_launch(namespace, tmp_path):
    out = tmp_path / "out"
    run = start(namespace, out, 14)
    time.sleep(3.0)
    pid = process_id_in(namespace, EXECUTABLES["vehicle"], 1)
    os.kill(pid, signal.SIGSTOP)
    stopped = time.monotonic()
    try:
        reported = run.wait_for(rf"vehicle 1 \(pid {pid}\) sent no heartbeat for \d+\.\d s at t = \d", timeout=15)
    finally:
        os.kill(pid, signal.SIGCONT)
    # Its last heartbeat came up to 1 s before the stop; the launcher looks every 50 ms.
    assert HEARTBEAT_TIMEOUT_S - 1.0 < reported - stopped < HEARTBEAT_TIMEOUT_S + 1.5
    assert run.finish(timeout=60) == 1, run.stderr
    summary = summary_of(out)
    processes = processes_by_name(summary)
    assert processes["vehicle 1"]["heartbeat_lost_at"] is not None
    assert processes["vehicle 0"]["heartbeat_lost_at"] is None and processes["plant"]["heartbeat_lost_at"] is None
    # Without the launcher's heartbeat watch this flight was a success, exit status 0: the vehicle
    # flew on after SIGCONT without entering its failsafe.
    assert summary["completed"] and summary["success"] is False
    assert summary["not_nominal"]["1"] == [f"no heartbeat at t = {processes['vehicle 1']['heartbeat_lost_at']:.1f} s"]


@needs_runtime
def test_a_plant_that_never_sends_the_end_of_flight_stop_fails_the_launch(namespace, tmp_path):
    out = tmp_path / "out"
    run = start(namespace, out, 6, "--end-slack", "3")
    time.sleep(4.0)  # t ~ 4 s of 6: stopped before it can send COMMAND "stop" at the end
    pid = process_id_in(namespace, EXECUTABLES["plant"])
    os.kill(pid, signal.SIGSTOP)
    assert run.finish(timeout=60) == 1, run.stderr
    assert 'no COMMAND "stop" from the plant 3 s after the scenario\'s end' in run.stderr
    assert "ended: timed out waiting for the scenario's end" in run.stderr
    summary = summary_of(out)
    assert not summary["completed"] and summary["end_reason"] == "timed out waiting for the scenario's end"
    plant = processes_by_name(summary)["plant"]
    assert plant["stopped_by"] == "SIGKILL" and plant["exit_status"] == -signal.SIGKILL
    assert plant["heartbeat_lost_at"] is not None
