"""`pigeon-swarm animate RUN`: a top-view animation of a flight to GIF or MP4, from a simulate or
launch output directory or an LCM log (viewers/animation.py), with a progress bar on stderr."""

from __future__ import annotations

import argparse
import math
import os

from pigeonlcm.cli.arguments import UsageError
from pigeonlcm.cli.progress import ProgressBar


def _frames_per_second(text: str) -> float:
    from pigeonlcm.viewers.animation import MINIMUM_FRAMES_PER_SECOND

    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r}: expected a number of frames per second") from None
    if not (math.isfinite(value) and MINIMUM_FRAMES_PER_SECOND <= value <= 60):
        raise argparse.ArgumentTypeError(f"{text!r}: expected {MINIMUM_FRAMES_PER_SECOND} to 60 frames per second")
    return value


def _positive(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r}: expected a positive number") from None
    if not (math.isfinite(value) and value > 0):
        raise argparse.ArgumentTypeError(f"{text!r}: expected a positive number")
    return value


def register(subparsers, name: str) -> None:
    parser = subparsers.add_parser(
        name,
        help="animate a flight (top view) to GIF or MP4",
        description="Draw a top-view animation of a flight -- vehicles, trails, R_c rings, formation slots, "
        "obstacles with their R_o rings (red while in a law's view), neighbour links, the clock -- from a "
        "simulate or launch output directory or an LCM log, to a GIF or (with ffmpeg) an MP4. See docs/viewers.md.",
    )
    parser.add_argument("run", metavar="RUN", help="simulate/launch output directory, or an LCM log file")
    parser.add_argument(
        "--out", metavar="FILE", default=None, help="animation file, .gif or .mp4 (default RUN/animation.gif)"
    )
    parser.add_argument(
        "--fps", type=_frames_per_second, default=10.0, help="frames per simulated second, 10 to 60 (default 10)"
    )
    parser.add_argument(
        "--speed", type=_positive, default=1.0, help="playback speed: 2 plays twice as fast (default 1)"
    )
    parser.add_argument(
        "--start", type=float, default=None, metavar="S", help="first flight time drawn (default: the first)"
    )
    parser.add_argument(
        "--end", type=float, default=None, metavar="S", help="last flight time drawn (default: the last)"
    )
    parser.add_argument("--trail", type=_positive, default=5.0, metavar="S", help="trail length in s (default 5)")
    parser.add_argument("--width", type=_positive, default=6.0, metavar="IN", help="figure width in inches (default 6)")
    parser.add_argument("--frame", metavar="PNG", default=None, help="also save the middle frame as a PNG")
    parser.add_argument("--title", default=None, help="title above the view (default: the run's name)")
    parser.add_argument("--quiet", action="store_true", help="no progress bar")
    parser.set_defaults(func=run)


def load_frames(path: str):
    """(frames, settings, name) of a run directory or an LCM log; UsageError naming what is missing."""
    from pigeonlcm.messages.types import default_registry
    from pigeonlcm.runtime.flight_log import LOG_FILE_NAME
    from pigeonlcm.scenario import ScenarioError
    from pigeonlcm.viewers.swarm_frames import frames_from_log, frames_from_run, settings_near_log

    if not os.path.exists(path):
        raise UsageError(f"RUN: {path!r}: No such file or directory")
    if os.path.isdir(path):
        log_path = os.path.join(path, LOG_FILE_NAME)
        if os.path.isfile(log_path):
            return list(frames_from_log(log_path, default_registry())), settings_near_log(log_path), _name(path)
        for required in ("trajectories.npz", "scenario.yaml"):
            if not os.path.isfile(os.path.join(path, required)):
                raise UsageError(
                    f"RUN: {path!r}: expected a simulate or launch output directory (it has no {required} "
                    f"and no {LOG_FILE_NAME})"
                )
        try:
            frames, settings, scenario = frames_from_run(path)
        except (ScenarioError, KeyError, ValueError, OSError) as error:
            raise UsageError(f"RUN: {path!r}: cannot read its outputs ({error})") from None
        return frames, settings, scenario.name
    return list(frames_from_log(path, default_registry())), settings_near_log(path), _name(path)


def _name(path: str) -> str:
    return os.path.splitext(os.path.basename(os.path.abspath(path)))[0]


def run(args: argparse.Namespace) -> int:
    from pigeonlcm.viewers.animation import MissingFfmpeg, render_animation

    output = args.out
    if output is None:
        output = (
            os.path.join(args.run, "animation.gif")
            if os.path.isdir(args.run)
            else os.path.splitext(args.run)[0] + ".gif"
        )
    if not output.lower().endswith((".gif", ".mp4")):
        raise UsageError(f"--out: {output!r}: expected a .gif or .mp4 file name")
    if os.path.isdir(output):
        raise UsageError(f"--out: {output!r}: expected a file name (it is a directory)")
    frames, settings, name = load_frames(args.run)
    if not frames:
        raise UsageError(f"RUN: {args.run!r}: no GROUND_TRUTH samples to draw")
    start = args.start if args.start is not None else frames[0].flight_time
    end = args.end if args.end is not None else frames[-1].flight_time
    frames = [frame for frame in frames if start - 1e-9 <= frame.flight_time <= end + 1e-9]
    if not frames:
        raise UsageError(f"--start/--end: {start:g} to {end:g} s: no sample of the run in that span")
    duration = frames[-1].flight_time - frames[0].flight_time
    bar = None if args.quiet else ProgressBar(duration, label="animate", rate_unit="x real time")
    partial = os.path.join(
        os.path.dirname(os.path.abspath(output)),
        "." + os.path.basename(output) + ".partial" + os.path.splitext(output)[1],
    )
    try:
        count = render_animation(
            frames,
            settings,
            partial,
            title=args.title if args.title is not None else name,
            frames_per_second=args.fps,
            playback_speed=args.speed,
            trail_seconds=args.trail,
            width=args.width,
            progress=bar,
            still_path=args.frame,
        )
        os.replace(partial, output)
    except MissingFfmpeg as error:
        raise UsageError(str(error)) from None
    finally:
        if os.path.exists(partial):
            os.unlink(partial)
    if bar is not None:
        bar.finish(duration)
    print(f"{output}: {count} frames, {duration:.1f} s of flight at {args.fps:g} frames per simulated second")
    if args.frame:
        print(args.frame)
    return 0
