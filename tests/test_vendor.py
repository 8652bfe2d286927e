"""The vendored rapier3d-f64 is its crates.io source plus vendor/patches, with no hand edit (vendor/README.md).

The comparison lives in scripts/vendor_rapier.py (the test command also runs its `check` and `selftest`).
"""

import shutil
from pathlib import Path

import pytest

from tests.scripts import load

ROOT = Path(__file__).resolve().parents[1]


def _vendor():
    return load("vendor_rapier")


@pytest.fixture(scope="module")
def expected(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The pristine crate with every patch applied, built afresh."""
    return _vendor().build(tmp_path_factory.mktemp("rapier"))


def test_vendored_tree_is_pristine_plus_patches(expected: Path) -> None:
    diff = _vendor().differences(expected, ROOT / "vendor" / "rapier3d-f64")
    assert not diff, "\n".join(["vendor/rapier3d-f64 has edits no patch makes:", *diff])


def test_the_workspace_uses_the_vendored_crate() -> None:
    manifest = (ROOT / "Cargo.toml").read_text()
    assert '[patch.crates-io]\nrapier3d-f64 = { path = "vendor/rapier3d-f64" }' in manifest
    lock = (ROOT / "Cargo.lock").read_text()
    entry = lock.split('name = "rapier3d-f64"\n', 1)[1].split("\n\n", 1)[0]
    assert "source =" not in entry, "Cargo.lock takes rapier3d-f64 from the registry, not vendor/"


def test_a_hand_edit_is_found(expected: Path, tmp_path: Path) -> None:
    """The check sees an edited byte, an added file and a removed file in a copy of the tree."""
    copy = tmp_path / "rapier3d-f64"
    shutil.copytree(expected, copy)
    multibody = copy / "src" / "dynamics" / "joint" / "multibody_joint" / "multibody.rs"
    multibody.write_bytes(multibody.read_bytes().replace(b"fn ", b"fn  ", 1))
    (copy / "src" / "extra.rs").write_text("// not from any patch\n")
    (copy / "README.md").unlink()
    diff = _vendor().differences(expected, copy)
    assert any("multibody.rs" in d and d.startswith("differs") for d in diff), diff
    assert any("extra.rs" in d for d in diff), diff
    assert any("README.md" in d for d in diff), diff
