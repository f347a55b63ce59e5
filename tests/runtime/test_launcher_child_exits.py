"""A child's death is reported whichever of the launcher's checks reaps it first. The heartbeat check
and the progress line both poll the children; a vehicle that died between the death check and one
of them used to be reaped there and then reported only at the flight's end ("when stopped"), 8 s
late in a CI flight. This test reaps the child in those places on purpose, before the death check."""

from __future__ import annotations

import io
import os
import signal
import time
import types

from conftest import REPOSITORY
from pigeonlcm.runtime.bus import LiveState
from pigeonlcm.runtime.launcher import Launcher
from pigeonlcm.runtime.processes import Child
from pigeonlcm.scenario import Scenario


def wait_until_a_zombie(pid: int) -> None:
    deadline = time.monotonic() + 10.0
    while time.monotonic() < deadline:
        with open(f"/proc/{pid}/stat") as stat:
            if stat.read().rsplit(")", 1)[1].split()[0] == "Z":
                return
        time.sleep(0.005)
    raise AssertionError(f"pid {pid} did not end within 10 s of SIGKILL")


def launcher_with_sleeping_vehicles(tmp_path, count: int) -> Launcher:
    scenario = Scenario.from_file(str(REPOSITORY / "scenarios" / "four-square-static.yaml"))
    launcher = Launcher(scenario, str(tmp_path), stream=io.StringIO())
    launcher._bus = types.SimpleNamespace(state=LiveState(flight_time=12.0))
    for vehicle in range(count):
        child = Child(f"vehicle {vehicle}", "vehicle", ["sleep", "60"], str(tmp_path / f"v{vehicle}.txt"), vehicle)
        child.start()
        launcher.children.append(child)
        launcher._bus.state.heartbeats[child.pid] = time.monotonic()
    return launcher


def test_a_vehicle_reaped_by_the_heartbeat_check_and_the_progress_line_is_still_reported(tmp_path):
    launcher = launcher_with_sleeping_vehicles(tmp_path, 3)
    try:
        victim = launcher.children[1]
        os.kill(victim.pid, signal.SIGKILL)
        wait_until_a_zombie(victim.pid)
        launcher._check_heartbeats()
        launcher._progress(launcher._bus.state)
        assert victim.returncode == -signal.SIGKILL  # reaped by those two, not by the death check
        assert launcher._check_children()  # the plant is not among them
        assert launcher.failures == [f"vehicle 1 (pid {victim.pid}) killed by SIGKILL at t = 12.0 s"]
        assert victim.died_during_flight
        assert f"vehicle 1 (pid {victim.pid}) killed by SIGKILL at t = 12.0 s" in launcher.stream.getvalue()
        launcher._check_children()
        assert len(launcher.failures) == 1  # once
    finally:
        for child in launcher.children:
            child.signal(signal.SIGKILL)
            while child.poll() is None:
                time.sleep(0.01)
