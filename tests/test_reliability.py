"""Reliability: property tests through the bindings, determinism across processes, thread
counts and batch splits, state round trips and pickling, the panic boundary, error paths."""

from __future__ import annotations

import copy
import math
import pickle
import subprocess
import sys
import textwrap

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import waveglider
from waveglider import (
    ConfigError,
    InternalError,
    InvalidInputError,
    ResetNeededError,
    Simulator,
    WaveGliderError,
)
from waveglider.env import WaveGliderEnv
from waveglider.vector import WaveGliderVectorEnv

FLOATS = st.floats(allow_nan=True, allow_infinity=True, width=32)


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.lists(st.lists(FLOATS, min_size=3, max_size=3), min_size=1, max_size=6))
def test_any_action_sequence_gives_finite_observations_or_a_named_error(actions):
    env = WaveGliderEnv(max_episode_steps=6)
    env.reset(seed=0)
    for a in actions:
        a = np.asarray(a, np.float32)
        if not np.all(np.isfinite(a)):
            index = int(np.flatnonzero(~np.isfinite(a))[0])
            with pytest.raises(InvalidInputError, match=rf"action\[{index}\]"):
                env.step(a)
            continue
        obs, reward, terminated, truncated, _ = env.step(a)
        assert env.observation_space.contains(obs) and math.isfinite(reward)
        if terminated or truncated:
            break


VEHICLE_FIELDS = {
    "wing": ["chord_m", "span_m", "mass_kg", "area_factor", "hinge_chord_fraction"],
    "hull": ["reserve_buoyancy_kg", "strip_slices", "buoyancy_model"],
    "joint": ["limit_deg", "stop_stiffness_n_m_rad", "friction_n_m_s_rad", "nonsense"],
    "sea": ["amplitude_m", "frequency_rad_s", "wavenumber_rad_m"],
    "propeller": ["max_thrust_n", "efficiency"],
}
VALUES = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True),
    st.integers(-10, 10_000),
    st.sampled_from(["plane", "strip", "dispersion", "x", ""]),
    st.booleans(),
    st.none(),
    st.lists(st.floats(-1, 1), max_size=3),
)


@st.composite
def vehicle_dicts(draw):
    section = draw(st.sampled_from(sorted(VEHICLE_FIELDS)))
    key = draw(st.sampled_from(VEHICLE_FIELDS[section]))
    return {section: {key: draw(VALUES)}}


@settings(max_examples=80, deadline=None)
@given(vehicle_dicts())
def test_any_config_dict_builds_and_runs_or_raises_a_typed_error(config):
    try:
        sim = Simulator(config)
    except (ConfigError, InvalidInputError) as err:
        assert isinstance(err, ValueError) and str(err)
        return
    # An accepted configuration runs: no divergence, and inside the physical envelope.
    log = sim.run(0.5, sample_every=0.1, thrust=sim.config["propeller"]["max_thrust_n"])
    assert all(np.all(np.isfinite(v)) for v in log.values())
    speed = np.sqrt(log["u"] ** 2 + log["v"] ** 2 + log["w"] ** 2)
    assert speed.max() <= waveglider.ENVELOPE["max_speed_m_s"]
    assert np.abs(log["z"]).max() <= waveglider.ENVELOPE["max_depth_m"]


ROLLOUT = textwrap.dedent(
    """
    import hashlib, sys
    import numpy as np
    from waveglider.vector import WaveGliderVectorEnv
    threads, sizes = int(sys.argv[1]), [int(s) for s in sys.argv[2].split(",")]
    total = sum(sizes)
    actions = np.random.default_rng(7).uniform(-1, 1, (9, total, 3)).astype(np.float32)
    rows = [[] for _ in range(total)]
    start = 0
    for n in sizes:
        venv = WaveGliderVectorEnv(n, num_threads=threads, max_episode_steps=5)
        obs, _ = venv.reset(seed=100 + start)  # env i of the whole set always gets 100 + i
        for i in range(n):
            rows[start + i].append(obs[i].tobytes())
        for t in range(9):
            obs, rewards, *_ = venv.step(actions[t, start:start + n])
            for i in range(n):
                rows[start + i] += [obs[i].tobytes(), rewards[i].tobytes()]
        start += n
    print(hashlib.sha256(b"".join(b"".join(r) for r in rows)).hexdigest())
    """
)


def rollout_digest(threads: int, sizes: str) -> str:
    """SHA-256 of six envs' trajectories, computed in a fresh interpreter."""
    out = subprocess.run(
        [sys.executable, "-c", ROLLOUT, str(threads), sizes],
        check=True,
        capture_output=True,
        text=True,
    )
    return out.stdout.strip()


def test_bitwise_identical_across_processes_threads_batch_sizes_and_splits():
    reference = rollout_digest(1, "6")
    assert rollout_digest(1, "6") == reference  # another process, same everything
    for threads, sizes in [(2, "6"), (8, "6"), (2, "2,4"), (1, "1,1,1,1,1,1"), (8, "5,1")]:
        assert rollout_digest(threads, sizes) == reference, (threads, sizes)


def test_env_state_round_trips_bitwise_including_the_rng():
    env = WaveGliderEnv(max_episode_steps=4)
    env.reset(seed=5)
    env.step(np.full(3, 0.3, np.float32))
    state = env.get_state()
    after = [env.step(np.full(3, -0.2, np.float32))[0].tobytes() for _ in range(3)]
    after.append(env.reset()[0].tobytes())  # the next episode's draws come from the RNG
    other = WaveGliderEnv(max_episode_steps=4)
    other.set_state(state)
    again = [other.step(np.full(3, -0.2, np.float32))[0].tobytes() for _ in range(3)]
    again.append(other.reset()[0].tobytes())
    assert after == again
    assert env.get_state() == other.get_state()


@pytest.mark.parametrize("clone", ["pickle", "cloudpickle", "deepcopy"])
def test_env_pickles_and_copies_bitwise(clone):
    env = WaveGliderEnv(energy_weight=0.1, vehicle={"joint": {"limit_deg": 25}})
    env.reset(seed=3)
    env.step(np.zeros(3, np.float32))
    if clone == "pickle":
        twin = pickle.loads(pickle.dumps(env))
    elif clone == "cloudpickle":
        cloudpickle = pytest.importorskip("cloudpickle")
        twin = cloudpickle.loads(cloudpickle.dumps(env))
    else:
        twin = copy.deepcopy(env)
    for _ in range(3):
        a, b = env.step(np.ones(3, np.float32)), twin.step(np.ones(3, np.float32))
        assert a[0].tobytes() == b[0].tobytes() and a[1] == b[1]
    assert twin.unwrapped._core.energy_weight == 0.1


def test_subproc_vec_env_runs_pickled_envs():
    pytest.importorskip("stable_baselines3")
    from stable_baselines3.common.vec_env import SubprocVecEnv

    venv = SubprocVecEnv([lambda: WaveGliderEnv(max_episode_steps=3)] * 2, start_method="fork")
    venv.seed(0)
    obs = venv.reset()
    assert obs.shape == (2, 22)
    _, rewards, dones, _ = venv.step(np.zeros((2, 3), np.float32))
    assert np.all(np.isfinite(rewards)) and not dones.any()
    venv.close()


def test_a_rust_panic_is_an_exception_not_an_abort():
    with pytest.raises(InternalError, match="deliberate panic"):
        waveglider._core._panic_for_tests()
    assert issubclass(InternalError, WaveGliderError) and issubclass(InternalError, RuntimeError)
    assert Simulator().run(0.1)["t"][-1] == pytest.approx(0.1)  # the interpreter goes on


@pytest.mark.parametrize(
    ("call", "error", "match"),
    [
        (
            lambda: waveglider.hydrostatics((0, 0, math.nan), (0, 0, 0), 0.0),
            InvalidInputError,
            r"position\[2\]",
        ),
        (
            lambda: waveglider.hydrostatics((0, 0, 0), (0, 0, 0), math.inf),
            InvalidInputError,
            "surface_z",
        ),
        (
            lambda: waveglider.hydrostatics((0, 0, 0), (0, 0, 0), 0.0, {"hull": {"x": 1}}),
            ConfigError,
            r"hull\.x",
        ),
        (lambda: Simulator(42), InvalidInputError, "config"),
        (lambda: Simulator({"wing": 3}), ConfigError, "wing"),
        (lambda: Simulator({1: 2}), ConfigError, "string keys"),
        (lambda: Simulator({"joint": {"limit_deg": object()}}), ConfigError, "limit_deg"),
        (lambda: setattr(Simulator(), "dynamics", "euler"), InvalidInputError, "dynamics"),
        (
            lambda: Simulator().set_state({**Simulator().state, "attitude_wxyz": (2, 0, 0, 0)}),
            InvalidInputError,
            "unit quaternion",
        ),
        (
            lambda: Simulator().set_state({**Simulator().state, "joints": "ab"}),
            InvalidInputError,
            "joints",
        ),
        (
            lambda: Simulator().set_state({**Simulator().state, "time": math.nan}),
            InvalidInputError,
            "finite",
        ),
        (lambda: Simulator().run(1.0, sample_every=0.0), InvalidInputError, "sample_every"),
        (lambda: Simulator().step(thrust=math.nan), InvalidInputError, "thrust"),
        (lambda: waveglider._core.Batch(0), InvalidInputError, "num_envs"),
        (lambda: WaveGliderVectorEnv(2).reset(seed=[1, 5]), InvalidInputError, "consecutive"),
        (lambda: WaveGliderVectorEnv(2).reset(seed=[1]), InvalidInputError, "2 entries"),
        (
            lambda: WaveGliderVectorEnv(2).reset(options={"reset_mask": np.ones(3, bool)}),
            InvalidInputError,
            "reset_mask",
        ),
        (lambda: WaveGliderVectorEnv(2, render_mode="human"), InvalidInputError, "render_mode"),
        (lambda: WaveGliderEnv(amplitude_range_m=0.2), InvalidInputError, "amplitude_range_m"),
        (lambda: WaveGliderEnv(energy_weight="a lot"), InvalidInputError, "energy_weight"),
        (lambda: WaveGliderEnv().reset(seed=2**64), InvalidInputError, "seed"),
        (
            lambda: WaveGliderEnv().reset(options={"amplitude": "big"}),
            InvalidInputError,
            "amplitude",
        ),
        (lambda: WaveGliderEnv().set_state({"sim": {}}), InvalidInputError, "missing key"),
    ],
)
def test_every_error_path_names_its_cause(call, error, match):
    with pytest.raises(error, match=match):
        call()


def test_run_refuses_absurd_sample_counts():
    with pytest.raises(InvalidInputError, match="samples"):
        Simulator().run(1e9, sample_every=1e-3)


def test_sb3_step_wait_without_actions():
    pytest.importorskip("stable_baselines3")
    from waveglider.sb3 import WaveGliderVecEnv

    venv = WaveGliderVecEnv(2, seed=0)
    venv.reset()
    with pytest.raises(InvalidInputError, match="step_async"):
        venv.step_wait()
    with pytest.raises(InvalidInputError, match="shape"):
        venv.step_async(np.zeros((3, 3)))
    with pytest.raises(ResetNeededError):
        WaveGliderEnv().step(np.zeros(3))
