"""The figure toolkit every plot of the package uses: an off-screen figure, the finishing of one
panel (labels, grid, legend, saved), obstacles to scale, the vehicles' colours, spans of avoidance
and compact PNGs."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.patches import Circle, Rectangle

if TYPE_CHECKING:
    from pigeonlcm.scenario.specs import ObstacleSpec


def new_figure(width: float = 7.0, height: float = 5.0):
    figure = Figure(figsize=(width, height), dpi=120)
    FigureCanvasAgg(figure)
    return figure, figure.add_subplot(1, 1, 1)


def finish_plot(figure: Figure, axes, path: str, title: str, ylabel: str, xlabel: str = "t (s)") -> str:
    axes.set_xlabel(xlabel)
    axes.set_ylabel(ylabel)
    axes.set_title(title)
    axes.grid(True, alpha=0.3)
    axes.legend(loc="best", fontsize=7, framealpha=0.8)
    figure.tight_layout()
    figure.savefig(path)
    return path


def obstacle_patch(spec: "ObstacleSpec", centre_xy: np.ndarray, **style):
    if spec.shape == "box":
        assert spec.half_extents is not None
        half_x, half_y = spec.half_extents[0], spec.half_extents[1]
        return Rectangle((centre_xy[0] - half_x, centre_xy[1] - half_y), 2 * half_x, 2 * half_y, **style)
    assert spec.radius is not None
    return Circle((centre_xy[0], centre_xy[1]), spec.radius, **style)


def avoidance_ring(spec: "ObstacleSpec", centre_xy: np.ndarray, avoidance_radius: float, line_width: float, label=None):
    """The dotted outline at R_o from the obstacle's surface (its footprint radius plus R_o)."""
    reach = spec.footprint_radius() + avoidance_radius
    return Circle((centre_xy[0], centre_xy[1]), reach, fill=False, ls=":", lw=line_width, edgecolor="gray", label=label)


def vehicle_colours(count: int):
    from matplotlib import colormaps

    palette = colormaps["tab10" if count <= 10 else "viridis"]
    return [palette(index if count <= 10 else index / max(count - 1, 1)) for index in range(count)]


def avoidance_spans(axes, times: np.ndarray, active: np.ndarray, label: str = "avoiding") -> None:
    if not active.any():
        return
    edges = np.flatnonzero(np.diff(np.concatenate([[0], active.astype(int), [0]])))
    for number, (start, stop) in enumerate(zip(edges[::2], edges[1::2])):
        end_time = times[min(stop, len(times) - 1)]
        axes.axvspan(times[start], end_time, color="tab:orange", alpha=0.15, lw=0, label=label if number == 0 else None)


def compact_png(path: str) -> str:
    """Rewrites a PNG with an adaptive 256-colour palette (line plots lose nothing visible and
    shrink three- to five-fold). Left as it is when Pillow is not there."""
    try:
        from PIL import Image
    except ImportError:  # pragma: no cover - Pillow comes with matplotlib
        return path
    with Image.open(path) as image:
        palette = image.convert("RGB").quantize(colors=256, method=Image.Quantize.MEDIANCUT)
    palette.save(path, optimize=True)
    return path
