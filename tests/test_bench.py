"""The throughput script's measurements are real numbers (tiny sizes; speed is not asserted)."""

from __future__ import annotations

import pytest

from waveglider import bench
from waveglider.cli import main


def test_measurements_are_positive_rates():
    assert bench.physics_steps_per_s(500, 1) > 0
    assert bench.single_env_steps_per_s(3, 1) > 0
    assert bench.vector_env_steps_per_s(4, 2, 2, 1) > 0
    assert bench.vector_env_steps_per_s(4, 2, 2, 1, copy=False) > 0
    assert bench.vector_env_steps_per_s(5, 1, 2, 1, kernel="scalar") > 0
    for kernel in ("scalar", "auto"):
        assert bench.physics_us_per_step(kernel, 4, 2, 1) > 0
    assert bench.env_physics_dt() == 0.002
    assert 0.0 <= bench.python_share(4, 1, 2, 1) < 1.0
    pytest.importorskip("stable_baselines3")
    assert bench.sb3_steps_per_s(4, 1, 2, 1) > 0


def test_bench_command_is_wired(monkeypatch):
    seen = {}
    monkeypatch.setattr(bench, "main", lambda argv: seen.setdefault("argv", argv))
    assert main(["bench", "--quick", "--ppo"]) == 0
    assert seen["argv"] == ["--quick", "--ppo"]


def test_the_per_id_bench_derives_its_columns_from_the_ids_own_steps():
    from waveglider import _core

    out = bench.env_bench(["WaveGliderWings-v1"], [4], [1], ["scalar", "auto"], 2, 1)
    entry = out["WaveGliderWings-v1"]
    spec = _core.spec("WaveGliderWings-v1")
    substeps = round(spec["control_dt"] / spec["physics_dt"])
    assert entry["physics_steps_per_env_step"] == substeps
    assert set(entry["runs"]) == {"n4_t1_scalar", "n4_t1_auto"}
    for row in entry["runs"].values():
        per_core = row["env_steps_per_s_per_core"]
        assert per_core > 0 and per_core == row["env_steps_per_s"] / row["threads"]
        assert row["physics_steps_per_s_per_core"] == pytest.approx(per_core * substeps)
        assert row["real_time_factor_per_core"] == pytest.approx(per_core * spec["control_dt"])
    gain = entry["lane_gain"]["n4_t1"]
    runs = entry["runs"]
    assert gain == runs["n4_t1_auto"]["env_steps_per_s"] / runs["n4_t1_scalar"]["env_steps_per_s"]


def test_the_per_id_bench_command_passes_its_arguments_and_refuses_bad_ones(monkeypatch, capsys):
    seen = {}
    monkeypatch.setattr(bench, "main", lambda argv: seen.setdefault("argv", argv))
    argv = ["bench", "--env", "WaveGliderWings-v1", "--num-envs", "16", "64", "--threads", "1"]
    assert main([*argv, "--kernel", "auto", "--steps", "5", "--json", "x.json"]) == 0
    assert seen["argv"] == [
        "--json",
        "x.json",
        "--env",
        "WaveGliderWings-v1",
        "--num-envs",
        "16",
        "64",
        "--threads",
        "1",
        "--kernel",
        "auto",
        "--steps",
        "5",
    ]
    assert main(["bench", "--env", "NoSuch-v9"]) == 2
    assert "--env: expected one of" in capsys.readouterr().err
    assert main(["bench", "--num-envs", "8"]) == 2
    assert "need --env" in capsys.readouterr().err
    assert main(["bench", "--env", "all", "--threads", "0"]) == 2
    assert "--threads: expected positive integers, got [0]" in capsys.readouterr().err
