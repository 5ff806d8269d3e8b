"""The rudder, the fin and the stabilised preset through the Python API."""

from __future__ import annotations

import math

import numpy as np
import pytest

import waveglider
from waveglider import InvalidInputError, Simulator


def test_the_stabilised_preset_has_a_rudder_and_the_others_none():
    assert waveglider.resolve_config("stabilised")["rudder"]["enabled"] is True
    for preset in ("default", "paper-literal"):
        resolved = waveglider.resolve_config(preset)
        assert resolved["rudder"]["enabled"] is False
        assert resolved["fin"]["enabled"] is False
    assert "stabilised" in waveglider.preset_names()


def test_a_positive_rudder_turns_to_starboard_and_is_logged():
    sim = Simulator("stabilised")
    sim.reset(velocity=(0.5, 0, 0, 0, 0, 0, 0, 0))
    log = sim.run(5.0, sample_every=0.1, thrust=1.0, rudder=math.radians(20))
    assert log["yaw"][-1] > log["yaw"][0] + 0.05
    assert log["rudder"][-1] == pytest.approx(math.radians(20))
    # Moving at 30°/s, the rudder reaches 20° after 2/3 s.
    assert log["rudder"][5] == pytest.approx(math.radians(15), abs=1e-9)
    assert np.all(log["rudder_energy"][1:] >= 0) and log["rudder_energy"][-1] > 0
    assert np.abs(log["rudder_force"]).max() > 0 and np.all(log["fin_force"] == 0)


def test_the_rudder_command_is_validated_and_absent_rudders_refuse_one():
    with pytest.raises(InvalidInputError, match="rudder"):
        Simulator("stabilised").step(1, rudder=math.radians(50))
    with pytest.raises(InvalidInputError, match="rudder"):
        Simulator().step(1, rudder=0.1)
    with pytest.raises(InvalidInputError, match="rudder"):
        Simulator("stabilised").step(1, rudder=float("nan"))


def test_the_heading_hold_steers_back_toward_the_target_within_the_limit():
    sim = Simulator("stabilised")
    sim.reset(rpy=(0.0, 0.0, math.pi))
    full = math.radians(waveglider.resolve_config("stabilised")["rudder"]["max_deg"])
    assert sim.heading_hold(math.pi - 0.5) == pytest.approx(-full)
    assert sim.heading_hold(-math.pi + 0.5) == pytest.approx(full)
    assert abs(sim.heading_hold(math.pi)) < 1e-12
    small = sim.heading_hold(math.pi - 0.01, kp=1.0, kd=0.0)
    assert small == pytest.approx(-0.01, abs=1e-9)


def test_state_round_trip_keeps_the_rudder_bitwise():
    sim = Simulator("stabilised")
    sim.step(300, rudder=0.2)
    saved = sim.state
    assert saved["rudder"] > 0 and saved["command_rudder"] == 0.2
    sim.step(500)
    after = sim.state
    other = Simulator("stabilised")
    other.set_state(saved)
    other.step(500)
    assert other.state == after
    # A state saved before the rudder existed still loads (its rudder at 0).
    old = {k: v for k, v in saved.items() if "rudder" not in k}
    other.set_state(old)
    assert other.state["rudder"] == 0.0


@pytest.mark.parametrize(
    ("config", "field"),
    [
        ({"rudder": {"chord_m": 0.0}}, "rudder.chord_m"),
        ({"rudder": {"max_deg": 90.0}}, "rudder.max_deg"),
        ({"rudder": {"rate_deg_s": float("nan")}}, "rudder.rate_deg_s"),
        ({"fin": {"span_m": -1.0}}, "fin.span_m"),
        ({"fin": {"position_m": [0.0, 0.0, 20.0]}}, r"fin.position_m\[2\]"),
        ({"joint": {"stop_transition_deg": float("nan")}}, "joint.stop_transition_deg"),
    ],
)
def test_bad_rudder_and_fin_fields_name_themselves(config, field):
    with pytest.raises(waveglider.ConfigError, match=field):
        Simulator(config)
