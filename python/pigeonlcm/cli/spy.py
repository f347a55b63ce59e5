"""`pigeon-swarm spy [--lcm-url URL] [--monitor-url URL] [--vehicles N [--vehicle-url-template T]] [--once [--json]]
[--duration S] [--window S]`: a live terminal view of the LCM traffic, like lcm-spy (spy/model.py,
spy/view.py). `--once` listens for --duration seconds and prints one snapshot (--json: one JSON
object for scripts) and exits 0. See docs/spy.md."""

from __future__ import annotations

import argparse
import json
import sys
import time
from typing import List

from pigeonlcm.cli.arguments import UsageError, load_keys_or_usage_error, positive_seconds, vehicle_count

# the same checks as launch's --vehicles and --duration

DEFAULT_ONCE_SECONDS = 2.0


def register(subparsers, name: str) -> None:
    from pigeonlcm.runtime.bus import DEFAULT_LCM_URL, DEFAULT_MONITOR_URL, DEFAULT_VEHICLE_URL_TEMPLATE
    from pigeonlcm.spy.channels import DEFAULT_WINDOW_SECONDS

    parser = subparsers.add_parser(
        name,
        help="live view of the LCM channels and the swarm, like lcm-spy, in the terminal",
        description="Show every channel heard on the LCM URL (type by fingerprint, count, rate, bandwidth, age of "
        "the last message), the decoded fields of a chosen channel and a swarm panel (position, mode, "
        "neighbour ages, loop health per vehicle). Keys: up/down choose, enter fields, q quits. "
        "See docs/spy.md.",
    )
    parser.add_argument(
        "--lcm-url",
        default=DEFAULT_LCM_URL,
        metavar="URL",
        help=f"the shared LCM URL to watch (default {DEFAULT_LCM_URL})",
    )
    parser.add_argument(
        "--monitor-url",
        default=DEFAULT_MONITOR_URL,
        metavar="URL",
        help="the monitor URL to watch too: ground truth, telemetry, loop timing, heartbeats "
        f"(default {DEFAULT_MONITOR_URL})",
    )
    parser.add_argument(
        "--vehicles",
        type=vehicle_count,
        default=None,
        metavar="N",
        help="also watch the per-vehicle URLs of vehicles 0..N-1 (SENSORS_<i>, MOTORS_<i> at 250 Hz; "
        "off by default, they are kept off the shared group)",
    )
    parser.add_argument(
        "--vehicle-url-template",
        default=None,
        metavar="T",
        help="per-vehicle URL with {port} = 7700 + id (or {id}); needs --vehicles "
        f"(default {DEFAULT_VEHICLE_URL_TEMPLATE})",
    )
    parser.add_argument(
        "--once", action="store_true", help="listen for --duration seconds, print one snapshot and exit"
    )
    parser.add_argument("--json", action="store_true", help="with --once: the snapshot as one JSON object")
    parser.add_argument(
        "--duration",
        type=positive_seconds,
        default=None,
        metavar="S",
        help=f"with --once: seconds to listen (default {DEFAULT_ONCE_SECONDS:g}); live: quit after S "
        "seconds (default: on q)",
    )
    parser.add_argument(
        "--window",
        type=positive_seconds,
        default=None,
        metavar="S",
        help=f"seconds of the sliding window for rates and bandwidth (default {DEFAULT_WINDOW_SECONDS:g}; "
        "with --once: the whole --duration)",
    )
    parser.add_argument(
        "--key-dir",
        metavar="DIR",
        default=None,
        help="the flight's keys (swarm.key, station.pub): count per channel the messages that authenticate and "
        "those that do not (docs/security.md)",
    )
    parser.set_defaults(func=run)


def watched_urls(args) -> List[str]:
    from pigeonlcm.runtime.bus import DEFAULT_VEHICLE_URL_TEMPLATE, vehicle_url

    if args.vehicle_url_template is not None and args.vehicles is None:
        raise UsageError("--vehicle-url-template: needs --vehicles N (how many vehicles' URLs to watch)")
    template = args.vehicle_url_template or DEFAULT_VEHICLE_URL_TEMPLATE
    urls = [args.lcm_url] + ([args.monitor_url] if args.monitor_url != args.lcm_url else [])
    for vehicle in range(args.vehicles or 0):
        try:
            url = vehicle_url(template, vehicle)
        except (KeyError, IndexError, ValueError) as error:
            raise UsageError(
                f"--vehicle-url-template: {template!r}: expected a URL with {{port}} or {{id}} ({error})"
            ) from None
        if url not in urls:
            urls.append(url)
    return urls


def run(args: argparse.Namespace) -> int:
    from pigeonlcm.messages.types import default_registry
    from pigeonlcm.spy.channels import DEFAULT_WINDOW_SECONDS
    from pigeonlcm.spy.listener import LcmListener, ListenError
    from pigeonlcm.spy.model import Traffic

    if args.json and not args.once:
        raise UsageError("--json: only with --once (the live view is for a terminal)")
    urls = watched_urls(args)
    live = not args.once
    if live and not (sys.stdin.isatty() and sys.stdout.isatty()):
        raise UsageError("the live view needs a terminal; for scripts use --once [--json]")
    once_seconds = args.duration if args.duration is not None else DEFAULT_ONCE_SECONDS
    if args.window is not None:
        window = args.window
    else:
        window = DEFAULT_WINDOW_SECONDS if live else once_seconds + 1.0  # --once: every message heard counts
    traffic = Traffic(default_registry(), window, load_keys_or_usage_error(args.key_dir))
    try:
        listener = LcmListener(urls, traffic)
    except ListenError as error:
        print(f"pigeon-swarm spy: error: {error}", file=sys.stderr)
        return 1
    source = " + ".join(urls[:2]) + (f" (+{len(urls) - 2} vehicle URLs)" if len(urls) > 2 else "")
    if live:
        from pigeonlcm.spy.view import SpyView, run_live

        return run_live(listener, SpyView(traffic, source), args.duration)
    print(f"pigeon-swarm spy: listening to {source} for {once_seconds:g} s", file=sys.stderr, flush=True)
    listener.discard_waiting()
    started = time.monotonic()
    listener.listen(once_seconds)
    now = time.monotonic()
    if args.json:
        snapshot = traffic.snapshot(now, urls=urls, listened_s=now - started)
        print(json.dumps(snapshot, indent=2, allow_nan=False))
    else:
        from pigeonlcm.spy.view import render_text

        print(
            render_text(traffic, now, f"pigeon-swarm spy: {source}, {now - started:.1f} s, {traffic.messages} messages")
        )
    return 0
