"""MkDocs hook: the CLI reference page (``cli.md``), generated at build time from ``cpgwalk.cli.build_parser()``.

It walks the parser tree (every command and subcommand, recursively through argparse's sub-parser actions) and
renders each parser's usage, description and arguments with argparse's own formatter, so the page cannot drift
from the command line. A help string argparse cannot format (a bare ``%``) fails the build.
"""

from __future__ import annotations

import argparse
import html
import sys
from collections.abc import Iterator
from pathlib import Path

from mkdocs.config.defaults import MkDocsConfig
from mkdocs.structure.files import File, Files

PAGE = "cli.md"


def _subcommands(parser: argparse.ArgumentParser) -> Iterator[tuple[str, argparse.ArgumentParser]]:
    """(name, parser) of each subcommand of ``parser``, in the order ``--help`` lists them."""
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            yield from action.choices.items()


def _walk(
    parser: argparse.ArgumentParser, path: tuple[str, ...]
) -> Iterator[tuple[tuple[str, ...], argparse.ArgumentParser]]:
    yield path, parser
    for name, sub in _subcommands(parser):
        yield from _walk(sub, (*path, name))


def _anchor(path: tuple[str, ...]) -> str:
    return "-".join(path)


def _escape(text: str) -> str:
    """Help text as text in Markdown: ``<command>`` is a placeholder, not an HTML tag."""
    return html.escape(text, quote=False)


def _text(parser: argparse.ArgumentParser, text: str) -> str:
    """A description or epilog as ``--help`` prints it (argparse fills in %(prog)s)."""
    return _escape(text % {"prog": parser.prog} if "%(prog)" in text else text)


def _section(path: tuple[str, ...], parser: argparse.ArgumentParser) -> str:
    parser.format_help()  # the whole --help formatted once: raises on a help string argparse cannot %-format
    formatter = parser._get_formatter()
    depth = min(len(path) + 1, 6)
    lines = [f"{'#' * depth} `{' '.join(path)}` {{#{_anchor(path)}}}", ""]
    if parser.description:
        lines += [_text(parser, parser.description), ""]
    lines += ["```text", parser.format_usage().strip(), "```", ""]
    rows = []
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            continue
        names = ", ".join(f"`{s}`" for s in action.option_strings) or f"`{action.metavar or action.dest}`"
        metavar = formatter._format_args(action, action.dest.upper()) if action.nargs != 0 else ""
        arg = f"{names} `{metavar}`" if action.option_strings and metavar else names
        help_ = formatter._expand_help(action) if action.help else ""
        help_ = _escape(help_).replace("|", "\\|").replace("\n", " ")
        arg = arg.replace("|", "\\|")
        rows.append(f"| {arg} | {help_} |")
    if rows:
        lines += ["| argument | meaning |", "|---|---|", *rows, ""]
    subs = list(_subcommands(parser))
    if subs:
        lines += ["Commands: " + ", ".join(f"[`{name}`](#{_anchor((*path, name))})" for name, _ in subs) + ".", ""]
    if parser.epilog:
        lines += [_text(parser, parser.epilog), ""]
    return "\n".join(lines)


def render(parser: argparse.ArgumentParser) -> str:
    """The Markdown of the whole CLI reference."""
    head = [
        "# Command-line reference",
        "",
        "Generated from the argparse parsers at build time (`docs/hooks/cli_reference.py`); `cpgwalk COMMAND --help`",
        "prints the same.",
        "",
    ]
    return "\n".join(head + [_section(path, p) for path, p in _walk(parser, ("cpgwalk",))])


def on_files(files: Files, config: MkDocsConfig) -> Files:
    python = str(Path(config["config_file_path"]).parent / "python")
    if python not in sys.path:
        sys.path.insert(0, python)
    from cpgwalk.cli import build_parser

    files.append(File.generated(config, PAGE, content=render(build_parser())))
    return files
