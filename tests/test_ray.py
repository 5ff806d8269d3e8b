"""The Ray integration on a local 2-CPU cluster: RLlib training on the Rust batch
(checkpoint, restore, continue; reproducible sampling with one stream per env), Tune and
task design sweeps equal to the serial run bitwise, envs rebuilt inside Ray workers."""

from __future__ import annotations

import json
import math
import pickle

import numpy as np
import pytest

ray = pytest.importorskip("ray")
pytest.importorskip("ray.rllib")
pytest.importorskip("ray.tune")

import waveglider
from train import rllib, sweep
from waveglider.env import WaveGliderEnv
from waveglider.vector import WaveGliderVectorEnv

pytestmark = pytest.mark.ray

ENV_ID = "WaveGliderWings-v0"
ENV_KWARGS = {"max_episode_steps": 16}
TINY = {"train_batch_size_per_learner": 64, "minibatch_size": 32, "num_epochs": 1}


@pytest.fixture(scope="module")
def cluster():
    if ray.is_initialized():
        ray.shutdown()
    rllib.init_ray(None, num_cpus=2)
    yield
    ray.shutdown()


def tiny_config(seed: int = 0, num_env_runners: int = 1, num_envs: int = 2):
    return rllib.build_config(
        ENV_ID,
        ENV_KWARGS,
        num_env_runners=num_env_runners,
        num_envs_per_runner=num_envs,
        seed=seed,
        hyperparameters=TINY,
    )


# --- seeds --------------------------------------------------------------------------------------


def test_stream_seeds_never_overlap():
    num_envs = 64
    seeds = [
        rllib.stream_seed(seed, worker, segment) + i
        for seed in (0, 1, 2**24 - 1)
        for segment in (0, 1, 255)
        for worker in (0, 1, 2, 2**16 - 1)
        for i in range(num_envs)
    ]
    assert len(set(seeds)) == len(seeds)
    assert 0 <= min(seeds) and max(seeds) < 2**64
    assert rllib.stream_seed(0, 1) == 2**16
    for bad in ((2**24, 0, 0), (0, 2**16, 0), (0, 0, 256), (-1, 0, 0)):
        with pytest.raises(ValueError):
            rllib.stream_seed(*bad)


# --- RLlib --------------------------------------------------------------------------------------


def test_train_checkpoint_restore_continue_and_evaluate(cluster, tmp_path):
    out = tmp_path / "run"
    common = [
        "--env",
        ENV_ID,
        "--env-kwargs",
        json.dumps(ENV_KWARGS),
        "--num-env-runners",
        "1",
        "--num-envs-per-runner",
        "2",
        "--seed",
        "5",
        "--hyperparameters",
        json.dumps(TINY),
        "--checkpoint-every",
        "1",
        "--eval-episodes",
        "1",
    ]
    first = rllib.main([*common, "--timesteps", "64", "--out", str(out)])
    assert first["segments"] == [
        {"segment": 0, "restored_from": None, "iteration": 1, "timesteps": 64}
    ]
    ckpt1 = out / "checkpoints" / "iter_000001"
    assert (ckpt1 / "rllib_checkpoint.json").exists()
    on_disk = json.loads((out / "run.json").read_text())
    assert on_disk["env_id"] == ENV_ID and on_disk["env_kwargs"] == ENV_KWARGS
    assert on_disk["algorithm"] == "PPO" and on_disk["seed"] == 5
    assert on_disk["timesteps"] == 64 and on_disk["observation_shape"] == [22]
    assert on_disk["action_shape"] == [2]
    assert on_disk["evaluation"]["iteration"] == 1

    other_task = [a if a != json.dumps(ENV_KWARGS) else '{"max_episode_steps": 8}' for a in common]
    with pytest.raises(SystemExit, match="checkpoint trained"):
        rllib.main([*other_task, "--timesteps", "128", "--restore", str(ckpt1)])
    with pytest.raises(SystemExit, match="seed 5, not 6"):
        rllib.main([*common, "--seed", "6", "--timesteps", "128", "--restore", str(ckpt1)])

    second = rllib.main([*common, "--timesteps", "128", "--restore", str(ckpt1)])
    assert [s["segment"] for s in second["segments"]] == [0, 1]
    assert second["segments"][1]["iteration"] == 2
    assert second["segments"][1]["timesteps"] == 128
    assert second["segments"][1]["restored_from"] == str(ckpt1)
    assert [c["iteration"] for c in second["checkpoints"]] == [1, 2]
    evaluation = second["evaluation"]
    assert evaluation["iteration"] == 2
    assert len(evaluation["speed_per_sea_m_s"]) == 6
    assert all(math.isfinite(v) for v in evaluation["speed_per_sea_m_s"])

    # The checkpoint holds the trained module: restored into a fresh algorithm (without
    # remote runners), its deterministic policy evaluates bitwise as the trained one did.
    restored = tiny_config(seed=99, num_env_runners=0).build_algo()
    try:
        restored.restore_from_path(str(out / "checkpoints" / "iter_000002"))
        assert restored.iteration == 2
        _, action_space = rllib.env_spaces(ENV_ID, ENV_KWARGS)
        policy = rllib.module_policy(restored.get_module(), action_space)
        again = rllib.evaluate_policy(policy, ENV_ID, ENV_KWARGS, episodes=1)
    finally:
        restored.stop()
    for key in ("mean_speed_m_s", "reward", "energy_j", "speed_per_sea_m_s", "ci95"):
        assert again[key] == evaluation[key], key


def first_samples(algo) -> list[dict]:
    """What each remote EnvRunner samples in its first call, with its seed stream."""

    def sample(runner) -> dict:
        episodes = runner.sample(num_timesteps=32, explore=True)
        wrapper = runner.env.env
        assert isinstance(wrapper, rllib.SeedStreams)
        assert isinstance(wrapper.unwrapped, WaveGliderVectorEnv)
        assert wrapper.unwrapped.num_threads == 1
        return {
            "worker_index": wrapper.worker_index,
            "base_seed": wrapper.base_seed,
            "obs": [np.asarray(e.get_observations()) for e in episodes],
            "actions": [np.asarray(e.get_actions()) for e in episodes],
            "rewards": [np.asarray(e.get_rewards()) for e in episodes],
        }

    return algo.env_runner_group.foreach_env_runner(sample, local_env_runner=False)


def test_same_seed_same_first_sample_batch_and_one_stream_per_env(cluster):
    batches = []
    for _ in range(2):
        algo = tiny_config(seed=3, num_env_runners=2, num_envs=2).build_algo()
        try:
            batches.append(first_samples(algo))
        finally:
            algo.stop()
    first, second = batches
    assert [r["worker_index"] for r in first] == [1, 2]
    for a, b in zip(first, second, strict=True):
        assert a["worker_index"] == b["worker_index"]
        for key in ("obs", "actions", "rewards"):
            assert len(a[key]) == len(b[key]) > 0
            for x, y in zip(a[key], b[key], strict=True):
                assert x.dtype == y.dtype and x.shape == y.shape
                assert np.array_equal(x, y), key
        assert sum(len(x) for x in a["actions"]) >= 32
    # Each runner's batch starts from its own stream: env i of runner w is the Rust env
    # seeded stream_seed(3, w) + i, and no two envs start alike.
    starts = []
    for runner in first:
        assert runner["base_seed"] == rllib.stream_seed(3, runner["worker_index"])
        local = WaveGliderVectorEnv(2, num_threads=1, propeller=False, **ENV_KWARGS)
        reset_obs, _ = local.reset(seed=runner["base_seed"])
        sampled_starts = [o[0] for o in runner["obs"]]
        for row in reset_obs:
            assert any(np.array_equal(row, s) for s in sampled_starts)
        starts.extend(reset_obs)
    assert len({row.tobytes() for row in starts}) == len(starts) == 4


def test_rl_sweep_runs_trials_under_asha_and_writes_the_table(cluster, tmp_path):
    args = [
        "--kind",
        "rl",
        "--env",
        ENV_ID,
        "--env-kwargs",
        json.dumps(ENV_KWARGS),
        "--lr",
        "1e-4,1e-3",
        "--entropy-coeff",
        "0.01",
        "--timesteps",
        "128",
        "--grace-period",
        "1",
        "--num-envs-per-runner",
        "2",
        "--hyperparameters",
        json.dumps(TINY),
        "--out",
        str(tmp_path),
    ]
    with pytest.raises(SystemExit, match="fewer than an episode"):
        sweep.main([*args[:-2], "--env-kwargs", "{}", "--out", str(tmp_path)])
    rows = sweep.main(args)
    assert sorted(r["lr"] for r in rows) == [1e-4, 1e-3]
    assert all(r["entropy_coeff"] == 0.01 and r["error"] == "" for r in rows)
    # ASHA may stop the trailing trial at its first rung; the leading one runs to the end.
    assert max(r["iterations"] for r in rows) == 2
    for r in rows:
        assert r["env_steps"] == 64 * r["iterations"]
        assert r["stopped_early"] == (r["iterations"] < 2)
        assert math.isfinite(r["episode_return_mean"])
    with open(tmp_path / "rl.csv") as f:
        assert len(f.read().splitlines()) == 3


# --- design sweeps ------------------------------------------------------------------------------

SETTINGS = {"duration": 6.0, "window": 4.0, "dt": None, "dispersion": False}


def test_design_sweep_on_tune_and_tasks_equals_serial_bitwise(cluster, tmp_path):
    points = sweep.design_grid([1.0, 2.0], [20.0, 45.0], [0.25], [2.5])
    assert len(points) == 4
    serial = sweep.run_design(points, SETTINGS, "serial")
    tuned = sweep.run_design(points, SETTINGS, "tune", storage=tmp_path / "tune")
    tasks = sweep.run_design(points, SETTINGS, "tasks")

    def bits(rows):
        return [{k: v.hex() if isinstance(v, float) else v for k, v in row.items()} for row in rows]

    assert bits(tuned) == bits(serial)
    assert bits(tasks) == bits(serial)
    assert [r["index"] for r in serial] == [0, 1, 2, 3]
    assert all(r["status"] == "ok" for r in serial)
    # The overrides reach the simulator: every point moves differently.
    assert len({r["mean_vx_m_s"] for r in serial}) == 4
    # One point checked against a direct simulation.
    sim = waveglider.Simulator({"wing": {"area_factor": 2.0}, "joint": {"limit_deg": 45.0}})
    from waveglider.cases import mean_vx

    assert serial[3]["mean_vx_m_s"] == mean_vx(sim.run(6.0), 4.0)
    sweep.write_csv(serial, tmp_path / "design.csv")
    assert bits(sweep.read_design_csv(tmp_path / "design.csv")) == bits(serial)


def test_design_command_serial_writes_table_and_figure(tmp_path):
    rows = sweep.main(
        [
            "--kind",
            "design",
            "--serial",
            "--wing-area",
            "1,2",
            "--joint-limit",
            "20",
            "--amplitude",
            "0.25",
            "--frequency",
            "2.0,2.5",
            "--duration",
            "4",
            "--window",
            "2",
            "--out",
            str(tmp_path),
        ]
    )
    assert len(rows) == 4
    assert sweep.read_design_csv(tmp_path / "design.csv") == rows
    assert (tmp_path / "design.png").stat().st_size > 10_000
    meta = json.loads((tmp_path / "design.json").read_text())
    assert meta["points"] == 4 and meta["backend"] == "serial"


# --- envs inside Ray workers --------------------------------------------------------------------


@ray.remote(num_cpus=1)
def step_remotely(env, actions):
    out = [env.step(a) for a in actions]
    return [(o[0], o[1], o[2], o[3]) for o in out]


def test_single_env_pickles_into_a_worker_and_steps_as_locally(cluster):
    env = WaveGliderEnv()
    env.reset(seed=11)
    rng = np.random.default_rng(0)
    for a in rng.uniform(-1, 1, (5, 3)).astype(np.float32):
        env.step(a)
    actions = list(rng.uniform(-1, 1, (8, 3)).astype(np.float32))
    ref = ray.put(env)  # serialised now, mid-episode
    local = [env.step(a)[:4] for a in actions]
    remote = ray.get(step_remotely.remote(ref, actions))
    for (o1, r1, t1, u1), (o2, r2, t2, u2) in zip(local, remote, strict=True):
        assert np.array_equal(o1, o2) and o1.dtype == o2.dtype
        assert r1 == r2 and (t1, u1) == (t2, u2)


@ray.remote(num_cpus=1)
def build_and_step(config, worker_index, actions):
    env = rllib.make_env(config)
    env.worker_index = worker_index
    obs, _ = env.reset(seed=0)
    steps = [env.step(a)[:4] for a in actions]
    return obs, steps


def test_vector_env_rebuilds_inside_a_worker_from_its_config_and_steps_as_locally(cluster):
    # What RLlib ships to an EnvRunner: the creator's (picklable) config, not the env.
    config = {
        "env_id": ENV_ID,
        "env_kwargs": ENV_KWARGS,
        "num_threads": 1,
        "seed": 4,
        "num_envs": 3,
    }
    pickle.dumps(config)
    actions = list(np.random.default_rng(1).uniform(-1, 1, (20, 3, 2)).astype(np.float32))
    remote_obs, remote_steps = ray.get(build_and_step.remote(config, 2, actions))
    local = WaveGliderVectorEnv(3, num_threads=1, propeller=False, **ENV_KWARGS)
    obs, _ = local.reset(seed=rllib.stream_seed(4, 2))
    assert np.array_equal(obs, remote_obs)
    for a, (o, r, t, u) in zip(actions, remote_steps, strict=True):
        lo, lr, lt, lu, _ = local.step(a)
        assert np.array_equal(lo, o) and np.array_equal(lr, r)
        assert np.array_equal(lt, t) and np.array_equal(lu, u)
    assert any(u.any() for *_, u in remote_steps)  # an episode ended and autoreset


def test_vector_env_pickles_into_a_worker_and_steps_as_locally(cluster):
    env = WaveGliderVectorEnv(2, num_threads=1, propeller=False, **ENV_KWARGS)
    env.reset(seed=7)
    actions = list(np.zeros((4, 2, 2), np.float32))
    ref = ray.put(env)
    local = [env.step(a)[0] for a in actions]
    remote = ray.get(step_remotely.remote(ref, actions))
    for o1, (o2, *_) in zip(local, remote, strict=True):
        assert np.array_equal(o1, o2)
