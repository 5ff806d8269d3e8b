"""The fidelity table's arithmetic (train.fidelity): tolerances, trends, pairing."""

from __future__ import annotations

import pytest

from train import fidelity, harness


def cases(scale: float = 1.0, shift: float = 0.0) -> dict:
    v = lambda x: scale * x + shift
    return {
        "nominal": {"mean_vx": v(-0.20)},
        "joint_limit_deg": {"20": v(-0.2), "30": v(-0.25), "45": v(-0.05), "60": v(0.05)},
        "wing_area_factor": {"1": v(-0.2), "2": v(-0.3), "4": v(-0.32)},
        "wave_frequency_rad_s": {"1.5": v(-0.1), "2.0": v(-0.2), "2.5": v(-0.25), "3.0": v(-0.1)},
        "wave_amplitude_m": {"0.15": v(-0.1), "0.20": v(-0.2), "0.25": v(-0.2), "0.30": v(-0.05)},
    }


def test_every_trend_holds_on_a_summary_that_has_them_and_fails_on_one_that_does_not():
    assert all(check(cases()) for check in fidelity.TRENDS.values())
    flipped = cases(scale=-1.0)
    failed = [name for name, check in fidelity.TRENDS.items() if not check(flipped)]
    assert "nominal goes countercurrent" in failed and "60° stops drift with the waves" in failed


def test_a_case_agrees_within_two_percent_or_three_millimetres_per_second():
    ref = cases()
    # 1 % off everywhere: within; 2 mm/s off: within (absolute floor); 5 % off: not.
    assert all(r["within"] for r in fidelity.compare_cases(ref, cases(1.01))["rows"])
    assert all(r["within"] for r in fidelity.compare_cases(ref, cases(1.0, 0.002))["rows"])
    rows = fidelity.compare_cases(ref, cases(1.05))["rows"]
    nominal = next(r for r in rows if r["case"] == "nominal")
    assert not nominal["within"] and nominal["difference"] == pytest.approx(-0.01)
    trends = fidelity.compare_cases(ref, cases(1.01))["trends"]
    assert all(t["reference"] and t["fast"] for t in trends.values())


def test_the_task_part_pairs_the_same_episodes_on_both_physics():
    out = fidelity.task_fidelity("WaveGliderWings-v2", 2, 4)
    assert set(out["policies"]) == {"tuned", "fixed 30°", "random"}
    for p in out["policies"].values():
        assert len(p["reference_per_episode"]) == len(p["fast_per_episode"]) == 2
        fresh = harness.paired(p["fast_per_episode"], p["reference_per_episode"])
        assert p["paired"] == fresh
        assert p["within"] == (abs(fresh["relative_gain"]) <= fidelity.REL_TOLERANCE)
