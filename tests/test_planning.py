"""The planner that knows the sea (waveglider.planning) and the core's verbs it stands on:
Batch.copy_state and Batch.rollout."""

from __future__ import annotations

import numpy as np
import pytest

from train import harness
from waveglider.errors import InvalidInputError
from waveglider.planning import Planner, stop_grid
from waveglider.vector import WaveGliderVectorEnv

ENV = "WaveGliderWings-v2"


def stepped(n: int, steps: int, seed: int = 5, env_id: str = ENV) -> WaveGliderVectorEnv:
    venv = WaveGliderVectorEnv(n, env_id=env_id, num_threads=1)
    venv.reset(seed=seed)
    rng = np.random.default_rng(seed)
    for _ in range(steps):
        venv.step(rng.uniform(-1, 1, (n, venv.action_space.shape[1])).astype(np.float32))
    return venv


@pytest.mark.parametrize("env_id", [ENV, "WaveGlider-v0", "WaveGliderStation-v1"])
def test_the_lane_copy_is_set_state_of_get_state_bitwise(env_id):
    source = stepped(3, 6, env_id=env_id)
    lanes = stepped(5, 2, seed=9, env_id=env_id)
    checked = stepped(5, 2, seed=9, env_id=env_id)
    lanes._batch.copy_state(source._batch, 1, [0, 2, 3, 4])
    state = source._batch.get_state(1)
    for lane in (0, 2, 3, 4):
        checked._batch.set_state(lane, state)
    np.testing.assert_array_equal(lanes._batch.observations(), checked._batch.observations())
    rng = np.random.default_rng(0)
    for _ in range(5):
        a = rng.uniform(-1, 1, (5, lanes.action_space.shape[1])).astype(np.float32)
        o1, r1, *_ = lanes.step(a)
        o2, r2, *_ = checked.step(a)
        assert o1.tobytes() == o2.tobytes() and r1.tobytes() == r2.tobytes()


def test_the_stepped_candidates_are_the_same_steps_one_by_one():
    source = stepped(1, 4)
    k, h = 6, 5
    rolled = WaveGliderVectorEnv(k, env_id=ENV, num_threads=2)
    manual = WaveGliderVectorEnv(k, env_id=ENV, num_threads=1)
    for venv in (rolled, manual):
        venv.reset(seed=0)
        venv._batch.copy_state(source._batch, 0)
    actions = np.random.default_rng(1).uniform(-1, 1, (k, h, 2)).astype(np.float32)
    returns, steps, ended = rolled._batch.rollout(actions)
    total = np.zeros(k)
    for t in range(h):
        _, rewards, *_ = manual.step(np.ascontiguousarray(actions[:, t]))
        total += rewards
    assert returns.tobytes() == total.tobytes()
    assert steps.tolist() == [h] * k and not ended.any()
    with pytest.raises(InvalidInputError, match=r"actions: expected shape \(6, horizon ≥ 1, 2\)"):
        rolled._batch.rollout(np.zeros((6, 3, 3), np.float32))
    other = WaveGliderVectorEnv(2, env_id="WaveGlider-v2", num_threads=1)
    with pytest.raises(InvalidInputError, match="source: expected a batch of WaveGliderWings-v2"):
        rolled._batch.copy_state(other._batch, 0)


def test_with_one_candidate_the_planner_plays_exactly_that_candidate():
    action = stop_grid(ENV, [35.0])
    planner = Planner(ENV, parameterisation="grid", grid=action, horizon=2)
    planned = harness.run_held_out(planner, ENV, 3)
    fixed = harness.run_held_out(harness.constant_policy(action[0]), ENV, 3)
    assert [e.reward for e in planned] == [e.reward for e in fixed]
    assert planner.rollouts == 3 * 240


@pytest.mark.parametrize(
    "options",
    [
        {"method": "sampling", "candidates": 5, "horizon": 3},
        {"method": "cem", "candidates": 5, "horizon": 3, "iterations": 2, "elites": 2},
        {"method": "sampling", "candidates": 4, "horizon": 4, "parameterisation": "spline"},
    ],
)
def test_the_planner_is_deterministic_for_a_seed(options):
    def play(seed: int) -> list[float]:
        planner = Planner(ENV, seed=seed, **options)
        return [e.reward for e in harness.run(planner, ENV, 2, max_episode_steps=12)]

    first = play(3)
    assert play(3) == first
    assert play(4) != first


def test_the_planner_that_knows_the_sea_beats_every_fixed_setting():
    # The ceiling is a ceiling: on 4 held-out episodes the stop grid planned 1 s ahead on the
    # true sea beats the best constant setting of the same grid.
    grid = stop_grid(ENV, range(10, 61, 10))
    planner = Planner(ENV, parameterisation="grid", grid=grid, horizon=4)
    planned = np.mean([e.metric for e in harness.run_held_out(planner, ENV, 4)])
    fixed = max(
        np.mean([e.metric for e in harness.run_held_out(harness.constant_policy(a), ENV, 4)])
        for a in grid
    )
    assert planned > 1.1 * fixed, (planned, fixed)


def test_the_planner_that_knows_only_the_spectrum_plans_on_seas_of_its_own():
    # Scored in imagined seas, its choice does not follow the true waves: over 4 held-out
    # episodes it falls below the planner that knows them, it is deterministic for a seed,
    # and it imagines new seas for another seed.
    grid = stop_grid(ENV, range(10, 61, 10))

    def play(knows: str, seed: int = 0) -> list[float]:
        planner = Planner(
            ENV, parameterisation="grid", grid=grid, horizon=4, knows=knows, imagined=2, seed=seed
        )
        return [e.metric for e in harness.run_held_out(planner, ENV, 4)]

    spectrum = play("spectrum")
    assert play("spectrum") == spectrum
    assert play("spectrum", seed=1) != spectrum
    assert np.mean(spectrum) < 0.9 * np.mean(play("sea")), spectrum


@pytest.mark.parametrize(
    ("options", "match"),
    [
        ({"method": "mppi"}, "method must be one of"),
        ({"horizon": 0}, "horizon must be an integer ≥ 1, got 0"),
        ({"candidates": 4, "elites": 5}, r"elites must be in \[1, candidates = 4\], got 5"),
        ({"parameterisation": "grid"}, "grid: parameterisation 'grid' needs"),
        ({"noise": float("nan")}, "noise must be finite"),
        ({"knows": "future"}, "knows must be one of"),
        ({"knows": "spectrum", "imagined": 0}, "imagined must be an integer ≥ 1, got 0"),
    ],
)
def test_bad_planner_options_are_named(options, match):
    with pytest.raises(InvalidInputError, match=match):
        Planner(ENV, **options)


def test_an_unbound_planner_says_what_to_do():
    with pytest.raises(InvalidInputError, match="bind it to the batch"):
        Planner(ENV)(np.zeros((1, 23), np.float32))


def test_entries_taken_from_the_base_are_the_base_policys_action():
    # WaveGlider-v2: the stops planned over a grid, the thrust the base's.
    env_id = "WaveGlider-v2"
    thrust = 0.25

    def base(obs: np.ndarray) -> np.ndarray:
        return np.tile(np.array([0.0, 0.0, thrust], np.float32), (obs.shape[0], 1))

    grid = stop_grid(env_id, [20.0, 40.0])
    planner = Planner(
        env_id, parameterisation="grid", grid=grid, horizon=2, base=base, from_base=[2]
    )
    venv = WaveGliderVectorEnv(3, env_id=env_id, num_threads=1)
    obs, _ = venv.reset(seed=1)
    planner.bind(venv)
    action = planner(obs)
    assert np.all(action[:, 2] == np.float32(thrust))
    assert {tuple(a[:2]) for a in action.tolist()} <= {tuple(g[:2]) for g in grid.tolist()}
    with pytest.raises(InvalidInputError, match="from_base: action entries \\[2\\]"):
        Planner(env_id, from_base=[2])


def test_the_main_jobs_ceiling_subset_reproduces_the_committed_ceiling(tmp_path):
    from train import main

    # The transit ids (the station and waypoint ceilings take a minute an episode).
    result = main.planner_subset(tmp_path, episodes=1, ids=("WaveGliderWings-v2", "WaveGlider-v2"))
    for env_id, entry in result.items():
        assert entry["reproduces_committed"], env_id
        assert entry["metric_per_episode"] == entry["committed_metric_per_episode"]
    assert (tmp_path / "planner.json").exists()


def test_the_spectrum_planner_of_an_env_does_not_depend_on_the_batch():
    # Env 0's imagined seas come from its own stream: alone or first of three, it plays the
    # same episode.
    grid = stop_grid(ENV, (20, 40))

    def play(n: int) -> list[float]:
        planner = Planner(
            ENV, parameterisation="grid", grid=grid, horizon=2, knows="spectrum", imagined=2
        )
        return [e.reward for e in harness.run(planner, ENV, n, max_episode_steps=6)]

    assert play(1)[0] == play(3)[0]


STATION = "WaveGliderStation-v1"


def _station_law():
    from pathlib import Path

    from train.committed import tuned_guidance
    from waveglider import controllers

    tuned = tuned_guidance(Path(harness.__file__).parent / "results")[STATION]
    return controllers.classical_policy(STATION, tuned["gains"])


@pytest.mark.parametrize(
    "row, options",
    [
        ([np.nan] * 4, {}),
        ([0.0] * 4, {"residual": True}),
        ([0.0] * 4, {"residual": True, "hold": 1}),
    ],
)
def test_in_closed_loop_the_base_policys_own_row_plays_exactly_the_base(row, options):
    law = _station_law()
    planner = Planner(
        STATION,
        parameterisation="grid",
        grid=[row],
        horizon=3,
        base=law,
        from_base=[2, 3],
        closed_loop=True,
        **options,
    )
    planned = harness.run(planner, STATION, 2, max_episode_steps=16)
    alone = harness.run(law, STATION, 2, max_episode_steps=16)
    assert [e.reward for e in planned] == [e.reward for e in alone]


def test_a_closed_loop_rollout_is_the_base_policy_stepped_by_hand():
    # Each candidate's return is its stops with the law's thrust and rudder of every step
    # (the law reading that lane's observation), not of the first step held.
    law = _station_law()
    grid = np.array([[0.3, 0.3, np.nan, np.nan], [-0.5, -0.5, np.nan, np.nan]], np.float32)
    planner = Planner(
        STATION, parameterisation="grid", grid=grid, horizon=5, base=law, closed_loop=True
    )
    source = stepped(1, 3, env_id=STATION)
    planner.bind(source)
    planner._source = source._batch
    returns = planner._evaluate(grid[None, :, None, :])[0]
    for c, row in enumerate(grid):
        manual = WaveGliderVectorEnv(1, env_id=STATION, num_threads=1)
        manual.reset(seed=0)
        manual._batch.copy_state(source._batch, 0)
        total = 0.0
        for _ in range(5):
            action = law(manual._batch.observations()).astype(np.float32)
            action[:, :2] = row[:2]
            _, reward, *_ = manual.step(action)
            total += float(reward[0])
        assert returns[c] == total, c
    planner.close()


@pytest.mark.parametrize(
    "options, message",
    [
        ({"closed_loop": True}, "closed_loop: the base policy acting inside the rollout needs"),
        ({"residual": True}, "residual: offsets to the base policy's action"),
        ({"hold": 2}, "hold: the base policy acting after the plan needs closed_loop=True"),
        ({"closed_loop": True, "hold": 9, "horizon": 4}, r"hold must be an integer in \[1, "),
        ({"parameterisation": "grid", "grid": [[np.nan] * 4]}, "grid: NaN entries"),
    ],
)
def test_closed_loop_options_that_do_not_fit_are_refused_by_name(options, message):
    base = None if options == {"closed_loop": True} else _station_law()
    with pytest.raises(InvalidInputError, match=message):
        Planner(STATION, base=base, **options)
