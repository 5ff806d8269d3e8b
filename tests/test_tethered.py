"""The tethered glider from Python: its parameter table, its errors, its physics' invariants
over short runs, and the case study's bookkeeping."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

import waveglider
from waveglider import tethered


def jonswap(hs: float, tp: float = 7.0, seed: int = 0) -> dict:
    return tethered.sea_config(hs, tp, seed)


def test_the_table_has_every_key_once_with_its_default_inside_its_range():
    rows = waveglider.TetheredSimulator.table()
    keys = [r["key"] for r in rows]
    assert len(keys) == len(set(keys)) > 40
    for r in rows:
        lo, hi = r["range"]
        assert lo <= r["default"] <= hi, r
        assert r["unit"] and r["source"] and r["symbol"], r
    sim = waveglider.TetheredSimulator()
    assert sim.params() == {r["key"]: r["default"] for r in rows}


def test_params_override_the_preset_and_sv3_differs_where_it_says():
    sim = waveglider.TetheredSimulator(params={"tether.length_m": 8.5})
    assert sim.params()["tether.length_m"] == 8.5
    sv3 = waveglider.TetheredSimulator(preset="sv3").params()
    assert sv3["tether.length_m"] == 8.0 and sv3["thruster.max_n"] > 0
    # The sub hangs an umbilical's length (and its stretch) below the float.
    depth = sim.sub_position()[2] - sim.float_position()[2]
    assert 8.5 < depth < 8.5 + 0.5


@pytest.mark.parametrize(
    ("kwargs", "words"),
    [
        ({"params": {"tether.length_m": 50.0}}, ["tether.length_m", "50"]),
        ({"params": {"no.such_key": 1.0}}, ["no.such_key", "tether.length_m"]),
        ({"preset": "sv9"}, ["sv9", "sv2, sv3"]),
        ({"dt": 0.2}, ["dt", "0.05"]),
        ({"params": {"sub.net_weight_n": 1400.0}}, ["sub.net_weight_n"]),
    ],
)
def test_bad_parameters_raise_a_config_error_naming_them(kwargs, words):
    with pytest.raises(waveglider.ConfigError) as info:
        waveglider.TetheredSimulator(**kwargs)
    for w in words:
        assert w in str(info.value), str(info.value)


@pytest.mark.parametrize(
    ("kwargs", "words"),
    [
        ({"limits": [0.3, 2.0]}, ["limits[1]", "2"]),
        ({"thrust": 5.0}, ["thrust", "[0, 0]"]),
        ({"rudder": math.nan}, ["rudder", "finite"]),
        ({"n": -1}, ["n"]),
    ],
)
def test_bad_commands_raise_an_invalid_input_error_naming_them(kwargs, words):
    sim = waveglider.TetheredSimulator()
    with pytest.raises(waveglider.InvalidInputError) as info:
        sim.step(**kwargs)
    for w in words:
        assert w in str(info.value), str(info.value)
    assert sim.time == 0.0


def test_a_bad_water_reading_raises_naming_the_argument_and_the_choices():
    with pytest.raises(waveglider.InvalidInputError) as info:
        waveglider.TetheredSimulator(water="grid")
    assert all(w in str(info.value) for w in ("water", "points", "local", "grid")), info.value
    stretched = jonswap(1.0)
    stretched["sea"]["stretching"] = "wheeler"
    with pytest.raises(waveglider.ConfigError, match="water"):
        waveglider.TetheredSimulator(sea=stretched, water="local")
    assert waveglider.TetheredSimulator(sea=stretched).water == "points"


def test_the_local_water_reads_the_same_sea_as_every_point():
    # Over 60 s of a 1.5 m sea both readings make way at about the same speed and the same
    # tension range; one run's speed moves by a few per cent either way (Rust tests the mean
    # over seeds to 2.5 %).
    out = {}
    for water in ("points", "local"):
        sim = waveglider.TetheredSimulator(sea=jonswap(1.5), water=water)
        assert sim.water == water
        sim.step(2000)
        start = sim.float_position()
        tensions = []
        for _ in range(400):
            sim.step(10)
            tensions.append(sim.tension())
        moved = sim.float_position() - start
        out[water] = (math.hypot(moved[0], moved[1]) / 40.0, min(tensions), max(tensions))
    (vp, lo_p, hi_p), (vl, lo_l, hi_l) = out["points"], out["local"]
    assert lo_p >= 0.0 and lo_l >= 0.0
    assert abs(vl - vp) < 0.15 * vp, out
    assert 0.5 < hi_l / hi_p < 2.0, out


def test_in_calm_water_at_rest_it_stays_where_it_is():
    calm = {"sea": {"amplitude_m": 0.0, "frequency_rad_s": 0.0}}
    sim = waveglider.TetheredSimulator(sea=calm)
    f0, s0 = sim.float_position(), sim.sub_position()
    sim.step(1000)
    np.testing.assert_allclose(sim.float_position(), f0, atol=1e-7)
    np.testing.assert_allclose(sim.sub_position(), s0, atol=1e-7)


def test_in_a_sea_the_tension_is_never_negative_and_goes_slack_and_taut():
    sim = waveglider.TetheredSimulator(sea=jonswap(2.0))
    tensions = []
    for _ in range(600):
        sim.step(5)
        tensions.append(sim.tension())
    t = np.asarray(tensions)
    assert t.min() >= 0.0
    # A 2 m sea jerks the sub: slack at times, several times its hanging weight at others.
    assert (t == 0.0).any()
    assert t.max() > 3 * sim.params()["sub.net_weight_n"]


def test_it_makes_way_and_more_in_a_higher_sea():
    study = tethered.TetheredStudy(duration_s=90.0, settle_s=30.0)
    slow = tethered.simulate(tethered.Run("hs_m", 0.5, 0.5, 7.0, 0, {}), study)
    fast = tethered.simulate(tethered.Run("hs_m", 1.5, 1.5, 7.0, 0, {}), study)
    assert 0.0 < slow["speed_m_s"] < fast["speed_m_s"]
    assert fast["tension_min_n"] >= 0.0


def test_the_study_has_every_sweep_and_the_band_is_judged_at_hs_one_to_two():
    study = tethered.TETHERED_STUDY
    todo = tethered.runs(study)
    sizes = (
        len(study.hs_m)
        + len(study.tp_s)
        + len(study.tether_m)
        + len(study.limit_deg)
        + len(study.spring_n_m_rad)
    )
    assert len(todo) == sizes * len(study.seeds)
    rows = [
        {
            "sweep": r.sweep,
            "value": r.value,
            "speed_m_s": 0.5 if r.sweep != "hs_m" or 1.0 <= r.value <= 2.0 else 0.05,
            "tension_min_n": 0.0,
            "tension_max_n": 1.0,
            "wing_max_deg": 1.0,
        }
        for r in todo
    ]
    summary = tethered.summarize(rows, study)
    assert summary["published_band"]["holds"]
    at = next(i for i, r in enumerate(todo) if r.sweep == "hs_m" and r.value == 2.0)
    rows[at]["speed_m_s"] = 10.0  # one draw far above the band lifts its mean above it
    assert not tethered.summarize(rows, study)["published_band"]["holds"]


def test_the_study_gives_the_same_bits_in_one_thread_or_two():
    study = tethered.TetheredStudy(
        hs_m=(1.0, 2.0),
        tp_s=(),
        tether_m=(),
        limit_deg=(),
        spring_n_m_rad=(),
        seeds=(0, 1),
        duration_s=20.0,
        settle_s=5.0,
    )
    one = tethered.run_study(study, workers=1)
    two = tethered.run_study(study, workers=2)
    assert one == two
    assert len(one) == 4


def test_the_cases_command_writes_the_tethered_table_figure_and_summary(tmp_path, monkeypatch):
    from waveglider import cli

    tiny = tethered.TetheredStudy(
        hs_m=(1.5,),
        tp_s=(7.0,),
        tether_m=(7.0,),
        limit_deg=(20.0,),
        spring_n_m_rad=(5.0,),
        seeds=(0,),
        duration_s=12.0,
        settle_s=4.0,
    )
    monkeypatch.setattr(tethered, "TETHERED_STUDY", tiny)
    out = tmp_path / "out"
    assert cli.main(["cases", "--case", "tethered", "--out", str(out), "--no-progress"]) == 0
    rows = (out / "tethered.csv").read_text().splitlines()
    assert len(rows) == 1 + 5
    summary = json.loads((out / "tethered.json").read_text())
    assert summary["meta"]["duration_s"] == 12.0
    assert (out / "tethered.png").stat().st_size > 10_000
