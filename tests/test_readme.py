"""The README's Tasks snippets run as written."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

README = Path(__file__).resolve().parents[1] / "README.md"


def snippets() -> list[str]:
    text = README.read_text()
    section = text.split("## Tasks", 1)[1].split("\n## ", 1)[0]
    return re.findall(r"```python\n(.*?)```", section, flags=re.DOTALL)


def test_the_tasks_section_has_its_two_snippets():
    assert len(snippets()) == 2


@pytest.mark.parametrize("index", [0, 1])
def test_readme_snippet_runs(index, capsys):
    pytest.importorskip("stable_baselines3")
    code = snippets()[index]
    exec(compile(code, f"README.md snippet {index}", "exec"), {})  # noqa: S102
    out = capsys.readouterr().out
    if index == 0:
        assert "True" in out
