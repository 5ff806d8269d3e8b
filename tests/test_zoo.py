"""train/hyperparams/*.yml are RL Zoo files as they are: ``rl_zoo3.train -conf FILE`` trains
every entry (policy, normalisation, budget, the algorithm's keyword arguments) with the
observations and rewards normalised as the committed models were, and the project's own
training reads the same entries."""

from __future__ import annotations

import argparse
import json
import pickle
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

pytest.importorskip("stable_baselines3")

from train.config import (
    HYPERPARAMETERS,
    ZOO_RUN_KEYS,
    TrainConfig,
    algorithm_kwargs,
    zoo_entry,
    zoo_normalize,
)
from train.train import hyperparameters, make_venv

ROOT = Path(__file__).parents[1]
RESULTS = ROOT / "train" / "results"


def entries() -> list[tuple[str, str]]:
    """(algorithm, env id) of every entry of every file (keys starting with a dot are YAML
    anchors, not ids)."""
    found = []
    for path in sorted(HYPERPARAMETERS.glob("*.yml")):
        for env_id in yaml.safe_load(path.read_text()):
            if not env_id.startswith("."):
                found.append((path.stem, env_id))
    return found


def committed_run(algo: str, env_id: str) -> dict | None:
    """The run.json of the committed run the entry describes: the plain one (not residual,
    not stacked, no privileged critic), or on an id whose runs are all residual (the fast
    ids) the residual run trained with the entry's own budget."""
    runs = [json.loads(p.read_text()) for p in sorted(RESULTS.glob("*/run.json"))]
    runs = [r for r in runs if r["algorithm"] == algo and r["env_id"] == env_id]
    for run in runs:
        plain = run.get("residual", 0.0) == 0.0 and run.get("frame_stack", 1) == 1
        if plain and not run.get("privileged", False):
            return run
    entry = zoo_entry(algo, env_id)
    for run in runs:
        if (run["timesteps"], run["num_envs"]) == (entry["n_timesteps"], entry["n_envs"]):
            return run
    return None


POLICIES = {"ppo": "MlpPolicy", "sac": "MlpPolicy", "ppo_lstm": "MlpLstmPolicy"}
"""The policy every entry of each file names."""


def test_every_algorithm_the_project_trains_has_a_file_and_every_plain_run_its_entry():
    algorithms = {json.loads(p.read_text())["algorithm"] for p in RESULTS.glob("*/run.json")}
    assert {p.stem for p in HYPERPARAMETERS.glob("*.yml")} == algorithms
    for algo, env_id in entries():
        entry = zoo_entry(algo, env_id)
        assert entry["policy"] == POLICIES[algo], (algo, env_id)
        assert zoo_normalize(entry) == {"norm_obs": True, "norm_reward": True}
        run = committed_run(algo, env_id)
        assert run is not None, (algo, env_id)
        # The entry is the committed model's budget and hyperparameters.
        assert (entry["n_timesteps"], entry["n_envs"]) == (run["timesteps"], run["num_envs"])
        recorded = dict(run["hyperparameters"])
        # SB3's SAC writes its use_sde flag into the policy_kwargs it was given.
        recorded["policy_kwargs"] = {
            k: v for k, v in recorded["policy_kwargs"].items() if k != "use_sde"
        }
        assert algorithm_kwargs(entry) == recorded, (algo, env_id)


@pytest.mark.parametrize(("algo", "env_id"), entries())
def test_rl_zoo_reads_every_entry_as_it_is(algo, env_id, tmp_path):
    # The RL Zoo's own reading of the file: its hyperparameters, then the preprocessing that
    # takes out its keys; what is left builds the algorithm.
    import gymnasium as gym
    from rl_zoo3 import ALGOS
    from rl_zoo3.exp_manager import ExperimentManager
    from stable_baselines3.common.env_util import make_vec_env

    import waveglider  # noqa: F401  (registers the ids, as --gym-packages waveglider does)

    path = HYPERPARAMETERS / f"{algo}.yml"
    manager = ExperimentManager(
        argparse.Namespace(), algo, env_id, str(tmp_path), config=str(path), verbose=0
    )
    hyperparams, _ = manager.read_hyperparameters()
    kwargs, *_ = manager._preprocess_hyperparams(dict(hyperparams))
    assert manager.normalize is True and manager.normalize_kwargs["norm_obs"] is True
    assert manager.normalize_kwargs["norm_reward"] is True
    assert manager.normalize_kwargs["gamma"] == hyperparams["gamma"]
    entry = zoo_entry(algo, env_id)
    assert (manager.n_envs, manager.n_timesteps) == (entry["n_envs"], entry["n_timesteps"])
    assert not set(kwargs) & (set(ZOO_RUN_KEYS) - {"policy"})
    venv = make_vec_env(lambda: gym.make(env_id), n_envs=1)
    model = ALGOS[algo](env=venv, device="cpu", **kwargs)
    policies = ("ActorCriticPolicy", "SACPolicy", "RecurrentActorCriticPolicy")
    assert type(model.policy).__name__ in policies
    venv.close()


def test_rl_zoo_trains_from_the_file_with_the_normalisation_on(tmp_path):
    pytest.importorskip("rl_zoo3")
    env_id = "WaveGliderWings-v1"
    command = [
        sys.executable, "-m", "rl_zoo3.train",
        "--algo", "ppo", "--env", env_id, "--gym-packages", "waveglider",
        "-conf", str(HYPERPARAMETERS / "ppo.yml"),
        "-n", "256", "-f", str(tmp_path), "--seed", "0",
        "--eval-freq", "-1", "--log-interval", "-1",
    ]  # fmt: skip
    done = subprocess.run(
        command, cwd=tmp_path, capture_output=True, text=True, check=False, timeout=600
    )
    assert done.returncode == 0, done.stderr[-3000:]
    (run,) = (tmp_path / "ppo").glob(f"{env_id}_*")
    assert (run / f"{env_id}.zip").stat().st_size > 0
    with (run / env_id / "vecnormalize.pkl").open("rb") as f:
        norm = pickle.load(f)
    entry = zoo_entry("ppo", env_id)
    assert norm.norm_obs and norm.norm_reward and norm.gamma == entry["gamma"]
    assert norm.obs_rms.count > 1  # the statistics of the steps it played


def test_the_projects_training_reads_the_same_entries():
    config = TrainConfig(env_id="WaveGliderWings-v1", num_envs=2, env_threads=1)
    entry = zoo_entry("ppo", "WaveGliderWings-v1")
    assert hyperparameters(config) == {
        **hyperparameters(TrainConfig(env_id="unlisted-id")),
        **algorithm_kwargs(entry),
    }
    assert not set(hyperparameters(config)) & set(ZOO_RUN_KEYS)
    venv = make_venv(config, seed=0, num_envs=2)
    assert venv.norm_obs and venv.norm_reward and venv.gamma == entry["gamma"]
    venv.close()
    assert zoo_normalize({"normalize": "{'norm_obs': True, 'norm_reward': False}"}) == {
        "norm_obs": True,
        "norm_reward": False,
    }
    with pytest.raises(ValueError, match="normalize is off"):
        zoo_normalize({"normalize": False})
