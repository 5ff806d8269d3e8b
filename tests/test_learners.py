"""The two learners beside plain PPO, end to end (train → save → load → play), on tiny
budgets: RecurrentPPO as ``ppo_lstm`` (its LSTM state kept per env from each reset, played
the same by the harness and ``waveglider replay``) and PPO's asymmetric actor-critic
(``--privileged``: the critic reads the privileged channel, the actor provably does not)."""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np
import pytest
import yaml

pytest.importorskip("stable_baselines3")
pytest.importorskip("sb3_contrib")

import gymnasium as gym

import waveglider
from train import harness
from train.config import HYPERPARAMETERS, TrainConfig, load, zoo_entry
from train.train import main as train_main
from train.train import train
from waveglider import replay
from waveglider.cli import main as cli_main
from waveglider.policy import load_policy, normalize_observation, read_run

FAST = "WaveGliderWings-v2"
TINY = {"n_steps": 64, "batch_size": 128, "n_epochs": 1}


@pytest.fixture(autouse=True)
def one_torch_thread():
    # As the evaluation runs: the actions do not depend on how torch splits a product.
    import torch

    threads = torch.get_num_threads()
    torch.set_num_threads(1)
    yield
    torch.set_num_threads(threads)


@pytest.fixture(scope="module")
def lstm_run(tmp_path_factory) -> Path:
    """A ppo_lstm run on the residual of the tuned controller with a motion history, trained
    through the command line (512 steps)."""
    out = tmp_path_factory.mktemp("lstm")
    config = out / "run.yaml"
    config.write_text(
        yaml.safe_dump({"env_kwargs": {"motion_history": 2}, "hyperparameters": TINY})
    )
    train_main(
        [
            *("--algo", "ppo_lstm", "--env", FAST, "--residual", "0.3"),
            *("--timesteps", "512", "--num-envs", "4", "--config", str(config)),
            *("--eval-freq", "256", "--checkpoint-freq", "0", "--out", str(out), "--no-progress"),
        ]
    )
    return out / "ppo_lstm_wings_v2_residual"


@pytest.fixture(scope="module")
def privileged_run(tmp_path_factory) -> Path:
    """An asymmetric actor-critic on the residual of the tuned controller, with episodes of
    16 steps so that training crosses autoresets (256 steps)."""
    config = TrainConfig(
        env_id=FAST,
        privileged=True,
        residual=0.3,
        env_kwargs={"max_episode_steps": 16},
        timesteps=256,
        num_envs=4,
        eval_freq=0,
        checkpoint_freq=0,
        out=str(tmp_path_factory.mktemp("privileged")),
        progress=False,
        hyperparameters={"n_steps": 32, "batch_size": 64, "n_epochs": 1},
    )
    assert config.run_name == "ppo_wings_v2_residual_privileged"
    return train(config)


def env_kwargs(run_dir: Path) -> dict:
    """The env arguments a run plays with (its run.json's, the entry's included)."""
    return read_run(run_dir).env_kwargs


# -- ppo_lstm ------------------------------------------------------------------------------


def test_a_ppo_lstm_run_records_what_it_is(lstm_run):
    run = json.loads((lstm_run / "run.json").read_text())
    assert run["algorithm"] == "ppo_lstm" and run["env_id"] == FAST
    assert run["env_kwargs"] == {"motion_history": 2}
    assert run["residual"] == 0.3 and run["residual_base_gains"]
    assert run["privileged"] is False and run["num_envs"] == 4
    assert run["hyperparameters"]["policy_kwargs"]["lstm_hidden_size"] == 64
    assert (lstm_run / "evaluations.npz").exists()
    from sb3_contrib import RecurrentPPO

    model = RecurrentPPO.load(lstm_run / "model.zip", device="cpu")
    assert type(model.policy).__name__ == "RecurrentActorCriticPolicy"
    assert model.policy.lstm_critic is not None  # enable_critic_lstm


def test_two_loads_of_a_ppo_lstm_run_play_bitwise_the_same(lstm_run):
    episodes = 3
    first = harness.run(load_policy(lstm_run), FAST, episodes, record=True, motion_history=2)
    again = harness.run(load_policy(lstm_run), FAST, episodes, record=True, motion_history=2)
    assert all(len(e.actions) == 240 for e in first)
    for a, b in zip(first, again, strict=True):
        assert np.array_equal(np.array(a.actions), np.array(b.actions))
        assert a.reward == b.reward


def test_the_lstm_state_carries_from_step_to_step(lstm_run):
    # A policy that started afresh at every step (zero LSTM state, episode_start true) plays
    # the first step as the loaded policy does and the later ones differently.
    (episode,) = harness.run(load_policy(lstm_run), FAST, 1, record=True, motion_history=2)
    fresh = [load_policy(lstm_run)(obs[None, :])[0] for obs in episode.observations[:8]]
    assert np.array_equal(fresh[0], episode.actions[0])
    assert any(
        not np.array_equal(f, a) for f, a in zip(fresh[1:], episode.actions[1:8], strict=True)
    )
    # Without the residual controller: the model's own outputs, with and without its state.
    from sb3_contrib import RecurrentPPO

    model = RecurrentPPO.load(lstm_run / "model.zip", device="cpu")
    obs = np.stack(episode.observations[:8])[:, None, :]
    state, kept, reset = None, [], []
    for t, o in enumerate(obs):
        start = np.array([t == 0])
        a, state = model.predict(o, state=state, episode_start=start, deterministic=True)
        kept.append(a)
        reset.append(model.predict(o, episode_start=np.array([True]), deterministic=True)[0])
    assert np.array_equal(kept[0], reset[0])
    assert not np.array_equal(np.array(kept[1:]), np.array(reset[1:]))


def test_a_stateful_policy_refuses_another_batch(lstm_run):
    size = sensed_space(motion_history=2).shape[0]
    policy = load_policy(lstm_run)
    policy(np.zeros((2, size), np.float32))
    with pytest.raises(waveglider.InvalidInputError, match="load a new policy"):
        policy(np.zeros((3, size), np.float32))


def test_replay_plays_the_harness_actions_of_a_ppo_lstm_run(lstm_run, tmp_path, capsys):
    seed = harness.EPISODE_SEED + 3
    (episode,) = harness.run(
        load_policy(lstm_run), FAST, 1, seed=seed, record=True, motion_history=2
    )
    result = replay.rollout(policy=lstm_run, seed=seed, frames=False)
    assert result["env_id"] == FAST and result["steps"] == 240
    assert np.array_equal(result["actions"], np.array(episode.actions))
    assert result["reward"] == pytest.approx(episode.reward, rel=1e-12, abs=1e-12)
    # Each replay starts its own LSTM state at the reset: a second one plays the same.
    again = replay.rollout(policy=lstm_run, seed=seed, frames=False)
    assert np.array_equal(again["actions"], result["actions"])
    out = tmp_path / "lstm.mp4"
    code = cli_main(
        ["replay", "--policy", str(lstm_run), "--seed", str(seed), "--no-video", "--out", str(out)]
    )
    assert code == 0
    assert f"return {episode.reward:.3f}" in capsys.readouterr().out
    assert replay.map_path(out).stat().st_size > 0


def test_rl_zoo_reads_the_ppo_lstm_file_as_it_is(tmp_path):
    pytest.importorskip("rl_zoo3")
    from rl_zoo3 import ALGOS
    from rl_zoo3.exp_manager import ExperimentManager
    from sb3_contrib import RecurrentPPO
    from stable_baselines3.common.env_util import make_vec_env

    path = HYPERPARAMETERS / "ppo_lstm.yml"
    ids = [k for k in yaml.safe_load(path.read_text()) if not k.startswith(".")]
    assert ids == ["WaveGliderWings-v2"]  # the id with a committed RecurrentPPO run
    assert ALGOS["ppo_lstm"] is RecurrentPPO
    for env_id in ids:
        manager = ExperimentManager(
            argparse.Namespace(), "ppo_lstm", env_id, str(tmp_path), config=str(path), verbose=0
        )
        hyperparams, _ = manager.read_hyperparameters()
        kwargs, *_ = manager._preprocess_hyperparams(dict(hyperparams))
        assert (
            manager.normalize is True and manager.normalize_kwargs["gamma"] == hyperparams["gamma"]
        )
        assert (manager.n_envs, manager.n_timesteps) == (64, 1_000_000)
        assert manager.env_kwargs == {"motion_history": 1}
        assert kwargs["policy"] == "MlpLstmPolicy"
        venv = make_vec_env(lambda: gym.make(env_id), n_envs=1)  # noqa: B023
        model = ALGOS["ppo_lstm"](env=venv, device="cpu", **kwargs)
        assert type(model.policy).__name__ == "RecurrentActorCriticPolicy"
        venv.close()


def test_the_command_line_takes_the_entrys_batch():
    assert load(["--algo", "ppo_lstm", "--env", FAST]).num_envs == 64
    assert load(["--algo", "ppo_lstm", "--env", FAST, "--num-envs", "4"]).num_envs == 4
    assert (
        load(["--env", "WaveGliderWings-v1"]).num_envs
        == zoo_entry("ppo", "WaveGliderWings-v1")["n_envs"]
    )
    assert load(["--algo", "ppo_lstm", "--env", FAST]).run_name == "ppo_lstm_wings_v2"


# -- the asymmetric actor-critic --------------------------------------------------------------


def sensed_space(env_id: str = FAST, **kwargs) -> gym.spaces.Box:
    from waveglider.sb3 import WaveGliderVecEnv

    venv = WaveGliderVecEnv(1, env_id=env_id, **kwargs)
    space = venv.observation_space
    venv.close()
    return space


def test_the_privileged_wrapper_pairs_each_observation_with_its_own_state():
    # Against single envs playing the same episodes: the privileged vector of every step,
    # the ended episode's last one beside the terminal observation, and after the batch's
    # autoreset the new episode's first, which the step itself does not report.
    from waveglider.asymmetric import PrivilegedVecEnv
    from waveglider.sb3 import WaveGliderVecEnv

    n, steps, seed = 3, 3, 7
    venv = PrivilegedVecEnv(
        WaveGliderVecEnv(n, env_id=FAST, seed=seed, privileged_info=True, max_episode_steps=steps)
    )
    keys = venv.keys
    assert keys[0] == "privileged_elevation_m" and all(k.startswith("privileged_") for k in keys)
    assert venv.observation_space["privileged"].shape == (len(keys),)
    action = np.full((n, 2), 0.3, np.float32)
    played = [venv.reset()]
    for _ in range(steps + 1):
        played.append(venv.step(action))
    for i in range(n):
        env = gym.make(FAST, privileged_info=True, max_episode_steps=steps)
        obs, info = env.reset(seed=seed + i)

        def vector(info):
            return np.array([info[k] for k in keys], dtype=np.float32)

        assert np.array_equal(played[0]["observation"][i], obs)
        assert np.array_equal(played[0]["privileged"][i], vector(info))
        for t in range(steps):
            obs, _, _, truncated, info = env.step(action[i])
            got, _, dones, infos = played[t + 1]
            if t < steps - 1:
                assert np.array_equal(got["observation"][i], obs)
                assert np.array_equal(got["privileged"][i], vector(info))
            else:
                assert truncated and dones[i]
                terminal = infos[i]["terminal_observation"]
                assert np.array_equal(terminal["observation"], obs)
                assert np.array_equal(terminal["privileged"], vector(info))
                last = vector(info)
        obs, info = env.reset()  # the next episode of the env's stream, as the batch's
        got = played[steps][0]
        assert np.array_equal(got["observation"][i], obs)
        assert np.array_equal(got["privileged"][i], vector(info))
        assert not np.array_equal(got["privileged"][i], last)
        obs, _, _, _, info = env.step(action[i])
        assert np.array_equal(played[steps + 1][0]["privileged"][i], vector(info))
        env.close()
    venv.close()


def test_the_privileged_wrapper_needs_the_channel():
    from waveglider.asymmetric import PrivilegedVecEnv
    from waveglider.sb3 import WaveGliderVecEnv

    with pytest.raises(waveglider.InvalidInputError, match="privileged_info=True"):
        PrivilegedVecEnv(WaveGliderVecEnv(1, env_id=FAST))


def test_a_privileged_run_records_what_it_is(privileged_run):
    run = json.loads((privileged_run / "run.json").read_text())
    assert run["algorithm"] == "ppo" and run["privileged"] is True and run["residual"] == 0.3
    # The env the policy plays: without the channel, which only training reads.
    assert (
        run["env_kwargs"]["max_episode_steps"] == 16 and "privileged_info" not in run["env_kwargs"]
    )
    import pickle

    with (privileged_run / "vecnormalize.pkl").open("rb") as f:
        norm = pickle.load(f)
    assert sorted(norm.obs_rms) == ["observation", "privileged"]  # both keys normalised
    assert all(rms.count > 1 for rms in norm.obs_rms.values())


def test_the_actor_never_reads_the_privileged_channel(privileged_run):
    from stable_baselines3 import PPO

    from waveglider.asymmetric import AsymmetricActorCriticPolicy, SensedExtractor

    model = PPO.load(privileged_run / "model.zip", device="cpu")
    policy = model.policy
    assert isinstance(policy, AsymmetricActorCriticPolicy) and not policy.share_features_extractor
    sensed = sensed_space(**env_kwargs(privileged_run))
    count = model.observation_space["privileged"].shape[0]
    assert policy.actor_observation_space == sensed
    assert isinstance(policy.pi_features_extractor, SensedExtractor)
    assert policy.mlp_extractor.policy_net[0].in_features == sensed.shape[0]
    assert policy.mlp_extractor.value_net[0].in_features == sensed.shape[0] + count
    # The held-out observations, normalised as the run does, with privileged values drawn
    # at random: the actions are bitwise those of zeros, the values are not.
    (episode,) = harness.run(
        load_policy(privileged_run), FAST, 1, record=True, **env_kwargs(privileged_run)
    )
    with (privileged_run / "vecnormalize.pkl").open("rb") as f:
        import pickle

        norm = pickle.load(f)
    raw = np.stack(episode.observations)
    rng = np.random.default_rng(0)
    values = []
    for scale in (0.0, 1.0, 100.0):
        privileged = (scale * rng.normal(size=(len(raw), count))).astype(np.float32)
        obs = normalize_observation(norm, {"observation": raw, "privileged": privileged})
        actions, _ = model.predict(obs, deterministic=True)
        if scale == 0.0:
            reference = actions
        assert np.array_equal(actions, reference)
        tensor, _ = policy.obs_to_tensor(obs)
        values.append(policy.predict_values(tensor).detach().numpy())
    assert not np.array_equal(values[0], values[1]) and not np.array_equal(values[1], values[2])


def test_a_privileged_run_plays_on_the_sensed_observation(privileged_run):
    # The harness and the replay pass only the sensed observation; two loads agree, and the
    # replay plays the harness's actions.
    first = harness.run(
        load_policy(privileged_run), FAST, 2, record=True, **env_kwargs(privileged_run)
    )
    again = harness.run(
        load_policy(privileged_run), FAST, 2, record=True, **env_kwargs(privileged_run)
    )
    for a, b in zip(first, again, strict=True):
        assert len(a.actions) == 16 and np.array_equal(np.array(a.actions), np.array(b.actions))
    (one,) = harness.run(
        load_policy(privileged_run), FAST, 1, seed=5, record=True, **env_kwargs(privileged_run)
    )
    result = replay.rollout(policy=privileged_run, seed=5, frames=False)
    assert np.array_equal(result["actions"], np.array(one.actions))


# -- bad input -------------------------------------------------------------------------------


def test_privileged_on_an_id_without_the_channel_is_a_named_error():
    with pytest.raises(SystemExit, match="--privileged") as caught:
        load(["--env", "WaveGliderWings-v0", "--privileged"])
    assert "'WaveGliderWings-v0' has no privileged channel" in str(caught.value)
    assert "WaveGliderWings-v2" in str(caught.value)  # the ids that have one
    with pytest.raises(ValueError, match="--privileged: 'WaveGliderWings-v0'"):
        train(TrainConfig(env_id="WaveGliderWings-v0", privileged=True, progress=False))
    with pytest.raises(SystemExit, match="--privileged needs --env"):
        load(["--privileged"])
    with pytest.raises(SystemExit, match="--algo ppo_lstm has none"):
        load(["--algo", "ppo_lstm", "--env", FAST, "--privileged"])
    with pytest.raises(ValueError, match="privileged_info=False"):
        train(TrainConfig(env_id=FAST, privileged=True, env_kwargs={"privileged_info": False}))


def test_an_unknown_algorithm_is_a_named_error(tmp_path, lstm_run):
    with pytest.raises(ValueError, match="--algo must be one of ppo, sac, ppo_lstm"):
        train(TrainConfig(algo="a2c", env_id=FAST))
    run = tmp_path / "run"
    run.mkdir()
    (run / "model.zip").write_bytes((lstm_run / "model.zip").read_bytes())
    (run / "run.json").write_text(json.dumps({"env_id": FAST, "algorithm": "a2c"}))
    with pytest.raises(waveglider.InvalidInputError, match="algorithm 'a2c' is not an SB3 run"):
        load_policy(run)


def test_a_residual_run_on_the_wave_aware_law_needs_a_motion_history():
    from train.config import TrainConfig, check

    with pytest.raises(ValueError, match="motion_history >= 1, got 0"):
        check(
            TrainConfig(
                env_id="WaveGliderWings-v2", residual=0.25, env_kwargs={"motion_history": 0}
            )
        )
    check(TrainConfig(env_id="WaveGliderWings-v2", residual=0.25))  # the entry's history
    with pytest.raises(ValueError, match="--curve-freq"):
        check(TrainConfig(curve_freq=1000))  # a v0 run named by --propeller: no tuning set
