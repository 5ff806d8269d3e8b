"""The main job's tables: ``train-out/summary.md`` holds the README's table and every policy
of every id, the printed tables keep their columns aligned whatever the policy names, and
their comparison lines are the README's and docs/training.md's."""

from __future__ import annotations

import copy
import json
import re
from pathlib import Path

import pytest

from train import evaluate, report
from train.main import report_short_run

ROOT = Path(__file__).parents[1]
SUMMARY = json.loads((ROOT / "train" / "results" / "summary.json").read_text())
SHORT = {
    "env_id": "WaveGliderWings-v1",
    "run": "ppo_wings_v1",
    "timesteps": 100_000,
    "training_s": 151.2,
    "metric": 0.1212,
    "ci95": [0.1, 0.14],
}


def between(text: str, marker: str) -> str:
    start, stop = report.between(text, marker)
    return text[start:stop]


def test_summary_md_holds_the_readme_table_and_every_policy(tmp_path):
    path = report.write_markdown(tmp_path, SUMMARY, SHORT)
    assert path == tmp_path / "summary.md"
    text = path.read_text()
    readme = (ROOT / "README.md").read_text()
    training = (ROOT / "docs" / "training.md").read_text()
    assert between(readme, "training-table") in text
    assert between(training, "training-detail") in text
    assert report.short_run_line(SHORT, SUMMARY["envs"]["WaveGliderWings-v1"]) in text
    assert "0.1212 [0.1000, 0.1400]" in text and "`ppo_wings_v1`" in text
    # Without a short run (train.evaluate alone): the tables only.
    assert "short run" not in report.markdown(SUMMARY)


def test_the_main_job_writes_summary_md_and_prints_the_short_run(tmp_path, capsys):
    report_short_run(tmp_path, SUMMARY, SHORT)
    printed = capsys.readouterr().out
    assert "short run `ppo_wings_v1` (100,000 steps, 151 s)" in printed
    best = SUMMARY["envs"]["WaveGliderWings-v1"]["best_learned"]
    assert f"best learned `{best}`" in printed
    assert f"wrote {tmp_path / 'summary.md'}" in printed
    assert (tmp_path / "summary.md").read_text() == report.markdown(SUMMARY, SHORT)


def column_ends(line: str) -> list[int]:
    """Where each run of non-blank text of ``line`` ends (cells are two or more spaces
    apart; a cell may hold single spaces)."""
    return [m.end() for m in re.finditer(r"\S+(?: \S+)*", line)]


def test_the_text_table_sizes_every_column_to_its_longest_cell():
    table = report.text_table(
        ["policy", "metric", "note"],
        [["a", "1.0000", "x"], ["a_very_long_policy_name_beyond_any_fixed_width", "12.5000", ""]],
        right={1},
    )
    header, first, second = table.splitlines()
    assert column_ends(header)[1] == column_ends(first)[1] == column_ends(second)[1]
    assert first.index("x") == header.index("note")
    assert not any(line.endswith(" ") for line in table.splitlines())


@pytest.mark.parametrize("env_id", ["WaveGliderWaypoint-v0", "WaveGliderStation-v0"])
def test_task_tables_stay_aligned_with_long_policy_names(env_id):
    entry = copy.deepcopy(SUMMARY["envs"][env_id])
    first = next(iter(entry["policies"]))
    entry["policies"]["ppo_a_policy_name_far_longer_than_twenty_eight"] = entry["policies"][first]
    lines = evaluate.task_table(env_id, entry).splitlines()
    rows = [line for line in lines[1:] if not line.strip().startswith("Best learned")]
    header = rows[0]
    # The metric, energy and reward columns end at the header's right edge on every row.
    ends = column_ends(header)
    for row in rows[1:]:
        cells = column_ends(row)
        assert cells[1] == ends[1] and cells[3] == ends[3] and cells[4] == ends[4], row


def test_the_printed_comparison_lines_are_the_readmes():
    readme = between((ROOT / "README.md").read_text(), "training-table")
    training = (ROOT / "docs" / "training.md").read_text()
    v0_table = evaluate.table(SUMMARY)
    for env_id, env in SUMMARY["envs"].items():
        line = report.comparison_line(env)
        assert line and line in training, env_id
        printed = v0_table if env_id in evaluate.V0_IDS else evaluate.task_table(env_id, env)
        assert line in printed, env_id
        # The same ids, the same gain as the README's row of the id.
        row, *ceiling = [r for r in readme.splitlines() if r.startswith(f"| `{env_id}` |")]
        gain = f"{100 * env['learned_gain']:+.1f} %"
        assert gain.replace("-", "−") in row and gain in line
        assert f"`{env['best_learned']}`" in row and f"`{env['best_classical']}`" in row
        # The ceiling's row (the ids with a planner): its gain over the same best law, and
        # the share of the headroom the best learned policy takes.
        assert len(ceiling) == ("planner" in env), env_id
        if "planner" in env:
            c = env["planner"]
            gain = f"{100 * c['paired_vs_classical']['relative_gain']:+.1f} %"
            assert gain.replace("-", "−") in ceiling[0]
            # No share where the ceiling is below the best law (no headroom shown).
            share = "n/a" if c["learned_share"] is None else f"{100 * c['learned_share']:.0f} %"
            assert f"{share} (`{env['best_learned']}`)" in ceiling[0]
            assert c["n"] == c["paired_vs_classical"]["n"] == len(c["metric_per_episode"])
    assert "vs best fixed limit" not in v0_table


def test_run_sh_says_what_it_does_before_the_long_build():
    lines = [
        line.strip()
        for line in (ROOT / "scripts" / "run.sh").read_text().splitlines()
        if line.strip() and not line.lstrip().startswith("#")
    ]
    setup = next(i for i, line in enumerate(lines) if "scripts/setup.sh" in line)
    assert lines[setup - 1].startswith("echo ") and "Rust core" in lines[setup - 1]
    assert "--quiet" not in lines[setup]
    assert any("summary.md" in line for line in lines if line.startswith("echo "))
