"""The stub's docstrings (an editor's hover) say what the Rust doc comments (``help()``) say.

The comparison lives in scripts/stub_docs.py; after editing a Rust doc comment in crates/py_cpg, rebuild the
extension and run ``python scripts/stub_docs.py --write``.
"""

import importlib.util
from pathlib import Path

SCRIPT = Path(__file__).resolve().parents[1] / "scripts" / "stub_docs.py"


def _stub_docs():
    spec = importlib.util.spec_from_file_location("stub_docs", SCRIPT)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_stub_docstrings_are_the_rust_doc_comments() -> None:
    problems = _stub_docs().compare()
    assert not problems, "\n".join(
        ["the stub's docstrings differ from the runtime __doc__; run python scripts/stub_docs.py --write", *problems]
    )
