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
