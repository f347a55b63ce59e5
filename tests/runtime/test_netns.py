"""The private network namespace helper (pigeonlcm.runtime.netns): loopback up with multicast and the
multicast route, LCM udpm:// works inside, nothing leaks to another namespace, and deleting it ends
what still runs inside. Tests that create namespaces need root and skip otherwise, saying so."""

from __future__ import annotations

import os
import subprocess
import sys
import textwrap
import time

import pytest

from pigeonlcm.runtime import netns
from pigeonlcm.runtime.netns import NamespaceError, NetworkNamespace, namespace_unavailable_reason

UNAVAILABLE = namespace_unavailable_reason()
needs_namespace = pytest.mark.skipif(UNAVAILABLE is not None, reason=UNAVAILABLE or "")

# Publishes one message on a udpm group and reports whether it heard it back (LCM's loopback).
ROUND_TRIP = textwrap.dedent("""
    import sys, lcm
    bus = lcm.LCM("udpm://239.255.76.67:7999?ttl=0")
    heard = []
    bus.subscribe("PROBE", lambda channel, data: heard.append(data))
    bus.publish("PROBE", b"inside")
    bus.handle_timeout(1000)
    print("heard" if heard == [b"inside"] else "silent")
""")

# Listens for a while and prints how many messages it heard.
LISTEN = textwrap.dedent("""
    import sys, time, lcm
    bus = lcm.LCM("udpm://239.255.76.67:7999?ttl=0")
    heard = []
    bus.subscribe("PROBE", lambda channel, data: heard.append(data))
    print("ready", flush=True)
    deadline = time.monotonic() + float(sys.argv[1])
    while time.monotonic() < deadline:
        bus.handle_timeout(100)
    print(len(heard), flush=True)
""")

PUBLISH = textwrap.dedent("""
    import time, lcm
    bus = lcm.LCM("udpm://239.255.76.67:7999?ttl=0")
    for _ in range(20):
        bus.publish("PROBE", b"x")
        time.sleep(0.02)
""")


def test_names_are_checked():
    with pytest.raises(ValueError, match="name"):
        NetworkNamespace("has space")
    with pytest.raises(ValueError, match="at most 15"):
        NetworkNamespace("x" * 16)
    assert NetworkNamespace().name.startswith("pigeon-")
    assert NetworkNamespace().name != NetworkNamespace().name


def test_the_reason_names_root_when_not_root(monkeypatch):
    monkeypatch.setattr(os, "geteuid", lambda: 1000)
    reason = namespace_unavailable_reason()
    assert reason is not None and "root" in reason


def test_commands_run_under_ip_netns_exec():
    namespace = NetworkNamespace("pigeon-check")
    command = namespace.command(["echo", "hi"])
    assert command[1:] == ["netns", "exec", "pigeon-check", "echo", "hi"]


@needs_namespace
def test_loopback_is_up_with_multicast_and_its_route():
    with NetworkNamespace() as namespace:
        assert os.path.exists(os.path.join("/run/netns", namespace.name))
        links = namespace.run(["ip", "-o", "link", "show"], capture_output=True, text=True, check=True).stdout
        assert [line.split(":")[1].strip() for line in links.splitlines()] == ["lo"]  # nothing to leave by
        flags = links.split("<")[1].split(">")[0].split(",")
        assert "UP" in flags and "MULTICAST" in flags
        routes = namespace.run(
            ["ip", "route", "show", "table", "all"], capture_output=True, text=True, check=True
        ).stdout
        assert any(line.startswith("224.0.0.0/4 dev lo") for line in routes.splitlines())
        name = namespace.name
    assert not os.path.exists(os.path.join("/run/netns", name))


@needs_namespace
def test_lcm_multicast_works_inside():
    with NetworkNamespace() as namespace:
        result = namespace.run([sys.executable, "-c", ROUND_TRIP], capture_output=True, text=True, timeout=30)
        assert result.returncode == 0, result.stderr
        assert result.stdout.strip() == "heard"


@needs_namespace
def test_traffic_stays_inside_its_namespace():
    with NetworkNamespace() as inside, NetworkNamespace() as outside:
        listeners = [
            namespace.popen([sys.executable, "-c", LISTEN, "2.0"], stdout=subprocess.PIPE, text=True)
            for namespace in (inside, outside)
        ]
        for listener in listeners:
            assert listener.stdout.readline().strip() == "ready"
        publisher = inside.run([sys.executable, "-c", PUBLISH], capture_output=True, text=True, timeout=30)
        assert publisher.returncode == 0, publisher.stderr
        counts = [int(listener.communicate(timeout=30)[0].strip()) for listener in listeners]
        assert counts == [20, 0]


@needs_namespace
def test_delete_ends_what_still_runs_inside_and_survives_a_failing_block():
    with pytest.raises(RuntimeError, match="boom"):
        with NetworkNamespace() as namespace:
            sleeper = namespace.popen(["sleep", "60"])
            deadline = time.monotonic() + 10.0  # `ip netns exec` enters the namespace, then execs sleep
            while sleeper.pid not in namespace.process_ids() and time.monotonic() < deadline:
                time.sleep(0.02)
            assert sleeper.pid in namespace.process_ids()
            raise RuntimeError("boom")
    assert sleeper.wait(timeout=10) == -15  # SIGTERM from delete()
    assert not os.path.exists(os.path.join("/run/netns", namespace.name))
    namespace.delete()  # twice is harmless


@needs_namespace
def test_a_failing_ip_command_is_an_error_naming_it():
    with NetworkNamespace() as namespace:
        with pytest.raises(NamespaceError, match="netns add"):
            NetworkNamespace(namespace.name).create()  # the name is taken


def test_ip_is_found():
    if netns.ip_executable() is None:
        pytest.skip("iproute2 is not installed")
    assert os.access(netns.ip_executable(), os.X_OK)


@needs_namespace
def test_the_module_runs_a_command_in_a_fresh_namespace_and_passes_its_status_on():
    result = subprocess.run(
        [sys.executable, "-m", "pigeonlcm.runtime.netns", "--", "sh", "-c", "ip -o link show; exit 3"],
        capture_output=True,
        text=True,
        timeout=60,
        env=dict(os.environ, PYTHONPATH=os.pathsep.join(sys.path)),
    )
    assert result.returncode == 3, result.stderr
    assert [line.split(":")[1].strip() for line in result.stdout.splitlines()] == ["lo"]
