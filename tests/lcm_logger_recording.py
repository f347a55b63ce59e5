"""A log recorded by Debian's lcm-logger inside a private network namespace: a source log of every
pigeon_msgs type (two filled examples each) is published and lcm-logger writes what it hears, with a
WARMUP message of no known type first. Used by the event-log and MCAP export tests."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time

import pytest

from pigeonlcm.messages.types import filled_example
from synthetic_logs import START_US, registry, write_events

LCM_LOGGER = "/usr/bin/lcm-logger"
LCM_LOGPLAYER = "/usr/bin/lcm-logplayer"
URL = "udpm://239.255.76.67:7667?ttl=0"
PUBLISHER = r"""
import os, sys, time, lcm
url, ready_file, log_file = sys.argv[1], sys.argv[2], sys.argv[3]
from pigeonlcm.messages.event_log import LogReader
instance = lcm.LCM(url)
deadline = time.monotonic() + 20
while os.path.getsize(ready_file) == 0 and time.monotonic() < deadline:
    instance.publish("WARMUP", b"warmup!!")        # until the logger has written something
    time.sleep(0.05)
with LogReader(log_file) as reader:
    for event in reader:
        instance.publish(event.channel, event.data)
        time.sleep(0.002)
"""


def namespace_or_skip():
    netns = pytest.importorskip("pigeonlcm.runtime.netns")
    reason = netns.namespace_unavailable_reason()
    if reason is not None:
        pytest.skip(reason)
    for tool in (LCM_LOGGER, LCM_LOGPLAYER):
        if not os.access(tool, os.X_OK):
            pytest.skip(f"{tool} is not installed (apt-get install liblcm-bin)")
    return netns.NetworkNamespace()


def every_type_log(path):
    payloads = []
    for index, message_type in enumerate(registry().types):
        for variant in range(2):
            payloads.append(
                (
                    f"{message_type.short_name.upper()}_{variant}",
                    filled_example(message_type.message_class, variant).encode(),
                    START_US + (2 * index + variant) * 20_000,
                )
            )
    write_events(path, payloads)
    return payloads


def child_environment():
    environment = dict(os.environ)
    environment["PYTHONPATH"] = os.pathsep.join(path for path in sys.path if path)
    return environment


def record_with_lcm_logger(source, recorded) -> None:
    """Publishes the events of the log `source` in a new namespace while lcm-logger records them
    into `recorded`."""
    with namespace_or_skip() as namespace:
        logger = namespace.popen(
            [LCM_LOGGER, f"--lcm-url={URL}", "--flush-interval=10", "--force", str(recorded)],
            stdout=subprocess.DEVNULL,
            stderr=subprocess.PIPE,
        )
        try:
            deadline = time.monotonic() + 10
            while not recorded.exists() and time.monotonic() < deadline:
                time.sleep(0.02)
            published = namespace.run(
                [sys.executable, "-c", PUBLISHER, URL, str(recorded), str(source)],
                capture_output=True,
                text=True,
                timeout=60,
                env=child_environment(),
            )
            assert published.returncode == 0, published.stderr
            time.sleep(0.3)
        finally:
            logger.send_signal(signal.SIGINT)
            logger.wait(timeout=10)
