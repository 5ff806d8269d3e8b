"""The hyperparameter searches (train/search.py, Optuna): what a trial draws becomes the
algorithm's arguments and the run's settings, the first trial is the id's entry, and the
committed searches of the fast ids hold at least 16 trials whose winner is the entry of
train/hyperparams/ppo.yml."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

pytest.importorskip("optuna")
pytest.importorskip("stable_baselines3")

import optuna

from train import search
from train.config import TrainConfig, algorithm_kwargs, zoo_entry
from train.train import env_kwargs, hyperparameters

RESULTS = Path(__file__).parents[1] / "train" / "results" / "search"


def test_a_trials_draws_split_into_the_algorithms_arguments_and_the_runs_settings():
    hyper, run = search.split(
        {
            "learning_rate": 1e-3,
            "net_arch": "128x128",
            "log_std_init": -1.0,
            "residual": 0.1,
            "motion_history": 2,
        }
    )
    assert hyper == {
        "learning_rate": 1e-3,
        "policy_kwargs": {"net_arch": [128, 128], "log_std_init": -1.0},
    }
    assert run == {"residual": 0.1, "motion_history": 2}


def test_every_draw_is_in_its_space_and_a_fixed_trial_gives_its_values():
    space = {**search.SPACES["ppo"], **search.RUN_SPACE}
    params = search.entry_values("ppo", "WaveGliderWings-v2")
    assert set(params) == set(space)
    drawn = search.suggest(optuna.trial.FixedTrial(params), space)
    assert drawn == params
    for name, (kind, domain) in space.items():
        if kind == "log":
            assert domain[0] <= drawn[name] <= domain[1], name
        else:
            assert drawn[name] in domain, name


@pytest.mark.parametrize("env_id", search.FAST_IDS)
def test_the_first_trial_trains_what_the_ids_entry_says(env_id):
    hyper, run = search.split(search.entry_values("ppo", env_id))
    config = TrainConfig(env_id=env_id, hyperparameters=hyper)
    entry = algorithm_kwargs(zoo_entry("ppo", env_id))
    got = hyperparameters(config)
    for key, value in entry.items():
        if key == "policy_kwargs":
            for k, v in value.items():
                assert got["policy_kwargs"][k] == v, (env_id, k)
        else:
            assert got[key] == value, (env_id, key)
    assert run["motion_history"] == env_kwargs(config)["motion_history"]


def test_a_small_search_scores_every_trial_on_the_tuning_seeds(tmp_path):
    report = search.search(
        "WaveGliderStation-v1", "ppo", trials=2, timesteps=64 * 64, jobs=1, out=tmp_path
    )
    assert len(report["trials"]) == 2
    rewards = [t["tuning_reward"] for t in report["trials"]]
    assert rewards == sorted(rewards, reverse=True)
    first = next(t for t in report["trials"] if t["trial"] == 0)
    assert first["params"] == search.entry_values("ppo", "WaveGliderStation-v1")
    written = json.loads((tmp_path / "ppo_WaveGliderStation-v1.json").read_text())
    assert written["trials"] == json.loads(json.dumps(report["trials"]))


@pytest.mark.parametrize("env_id", search.FAST_IDS)
def test_the_committed_search_of_each_fast_id_has_16_trials_and_its_winner_is_the_entry(env_id):
    report = json.loads((RESULTS / f"ppo_{env_id}.json").read_text())
    trials = report["trials"]
    assert len(trials) >= 16 and report["env_id"] == env_id
    assert sorted({t["trial"] for t in trials}) == list(range(len(trials)))
    rewards = [t["tuning_reward"] for t in trials]
    assert rewards == sorted(rewards, reverse=True)
    best = trials[0]
    entry = zoo_entry("ppo", env_id)
    for key, value in best["hyperparameters"].items():
        if key == "policy_kwargs":
            for k, v in value.items():
                assert entry["policy_kwargs"][k] == v, (env_id, k)
        else:
            assert entry[key] == value, (env_id, key)
    assert entry["env_kwargs"]["motion_history"] == best["run"]["motion_history"]
