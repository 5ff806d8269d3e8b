"""The physics kernel: ``kernel="auto"`` (four envs per SIMD pack) gives every env the bits of
``kernel="scalar"`` through the vector env and the SB3 VecEnv, and a bad ``kernel`` is a clear
error."""

from __future__ import annotations

import pickle

import numpy as np
import pytest

from waveglider.errors import InvalidInputError
from waveglider.vector import WaveGliderVectorEnv

IDS = ["WaveGlider-v0", "WaveGliderWings-v1", "WaveGliderWaypoint-v0", "WaveGliderStation-v0"]


def rollout(env_id: str, kernel: str, n: int = 7, steps: int = 24) -> list[np.ndarray]:
    """Every observation, reward and flag of a seeded run with short episodes."""
    venv = WaveGliderVectorEnv(
        n, env_id=env_id, kernel=kernel, num_threads=2, max_episode_steps=5 + n % 3
    )
    obs, _ = venv.reset(seed=3)
    out = [obs.copy()]
    rng = np.random.default_rng(1)
    for _ in range(steps):
        action = rng.uniform(-1, 1, venv.action_space.shape).astype(np.float32)
        obs, reward, terminated, truncated, _ = venv.step(action)
        out += [obs.copy(), reward.copy(), terminated.copy(), truncated.copy()]
    venv.close()
    return out


@pytest.mark.parametrize("env_id", IDS)
def test_the_lane_kernel_is_bitwise_the_scalar_kernel(env_id):
    packed, scalar = rollout(env_id, "auto"), rollout(env_id, "scalar")
    assert len(packed) == len(scalar)
    for a, b in zip(packed, scalar, strict=True):
        assert a.dtype == b.dtype
        assert a.tobytes() == b.tobytes()


def test_sb3_vecenv_kernels_agree_bit_for_bit():
    pytest.importorskip("stable_baselines3")
    from waveglider.sb3 import WaveGliderVecEnv

    runs = []
    for kernel in ("auto", "scalar"):
        venv = WaveGliderVecEnv(5, kernel=kernel, seed=2, max_episode_steps=4)
        assert venv.kernel == kernel
        obs = [venv.reset()]
        rng = np.random.default_rng(0)
        for _ in range(10):
            o, r, d, infos = venv.step(rng.uniform(-1, 1, (5, 3)).astype(np.float32))
            obs += [o, r, d]
            obs += [i["terminal_observation"] for i in infos if "terminal_observation" in i]
        runs.append(obs)
        venv.close()
    for a, b in zip(*runs, strict=True):
        assert np.asarray(a).tobytes() == np.asarray(b).tobytes()


def test_kernel_is_reported_and_survives_pickling():
    venv = WaveGliderVectorEnv(4, kernel="scalar")
    assert (venv.kernel, venv.kernel_resolved) == ("scalar", "scalar")
    auto = WaveGliderVectorEnv(4)
    assert auto.kernel == "auto"
    isa, width = auto.kernel_resolved.split(" x")
    assert isa in ("avx2", "portable") and width == "4"
    venv.reset(seed=0)
    copy = pickle.loads(pickle.dumps(venv))
    assert copy.kernel == "scalar"


@pytest.mark.parametrize("bad", ["simd", "AUTO", 4])
def test_a_bad_kernel_names_the_argument_the_choices_and_the_value(bad):
    with pytest.raises(InvalidInputError, match=r"kernel must be 'auto' or 'scalar', got"):
        WaveGliderVectorEnv(2, kernel=bad)
    pytest.importorskip("stable_baselines3")
    from waveglider.sb3 import WaveGliderVecEnv

    with pytest.raises(InvalidInputError, match=repr(bad) if isinstance(bad, str) else str(bad)):
        WaveGliderVecEnv(2, kernel=bad)


def test_the_portable_fallback_is_chosen_by_the_environment_and_gives_the_same_bits():
    """``WAVEGLIDER_ISA=portable`` (read once per process) makes ``auto`` run the portable
    lane build, as on a CPU without AVX2; its envs equal the scalar kernel's."""
    import os
    import subprocess
    import sys

    script = (
        "import numpy as np\n"
        "from waveglider.vector import WaveGliderVectorEnv\n"
        "out = []\n"
        "for k in ('auto', 'scalar'):\n"
        "    v = WaveGliderVectorEnv(5, kernel=k, max_episode_steps=4)\n"
        "    o, _ = v.reset(seed=1)\n"
        "    rng = np.random.default_rng(0)\n"
        "    rows = [o]\n"
        "    for _ in range(9):\n"
        "        o, r, *_ = v.step(rng.uniform(-1, 1, (5, 3)).astype(np.float32))\n"
        "        rows += [o, r]\n"
        "    out.append(b''.join(x.tobytes() for x in rows))\n"
        "    resolved = v.kernel_resolved if k == 'auto' else None\n"
        "    if resolved: print(resolved)\n"
        "print(out[0] == out[1])\n"
    )
    env = {**os.environ, "WAVEGLIDER_ISA": "portable"}
    done = subprocess.run(
        [sys.executable, "-c", script], env=env, capture_output=True, text=True, check=True
    )
    assert done.stdout.split() == ["portable", "x4", "True"], done.stdout + done.stderr
