"""The tethered glider's ids from Python: their vehicle argument, their saved states, the
batch against single envs, and the course the autopilot holds."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest

import waveglider
from waveglider import ConfigError, InvalidInputError
from waveglider.vector import WaveGliderVectorEnv

TETHERED_IDS = [
    "WaveGliderTethered-v0",
    "WaveGliderTetheredWaypoint-v0",
    "WaveGliderTetheredStation-v0",
]


def test_every_tethered_id_is_registered_with_the_tethered_glider_s_actions():
    assert set(TETHERED_IDS) <= set(waveglider.registration.ENV_IDS)
    for env_id in TETHERED_IDS:
        spec = waveglider.spec(env_id)
        assert spec["default_vehicle"] == "sv3"
        names = [a["name"] for a in spec["actions"]]
        assert names[:3] == ["limit1", "limit2", "thrust"], env_id
        assert "fore wing pairs" in spec["actions"][0]["description"]
        # The stops reach the table's wing.limit_max_rad, the thrust thruster.max_n.
        sv3 = waveglider.TetheredSimulator(preset="sv3").params()
        assert spec["actions"][0]["high"] == pytest.approx(np.degrees(sv3["wing.limit_max_rad"]))
        assert spec["actions"][2]["high"] == sv3["thruster.max_n"]
        assert spec["defaults"]["significant_height_range_m"] == [0.5, 2.0]


def test_the_vehicle_argument_takes_a_preset_a_dict_and_names_a_bad_value():
    sv2 = gym.make("WaveGliderTethered-v0", vehicle="sv2").unwrapped
    # The SV2-like preset has no thruster: the thrust entry maps onto [0, 0].
    assert sv2.task_spec["actions"][2]["high"] == 0.0
    nested = gym.make("WaveGliderTethered-v0", vehicle={"tether": {"length_m": 6.0}}).unwrapped
    dotted = gym.make("WaveGliderTethered-v0", vehicle={"tether.length_m": 6.0}).unwrapped
    a, _ = nested.reset(seed=3)
    b, _ = dotted.reset(seed=3)
    assert np.array_equal(a, b)
    points = gym.make("WaveGliderTethered-v0", vehicle={"water": "points"}).unwrapped
    points.reset(seed=0)
    points.step(np.zeros(3, np.float32))
    with pytest.raises(ConfigError, match=r"tether\.length_m.*\[2, 12\]"):
        gym.make("WaveGliderTethered-v0", vehicle={"tether.length_m": 60.0})
    with pytest.raises(ConfigError, match="water"):
        gym.make("WaveGliderTethered-v0", vehicle={"water": "everywhere"})
    with pytest.raises(ConfigError, match="sv2, sv3"):
        gym.make("WaveGliderTethered-v0", vehicle="stabilised")
    with pytest.raises(InvalidInputError, match="vehicle"):
        gym.make("WaveGliderTethered-v0", vehicle=3.5)
    with pytest.raises(ConfigError, match="randomize"):
        gym.make("WaveGliderTethered-v0", randomize={"foil_lift": (0.9, 1.1)})


@pytest.mark.parametrize("env_id", TETHERED_IDS)
def test_a_saved_state_continues_bitwise_and_a_batch_equals_its_single_envs(env_id):
    env = gym.make(env_id, disable_env_checker=True).unwrapped
    rng = np.random.default_rng(0)
    actions = rng.uniform(-1, 1, (30, env.action_space.shape[0])).astype(np.float32)
    env.reset(seed=11)
    for a in actions[:10]:
        env.step(a)
    state = env.get_state()
    first = [env.step(a)[:2] for a in actions[10:]]
    env.reset(seed=5)
    env.set_state(state)
    again = [env.step(a)[:2] for a in actions[10:]]
    for (o1, r1), (o2, r2) in zip(first, again, strict=True):
        assert np.array_equal(o1, o2) and r1 == r2
    # Env i of a batch seeded s plays what a single env seeded s + i plays.
    batch = WaveGliderVectorEnv(3, env_id=env_id, num_threads=2)
    obs, _ = batch.reset(seed=20)
    singles = [gym.make(env_id, disable_env_checker=True).unwrapped for _ in range(3)]
    rows = [s.reset(seed=20 + i)[0] for i, s in enumerate(singles)]
    assert np.array_equal(obs, np.stack(rows))
    for a in actions[:8]:
        obs, rewards, *_ = batch.step(np.tile(a, (3, 1)))
        stepped = [s.step(a) for s in singles]
        assert np.array_equal(obs, np.stack([s[0] for s in stepped]))
        assert np.array_equal(rewards, [s[1] for s in stepped])
    batch.close()
    # The lane kernel (the batch above ran it): "auto" resolves as the paper vehicle's does,
    # and "scalar" steps one env after another, to the same bits.
    core = waveglider._core.Batch(2, env_id=env_id, kernel="auto")
    paper = waveglider._core.Batch(2, env_id="WaveGliderWings-v2", kernel="auto")
    assert core.kernel == "auto" and core.kernel_resolved == paper.kernel_resolved
    assert core.kernel_resolved.endswith(" x4")
    # Gliders reading the water at every point do not pack, and the batch says so.
    points = waveglider._core.Batch(2, env_id=env_id, kernel="auto", vehicle={"water": "points"})
    assert points.kernel_resolved == "scalar"
    scalar = WaveGliderVectorEnv(3, env_id=env_id, num_threads=1, kernel="scalar")
    obs_scalar, _ = scalar.reset(seed=20)
    assert np.array_equal(obs_scalar, np.stack(rows))
    for a in actions[:8]:
        obs_scalar, *_ = scalar.step(np.tile(a, (3, 1)))
    lanes = WaveGliderVectorEnv(3, env_id=env_id, num_threads=1, kernel="auto")
    lanes.reset(seed=20)
    for a in actions[:8]:
        obs_lanes, *_ = lanes.step(np.tile(a, (3, 1)))
    assert np.array_equal(obs_scalar, obs_lanes)
    scalar.close()
    lanes.close()


def test_the_autopilot_holds_the_sub_s_course_against_the_waves():
    # Steering by the sub's heading, the sub stays within 30° of the course (−x, 180°) over
    # most of an episode at H_s 1.5 m, and the glider makes way upwave.
    env = gym.make("WaveGliderTethered-v0", disable_env_checker=True).unwrapped
    env.reset(seed=0, options={"significant_height_m": 1.5, "current_speed_m_s": 0.0})
    headings, progress = [], 0.0
    for _ in range(480):
        _, _, terminated, _, info = env.step(np.array([0, 0, -1], np.float32))
        headings.append(env._core.snapshot()["sub_heading"])
        progress += info["progress_m"]
        assert not terminated
    off = np.abs(np.angle(np.exp(1j * (np.array(headings) - np.pi))))
    assert np.mean(off < np.radians(30)) > 0.8, np.degrees(off).round()
    assert 0.2 < progress / 120.0 < 0.8, progress
