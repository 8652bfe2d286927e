"""The documentation's code runs: every Python example of README.md and docs/**/*.md, and every quoted command.

- Each page's ```python blocks run in order in one namespace, in a fresh temporary working directory (so files
  an example writes land there). A block that must not run here is marked by an HTML comment on the line just
  before its fence, which must give the reason (it renders as nothing)::

      <!-- docs-test: skip (opens a viewer) -->

- Every line ``cpgwalk ...`` of a shell block (```bash, ```sh, ```console, ```text) parses with
  ``cpgwalk.cli.build_parser()``: the command, its subcommands and every option exist and take the values given.
- Every inline ```cpgwalk ...``` span of the prose (usage sketches such as ``cpgwalk walk [--steps 15]``) names
  real commands and options: each word that is a command is one, each ``--option`` exists in that command.

This is the one place that runs documentation code; tests/test_readme.py checks what is particular to the README.
"""

from __future__ import annotations

import argparse
import os
import re
import shlex
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import pytest

from cpgwalk.cli import build_parser

ROOT = Path(__file__).resolve().parents[1]
PAGES = [ROOT / "README.md", *sorted((ROOT / "docs").rglob("*.md"))]

FENCE = re.compile(r"^```([^\n`]*)\n(.*?)^```[ \t]*$", re.S | re.M)
SKIP = re.compile(r"<!--\s*docs-test:\s*skip\s*\((?P<reason>[^)]+)\)\s*-->\s*$")
SHELL = {"bash", "sh", "shell", "console", "text"}
INLINE = re.compile(r"(?<!`)`(cpgwalk [^`\n]+)`(?!`)")


@dataclass(frozen=True)
class Block:
    page: Path
    line: int  # 1-based line of the opening fence
    lang: str
    code: str
    skip_reason: str | None


def blocks(page: Path) -> list[Block]:
    """The fenced code blocks of ``page`` with their info string's language and skip marker."""
    text = page.read_text(encoding="utf-8")
    found = []
    for m in FENCE.finditer(text):
        line = text.count("\n", 0, m.start()) + 1
        before = text[: m.start()].rstrip("\n").rsplit("\n", 1)[-1]
        skip = SKIP.search(before)
        lang = m.group(1).strip().split(" ")[0].lower() if m.group(1).strip() else ""
        found.append(Block(page, line, lang, m.group(2), skip.group("reason").strip() if skip else None))
    return found


def _rel(page: Path) -> str:
    return str(page.relative_to(ROOT))


def run_python_blocks(page: Path, workdir: Path) -> dict[str, Any]:
    """Run the page's Python blocks (not the skipped ones) in order in one namespace, in ``workdir``."""
    namespace: dict[str, Any] = {"__name__": "__docs__"}
    cwd = Path.cwd()
    os.chdir(workdir)
    try:
        for block in blocks(page):
            if block.lang == "python" and block.skip_reason is None:
                exec(compile(block.code, f"{_rel(page)}:{block.line}", "exec"), namespace)
    finally:
        os.chdir(cwd)
    return namespace


PYTHON_PAGES = [p for p in PAGES if any(b.lang == "python" for b in blocks(p))]


def test_the_pages_have_examples() -> None:
    assert ROOT / "README.md" in PYTHON_PAGES
    assert len(PYTHON_PAGES) >= 5, [_rel(p) for p in PYTHON_PAGES]


def test_every_skipped_block_says_why() -> None:
    for page in PAGES:
        text = page.read_text(encoding="utf-8")
        for m in re.finditer(r"<!--\s*docs-test:[^>]*-->", text):
            assert SKIP.search(m.group(0)), (
                f"{_rel(page)}: a docs-test marker must read <!-- docs-test: skip (reason) -->: {m.group(0)}"
            )


@pytest.mark.parametrize("page", PYTHON_PAGES, ids=_rel)
def test_the_python_examples_run(page: Path, tmp_path: Path) -> None:
    run_python_blocks(page, tmp_path)


def _command_lines(code: str) -> list[str]:
    """The ``cpgwalk ...`` lines of a shell block, continuation lines joined, a ``$ `` prompt removed."""
    lines = []
    for raw in code.replace("\\\n", " ").splitlines():
        line = raw.strip().removeprefix("$ ")
        if line.startswith("cpgwalk "):
            lines.append(line)
    return lines


SHELL_COMMANDS = [
    pytest.param(line, id=f"{_rel(b.page)}:{b.line}:{line[:60]}")
    for page in PAGES
    for b in blocks(page)
    if b.lang in SHELL and b.skip_reason is None
    for line in _command_lines(b.code)
]


def test_the_pages_quote_commands() -> None:
    assert len(SHELL_COMMANDS) >= 10


@pytest.mark.parametrize("line", SHELL_COMMANDS)
def test_each_quoted_command_parses(line: str) -> None:
    argv = shlex.split(line, comments=True)[1:]
    try:
        build_parser().parse_args(argv)
    except SystemExit as exc:
        assert exc.code == 0, f"`{line}` does not parse (exit status {exc.code}; argparse's message above)"


def _subparsers(parser: argparse.ArgumentParser) -> dict[str, argparse.ArgumentParser]:
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            return dict(action.choices)
    return {}


def _options(parser: argparse.ArgumentParser) -> set[str]:
    return {s for action in parser._actions for s in action.option_strings}


def check_usage_sketch(span: str) -> list[str]:
    """What in an inline ``cpgwalk ...`` sketch is not a real command or option (empty when all are)."""
    words = [w.strip("[]()") for w in span.replace("\\|", "|").split()[1:]]
    parser = build_parser()
    problems = []
    descending = True
    for word in words:
        if not word or word in ("|", "...", "…"):
            continue
        commands = _subparsers(parser)
        if word.startswith("-"):
            descending = False
            option = word.split("=", 1)[0]
            if option not in _options(parser):
                problems.append(f"{option} is not an option of `{parser.prog}`")
        elif descending and commands:
            if word.isupper() or (word.startswith("<") and word.endswith(">")):
                break  # a placeholder for any command (COMMAND, <name>): nothing more to check
            names = word.split("|")
            unknown = [n for n in names if n not in commands]
            if unknown:
                problems.append(f"{', '.join(unknown)}: not a command of `{parser.prog}`")
                break
            parser = commands[names[0]]
        else:
            descending = False  # an argument's value or a positional: the options after it still belong here
    return problems


INLINE_COMMANDS = [
    pytest.param(m.group(1), id=f"{_rel(page)}:{m.group(1)[:60]}")
    for page in PAGES
    for m in INLINE.finditer(page.read_text(encoding="utf-8"))
    if m.group(1).strip() != "cpgwalk ..."
]


@pytest.mark.parametrize("span", INLINE_COMMANDS)
def test_each_inline_command_names_real_commands_and_options(span: str) -> None:
    assert check_usage_sketch(span) == []


def test_the_sketch_check_catches_what_does_not_exist() -> None:
    assert check_usage_sketch("cpgwalk walk [--steps 15] [--save walk.rrd \\| --spawn]") == []
    assert check_usage_sketch("cpgwalk experiment fig3|fig4 [--trials N]") == []
    assert check_usage_sketch("cpgwalk walk --no-such-flag") == ["--no-such-flag is not an option of `cpgwalk walk`"]
    assert check_usage_sketch("cpgwalk experiment fig3|fig9") == ["fig9: not a command of `cpgwalk experiment`"]
    assert check_usage_sketch("cpgwalk bench sim --rounds 5") != []  # --rounds belongs to bench parallel
