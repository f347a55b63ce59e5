"""Plain-text formatting shared by the log commands and spy: sizes in B/kB/MB, aligned rows, and
one decoded value as a table cell."""

from __future__ import annotations

from typing import Any, Iterable, List, Sequence


def format_size(size: float) -> str:
    for unit in ("B", "kB", "MB", "GB"):
        if abs(size) < 1000 or unit == "GB":
            return f"{size:.0f} {unit}" if unit == "B" else f"{size:.1f} {unit}"
        size /= 1000
    return f"{size:.1f} GB"


def format_rows(rows: Sequence[Sequence[str]], right_aligned: Iterable[int] = ()) -> List[str]:
    right = set(right_aligned)
    widths = [max(len(row[column]) for row in rows) for column in range(len(rows[0]))]
    return [
        "  ".join(
            cell.rjust(widths[column]) if column in right else cell.ljust(widths[column])
            for column, cell in enumerate(row)
        ).rstrip()
        for row in rows
    ]


def format_value(value: Any, max_items: int = 6) -> str:
    """One table cell: numbers in %g, bytes in hex, arrays with at most max_items numbers shown
    (then `…` and the shape)."""
    if isinstance(value, list):
        budget = [max_items]
        text = _format_list(value, budget, max_items)
        return text if budget[0] >= 0 else f"{text} ({'x'.join(map(str, _shape(value)))})"
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return f"{value:.6g}"
    if isinstance(value, (bytes, bytearray)):
        text = bytes(value).hex()
        return text if len(text) <= 16 else f"{text[:16]}…({len(value)} B)"
    if isinstance(value, dict):
        return "{" + ", ".join(f"{key}: {format_value(item, max_items)}" for key, item in value.items()) + "}"
    return str(value)


def _format_list(value: List[Any], budget: List[int], max_items: int) -> str:
    """budget[0]: leaves still to show; goes negative once something was elided."""
    cells = []
    for item in value:
        if budget[0] <= 0:
            cells.append("…")
            budget[0] = -1
            break
        if isinstance(item, list):
            cells.append(_format_list(item, budget, max_items))
        else:
            cells.append(format_value(item, max_items))
            budget[0] -= 1
    return "[" + " ".join(cells) + "]"


def _shape(value: Any) -> List[int]:
    shape = []
    while isinstance(value, list):
        shape.append(len(value))
        value = value[0] if value else None
    return shape
