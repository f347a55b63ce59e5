"""A text progress bar for long runs, on stderr: simulated time out of the total and the real-time
factor (simulated seconds per wall-clock second). On a terminal it redraws one line; elsewhere (a
log, CI) it prints a plain line every tenth of the run."""

from __future__ import annotations

import sys
import time
from typing import Callable, Optional, TextIO


class ProgressBar:
    def __init__(
        self,
        total_seconds: float,
        label: str = "",
        stream: Optional[TextIO] = None,
        width: int = 30,
        clock: Callable[[], float] = time.monotonic,
        interactive: Optional[bool] = None,
        unit: str = "s sim",
        rate_unit: str = "x real time",
    ) -> None:
        self.total_seconds = max(float(total_seconds), 1e-9)
        self.label = label
        self.stream = stream if stream is not None else sys.stderr
        self.width = width
        self.clock = clock
        self.started = clock()
        is_terminal = getattr(self.stream, "isatty", lambda: False)()
        self.interactive = is_terminal if interactive is None else interactive
        self._next_plain_fraction = 0.1
        self._last_plain_seconds: Optional[float] = None
        self._last_line_length = 0
        self._finished = False
        # What is counted (default: simulated seconds, their rate the real-time factor).
        self.unit = unit
        self.rate_unit = rate_unit

    def line(self, simulated_seconds: float) -> str:
        fraction = min(max(simulated_seconds / self.total_seconds, 0.0), 1.0)
        filled = int(round(fraction * self.width))
        elapsed = self.clock() - self.started
        factor = (
            f"{simulated_seconds / elapsed:7.1f}{self.rate_unit}"
            if elapsed > 0
            else f"      - {self.rate_unit.lstrip('x').strip()}"
        )
        prefix = f"{self.label} " if self.label else ""
        return (
            f"{prefix}[{'#' * filled}{'.' * (self.width - filled)}] "
            f"{simulated_seconds:7.1f} / {self.total_seconds:.1f} {self.unit}  {factor}"
        )

    def update(self, simulated_seconds: float) -> bool:
        """Shows simulated_seconds; returns True so that it can be a simulate() progress callback."""
        fraction = simulated_seconds / self.total_seconds
        if self.interactive:
            text = self.line(simulated_seconds)
            padding = " " * max(self._last_line_length - len(text), 0)
            self.stream.write("\r" + text + padding)
            self._last_line_length = len(text)
            self.stream.flush()
        elif fraction >= self._next_plain_fraction - 1e-9:
            self.stream.write(self.line(simulated_seconds) + "\n")
            self.stream.flush()
            self._last_plain_seconds = simulated_seconds
            while self._next_plain_fraction <= fraction + 1e-9:
                self._next_plain_fraction += 0.1
        return True

    __call__ = update

    def finish(self, simulated_seconds: Optional[float] = None) -> None:
        if self._finished:
            return
        self._finished = True
        final = self.total_seconds if simulated_seconds is None else simulated_seconds
        if self.interactive:
            self.update(final)
            self.stream.write("\n")
        elif self._last_plain_seconds != final:
            self.stream.write(self.line(final) + "\n")
        self.stream.flush()
