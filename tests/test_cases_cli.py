"""Tests of the case-study runner (waveglider.cases) and the command line (waveglider.cli)."""

from __future__ import annotations

import csv
import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import waveglider
from waveglider import cases
from waveglider.cli import main

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"
SHORT_S = 3.0
SAMPLE_EVERY_S = 0.01
EXPECTED_KEYS = {
    "joint_limit_deg": ["20", "30", "45", "60"],
    "wing_area_factor": ["1", "2", "4"],
    "wave_frequency_rad_s": ["1.5", "2.0", "2.5", "3.0"],
    "wave_amplitude_m": ["0.15", "0.20", "0.25", "0.30"],
}


@pytest.fixture(scope="module")
def all_cases_dir(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """Every case, run for a few seconds through the command line."""
    out = tmp_path_factory.mktemp("cases-out")
    code = main(["cases", "--duration", str(SHORT_S), "--out", str(out), "--no-progress"])
    assert code == 0
    return out


def _synthetic_log(t: np.ndarray, x: np.ndarray) -> dict[str, np.ndarray]:
    return {"t": t, "x": x}


# --- mean_vx ------------------------------------------------------------------------------------


def test_mean_vx_of_a_constant_velocity_is_that_velocity():
    t = np.arange(0.0, 30.0 + 1e-9, 0.01)
    assert cases.mean_vx(_synthetic_log(t, 2.0 - 0.3 * t)) == pytest.approx(-0.3)


def test_mean_vx_uses_only_the_last_window():
    t = np.arange(0.0, 30.0 + 1e-9, 0.01)
    x = np.where(t < 10.0, 5.0 * t, 50.0 - 0.5 * (t - 10.0))  # fast start, then -0.5 m/s
    assert cases.mean_vx(_synthetic_log(t, x)) == pytest.approx(-0.5)
    assert cases.mean_vx(_synthetic_log(t, x), window=30.0) == pytest.approx(40.0 / 30.0)


def test_mean_vx_interpolates_a_window_start_between_samples():
    t = np.arange(0.0, 30.0 + 1e-9, 0.5)
    x = 0.1 * t**2  # velocity 0.2 t; mean over [t_end - 7.25, t_end] = 0.1 * (2 * 30 - 7.25)
    expected = (0.1 * 30.0**2 - 0.1 * 22.75**2) / 7.25
    assert cases.mean_vx(_synthetic_log(t, x), window=7.25) == pytest.approx(expected, rel=1e-3)


def test_mean_vx_uses_the_whole_run_when_shorter_than_the_window():
    t = np.linspace(1.0, 6.0, 501)
    assert cases.mean_vx(_synthetic_log(t, 0.25 * t)) == pytest.approx(0.25)


def test_mean_vx_rejects_a_log_without_duration():
    with pytest.raises(ValueError):
        cases.mean_vx(_synthetic_log(np.array([0.0]), np.array([1.0])))


# --- registry and config merging ----------------------------------------------------------------


@pytest.mark.parametrize("case", sorted(EXPECTED_KEYS))
def test_sweep_value_keys(case):
    assert list(cases.case_overrides(case)) == EXPECTED_KEYS[case]


def test_nominal_overrides_nothing():
    assert cases.case_overrides("nominal") == {"nominal": {}}


def test_unknown_case_is_rejected():
    with pytest.raises(ValueError, match="unknown case"):
        cases.case_overrides("hull_length")
    with pytest.raises(ValueError, match="unknown case"):
        cases.select_cases(["nominal", "hull_length"])


def test_select_cases_expands_all_in_registry_order():
    assert cases.select_cases(["all"]) == list(cases.CASE_NAMES)
    assert cases.select_cases(["wave_amplitude_m", "nominal"]) == ["nominal", "wave_amplitude_m"]


def test_deep_merge_keeps_sibling_keys_and_does_not_mutate():
    base = {"joint": {"friction_n_m_s_rad": 0.2}, "sea": {"amplitude_m": 0.3}}
    merged = cases.deep_merge(base, {"joint": {"limit_deg": 45.0}})
    assert merged == {
        "joint": {"friction_n_m_s_rad": 0.2, "limit_deg": 45.0},
        "sea": {"amplitude_m": 0.3},
    }
    assert base == {"joint": {"friction_n_m_s_rad": 0.2}, "sea": {"amplitude_m": 0.3}}


def test_sweep_keeps_the_users_other_overrides_in_the_same_section():
    base = {"preset": "paper-literal", "joint": {"friction_n_m_s_rad": 0.2}}
    for key, config in cases.case_configs("joint_limit_deg", base).items():
        joint = waveglider.resolve_config(config)["joint"]
        assert joint["limit_deg"] == pytest.approx(float(key))
        assert joint["friction_n_m_s_rad"] == pytest.approx(0.2)


def test_toml_base_config_is_merged_under_the_sweep(tmp_path):
    path = tmp_path / "base.toml"
    path.write_text("[sea]\nfrequency_rad_s = 2.0\namplitude_m = 0.1\n")
    configs = cases.case_configs("wave_amplitude_m", path)
    sea = waveglider.resolve_config(configs["0.30"])["sea"]
    assert sea["amplitude_m"] == pytest.approx(0.30)
    assert sea["frequency_rad_s"] == pytest.approx(2.0)


def test_preset_name_is_a_base_config():
    assert cases.load_base_config("paper-literal") == {"preset": "paper-literal"}
    assert cases.load_base_config(None) == {}


def test_run_case_applies_each_sweep_value():
    logs = cases.run_case("joint_limit_deg", duration=0.2)
    for key, log in logs.items():
        assert log["limit1"][0] == pytest.approx(math.radians(float(key)))


# --- the command line: outputs ------------------------------------------------------------------


def test_summary_has_exactly_the_paper_shape(all_cases_dir):
    summary = json.loads((all_cases_dir / "summary.json").read_text())
    assert list(summary) == [*cases.CASE_NAMES, "meta"]
    assert set(summary["nominal"]) == {"mean_vx", "distance_m"}
    for case, keys in EXPECTED_KEYS.items():
        assert list(summary[case]) == keys
        assert all(math.isfinite(v) for v in summary[case].values())
    study = cases.SEA_STATE_STUDY
    sea_state = summary["sea_state"]
    assert list(sea_state["hs_m"]) == [f"{v:.2f}" for v in study.heights_m]
    assert list(sea_state["tp_s"]) == [f"{v:.1f}" for v in study.periods_s]
    for entry in [*sea_state["hs_m"].values(), *sea_state["tp_s"].values()]:
        low, high = entry["ci95"]
        assert low <= entry["mean_vx"] <= high and entry["n"] == len(study.seeds)
        assert entry["mean_vx"] == pytest.approx(np.mean(list(entry["seeds"].values())))
    assert summary["meta"]["duration_s"] == SHORT_S
    assert summary["meta"]["version"] == waveglider.__version__


def test_summary_matches_the_csv_logs(all_cases_dir):
    summary = json.loads((all_cases_dir / "summary.json").read_text())
    data = np.genfromtxt(all_cases_dir / "csv" / "nominal.csv", delimiter=",", names=True)
    assert summary["nominal"]["distance_m"] == pytest.approx(data["x"][-1] - data["x"][0])
    assert summary["nominal"]["mean_vx"] == pytest.approx(
        (data["x"][-1] - data["x"][0]) / (data["t"][-1] - data["t"][0]), rel=1e-6
    )


def test_sweeps_change_the_outcome(all_cases_dir):
    summary = json.loads((all_cases_dir / "summary.json").read_text())
    assert len(set(summary["wing_area_factor"].values())) == 3


def test_csv_per_run_with_log_columns_and_rows(all_cases_dir):
    names = {"nominal"} | {f"{case}_{key}" for case, keys in EXPECTED_KEYS.items() for key in keys}
    names |= {f"sea_state_{key}" for key in cases.SEA_STATE_STUDY.runs()}
    assert {p.stem for p in (all_cases_dir / "csv").glob("*.csv")} == names
    expected_columns = list(waveglider.Simulator().run(SAMPLE_EVERY_S))
    with open(all_cases_dir / "csv" / "wave_frequency_rad_s_1.5.csv", newline="") as file:
        rows = list(csv.reader(file))
    assert rows[0] == expected_columns
    assert len(rows) - 1 == round(SHORT_S / SAMPLE_EVERY_S) + 1
    assert float(rows[-1][0]) == pytest.approx(SHORT_S)


def test_figures_are_valid_pngs(all_cases_dir):
    for case in cases.CASE_NAMES:
        data = (all_cases_dir / f"{case}.png").read_bytes()
        assert data.startswith(PNG_MAGIC)
        assert len(data) > 10_000


def test_only_requested_cases_are_written(tmp_path, capsys):
    argv = ["cases", "--case", "wing_area_factor", "--duration", "1", "--out", str(tmp_path)]
    assert main([*argv, "--no-progress", "--preset", "paper-literal"]) == 0
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert list(summary) == ["wing_area_factor", "meta"]
    assert summary["meta"]["config"] == "preset paper-literal"
    assert not (tmp_path / "nominal.png").exists()
    printed = capsys.readouterr().out
    assert "wing_area_factor" in printed and "mean_vx" in printed and str(tmp_path) in printed


# --- the command line: errors -------------------------------------------------------------------


@pytest.mark.parametrize(
    "argv",
    [
        ["cases", "--case", "hull_length"],
        ["cases", "--duration", "-3"],
        ["cases", "--duration", "zero"],
        ["cases", "--dt", "0"],
        ["cases", "--preset", "nope"],
        [],
    ],
)
def test_bad_arguments_exit_with_code_2(argv, capsys):
    with pytest.raises(SystemExit) as exit_info:
        main(argv)
    assert exit_info.value.code == 2
    assert "error" in capsys.readouterr().err


def test_config_error_exits_with_code_2_before_writing(tmp_path, capsys):
    config = tmp_path / "bad.toml"
    config.write_text("[joint]\nbogus_field = 1\n")
    out = tmp_path / "out"
    assert main(["cases", "--config", str(config), "--out", str(out), "--no-progress"]) == 2
    assert "joint.bogus_field" in capsys.readouterr().err
    assert not out.exists()


def test_missing_config_file_exits_with_code_2(tmp_path, capsys):
    missing = tmp_path / "missing.toml"
    assert main(["cases", "--config", str(missing), "--out", str(tmp_path / "out")]) == 2
    assert "missing.toml" in capsys.readouterr().err


def test_version_through_python_m():
    result = subprocess.run(
        [sys.executable, "-m", "waveglider", "--version"],
        capture_output=True,
        text=True,
        check=False,
        timeout=60,
    )
    assert result.returncode == 0
    assert result.stdout.strip() == f"waveglider {waveglider.__version__}"


def test_output_paths_are_checked_before_any_work(tmp_path, capsys):
    not_a_dir = tmp_path / "file"
    not_a_dir.write_text("")
    assert main(["cases", "--out", str(not_a_dir), "--no-progress"]) == 2
    assert "not a directory" in capsys.readouterr().err
    assert main(["cases", "--out", str(not_a_dir / "below"), "--no-progress"]) == 2
    assert "not a directory" in capsys.readouterr().err
    assert main(["bench", "--json", str(tmp_path / "missing" / "b.json")]) == 2
    assert "does not exist" in capsys.readouterr().err
    assert main(["bench", "--json", str(tmp_path)]) == 2
    assert "is a directory" in capsys.readouterr().err


def test_a_run_beyond_the_documented_length_is_refused(tmp_path, capsys):
    from waveglider.cli import MAX_STEPS_PER_RUN

    out = tmp_path / "out"
    duration = str(2 * MAX_STEPS_PER_RUN * waveglider.DEFAULT_DT)
    assert main(["cases", "--duration", duration, "--out", str(out), "--no-progress"]) == 2
    assert "at most 1e+08" in capsys.readouterr().err
    assert not out.exists()


def test_a_second_run_into_the_same_folder_does_not_mix_old_and_new_files(tmp_path):
    out = tmp_path / "out"
    args = ["cases", "--duration", "0.5", "--out", str(out), "--no-progress"]
    assert main([*args, "--case", "wing_area_factor"]) == 0
    keep = out / "notes.txt"
    keep.write_text("mine")
    assert main([*args, "--case", "nominal"]) == 0
    assert sorted(p.name for p in (out / "csv").iterdir()) == ["nominal.csv"]
    assert not (out / "wing_area_factor.png").exists()
    assert (out / "nominal.png").exists() and keep.read_text() == "mine"
    assert set(json.loads((out / "summary.json").read_text())) == {"meta", "nominal"}
