"""The real distributed runtime in a namespace: four vehicles for 30 s within the timing budgets, a
vehicle killed mid-flight, forged neighbour messages, and `launch` against `simulate` on the paper's
square. Timing budgets are generous for a 2-core VM and excuse only what the machine's own stalls
explain (tests/flights_on_a_stalling_machine.py); tight figures are in benchmarks/runtime_scaling.py."""

from __future__ import annotations

import os
import re
import signal
import sys
import textwrap
import time

import numpy as np
import pytest

from conftest import REPOSITORY
from flights_on_a_stalling_machine import fly_on_an_undisturbed_machine, timing_allowances
from launcher_run import REALTIME, LauncherRun, process_id_in, summary_of
from pigeonlcm.runtime.netns import NetworkNamespace
from pigeonlcm.runtime.processes import EXECUTABLES
from pigeonlcm.scenario import Scenario
from runtime_availability import MESSAGES_REASON, RUNTIME_REASON, UNAVAILABLE, needs_runtime, runtime_python_path

FOUR_SQUARE = REPOSITORY / "scenarios" / "four-square-static.yaml"


def _launch_real(namespace, out, arguments, timeout):
    run = LauncherRun(namespace, [*arguments, "--out", str(out)])
    code = run.finish(timeout=timeout)
    return run, code


@pytest.fixture(scope="module")
def four_vehicle_flight(tmp_path_factory):
    """Four vehicles, the paper's square, 30 s, flown once (again only if the machine stopped) for
    the tests that read it: (launcher run, exit code, summary, the witness's line per flight)."""
    if RUNTIME_REASON or UNAVAILABLE or MESSAGES_REASON:
        pytest.skip(UNAVAILABLE or RUNTIME_REASON or MESSAGES_REASON)

    def fly(attempt):
        out = tmp_path_factory.mktemp(f"four-vehicles-{attempt}")
        with NetworkNamespace() as created:
            run, code = _launch_real(
                created, out, ["--vehicles", "4", "--duration", "30", "--no-plots", *REALTIME], timeout=180
            )
        summary = summary_of(out)
        return (run, code, summary), summary

    (run, code, summary), reports = fly_on_an_undisturbed_machine(fly, flights=2)
    return run, code, summary, reports


@needs_runtime
def test_four_vehicles_for_30_s_end_cleanly(four_vehicle_flight):
    run, code, summary, _ = four_vehicle_flight
    assert code == 0, run.stderr
    assert summary["completed"] and summary["flown_seconds"] >= 29.9
    assert all(p["exit_status"] == 0 for p in summary["processes"]), summary["processes"]


@needs_runtime
def test_four_vehicles_keep_apart_without_collisions(four_vehicle_flight):
    metrics = four_vehicle_flight[2]["metrics"]
    assert metrics["collisions"] == {"vehicle_vehicle": 0, "vehicle_obstacle": 0}
    assert metrics["min_inter_vehicle_distance_m"] >= 0.5


@needs_runtime
def test_four_vehicles_run_with_the_realtime_settings(four_vehicle_flight):
    summary = four_vehicle_flight[2]
    expected = {"sched_fifo_priority": 80, "memory_locked": True, "cpu": -1, "cpu_dma_latency_us": 0}
    assert summary["plant"]["realtime"] == expected
    for vehicle, data in summary["vehicles"].items():
        assert data["realtime"] == expected, vehicle


@needs_runtime
def test_four_vehicles_meet_the_timing_budgets(four_vehicle_flight):
    summary, reports = four_vehicle_flight[2], four_vehicle_flight[3]
    excused = timing_allowances(summary)
    context = f"allowances for the machine's own stalls {excused}; " + " | ".join(reports)
    for vehicle, data in summary["vehicles"].items():
        loops = data["loops"]
        assert loops is not None, f"vehicle {vehicle}: no LOOP_TIMING"
        law, rate = loops["law"], loops["rate"]
        # overruns counts the skipped deadlines too
        assert law["overruns"] <= excused["law_deadlines"], (vehicle, law, context)
        assert law["periods"] >= 20 * 29
        assert rate["overruns"] < 0.01 * rate["periods"] + excused["rate_deadlines"], (vehicle, rate, context)
        assert law["compute_us"]["p99"] < 200.0, (vehicle, law)
        assert data["neighbour_age_ms"]["p99"] < 100.0 + excused["age_ms"], (vehicle, data["neighbour_age_ms"], context)
        assert data["neighbour_age_ms"]["samples"] >= 3 * 20 * 25
        assert data["rejected_messages"] == 0 and set(data["modes"]) <= {"waiting", "formation"}


@needs_runtime
def test_four_vehicles_log_every_channel(four_vehicle_flight):
    summary = four_vehicle_flight[2]
    assert summary["missing_channels"] == []
    for channel in ("NEIGHBOUR_STATE", "GROUND_TRUTH", "SENSORS_0", "MOTORS_3", "TELEMETRY_2"):
        statistics = summary["channels"][channel]
        assert statistics["received"] > 0 and statistics["undecodable"] == 0
        assert statistics["lost"] <= 0.001 * statistics["sent"], (channel, statistics)


@needs_runtime
def test_a_vehicle_killed_mid_flight_is_reported_and_the_others_do_not_collide(namespace, tmp_path):
    def fly(attempt):
        out = tmp_path / f"out-{attempt}"
        run = LauncherRun(
            namespace, ["--vehicles", "4", "--duration", "20", "--no-plots", *REALTIME, "--out", str(out)]
        )
        run.wait_for("every process is up: start", timeout=60)
        time.sleep(12.0)  # the formation is moving along -y by now (it starts at t = 10 s)
        pid = process_id_in(namespace, EXECUTABLES["vehicle"], 2)
        os.kill(pid, signal.SIGKILL)
        killed = time.monotonic()
        reported = run.wait_for(rf"vehicle 2 \(pid {pid}\) killed by SIGKILL", timeout=10)
        code = run.finish(timeout=120)
        summary = summary_of(out)
        return (out, reported - killed, code, summary), summary

    (out, report_delay, code, summary), _ = fly_on_an_undisturbed_machine(fly)
    assert report_delay < 2.0
    assert code == 1
    assert summary["failed_vehicles"] == [2] and summary["completed"]
    assert summary["surviving_metrics"]["collisions"] == {"vehicle_vehicle": 0, "vehicle_obstacle": 0}
    others = [p for p in summary["processes"] if p["name"] != "vehicle 2"]
    assert all(p["exit_status"] == 0 for p in others), others
    positions = np.load(out / "trajectories.npz")["positions"]
    survivors = positions[:, [0, 1, 3]]
    distances_to_the_dead = np.linalg.norm(survivors - positions[:, [2]], axis=-1)
    assert distances_to_the_dead.min() >= 0.5  # nobody flew into the falling vehicle either
    assert summary["vehicles"]["0"]["modes"].keys() <= {"waiting", "formation"}


INJECTOR = textwrap.dedent("""
    import math, sys, time, lcm, pigeon_msgs
    bus = lcm.LCM(sys.argv[1])
    repeats = int(sys.argv[2])
    def state(sender, sequence, position=(0.0, 0.0, 2.0), velocity=(0.0, 0.0, 0.0)):
        message = pigeon_msgs.neighbour_state_t()
        message.utime = int(time.time() * 1e6)
        message.sender_id, message.sequence = sender, sequence
        message.position, message.velocity = list(position), list(velocity)
        message.auth_tag = bytes(32)  # lcm-gen's Python default is a str
        return message.encode()
    for k in range(repeats):
        bus.publish("NEIGHBOUR_STATE", state(1, 10**12 + k, position=(math.nan, 0.0, 2.0)))
        bus.publish("NEIGHBOUR_STATE", state(1, 10**12 + k, velocity=(0.0, math.inf, 0.0)))
        bus.publish("NEIGHBOUR_STATE", b"\\x00\\x01 not a message")
        bus.publish("NEIGHBOUR_STATE", state(1, 10**12 + k)[:40])
        bus.publish("NEIGHBOUR_STATE", state(99, k))
        time.sleep(0.05)
    print("sent", flush=True)
""")


@needs_runtime
def test_forged_neighbour_messages_change_nothing_but_a_counter(namespace, tmp_path):
    from pigeonlcm.runtime.bus import DEFAULT_LCM_URL

    repeats = 40

    def fly(attempt):
        out = tmp_path / f"out-{attempt}"
        run = LauncherRun(
            # --no-auth: the screening behind authentication (which with it on would reject these
            # unsigned forgeries first, test_launch_attacks.py), as it protects an interop flight
            namespace,
            ["--vehicles", "4", "--duration", "15", "--no-plots", "--no-auth", *REALTIME, "--out", str(out)],
        )
        run.wait_for("every process is up: start", timeout=60)
        time.sleep(3.0)
        sockets = namespace.run(
            ["ss", "--udp", "--all", "--numeric", "--processes"], capture_output=True, text=True, timeout=10
        ).stdout
        injector = namespace.run(
            [sys.executable, "-c", INJECTOR, DEFAULT_LCM_URL, str(repeats)],
            capture_output=True,
            text=True,
            timeout=60,
            env=dict(os.environ, PYTHONPATH=runtime_python_path()),
        )
        code = run.finish(timeout=120)
        summary = summary_of(out)
        return (run, injector, sockets, code, summary), summary

    (run, injector, sockets, code, summary), _ = fly_on_an_undisturbed_machine(fly)
    assert injector.stdout.strip() == "sent", injector.stderr
    # Who listens where (ss, from the kernel): only the launcher and the logger join the monitor
    # group; every vehicle and the plant join the shared one.
    listeners = {
        port: {
            name[:13]
            for line in sockets.splitlines()
            if f":{port} " in line
            for name in re.findall(r'\("([^"]+)",pid=', line)
        }
        for port in ("7667", "7668")
    }
    assert "pigeon-logger" in listeners["7668"], sockets
    assert all(name == "pigeon-logger" or name.startswith("python") for name in listeners["7668"]), sockets
    assert {"pigeon-vehicl", "pigeon-plant-"} <= listeners["7667"], sockets
    assert code == 0, run.stderr
    assert summary["metrics"]["collisions"] == {"vehicle_vehicle": 0, "vehicle_obstacle": 0}
    for vehicle, data in summary["vehicles"].items():
        counters = data["counters"]
        if vehicle != "1":  # vehicle 1 may take the forged "1" for its own echo
            assert counters["rejected_non_finite"] == 2 * repeats, (vehicle, counters)
        assert counters["rejected_malformed"] == 2 * repeats, (vehicle, counters)
        assert counters["rejected_unknown_sender"] == repeats, (vehicle, counters)
        assert counters["rejected_duplicate"] == 0 and counters["rejected_older_sequence"] == 0, (vehicle, counters)
        assert counters["law_inputs_rejected"] == 0
        assert set(data["modes"]) <= {"waiting", "formation"}
        assert data["neighbour_age_ms"]["p99"] < 100.0  # vehicle 1's real messages were never shut out
    assert summary["channels"]["NEIGHBOUR_STATE"]["non_finite"] == 2 * repeats


def slot_figures(times, positions, references) -> dict:
    """From ground truth: each vehicle's distance |p_i - c_i(t)| to its slot averaged over vehicles,
    its mean while the formation moves (t >= 12 s, 2 s after it starts) and over the last second, and
    the formation's common offset from its slots, mean_i (p_i - c_i(t)), averaged while it moves."""
    deviations = np.asarray(positions) - np.asarray(references)
    slot_error = np.linalg.norm(deviations, axis=-1).mean(axis=1)
    moving, last = times >= 12.0, times >= times[-1] - 1.0
    return {
        "mean_slot_error_moving": float(slot_error[moving].mean()),
        "final_slot_error": float(slot_error[last].mean()),
        "common_offset_moving": deviations[moving].mean(axis=(0, 1)),
    }


# What each process says it receives by, on each path (PIGEON_LCM_RECEIVE_THREAD=1: LCM's threads).
RECEIVE_PATHS = {
    "own sockets": (
        {},
        {"plant": "by the physics loop", "vehicle-0": "by the loop thread", "logger": "logger's thread"},
    ),
    "LCM's threads": (
        {"PIGEON_LCM_RECEIVE_THREAD": "1"},
        {"plant": "by an LCM thread", "vehicle-0": "by an LCM thread", "logger": "by LCM's threads"},
    ),
}


@needs_runtime
@pytest.mark.parametrize("receive_path", sorted(RECEIVE_PATHS))
def test_launch_and_simulate_agree_on_the_papers_square(namespace, tmp_path, receive_path):
    from pigeonlcm.sim.lockstep import simulate

    environment, said = RECEIVE_PATHS[receive_path]

    def fly(attempt):
        out = tmp_path / f"out-{attempt}"
        run = LauncherRun(namespace, ["--vehicles", "4", *REALTIME, "--out", str(out)], environment=environment)
        code = run.finish(timeout=240)
        summary = summary_of(out)
        return (out, run, code, summary), summary

    (out, run, code, summary), _ = fly_on_an_undisturbed_machine(fly)
    assert code == 0, run.stderr
    for process, words in said.items():
        assert words in (out / "processes" / f"{process}.log").read_text(), process
    modes = {vehicle: data["modes"] for vehicle, data in summary["vehicles"].items()}
    assert all(set(flown_modes) <= {"waiting", "formation"} for flown_modes in modes.values()), (
        f"a vehicle left the formation (sensor silence > 100 ms: failsafe): {modes}"
    )
    flown = summary["metrics"]
    simulation = simulate(Scenario.from_file(FOUR_SQUARE))
    simulated = simulation.metrics
    # Measured over 3 launches, launch - simulate: final shape error +0.003..+0.006 m, smallest
    # clearance -0.008..+0.001 m, smallest separation 0 (it is at t = 0, the seeded start). The
    # tolerances are 4x the largest difference (the separation's: 1 cm).
    for key, tolerance in (
        ("final_formation_error_m", 0.025),
        ("min_inter_vehicle_distance_m", 0.01),
        ("min_obstacle_clearance_m", 0.03),
    ):
        assert abs(flown[key] - simulated[key]) <= tolerance, (key, flown[key], simulated[key])
    assert flown["collisions"] == simulated["collisions"] == {"vehicle_vehicle": 0, "vehicle_obstacle": 0}
    # The shape error ignores a translation common to all vehicles, so a vehicle clock or reference
    # running early or late is invisible to it: compare each vehicle's distance to its slot c_i(t)
    # (the plant's, on the flight clock) and the formation's common offset from its slots while it
    # moves. Lag is 0.031 m along +y at 0.5 m/s in both; a 100 ms clock offset moves it by 0.05 m.
    truth = np.load(out / "trajectories.npz")
    flown_slots = slot_figures(truth["times"], truth["positions"], truth["reference_positions"])
    simulated_slots = slot_figures(simulation.times, simulation.positions, simulation.reference_positions)
    # Measured over 3 launches, launch - simulate: mean slot error while moving -0.0003..+0.0006 m,
    # final slot error -0.0022..+0.0043 m, common offset 0.0023..0.0041 m apart (mostly height);
    # the tolerances are 4-5x the largest difference.
    assert abs(flown_slots["mean_slot_error_moving"] - simulated_slots["mean_slot_error_moving"]) <= 0.003, (
        flown_slots,
        simulated_slots,
    )
    assert abs(flown_slots["final_slot_error"] - simulated_slots["final_slot_error"]) <= 0.018, (
        flown_slots,
        simulated_slots,
    )
    offset = np.linalg.norm(flown_slots["common_offset_moving"] - simulated_slots["common_offset_moving"])
    assert offset <= 0.016, (flown_slots, simulated_slots)
    for name in ("top_view.png", "inter_vehicle_distance.png", "formation_error.png", "obstacle_clearance.png"):
        assert (out / name).stat().st_size > 0
