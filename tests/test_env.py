"""WaveGliderEnv: Gymnasium and SB3 checkers, seeding, rewards, episode end, bad input."""

from __future__ import annotations

import math
import pickle
import warnings

import gymnasium as gym
import numpy as np
import pytest

import waveglider
from waveglider import ConfigError, InvalidInputError, ResetNeededError, Simulator
from waveglider.env import OBSERVATION_NAMES, WaveGliderEnv, stop_angle_action

ENV_IDS = list(waveglider.registration.ENV_IDS)


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_gymnasium_checker_passes_without_warnings(env_id):
    from gymnasium.utils.env_checker import check_env

    for render_mode in (None, "rgb_array"):
        env = gym.make(env_id, render_mode=render_mode)
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            check_env(env.unwrapped, skip_render_check=render_mode is None)


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_sb3_checker_passes_without_warnings(env_id):
    pytest.importorskip("stable_baselines3")
    from stable_baselines3.common.env_checker import check_env

    # Made before the warnings filter: Gymnasium's note that a v0 id has a newer version is
    # about the id, not the env.
    env = gym.make(env_id)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        check_env(env, warn=True)


def test_spaces_match_the_docs():
    env = gym.make("WaveGlider-v0")
    assert env.action_space.shape == (3,) and env.action_space.dtype == np.float32
    assert env.observation_space.shape == (len(OBSERVATION_NAMES),) == (22,)
    assert np.all(np.isfinite(env.observation_space.low))
    assert np.all(np.isfinite(env.observation_space.high))
    assert env.observation_space.high[OBSERVATION_NAMES.index("thrust")] == 2.0
    assert gym.make("WaveGliderWings-v0").action_space.shape == (2,)
    assert env.spec.max_episode_steps == 240


def test_same_seed_same_trajectory_and_reset_info_reports_the_sea():
    def rollout(seed):
        env = gym.make("WaveGlider-v0")
        obs, info = env.reset(seed=seed)
        trace = [obs]
        env.action_space.seed(seed)
        for _ in range(5):
            obs, reward, *_ = env.step(env.action_space.sample())
            trace.append(obs)
            trace.append(np.array([reward]))
        return np.concatenate(trace).tobytes(), info

    a, info = rollout(4)
    assert a == rollout(4)[0]
    assert a != rollout(5)[0]
    assert 0.15 <= info["amplitude_m"] <= 0.30
    assert 1.5 <= info["frequency_rad_s"] <= 3.0
    assert info["wavenumber_rad_m"] == pytest.approx(info["frequency_rad_s"] ** 2 / 9.81)


def test_reset_options_fix_the_sea():
    env = WaveGliderEnv()
    obs, info = env.reset(seed=0, options={"amplitude": 0.2, "frequency": 2.0, "phase": 0.5})
    assert (info["amplitude_m"], info["frequency_rad_s"], info["phase_rad"]) == (0.2, 2.0, 0.5)
    assert obs[OBSERVATION_NAMES.index("amplitude")] == np.float32(0.2)
    with pytest.raises(InvalidInputError, match="amplitude"):
        env.reset(options={"amplitude": 2.0})
    with pytest.raises(InvalidInputError, match="unknown reset option"):
        env.reset(options={"amplitud": 0.2})


def test_reward_terms_add_up_and_progress_is_the_simulators_displacement():
    # No start noise: the env's glider is the simulator's at the env's 2 ms physics step,
    # stepped 125 times per env step.
    env = WaveGliderEnv(start_noise_z_m=0, start_noise_yaw_deg=0, start_noise_joint_deg=0)
    _, info = env.reset(seed=0, options={"amplitude": 0.25, "frequency": 2.5, "phase": 0.3})
    sim = Simulator(
        {
            "sea": {
                "amplitude_m": 0.25,
                "frequency_rad_s": 2.5,
                "phase_rad": 0.3,
                "wavenumber_rad_m": "dispersion",
            }
        },
        dt=0.002,
    )
    action = np.array([stop_angle_action(30.0), stop_angle_action(25.0), 0.0], np.float32)
    # The limits exactly as the env maps its float32 action: L = (a + 1)/2 · 70°.
    limits = tuple((float(a) + 1.0) * 0.5 * math.radians(70.0) for a in action[:2])
    for _ in range(12):
        x0 = sim.state["position"][0]
        _, reward, _, _, info = env.step(action)
        sim.step(125, thrust=1.0, limits=limits)
        assert info["progress_m"] == -(sim.state["position"][0] - x0)  # bitwise
        assert info["reward_progress"] + info["reward_energy"] == pytest.approx(reward, abs=1e-15)
        assert info["reward_energy"] == pytest.approx(-0.06 * info["energy_j"])
        assert info["energy_j"] > 0


def test_episode_truncates_and_then_needs_a_reset():
    env = WaveGliderEnv(max_episode_steps=3)
    env.reset(seed=1)
    flags = [env.step(env.action_space.sample())[2:4] for _ in range(3)]
    assert flags == [(False, False), (False, False), (False, True)]
    with pytest.raises(ResetNeededError):
        env.step(env.action_space.sample())


@pytest.mark.parametrize(
    ("kwargs", "reason"),
    [
        ({"max_depth_m": 0.1}, "sank"),
        ({"capsize_angle_deg": 1.0}, "capsized"),
    ],
)
def test_termination_reasons_and_never_a_nan_observation(kwargs, reason):
    env = WaveGliderEnv(**kwargs)
    env.reset(seed=2, options={"amplitude": 0.3, "frequency": 2.5})
    for _ in range(240):
        obs, reward, terminated, truncated, info = env.step(np.ones(3, np.float32))
        assert np.all(np.isfinite(obs)) and math.isfinite(reward)
        assert env.observation_space.contains(obs)
        if terminated:
            break
    assert terminated and not truncated
    assert info["termination"] == reason


def test_a_physics_step_beyond_the_stability_bound_is_refused_with_the_bound():
    with pytest.raises(ConfigError, match=r"physics_dt.*3\.535e-3\] s.*stiffest mode.*got 0\.05"):
        WaveGliderEnv(physics_dt=0.05)


def test_leaving_the_envelope_ends_the_episode_as_diverged_with_bounded_terms():
    # A hull heavier than its water, started just above the envelope's depth and sinking.
    env = WaveGliderEnv(vehicle={"hull": {"reserve_buoyancy_kg": -20.0}}, max_depth_m=1000.0)
    env.reset(seed=2)
    state = env.get_state()
    state["sim"]["position"] = (0.0, 0.0, 1999.95)
    state["sim"]["twist"] = [0.0, 0.0, 2.0, 0.0, 0.0, 0.0]
    env.set_state(state)
    obs, reward, terminated, truncated, info = env.step(np.ones(3, np.float32))
    assert terminated and not truncated and info["termination"] == "diverged"
    assert env.observation_space.contains(obs)
    depth = env.get_state()["sim"]["position"][2]
    assert 1999.95 < depth <= waveglider.ENVELOPE["max_depth_m"]
    # One step of 0.25 s inside the envelope: at most 2 × 10 m/s × 0.25 s of progress.
    assert abs(info["progress_m"]) <= 2 * waveglider.ENVELOPE["max_speed_m_s"] * 0.25
    assert 0.0 <= info["energy_j"] < 1e3
    assert reward == pytest.approx(info["reward_progress"] + info["reward_energy"])


def test_out_of_range_actions_are_clipped():
    def final_obs(action):
        env = WaveGliderEnv()
        env.reset(seed=3)
        for _ in range(3):
            obs = env.step(np.asarray(action, np.float32))[0]
        return obs.tobytes()

    assert final_obs([5.0, -3.0, 2.0]) == final_obs([1.0, -1.0, 1.0])


def test_bad_actions_name_the_shape_the_dtype_or_the_index():
    env = WaveGliderEnv()
    with pytest.raises(ResetNeededError):
        env.step(np.zeros(3, np.float32))
    env.reset(seed=0)
    with pytest.raises(InvalidInputError, match=r"shape \(3,\), got \(2,\)"):
        env.step(np.zeros(2, np.float32))
    with pytest.raises(InvalidInputError, match=r"got \(1, 3\)"):
        env.step(np.zeros((1, 3), np.float32))
    with pytest.raises(InvalidInputError, match="dtype"):
        env.step(np.array(["a", "b", "c"]))
    with pytest.raises(InvalidInputError, match=r"action\[1\] must be finite"):
        env.step(np.array([0.0, np.nan, 0.0], np.float32))
    with pytest.raises(InvalidInputError, match=r"action\[2\]"):
        env.step(np.array([0.0, 0.0, np.inf]))
    assert issubclass(InvalidInputError, ValueError)
    env.step([0.0, 0.0, 0.0])  # lists and float64 are accepted
    env.close()
    with pytest.raises(ResetNeededError, match="closed"):
        env.step(np.zeros(3, np.float32))
    with pytest.raises(ResetNeededError, match="closed"):
        env.reset()


@pytest.mark.parametrize(
    ("kwargs", "field"),
    [
        ({"energy_weight": -1.0}, "energy_weight"),
        ({"control_dt": 0.2505}, "control_dt"),
        ({"amplitude_range_m": (0.1, 1.5)}, r"amplitude_range_m\[1\]"),
        ({"frequency_range_rad_s": (0.1, 2.0)}, r"frequency_range_rad_s\[0\]"),
        ({"vehicle": {"wing": {"chord_m": 0.0}}}, r"wing\.chord_m"),
        ({"vehicle": "no-such-preset"}, "no-such-preset"),
    ],
)
def test_config_errors_are_typed_and_name_the_field(kwargs, field):
    with pytest.raises(ConfigError, match=field):
        WaveGliderEnv(**kwargs)


def test_bad_constructor_types_are_invalid_input():
    with pytest.raises(InvalidInputError, match="max_episode_steps"):
        WaveGliderEnv(max_episode_steps=0)
    with pytest.raises(InvalidInputError, match="render_mode"):
        WaveGliderEnv(render_mode="video")
    with pytest.raises(InvalidInputError, match="seed"):
        WaveGliderEnv().reset(seed=-1)


def test_rgb_array_frames_and_record_video(tmp_path):
    env = gym.make("WaveGlider-v0", render_mode="rgb_array", max_episode_steps=6)
    env.reset(seed=0)
    first = env.render()
    env.step(env.action_space.sample())
    env.step(env.action_space.sample())
    second = env.render()
    assert first.shape == (480, 640, 3) and first.dtype == np.uint8
    assert np.any(first != second)
    pytest.importorskip("moviepy")
    from gymnasium.wrappers import RecordVideo

    video = RecordVideo(
        gym.make("WaveGlider-v0", render_mode="rgb_array", max_episode_steps=6),
        str(tmp_path / "videos"),
        episode_trigger=lambda _: True,
        disable_logger=True,
    )
    video.reset(seed=0)
    done = False
    while not done:
        *_, terminated, truncated, _ = video.step(video.action_space.sample())
        done = terminated or truncated
    video.close()
    files = list((tmp_path / "videos").glob("*.mp4"))
    assert files and files[0].stat().st_size > 1000


def test_unseeded_envs_differ():
    a = WaveGliderEnv().reset()[1]
    b = WaveGliderEnv().reset()[1]
    assert a["phase_rad"] != b["phase_rad"]
    assert waveglider.WaveGliderEnv is WaveGliderEnv


@pytest.mark.parametrize("numeric_info", [False, True])
def test_step_info_numbers_the_termination_and_numeric_info_drops_the_name(numeric_info):
    env = gym.make("WaveGlider-v0", capsize_angle_deg=1.0, numeric_info=numeric_info)
    names = env.unwrapped.task_spec["termination_names"]
    env.reset(seed=2, options={"amplitude": 0.3, "frequency": 2.5})
    for _ in range(240):
        *_, terminated, _, info = env.step(np.ones(3, np.float32))
        assert type(info["termination_code"]) is np.uint8
        if terminated:
            break
    assert terminated and names[info["termination_code"]] == "capsized"
    # The keys of before stay, in their order; the code comes last.
    old = ["progress_m", "energy_j", "elapsed_steps", "reward_progress", "reward_energy"]
    if numeric_info:
        assert list(info) == [*old, "termination_code"]
        assert all(isinstance(v, int | float | np.number) for v in info.values())
    else:
        assert list(info) == [*old, "termination", "termination_code"]
        assert info["termination"] == "capsized"
    assert pickle.loads(pickle.dumps(env.unwrapped)).numeric_info is numeric_info
    with pytest.raises(InvalidInputError, match="numeric_info must be True or False"):
        WaveGliderEnv(numeric_info=1)
