"""The irregular-sea controllers of waveglider.controllers (tuned by train/guidance.py) and
the harness of train/harness.py: readable commands, the harness equal to each controller's
own scripted rollout, the tuning seeds apart from the held-out ones, and the committed
results in the documented shape."""

from __future__ import annotations

import json
import math
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest

import waveglider
from train import evaluate, guidance, harness
from waveglider import controllers

RESULTS = Path(__file__).parents[1] / "train" / "results"


def obs_of(env_id: str, history: int = 0, **values: float) -> np.ndarray:
    ix = controllers.layout(env_id, history)
    obs = np.zeros((1, len(ix)), np.float32)
    for name, value in values.items():
        obs[0, ix[name]] = value
    return obs


def commands(env_id: str, action: np.ndarray) -> dict[str, float]:
    return {
        name: float(low + (a + 1.0) / 2.0 * (high - low))
        for (name, low, high), a in zip(controllers.action_table(env_id), action[0], strict=True)
    }


def test_line_of_sight_steers_the_course_over_ground_onto_the_goal():
    env_id = "WaveGliderWaypoint-v0"
    g = controllers.GuidanceGains(base_deg=30.0, thrust_n=0.5, kp=1.0, kd_s=0.0, crab=1.0)
    # The goal dead ahead and no drift: rudder centred, stops at the base limit.
    ahead = commands(env_id, controllers.waypoint(obs_of(env_id, goal_forward=20.0), g))
    assert ahead["rudder"] == pytest.approx(0.0, abs=1e-4)
    assert ahead["limit1"] == pytest.approx(30.0, abs=1e-4) == ahead["limit2"]
    assert ahead["thrust"] == pytest.approx(0.5, abs=1e-5)
    # A goal 10° to starboard: 10° of starboard (positive) rudder.
    b = math.radians(10.0)
    right = obs_of(env_id, goal_forward=20 * math.cos(b), goal_starboard=20 * math.sin(b))
    assert commands(env_id, controllers.waypoint(right, g))["rudder"] == pytest.approx(
        10.0, abs=1e-3
    )
    # Dead ahead but a current sets the track 10° to starboard: steer 10° to port.
    c = math.radians(10.0)
    drift = obs_of(
        env_id,
        goal_forward=20.0,
        ground_forward=0.3 * math.cos(c),
        ground_starboard=0.3 * math.sin(c),
    )
    assert commands(env_id, controllers.waypoint(drift, g))["rudder"] == pytest.approx(
        -10.0, abs=1e-3
    )
    # Without the crab term it steers the heading only; the rudder saturates at ±35°.
    heading_only = controllers.GuidanceGains(kp=1.0, crab=0.0)
    assert commands(env_id, controllers.waypoint(drift, heading_only))["rudder"] == pytest.approx(
        0.0, abs=1e-4
    )
    behind = obs_of(env_id, goal_forward=-1.0, goal_starboard=0.1)
    assert commands(env_id, controllers.waypoint(behind, g))["rudder"] == pytest.approx(35.0)


def test_station_keeping_idles_inside_the_dead_band_and_drives_outside():
    env_id = "WaveGliderStation-v0"
    g = controllers.GuidanceGains(base_deg=40.0, thrust_n=1.0, dead_band_m=3.0, ramp_m=4.0)
    inside = commands(env_id, controllers.station(obs_of(env_id, goal_forward=2.0), g))
    assert inside["limit1"] == pytest.approx(0.0, abs=1e-4) and inside["thrust"] == pytest.approx(
        0.0, abs=1e-5
    )
    half = commands(env_id, controllers.station(obs_of(env_id, goal_forward=5.0), g))
    assert half["limit1"] == pytest.approx(20.0, abs=1e-3)
    assert half["thrust"] == pytest.approx(0.5, abs=1e-5)
    far = commands(env_id, controllers.station(obs_of(env_id, goal_forward=30.0), g))
    assert far["limit2"] == pytest.approx(40.0, abs=1e-3) and far["thrust"] == pytest.approx(1.0)


def test_transit_schedules_the_stops_on_the_sensed_heave_rate():
    env_id = "WaveGlider-v1"
    g = controllers.GuidanceGains(
        base_deg=30.0, heave_deg_per_m_s=20.0, thrust_n=1.0, thrust_per_speed_n_s_m=2.0
    )
    up = commands(
        env_id, controllers.transit(obs_of(env_id, heave_rate=0.5, ground_forward=0.25), g)
    )
    assert up["limit1"] == pytest.approx(40.0, abs=1e-3) == up["limit2"]
    assert up["thrust"] == pytest.approx(0.5, abs=1e-5)
    # Wings-only: two actions, the same stops.
    wings = controllers.transit(
        obs_of("WaveGliderWings-v1", heave_rate=0.5), g, "WaveGliderWings-v1"
    )
    assert wings.shape == (1, 2)
    assert commands("WaveGliderWings-v1", wings)["limit1"] == pytest.approx(40.0, abs=1e-3)


def test_the_wave_aware_law_adds_the_rates_change_over_the_last_step():
    # 0.5 m/s of heave rate after 0.3 one control step (0.25 s) earlier: 0.8 m/s² upward;
    # q from 0.1 to −0.1 rad/s: −0.8 rad/s².
    env_id = "WaveGlider-v2"
    g = controllers.GuidanceGains(
        base_deg=30.0,
        heave_deg_per_m_s=20.0,
        heave_accel_deg_per_m_s2=5.0,
        pitch_accel_deg_per_rad_s2=2.5,
    )
    assert controllers.control_dt(env_id) == 0.25 and g.needs_history
    values = {"heave_rate": 0.5, "heave_rate_prev1": 0.3, "q": -0.1, "q_prev1": 0.1}
    for history in (1, 3):
        obs = obs_of(env_id, history, **values)
        limit = commands(env_id, controllers.transit(obs, g, env_id))["limit1"]
        assert limit == pytest.approx(30.0 + 10.0 + 5.0 * 0.8 - 2.5 * 0.8, abs=1e-3)
    # Without a history the law refuses to guess, naming the gains and the option.
    with pytest.raises(ValueError, match="motion_history"):
        controllers.transit(obs_of(env_id, heave_rate=0.5), g, env_id)
    # An observation of no known width is refused by its width.
    with pytest.raises(ValueError, match="got 30"):
        controllers.transit(np.zeros((1, 30), np.float32), g, env_id)
    # Zero acceleration gains: the plain law, bitwise, whatever the history says.
    plain = controllers.GuidanceGains(base_deg=30.0, heave_deg_per_m_s=20.0)
    with_history = obs_of(env_id, 2, **values)
    np.testing.assert_array_equal(
        controllers.transit(with_history, plain, env_id),
        controllers.transit(with_history[:, : len(controllers.layout(env_id))], plain, env_id),
    )


def test_the_wave_aware_law_plays_through_the_harness_on_an_env_with_history():
    g = controllers.GuidanceGains(base_deg=28.0, heave_deg_per_m_s=16.0)
    wave = controllers.GuidanceGains(
        base_deg=28.0, heave_deg_per_m_s=16.0, heave_accel_deg_per_m_s2=3.0
    )
    env_id = "WaveGliderWings-v2"
    run = lambda gains: harness.run(
        controllers.controller_policy(env_id, gains),
        env_id,
        2,
        seed=7,
        max_episode_steps=40,
        motion_history=1,
    )
    plain, aware = run(g), run(wave)
    assert [e.sea for e in plain] == [e.sea for e in aware]
    assert all(a.progress_m != b.progress_m for a, b in zip(plain, aware, strict=True))


@pytest.mark.parametrize(
    "env_id",
    [
        "WaveGlider-v1",
        "WaveGliderWaypoint-v0",
        "WaveGliderStation-v0",
        "WaveGlider-v2",
        "WaveGliderWaypoint-v1",
        "WaveGliderStation-v1",
    ],
)
def test_the_harness_equals_the_controllers_own_rollout(env_id):
    kind = waveglider.spec(env_id)["task"]
    g = guidance.START[controllers.task_kind(env_id)]
    steps = 40
    policy = controllers.controller_policy(env_id, g)
    (stats,) = harness.run(policy, env_id, 1, seed=harness.EPISODE_SEED, max_episode_steps=steps)
    env = gym.make(env_id, max_episode_steps=steps)
    obs, _ = env.reset(seed=harness.EPISODE_SEED)
    progress = energy = reward = distance = 0.0
    for _ in range(steps):
        obs, r, terminated, truncated, info = env.step(policy(obs[None, :])[0])
        progress += info["progress_m"]
        energy += info["energy_j"]
        reward += r
        distance += info.get("distance_m", 0.0)
        if terminated or truncated:
            break
    assert stats.progress_m == progress
    assert stats.energy_j == energy
    assert stats.reward == pytest.approx(reward, rel=1e-12, abs=1e-12)
    if kind == "StationV0":
        assert stats.mean_distance_m == pytest.approx(distance / steps, rel=1e-12)
        assert stats.metric == stats.mean_distance_m
    if kind == "TransitV1":
        assert stats.metric == pytest.approx(progress / (steps * 0.25))
    if waveglider.spec(env_id)["metric"] == "episode return":
        # The fast ids' metric is what their reward optimizes: the episode's return.
        assert stats.metric == stats.reward


def test_a_residual_runs_controller_is_the_tuned_controller_of_its_id():
    # The loader rebuilds a residual run's base from run.json alone (no train/ needed): the
    # committed guidance gains give the same actions as the tuning's own controller.
    tuned = json.loads((RESULTS / "guidance.json").read_text())
    for env_id in ("WaveGliderWaypoint-v0", "WaveGliderStation-v0", "WaveGlider-v1"):
        gains = tuned[env_id]["gains"]
        values = {"goal_forward": 12.0, "goal_starboard": -4.0, "heave_rate": 0.3, "r": 0.05}
        ix = controllers.layout(env_id)
        obs = obs_of(env_id, **{k: v for k, v in values.items() if k in ix})
        base = controllers.classical_policy(env_id, gains)
        own = controllers.controller_policy(env_id, guidance.Gains(**gains))
        np.testing.assert_array_equal(base(obs), own(obs))
        env = gym.make(env_id)
        single, _ = env.reset(seed=1)
        action = base(single)
        assert action.shape == env.action_space.shape and env.action_space.contains(action)


def test_the_tuning_seeds_are_not_the_held_out_seeds():
    budgets = {**guidance.TUNING, **{k: (a, c) for k, (a, _, c) in guidance.FAST.items()}}
    for env_id, (_, tuning_episodes) in budgets.items():
        tuning = set(range(harness.TUNING_SEED, harness.TUNING_SEED + tuning_episodes))
        h = harness.held_out(env_id)
        held_out = set(range(h.seed, h.seed + h.episodes))
        assert not tuning & held_out, env_id


def test_a_different_seed_gives_a_different_sea_and_the_same_seed_the_same():
    policy = controllers.fixed_policy("WaveGliderWings-v1", 30.0)
    a = harness.run(policy, "WaveGliderWings-v1", 2, seed=7, max_episode_steps=8)
    b = harness.run(policy, "WaveGliderWings-v1", 2, seed=7, max_episode_steps=8)
    assert [e.sea for e in a] == [e.sea for e in b]
    assert [e.progress_m for e in a] == [e.progress_m for e in b]
    assert a[0].sea != a[1].sea


def test_committed_guidance_gains_are_in_their_search_space():
    path = RESULTS / "guidance.json"
    tuned = json.loads(path.read_text())
    assert set(tuned) == set(evaluate.TASK_IDS)
    for env_id, entry in tuned.items():
        if env_id in guidance.FAST or env_id in guidance.TETHERED:
            plain, wave, episodes = {**guidance.FAST, **guidance.TETHERED}[env_id]
            assert (
                entry["evaluations"] == plain + wave
                and entry["episodes_per_evaluation"] == episodes
            )
            space = guidance.search_space(env_id) + guidance.WAVE
            for name, low, high in guidance.search_space(env_id):
                assert low <= entry["plain_gains"][name] <= high, (env_id, name)
            # The wave-aware law never scores below the plain one on the tuning seeds: its
            # search starts from the plain law's best, which it keeps unless it finds better.
            assert entry["tuning_reward"] >= entry["plain_tuning_reward"]
            history = controllers.guidance_gains(entry["gains"]).needs_history
            assert entry["env_kwargs"] == (guidance.WAVE_KWARGS if history else {})
        else:
            assert entry["evaluations"] == guidance.TUNING[env_id][0]
            space = guidance.search_space(env_id)
        for name, low, high in space:
            assert low <= entry["gains"][name] <= high, (env_id, name)


def test_committed_summary_covers_every_id_in_the_documented_shape():
    summary = json.loads((RESULTS / "summary.json").read_text())
    from waveglider import _core

    # Every id is evaluated, on its whole held-out set.
    assert set(summary["envs"]) == set(_core.env_ids())
    for env_id, env in summary["envs"].items():
        spec = waveglider.spec(env_id)
        assert env["lower_is_better"] is spec["lower_is_better"], env_id
        assert env["metric"] == spec["metric"], env_id
        learned = [k for k, p in env["policies"].items() if p["learned"]]
        classical = [k for k, p in env["policies"].items() if not p["learned"]]
        assert learned and classical, env_id
        for p in env["policies"].values():
            assert {"metric", "ci95", "energy_j", "reward"} <= set(p)
            assert p["ci95"][0] <= p["metric"] + 1e-12 and p["metric"] <= p["ci95"][1] + 1e-12
        assert env["best_learned"] in learned and env["best_classical"] in classical
        assert env["held_out"] == harness.held_out(env_id).describe(), env_id
        if env_id in harness.HELD_OUT and harness.held_out(env_id).episodes >= 64:
            # The fast ids: the paired comparison on the whole set.
            assert env["paired"]["n"] == harness.held_out(env_id).episodes, env_id
        # Every learned model has its run.json (a distilled student its student.json) naming
        # this id.
        for run in learned:
            if (RESULTS / run / "student.json").exists():
                record = json.loads((RESULTS / run / "student.json").read_text())
                assert record["env_id"] == env_id and not record["privileged"]
                assert {"env_kwargs", "rounds", "options", "held_out"} <= set(record)
                continue
            run_json = json.loads((RESULTS / run / "run.json").read_text())
            assert run_json["env_id"] == env_id
            assert {"env_kwargs", "algorithm", "timesteps", "seed", "commit"} <= set(run_json)


@pytest.mark.parametrize("env_id", ["WaveGliderStation-v0", "WaveGliderStation-v1"])
def test_the_committed_summary_is_reproduced_by_train_evaluate(tmp_path, env_id):
    # `python -m train.evaluate --out DIR` from the committed models and gains gives the
    # committed numbers bitwise (the station ids, first and fast: the cheapest to play in
    # full; the fast one with its paired comparison over 64 episodes): every policy there is
    # evaluated in the core's fixed order (tests/test_reproducible.py: on any CPU).
    pytest.importorskip("stable_baselines3")

    fresh = evaluate.main(["--out", str(tmp_path), "--env", env_id])["envs"][env_id]
    committed = json.loads((RESULTS / "summary.json").read_text())["envs"][env_id]
    assert set(fresh["policies"]) == set(committed["policies"])
    for name, p in fresh["policies"].items():
        c = committed["policies"][name]
        for key in ("metric", "energy_j", "reward", "metric_per_episode"):
            assert p[key] == c[key], (name, key)
    assert fresh["best_learned"] == committed["best_learned"]
    assert fresh["best_classical"] == committed["best_classical"]
    pair, committed_pair = fresh["paired"], committed["paired"]
    assert pair == committed_pair
    assert (tmp_path / "summary.json").exists() and (tmp_path / "metric_per_episode.png").exists()


def test_the_long_job_trains_every_committed_model_as_its_run_json_says():
    from train.main import long_configs
    from train.train import hyperparameters

    configs = long_configs("out", False)
    runs = sorted(p.parent.name for p in RESULTS.glob("*/run.json"))
    # A run chosen among checkpoints trains under the name it was chosen from.
    selected = {
        json.loads((RESULTS / r / "run.json").read_text())["selected"]["from"]: r
        for r in runs
        if "selected" in json.loads((RESULTS / r / "run.json").read_text())
    }
    assert selected  # the station run is one
    assert sorted(selected.get(c.name, c.name) for c in configs) == runs
    for c in configs:
        run = json.loads((RESULTS / selected.get(c.name, c.name) / "run.json").read_text())
        assert c.resolved_env_id == run["env_id"]
        assert (c.timesteps, c.seed, c.algo) == (run["timesteps"], run["seed"], run["algorithm"])
        assert json.loads(json.dumps(hyperparameters(c))) == run["hyperparameters"], c.name
        assert (c.residual, c.residual_base_gains) == (
            run.get("residual", 0.0),
            run.get("residual_base_gains"),
        ), c.name
        base = run.get("residual_base_run")
        assert c.residual_base_run == (str(Path("out") / base) if base else ""), c.name
        if c.name in selected:
            assert c.checkpoint_freq > 0, c.name


def test_the_readme_training_table_is_written_from_the_committed_summary():
    from train import report

    readme = (Path(__file__).parents[1] / "README.md").read_text()
    begin, end = "<!-- training-table:begin -->\n", "<!-- training-table:end -->"
    block = readme[readme.index(begin) + len(begin) : readme.index(end)].strip()
    summary = json.loads((RESULTS / "summary.json").read_text())
    assert block == report.block(summary).strip()
