"""API contracts of waveglider.Simulator and waveglider.hydrostatics."""

from __future__ import annotations

import math

import numpy as np
import pytest

import waveglider
from waveglider import ConfigError, InvalidInputError, Simulator

REQUIRED_KEYS = [
    "t",
    "x",
    "y",
    "z",
    "roll",
    "pitch",
    "yaw",
    "vx",
    "vy",
    "vz",
    "u",
    "v",
    "w",
    "p",
    "q",
    "r",
    "q1",
    "q2",
    "dq1",
    "dq2",
    "lift1",
    "lift2",
    "drag1",
    "drag2",
    "aoa1",
    "aoa2",
    "submerged_fraction",
    "wave_height",
]


def test_run_returns_every_documented_column_sampled_as_asked():
    log = Simulator().run(1.0, sample_every=0.05)
    for key in REQUIRED_KEYS:
        assert key in log, key
        assert log[key].dtype == np.float64
        assert log[key].shape == (21,), key
    np.testing.assert_allclose(np.diff(log["t"]), 0.05, atol=1e-9)
    assert log["t"][0] == 0.0
    assert np.all((log["submerged_fraction"] >= 0) & (log["submerged_fraction"] <= 1))


def test_initial_state_is_the_papers():
    sim = Simulator()
    s = sim.state
    assert s["position"] == pytest.approx((0.0, 0.0, 0.05))
    assert sim.rpy == pytest.approx((0.0, 0.0, math.pi))
    assert s["joints"] == [0.0, 0.0]


def test_nominal_goes_countercurrent():
    log = Simulator().run(30.0, sample_every=0.1)
    window = log["t"] >= 10.0
    mean_vx = (log["x"][-1] - log["x"][window][0]) / 20.0
    assert -0.20 <= mean_vx <= -0.05
    assert np.max(np.abs(log["roll"])) < 1e-9
    np.testing.assert_allclose(log["yaw"], math.pi, atol=1e-9)


def test_set_state_then_step_is_bitwise_reproducible():
    sim = Simulator()
    sim.step(1500, thrust=0.7, limits=(0.3, 0.5))
    saved = sim.state
    sim.step(700, thrust=0.7, limits=(0.3, 0.5))
    first = sim.state
    other = Simulator()
    other.set_state(saved)
    other.step(700, thrust=0.7, limits=(0.3, 0.5))
    assert other.state == first


def test_same_inputs_give_bitwise_identical_runs():
    a = Simulator().run(3.0, thrust=1.0)
    b = Simulator().run(3.0, thrust=1.0)
    for key in a:
        assert a[key].tobytes() == b[key].tobytes(), key


def test_limits_command_moves_the_stops_at_the_configured_rate():
    sim = Simulator()
    log = sim.run(1.0, sample_every=0.1, limits=(math.radians(50), math.radians(20)))
    rate = math.radians(sim.config["joint"]["limit_rate_deg_s"])
    expected = np.minimum(math.radians(20) + rate * log["t"], math.radians(50))
    np.testing.assert_allclose(log["limit1"], expected, atol=1e-9)
    np.testing.assert_allclose(log["limit2"], math.radians(20))


def test_thrust_lags_its_command_and_costs_energy():
    sim = Simulator()
    log = sim.run(2.0, sample_every=0.5, thrust=2.0)
    tau = sim.config["propeller"]["time_constant_s"]
    np.testing.assert_allclose(log["thrust"], 2.0 * (1 - np.exp(-log["t"] / tau)), rtol=1e-6)
    assert log["propeller_energy"][-1] > 0
    assert np.all(np.diff(log["propeller_energy"]) > 0)


def test_mass_matrix_is_symmetric_positive_definite():
    sim = Simulator()
    sim.step(2000)
    m = sim.mass_matrix()
    assert m.shape == (8, 8)
    np.testing.assert_allclose(m, m.T, atol=1e-12)
    assert np.linalg.eigvalsh(m).min() > 0


def test_algorithm1_reference_path_matches_the_fast_path():
    fast = Simulator()
    reference = Simulator()
    reference.dynamics = "algorithm1"
    assert reference.dynamics == "algorithm1"
    fast.step(300)
    reference.step(300)
    np.testing.assert_allclose(fast.state["twist"], reference.state["twist"], rtol=1e-9, atol=1e-12)


def test_fig5_pose_hydrostatics():
    volume, centre = waveglider.hydrostatics(
        (3.0, 3.0, 0.15), (0.0, math.radians(20), math.radians(-30)), -0.1, "paper-literal"
    )
    dry = 4 / 3 * math.pi * 1.1 * 0.08 * 0.08
    assert volume / dry == pytest.approx(0.9195, abs=5e-5)
    assert len(centre) == 3


def test_config_overrides_presets_and_toml(tmp_path):
    sim = Simulator({"joint": {"limit_deg": 30}, "wing": {"area_factor": 2}})
    assert sim.config["joint"]["limit_deg"] == 30.0
    assert sim.config["wing"]["area_factor"] == 2.0
    literal = Simulator("paper-literal")
    assert literal.config["hull"]["inertia_kg_m2"] == [0.08, 7.3, 7.3]
    path = tmp_path / "glider.toml"
    path.write_text('preset = "paper-literal"\n[sea]\namplitude_m = 0.2\n')
    from_file = Simulator(path)
    assert from_file.config["sea"]["amplitude_m"] == 0.2
    assert from_file.config["hull"]["inertia_kg_m2"] == [0.08, 7.3, 7.3]
    assert Simulator(str(path)).config == from_file.config


@pytest.mark.parametrize(
    ("config", "field"),
    [
        ({"wing": {"mass_kg": -1.0}}, "wing.mass_kg"),
        ({"wing": {"chord_m": 0.0}}, "wing.chord_m"),
        ({"sea": {"amplitude_m": float("nan")}}, "sea.amplitude_m"),
        ({"wing": {"chrod_m": 0.2}}, "wing.chrod_m"),
        ({"joint": {"limit_deg": "twenty"}}, "joint.limit_deg"),
        ({"hull": {"reserve_buoyancy_kg": 40.0}}, "hull.reserve_buoyancy_kg"),
        ({"nonsense": 1}, "nonsense"),
    ],
)
def test_bad_config_is_a_typed_error_naming_the_field(config, field):
    with pytest.raises(ConfigError, match=field.replace(".", r"\.").replace("[", r"\[")):
        Simulator(config)
    assert issubclass(ConfigError, ValueError)
    assert issubclass(ConfigError, waveglider.WaveGliderError)


def test_unknown_preset_and_missing_file_are_config_errors(tmp_path):
    with pytest.raises(ConfigError, match="preset"):
        Simulator("no-such-preset")
    with pytest.raises(ConfigError, match="cannot read"):
        Simulator(tmp_path / "missing.toml")
    with pytest.raises(ConfigError, match="dt"):
        Simulator(dt=0.0)


def test_bad_inputs_name_the_argument():
    sim = Simulator()
    with pytest.raises(InvalidInputError, match=r"position\[0\]"):
        sim.reset(position=(float("nan"), 0.0, 0.0))
    with pytest.raises(InvalidInputError, match=r"limits\[1\]"):
        sim.step(limits=(0.1, 3.0))
    with pytest.raises(InvalidInputError, match="thrust"):
        sim.step(thrust=-1.0)
    with pytest.raises(InvalidInputError, match="duration"):
        sim.run(-1.0)
    with pytest.raises(InvalidInputError, match="missing key `twist`"):
        sim.set_state({k: v for k, v in sim.state.items() if k != "twist"})
    assert issubclass(InvalidInputError, ValueError)
