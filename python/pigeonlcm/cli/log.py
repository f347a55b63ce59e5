"""`pigeon-swarm log info|show|plot|export|replay|check FILE`: tools over LCM event logs (those of
pigeon-logger and Debian's lcm-logger). Bad input (a missing file, a bad regular expression, a
missing optional package) exits 2 with one line; `log check` exits 1 when the log is damaged."""

from __future__ import annotations

import argparse
import json
import math
import os
import sys
from typing import List, Optional

from pigeonlcm.cli.arguments import (
    UsageError,
    check_output_directory,
    load_keys_or_usage_error,
    positive_integer,
    staged_output_directory,
)
from pigeonlcm.messages.types import TypeRegistry, default_registry


def _positive_speed(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r}: expected a positive number") from None
    if not (value > 0 and math.isfinite(value)):
        raise argparse.ArgumentTypeError(f"{text!r}: expected a positive finite number")
    return value


def register(subparsers, name: str) -> None:
    parser = subparsers.add_parser(
        name,
        help="inspect, plot, export, replay and check LCM log files",
        description="Tools over LCM event logs (pigeon-logger, lcm-logger). Messages are recognised by "
        "their fingerprint among the pigeon_msgs types (and --types packages). See docs/logs.md.",
    )
    commands = parser.add_subparsers(dest="log_command", metavar="SUBCOMMAND")
    commands.required = True

    def add(name: str, help_text: str, function, channel: bool = False):
        command = commands.add_parser(name, help=help_text, description=help_text[0].upper() + help_text[1:] + ".")
        command.add_argument("file", metavar="FILE", help="LCM log file")
        command.add_argument(
            "--types",
            metavar="PACKAGE",
            action="append",
            default=[],
            help="also recognise the types of this lcm-gen Python package (a module name, "
            "or the package's directory); repeatable",
        )
        if channel:
            command.add_argument(
                "--channel",
                metavar="REGEX",
                default=None,
                help="only channels whose whole name matches this regular expression "
                "(as LCM subscriptions: TELEMETRY_.*)",
            )
        command.set_defaults(func=function)
        return command

    info = add("info", "channels, types, message counts, rates and duration of a log", run_info)
    info.add_argument("--json", action="store_true", help="print the summary as one JSON object")

    show = add("show", "print the decoded messages of a log", run_show, channel=True)
    show.add_argument("--json", action="store_true", help="one JSON object per message (JSON lines)")
    show.add_argument(
        "--fields", metavar="NAMES", default=None, help="comma-separated top-level fields to print (default: all)"
    )
    show.add_argument("--limit", metavar="N", type=positive_integer, default=None, help="stop after N messages")
    show.add_argument(
        "--items",
        metavar="N",
        type=positive_integer,
        default=6,
        help="table mode: array elements shown per cell before eliding (default 6)",
    )

    plot = add(
        "plot",
        "plot the paths, inter-vehicle distances, obstacle clearance and loop timing of a recorded flight",
        run_plot,
    )
    plot.add_argument("--out", metavar="DIR", default=None, help="output directory (default FILE_STEM_plots)")

    export = add(
        "export",
        "write one CSV or Parquet file per channel with the messages' flattened fields",
        run_export,
        channel=True,
    )
    export.add_argument(
        "--format",
        choices=("csv", "parquet", "mcap"),
        default="csv",
        help="file format (default csv); mcap: one MCAP file for Foxglove/Lichtblick (docs/viewers.md)",
    )
    export.add_argument(
        "--out",
        metavar="PATH",
        default=None,
        help="output directory (default FILE_STEM_csv or FILE_STEM_parquet); for mcap the file (default FILE_STEM.mcap)",
    )

    replay = add(
        "replay", "republish a log's messages with their original timing, like lcm-logplayer", run_replay, channel=True
    )
    replay.add_argument(
        "--speed", metavar="X", type=_positive_speed, default=1.0, help="time scale: 2 plays twice as fast (default 1)"
    )
    replay.add_argument(
        "--lcm-url", metavar="URL", default=None, help="LCM provider URL (default: $LCM_DEFAULT_URL or LCM's default)"
    )
    replay.add_argument("--quiet", action="store_true", help="no summary on stderr")

    check = add("check", "integrity report of a log; exits 1 when it is damaged", run_check)
    check.add_argument("--json", action="store_true", help="print the report as one JSON object")
    check.add_argument(
        "--strict",
        action="store_true",
        help="also exit 1 on warnings (unknown types, timestamps backwards, sequence gaps)",
    )
    check.add_argument(
        "--key-dir",
        metavar="DIR",
        default=None,
        help="verify the tag of every NEIGHBOUR_STATE, OBSTACLES and COMMAND with the flight's keys (swarm.key, "
        "station.pub); exit 1 when one does not verify",
    )


def _log_file(path: str) -> str:
    if not os.path.exists(path):
        raise UsageError(f"{path!r}: No such file")
    if not os.path.isfile(path):
        raise UsageError(f"{path!r}: expected an LCM log file (it is a directory or a device)")
    if not os.access(path, os.R_OK):
        raise UsageError(f"{path!r}: cannot be read (permission denied)")
    return path


def _registry(args) -> TypeRegistry:
    for package in args.types:
        probe = TypeRegistry()
        if probe.add_package(package) == 0:
            reason = probe.problems[0] if probe.problems else "no lcm-gen message classes in it"
            raise UsageError(f"--types: {package!r}: {reason}")
    return default_registry(tuple(args.types))


def _channel_pattern(args):
    from pigeonlcm.logs.events import compile_channel_pattern

    try:
        return compile_channel_pattern(args.channel)
    except ValueError as error:
        raise UsageError(str(error)) from None


def _default_directory(path: str, suffix: str) -> str:
    stem = os.path.splitext(os.path.basename(path))[0] or "log"
    return os.path.join(os.path.dirname(path), f"{stem}_{suffix}")


def _quiet_broken_pipe() -> int:
    """Someone closed our stdout (`| head`): stop quietly, as command line tools do."""
    devnull = os.open(os.devnull, os.O_WRONLY)
    os.dup2(devnull, sys.stdout.fileno())
    return 0


def run_info(args) -> int:
    from pigeonlcm.logs.info import format_log_info, read_log_info

    path = _log_file(args.file)
    summary = read_log_info(path, _registry(args))
    print(json.dumps(summary.as_dict(), indent=2) if args.json else format_log_info(summary))
    return 0


def run_show(args) -> int:
    from pigeonlcm.logs.events import decode_event, format_integrity
    from pigeonlcm.logs.show import MessageTable, event_as_json
    from pigeonlcm.messages.event_log import LogReader

    path = _log_file(args.file)
    pattern = _channel_pattern(args)
    registry = _registry(args)
    fields: Optional[List[str]] = (
        [name.strip() for name in args.fields.split(",") if name.strip()] if args.fields else None
    )
    shown = 0
    try:
        with LogReader(path) as reader:
            origin: Optional[int] = None
            table: Optional[MessageTable] = None
            for event in reader:
                if origin is None:
                    origin = event.timestamp
                    table = MessageTable(sys.stdout, origin, fields, args.items)
                if pattern is not None and pattern.fullmatch(event.channel) is None:
                    continue
                decoded = decode_event(event, registry)
                if args.json:
                    sys.stdout.write(event_as_json(decoded, origin, fields) + "\n")
                else:
                    assert table is not None
                    table.write(decoded)
                shown += 1
                if args.limit is not None and shown >= args.limit:
                    break
            sys.stdout.flush()
            for line in format_integrity(reader.integrity):
                print(f"pigeon-swarm log show: {line}", file=sys.stderr)
    except BrokenPipeError:
        return _quiet_broken_pipe()
    if shown == 0 and args.channel is not None:
        print(f"pigeon-swarm log show: no message on a channel matching {args.channel!r}", file=sys.stderr)
    return 0


def run_plot(args) -> int:
    from pigeonlcm.logs.plot import gather_flight, plot_flight

    path = _log_file(args.file)
    registry = _registry(args)
    directory = args.out if args.out is not None else _default_directory(path, "plots")
    check_output_directory(directory)
    record = gather_flight(path, registry)
    with staged_output_directory(directory) as staging:
        written, notes = plot_flight(record, staging, os.path.basename(path))
    for note in notes:
        print(f"pigeon-swarm log plot: {note}", file=sys.stderr)
    for file_path in written:
        print(os.path.join(directory, os.path.basename(file_path)))
    return 0


def run_export(args) -> int:
    from pigeonlcm.logs.export import MissingDependency, export_log, require_pyarrow

    path = _log_file(args.file)
    pattern = _channel_pattern(args)
    registry = _registry(args)
    if args.format == "mcap":
        from pigeonlcm.cli.mcap_output import export_mcap_file

        output = args.out if args.out is not None else os.path.splitext(path)[0] + ".mcap"
        return export_mcap_file(path, output, registry, pattern, "pigeon-swarm log export")
    if args.format == "parquet":
        try:
            require_pyarrow()
        except MissingDependency as error:
            raise UsageError(str(error)) from None
    directory = args.out if args.out is not None else _default_directory(path, args.format)
    check_output_directory(directory)
    with staged_output_directory(directory) as staging:
        result = export_log(path, staging, args.format, registry, pattern)
    for name, rows in sorted(result.files.items()):
        print(f"{os.path.join(directory, name)}: {rows} rows")
    if result.unknown_skipped:
        print(
            f"pigeon-swarm log export: {result.unknown_skipped} message(s) of unknown type not exported "
            f"(see `pigeon-swarm log info`)",
            file=sys.stderr,
        )
    if result.undecodable_skipped:
        print(
            f"pigeon-swarm log export: {result.undecodable_skipped} undecodable message(s) not exported "
            f"(see `pigeon-swarm log check`)",
            file=sys.stderr,
        )
    return 0


def run_replay(args) -> int:
    from pigeonlcm.logs.events import format_integrity
    from pigeonlcm.logs.replay import replay_log
    from pigeonlcm.messages.event_log import LogIntegrity

    path = _log_file(args.file)
    pattern = _channel_pattern(args)
    try:
        import lcm
    except ImportError:
        raise UsageError("replay needs the Python package 'lcm' (pip install lcm)") from None
    try:
        instance = lcm.LCM(args.lcm_url) if args.lcm_url else lcm.LCM()
    except (RuntimeError, OSError, ValueError) as error:
        raise UsageError(f"--lcm-url: {args.lcm_url!r}: cannot open ({error})") from None
    integrity: List[LogIntegrity] = []
    result = replay_log(path, instance.publish, args.speed, pattern, integrity_out=integrity)
    if not args.quiet:
        print(
            f"pigeon-swarm log replay: published {result.published} message(s), {result.log_seconds:.3f} s of "
            f"log in {result.wall_seconds:.3f} s (speed {args.speed:g}); worst lateness "
            f"{result.latest_seconds * 1e3:.1f} ms",
            file=sys.stderr,
        )
        for line in format_integrity(integrity[0]):
            print(f"pigeon-swarm log replay: {line}", file=sys.stderr)
    return 0


def run_check(args) -> int:
    from pigeonlcm.logs.check import check_log, format_check

    path = _log_file(args.file)
    keys = load_keys_or_usage_error(args.key_dir)
    report = check_log(path, _registry(args), keys)
    print(json.dumps(report.as_dict(), indent=2) if args.json else format_check(report))
    if report.damaged or (args.strict and report.warnings) or report.not_authentic:
        return 1
    return 0
