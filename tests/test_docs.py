"""The documentation the code cites is in the repository: every `docs/<file>.md §N` citation
names a section that exists, the index lists every page, every relative link of README.md
and the docs pages resolves (file and anchor), and nothing points at files outside the
project."""

from __future__ import annotations

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
DOCS = ROOT / "docs"
PAGES = sorted(DOCS.glob("*.md"))
# The pages the index must list (the index itself aside); each must exist.
REQUIRED = (
    "model.md",
    "simulator.md",
    "tasks.md",
    "training.md",
    "performance.md",
    "ray.md",
    "reliability.md",
    "adding-a-task.md",
)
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
    for path in [*SOURCES, ROOT / "README.md", *PAGES]:
        text = path.read_text()
        for outside in ("MODEL.md", "TASK.md", "DESIGN.md", "../shared"):
            assert outside not in text, f"{path} cites {outside}"


def without_code(text: str) -> str:
    """Markdown without fenced code blocks and inline code spans."""
    text = re.sub(r"^```.*?^```", "", text, flags=re.MULTILINE | re.DOTALL)
    return re.sub(r"`[^`\n]*`", "", text)


def links(path: Path) -> list[str]:
    """The targets of the Markdown links and images of ``path``."""
    return re.findall(r"!?\[[^\]]*\]\(([^)\s]+)\)", without_code(path.read_text()))


def anchors(path: Path) -> set[str]:
    """GitHub's anchors of the headings of ``path``."""
    seen: dict[str, int] = {}
    out = set()
    text = re.sub(r"^```.*?^```", "", path.read_text(), flags=re.MULTILINE | re.DOTALL)
    for heading in re.findall(r"^#{1,6} (.+?)\s*$", text, flags=re.MULTILINE):
        slug = re.sub(r"[^\w\- ]", "", heading.replace("`", "").lower()).replace(" ", "-")
        n = seen.get(slug, 0)
        seen[slug] = n + 1
        out.add(slug if n == 0 else f"{slug}-{n}")
    return out


def test_the_index_lists_every_page():
    index = DOCS / "README.md"
    listed = {target.split("#")[0] for target in links(index)}
    for name in REQUIRED:
        assert name in listed, f"docs/README.md does not link {name}"
    for page in PAGES:
        if page != index:
            assert page.name in listed, f"docs/README.md does not link {page.name}"
    # The README links the index and every page too.
    readme = {target.split("#")[0] for target in links(ROOT / "README.md")}
    assert "docs/README.md" in readme
    for name in REQUIRED:
        assert f"docs/{name}" in readme, f"README.md does not link docs/{name}"


def test_every_relative_link_resolves():
    checked = 0
    for path in [ROOT / "README.md", *PAGES]:
        for target in links(path):
            if re.match(r"[a-z]+:", target):  # https:, mailto:
                continue
            file, _, anchor = target.partition("#")
            resolved = (path.parent / file).resolve() if file else path
            assert resolved.exists(), f"{path.relative_to(ROOT)}: {target} does not exist"
            assert ROOT in resolved.parents or resolved == ROOT, (
                f"{path}: {target} leaves the project"
            )
            if anchor:
                assert resolved.suffix == ".md", f"{path}: {target}"
                assert anchor in anchors(resolved), (
                    f"{path.relative_to(ROOT)}: no heading #{anchor} in {file or path.name}"
                )
            checked += 1
    assert checked >= 40


def test_every_docs_page_named_in_the_code_exists():
    """A comment or docstring that names `docs/<page>.md` names a page that is there."""
    named = 0
    extra = [
        ROOT / "pyproject.toml",
        *ROOT.glob("train/hyperparams/*.yml"),
        *ROOT.glob("tests/*.py"),
    ]
    for path in [*SOURCES, *extra]:
        for page in re.findall(r"docs/([\w-]+\.md)", path.read_text()):
            assert (DOCS / page).exists(), f"{path.relative_to(ROOT)} names docs/{page}"
            named += 1
    assert named >= 10


def test_the_docs_describe_what_is_not_what_was_aimed_for():
    history = (
        "aimed for",
        "not yet the",
        "this round",
        "before this round",
        "next steps",
        "was tried",
    )
    for path in [ROOT / "README.md", *PAGES]:
        text = path.read_text().lower()
        for phrase in history:
            assert phrase not in text, f"{path.relative_to(ROOT)}: {phrase!r}"


def test_every_path_the_docs_name_exists():
    """`crates/…`, `python/…`, `train/…` and the like in README.md and the pages are there."""
    named = 0
    roots = "crates|python|train|bench|tests|scripts|docs"
    for path in [ROOT / "README.md", *PAGES]:
        for name in re.findall(rf"`((?:{roots})/[^`\s]*)`", path.read_text()):
            if any(c in name for c in "<*{"):
                continue
            assert (ROOT / name.rstrip("/")).exists(), f"{path.relative_to(ROOT)} names {name}"
            named += 1
    assert named >= 20


def test_every_readme_section_named_in_the_code_exists():
    """`README, "Section"` in a comment names a heading the README has (the details live in
    the docs pages, so code cites those)."""
    readme = {
        h.lower()
        for h in re.findall(r"^#+ (.+?)\s*$", (ROOT / "README.md").read_text(), re.MULTILINE)
    }
    for path in [*SOURCES, *ROOT.glob("train/hyperparams/*.yml")]:
        text = path.read_text()
        for section in re.findall(r"README(?:\.md)?(?:'s|,)(?: section)? \"([^\"\n]+)\"", text):
            assert section.lower() in readme, f"{path.relative_to(ROOT)} cites README {section!r}"
