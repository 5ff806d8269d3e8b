"""The training scripts and the evaluation harness."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

import waveglider

pytest.importorskip("stable_baselines3")

from train import harness
from train.config import TrainConfig, check, load
from train.harness import (
    constant_policy,
    held_out_sea_states,
    limit_action,
    mean_ci95,
    run,
    sea_summary,
    thrust_action,
)
from train.train import train


def test_short_training_saves_reloads_and_evaluates_deterministically(tmp_path):
    config = TrainConfig(
        timesteps=2048,
        num_envs=4,
        eval_freq=1024,
        checkpoint_freq=1024,
        out=str(tmp_path),
        progress=False,
        hyperparameters={"n_steps": 128, "batch_size": 128, "n_epochs": 2},
    )
    run_dir = train(config)
    for name in ("model.zip", "vecnormalize.pkl", "config.yaml", "evaluations.npz"):
        assert (run_dir / name).exists(), name
    assert list((run_dir / "checkpoints").glob("*.zip"))
    policy = harness.load_policy(run_dir)
    seas = held_out_sea_states(2)
    wings = "WaveGliderWings-v0"
    first = sea_summary(run(policy, wings, 1, seas=seas, max_episode_steps=20))
    again = sea_summary(
        run(harness.load_policy(run_dir), wings, 1, seas=seas, max_episode_steps=20)
    )
    assert first == again


def test_short_training_on_an_irregular_sea_id_with_frame_stacking(tmp_path):
    # A new id, frames stacked: run.json records what the model is; the reloaded policy
    # plays the same held-out episodes twice with the same result, and stacks like SB3.
    config = TrainConfig(
        env_id="WaveGliderStation-v0",
        env_kwargs={"max_episode_steps": 16},
        frame_stack=3,
        timesteps=512,
        num_envs=4,
        eval_freq=0,
        checkpoint_freq=0,
        out=str(tmp_path),
        progress=False,
        hyperparameters={"n_steps": 64, "batch_size": 128, "n_epochs": 1},
    )
    assert config.run_name == "ppo_station_v0_stack3"
    run_dir = train(config)
    run = json.loads((run_dir / "run.json").read_text())
    assert run["env_id"] == "WaveGliderStation-v0" and run["frame_stack"] == 3
    assert run["timesteps"] == 512 and run["seed"] == 0 and run["algorithm"] == "ppo"
    assert run["hyperparameters"]["gamma"] == 0.99  # the id's entry in train/hyperparams
    first = harness.run(harness.load_policy(run_dir), config.env_id, 2, max_episode_steps=16)
    again = harness.run(harness.load_policy(run_dir), config.env_id, 2, max_episode_steps=16)
    assert [e.reward for e in first] == [e.reward for e in again]
    # The harness's stack equals SB3's VecFrameStack + VecNormalize on the same env.
    import pickle

    from stable_baselines3 import PPO
    from stable_baselines3.common.vec_env import VecFrameStack

    from waveglider.sb3 import WaveGliderVecEnv

    model = PPO.load(run_dir / "model.zip", device="cpu")
    with open(run_dir / "vecnormalize.pkl", "rb") as f:
        norm = pickle.load(f)
    venv = VecFrameStack(
        WaveGliderVecEnv(2, env_id=config.env_id, max_episode_steps=16, seed=900_000), 3
    )
    obs = venv.reset()
    total = np.zeros(2)
    for _ in range(16):
        x = np.clip((obs - norm.obs_rms.mean) / np.sqrt(norm.obs_rms.var + norm.epsilon), -10, 10)
        action, _ = model.predict(x.astype(np.float32), deterministic=True)
        obs, reward, _, _ = venv.step(action)
        total += reward
    np.testing.assert_allclose(total, [e.reward for e in first], rtol=1e-6)


def test_a_linear_schedule_falls_to_zero_and_run_json_keeps_its_string(tmp_path):
    # `learning_rate: lin_x`, as the RL Zoo writes it: x at the start, falling linearly; the
    # model trains on the callable, run.json records the string.
    from train.config import linear_schedule

    schedule = linear_schedule("learning_rate", "lin_0.002")
    assert schedule(1.0) == 0.002 and schedule(0.25) == 0.0005
    assert linear_schedule("learning_rate", 3e-4) == 3e-4
    for bad in ("lin_", "lin_-1", "lin_nan", "lin_inf", "lin_fast"):
        with pytest.raises(ValueError, match=r"learning_rate must be .*" + bad):
            linear_schedule("learning_rate", bad)
    # Refused before anything is built, as are other strings (YAML reads 1e-3 as one).
    for bad in ("lin_fast", "1e-3"):
        with pytest.raises(ValueError, match=r"learning_rate must be .*" + bad):
            check(TrainConfig(hyperparameters={"learning_rate": bad}))
    config = TrainConfig(
        timesteps=512,
        num_envs=4,
        eval_freq=0,
        checkpoint_freq=0,
        out=str(tmp_path),
        progress=False,
        hyperparameters={
            "n_steps": 64,
            "batch_size": 128,
            "n_epochs": 1,
            "learning_rate": "lin_0.002",
        },
    )
    run_dir = train(config)
    run = json.loads((run_dir / "run.json").read_text())
    assert run["hyperparameters"]["learning_rate"] == "lin_0.002"
    from stable_baselines3 import PPO

    model = PPO.load(run_dir / "model.zip", device="cpu")
    # The model's schedule is the linear one; SB3 sets the rate from the progress left after
    # each rollout, so the last of the two updates (512 steps of 256) ran at 0.
    assert model.lr_schedule(0.5) == pytest.approx(0.001)
    assert model.policy.optimizer.param_groups[0]["lr"] == 0.0


def test_harness_equals_the_simulators_own_rollout():
    # One episode of a fixed 30° policy, without start noise: the harness's progress is the
    # simulator's displacement over the same 60 s in the same sea.
    noise_off = {"start_noise_z_m": 0.0, "start_noise_yaw_deg": 0.0, "start_noise_joint_deg": 0.0}
    seas = held_out_sea_states(1)
    action = [limit_action(30.0), limit_action(30.0), thrust_action(0.5)]
    (episode,) = run(constant_policy(action), "WaveGlider-v0", 1, seas=seas, **noise_off)
    sim = waveglider.Simulator(
        {
            "sea": {
                "amplitude_m": episode.sea["amplitude_m"],
                "frequency_rad_s": episode.sea["frequency_rad_s"],
                "phase_rad": episode.sea["phase_rad"],
                "wavenumber_rad_m": "dispersion",
            }
        },
        dt=0.002,  # the env's physics step
    )
    limits = tuple((float(np.float32(a)) + 1.0) * 0.5 * math.radians(70.0) for a in action[:2])
    thrust = (float(np.float32(action[2])) + 1.0) * 0.5 * 2.0
    x0 = sim.state["position"][0]
    sim.step(30_000, thrust=thrust, limits=limits)
    assert episode.progress_m == pytest.approx(-(sim.state["position"][0] - x0), abs=1e-9)
    assert episode.energy_j == pytest.approx(sim.state["propeller_energy"], rel=1e-9)
    assert episode.speed_m_s == pytest.approx(episode.progress_m / 60.0)


def test_mean_ci95():
    mean, (lo, hi) = mean_ci95([1.0, 2.0, 3.0, 4.0])
    assert mean == 2.5
    assert hi - mean == pytest.approx(1.96 * np.std([1, 2, 3, 4], ddof=1) / 2)
    assert lo == pytest.approx(2 * mean - hi)


def test_held_out_sea_states_are_fixed_and_in_range():
    seas = held_out_sea_states()
    assert seas == held_out_sea_states()
    assert all(
        0.15 <= s["amplitude_m"] <= 0.30 and 1.5 <= s["frequency_rad_s"] <= 3.0 for s in seas
    )


def test_config_from_yaml_and_flags(tmp_path):
    path = tmp_path / "run.yaml"
    path.write_text("algo: sac\ntimesteps: 1000\npropeller: true\n")
    config = load(["--config", str(path), "--timesteps", "500"])
    assert (config.algo, config.timesteps, config.propeller) == ("sac", 500, True)
    assert config.run_name == "sac_propeller"
    path.write_text("timestep: 1\n")
    with pytest.raises(SystemExit, match="unknown keys"):
        load(["--config", str(path)])


def test_committed_summary_has_the_documented_shape():
    from pathlib import Path

    summary_path = Path(__file__).parents[1] / "train" / "results" / "summary.json"
    if not summary_path.exists():
        pytest.skip("no committed results yet")
    summary = json.loads(summary_path.read_text())
    for name in (
        "ppo_wings",
        "ppo_propeller",
        "paper_fixed_20deg",
        "best_fixed",
        "best_fixed_per_sea",
        "propeller_only",
    ):
        entry = summary["policies"][name]
        assert {"mean_speed_m_s", "ci95", "energy_j"} <= set(entry)
    assert "limit_deg" in summary["policies"]["best_fixed"]
    for env_id in ("WaveGlider-v0", "WaveGliderWings-v0"):
        env = summary["envs"][env_id]
        assert env["lower_is_better"] is False and "m/s" in env["metric"]
        learned = [p for p in env["policies"].values() if p["learned"]]
        classical = [p for p in env["policies"].values() if not p["learned"]]
        assert learned and classical
        for p in env["policies"].values():
            assert {"metric", "ci95", "energy_j", "reward"} <= set(p)
            assert p["ci95"][0] <= p["metric"] <= p["ci95"][1]
    for name in (
        "heading_hold",
        "heading_hold_wave_phase",
        "heading_hold_propeller",
        "heading_hold_wave_phase_propeller",
    ):
        entry = summary["policies"][name]
        assert {"mean_speed_m_s", "ci95", "energy_j", "reward", "gains"} <= set(entry)
    assert summary["episodes_per_sea"] >= 1 and summary["sea_states"]


def test_the_one_harness_reproduces_the_committed_v0_numbers():
    # The v0 held-out set (6 sea states × 4 episodes, data of train.harness.HELD_OUT) played
    # through the harness of every id: the committed summary's numbers of a learned run and
    # of a tuned controller, bitwise.
    from pathlib import Path

    import torch

    from train.harness import SEA_SUMMARY_KEYS, held_out, run_held_out
    from waveglider.controllers import HeadingHoldGains as Gains
    from waveglider.controllers import heading_hold_policy as policy_of

    results = Path(__file__).parents[1] / "train" / "results"
    summary = json.loads((results / "summary.json").read_text())
    assert held_out("WaveGlider-v0").describe() == summary["envs"]["WaveGlider-v0"]["held_out"]
    gains = Gains(**summary["policies"]["heading_hold_propeller"]["gains"])
    cases = [
        ("ppo_wings", "WaveGliderWings-v0", harness.load_policy(results / "ppo_wings")),
        ("heading_hold_propeller", "WaveGlider-v0", policy_of(gains, True)),
    ]
    threads = torch.get_num_threads()
    torch.set_num_threads(1)  # as train.evaluate
    try:
        for name, env_id, policy in cases:
            fresh = sea_summary(run_held_out(policy, env_id))
            assert fresh == {k: summary["policies"][name][k] for k in SEA_SUMMARY_KEYS}, name
    finally:
        torch.set_num_threads(threads)


def test_checkpoint_selection_keeps_the_best_validation_return(tmp_path):
    # Every checkpoint and the final model are played on the validation seeds; the selected
    # folder is the best one's model, scoring what its record says.
    from train import selection

    config = TrainConfig(
        env_id="WaveGliderStation-v1",
        env_kwargs={"max_episode_steps": 24},
        residual=0.25,
        timesteps=1024,
        num_envs=4,
        eval_freq=0,
        checkpoint_freq=256,
        out=str(tmp_path),
        progress=False,
        hyperparameters={"n_steps": 64, "batch_size": 128, "n_epochs": 1, "learning_rate": 0.01},
    )
    run_dir = train(config)
    found = selection.candidates(run_dir)
    assert [steps for steps, _, _ in found] == [256, 512, 768, 1024, None]
    record = selection.select(run_dir, tmp_path / "best", episodes=3)
    scores = [c["validation_return"] for c in record["candidates"]]
    assert len(set(scores)) > 1  # the candidates differ, so the choice means something
    best = int(np.argmax(scores))
    assert record["timesteps"] == found[best][0]
    assert (tmp_path / "best" / "model.zip").read_bytes() == found[best][1].read_bytes()
    assert (tmp_path / "best" / "vecnormalize.pkl").read_bytes() == found[best][2].read_bytes()
    assert selection.validation_return(tmp_path / "best", 3) == max(scores)
    run = json.loads((tmp_path / "best" / "run.json").read_text())
    assert run["selected"]["validation_seeds"] == [selection.VALIDATION_SEED, 600_002]
    assert run["residual"] == 0.25 and (tmp_path / "best" / "network.npz").exists()
    with pytest.raises(ValueError, match="--episodes must be at least 2, got 1"):
        selection.select(run_dir, tmp_path / "other", episodes=1)


def test_residual_fine_tuning_on_a_saved_run_plays_it_as_the_base(tmp_path):
    # --residual-base-run: the base is a saved policy (a distilled student, here a tiny PPO
    # run); run.json names it by folder and the loader plays base + scale x network.
    from waveglider.policy import read_run, residual_actions, run_network

    short = {"max_episode_steps": 24, "motion_history": 1}
    common = {
        "env_id": "WaveGliderStation-v1",
        "env_kwargs": short,
        "timesteps": 256,
        "num_envs": 4,
        "eval_freq": 0,
        "checkpoint_freq": 0,
        "out": str(tmp_path),
        "progress": False,
        "hyperparameters": {"n_steps": 64, "batch_size": 128, "n_epochs": 1},
    }
    base_dir = train(TrainConfig(name="base", residual=0.25, **common))
    fine = TrainConfig(residual=0.25, residual_base_run=str(base_dir), curve_freq=128, **common)
    assert fine.run_name == "ppo_station_v1_residual_on_base"
    run_dir = train(fine)  # its learning curve plays a scratch copy on the base run
    assert json.loads((run_dir / "curve.json").read_text())["points"]
    run = json.loads((run_dir / "run.json").read_text())
    assert run["residual_base_run"] == "base" and run["residual_base_gains"] is None
    from waveglider.policy import run_digest

    assert run["residual_base_sha256"] == run_digest(base_dir)
    policy = harness.load_policy(run_dir)
    base = harness.load_policy(base_dir)
    network = run_network(read_run(run_dir)).policy()
    from waveglider.vector import WaveGliderVectorEnv

    obs, _ = WaveGliderVectorEnv(5, env_id=fine.env_id, **short).reset(seed=7)
    np.testing.assert_array_equal(policy(obs), residual_actions(base, 0.25, obs, network(obs)))
    assert not np.array_equal(policy(obs), base(obs))
    # A base that changed since is refused when the run is loaded.
    changed = tmp_path / "changed"
    changed.mkdir()
    (changed / "run.json").write_text(
        json.dumps({**run, "residual_base_sha256": "0" * 64}), encoding="utf-8"
    )
    for name in ("model.zip", "vecnormalize.pkl", "network.npz"):
        (changed / name).write_bytes((run_dir / name).read_bytes())
    with pytest.raises(ValueError, match="is not the one it was trained on"):
        harness.load_policy(changed)
    # A base elsewhere than --out, playing other env arguments, the run itself or a stacked
    # policy is refused by name.
    with pytest.raises(ValueError, match="must be another run than the one trained"):
        train(TrainConfig(name="base", residual=0.25, residual_base_run=str(base_dir), **common))
    stacked = train(TrainConfig(name="stacked", frame_stack=2, **common))
    with pytest.raises(ValueError, match=r"must be a stateless policy .* frame stack 2"):
        train(TrainConfig(residual=0.25, residual_base_run=str(stacked), **common))
    with pytest.raises(ValueError, match="--residual-base-run must be a run folder in --out"):
        train(
            TrainConfig(
                **{**common, "out": str(tmp_path / "elsewhere")},
                residual=0.25,
                residual_base_run=str(base_dir),
            )
        )
    with pytest.raises(ValueError, match=r"--residual-base-run .* plays WaveGliderStation-v1"):
        train(
            TrainConfig(
                **{**common, "env_kwargs": {**short, "motion_history": 2}},
                residual=0.25,
                residual_base_run=str(base_dir),
            )
        )
