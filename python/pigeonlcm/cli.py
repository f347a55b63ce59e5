"""The pigeon-swarm command line. This module only builds the parser: each command lives in its own
module with register(subparsers), which adds a subparser whose `func(args) -> int` runs it. Command
modules that are not present in this installation are skipped."""

from __future__ import annotations

import argparse
import contextlib
import importlib
import os
import shutil
import sys
import tempfile
from types import ModuleType
from typing import Iterator, List, Optional

# Command modules in the order their commands are listed; each defines register(subparsers).
COMMAND_MODULES = ("simulate_cli", "launch_cli", "node_cli", "experiment_cli", "log_cli", "spy_cli")


class UsageError(Exception):
    """Bad input (a missing file, an invalid scenario, a bad option value): main() prints it as one
    line on stderr and exits with status 2. Raise it before anything is written."""


def seed_argument(text: str) -> int:
    """argparse type of a --seed option: a non-negative integer below 2^63 (0x.. accepted)."""
    try:
        value = int(text, 0)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r}: expected a non-negative integer") from None
    if not 0 <= value < 2**63:
        raise argparse.ArgumentTypeError(f"{text!r}: expected a non-negative integer below 2^63")
    return value


def check_output_directory(directory: str) -> None:
    """UsageError when directory exists and is not a directory (call before any work)."""
    if os.path.exists(directory) and not os.path.isdir(directory):
        raise UsageError(f"--out: {directory!r}: expected a directory (a file of that name exists)")


@contextlib.contextmanager
def staged_output_directory(directory: str) -> Iterator[str]:
    """Yields a temporary directory beside `directory` to write into; when the block succeeds its
    files are moved into `directory` (created if needed; each file replaced atomically, other files
    there kept), and when it fails nothing of it is left."""
    check_output_directory(directory)
    parent = os.path.dirname(os.path.abspath(directory))
    os.makedirs(parent, exist_ok=True)
    staging = tempfile.mkdtemp(prefix=f".{os.path.basename(os.path.abspath(directory))}.", dir=parent)
    try:
        yield staging
        if not os.path.exists(directory):
            os.rename(staging, directory)
            return
        for name in sorted(os.listdir(staging)):
            target = os.path.join(directory, name)
            if os.path.isdir(target) and not os.path.islink(target):
                shutil.rmtree(target)
            os.replace(os.path.join(staging, name), target)
    finally:
        shutil.rmtree(staging, ignore_errors=True)


def _import_command_module(name: str) -> Optional[ModuleType]:
    qualified = f"pigeonlcm.{name}"
    try:
        return importlib.import_module(qualified)
    except ModuleNotFoundError as error:
        if error.name == qualified:
            return None
        raise  # the module exists but something it imports does not: a real error


def build_parser() -> argparse.ArgumentParser:
    from pigeonlcm import __version__

    parser = argparse.ArgumentParser(
        prog="pigeon-swarm",
        description="Formation tracking with collision and obstacle avoidance for quadrotor swarms "
                    "(Qi et al., IEEE RA-L 2022).")
    parser.add_argument("--version", action="version", version=f"%(prog)s {__version__}")
    subparsers = parser.add_subparsers(dest="command", metavar="COMMAND")
    subparsers.required = True
    for name in COMMAND_MODULES:
        module = _import_command_module(name)
        if module is not None:
            module.register(subparsers)
    return parser


def main(argv: Optional[List[str]] = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return int(args.func(args) or 0)
    except UsageError as error:
        print(f"pigeon-swarm {args.command}: error: {' '.join(str(error).split())}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"pigeon-swarm {args.command}: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    # Run the package's module, not this __main__ copy, so that commands raise the UsageError that
    # main() catches.
    from pigeonlcm.cli import main as package_main

    sys.exit(package_main())
