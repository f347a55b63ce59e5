"""The LCM listener of `pigeon-swarm spy`: subscribes to every channel of the watched URLs and
feeds what it hears into Traffic with the time of arrival; the only part of spy that reads the
clock."""

from __future__ import annotations

import select
import time
from typing import Any, Callable, Iterable, List, Sequence

from pigeonlcm.spy.channels import MAX_MESSAGES_PER_POLL
from pigeonlcm.spy.model import Traffic


class ListenError(RuntimeError):
    """An LCM URL could not be opened (a bad URL, or no multicast route for udpm)."""


class LcmListener:
    """Subscribes to every channel of one or more LCM URLs and hands each message, with the
    monotonic time it was handled, to a Traffic. `poll(timeout)` waits on the LCM file
    descriptors (and on `extra_fds`, e.g. the terminal) with select, so it never blocks longer
    than asked."""

    def __init__(
        self, urls: Sequence[str], traffic: Traffic, clock: Callable[[], float] = time.monotonic, lcm_module: Any = None
    ) -> None:
        if lcm_module is None:
            try:
                import lcm as lcm_module
            except ImportError:
                raise ListenError("spy needs the Python package 'lcm' (pip install lcm)") from None
        self.urls = list(urls)
        self.traffic = traffic
        self.clock = clock
        self._instances = []
        self._discarding = False
        for url in self.urls:
            try:
                instance = lcm_module.LCM(url)
            except (RuntimeError, OSError, ValueError) as error:
                raise ListenError(
                    f"cannot open LCM URL {url!r} ({error}); for udpm:// the host needs a "
                    f"multicast route (ip route add 224.0.0.0/4 dev lo) — see docs/spy.md"
                ) from None
            instance.subscribe(".*", self._handler)
            self._instances.append(instance)
        self._by_fd = {instance.fileno(): instance for instance in self._instances}

    def _handler(self, channel: str, data: bytes) -> None:
        if not self._discarding:
            self.traffic.observe(channel, bytes(data), self.clock())

    def discard_waiting(self) -> None:
        """Drops the messages queued since the subscription (call just before listening): they
        would all get the same receive time and inflate the first rates."""
        self._discarding = True
        try:
            self.poll(0.0)
        finally:
            self._discarding = False

    def poll(self, timeout_seconds: float, extra_fds: Iterable[int] = ()) -> List[int]:
        """Waits up to timeout_seconds for a message or for one of extra_fds; then handles every
        message already waiting (at most MAX_MESSAGES_PER_POLL) and returns the extra_fds that are
        readable. Returns early once something arrived; never blocks on a partial message."""
        extra = list(extra_fds)
        watched = list(self._by_fd) + extra
        readable, _, _ = select.select(watched, [], [], max(0.0, timeout_seconds))
        for _ in range(MAX_MESSAGES_PER_POLL):
            ready_extra = [fd for fd in readable if fd not in self._by_fd]
            lcm_ready = [fd for fd in readable if fd in self._by_fd]
            for fd in lcm_ready:
                self._by_fd[fd].handle_timeout(0)
            if ready_extra or not lcm_ready:
                return ready_extra
            readable, _, _ = select.select(watched, [], [], 0.0)
        return []

    def listen(self, seconds: float) -> None:
        end = self.clock() + seconds
        while True:
            remaining = end - self.clock()
            if remaining <= 0:
                return
            self.poll(remaining)
