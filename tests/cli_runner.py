"""Running pigeon-swarm in process for the command tests: a scenario written to a file, and main()
with its exit code and captured output."""

from __future__ import annotations

import pathlib

import yaml

from pigeonlcm import cli


def write_scenario(directory: pathlib.Path, data, name: str = "scenario.yaml") -> pathlib.Path:
    path = directory / name
    path.write_text(yaml.safe_dump(data))
    return path


def run_cli(arguments, capsys):
    code = cli.main([str(argument) for argument in arguments])
    captured = capsys.readouterr()
    return code, captured.out, captured.err
