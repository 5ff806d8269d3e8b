"""Throughput of the simulator and the environments, as a table and JSON.

    waveglider bench [--quick] [--json out.json] [--ppo]
    waveglider bench --env ID [ID ...]|all [--num-envs N ...] [--threads T ...]
                     [--kernel scalar|auto ...] [--steps S] [--json out.json] [--ppo]
    python bench/throughput.py ...   (the same)

With ``--env``, the given ids (or every registered id) are measured in one run, each through
its vector env: for each batch size, thread count and kernel, env steps/s, env steps/s per core, physics steps/s per
core, the real-time factor per core (simulated seconds per wall second per core) and the
lane kernel's gain over the scalar one; with ``--ppo``, the env's share of an SB3 PPO run's
wall time on that id (N = 16, torch on one thread).

Measures, on this machine:
- physics steps/s through ``Simulator.step(n)``;
- env steps/s of a single env through ``gymnasium.make``;
- env steps/s of ``WaveGliderVectorEnv`` for several batch sizes and thread counts, and with
  ``copy=False`` (observations written in place) at N = 256;
- env steps/s of the SB3 ``WaveGliderVecEnv`` (when stable-baselines3 is installed);
- the Python-side share of a batched step (wrapper time over the Rust batch's own time),
  with and without ``copy``;
- with ``--ppo``, the environment's share of the wall time of an SB3 PPO run on the native
  VecEnv;
- the two physics kernels side by side (``kernel="scalar"`` and ``"auto"``, the SIMD lanes):
  batched env steps/s per core at N = 16, 64, 256 and 1024 on 1 and 2 threads, their ratio,
  and the physics time per physics step per env amortised over a batch of 256 on one thread
  (with ``--ppo``, the PPO share on each kernel too).

Every figure is the best of several repeats of a fixed number of steps (seeded, random
actions drawn before timing).
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import time
from collections.abc import Callable
from typing import Any

import gymnasium as gym
import numpy as np

import waveglider
from waveglider import _core
from waveglider.vector import WaveGliderVectorEnv


def best_time(run: Callable[[], None], repeats: int) -> float:
    """The fastest of ``repeats`` runs, in seconds."""
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        run()
        times.append(time.perf_counter() - start)
    return min(times)


def physics_steps_per_s(steps: int, repeats: int) -> float:
    sim = waveglider.Simulator()
    sim.step(1000)
    return steps / best_time(lambda: sim.step(steps), repeats)


def single_env_steps_per_s(steps: int, repeats: int) -> float:
    env = gym.make("WaveGlider-v0")
    env.reset(seed=0)
    actions = np.random.default_rng(0).uniform(-1, 1, (steps, 3)).astype(np.float32)

    def run() -> None:
        for a in actions:
            _, _, terminated, truncated, _ = env.step(a)
            if terminated or truncated:
                env.reset()

    return steps / best_time(run, repeats)


def vector_env_steps_per_s(
    num_envs: int,
    threads: int,
    steps: int,
    repeats: int,
    copy: bool = True,
    kernel: str = "auto",
    env_id: str = "WaveGlider-v0",
) -> float:
    venv = WaveGliderVectorEnv(
        num_envs, env_id=env_id, num_threads=threads, copy=copy, kernel=kernel
    )
    venv.reset(seed=0)
    dim = venv.single_action_space.shape[0]
    actions = np.random.default_rng(0).uniform(-1, 1, (steps, num_envs, dim)).astype(np.float32)

    def run() -> None:
        for a in actions:
            venv.step(a)

    return num_envs * steps / best_time(run, repeats)


def physics_us_per_step(kernel: str, num_envs: int, steps: int, repeats: int) -> float:
    """Wall time of the Rust batch's step on one thread, per physics step per env (µs):
    the physics amortised over the batch, with the env's own per-step work included."""
    batch = _core.Batch(num_envs, 1, kernel=kernel)
    batch.reset(0)
    actions = np.random.default_rng(0).uniform(-1, 1, (steps, num_envs, 3)).astype(np.float32)

    def core() -> None:
        for a in actions:
            batch.step(a)

    substeps = round(float(_core.spec("WaveGlider-v0")["control_dt"]) / env_physics_dt())
    return 1e6 * best_time(core, repeats) / (steps * num_envs * substeps)


def kernel_comparison(env_steps: int, repeats: int, rows: list[tuple[str, str]]) -> dict[str, Any]:
    """Both kernels in one run: env steps/s per core and the physics time per step."""
    out: dict[str, Any] = {"lanes": _core.Batch(4, 1).kernel_resolved}
    per_core: dict[str, dict[str, float]] = {"scalar": {}, "auto": {}}
    for n in (16, 64, 256, 1024):
        for threads in (1, 2):
            steps = max(2, int(env_steps * 16 / max(n, 16)))
            key = f"n{n}_t{threads}"
            for kernel in ("scalar", "auto"):
                rate = vector_env_steps_per_s(n, threads, steps, repeats, kernel=kernel)
                per_core[kernel][key] = rate / threads
            ratio = per_core["auto"][key] / per_core["scalar"][key]
            rates = f"{per_core['scalar'][key]:,.0f} / {per_core['auto'][key]:,.0f}"
            rows.append(
                (f"per core, N={n} threads={threads}: scalar / auto", f"{rates}  ({ratio:.2f}x)")
            )
    out["env_steps_per_s_per_core"] = per_core
    out["ratio"] = {k: per_core["auto"][k] / per_core["scalar"][k] for k in per_core["auto"]}
    steps = max(2, env_steps // 16)
    physics = {k: physics_us_per_step(k, 256, steps, repeats) for k in ("scalar", "auto")}
    out["physics_us_per_step_per_env_n256_t1"] = physics
    rows.append(
        (
            "physics µs per physics step per env (N=256, 1 thread): scalar / auto",
            f"{physics['scalar']:.3f} / {physics['auto']:.3f}",
        )
    )
    return out


def python_share(num_envs: int, threads: int, steps: int, repeats: int, copy: bool = True) -> float:
    """1 − (Rust batch step time) / (WaveGliderVectorEnv.step time), same work."""
    venv = WaveGliderVectorEnv(num_envs, num_threads=threads, copy=copy)
    venv.reset(seed=0)
    batch = _core.Batch(num_envs, threads)
    batch.reset(0)
    actions = np.random.default_rng(0).uniform(-1, 1, (steps, num_envs, 3)).astype(np.float32)

    def wrapped() -> None:
        for a in actions:
            venv.step(a)

    def core() -> None:
        for a in actions:
            batch.step(a)

    full, inner = best_time(wrapped, repeats), best_time(core, repeats)
    return max(0.0, 1.0 - inner / full)


def sb3_steps_per_s(num_envs: int, threads: int, steps: int, repeats: int) -> float | None:
    try:
        from waveglider.sb3 import WaveGliderVecEnv
    except ImportError:
        return None
    venv = WaveGliderVecEnv(num_envs, num_threads=threads, seed=0)
    venv.reset()
    actions = np.random.default_rng(0).uniform(-1, 1, (steps, num_envs, 3)).astype(np.float32)

    def run() -> None:
        for a in actions:
            venv.step(a)

    return num_envs * steps / best_time(run, repeats)


def ppo_env_share(
    timesteps: int, kernel: str = "auto", env_id: str = "WaveGlider-v0", threads: int = 2
) -> float | None:
    """Share of an SB3 PPO run's wall time spent inside the environment (step and reset)."""
    try:
        from stable_baselines3 import PPO
        from stable_baselines3.common.vec_env import VecEnvWrapper

        from waveglider.sb3 import WaveGliderVecEnv
    except ImportError:
        return None

    class Timed(VecEnvWrapper):
        def __init__(self, venv) -> None:
            super().__init__(venv)
            self.seconds = 0.0

        def reset(self):
            start = time.perf_counter()
            obs = self.venv.reset()
            self.seconds += time.perf_counter() - start
            return obs

        def step_wait(self):
            start = time.perf_counter()
            out = self.venv.step_wait()
            self.seconds += time.perf_counter() - start
            return out

    import torch

    torch.set_num_threads(1)
    venv = Timed(WaveGliderVecEnv(16, env_id=env_id, num_threads=threads, seed=0, kernel=kernel))
    model = PPO("MlpPolicy", venv, n_steps=256, batch_size=512, seed=0, device="cpu")
    start = time.perf_counter()
    model.learn(total_timesteps=timesteps)
    return venv.seconds / (time.perf_counter() - start)


def batch_sweep(
    measure: Callable[[int, int, int, int], float | None],
    label: str,
    env_steps: int,
    repeats: int,
    rows: list[tuple[str, str]],
) -> dict[str, float | None]:
    """``measure`` at N = 1, 16, 256, 1024 on 1 and 2 threads; appends table rows."""
    rates: dict[str, float | None] = {}
    for n in (1, 16, 256, 1024):
        for threads in (1, 2):
            steps = max(2, int(env_steps * 16 / max(n, 16)))
            rate = measure(n, threads, steps, repeats)
            rates[f"n{n}_t{threads}"] = rate
            text = "n/a (stable-baselines3 not installed)" if rate is None else f"{rate:,.0f}"
            rows.append((f"{label} N={n} threads={threads}", text))
    return rates


def env_physics_dt() -> float:
    """The env's default physics step (s)."""
    from waveglider import _core

    return float(_core.spec("WaveGlider-v0")["physics_dt"])


def machine() -> dict[str, Any]:
    return {
        "cpu_count": os.cpu_count(),
        "processor": platform.processor() or platform.machine(),
        "python": platform.python_version(),
        "waveglider": waveglider.__version__,
    }


KERNELS = ("scalar", "auto")
"""The physics kernels, as the vector envs spell them."""


def env_bench(
    env_ids: list[str],
    num_envs: list[int],
    threads: list[int],
    kernels: list[str],
    env_steps: int,
    repeats: int,
    ppo_timesteps: int | None = None,
) -> dict[str, Any]:
    """Per id, for every (N, threads, kernel): env steps/s, per core, physics steps/s per
    core and the real-time factor per core; the lane kernel's gain where both kernels ran;
    with ``ppo_timesteps``, the env's share of a PPO run (N = 16, torch on one thread)."""
    out: dict[str, Any] = {}
    for env_id in env_ids:
        spec = _core.spec(env_id)
        control_dt, physics_dt = float(spec["control_dt"]), float(spec["physics_dt"])
        substeps = round(control_dt / physics_dt)
        rows: dict[str, Any] = {}
        for n in num_envs:
            for t in threads:
                for kernel in kernels:
                    steps = max(2, int(env_steps * 16 / max(n, 16)))
                    rate = vector_env_steps_per_s(
                        n, t, steps, repeats, kernel=kernel, env_id=env_id
                    )
                    per_core = rate / t
                    rows[f"n{n}_t{t}_{kernel}"] = {
                        "num_envs": n,
                        "threads": t,
                        "kernel": kernel,
                        "env_steps_per_s": rate,
                        "env_steps_per_s_per_core": per_core,
                        "physics_steps_per_s_per_core": per_core * substeps,
                        "real_time_factor_per_core": per_core * control_dt,
                    }
        gains = {
            f"n{n}_t{t}": rows[f"n{n}_t{t}_auto"]["env_steps_per_s"]
            / rows[f"n{n}_t{t}_scalar"]["env_steps_per_s"]
            for n in num_envs
            for t in threads
            if f"n{n}_t{t}_auto" in rows and f"n{n}_t{t}_scalar" in rows
        }
        entry: dict[str, Any] = {
            "control_dt_s": control_dt,
            "physics_dt_s": physics_dt,
            "physics_steps_per_env_step": substeps,
            "runs": rows,
            "lane_gain": gains,
        }
        if ppo_timesteps:
            entry["ppo_env_share"] = ppo_env_share(ppo_timesteps, "auto", env_id=env_id)
        out[env_id] = entry
    return out


def print_env_bench(results: dict[str, Any]) -> None:
    """The per-id table: one line per (id, N, threads, kernel)."""
    print(
        f"waveglider {waveglider.__version__}, {os.cpu_count()} cores; env steps/s (per core), "
        "physics steps/s per core, real-time factor per core"
    )
    head = f"{'id':<29} {'N':>5} {'thr':>3} {'kernel':<6} {'env/s':>9} {'per core':>9} "
    print(head + f"{'phys/s/core':>12} {'RTF/core':>9}")
    for env_id, entry in results.items():
        for row in entry["runs"].values():
            print(
                f"{env_id:<29} {row['num_envs']:>5} {row['threads']:>3} {row['kernel']:<6} "
                f"{row['env_steps_per_s']:>9,.0f} {row['env_steps_per_s_per_core']:>9,.0f} "
                f"{row['physics_steps_per_s_per_core']:>12,.0f} "
                f"{row['real_time_factor_per_core']:>9,.0f}"
            )
        for key, gain in entry["lane_gain"].items():
            print(f"{env_id:<29} lane kernel / scalar at {key}: {gain:.2f}x")
        if "ppo_env_share" in entry:
            share = entry["ppo_env_share"]
            text = "n/a" if share is None else f"{100 * share:.0f} %"
            print(f"{env_id:<29} env share of SB3 PPO wall time (N=16, 2 threads): {text}")


def main(argv: list[str] | None = None) -> dict[str, Any]:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="fewer steps and repeats")
    parser.add_argument("--json", help="write the results to this file")
    parser.add_argument("--ppo", action="store_true", help="also time an SB3 PPO run")
    parser.add_argument(
        "--env", nargs="+", help="measure these registered ids (or 'all'), in one run"
    )
    parser.add_argument("--num-envs", type=int, nargs="+", default=[64], metavar="N")
    parser.add_argument("--threads", type=int, nargs="+", default=[1, 2], metavar="T")
    parser.add_argument("--kernel", nargs="+", default=list(KERNELS), choices=KERNELS)
    parser.add_argument("--steps", type=int, default=None, help="env steps per batch of 16")
    args = parser.parse_args(argv)
    if args.env is not None:
        ids = list(_core.env_ids()) if args.env == ["all"] else list(args.env)
        unknown = [i for i in ids if i not in _core.env_ids()]
        if unknown:
            parser.error(
                f"--env: expected one of {', '.join(_core.env_ids())} or all, got {unknown[0]!r}"
            )
        for name, values in (("--num-envs", args.num_envs), ("--threads", args.threads)):
            if any(v < 1 for v in values):
                parser.error(f"{name}: expected positive integers, got {values}")
        scale = 0.2 if args.quick else 1.0
        steps = args.steps if args.steps is not None else max(10, int(100 * scale))
        results = {
            "machine": machine(),
            "envs": env_bench(
                ids,
                args.num_envs,
                args.threads,
                args.kernel,
                steps,
                2 if args.quick else 3,
                int(20_480 * scale) if args.ppo else None,
            ),
        }
        print_env_bench(results["envs"])
        if args.json:
            with open(args.json, "w") as f:
                json.dump(results, f, indent=2)
        return results
    scale = 0.2 if args.quick else 1.0
    repeats = 2 if args.quick else 3
    env_steps = max(20, int(200 * scale))
    env_dt = env_physics_dt()
    results: dict[str, Any] = {
        "machine": machine(),
        "physics_dt_s": waveglider.DEFAULT_DT,
        "env_physics_dt_s": env_dt,
    }
    rows: list[tuple[str, str]] = []

    phys = physics_steps_per_s(int(20_000 * scale), repeats)
    results["physics_steps_per_s"] = phys
    rows.append(("Simulator.step (physics steps/s)", f"{phys:,.0f}  ({1e6 / phys:.2f} µs/step)"))

    single = single_env_steps_per_s(env_steps, repeats)
    results["single_env_steps_per_s"] = single
    rows.append(("gymnasium.make single env (env steps/s)", f"{single:,.0f}"))

    vector = batch_sweep(vector_env_steps_per_s, "WaveGliderVectorEnv", env_steps, repeats, rows)
    results["vector_env_steps_per_s"] = vector
    scaling = {n: vector[f"n{n}_t2"] / vector[f"n{n}_t1"] for n in (16, 256, 1024)}
    results["two_thread_scaling"] = scaling
    rows.append(
        (
            "  2-thread scaling at N=16 / 256 / 1024",
            " / ".join(f"{scaling[n]:.2f}x" for n in (16, 256, 1024)),
        )
    )

    in_place = vector_env_steps_per_s(256, 2, max(2, env_steps // 16), repeats, copy=False)
    results["vector_env_in_place_n256_t2"] = in_place
    rows.append(("WaveGliderVectorEnv copy=False N=256 threads=2", f"{in_place:,.0f}"))

    share = python_share(256, 2, max(3, int(env_steps / 16)), repeats)
    results["python_share_n256_t2"] = share
    rows.append(("Python share of a batched step (N=256, 2 threads)", f"{100 * share:.1f} %"))
    share = python_share(256, 2, max(3, int(env_steps / 16)), repeats, copy=False)
    results["python_share_in_place_n256_t2"] = share
    rows.append(("  the same with copy=False (in place)", f"{100 * share:.1f} %"))

    results["sb3_vecenv_steps_per_s"] = batch_sweep(
        sb3_steps_per_s, "SB3 WaveGliderVecEnv", env_steps, repeats, rows
    )

    rows.append((f"kernels (auto runs {_core.Batch(4, 1).kernel_resolved})", ""))
    results["kernels"] = kernel_comparison(env_steps, repeats, rows)

    if args.ppo:
        for kernel in ("scalar", "auto"):
            share = ppo_env_share(int(20_480 * scale), kernel)
            results["ppo_env_share" if kernel == "auto" else "ppo_env_share_scalar"] = share
            rows.append(
                (
                    f"env share of SB3 PPO wall time (N=16, 2 threads, kernel={kernel})",
                    "n/a" if share is None else f"{100 * share:.0f} %",
                )
            )

    width = max(len(name) for name, _ in rows)
    print(
        f"waveglider {waveglider.__version__}, {os.cpu_count()} cores; Simulator dt "
        f"{1e3 * waveglider.DEFAULT_DT:g} ms; env physics dt {1e3 * env_dt:g} ms, one env step "
        f"= {round(0.25 / env_dt)} physics steps"
    )
    for name, value in rows:
        print(f"{name:<{width}}  {value}")
    if args.json:
        with open(args.json, "w") as f:
            json.dump(results, f, indent=2)
    return results


if __name__ == "__main__":
    main()
