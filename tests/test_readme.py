"""The README is a front page: short, the two set-up commands as given, links that resolve, numbers from results.

Its code runs in tests/test_docs.py (the one place that runs documentation code); here: what it promises.
"""

from __future__ import annotations

import re
from pathlib import Path

from .test_docs import blocks, run_python_blocks

ROOT = Path(__file__).resolve().parents[1]
README = ROOT / "README.md"
TEXT = README.read_text(encoding="utf-8")
LINK = re.compile(r"\]\(([^)#\s]+)(#[^)\s]*)?\)")


def test_the_readme_is_a_front_page() -> None:
    assert len(TEXT.splitlines()) <= 200


def test_the_readme_gives_the_two_set_up_commands() -> None:
    shell = [b.code.strip() for b in blocks(README) if b.lang == "bash"]
    assert 'pip install ".[viz]" && cpgwalk walk --save walk.rrd' in shell  # install + the main job
    assert "bash scripts/test.sh" in shell  # every test


def test_the_readme_example_prints_what_its_comments_say(tmp_path: Path) -> None:
    namespace = run_python_blocks(README, tmp_path)
    r = namespace["r"]
    assert r.end_reason == "steps"
    assert r.metrics.steps == 15.0
    assert r.sole_forces.shape[1:] == (2, 4)
    assert namespace["o"].shape == (5000, 6)
    assert namespace["q"].shape == (6,)


def test_the_readme_links_resolve() -> None:
    targets = [m.group(1) for m in LINK.finditer(TEXT) if "://" not in m.group(1)]
    assert targets
    missing = [t for t in targets if not (ROOT / t).exists()]
    assert missing == []


def _numbers(text: str) -> set[str]:
    return set(re.findall(r"(?<![\w.])\d+(?:\.\d+)?(?![\w.]*\w)", text))


def _found(number: str, text: str) -> bool:
    """``number`` occurs in ``text`` as a number (3.45 as 3.45 or 3.450, 15 as 15 or 15.000, not inside 150)."""
    zeros = "0*" if "." in number else ""
    return re.search(rf"(?<![\d.]){re.escape(number)}{zeros}(?!\d)", text) is not None


def test_every_number_of_the_readme_results_is_in_a_results_file_it_links() -> None:
    section = TEXT.split("## Results", 1)[1].split("\n## ", 1)[0]
    bullets = re.split(r"\n- ", section)[1:]
    assert len(bullets) >= 4
    for bullet in bullets:
        linked = [m.group(1) for m in LINK.finditer(bullet) if m.group(1).startswith("docs/results/")]
        assert linked, bullet
        sources = " ".join((ROOT / path).read_text(encoding="utf-8") for path in linked)
        prose = re.sub(r"\*\*[^*]+\*\*", "", re.sub(r"\[[^\]]*\]\([^)]*\)", "", bullet))  # no titles, no links
        prose = re.sub(r"sec3\.\d", "", prose)  # preset names, not measurements
        missing = sorted(n for n in _numbers(prose) if not _found(n, sources))
        assert missing == [], f"numbers not in {linked}: {missing}"
