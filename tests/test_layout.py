"""The layout shows the architecture: no import circle in the Python package or in a Rust crate, no library module
importing the CLI, a small top level, and ``import cpgwalk`` importing no optional dependency.

The import-graph scans live in ``scripts/layout_report.py`` (which prints them with the lines per area); this
test loads that file by path, so the report and the test judge the tree with the same code. The Python scan
counts module-level and function-level (lazy) imports alike and leaves out imports under ``if TYPE_CHECKING:``,
which never run.
"""

from __future__ import annotations

import importlib.util
import subprocess
import sys
from pathlib import Path
from types import ModuleType

ROOT = Path(__file__).resolve().parents[1]


def _layout_report() -> ModuleType:
    spec = importlib.util.spec_from_file_location("layout_report", ROOT / "scripts" / "layout_report.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


layout = _layout_report()


def _lines(circles: list[list[str]]) -> str:
    return "\n".join(" <-> ".join(files) for files in circles)


def test_the_scans_find_a_planted_circle(tmp_path: Path) -> None:
    # A lazy relative import and a `from . import x` of a module close a circle; a TYPE_CHECKING import does not.
    pkg = tmp_path / "pkg"
    (pkg / "sub").mkdir(parents=True)
    (pkg / "__init__.py").write_text("")
    (pkg / "a.py").write_text("from .sub import b\n")
    (pkg / "sub" / "__init__.py").write_text("")
    (pkg / "sub" / "b.py").write_text("def f():\n    from .. import a\n")
    (pkg / "c.py").write_text("from typing import TYPE_CHECKING\nif TYPE_CHECKING:\n    from . import a\n")
    (pkg / "d.py").write_text("from . import c\n")
    graph = layout.python_imports(layout.python_modules(pkg))
    assert layout.cycles(graph) == [["pkg.a", "pkg.sub.b"]]
    # Rust: `use crate::y`, `super::x::` in a child of `y`, and a parent's own children (not arrows back).
    src = tmp_path / "src"
    (src / "y").mkdir(parents=True)
    (src / "lib.rs").write_text("mod x;\nmod y;\npub use y::z::Z;\n")
    (src / "x.rs").write_text("use crate::y::z::Z; // crate::w is a comment\n")
    (src / "y" / "mod.rs").write_text("mod z;\nuse z::Z;\n")
    (src / "y" / "z.rs").write_text('fn f() { super::super::x::g(); let s = "crate::lib"; }\n')
    assert layout.cycles(layout.rust_imports(src)) == [[("x",), ("y", "z")]]


def test_no_import_circle_in_the_python_package() -> None:
    found = layout.python_cycles()
    assert found == [], "import circles:\n" + _lines(found)


def test_no_library_module_imports_the_cli() -> None:
    graph = layout.python_imports(layout.python_modules())
    cli = {name for name in graph if name == "cpgwalk.cli" or name.startswith("cpgwalk.cli.")}
    # `python -m cpgwalk` (cpgwalk/__main__.py) is the command's entry point, not a library module.
    offenders = {m: sorted(graph[m] & cli) for m in sorted(set(graph) - cli - {"cpgwalk.__main__"}) if graph[m] & cli}
    assert offenders == {}


def test_the_top_level_holds_the_core_only() -> None:
    assert len(layout.top_level_modules()) < 20, layout.top_level_modules()


def test_import_cpgwalk_imports_no_optional_dependency() -> None:
    code = (
        "import cpgwalk, sys; print(' '.join(m for m in ('gymnasium', 'mujoco', 'ray', 'rerun') if m in sys.modules))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120, check=True)
    assert out.stdout.strip() == ""


def test_no_module_circle_in_a_rust_crate() -> None:
    found = layout.rust_cycles()
    assert found == [], "module circles:\n" + _lines(found)
