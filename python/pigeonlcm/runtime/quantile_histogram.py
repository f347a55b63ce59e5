"""Percentiles of a stream of non-negative values (neighbour-state ages, message latencies) in fixed
memory: a histogram of logarithmic bins, each 0.1 % wide, from 1 µs to 10^4 s (the count of a value
beyond is kept in the last bin), plus the exact count, minimum and maximum. A percentile is numpy's
(linear interpolation between the two order statistics around its rank), each order statistic
taken as its bin's centre: within 0.05 % of the value numpy gives on the values themselves, or
0.5 µs below 1 µs. So a flight summary's memory for them does not grow with the flight."""

from __future__ import annotations

import math
from typing import Any, Dict, Optional

import numpy as np

SMALLEST = 1e-6
LARGEST = 1e4
RATIO = 1.001
_LOG_RATIO = math.log(RATIO)
BINS = int(math.ceil(math.log(LARGEST / SMALLEST) / _LOG_RATIO)) + 2  # bin 0: below SMALLEST


class QuantileHistogram:
    def __init__(self) -> None:
        self.counts = np.zeros(BINS, dtype=np.int64)
        self.count = 0
        self.maximum = -math.inf
        self.minimum = math.inf

    def add(self, values: Any) -> None:
        """Adds the finite values among `values` (a number or an array); negative ones count as 0."""
        values = np.asarray(values, dtype=float).ravel()
        values = values[np.isfinite(values)]
        if not values.size:
            return
        values = np.maximum(values, 0.0)
        self.count += int(values.size)
        self.maximum = max(self.maximum, float(values.max()))
        self.minimum = min(self.minimum, float(values.min()))
        with np.errstate(divide="ignore"):
            bins = np.floor(np.log(np.maximum(values, SMALLEST) / SMALLEST) / _LOG_RATIO).astype(np.int64) + 1
        bins[values < SMALLEST] = 0
        np.add.at(self.counts, np.minimum(bins, BINS - 1), 1)

    def _order_statistic(self, rank: int, cumulative: np.ndarray) -> float:
        """The value of the rank-th smallest (from 0), as its bin's centre, within [minimum, maximum]."""
        if rank == 0:
            return self.minimum
        if rank == self.count - 1:
            return self.maximum
        index = int(np.searchsorted(cumulative, rank, side="right"))
        if index == 0:
            value = 0.5 * SMALLEST
        else:
            value = SMALLEST * RATIO ** (index - 1) * math.sqrt(RATIO)
        return min(max(value, self.minimum), self.maximum)

    def percentile(self, q: float) -> Optional[float]:
        """numpy.percentile(values, q) as the bins give it; None without a value."""
        if not self.count:
            return None
        cumulative = np.cumsum(self.counts)
        position = q / 100.0 * (self.count - 1)
        below, above = int(math.floor(position)), int(math.ceil(position))
        low = self._order_statistic(below, cumulative)
        if above == below:
            return low
        high = self._order_statistic(above, cumulative)
        return low + (high - low) * (position - below)

    def percentiles(self, scale: float = 1.0) -> Dict[str, Optional[float]]:
        """p50, p99 and max times scale, and the count (as flight_summary.percentiles gives them)."""
        if not self.count:
            return {"p50": None, "p99": None, "max": None, "samples": 0}
        return {
            "p50": self.percentile(50) * scale,
            "p99": self.percentile(99) * scale,
            "max": self.maximum * scale,
            "samples": self.count,
        }
