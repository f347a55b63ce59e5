"""A private Linux network namespace whose loopback carries IP multicast, so that LCM's udpm://
traffic of a test or a benchmark stays inside it: nothing can reach another host (the namespace has
no interface but `lo`) and no other run on this machine hears it. Creating one needs root
(CAP_SYS_ADMIN); `namespace_unavailable_reason()` says why it cannot be made here.

    with NetworkNamespace() as namespace:
        namespace.run(["pigeon-swarm", "launch", "--vehicles", "4"])

or from a shell, `sudo .venv/bin/python -m pigeonlcm.runtime.netns pigeon-swarm launch --vehicles 4`.

It uses iproute2: `ip netns add NAME`, `ip -n NAME link set lo up`, `ip -n NAME link set lo multicast
on`, `ip -n NAME route add 224.0.0.0/4 dev lo`; commands run under `ip netns exec NAME`, and
`delete()` ends what is still running in it (by process id) and removes it."""

from __future__ import annotations

import os
import shutil
import signal
import subprocess
import time
import uuid
from typing import List, Optional, Sequence

MULTICAST_ROUTE = "224.0.0.0/4"
NAME_PREFIX = "pigeon-"
MAX_NAME_LENGTH = 15  # keeps the name usable as an interface-like identifier everywhere


class NamespaceError(RuntimeError):
    """An `ip` command failed; the message carries the command and what it printed."""


def ip_executable() -> Optional[str]:
    return shutil.which("ip") or next(
        (path for path in ("/usr/sbin/ip", "/sbin/ip", "/usr/bin/ip") if os.access(path, os.X_OK)), None
    )


def namespace_unavailable_reason() -> Optional[str]:
    """None when this process can create network namespaces, else why not (for pytest.skip)."""
    if not hasattr(os, "geteuid"):
        return "network namespaces need Linux"
    if os.geteuid() != 0:
        return "creating a network namespace needs root (CI runs as root; run the tests as root to include these)"
    if ip_executable() is None:
        return "iproute2's `ip` is not installed (apt-get install iproute2)"
    probe = NetworkNamespace()
    try:
        probe.create()
    except NamespaceError as error:
        return f"cannot create a network namespace here: {error}"
    finally:
        probe.delete()
    return None


def run_ip(arguments: Sequence[str]) -> str:
    """Runs `ip ARGUMENTS`; returns what it printed, raises NamespaceError when it fails."""
    executable = ip_executable()
    if executable is None:
        raise NamespaceError("iproute2's `ip` is not installed")
    command = [executable, *arguments]
    completed = subprocess.run(command, stdin=subprocess.DEVNULL, capture_output=True, text=True, check=False)
    if completed.returncode != 0:
        output = (completed.stderr or completed.stdout).strip()
        raise NamespaceError(f"`{' '.join(command)}` exited with {completed.returncode}: {output}")
    return completed.stdout


class NetworkNamespace:
    """One network namespace with multicast on its loopback (loopback_multicast=False: `lo` only up,
    for a namespace whose multicast goes out through another interface, host_network.py). A context
    manager: created on entry, deleted on exit (also when the block raises)."""

    def __init__(self, name: Optional[str] = None, loopback_multicast: bool = True) -> None:
        if name is None:
            name = NAME_PREFIX + uuid.uuid4().hex[: MAX_NAME_LENGTH - len(NAME_PREFIX)]
        if not name or len(name) > MAX_NAME_LENGTH or not all(c.isalnum() or c in "-_." for c in name):
            raise ValueError(f"name: {name!r}: expected at most {MAX_NAME_LENGTH} letters, digits, '-', '_' or '.'")
        self.name = name
        self.loopback_multicast = loopback_multicast
        self.created = False

    def create(self) -> "NetworkNamespace":
        run_ip(["netns", "add", self.name])
        self.created = True
        try:
            run_ip(["-n", self.name, "link", "set", "lo", "up"])
            if self.loopback_multicast:
                run_ip(["-n", self.name, "link", "set", "lo", "multicast", "on"])
                run_ip(["-n", self.name, "route", "add", MULTICAST_ROUTE, "dev", "lo"])
        except BaseException:  # also Ctrl-C: nothing half-made stays behind
            self.delete()
            raise
        return self

    def command(self, argv: Sequence[str]) -> List[str]:
        """argv prefixed so that it runs inside the namespace."""
        executable = ip_executable() or "ip"
        return [executable, "netns", "exec", self.name, *argv]

    def run(self, argv: Sequence[str], **keywords) -> subprocess.CompletedProcess:
        """subprocess.run inside the namespace (same keywords)."""
        return subprocess.run(self.command(argv), **keywords)

    def popen(self, argv: Sequence[str], **keywords) -> subprocess.Popen:
        """subprocess.Popen inside the namespace (same keywords). `ip netns exec` execs the command,
        so the Popen's pid is the command's own and signals sent to it reach it."""
        return subprocess.Popen(self.command(argv), **keywords)

    def process_ids(self) -> List[int]:
        executable = ip_executable()
        if executable is None or not self.created:
            return []
        completed = subprocess.run(
            [executable, "netns", "pids", self.name], capture_output=True, text=True, check=False
        )
        return [int(word) for word in completed.stdout.split() if word.isdigit()]

    def delete(self, grace_seconds: float = 2.0) -> None:
        """Ends the processes still inside (SIGTERM, then SIGKILL after grace_seconds), then removes
        the namespace. Safe to call twice."""
        if not self.created:
            return
        remaining = self.process_ids()
        for pid in remaining:
            _signal(pid, signal.SIGTERM)
        deadline = time.monotonic() + grace_seconds
        while remaining and time.monotonic() < deadline:
            time.sleep(0.05)
            remaining = [pid for pid in self.process_ids() if pid in remaining]
        for pid in remaining:
            _signal(pid, signal.SIGKILL)
        try:
            run_ip(["netns", "delete", self.name])
        except NamespaceError:
            if os.path.exists(os.path.join("/run/netns", self.name)):
                raise
        self.created = False

    def __enter__(self) -> "NetworkNamespace":
        return self.create()

    def __exit__(self, *exception) -> None:
        self.delete()

    def __repr__(self) -> str:
        return f"NetworkNamespace({self.name!r})"


def _signal(pid: int, number: int) -> None:
    try:
        os.kill(pid, number)
    except ProcessLookupError:
        pass


def main(argv: Optional[Sequence[str]] = None) -> int:
    """`python -m pigeonlcm.runtime.netns [--] COMMAND ...`: runs COMMAND in a fresh namespace (as root), e.g.
    `sudo .venv/bin/python -m pigeonlcm.runtime.netns pigeon-swarm launch --vehicles 4`; deletes it after."""
    import sys

    arguments = list(sys.argv[1:] if argv is None else argv)
    if arguments[:1] == ["--"]:
        arguments = arguments[1:]
    if not arguments or arguments[0] in ("-h", "--help"):
        print(main.__doc__.split("\n\n")[0].strip(), file=sys.stderr)
        return 0 if arguments else 2
    reason = namespace_unavailable_reason()
    if reason is not None:
        print(f"pigeonlcm.runtime.netns: {reason}", file=sys.stderr)
        return 2
    with NetworkNamespace() as namespace:
        process = namespace.popen(arguments)
        while True:
            try:
                return process.wait()
            except KeyboardInterrupt:  # Ctrl-C reached the command too (same process group): let it end
                continue


if __name__ == "__main__":
    raise SystemExit(main())
