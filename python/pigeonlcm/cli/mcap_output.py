"""The MCAP file that `log export --format mcap`, `simulate --mcap` and `launch --mcap` write, with
what they share: the check of the output path, the optional package, a progress bar over the
log's bytes and the report of what could not be decoded (as `log check` words it)."""

from __future__ import annotations

import os
import sys
from typing import Optional

from pigeonlcm.cli.arguments import UsageError
from pigeonlcm.cli.progress import ProgressBar

MEGABYTE = 1e6


def check_mcap_output(path: str, option: str = "--out") -> None:
    """UsageError (before any work) when the MCAP output cannot be written or mcap is missing."""
    from pigeonlcm.viewers.mcap_export import MissingDependency, require_mcap

    if os.path.isdir(path):
        raise UsageError(f"{option}: {path!r}: expected an MCAP file name (it is a directory)")
    try:
        require_mcap()
    except MissingDependency as error:
        raise UsageError(str(error)) from None


def export_mcap_file(log_path: str, output: str, registry, pattern, program: str, quiet: bool = False) -> int:
    from pigeonlcm.viewers.mcap_export import export_log_to_mcap
    from pigeonlcm.viewers.swarm_frames import settings_near_log

    check_mcap_output(output)
    size = os.path.getsize(log_path)
    bar: Optional[ProgressBar] = None
    if not quiet and size > 20 * MEGABYTE:
        bar = ProgressBar(size / MEGABYTE, label="mcap", unit="MB", rate_unit=" MB/s")
    result = export_log_to_mcap(
        log_path,
        output,
        registry,
        settings_near_log(log_path),
        pattern,
        progress=(lambda done, total: bar.update(done / MEGABYTE)) if bar is not None else None,
    )
    if bar is not None:
        bar.finish()
    print(f"{output}: {result.total} messages on {len(result.messages)} topics")
    for note in result.notes:
        print(f"{program}: {note}", file=sys.stderr)
    return 0
