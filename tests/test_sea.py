"""waveglider.Sea and the simulator's sea: the regular wave's formula, spectral statistics,
broadcasting, the current, seeds, pickling and bad input."""

from __future__ import annotations

import math
import pickle

import numpy as np
import pytest

import waveglider
from waveglider import ConfigError, Sea, Simulator

JONSWAP = {"sea": {"kind": "jonswap", "significant_height_m": 0.7, "peak_period_s": 2.8}}


def test_the_default_sea_is_the_papers_regular_wave():
    sea = Sea()
    x, t = np.linspace(-5, 5, 11), 1.7
    expected = -0.25 * np.cos(0.6 * x - 2.5 * t)
    np.testing.assert_allclose(sea.elevation(x, 0.0, t), expected, atol=1e-15)
    v = sea.velocity(0.0, 0.0, 0.5, 0.0)
    speed = 0.25 * 2.5 * math.exp(-0.6 * 0.5)
    np.testing.assert_allclose(v, [speed, 0.0, 0.0], atol=1e-15)
    assert sea.kind == "regular" and all(len(c) == 0 for c in sea.components.values())


def test_arguments_broadcast_and_scalars_give_floats():
    sea = Sea(JONSWAP)
    assert isinstance(sea.elevation(1.0, 2.0, 3.0), float)
    grid_x, grid_y = np.meshgrid(np.linspace(0, 4, 5), np.linspace(-1, 1, 3))
    assert sea.elevation(grid_x, grid_y, 0.5).shape == (3, 5)
    assert sea.velocity(grid_x, grid_y, 0.2, 0.5).shape == (3, 5, 3)
    one = sea.elevation(grid_x[1, 2], grid_y[1, 2], 0.5)
    assert sea.elevation(grid_x, grid_y, 0.5)[1, 2] == one


def test_a_spectral_record_has_the_significant_height():
    sea = Sea({"sea": {**JONSWAP["sea"], "seed": 3}})
    t = np.arange(0.0, 3600.0, 0.25)
    eta = -sea.elevation(0.0, 0.0, t)
    assert 4 * eta.std() == pytest.approx(0.7, rel=0.03)
    assert sea.significant_height == pytest.approx(0.7, rel=1e-12)
    c = sea.components
    assert set(c) == {"frequency", "wavenumber", "direction", "amplitude", "phase"}
    assert len(c["frequency"]) == 32
    np.testing.assert_allclose(c["wavenumber"], c["frequency"] ** 2 / 9.81, rtol=1e-15)


def test_the_current_is_in_every_velocity():
    still = Sea(JONSWAP)
    flowing = Sea({**JONSWAP, "current": {"speed_m_s": 0.5, "direction_deg": 90.0}})
    dv = flowing.velocity(1.0, 2.0, 0.3, 4.0) - still.velocity(1.0, 2.0, 0.3, 4.0)
    np.testing.assert_allclose(dv, [0.0, 0.5, 0.0], atol=1e-12)
    assert flowing.current == pytest.approx((0.0, 0.5, 0.0), abs=1e-15)


def test_same_seed_same_sea_other_seed_other_sea_and_pickling():
    a = Sea({"sea": {**JONSWAP["sea"], "seed": 5, "spreading_s": 4.0}})
    b = Sea({"sea": {**JONSWAP["sea"], "seed": 5, "spreading_s": 4.0}})
    c = Sea({"sea": {**JONSWAP["sea"], "seed": 6, "spreading_s": 4.0}})
    t = np.linspace(0, 60, 200)
    assert np.array_equal(a.elevation(1.0, 1.0, t), b.elevation(1.0, 1.0, t))
    assert not np.array_equal(a.elevation(1.0, 1.0, t), c.elevation(1.0, 1.0, t))
    restored = pickle.loads(pickle.dumps(a))
    assert np.array_equal(restored.elevation(1.0, 1.0, t), a.elevation(1.0, 1.0, t))
    assert "jonswap" in repr(a)


def test_the_simulator_sails_in_the_sea_it_reports():
    config = {**JONSWAP, "current": {"speed_m_s": 0.2, "direction_deg": 45.0}}
    sim = Simulator(config)
    log = sim.run(2.0, sample_every=0.5)
    sea = sim.sea
    assert isinstance(sea, Sea)
    expected = sea.elevation(log["x"], log["y"], log["t"])
    np.testing.assert_allclose(log["wave_height"], expected, atol=1e-12)
    np.testing.assert_allclose(log["current_x"], 0.2 * math.cos(math.radians(45)), rtol=1e-12)
    np.testing.assert_allclose(log["current_y"], 0.2 * math.sin(math.radians(45)), rtol=1e-12)
    resolved = sim.config
    assert resolved["sea"]["kind"] == "jonswap" and resolved["current"]["speed_m_s"] == 0.2
    assert Sea(resolved).config == sea.config


def test_resolve_config_lists_the_sea_and_current_keys():
    resolved = waveglider.resolve_config()
    for key in (
        "kind",
        "significant_height_m",
        "peak_period_s",
        "gamma",
        "components",
        "spreading_s",
        "direction_deg",
        "seed",
    ):
        assert key in resolved["sea"], key
    assert resolved["sea"]["spreading_s"] == "none"
    assert resolved["current"] == {"speed_m_s": 0.0, "direction_deg": 0.0}


@pytest.mark.parametrize(
    ("config", "field"),
    [
        ({"sea": {"kind": "jonswap", "significant_height_m": 3.5}}, "sea.significant_height_m"),
        ({"sea": {"kind": "jonswap", "peak_period_s": 20.0}}, "sea.peak_period_s"),
        ({"sea": {"kind": "jonswap", "gamma": float("nan")}}, "sea.gamma"),
        ({"sea": {"components": 0}}, "sea.components"),
        ({"sea": {"spreading_s": 0.5}}, "sea.spreading_s"),
        ({"sea": {"direction_deg": float("inf")}}, "sea.direction_deg"),
        ({"current": {"speed_m_s": 2.0}}, "current.speed_m_s"),
        ({"current": {"speed_m_s": float("nan")}}, "current.speed_m_s"),
        ({"current": {"heading": 1.0}}, "current.heading"),
        ({"sea": {"kind": "choppy"}}, "sea.kind"),
    ],
)
def test_bad_sea_config_is_a_config_error_naming_the_field(config, field):
    with pytest.raises(ConfigError, match=field.replace(".", r"\.")):
        Sea(config)
    with pytest.raises(ConfigError, match=field.replace(".", r"\.")):
        Simulator(config)


def test_steep_seas_are_refused_with_the_bound():
    with pytest.raises(ConfigError, match="breaking limit"):
        Sea({"sea": {"kind": "jonswap", "significant_height_m": 1.0, "peak_period_s": 2.0}})
