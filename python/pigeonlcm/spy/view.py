"""The terminal view of `pigeon-swarm spy`: the channel table (type, count, rate, bandwidth, age),
below it the swarm panel or the decoded fields of the chosen channel, a help line. Built on the
standard library's curses, so it works in any terminal and over SSH. The layout is computed as
plain lines (`SpyView.lines`), which the tests read without a terminal; `run_live` draws them about
four times a second and waits on the LCM sockets and the keyboard together with select, so neither
blocks the other.

Keys: up/down (or k/j) choose a channel, Home/End the first/last, Enter shows its fields (Enter
again, Esc or Backspace goes back to the swarm panel), PgUp/PgDn scroll the fields, q quits."""

from __future__ import annotations

import curses
import locale
import os
import sys
import time
from typing import Any, Callable, Dict, List, Optional, Sequence, Tuple

from pigeonlcm.messages.formatting import format_rows, format_size, format_value
from pigeonlcm.messages.types import fingerprint_hex
from pigeonlcm.spy.channels import ChannelTraffic
from pigeonlcm.spy.listener import LcmListener
from pigeonlcm.spy.model import Traffic
from pigeonlcm.spy.swarm import LoopHealth, VehicleStatus

REFRESH_SECONDS = 0.25
LOOP_SHORT_NAMES = {"rate": "rate", "attitude": "att", "law": "law", "physics": "phys"}
KEYS_UP = (curses.KEY_UP, ord("k"))
KEYS_DOWN = (curses.KEY_DOWN, ord("j"))
KEYS_ENTER = (curses.KEY_ENTER, 10, 13)
KEYS_BACK = (27, curses.KEY_BACKSPACE, 127, 8, curses.KEY_LEFT)
KEYS_QUIT = (ord("q"), ord("Q"))
HELP = "up/down: channel   enter: fields   esc: swarm   pgup/pgdn: scroll   q: quit"

PLAIN, BOLD, REVERSE = 0, curses.A_BOLD, curses.A_REVERSE
Line = Tuple[str, int]


# ------------------------------------------------------------------------------------ formatting


def format_age(seconds: Optional[float]) -> str:
    if seconds is None:
        return "-"
    if seconds < 10:
        return f"{seconds:.2f} s"
    if seconds < 3600:
        return f"{seconds:.0f} s"
    return ">1 h"


def format_rate(rate: Optional[float]) -> str:
    if rate is None:
        return "-"
    return f"{rate:.1f}" if rate >= 0.95 else f"{rate:.3f}"


def format_bandwidth(bandwidth: Optional[float]) -> str:
    return "-" if bandwidth is None else f"{format_size(bandwidth)}/s"


def short_type_name(traffic: ChannelTraffic) -> str:
    if traffic.last_type is not None:
        return traffic.last_type.short_name
    return f"? {fingerprint_hex(traffic.last_data)}" if traffic.count else "-"


def channel_table(channels: Sequence[ChannelTraffic], now: float) -> List[str]:
    """The header and one row per channel, aligned."""
    # The authentication column only when tags are checked (spy --key-dir).
    checked = any(traffic.authentication for traffic in channels)
    rows: List[Sequence[str]] = [
        ("channel", "type", "count", "rate Hz", "bandwidth", "age", "authentic")[: 6 + checked]
    ]
    for traffic in channels:
        row = (
            traffic.channel,
            short_type_name(traffic),
            str(traffic.count),
            format_rate(traffic.rate_hz(now)),
            format_bandwidth(traffic.bandwidth_bytes_per_second(now)),
            format_age(traffic.age_seconds(now)),
            _format_authentication(traffic),
        )
        rows.append(row[: 6 + checked])
    return format_rows(rows, right_aligned={2, 3, 4, 5})


def _format_authentication(traffic: ChannelTraffic) -> str:
    """With --key-dir, on the authenticated channels: "412/415 (3 bad tag)"; "" elsewhere."""
    verdicts = traffic.authentication
    if not verdicts:
        return ""
    failed = ", ".join(f"{count} {verdict}" for verdict, count in sorted(verdicts.items()) if verdict != "authentic")
    return f"{verdicts.get('authentic', 0)}/{sum(verdicts.values())}" + (f" ({failed})" if failed else "")


def _format_loops(loops: Sequence[LoopHealth]) -> str:
    return (
        "  ".join(
            f"{LOOP_SHORT_NAMES.get(loop.name, loop.name)} {loop.wake_latency_p99_us / 1e3:.2f}/{loop.overruns}"
            for loop in loops
        )
        or "-"
    )


def _format_neighbour_ages(ages: Optional[List[Optional[float]]]) -> str:
    if ages is None:
        return "-"
    return " ".join("-" if age is None else f"{age:.2f}" for age in ages) or "-"


def _format_position(position: Optional[List[float]]) -> List[str]:
    if position is None:
        return ["-", "-", "-"]
    return [f"{value:.2f}" for value in position]


def swarm_panel(traffic: Traffic, now: float) -> List[str]:
    """The swarm's summary line, then a table of the vehicles."""
    plant = traffic.swarm.plant(now)
    vehicles = traffic.swarm.vehicles(now)
    parts = [f"swarm: {len(vehicles)} vehicle(s)"]
    if plant is not None:
        if plant.flight_time is not None:
            parts.append(f"flight {plant.flight_time:.1f} s ({plant.flight_state})")
        if plant.smallest_separation is not None:
            parts.append(f"min separation {plant.smallest_separation:.2f} m")
        if plant.loops:
            parts.append(f"plant loops {_format_loops(plant.loops)}")
    lines = ["   ".join(parts)]
    if not vehicles:
        lines.append("(no vehicle heard yet: GROUND_TRUTH, NEIGHBOUR_STATE, TELEMETRY_<i>, LOOP_TIMING_<i>)")
        return lines
    rows: List[Sequence[str]] = [
        ("id", "x m", "y m", "z m", "from", "mode", "seen", "neighbour ages s", "loops wake p99 ms/overruns")
    ]
    for status in vehicles:
        rows.append(
            (
                str(status.vehicle),
                *_format_position(status.position),
                status.position_source or "-",
                (status.mode or "-") + ("" if status.sensors_fresh in (None, True) else " (no sensors)"),
                format_age(_seen(status)),
                _format_neighbour_ages(status.neighbour_ages),
                _format_loops(status.loops),
            )
        )
    lines.extend(format_rows(rows, right_aligned={0, 1, 2, 3, 6}))
    return lines


def _seen(status: VehicleStatus) -> Optional[float]:
    """Age of the vehicle's newest message of any kind the panel uses."""
    ages = [
        age
        for age in (
            status.telemetry_age,
            status.loop_timing_age,
            status.heartbeat_age,
            status.position_age if status.position_source == "NEIGHBOUR_STATE" else None,
        )
        if age is not None
    ]
    return min(ages) if ages else None


def field_lines(message: Dict[str, Any], max_items: int, prefix: str = "") -> List[Tuple[str, str]]:
    """(name, value) of every field; nested structs and arrays of structs spelled out by name."""
    lines: List[Tuple[str, str]] = []
    for key, value in message.items():
        name = f"{prefix}{key}"
        if isinstance(value, dict):
            lines.extend(field_lines(value, max_items, f"{name}."))
        elif isinstance(value, list) and value and all(isinstance(item, dict) for item in value):
            for index, item in enumerate(value):
                lines.extend(field_lines(item, max_items, f"{name}[{index}]."))
        else:
            lines.append((name, format_value(value, max_items)))
    return lines


def render_text(traffic: Traffic, now: float, heading: str) -> str:
    """What `spy --once` prints without --json: the channel table and the swarm panel."""
    return "\n".join([heading, *channel_table(traffic.sorted_channels(), now), "", *swarm_panel(traffic, now)])


# ------------------------------------------------------------------------------------------ view


class SpyView:
    """The state of the live view (chosen channel, which pane, scroll) and its layout."""

    def __init__(self, traffic: Traffic, source: str) -> None:
        self.traffic = traffic
        self.source = source
        self.selected: Optional[str] = None  # channel name, so that it stays chosen when others appear
        self.showing_fields = False
        self.field_scroll = 0
        self._field_page = 10

    def _channel_names(self) -> List[str]:
        return sorted(self.traffic.channels)

    def selected_index(self) -> int:
        """The chosen row: the first until a key chooses another."""
        names = self._channel_names()
        if not names:
            return -1
        return names.index(self.selected) if self.selected in names else 0

    def handle_key(self, key: int) -> bool:
        """Applies one key; False when it asks to quit."""
        if key in KEYS_QUIT:
            return False
        names = self._channel_names()
        index = self.selected_index()
        if names and (key in KEYS_UP or key in KEYS_DOWN or key in (curses.KEY_HOME, curses.KEY_END)):
            if key in KEYS_UP:
                index = max(0, index - 1)
            elif key in KEYS_DOWN:
                index = min(len(names) - 1, index + 1)
            else:
                index = 0 if key == curses.KEY_HOME else len(names) - 1
            if names[index] != self.selected:
                self.field_scroll = 0
            self.selected = names[index]
        elif key in KEYS_ENTER:
            self.showing_fields = not self.showing_fields and bool(names)
            self.field_scroll = 0
        elif key in KEYS_BACK:
            self.showing_fields = False
        elif key == curses.KEY_NPAGE:
            self.field_scroll += self._field_page
        elif key == curses.KEY_PPAGE:
            self.field_scroll = max(0, self.field_scroll - self._field_page)
        return True

    def lines(self, width: int, height: int, now: float) -> List[Line]:
        """Exactly `height` lines (text, attribute), none longer than width."""
        channels = self.traffic.sorted_channels()
        index = self.selected_index()
        title = (
            f"pigeon-swarm spy  {self.source}   {len(channels)} channels   "
            f"{self.traffic.total_rate_hz(now):.0f} msg/s   "
            f"{format_bandwidth(self.traffic.total_bandwidth_bytes_per_second(now))}   "
            f"window {self.traffic.window_seconds:g} s"
        )
        table = channel_table(channels, now)
        bottom = (
            self._field_pane(width, now)
            if self.showing_fields
            else [(text, BOLD if number == 0 else PLAIN) for number, text in enumerate(swarm_panel(self.traffic, now))]
        )
        body_height = max(0, height - 3)  # title, table header, help line
        if not channels:
            table_rows = 0
        else:
            wanted_bottom = min(len(bottom) + 1, body_height // 2) if bottom else 0
            table_rows = max(min(len(channels), 3), body_height - wanted_bottom)
            table_rows = min(table_rows, len(channels), body_height)
        first = min(max(0, index - table_rows + 1), max(0, len(channels) - table_rows)) if table_rows else 0
        if index >= 0 and index < first:
            first = index
        out: List[Line] = [(title, REVERSE), (f"  {table[0]}", BOLD)]
        for row in range(first, first + table_rows):
            chosen = row == index
            out.append(((">" if chosen else " ") + " " + table[row + 1], REVERSE if chosen else PLAIN))
        if not channels:
            out.append(("  (no message yet on " + self.source + ")", PLAIN))
        space = height - 1 - len(out)
        if space > 1:
            out.append(("-" * width, PLAIN))
            space -= 1
            if self.showing_fields:
                header, fields = bottom[:1], bottom[1:]
                self._field_page = max(1, space - 1)
                self.field_scroll = min(self.field_scroll, max(0, len(fields) - (space - 1)))
                bottom = header + fields[self.field_scroll :]
            out.extend(bottom[:space])
        out = out[: max(0, height - 1)]
        out.extend([("", PLAIN)] * (height - 1 - len(out)))
        out.append((HELP, REVERSE))
        return [(_clip(text, width), attribute) for text, attribute in out[:height]]

    def _field_pane(self, width: int, now: float) -> List[Line]:
        names = self._channel_names()
        if not names:
            return [("no channel", BOLD)]
        traffic = self.traffic.channels[names[self.selected_index()]]
        header = (
            f"{traffic.channel}  {traffic.type_name or 'unknown type'}  message {traffic.count}, "
            f"{format_age(traffic.age_seconds(now))} ago, {len(traffic.last_data)} B"
        )
        message, problem = traffic.decoded()
        if message is None:
            return [(header, BOLD), (problem or "", PLAIN)]
        fields = field_lines(message, max_items=max(3, min(24, width // 9)))
        name_width = min(36, max(len(name) for name, _ in fields)) if fields else 0
        return [(header, BOLD)] + [(f"  {name.ljust(name_width)}  {value}", PLAIN) for name, value in fields]

    def draw(self, screen: Any, now: float) -> None:
        height, width = screen.getmaxyx()
        screen.erase()
        for row, (text, attribute) in enumerate(self.lines(width, height, now)):
            try:
                # the bottom-right cell cannot be written without curses moving the cursor past it
                screen.addnstr(row, 0, text, width - 1 if row == height - 1 else width, attribute)
            except curses.error:
                pass
        screen.refresh()


_ENCODING = "utf-8"


def _clip(text: str, width: int) -> str:
    if _ENCODING.lower().replace("-", "") != "utf8":
        text = text.replace("…", "~").encode(_ENCODING, "replace").decode(_ENCODING)
    return text[: max(0, width)]


# ---------------------------------------------------------------------------------------- running


def run_live(
    listener: LcmListener,
    view: SpyView,
    duration: Optional[float] = None,
    refresh_seconds: float = REFRESH_SECONDS,
    clock: Callable[[], float] = time.monotonic,
) -> int:
    """Runs the view in this terminal until q (or for `duration` seconds); returns 0."""
    global _ENCODING
    os.environ.setdefault("ESCDELAY", "25")  # Esc alone is not an arrow key's start: answer in 25 ms
    locale.setlocale(locale.LC_ALL, "")
    _ENCODING = locale.getpreferredencoding(False) or "ascii"
    return curses.wrapper(_loop, listener, view, duration, refresh_seconds, clock)


def _loop(
    screen: Any,
    listener: LcmListener,
    view: SpyView,
    duration: Optional[float],
    refresh_seconds: float,
    clock: Callable[[], float],
) -> int:
    try:
        curses.curs_set(0)
    except curses.error:
        pass
    screen.nodelay(True)
    screen.keypad(True)
    keyboard = sys.stdin.fileno()
    listener.discard_waiting()
    end = clock() + duration if duration is not None else None
    next_draw = clock()
    while True:
        now = clock()
        if end is not None and now >= end:
            return 0
        if now >= next_draw:
            _follow_terminal_size(screen)
            view.draw(screen, now)
            next_draw = now + refresh_seconds
        wake = next_draw if end is None else min(next_draw, end)
        listener.poll(wake - clock(), extra_fds=[keyboard])
        while True:
            key = screen.getch()
            if key == -1:
                break
            if not view.handle_key(key):
                return 0
            next_draw = clock()  # answer a key at once


def _follow_terminal_size(screen: Any) -> None:
    """Resizes curses to the terminal when a SIGWINCH went unnoticed (curses learns of a resize
    only through it, and a terminal resized just after start-up, as tmux does, can be missed)."""
    try:
        size = os.get_terminal_size(sys.stdout.fileno())
    except OSError:
        return
    if (size.lines, size.columns) != screen.getmaxyx():
        try:
            curses.resizeterm(size.lines, size.columns)
        except curses.error:
            pass
