#!/usr/bin/env bash
# Every test of cpgwalk, from a clean clone: lints, Rust tests, the Python package built and installed, pytest.
# This is the README's test command and exactly what CI runs.
set -euo pipefail
cd "$(dirname "$0")/.."
export CARGO_TERM_COLOR=never

echo "== vendor: rapier3d-f64 is exactly its crates.io source plus vendor/patches, and its multibody tests pass"
python scripts/vendor_rapier.py check
python scripts/vendor_rapier.py selftest

echo "== rust: format and lints"
cargo fmt --all -- --check
cargo clippy --workspace --all-targets --release -- -D warnings
RUSTDOCFLAGS="-D warnings" cargo doc --no-deps -p cpg_core -p hsr_sim

echo "== rust: tests (release profile: the physics tests simulate seconds of walking)"
cargo test --release
cargo bench --no-run

echo "== python: build and install cpgwalk (maturin, release) with its dev, viz, bench, ray, gym, docs and optimizers extras"
python -m pip install --quiet -e ".[dev,viz,bench,ray,gym,docs,optimizers]"

echo "== python: lints and stubs"
ruff check python tests docs/hooks
ruff format --check python tests docs/hooks
python -m mypy.stubtest cpgwalk._core --allowlist .mypy-stubtest-allowlist

echo "== docs: the site, warnings as errors (a broken link or reference fails)"
site_dir="$(mktemp -d)"
mkdocs build --strict --site-dir "$site_dir"
rm -rf "$site_dir"

echo "== python: tests"
python -m pytest -q
