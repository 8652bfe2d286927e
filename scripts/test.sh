#!/usr/bin/env bash
# Every test of cpgwalk, from a clean clone: lints, Rust tests, the Python package built and installed, pytest.
# This is the README's test command and exactly what CI runs.
set -euo pipefail
cd "$(dirname "$0")/.."
export CARGO_TERM_COLOR=never

echo "== rust: format and lints"
cargo fmt --all -- --check
cargo clippy --workspace --all-targets --release -- -D warnings
RUSTDOCFLAGS="-D warnings" cargo doc --no-deps -p cpg_core -p hsr_sim

echo "== rust: tests (release profile: the physics tests simulate seconds of walking)"
cargo test --release
cargo bench --no-run

echo "== python: build and install cpgwalk (maturin, release) with its dev, viz, bench, ray and gym extras"
python -m pip install --quiet -e ".[dev,viz,bench,ray,gym]"

echo "== python: lints and stubs"
ruff check python tests
ruff format --check python tests
python -m mypy.stubtest cpgwalk._core --allowlist .mypy-stubtest-allowlist

echo "== python: tests"
python -m pytest -q
