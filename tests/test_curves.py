"""Learning curves (train/curves.py): each point is what the model as it stood scores on the
tuning episodes, through the one loader and the one harness, and the figure is drawn from the
runs' curve files with the tuned controller as a line."""

from __future__ import annotations

import dataclasses
import json

import pytest

pytest.importorskip("stable_baselines3")

import torch
from stable_baselines3 import PPO

from train import curves, harness
from train.config import TrainConfig
from train.train import train
from waveglider.policy import load_policy


def test_the_curves_last_point_is_what_the_saved_model_scores_on_the_tuning_seeds(tmp_path):
    env_id = "WaveGliderWings-v2"
    config = TrainConfig(
        env_id=env_id,
        env_kwargs={"motion_history": 2},
        num_envs=8,
        timesteps=1024,
        eval_freq=0,
        checkpoint_freq=0,
        curve_freq=512,
        out=str(tmp_path),
        progress=False,
        hyperparameters={"n_steps": 64, "batch_size": 256, "n_epochs": 1},
    )
    run_dir = train(config)
    curve = json.loads((run_dir / curves.CURVE_FILE).read_text())
    steps = [p["timesteps"] for p in curve["points"]]
    assert steps == [512, 1024]
    assert curve["seeds"][0] == harness.TUNING_SEED and curve["episodes"] == 64
    # The held-out seeds start far above the tuning episodes the curve plays.
    assert curve["seeds"][1] < harness.EPISODE_SEED
    stats = harness.run(
        load_policy(run_dir), env_id, 64, seed=harness.TUNING_SEED, motion_history=2
    )
    assert curve["points"][-1]["metric"] == harness.summarize(stats)["metric"]
    # The first point is an earlier model: an update happened in between.
    assert curve["points"][0]["metric"] != curve["points"][-1]["metric"]

    # Watching does not change the experiment: the same run without a curve trains the same
    # weights, bitwise (loading a model for a point re-seeds the global generators, which
    # the callback puts back).
    plain = train(dataclasses.replace(config, curve_freq=0, out=str(tmp_path / "plain")))
    watched = PPO.load(run_dir / "model.zip", device="cpu").policy.state_dict()
    unwatched = PPO.load(plain / "model.zip", device="cpu").policy.state_dict()
    assert watched.keys() == unwatched.keys()
    for key, value in watched.items():
        assert torch.equal(value, unwatched[key]), key

    guidance = {env_id: {"controller": "transit_wave", "tuning_reward": 9.0}}
    figure = curves.plot(tmp_path, tmp_path / "figures", guidance)
    assert figure is not None and figure.stat().st_size > 10_000
    assert curves.plot(tmp_path / "empty", tmp_path / "none", guidance) is None
