"""Faults an adversarial user provokes: interrupts, memory, concurrent use, bad counts and
seeds, configurations at the edge of validity, bad states. Every test is independent of the
machine's load: interrupts are real signals sent to calls that would run for minutes, and
the assertions are that the call stopped early (by a wide margin) and left a usable object,
never how fast it stopped."""

from __future__ import annotations

import math
import os
import signal
import subprocess
import sys
import textwrap
import threading
import time

import numpy as np
import pytest

import waveglider
from waveglider import (
    ConcurrentUseError,
    ConfigError,
    InvalidInputError,
    OutOfMemoryError,
    Simulator,
    _core,
)
from waveglider.env import WaveGliderEnv
from waveglider.vector import WaveGliderVectorEnv

needs_sigint = pytest.mark.skipif(
    not hasattr(signal, "setitimer"), reason="POSIX signals and timers"
)


@pytest.fixture(autouse=True)
def python_handles_ctrl_c():
    """Python's own Ctrl-C handler for each test, whatever the process inherited: a shell's
    background job starts with SIGINT ignored, Python then installs no handler, and a test
    that waits for a KeyboardInterrupt would run its 25-minute step to the end."""
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    yield
    signal.signal(signal.SIGINT, previous)


def send_sigint_after(seconds: float) -> threading.Timer:
    """A real SIGINT to this process after ``seconds`` (handled by the main thread)."""
    timer = threading.Timer(seconds, os.kill, (os.getpid(), signal.SIGINT))
    timer.start()
    return timer


# ---------------------------------------------------------------- interrupts


@needs_sigint
def test_ctrl_c_stops_a_long_step_at_a_completed_physics_step():
    sim = Simulator()
    steps = 10**9  # about 25 minutes of work
    timer = send_sigint_after(0.3)
    start = time.monotonic()
    with pytest.raises(KeyboardInterrupt):
        sim.step(steps)
    elapsed = time.monotonic() - start
    timer.join()
    done = round(sim.time / sim.dt)
    assert 0 < done < steps // 10 and elapsed < 120
    # The object is consistent: bitwise where an uninterrupted run of as many steps is.
    reference = Simulator()
    reference.step(done)
    assert sim.state == reference.state
    sim.step(10)
    assert sim.time == pytest.approx((done + 10) * sim.dt)


@needs_sigint
def test_ctrl_c_stops_a_long_run_and_the_simulator_goes_on():
    sim = Simulator()
    timer = send_sigint_after(0.3)
    with pytest.raises(KeyboardInterrupt):
        sim.run(1e6, sample_every=10.0)  # 10⁹ physics steps
    timer.join()
    t = sim.time
    assert 0 < t < 1e5
    log = sim.run(0.1)
    assert log["t"][0] == t and np.all(np.isfinite(log["x"]))


@needs_sigint
def test_ctrl_c_undoes_a_long_batch_step():
    # One batch step: 300 envs × 2500 physics steps of 0.1 ms on one thread (about a second;
    # the interrupt is checked between chunks of 3 envs).
    n = 300
    venv = WaveGliderVectorEnv(n, num_threads=1, max_episode_steps=5, physics_dt=1e-4)
    actions = np.full((n, 3), 0.3, np.float32)
    venv.reset(seed=4)
    timer = send_sigint_after(0.2)
    with pytest.raises(KeyboardInterrupt):
        venv.step(actions)
    timer.join()
    # Undone: the next step is the first step after the reset, bitwise.
    obs, rewards, *_ = venv.step(actions)
    venv.reset(seed=4)
    obs_again, rewards_again, *_ = venv.step(actions)
    assert obs.tobytes() == obs_again.tobytes()
    assert rewards.tobytes() == rewards_again.tobytes()


@needs_sigint
def test_ctrl_c_undoes_a_long_env_step():
    # A 10 s control period of 10 µs physics steps: one env step is 10⁶ physics steps.
    env = WaveGliderEnv(physics_dt=1e-5, control_dt=10.0)
    env.reset(seed=1)
    before = env.get_state()
    timer = send_sigint_after(0.3)
    with pytest.raises(KeyboardInterrupt):
        env.step(np.zeros(3, np.float32))
    timer.join()
    assert env.get_state() == before


CLI_RUN = textwrap.dedent(
    """
    import sys
    from waveglider.cli import main
    print("started", flush=True)
    sys.exit(main(["cases", "--case", "nominal", "--duration", "30000", "--dt", "0.001",
                   "--out", sys.argv[1], "--no-progress"]))
    """
)


@needs_sigint
def test_ctrl_c_ends_the_command_line_with_the_documented_code(tmp_path):
    child = subprocess.Popen(
        [sys.executable, "-c", CLI_RUN, str(tmp_path / "out")],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    assert child.stdout.readline().strip() == "started"
    time.sleep(1.0)  # into the 30 000 s run (minutes of work), whatever the load
    child.send_signal(signal.SIGINT)
    _, err = child.communicate(timeout=120)
    assert child.returncode == 130, err
    assert "interrupted" in err


# ---------------------------------------------------------------- memory

UNDER_RLIMIT = textwrap.dedent(
    """
    import resource, sys
    limit = 2 * 2**30
    resource.setrlimit(resource.RLIMIT_AS, (limit, limit))
    import waveglider
    from waveglider.vector import WaveGliderVectorEnv
    try:
        WaveGliderVectorEnv(2**20)
    except MemoryError as err:
        print("batch", type(err).__name__, err)
    try:
        waveglider.Simulator().run(9e3, sample_every=1e-3)
    except MemoryError as err:
        print("record", type(err).__name__, err)
    print("alive", waveglider.Simulator().run(0.01)["t"][-1])
    """
)


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="RLIMIT_AS")
def test_oversized_batches_and_records_raise_memory_error_with_the_size():
    out = subprocess.run(
        [sys.executable, "-c", UNDER_RLIMIT],
        check=False,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert out.returncode == 0, out.stderr
    lines = out.stdout.splitlines()
    batch = next(line for line in lines if line.startswith("batch"))
    record = next(line for line in lines if line.startswith("record"))
    assert "OutOfMemoryError" in batch and "bytes asked for" in batch and "1048576" in batch
    assert "OutOfMemoryError" in record and "9000001 samples" in record
    assert lines[-1].startswith("alive")


def test_counts_beyond_the_documented_maxima_are_refused_by_name():
    with pytest.raises(InvalidInputError, match=r"num_envs must be an integer in \[1, 1048576\]"):
        WaveGliderVectorEnv(waveglider.MAX_ENVS + 1)
    with pytest.raises(InvalidInputError, match="samples"):
        Simulator().run(1e9, sample_every=1e-3)
    assert issubclass(OutOfMemoryError, MemoryError)


# ---------------------------------------------------------------- bad counts and seeds


@pytest.mark.parametrize(
    ("call", "name"),
    [
        (lambda: Simulator().step(-1), "n"),
        (lambda: Simulator().step(2.5), "n"),
        (lambda: Simulator().step(True), "n"),
        (lambda: Simulator().step("3"), "n"),
        (lambda: _core.Batch(-1), "num_envs"),
        (lambda: _core.Batch(2, -1), "num_threads"),
        (lambda: WaveGliderVectorEnv(-3), "num_envs"),
        (lambda: WaveGliderVectorEnv(2.5), "num_envs"),
        (lambda: _core.Env().reset(-1), "seed"),
        (lambda: _core.Env().reset(2**64), "seed"),
        (lambda: _core.Batch(2).reset(-5), "seed"),
        (lambda: WaveGliderEnv().reset(seed=-1), "seed"),
        (lambda: WaveGliderVectorEnv(2).reset(seed=-1), "seed"),
    ],
)
def test_negative_and_non_integer_counts_and_seeds_name_the_argument(call, name):
    with pytest.raises(InvalidInputError, match=rf"^{name} must be an integer") as info:
        call()
    assert not isinstance(info.value, OverflowError | TypeError)


def test_numpy_integers_are_counts_and_seeds():
    sim = Simulator()
    sim.step(np.int64(5))
    assert sim.time == pytest.approx(0.005)
    venv = WaveGliderVectorEnv(np.int32(2))
    obs, _ = venv.reset(seed=np.uint64(3))
    assert obs.shape == (2, 22)


# ---------------------------------------------------------------- configurations


def test_numpy_numbers_are_accepted_in_configs():
    config = {
        "hull": {"strip_slices": np.int64(20), "buoyancy_model": np.str_("strip")},
        "joint": {"limit_deg": np.float32(30.0)},
        "wing": {"hinge_m": np.array([0.0, 0.305, 0.35])},
        "sea": {"amplitude_m": np.float64(0.2)},
    }
    resolved = waveglider.resolve_config(config)
    assert resolved["hull"]["strip_slices"] == 20
    assert resolved["joint"]["limit_deg"] == 30.0
    assert resolved["wing"]["hinge_m"] == [0.0, 0.305, 0.35]


def test_enum_like_fields_list_their_allowed_values():
    with pytest.raises(ConfigError, match=r"hull.buoyancy_model.*`plane`.*`strip`"):
        Simulator({"hull": {"buoyancy_model": "box"}})
    with pytest.raises(ConfigError, match=r"sea.wavenumber_rad_m.*\"dispersion\""):
        Simulator({"sea": {"wavenumber_rad_m": "deep"}})
    with pytest.raises(InvalidInputError, match=r"wavenumber_rad_m.*'dispersion'"):
        WaveGliderEnv(wavenumber_rad_m="deep")


def test_large_numbers_are_printed_in_scientific_notation():
    with pytest.raises(ConfigError, match=r"must be in \[0, 1e6\], got 2e6"):
        Simulator({"hull": {"linear_damping": [2e6, 15, 15, 5, 10, 10]}})


@pytest.mark.parametrize(
    ("config", "dt", "field", "bound"),
    [
        # The diverging configurations, each now refused with its bound.
        (None, 0.025, "dt", "stiffest mode"),
        (None, 0.05, "dt", "stiffest mode"),
        ({"joint": {"stop_stiffness_n_m_rad": 1e7}}, 0.001, "dt", "stiffest mode"),
        ({"joint": {"stop_damping_n_m_s_rad": 1e5}}, 0.001, "dt", "stiffest mode"),
        ({"wing": {"mass_kg": 0.01}}, 0.001, "dt", "stiffest mode"),
        ({"wing": {"area_factor": 100.0}}, 0.001, "joint.stop_stiffness_n_m_rad", "hold"),
        ({"propeller": {"max_thrust_n": 1e4}}, 0.001, "propeller.max_thrust_n", "envelope"),
    ],
)
def test_configurations_that_used_to_diverge_are_refused_with_the_bound(config, dt, field, bound):
    with pytest.raises(ConfigError, match=rf"`{field}` must be in .*{bound}"):
        Simulator(config, dt=dt)


def test_the_presets_run_at_their_documented_steps():
    for preset in ("default", "paper-literal"):
        for dt in (0.0005, 0.001, 0.002):
            Simulator(preset, dt=dt)
    WaveGliderEnv()  # 2 ms


# ---------------------------------------------------------------- states


@pytest.mark.parametrize(
    ("key", "value", "name"),
    [
        ("limits", [2.0, 0.1], r"state.limits\[0\]"),
        ("thrust", 5.0, "state.thrust"),
        ("thrust", -0.1, "state.thrust"),
        ("attitude_wxyz", (2.0, 0.0, 0.0, 0.0), "attitude_wxyz"),
        ("twist", [11.0, 0, 0, 0, 0, 0], "hull speed"),
        ("twist", [0, 0, 0, 25.0, 0, 0], "hull angular rate"),
        ("joint_rates", [0.0, 600.0], "joint rate"),
        ("joints", [0.0, 4.0], "joint angle"),
        ("position", (0.0, 0.0, 3000.0), "depth"),
        ("propeller_energy", -1.0, "state.propeller_energy"),
        ("joint_rates", [0.0, math.nan], r"state.joint_rates\[1\]"),
        ("command_thrust", 3.0, "thrust"),
        ("command_limits", [0.0, 2.0], r"limits\[1\]"),
    ],
)
def test_bad_states_name_the_value_and_change_nothing(key, value, name):
    sim = Simulator()
    sim.step(50)
    good = sim.state
    bad = dict(good, **{key: value})
    with pytest.raises(InvalidInputError, match=name):
        sim.set_state(bad)
    assert sim.state == good
    env = WaveGliderEnv()
    env.reset(seed=0)
    saved = env.get_state()
    bad_env = dict(saved, sim=dict(saved["sim"], **{key: value}))
    with pytest.raises(InvalidInputError, match=name):
        env.set_state(bad_env)
    assert env.get_state() == saved


def test_reset_refuses_velocities_outside_the_envelope():
    with pytest.raises(InvalidInputError, match="hull speed"):
        Simulator().reset(velocity=(30.0, 0, 0, 0, 0, 0, 0, 0))


# ---------------------------------------------------------------- actions


def test_finite_float64_actions_beyond_float32_are_clipped_like_any_other():
    def last_obs(action):
        env = WaveGliderEnv()
        env.reset(seed=5)
        for _ in range(2):
            obs = env.step(action)[0]
        return obs.tobytes()

    assert last_obs(np.array([1e300, -1e300, 5e38])) == last_obs(np.array([1.0, -1.0, 1.0]))
    env = WaveGliderEnv()
    env.reset(seed=5)
    with pytest.raises(InvalidInputError, match=r"action\[0\] must be finite"):
        env.step(np.array([np.inf, 0.0, 0.0]))


# ---------------------------------------------------------------- concurrent use


def test_an_object_in_use_gives_a_clear_error():
    sim = Simulator()
    seen = []

    class Sneaky:
        """A number whose conversion calls back into the simulator being set."""

        def __float__(self):
            try:
                sim.step(1)
            except ConcurrentUseError as err:
                seen.append(err)
            return 0.0

    state = sim.state
    state["thrust"] = Sneaky()
    sim.set_state(state)
    assert seen and "in use by another thread" in str(seen[0])
    assert isinstance(seen[0], RuntimeError)


def test_one_env_stepped_from_two_threads_gives_a_clear_error():
    env = _core.Env()
    env.reset(0)
    errors: list[BaseException] = []
    stop = threading.Event()

    def hammer():
        while not stop.is_set():
            try:
                env.step(np.zeros(3, np.float32))
            except ConcurrentUseError as err:
                errors.append(err)
            except waveglider.ResetNeededError:
                env.reset(0)

    threads = [threading.Thread(target=hammer) for _ in range(2)]
    for t in threads:
        t.start()
    deadline = time.monotonic() + 60
    while not errors and time.monotonic() < deadline:
        time.sleep(0.01)
    stop.set()
    for t in threads:
        t.join()
    # Two threads stepping one env collide within a few hundred steps (each step releases
    # the GIL while the physics runs); when they do, the error says what happened.
    assert errors, "no collision in 60 s"
    assert "in use by another thread" in str(errors[0])


# ---------------------------------------------------------------- exceptions


def test_every_exception_class_is_exported_created_once_and_picklable():
    import pickle

    from waveglider import errors

    for name in errors.__all__:
        cls = getattr(errors, name)
        assert cls is getattr(waveglider, name) is getattr(_core, name)
        assert issubclass(cls, waveglider.WaveGliderError)
        assert cls.__module__ == "waveglider.errors" and cls.__doc__
        again = pickle.loads(pickle.dumps(cls("message")))
        assert type(again) is cls and str(again) == "message"


@pytest.mark.parametrize(
    ("call", "name"),
    [
        (lambda: Simulator(dt="fast"), "dt"),
        (lambda: Simulator().step(thrust="x"), "thrust"),
        (lambda: Simulator().step(limits=(0.1,)), "limits"),
        (lambda: Simulator().step(limits=(0.1, "a")), r"limits\[1\]"),
        (lambda: Simulator().run("long"), "duration"),
        (lambda: Simulator().run(1.0, sample_every=[0.1]), "sample_every"),
        (lambda: Simulator().reset(position=(0, 0)), "position"),
        (lambda: Simulator().reset(rpy="abc"), "rpy"),
        (lambda: Simulator().reset(velocity=[0] * 7), "velocity"),
        (lambda: Simulator().reset(time=True), "time"),
        (lambda: waveglider.hydrostatics((0, 0, 0), (0, 0, 0), "x"), "surface_z"),
    ],
)
def test_an_argument_of_the_wrong_type_is_named(call, name):
    with pytest.raises(InvalidInputError, match=rf"^{name} must be"):
        call()


def test_numpy_values_are_accepted_as_arguments():
    sim = Simulator(dt=np.float32(0.002))
    sim.reset(position=np.array([0.0, 0.0, 0.05]), time=np.float64(1.0))
    sim.step(np.int16(3), thrust=np.float32(0.5), limits=np.array([0.2, 0.3]))
    assert sim.time == pytest.approx(1.006)


def test_integer_ranges_are_readable():
    with pytest.raises(InvalidInputError, match=r"n must be an integer in \[0, 1e10\], got -1"):
        Simulator().step(-1)
    with pytest.raises(InvalidInputError, match=r"seed must be an integer in \[0, 2\^64 − 1\]"):
        _core.Env().reset(-1)


@pytest.mark.parametrize("env_id", waveglider._core.env_ids())
@pytest.mark.parametrize("mode", ["single", "sync", "vector_entry_point"])
def test_an_unknown_keyword_is_a_type_error_and_a_config_error_naming_it(env_id, mode):
    import gymnasium as gym

    from waveglider.errors import ConfigError, UnknownArgumentError

    with pytest.raises(TypeError) as caught:
        if mode == "single":
            gym.make(env_id, frameskip=4)
        else:
            gym.make_vec(env_id, num_envs=2, vectorization_mode=mode, frameskip=4)
    error = caught.value
    # Gymnasium may re-raise with the env's kwargs appended; the type and the wording stay.
    assert isinstance(error, UnknownArgumentError | ConfigError) or isinstance(
        error.__cause__, UnknownArgumentError
    ), repr(error)
    assert "unexpected keyword argument 'frameskip'" in str(error)
    assert isinstance(error, ConfigError | ValueError) or isinstance(error.__cause__, ConfigError)
