"""The documentation the code cites is in the repository: every `docs/<file>.md §N` citation
names a section that exists, and nothing points at files outside the project."""

from __future__ import annotations

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
SOURCES = [
    p
    for pattern in (
        "crates/**/*.rs",
        "python/**/*.py",
        "python/**/*.pyi",
        "train/*.py",
        "bench/*.py",
    )
    for p in ROOT.glob(pattern)
]


def headings(doc: Path) -> set[str]:
    return {
        m.group(1) for m in re.finditer(r"^#+ (\d+(?:\.\d+)?)\.? ", doc.read_text(), re.MULTILINE)
    }


def test_every_cited_section_exists():
    cited = 0
    for path in [*SOURCES, ROOT / "README.md"]:
        for doc, section in re.findall(r"docs/(\w+\.md) §(\d+(?:\.\d+)?)", path.read_text()):
            assert (ROOT / "docs" / doc).exists(), f"{path}: docs/{doc}"
            assert section in headings(ROOT / "docs" / doc), f"{path}: docs/{doc} §{section}"
            cited += 1
    assert cited >= 10


def test_no_reference_to_specification_files_outside_the_project():
    for path in [*SOURCES, ROOT / "README.md", *ROOT.glob("docs/*.md")]:
        text = path.read_text()
        for outside in ("MODEL.md", "TASK.md", "DESIGN.md", "../shared"):
            assert outside not in text, f"{path} cites {outside}"
