"""Print the project's layout: lines per area, the number of top-level Python modules, and the import circles.

Run from anywhere: ``python scripts/layout_report.py``. ``tests/test_layout.py`` loads this file (by path) for the
two import-graph scans, so the report and the test judge the tree with the same code. Standard library only.
"""

from __future__ import annotations

import ast
import re
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
PACKAGE = ROOT / "python" / "cpgwalk"

# --- Python: the import graph of python/cpgwalk ---


def python_modules(package: Path = PACKAGE) -> dict[str, Path]:
    """Dotted module name -> file, for every ``.py`` file of the package (``pkg/__init__.py`` is ``pkg``).

    An extension module is known by its stub (``_core.pyi``): a leaf of the graph, since it imports nothing here.
    """
    modules = {}
    for path in sorted([*package.rglob("*.py"), *package.rglob("*.pyi")]):
        if path.suffix == ".pyi" and path.with_suffix(".py").exists():
            continue
        parts = list(path.relative_to(package.parent).with_suffix("").parts)
        if parts[-1] == "__init__":
            parts.pop()
        modules[".".join(parts)] = path
    return modules


def _type_checking_nodes(tree: ast.AST) -> set[int]:
    """Ids of the nodes inside ``if TYPE_CHECKING:`` blocks: annotations only, never run, so not import arrows."""
    skipped = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.If) and ast.unparse(node.test) in ("TYPE_CHECKING", "typing.TYPE_CHECKING"):
            for child in node.body:
                skipped.update(id(sub) for sub in ast.walk(child))
    return skipped


def _owner(name: str, modules: dict[str, Path]) -> str | None:
    """The deepest module of the package that ``name`` (a dotted module or attribute path) lies in."""
    parts = name.split(".")
    while parts:
        candidate = ".".join(parts)
        if candidate in modules:
            return candidate
        parts.pop()
    return None


def python_imports(modules: dict[str, Path]) -> dict[str, set[str]]:
    """Module -> the package modules it imports, module-level and function-level (a lazy import is an arrow too).

    Relative imports are resolved; ``from . import x`` is an arrow to ``x`` when ``x`` is a module, else to the
    package. Imports under ``if TYPE_CHECKING:`` are left out (they never run).
    """
    graph: dict[str, set[str]] = {name: set() for name in modules}
    for name, path in modules.items():
        if path.suffix == ".pyi":
            continue
        tree = ast.parse(path.read_text(), filename=str(path))
        skipped = _type_checking_nodes(tree)
        package = name if path.name == "__init__.py" else name.rpartition(".")[0]
        for node in ast.walk(tree):
            if id(node) in skipped:
                continue
            targets: list[str] = []
            if isinstance(node, ast.Import):
                targets = [alias.name for alias in node.names]
            elif isinstance(node, ast.ImportFrom):
                if node.level:
                    base = package.split(".")
                    base = base[: len(base) - (node.level - 1)]
                    source = ".".join(base + ([node.module] if node.module else []))
                else:
                    source = node.module or ""
                targets = [f"{source}.{alias.name}" for alias in node.names]
            for target in targets:
                owner = _owner(target, modules)
                if owner is not None and owner != name:
                    graph[name].add(owner)
    return graph


# --- Rust: the module graph of each crate ---

# Comments, strings and char literals, matched in one pass so a `//` in a string or a `"` in a char is no trouble.
_NOISE = re.compile(r"""//[^\n]*|/\*.*?\*/|\bb?r(#*)".*?"\1|b?"(?:\\.|[^"\\])*"|'(?:\\.|[^'\\])'""", re.S)
_USE = re.compile(r"\buse\s+([^;]+);")
_PATH = re.compile(r"\b(?:crate|super|self)(?:\s*::\s*\w+)+")
_INLINE_MOD = re.compile(r"\bmod\s+(\w+)\s*\{")


def rust_modules(src: Path) -> dict[tuple[str, ...], Path]:
    """Module path -> file for one crate's ``src/`` (``lib.rs`` is ``()``, ``a/mod.rs`` and ``a.rs`` are ``("a",)``)."""
    modules = {}
    for path in sorted(src.rglob("*.rs")):
        parts = path.relative_to(src).with_suffix("").parts
        if parts[-1] in ("mod", "lib", "main"):
            parts = parts[:-1]
        modules[tuple(parts)] = path
    return modules


def _use_paths(tree: str) -> list[str]:
    """Expand a use tree (``crate::{a::X, b}``) into its flat paths."""
    tree = re.sub(r"\s+", "", tree)
    open_at = tree.find("{")
    if open_at < 0:
        return [tree]
    prefix, depth, items, start = tree[:open_at], 0, [], open_at + 1
    for i in range(open_at, len(tree)):
        if tree[i] == "{":
            depth += 1
        elif tree[i] == "}":
            depth -= 1
            if depth == 0:
                items.append(tree[start:i])
                break
        elif tree[i] == "," and depth == 1:
            items.append(tree[start:i])
            start = i + 1
    return [prefix + path for item in items if item for path in _use_paths(item)]


def _inline_scopes(text: str) -> list[tuple[int, int, str]]:
    """(start, end, name) of every inline ``mod name { ... }`` block (such as ``mod tests``)."""
    scopes = []
    for match in _INLINE_MOD.finditer(text):
        depth = 0
        for i in range(match.end() - 1, len(text)):
            depth += {"{": 1, "}": -1}.get(text[i], 0)
            if depth == 0:
                scopes.append((match.start(), i, match.group(1)))
                break
    return scopes


def _resolve(path: str, here: tuple[str, ...]) -> tuple[str, ...] | None:
    """The module path a ``crate::``/``super::``/``self::`` path starts from, read in module ``here``."""
    parts = path.split("::")
    if parts[0] == "crate":
        base: tuple[str, ...] = ()
        parts = parts[1:]
    elif parts[0] in ("super", "self"):
        base = here
        while parts and parts[0] in ("super", "self"):
            if parts[0] == "super":
                if not base:
                    return None
                base = base[:-1]
            parts = parts[1:]
    else:
        return None
    return base + tuple(part for part in parts if part != "*")


def rust_imports(src: Path) -> dict[tuple[str, ...], set[tuple[str, ...]]]:
    """Module -> the crate modules it names (``use crate::x``, ``crate::x::``, ``super::x``, ``use super::*``).

    A parent file (``lib.rs``, ``mod.rs``, ``a.rs`` beside ``a/``) naming its own child modules (``mod x;``,
    ``pub use x::Y``) declares or re-exports them: those are not arrows back to the parent.
    """
    modules = rust_modules(src)
    graph: dict[tuple[str, ...], set[tuple[str, ...]]] = {module: set() for module in modules}
    for module, path in modules.items():
        text = _NOISE.sub(" ", path.read_text())
        scopes = _inline_scopes(text)
        found = [(m.start(), p) for m in _USE.finditer(text) for p in _use_paths(m.group(1))]
        found += [(m.start(), re.sub(r"\s+", "", m.group(0))) for m in _PATH.finditer(text)]
        for at, named in found:
            here = module + tuple(name for start, end, name in scopes if start <= at <= end)
            target = _resolve(named, here)
            if target is None:
                continue
            while target not in modules:
                target = target[:-1]
            if target[: len(module)] != module:  # itself, or a descendant named by its parent
                graph[module].add(target)
    return graph


# --- Circles ---


def cycles(graph: dict) -> list[list]:
    """The import circles: strongly connected components with more than one node (Tarjan), each sorted."""
    index: dict = {}
    low: dict = {}
    stack: list = []
    on_stack: set = set()
    found = []

    def visit(node) -> None:
        index[node] = low[node] = len(index)
        stack.append(node)
        on_stack.add(node)
        for succ in sorted(graph.get(node, ())):
            if succ not in index:
                visit(succ)
                low[node] = min(low[node], low[succ])
            elif succ in on_stack:
                low[node] = min(low[node], index[succ])
        if low[node] == index[node]:
            component = []
            while True:
                member = stack.pop()
                on_stack.discard(member)
                component.append(member)
                if member == node:
                    break
            if len(component) > 1:
                found.append(sorted(component))

    for node in sorted(graph):
        if node not in index:
            visit(node)
    return sorted(found)


def python_cycles(package: Path = PACKAGE) -> list[list[str]]:
    """Import circles of the Python package, as lists of files relative to the repository root."""
    modules = python_modules(package)
    return [[str(modules[m].relative_to(ROOT)) for m in c] for c in cycles(python_imports(modules))]


def rust_cycles(root: Path = ROOT) -> list[list[str]]:
    """Module circles of every crate, as lists of files relative to the repository root."""
    found = []
    for src in sorted(root.glob("crates/*/src")):
        modules = rust_modules(src)
        found += [[str(modules[m].relative_to(root)) for m in c] for c in cycles(rust_imports(src))]
    return found


def top_level_modules(package: Path = PACKAGE) -> list[str]:
    """The package's top-level ``.py`` modules (``__init__`` and ``__main__`` included; ``_core`` is the extension)."""
    return sorted(path.stem for path in package.glob("*.py"))


# --- The report ---


def _lines(paths) -> int:
    return sum(len(path.read_text().splitlines()) for path in paths)


def _files(*patterns: str) -> list[Path]:
    return sorted({path for pattern in patterns for path in ROOT.glob(pattern) if path.is_file()})


OPTIONAL_TOP_LEVEL = ("envs", "parallel")


def areas() -> dict[str, list[Path]]:
    """The files of each architectural area (tools and optional parts still at the top level count as core API)."""
    top = [PACKAGE / f"{name}.py" for name in top_level_modules() if name not in OPTIONAL_TOP_LEVEL]
    return {
        "Rust core (cpg_core, hsr_sim src)": _files("crates/cpg_core/src/**/*.rs", "crates/hsr_sim/src/**/*.rs"),
        "binding (py_cpg src, _core.pyi)": _files("crates/py_cpg/src/**/*.rs", "python/cpgwalk/_core.pyi"),
        "Python core API (top-level modules)": top,
        "optional parts (envs, parallel, mujoco/, viz/)": [PACKAGE / f"{name}.py" for name in OPTIONAL_TOP_LEVEL]
        + _files("python/cpgwalk/mujoco/**/*.py", "python/cpgwalk/viz/**/*.py"),
        "tools (cli/, bench/, experiments/)": _files(
            "python/cpgwalk/cli/**/*.py", "python/cpgwalk/bench/**/*.py", "python/cpgwalk/experiments/**/*.py"
        ),
        "tests (tests/, crates/*/tests)": _files("tests/**/*.py", "crates/*/tests/**/*.rs"),
    }


def main() -> None:
    for area, paths in areas().items():
        print(f"{area:50} {_lines(p for p in paths if p.exists()):6} lines  {len(paths):3} files")
    print(f"top-level Python modules: {len(top_level_modules())}")
    for language, found in (("Python", python_cycles()), ("Rust", rust_cycles())):
        print(f"{language} import circles: {len(found)}")
        for circle in found:
            print("  " + " <-> ".join(circle))


if __name__ == "__main__":
    main()
