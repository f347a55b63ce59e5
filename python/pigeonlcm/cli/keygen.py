"""`pigeon-swarm keygen DIR`: a fresh swarm key and ground-station key pair for authenticated
flights (docs/security.md): DIR/swarm.key, DIR/station.key (the ground station's secret signing
key) and DIR/station.pub, each 0600 in a 0700 directory. Refuses to overwrite keys. The launcher
uses them with `launch --key-dir DIR`; a vehicle on another computer needs only swarm.key and
station.pub (`vehicle --key-dir`)."""

from __future__ import annotations

import argparse
import os
import sys


def register(subparsers, name: str) -> None:
    parser = subparsers.add_parser(
        name,
        help="write a swarm key and a ground-station key pair for authenticated flights",
        description="Writes DIR/swarm.key, DIR/station.key and DIR/station.pub (0600, DIR 0700); refuses to "
        "overwrite existing keys. See docs/security.md.",
    )
    parser.add_argument("directory", metavar="DIR", help="where to write the keys (created if missing)")
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from pigeonlcm import _core

    directory = args.directory
    try:
        _core.write_new_authentication_keys(directory)
    except ValueError as error:
        print(f"pigeon-swarm keygen: error: {error}", file=sys.stderr)
        return 1
    print(
        f"pigeon-swarm keygen: wrote {os.path.join(directory, 'swarm.key')}, station.key and station.pub; "
        "give vehicles only swarm.key and station.pub",
        file=sys.stderr,
    )
    return 0
