"""pigeon-logger on its two receive paths, in a namespace: its own thread reading the sockets (the
default for udpm:// URLs) and LCM's receive threads (PIGEON_LCM_RECEIVE_THREAD=1). Either way every
message published on every URL is in the log, short or fragmented, byte for byte, with its channel,
at a receive time within the test's, and a datagram that is not LCM's is left out."""

from __future__ import annotations

import os
import signal
import sys
import textwrap
import time

import pytest

from pigeonlcm.runtime.netns import NetworkNamespace
from pigeonlcm.runtime.processes import find_executable
from runtime_availability import needs_runtime

URLS = ["udpm://239.255.76.67:7931?ttl=0", "udpm://239.255.76.67:7932?ttl=0"]

# Publishes 40 short messages on the first URL; on the second 3 fragmented ones (11 000 bytes, as
# GROUND_TRUTH at 64 vehicles) and one of 30 000 (more than LOOP_TIMING's 24 kB); and a datagram that
# is not LCM's on the first URL's port.
PUBLISH = textwrap.dedent(f"""
    import socket, time, lcm
    first, second = lcm.LCM({URLS[0]!r}), lcm.LCM({URLS[1]!r})
    for k in range(40):
        first.publish("MOTORS_%d" % (k % 4), bytes([k]) * 60)
        time.sleep(0.005)
    for k in range(3):
        second.publish("GROUND_TRUTH", bytes((k + i) % 256 for i in range(11000)))
        time.sleep(0.02)
    second.publish("LOOP_TIMING_7", bytes(i % 251 for i in range(30000)))
    time.sleep(0.02)
    raw = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    raw.setsockopt(socket.IPPROTO_IP, socket.IP_MULTICAST_TTL, 0)
    raw.sendto(b"not an LCM datagram", ("239.255.76.67", 7931))
    time.sleep(0.2)
""")


def expected_messages():
    short = [(f"MOTORS_{k % 4}", bytes([k]) * 60) for k in range(40)]
    fragmented = [("GROUND_TRUTH", bytes((k + i) % 256 for i in range(11000))) for k in range(3)]
    return short + fragmented + [("LOOP_TIMING_7", bytes(i % 251 for i in range(30000)))]


def log_a_publication(tmp_path, through_lcm_threads):
    import lcm

    log_path = tmp_path / "logged.lcmlog"
    environment = dict(os.environ)
    environment.pop("PIGEON_LCM_RECEIVE_THREAD", None)
    if through_lcm_threads:
        environment["PIGEON_LCM_RECEIVE_THREAD"] = "1"
    with NetworkNamespace() as namespace:
        logger = namespace.popen(
            [find_executable("logger"), "--output", str(log_path), *[f"--url={url}" for url in URLS]],
            stderr=open(tmp_path / "logger.err", "w"),
            env=environment,
        )
        deadline = time.monotonic() + 20.0
        while "read by" not in (tmp_path / "logger.err").read_text() and time.monotonic() < deadline:
            assert logger.poll() is None, (tmp_path / "logger.err").read_text()
            time.sleep(0.05)
        started_utime = time.time() * 1e6
        published = namespace.run([sys.executable, "-c", PUBLISH], capture_output=True, text=True, timeout=60)
        assert published.returncode == 0, published.stderr
        ended_utime = time.time() * 1e6
        logger.send_signal(signal.SIGTERM)
        assert logger.wait(timeout=20) == 0, (tmp_path / "logger.err").read_text()
    events = [(event.channel, bytes(event.data), event.timestamp) for event in lcm.EventLog(str(log_path), "r")]
    return events, (tmp_path / "logger.err").read_text(), (started_utime, ended_utime)


@needs_runtime
@pytest.mark.parametrize("through_lcm_threads", [False, True], ids=["logger's thread", "LCM's threads"])
def test_every_message_is_logged_on_either_receive_path(tmp_path, through_lcm_threads):
    events, diagnostics, (started, ended) = log_a_publication(tmp_path, through_lcm_threads)
    assert ("read by LCM's threads" if through_lcm_threads else "read by the logger's thread") in diagnostics
    assert [(channel, data) for channel, data, _ in events] == expected_messages(), diagnostics
    assert all(started - 1e6 <= stamp <= ended + 1e6 for _, _, stamp in events)
    assert "44 events on 6 channels" in diagnostics
    if not through_lcm_threads:
        assert f"{URLS[0]}: 1 malformed and 0 oversized datagrams dropped" in diagnostics


@needs_runtime
def test_a_url_that_cannot_be_opened_is_named(tmp_path):
    with NetworkNamespace() as namespace:
        result = namespace.run(
            [find_executable("logger"), "--output", str(tmp_path / "x.lcmlog"), "--url", "udpm://239.255.76.67:99999"],
            capture_output=True,
            text=True,
            timeout=20,
        )
    assert result.returncode == 1
    assert "udpm://239.255.76.67:99999" in result.stderr
