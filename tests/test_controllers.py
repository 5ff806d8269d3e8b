"""The v0 heading hold of waveglider.controllers (tuned by train/controllers.py): readable
actions, a single Gymnasium observation as well as a batch, and the harness's numbers equal
to the controller's own scripted rollout through a single env."""

from __future__ import annotations

import math

import gymnasium as gym
import numpy as np
import pytest

import waveglider  # noqa: F401  (registers the ids)
from train.controllers import training_sea_states
from train.harness import EPISODE_SEED, held_out_sea_states, run
from waveglider.controllers import INDEX, heading_hold, heading_hold_policy
from waveglider.controllers import HeadingHoldGains as Gains


def observation(heading: float, rate: float = 0.0, phase: float = 0.0) -> np.ndarray:
    obs = np.zeros((1, 22), np.float32)
    obs[0, INDEX["sin_heading"]], obs[0, INDEX["cos_heading"]] = (
        math.sin(heading),
        math.cos(heading),
    )
    obs[0, INDEX["r"]] = rate
    obs[0, INDEX["sin_wave_phase"]], obs[0, INDEX["cos_wave_phase"]] = (
        math.sin(phase),
        math.cos(phase),
    )
    return obs


def limits_deg(action: np.ndarray) -> np.ndarray:
    return (action[0, :2] + 1.0) / 2.0 * 70.0


def test_heading_into_the_waves_gives_equal_stops_and_an_error_unequal_ones():
    g = Gains(base_deg=20.0, kp_deg_per_rad=30.0, kd_deg_per_rad_s=10.0)
    np.testing.assert_allclose(
        limits_deg(heading_hold(observation(math.pi), g, False)), 20, atol=1e-4
    )
    l1, l2 = limits_deg(heading_hold(observation(math.pi + 0.2), g, False))
    assert l1 == pytest.approx(26.0, abs=1e-3) and l2 == pytest.approx(14.0, abs=1e-3)
    # The schedule raises the base limit at its phase.
    s = Gains(base_deg=20.0, schedule_deg=5.0, schedule_phase_rad=1.0)
    np.testing.assert_allclose(
        limits_deg(heading_hold(observation(math.pi, phase=1.0), s, False)), 25, atol=1e-3
    )
    # Thrust falls with the surge speed and stays within [0, 2] N.
    p = Gains(thrust_n=1.5, thrust_per_speed_n_s_m=2.0)
    obs = observation(math.pi)
    obs[0, INDEX["u"]] = 0.5
    thrust = (heading_hold(obs, p, True)[0, 2] + 1.0) / 2.0 * 2.0
    assert thrust == pytest.approx(0.5, abs=1e-6)


def test_the_training_seas_are_not_the_held_out_seas():
    assert not {tuple(s.values()) for s in training_sea_states()} & {
        tuple(s.values()) for s in held_out_sea_states()
    }


def test_the_harness_equals_the_controllers_own_rollout():
    g = Gains(base_deg=21.0, kp_deg_per_rad=60.0, kd_deg_per_rad_s=40.0, schedule_deg=3.0)
    sea = held_out_sea_states()[2]
    steps = 40
    (stats,) = run(
        lambda o: heading_hold(o, g, False),
        "WaveGliderWings-v0",
        1,
        seas=[sea],
        max_episode_steps=steps,
    )
    env = gym.make("WaveGliderWings-v0", max_episode_steps=steps)
    obs, _ = env.reset(
        seed=EPISODE_SEED,
        options={"amplitude": sea["amplitude_m"], "frequency": sea["frequency_rad_s"]},
    )
    progress = 0.0
    for _ in range(steps):
        obs, _, terminated, truncated, info = env.step(heading_hold(obs[None, :], g, False)[0])
        progress += info["progress_m"]
        if terminated or truncated:
            break
    assert stats.progress_m == progress


def test_the_policy_takes_one_gymnasium_observation_or_a_batch():
    g = Gains(base_deg=21.0, kp_deg_per_rad=60.0, thrust_n=1.0)
    policy = heading_hold_policy(g, True)
    batch = np.concatenate([observation(math.pi + 0.3), observation(math.pi - 0.1)])
    actions = policy(batch)
    assert actions.shape == (2, 3)
    one = policy(batch[1])
    assert one.shape == (3,)
    np.testing.assert_array_equal(one, actions[1])
    env = gym.make("WaveGlider-v0", max_episode_steps=2)
    obs, _ = env.reset(seed=0)
    assert env.action_space.contains(policy(obs))
