"""The README and the docs pages say what the code does: their snippets run as written, the
README keeps the project's two commands and stays short, and its headline numbers are the
ones the docs pages measure."""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
README = ROOT / "README.md"
DOCS = ROOT / "docs"
SUMMARY = ROOT / "train" / "results" / "summary.json"

# What each README snippet is for, in order.
README_USES = ("simulator", "tethered", "gymnasium", "vector", "sb3", "rllib")


def snippets(path: Path, section: str | None = None) -> list[str]:
    text = path.read_text()
    if section is not None:
        text = text.split(f"\n## {section}\n", 1)[1].split("\n## ", 1)[0]
    return re.findall(r"```python\n(.*?)```", text, flags=re.DOTALL)


def run(code: str, name: str, capsys) -> str:
    exec(compile(code, name, "exec"), {})  # noqa: S102
    return capsys.readouterr().out


def test_the_readme_is_short_and_keeps_the_two_commands():
    text = README.read_text()
    assert len(text.splitlines()) <= 300
    commands = text.split("\n## Two commands\n", 1)[1].split("\n## ", 1)[0]
    block = re.findall(r"```bash\n(.*?)```", commands, flags=re.DOTALL)[0]
    lines = [line for line in block.splitlines() if line and not line.startswith("#")]
    assert lines == ["bash scripts/run.sh", "bash scripts/test.sh"]
    for script in ("run.sh", "test.sh"):
        assert (ROOT / "scripts" / script).exists()
    assert "python -m train.main" in (ROOT / "scripts" / "run.sh").read_text()


def test_the_readme_has_one_snippet_per_use():
    found = snippets(README, "Use")
    assert len(found) == len(README_USES)
    marks = (
        "waveglider.Simulator(",
        "waveglider.TetheredSimulator(",
        'gym.make("',
        "gym.make_vec(",
        "stable_baselines3",
        "rllib",
    )
    for code, mark in zip(found, marks, strict=True):
        assert mark in code


@pytest.mark.parametrize("use", [u for u in README_USES if u != "rllib"])
def test_readme_snippet_runs(use, capsys):
    if use == "sb3":
        pytest.importorskip("stable_baselines3")
    code = snippets(README, "Use")[README_USES.index(use)]
    out = run(code, f"README.md snippet {use}", capsys)
    if use in ("simulator", "tethered", "gymnasium", "vector"):
        assert out.strip()
    if use == "vector":
        assert "(64, " in out


@pytest.mark.ray
def test_readme_rllib_snippet_runs(capsys):
    ray = pytest.importorskip("ray")
    pytest.importorskip("ray.rllib")
    if ray.is_initialized():
        ray.shutdown()
    try:
        out = run(snippets(README, "Use")[README_USES.index("rllib")], "README.md rllib", capsys)
    finally:
        ray.shutdown()
    assert float(out.split()[-1]) > 0


def test_the_tasks_page_has_its_two_snippets():
    assert len(snippets(DOCS / "tasks.md", "Using the envs")) == 2


@pytest.mark.parametrize("index", [0, 1])
def test_tasks_page_snippet_runs(index, capsys):
    pytest.importorskip("stable_baselines3")
    code = snippets(DOCS / "tasks.md", "Using the envs")[index]
    out = run(code, f"docs/tasks.md snippet {index}", capsys)
    if index == 0:
        assert "True" in out


def test_simulator_page_snippet_runs(capsys):
    (code,) = snippets(DOCS / "simulator.md", "Python API")
    out = run(code, "docs/simulator.md snippet", capsys)
    assert len(out.splitlines()) == 3


def block(path: Path, marker: str) -> str:
    text = path.read_text()
    begin, end = f"<!-- {marker}:begin -->\n", f"<!-- {marker}:end -->"
    return text[text.index(begin) + len(begin) : text.index(end)].strip()


def test_the_training_tables_are_written_from_the_committed_summary():
    from train import report

    summary = json.loads(SUMMARY.read_text())
    assert block(README, "training-table") == report.block(summary).strip()
    assert block(DOCS / "training.md", "training-detail") == report.detail(summary).strip()
    # The README's table names each id's best learned and classical policy, as the detail does.
    for env_id, env in summary["envs"].items():
        assert f"`{env_id}`" in block(README, "training-table")
        for name in (env["best_learned"], env["best_classical"]):
            assert f"**`{name}`**" in block(DOCS / "training.md", "training-detail")


def test_report_writes_both_tables_in_place(tmp_path, monkeypatch):
    from train import report

    (tmp_path / "docs").mkdir()
    for name, marker in report.MARKERS.items():
        (tmp_path / name).write_text(
            f"before\n<!-- {marker}:begin -->\nold\n<!-- {marker}:end -->\n"
        )
    monkeypatch.setattr(report, "ROOT", tmp_path)
    assert report.main(["--write"]) == 0
    summary = json.loads(SUMMARY.read_text())
    assert block(tmp_path / "README.md", "training-table") == report.block(summary).strip()
    assert block(tmp_path / "docs/training.md", "training-detail") == report.detail(summary).strip()
    assert (tmp_path / "README.md").read_text().startswith("before\n")


def table_rows(text: str, heading: str) -> list[str]:
    section = text.split(f"\n### {heading}\n", 1)[1].split("\n#", 1)[0]
    return [line for line in section.splitlines() if line.startswith("| ") and "---" not in line]


def test_the_readme_case_table_is_the_simulator_pages():
    rows = table_rows(README.read_text(), "The paper's case studies")
    assert len(rows) == 6  # header and five cases
    page = (DOCS / "simulator.md").read_text()
    for row in rows:
        assert row in page, row


def test_every_speed_number_of_the_readme_is_measured_in_the_docs():
    rows = table_rows(README.read_text(), "Speed")[1:]
    assert len(rows) >= 4
    docs = "\n".join(p.read_text() for p in DOCS.glob("*.md"))
    for row in rows:
        measured = row.split(" | ")[1]
        for number in re.findall(r"\d[\d,]*(?:\.\d+)?", measured):
            assert re.search(rf"(?<![\d.,]){re.escape(number)}(?![\d,]|\.\d)", docs), (
                f"{number} of {row!r} is in no docs page"
            )


WORDS = ("zero", "one", "two", "three", "four", "five", "six", "seven", "eight", "nine", "ten")
WORDS += ("eleven", "twelve", "thirteen", "fourteen", "fifteen")
NUMBERS = {w: i for i, w in enumerate(WORDS)}


def _core_ids() -> list[str]:
    from waveglider import _core

    return list(_core.env_ids())


def learned_run(name: str) -> dict | None:
    """The committed run ``train/results/<name>/`` (its ``run.json``, or a distilled
    student's ``student.json``), None if none."""
    run = SUMMARY.parent / name
    if (run / "student.json").exists() and (run / "network.npz").exists():
        return {**json.loads((run / "student.json").read_text()), "algorithm": "dagger"}
    if not (run / "model.zip").exists() or not (run / "run.json").exists():
        return None
    return json.loads((run / "run.json").read_text())


def test_the_readme_says_which_ids_have_committed_agents_as_the_summary_does():
    summary = json.loads(SUMMARY.read_text())
    # Every policy the training table names is one of its id's in the summary; a learned one
    # (the "best learned" column) is a committed run trained on that id.
    # (The block's first table; the ceiling's table follows it after a blank line.)
    table = block(README, "training-table").split("\n\n")[0]
    rows = [r for r in table.splitlines()[2:] if r.startswith("| `")]
    assert len(rows) == len(summary["envs"])
    for row in rows:
        env_id, _, learned, classical = (c.strip() for c in row.strip("|").split("|")[:4])
        env = summary["envs"][env_id.strip("`")]
        for cell in (learned, classical):
            name = re.match(r"`([^`]+)`", cell).group(1)
            assert name in env["policies"], (env_id, name)
        run = learned_run(re.match(r"`([^`]+)`", learned).group(1))
        assert run is not None and run["env_id"] == env_id.strip("`"), (env_id, learned)
    # The feature list's count of ids with committed agents, and what it says of the fast
    # ids, agree with the runs the summary evaluates.
    with_agents = {
        env_id
        for env_id, env in summary["envs"].items()
        if any(learned_run(p) is not None for p in env["policies"])
    }
    bullet = README.read_text().split("- **Committed agents**", 1)[1].split("\n- ", 1)[0]
    bullet = " ".join(bullet.split())
    count = re.search(r"for (?:all|the) (\w+)(?: first)? ids", bullet)
    assert count and NUMBERS[count.group(1)] == len(with_agents), bullet
    if "for all" in bullet:
        assert with_agents == set(summary["envs"]) and len(with_agents) == len(_core_ids())
    from train.guidance import FAST

    fast_with_agents = set(FAST) & with_agents
    assert ("none yet" in bullet) == (not fast_with_agents), bullet
    if fast_with_agents:
        fast = re.search(r"the (\w+) fast ids have residual PPO runs of (\d+) M steps", bullet)
        assert fast and NUMBERS[fast.group(1)] == len(fast_with_agents) == len(FAST), bullet
        runs = {
            i: {n: learned_run(n) for n in summary["envs"][i]["policies"] if learned_run(n)}
            for i in FAST
        }
        residual = {
            i: [r for r in by.values() if r["algorithm"] == "ppo" and r["residual"] > 0]
            for i, by in runs.items()
        }
        budget = int(fast.group(2)) * 1_000_000
        assert all(any(r["timesteps"] == budget for r in rs) for rs in residual.values()), residual
        # The ids the bullet names as having a distilled student, and only those, have one.
        students = {
            i for i, by in runs.items() if any(r["algorithm"] == "dagger" for r in by.values())
        }
        after = bullet.split("residual PPO runs", 1)[1]
        named = set(re.findall(r"`(WaveGlider[\w-]+)`", after.split("distilled")[0]))
        assert ("distilled" in after) == bool(students), bullet
        assert named == students, (named, students)
