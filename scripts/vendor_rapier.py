"""The vendored rapier3d-f64: its crates.io source plus this project's patches, and nothing else.

    python scripts/vendor_rapier.py write     # rebuild vendor/rapier3d-f64 from the pristine crate + patches
    python scripts/vendor_rapier.py check     # fail if vendor/rapier3d-f64 is not exactly that (a hand edit)
    python scripts/vendor_rapier.py selftest  # rapier's own unit tests of the patched modules, on the vendored tree

The pristine crate is the `.crate` file crates.io serves, verified against the SHA-256 that crates.io's index
(and the workspace's Cargo.lock before the fork) gives for it. It is read from cargo's download cache when
there, otherwise downloaded. The patches in `vendor/patches/` are applied in file-name order with `git apply`,
so a patch that no longer applies fails loudly instead of fuzzing. Why the fork exists, and how to drop it:
`vendor/README.md`.
"""

from __future__ import annotations

import argparse
import filecmp
import hashlib
import io
import os
import shutil
import subprocess
import sys
import tarfile
import tempfile
import urllib.request
from pathlib import Path

CRATE = "rapier3d-f64"
VERSION = "0.36.1"
# crates.io's checksum of rapier3d-f64-0.36.1.crate (the `cksum` of its index entry).
SHA256 = "f4588855e9c5451702147b5c6ddff4d93887f1e59c9504b6ac3571818f6ec3d2"
URL = f"https://static.crates.io/crates/{CRATE}/{CRATE}-{VERSION}.crate"

ROOT = Path(__file__).resolve().parent.parent
VENDOR = ROOT / "vendor"
TREE = VENDOR / CRATE
PATCHES = VENDOR / "patches"
# rapier's unit tests of the modules the patches touch (the multibody and its joints), by test-path filter.
SELFTEST_FILTER = "multibody"


def crate_bytes() -> bytes:
    """The pristine `.crate`, from cargo's cache or crates.io, checked against its SHA-256."""
    cargo_home = Path(os.environ.get("CARGO_HOME", Path.home() / ".cargo"))
    for cached in sorted(cargo_home.glob(f"registry/cache/*/{CRATE}-{VERSION}.crate")):
        data = cached.read_bytes()
        if hashlib.sha256(data).hexdigest() == SHA256:
            return data
    with urllib.request.urlopen(URL, timeout=60) as response:
        data = response.read()
    digest = hashlib.sha256(data).hexdigest()
    if digest != SHA256:
        sys.exit(f"{URL}: SHA-256 {digest}, expected {SHA256}")
    return data


def patches() -> list[Path]:
    found = sorted(PATCHES.glob("*.patch"))
    if not found:
        sys.exit(f"no patches in {PATCHES}")
    return found


def build(dest: Path) -> Path:
    """Extract the pristine crate into `dest`, apply every patch, return the crate's root."""
    with tarfile.open(fileobj=io.BytesIO(crate_bytes()), mode="r:gz") as tar:
        tar.extractall(dest, filter="data")
    root = dest / f"{CRATE}-{VERSION}"
    for patch in patches():
        # --unsafe-paths is not needed: the patches name paths inside the crate. No fuzz, no whitespace fixes.
        subprocess.run(
            ["git", "apply", "--whitespace=nowarn", "-p1", str(patch)],
            cwd=root,
            check=True,
        )
    return root


def differences(a: Path, b: Path) -> list[str]:
    """Every file that is only in one tree or differs in its bytes (paths relative to the trees)."""
    out: list[str] = []

    def walk(cmp: filecmp.dircmp, prefix: str) -> None:
        out.extend(f"only in {a.name}: {prefix}{n}" for n in cmp.left_only)
        out.extend(f"only in {b.name}: {prefix}{n}" for n in cmp.right_only)
        out.extend(f"differs: {prefix}{n}" for n in cmp.funny_files)
        _, mismatch, errors = filecmp.cmpfiles(cmp.left, cmp.right, cmp.common_files, shallow=False)
        out.extend(f"differs: {prefix}{n}" for n in mismatch + errors)
        for name, sub in sorted(cmp.subdirs.items()):
            walk(sub, f"{prefix}{name}/")

    walk(filecmp.dircmp(a, b, ignore=[]), "")
    return out


def write() -> None:
    with tempfile.TemporaryDirectory() as tmp:
        root = build(Path(tmp))
        if TREE.exists():
            shutil.rmtree(TREE)
        shutil.copytree(root, TREE)
    print(f"{TREE.relative_to(ROOT)}: {CRATE} {VERSION} + {', '.join(p.name for p in patches())}")


def check() -> None:
    if not TREE.is_dir():
        sys.exit(f"{TREE} is missing: run `python scripts/vendor_rapier.py write`")
    with tempfile.TemporaryDirectory() as tmp:
        expected = build(Path(tmp))
        diff = differences(expected, TREE)
    if diff:
        print(f"{TREE.relative_to(ROOT)} is not {CRATE} {VERSION} + vendor/patches:", file=sys.stderr)
        for line in diff:
            print("  " + line, file=sys.stderr)
        sys.exit("edit a patch in vendor/patches and run `python scripts/vendor_rapier.py write`")
    print(f"{TREE.relative_to(ROOT)} == {CRATE} {VERSION} (sha256 {SHA256[:12]}...) + {len(patches())} patch(es)")


def selftest() -> None:
    """rapier's own unit tests whose path names the multibody, on a copy of the vendored tree.

    A copy, because cargo tests a package only as a workspace member or alone: the crate's own Cargo.lock pins
    its (dev-)dependencies, and the build shares the workspace's target directory so a rerun compiles nothing.
    """
    with tempfile.TemporaryDirectory() as tmp:
        copy = Path(tmp) / CRATE
        shutil.copytree(TREE, copy)
        target = ROOT / "target" / "rapier-selftest"
        cmd = ["cargo", "test", "--release", "--locked", "--lib", "--target-dir", str(target), SELFTEST_FILTER]
        print("+", " ".join(cmd), flush=True)
        subprocess.run(cmd, cwd=copy, check=True)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("action", choices=["write", "check", "selftest"])
    action = parser.parse_args().action
    {"write": write, "check": check, "selftest": selftest}[action]()


if __name__ == "__main__":
    main()
