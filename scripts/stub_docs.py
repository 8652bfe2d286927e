"""One source for the binding's docs: the stub's docstrings are the Rust doc comments of crates/py_cpg.

``help()`` shows an object's runtime ``__doc__`` (PyO3 puts the Rust ``///`` comment there); an editor's hover
shows the docstring in ``python/cpgwalk/_core.pyi``. This script compares the two for every module, class,
method, property and attribute the stub names, after normalising indentation only (``inspect.cleandoc``).

    python scripts/stub_docs.py --check   # exit 1, listing each name whose two texts differ
    python scripts/stub_docs.py --write   # rewrite the stub's docstrings from the runtime ones

``--write`` edits the stub by the source ranges of its docstring nodes (``ast`` positions): every other byte
of the stub stays as it is. Edit the Rust doc comment, rebuild the extension, then ``--write``.

Module-level constants (``WEIGHT_VARIANTS``, ...) are left out: a value such as a tuple carries its type's
``__doc__``, so the stub is the only place a constant's doc can live.
"""

from __future__ import annotations

import argparse
import ast
import importlib
import inspect
import re
import sys
import types
from pathlib import Path
from typing import NamedTuple

STUB = Path(__file__).resolve().parents[1] / "python" / "cpgwalk" / "_core.pyi"
MODULE = "cpgwalk._core"
# A function's __doc__ may still open with its text signature, "name(args)\n--\n\n" (CPython strips it when
# the signature parses; PyO3 also exposes it as __text_signature__).
_SIGNATURE = re.compile(r"^\w+\(.*?\)\n--\n\n", re.DOTALL)


class Entry(NamedTuple):
    """One documentable object of the stub: its dotted name, its docstring and where that sits."""

    name: str  # "" for the module, "Class", "Class.member", "function"
    doc: str | None  # the stub's docstring, cleaned; None if it has none
    node: ast.Expr | None  # the docstring's node
    owner: ast.AST  # the module, class, def or attribute documented
    body: list[ast.stmt]  # the statements the docstring is one of


def _doc_node(stmts: list[ast.stmt], i: int) -> ast.Expr | None:
    """The string statement at stmts[i], if there is one."""
    if i < len(stmts):
        s = stmts[i]
        if isinstance(s, ast.Expr) and isinstance(s.value, ast.Constant) and isinstance(s.value.value, str):
            return s
    return None


def _entry(name: str, owner: ast.AST, body: list[ast.stmt], i: int) -> Entry:
    node = _doc_node(body, i)
    doc = inspect.cleandoc(node.value.value) if node is not None else None  # type: ignore[attr-defined]
    return Entry(name, doc, node, owner, body)


def stub_entries(tree: ast.Module) -> list[Entry]:
    """Every documentable object of the stub, in source order (an overloaded function once: the overload
    that carries the docstring, else the last)."""
    out: list[Entry] = [_entry("", tree, tree.body, 0)]
    functions: dict[str, Entry] = {}
    for stmt in tree.body:
        if isinstance(stmt, ast.FunctionDef):
            e = _entry(stmt.name, stmt, stmt.body, 0)
            if stmt.name not in functions or e.doc is not None or functions[stmt.name].doc is None:
                if stmt.name in functions:
                    out.remove(functions[stmt.name])
                functions[stmt.name] = e
                out.append(e)
        elif isinstance(stmt, ast.ClassDef):
            out.append(_entry(stmt.name, stmt, stmt.body, 0))
            for j, member in enumerate(stmt.body):
                name = f"{stmt.name}."
                if isinstance(member, ast.FunctionDef):
                    if any(isinstance(d, ast.Attribute) and d.attr == "setter" for d in member.decorator_list):
                        continue
                    out.append(_entry(name + member.name, member, member.body, 0))
                elif isinstance(member, ast.AnnAssign) and isinstance(member.target, ast.Name):
                    out.append(_entry(name + member.target.id, member, stmt.body, j + 1))
    return out


def runtime_doc(module: types.ModuleType, name: str) -> str | None:
    """The cleaned runtime ``__doc__`` of the object the stub calls `name`; None if it has none of its own
    (absent, empty, inherited, or the generic text CPython gives a slot such as ``__len__``)."""
    if name == "":
        doc = module.__doc__
    else:
        cls_name, _, member = name.partition(".")
        obj = getattr(module, cls_name, None)
        if member:
            attrs = vars(obj) if isinstance(obj, type) else {}
            if member not in attrs:
                return None
            obj = attrs[member]
            if isinstance(obj, (staticmethod, classmethod)):
                obj = obj.__func__
            if isinstance(obj, (types.WrapperDescriptorType, types.MethodWrapperType)):
                return None  # a slot's wrapper: CPython's text ("Return len(self)."), not ours
            if member == "__new__" and obj.__doc__ == object.__new__.__doc__:
                return None
        elif obj is None:
            return None
        doc = obj.__doc__
    if not doc:
        return None
    return inspect.cleandoc(_SIGNATURE.sub("", doc, count=1)) or None


def compare(stub: Path = STUB, module: types.ModuleType | None = None) -> list[str]:
    """One line per name whose stub docstring and runtime ``__doc__`` differ (or only one side has one)."""
    module = module or importlib.import_module(MODULE)
    problems = []
    for e in stub_entries(ast.parse(stub.read_bytes())):
        rt = runtime_doc(module, e.name)
        label = e.name or f"{MODULE} (module)"
        if e.doc == rt:
            continue
        if rt is None:
            problems.append(f"{label}: only the stub has a docstring")
        elif e.doc is None:
            problems.append(f"{label}: only the runtime (Rust doc comment) has a docstring")
        else:
            problems.append(f"{label}: the stub's docstring differs from the Rust doc comment")
    return problems


def _render(text: str, indent: str) -> str:
    """`text` as a triple-quoted docstring whose continuation lines sit at `indent`."""
    text = text.replace("\\", "\\\\").replace('"""', '\\"\\"\\"')
    if text.endswith('"'):
        text = text[:-1] + '\\"'
    first, *rest = text.split("\n")
    if not rest:
        return f'"""{first}"""'
    lines = "".join(f"\n{indent}{line}" if line else "\n" for line in rest)
    return f'"""{first}{lines}\n{indent}"""'


def write(stub: Path = STUB, module: types.ModuleType | None = None) -> list[str]:
    """Rewrite the stub's differing docstrings from the runtime ones; returns the names rewritten."""
    module = module or importlib.import_module(MODULE)
    src = stub.read_bytes()
    starts = [0]  # byte offset of each line (ast columns are UTF-8 byte offsets)
    for line in src.splitlines(keepends=True):
        starts.append(starts[-1] + len(line))

    def at(line: int, col: int) -> int:
        return starts[line - 1] + col

    edits: list[tuple[int, int, str]] = []  # (start, end, replacement), byte offsets
    changed = []
    for e in stub_entries(ast.parse(src)):
        rt = runtime_doc(module, e.name)
        if e.doc == rt:
            continue
        changed.append(e.name or MODULE)
        if e.node is not None:
            start, end = at(e.node.lineno, e.node.col_offset), at(e.node.end_lineno, e.node.end_col_offset)
            indent = " " * e.node.col_offset
            if rt is not None:
                edits.append((start, end, _render(rt, indent)))
            elif len(e.body) == 1:
                if not src[starts[e.node.lineno - 1] : start].strip():  # `def f(self) -> int: ...`
                    start = len(src[: starts[e.node.lineno - 1]].rstrip())
                edits.append((start, end, " ..."))  # the docstring was the whole body
            else:  # drop the docstring's lines (and the blank line after a leading one)
                end = starts[e.node.end_lineno]
                if e.body[0] is e.node and src[end : starts[e.node.end_lineno + 1]].strip() == b"":
                    end = starts[e.node.end_lineno + 1]
                edits.append((starts[e.node.lineno - 1], end, ""))
        elif isinstance(e.owner, ast.Module):  # a module docstring goes first
            edits.append((0, 0, _render(rt, "") + "\n\n"))  # type: ignore[arg-type]
        elif isinstance(e.owner, ast.AnnAssign):  # an attribute's docstring goes on the line below it
            a, indent = e.owner, " " * e.owner.col_offset
            end = at(a.end_lineno, a.end_col_offset)  # type: ignore[arg-type]
            edits.append((end, end, f"\n{indent}{_render(rt, indent)}"))  # type: ignore[arg-type]
        elif not (isinstance(e.body[0], ast.Expr) and e.body[0].value.value is Ellipsis):  # type: ignore[attr-defined]
            first, indent = e.body[0], " " * e.body[0].col_offset  # a class with members: above the first
            start = starts[first.lineno - 1]
            edits.append((start, start, f"{indent}{_render(rt, indent)}\n\n"))  # type: ignore[arg-type]
        else:  # a def or class: the docstring takes the place of its `...` body
            dots, indent = e.body[0], " " * (e.owner.col_offset + 4)  # type: ignore[attr-defined]
            start, end = at(dots.lineno, dots.col_offset), at(dots.end_lineno, dots.end_col_offset)  # type: ignore[arg-type]
            if dots.col_offset != len(indent) or src[starts[dots.lineno - 1] : start].strip():
                start = starts[dots.lineno - 1] + len(src[starts[dots.lineno - 1] : start].rstrip())
                lead = f"\n{indent}"  # `def f(self) -> int: ...`: the docstring goes on a line of its own
            else:
                lead = ""
            edits.append((start, end, lead + _render(rt, indent)))  # type: ignore[arg-type]
    out = src
    for start, end, text in sorted(edits, reverse=True):
        out = out[:start] + text.encode() + out[end:]
    if out != src:
        stub.write_bytes(out)
    return changed


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    g = p.add_mutually_exclusive_group(required=True)
    g.add_argument("--check", action="store_true", help="exit 1 listing each name whose docstrings differ")
    g.add_argument("--write", action="store_true", help="rewrite the stub's docstrings from the runtime")
    args = p.parse_args(argv)
    if args.write:
        for name in write():
            print(f"rewrote {name}")
        return 0
    problems = compare()
    for line in problems:
        print(line)
    if problems:
        print(f"{len(problems)} docstrings of {STUB.name} differ from the runtime __doc__ (Rust doc comments)")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
