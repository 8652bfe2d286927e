"""The front door: ``--help`` of every command and subcommand prints its text and exits 0, and a command that needs
a subcommand, given none, prints its usage and exits 2.

The parser tree is walked, not listed, so a new command is covered without anyone remembering to add it.
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import sysconfig
from pathlib import Path

import pytest

from cpgwalk.cli import build_parser, main


def _subcommands(parser: argparse.ArgumentParser) -> argparse._SubParsersAction | None:
    return next((a for a in parser._actions if isinstance(a, argparse._SubParsersAction)), None)


def _tree(parser: argparse.ArgumentParser, path: tuple[str, ...] = ()) -> list[tuple[tuple[str, ...], bool]]:
    """Every command path under ``parser`` (the root is ``()``), with whether it requires a subcommand."""
    sub = _subcommands(parser)
    nodes = [(path, bool(sub is not None and sub.required))]
    if sub is not None:
        for name, child in sub.choices.items():
            nodes += _tree(child, (*path, name))
    return nodes


TREE = _tree(build_parser())


def test_the_tree_has_every_command() -> None:
    paths = {p for p, _ in TREE}
    # The walk reaches nested subcommands (each benchmark, each experiment), not only the top level.
    assert {("walk",), ("optimize",), ("experiment",), ("bench",), ("bench", "sim"), ("experiment", "fig3")} <= paths
    assert len(paths) > 15


@pytest.mark.parametrize("path", [p for p, _ in TREE], ids=lambda p: " ".join(("cpgwalk", *p)))
def test_help_prints_and_exits_0(path: tuple[str, ...], capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as exit_:
        main([*path, "--help"])
    out = capsys.readouterr()
    assert exit_.value.code == 0, out.err
    assert out.out.startswith("usage: " + " ".join(("cpgwalk", *path)))
    assert "-h, --help" in out.out and out.err == ""


@pytest.mark.parametrize("path", [p for p, required in TREE if required], ids=lambda p: " ".join(("cpgwalk", *p)))
def test_a_missing_subcommand_prints_usage_and_exits_2(
    path: tuple[str, ...], capsys: pytest.CaptureFixture[str]
) -> None:
    with pytest.raises(SystemExit) as exit_:
        main(list(path))
    out = capsys.readouterr()
    assert exit_.value.code == 2
    assert out.err.startswith("usage: " + " ".join(("cpgwalk", *path))) and "required" in out.err


#: The installed console script and ``python -m cpgwalk``: the entry points a user types.
ENTRY_POINTS = [[str(Path(sysconfig.get_path("scripts")) / "cpgwalk")], [sys.executable, "-m", "cpgwalk"]]


@pytest.mark.parametrize("entry", ENTRY_POINTS, ids=["console-script", "python-m"])
def test_entry_points_print_help_and_usage(entry: list[str]) -> None:
    helped = subprocess.run([*entry, "--help"], capture_output=True, text=True, timeout=120)
    assert helped.returncode == 0, helped.stderr
    assert helped.stdout.startswith("usage: cpgwalk") and helped.stderr == ""
    bare = subprocess.run(entry, capture_output=True, text=True, timeout=120)
    assert bare.returncode == 2
    assert bare.stderr.startswith("usage: cpgwalk") and "Traceback" not in bare.stderr
