"""The stub's docstrings (an editor's hover) say what the Rust doc comments (``help()``) say.

The comparison lives in scripts/stub_docs.py; after editing a Rust doc comment in crates/py_cpg, rebuild the
extension and run ``python scripts/stub_docs.py --write``.
"""

from tests.scripts import load


def _stub_docs():
    return load("stub_docs")


def test_stub_docstrings_are_the_rust_doc_comments() -> None:
    problems = _stub_docs().compare()
    assert not problems, "\n".join(
        ["the stub's docstrings differ from the runtime __doc__; run python scripts/stub_docs.py --write", *problems]
    )
