"""Tests of the options case of ``waveglider cases`` (docs/model.md §7.1): the physics options
beyond the paper, each alone and all together, on the paper's cases and a JONSWAP sea."""

from __future__ import annotations

import csv
import json
import math
from pathlib import Path

import numpy as np
import pytest

import waveglider
from waveglider import cases
from waveglider.cli import main

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"
SHORT_S = 3.0
SETS = ["none", "froude_krylov", "wing_added_mass", "wheeler", "all"]


@pytest.fixture(scope="module")
def out_dir(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The options case with the plain nominal, joint-limit and sea-state cases, in one call."""
    out = tmp_path_factory.mktemp("options-out")
    argv = ["cases", "--duration", str(SHORT_S), "--out", str(out), "--no-progress"]
    for case in ("options", "nominal", "joint_limit_deg", "sea_state"):
        argv += ["--case", case]
    assert main(argv) == 0
    return out


@pytest.fixture(scope="module")
def summary(out_dir: Path) -> dict:
    return json.loads((out_dir / "summary.json").read_text())


def test_all_does_not_include_the_options_case():
    assert "options" not in cases.select_cases(["all"])
    assert cases.select_cases(["all"]) == list(cases.CASE_NAMES)
    assert cases.select_cases(["options", "nominal"]) == ["nominal", "options"]
    assert cases.select_cases(["all", "options"]) == [*cases.CASE_NAMES, "options"]


def test_the_option_sets_set_the_options_and_none_sets_nothing():
    assert list(cases.OPTION_SETS) == SETS
    assert cases.OPTION_SETS["none"] == {}
    plain = waveglider.resolve_config({})
    assert not plain["hull"]["froude_krylov"]
    assert plain["wing"]["added_mass_factor"] == 0.0
    assert plain["sea"]["stretching"] == "clamp"
    every = waveglider.resolve_config(cases.OPTION_SETS["all"])
    assert every["hull"]["froude_krylov"]
    assert every["wing"]["added_mass_factor"] == 1.0
    assert every["sea"]["stretching"] == "wheeler"


def test_every_set_runs_the_papers_cases_and_the_jonswap_seeds():
    runs = cases.case_overrides("options")
    per_set = 1 + sum(len(s.values) for s in cases.SWEEPS.values()) + 4
    assert len(runs) == len(SETS) * per_set == 100
    sea = runs["wheeler:jonswap_seed2"]["sea"]
    assert sea == {
        "stretching": "wheeler",
        "kind": "jonswap",
        "significant_height_m": 0.6,
        "peak_period_s": 3.0,
        "seed": 2,
    }
    assert runs["froude_krylov:joint_limit_deg_45"] == {
        "hull": {"froude_krylov": True},
        "joint": {"limit_deg": 45.0},
    }


def test_options_off_are_the_old_physics_bit_for_bit(summary):
    none = summary["options"]["sets"]["none"]
    assert none["nominal"]["mean_vx"] == summary["nominal"]["mean_vx"]
    assert none["joint_limit_deg"] == summary["joint_limit_deg"]
    seeds = summary["sea_state"]["tp_s"]["3.0"]["seeds"]
    assert none["jonswap"]["seeds"] == seeds


def test_each_option_alone_changes_the_nominal_speed(summary):
    sets = summary["options"]["sets"]
    base = sets["none"]["nominal"]["mean_vx"]
    speeds = [sets[name]["nominal"]["mean_vx"] for name in SETS]
    assert all(math.isfinite(v) for v in speeds)
    for name in ("froude_krylov", "wing_added_mass", "wheeler", "all"):
        assert sets[name]["nominal"]["mean_vx"] != base, name
    assert len(set(speeds)) == len(SETS)


def test_the_table_has_one_row_per_set_matching_the_summary(out_dir, summary):
    with open(out_dir / "options.csv", newline="") as file:
        rows = list(csv.DictReader(file))
    assert [row["options"] for row in rows] == SETS
    sets = summary["options"]["sets"]
    for row in rows:
        entry = sets[row["options"]]
        nominal = entry["nominal"]
        assert float(row["nominal_mean_vx"]) == pytest.approx(nominal["mean_vx"], rel=1e-8)
        assert float(row["joint_limit_deg_45_mean_vx"]) == pytest.approx(
            entry["joint_limit_deg"]["45"], rel=1e-8
        )
        assert float(row["jonswap_mean_vx"]) == pytest.approx(entry["jonswap"]["mean_vx"], rel=1e-8)
        assert float(row["nominal_mean_abs_lift1_n"]) > 0.0
        assert 0.0 < float(row["nominal_wing_amplitude_deg"]) < 90.0
        assert int(row["findings"]) == entry["findings"]
        assert 0 <= entry["findings"] <= 11


def test_the_figure_is_written_and_no_log_per_options_run(out_dir):
    data = (out_dir / "options.png").read_bytes()
    assert data.startswith(PNG_MAGIC) and len(data) > 10_000
    stems = {p.stem for p in (out_dir / "csv").glob("*.csv")}
    assert "nominal" in stems and not any(s.startswith("options") for s in stems)


def test_the_command_prints_the_markdown_table(tmp_path, capsys):
    argv = ["cases", "--case", "options", "--duration", "1", "--out", str(tmp_path)]
    assert main([*argv, "--no-progress"]) == 0
    printed = capsys.readouterr().out
    entry = json.loads((tmp_path / "summary.json").read_text())["options"]
    assert cases.options_markdown(entry) in printed
    none_vx = entry["sets"]["none"]["nominal"]["mean_vx"]
    assert f"| none | {none_vx:+.3f} |" in printed
    assert str(tmp_path / "options.csv") in printed


def test_a_later_run_removes_the_options_outputs(tmp_path):
    args = ["cases", "--duration", "0.5", "--out", str(tmp_path), "--no-progress"]
    assert main([*args, "--case", "options"]) == 0
    assert (tmp_path / "options.csv").exists() and (tmp_path / "options.png").exists()
    assert main([*args, "--case", "nominal"]) == 0
    assert not (tmp_path / "options.csv").exists() and not (tmp_path / "options.png").exists()


def test_paper_findings_counts_the_published_trends():
    # docs/model.md §7, the `default` preset: all but finding 4 (L = 45° downwave).
    sweeps = {
        "joint_limit_deg": [-0.171, -0.144, -0.058, 0.027],
        "wing_area_factor": [-0.171, -0.295, -0.305],
        "wave_frequency_rad_s": [-0.064, -0.221, -0.171, -0.112],
        "wave_amplitude_m": [-0.161, -0.166, -0.171, -0.154],
    }
    assert cases.paper_findings(-0.171, sweeps) == 10
    downwave_at_45 = {**sweeps, "joint_limit_deg": [-0.1, -0.1, 0.1, 0.1]}
    assert cases.paper_findings(-0.171, downwave_at_45) == 11
    assert cases.paper_findings(0.03, sweeps) == 9
    flat = {case: [0.0] * len(v) for case, v in sweeps.items()}
    assert cases.paper_findings(0.0, flat) == 0


def test_amplitude_is_half_the_peak_to_peak_over_the_window():
    log = {"t": np.arange(5.0), "q1": np.radians([90.0, 0.0, 10.0, -20.0, 5.0])}
    assert cases.amplitude_deg(log, "q1", window=3.0) == pytest.approx(15.0)
