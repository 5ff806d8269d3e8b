"""Paired comparisons of policies on the same held-out episodes (train.harness.paired)."""

from __future__ import annotations

import json
import math
from pathlib import Path

import pytest

from train import harness

RESULTS = Path(__file__).resolve().parents[1] / "train" / "results"


def test_the_paired_interval_is_the_hand_computed_student_t_interval():
    a = [1.0, 2.0, 3.0, 4.0]
    b = [0.5, 2.5, 2.0, 3.0]
    # d = (0.5, -0.5, 1, 1): mean 0.5, s = sqrt(((0)² + (-1)² + 0.5² + 0.5²) / 3) = sqrt(0.5);
    # t(0.975, 3) = 3.182446305 (tables), half = t s / sqrt(4).
    half = 3.182446305284263 * math.sqrt(0.5) / 2.0
    out = harness.paired(a, b)
    assert out["n"] == 4
    assert out["mean_difference"] == pytest.approx(0.5, rel=1e-15)
    assert out["ci95"] == pytest.approx([0.5 - half, 0.5 + half], rel=1e-9)
    assert out["relative_gain"] == pytest.approx(0.5 / 2.0, rel=1e-15)
    assert out["relative_ci95"] == pytest.approx([(0.5 - half) / 2.0, (0.5 + half) / 2.0])
    assert out["significant"] is False
    # Lower is better: the difference is b − a, so a smaller a is a positive gain.
    low = harness.paired(b, a, lower_is_better=True)
    assert low["mean_difference"] == pytest.approx(0.5)
    assert low["relative_gain"] == pytest.approx(0.5 / 2.5)


def test_pairing_resolves_what_the_policies_intervals_side_by_side_cannot():
    # Episodes differ a lot (the sea), the policies by a steady 5 %: unpaired intervals
    # overlap, the paired one lies above zero.
    seas = [0.1, 0.3, 0.2, 0.5, 0.15, 0.4, 0.25, 0.35]
    a = [1.05 * s + 0.001 * (i % 3) for i, s in enumerate(seas)]
    out = harness.paired(a, seas)
    assert out["significant"] and out["ci95"][0] > 0
    _, ca = harness.mean_ci95(a)
    _, cb = harness.mean_ci95(seas)
    assert ca[0] < cb[1]


def test_paired_refuses_unequal_or_single_episodes():
    with pytest.raises(ValueError, match="equal-length"):
        harness.paired([1.0, 2.0], [1.0])
    with pytest.raises(ValueError, match="at least 2"):
        harness.paired([1.0], [1.0])


def test_the_committed_summarys_paired_entries_are_its_own_per_episode_metrics():
    summary = json.loads((RESULTS / "summary.json").read_text())
    checked = 0
    for env_id, env in summary["envs"].items():
        ps = env["policies"]
        if "metric_per_episode" not in ps[env["best_learned"]]:
            continue
        pair = env["paired"]
        assert (pair["learned"], pair["classical"]) == (env["best_learned"], env["best_classical"])
        fresh = harness.paired(
            ps[pair["learned"]]["metric_per_episode"],
            ps[pair["classical"]]["metric_per_episode"],
            env["lower_is_better"],
        )
        assert {k: pair[k] for k in fresh} == fresh, env_id
        assert pair["relative_gain"] == pytest.approx(env["learned_gain"], rel=1e-9, abs=1e-12)
        checked += 1
    assert checked >= 4
