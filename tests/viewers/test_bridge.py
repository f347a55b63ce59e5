"""`pigeon-swarm bridge`: a Foxglove WebSocket client (tests/foxglove_client.py, on the websockets
package) receives the decoded messages of a replayed log with the channels and schemas that the
MCAP export of the same log has, and, inside a network namespace during a real four-vehicle launch,
the live traffic at the rates the runtime publishes it."""

from __future__ import annotations

import json
import os
import socket
import subprocess
import sys

import jsonschema
from mcap.reader import make_reader

from conftest import TESTS
from launcher_run import REALTIME, LauncherRun
from pigeonlcm.runtime.netns import NetworkNamespace
from runtime_availability import needs_runtime, runtime_python_path
from synthetic_logs import write_flight_log

CLIENT = str(TESTS / "foxglove_client.py")
WELL_KNOWN = {"/swarm/scene", "/swarm/tf", "/swarm/metrics"}


def environment():
    return {**os.environ, "PYTHONPATH": runtime_python_path()}


def bridge_command(*arguments):
    return [sys.executable, "-m", "pigeonlcm.cli", "bridge", *arguments]


def client_command(port, seconds):
    return [sys.executable, CLIENT, f"ws://127.0.0.1:{port}", str(seconds)]


def free_port() -> int:
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        return probe.getsockname()[1]


def rate(entry) -> float:
    return (entry["count"] - 1) / ((entry["last"] - entry["first"]) / 1e9)


def assert_samples_valid(received):
    schemas = {channel["topic"]: json.loads(channel["schema"]) for channel in received["channels"]}
    for topic, entry in received["topics"].items():
        jsonschema.validate(entry["sample"], schemas[topic])


def test_a_replayed_log_is_served_with_the_channels_and_schemas_of_the_mcap_export(tmp_path):
    log = tmp_path / "flight.lcmlog"
    write_flight_log(log, seconds=6.0)
    exported = tmp_path / "flight.mcap"
    subprocess.run(
        [sys.executable, "-m", "pigeonlcm.cli", "log", "export", str(log), "--format", "mcap", "--out", str(exported)],
        check=True,
        env=environment(),
        capture_output=True,
    )
    with open(exported, "rb") as stream:
        summary = make_reader(stream).get_summary()
    export_channels = {
        channel.topic: (summary.schemas[channel.schema_id].name, json.loads(summary.schemas[channel.schema_id].data))
        for channel in summary.channels.values()
    }
    port = free_port()
    bridge = subprocess.Popen(
        bridge_command("--replay", str(log), "--port", str(port), "--delay", "4"),
        env=environment(),
        stderr=subprocess.PIPE,
        text=True,
    )
    try:
        # the whole replay (6 s) inside the client's window, which opens with the first message
        client = subprocess.run(client_command(port, 8), capture_output=True, text=True, timeout=60, env=environment())
    finally:
        bridge.wait(timeout=30)
    assert client.returncode == 0, client.stderr
    received = json.loads(client.stdout)
    served = {
        channel["topic"]: (channel["schemaName"], json.loads(channel["schema"])) for channel in received["channels"]
    }
    assert all(
        channel["encoding"] == "json" and channel["schemaEncoding"] == "jsonschema" for channel in received["channels"]
    )
    assert served == export_channels
    assert set(received["topics"]) == set(export_channels)
    assert 40 <= rate(received["topics"]["GROUND_TRUTH"]) <= 65  # 50 Hz, stamped as the bridge receives them
    assert abs(received["topics"]["/swarm/scene"]["count"] - received["topics"]["GROUND_TRUTH"]["count"]) <= 1
    assert_samples_valid(received)
    assert "served" in bridge.stderr.read()


def test_bad_options_are_named(tmp_path, capsys):
    from pigeonlcm.cli import main

    assert main(["bridge", "--replay", str(tmp_path / "missing.lcmlog")]) == 2
    assert "--replay" in capsys.readouterr().err


@needs_runtime
def test_a_launch_is_served_live_at_its_rates(tmp_path):
    port = 8765  # the namespace's own loopback
    with NetworkNamespace() as namespace:
        launch = LauncherRun(
            namespace, ["--vehicles", "4", "--duration", "14", "--no-plots", *REALTIME, "--out", str(tmp_path / "out")]
        )
        bridge = namespace.popen(
            bridge_command("--port", str(port), "--duration", "40"),
            env=environment(),
            stderr=subprocess.PIPE,
            text=True,
        )
        try:
            launch.wait_for(r"every process is up", timeout=60)
            client = namespace.run(
                client_command(port, 5), capture_output=True, text=True, timeout=90, env=environment()
            )
        finally:
            code = launch.finish(timeout=120)
            bridge.terminate()
            bridge.wait(timeout=30)
    assert client.returncode == 0, client.stderr
    assert code == 0, launch.stderr
    topics = json.loads(client.stdout)["topics"]
    assert WELL_KNOWN <= set(topics)
    assert 40 <= rate(topics["GROUND_TRUTH"]) <= 60  # the plant's 50 Hz
    assert 40 <= rate(topics["/swarm/scene"]) <= 60
    assert 64 <= rate(topics["NEIGHBOUR_STATE"]) <= 96  # four vehicles at 20 Hz
    for vehicle in range(4):
        assert 16 <= rate(topics[f"TELEMETRY_{vehicle}"]) <= 24, vehicle
    truth = topics["GROUND_TRUTH"]["sample"]
    assert truth["vehicle_count"] == 4
    scene = topics["/swarm/scene"]["sample"]
    assert {f"vehicle/{i}" for i in range(4)} <= {entity["id"] for entity in scene["entities"]}
    assert_samples_valid(json.loads(client.stdout))
