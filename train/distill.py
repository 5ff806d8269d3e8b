"""Teacher–student training: the planner that knows the sea distilled into a policy that sees
only what a glider senses.

    python -m train.distill --env WaveGliderWings-v2 --out DIR [--rounds 4] [--episodes 64]
                            [--history 4] [--privileged] [--epochs 40] [--seed 0]

DAgger (Ross et al., 2011): round 0 lets the teacher act and records its actions; every later
round lets the *student* act, the teacher labelling each state the student visits with the
action it would take there, and the student is trained again on everything gathered so far.
The teacher is :func:`train.planner.planner_for` (it reads the true state and the future
sea); the student an MLP (2 × 256, tanh) on the sensed observation with ``history`` steps of
motion history (its memory), or with the privileged channel appended (``--privileged``: how
much of the teacher's gain is what the glider cannot sense). With ``--residual`` the student
learns the teacher's action *minus the tuned law's* (the law reads the same sensed
observation, and plays under the student as under a residual PPO run): the course keeping
and thrust the law already does well stay exact, and the network learns the stops' timing.
Training is supervised (mean
squared error to the teacher's actions, Adam), on episodes seeded from
:data:`DISTILL_SEED` on, apart from the tuning and held-out seeds.

The student is written as ``DIR/<name>/network.npz`` (:class:`waveglider.policy.Network`,
evaluated by the core in a fixed order) with ``student.json``: the options, each round's
data and loss, its score on the id's held-out set paired against the best classical law of
the committed summary, and the teacher's score on its own round-0 episodes.
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path
from typing import Any

import numpy as np

from train import harness
from train.planner import planner_for
from waveglider.policy import Network, residual_actions
from waveglider.privileged import privileged_keys
from waveglider.vector import WaveGliderVectorEnv

DISTILL_SEED = 100_000
"""First seed of the distillation episodes (tuning: 400 000 …, held-out: 900 000 …)."""

RESULTS = Path(__file__).parent / "results"


def sensors(history: int, probe: float = 0.0) -> dict[str, Any]:
    """The env arguments of the student's observation: ``history`` steps of motion history
    and, when ``probe`` > 0, a towed wave probe that far ahead (``wave_probe_m``)."""
    return {"motion_history": history, **({"wave_probe_m": probe} if probe > 0 else {})}


def residual_base(env_id: str) -> tuple[Any, dict[str, Any]]:
    """(the tuned law a residual student learns a correction of, its gains)."""
    from train.committed import tuned_guidance
    from waveglider import controllers

    gains = tuned_guidance(RESULTS)[env_id]["gains"]
    return controllers.classical_policy(env_id, gains), dict(gains)


def student_policy(student: Network, base: Any = None) -> Any:
    """The student's batch policy: its network, on top of ``base`` when it is a residual
    (as :func:`waveglider.policy.load_policy` plays it)."""
    act = student.policy()
    if base is None:
        return act
    return lambda obs: residual_actions(base, 1.0, obs, act(obs))


def collect(
    env_id: str,
    student: Network | None,
    episodes: int,
    seed: int,
    history: int,
    privileged: bool,
    probe: float = 0.0,
    base: Any = None,
) -> tuple[np.ndarray, np.ndarray, float]:
    """One round: (inputs, the teacher's actions, the mean return of the acting policy) over
    ``episodes`` episodes from ``seed``; the teacher acts when ``student`` is None. With a
    ``base`` (a residual student) the labels are the teacher's actions minus the base's,
    clipped to [−1, 1]."""
    venv = WaveGliderVectorEnv(
        episodes,
        env_id=env_id,
        num_threads=None,
        privileged_info=privileged,
        **sensors(history, probe),
    )
    keys = privileged_keys(list(venv.task_spec["info_keys"])) if privileged else []
    teacher, _, _ = planner_for(env_id, seed=seed)
    obs, info = venv.reset(seed=seed)
    teacher.bind(venv)
    act = None if student is None else student_policy(student, base)
    steps = int(venv.task_spec["config"]["max_episode_steps"])
    inputs, labels = [], []
    extra = np.stack([info[k] for k in keys], axis=1) if keys else None
    total = np.zeros(episodes)
    for _ in range(steps):
        x = obs if extra is None else np.concatenate([obs, extra], axis=1)
        label = teacher(obs)
        inputs.append(np.asarray(x, np.float32).copy())
        if base is None:
            labels.append(label)
        else:
            labels.append(np.clip(label - base(obs), -1.0, 1.0).astype(np.float32))
        action = label if act is None else act(np.asarray(x, np.float32))
        obs, rewards, _, _, infos = venv.step(action)
        total += rewards
        if keys:
            extra = np.stack([infos[k] for k in keys], axis=1)
    teacher.close()
    venv.close()
    return np.concatenate(inputs), np.concatenate(labels), float(total.mean())


def fit(
    inputs: np.ndarray, labels: np.ndarray, epochs: int, seed: int, width: int = 256
) -> tuple[Network, float]:
    """The student trained on (inputs, labels): (its network, the last epoch's loss)."""
    import torch
    from torch import nn

    torch.manual_seed(seed)
    mean = inputs.mean(axis=0).astype(np.float64)
    var = inputs.var(axis=0).astype(np.float64)
    eps, clip = 1e-8, 10.0
    x = np.clip((inputs - mean) / np.sqrt(var + eps), -clip, clip).astype(np.float32)
    model = nn.Sequential(
        nn.Linear(x.shape[1], width),
        nn.Tanh(),
        nn.Linear(width, width),
        nn.Tanh(),
        nn.Linear(width, labels.shape[1]),
    )
    optimiser = torch.optim.Adam(model.parameters(), lr=1e-3)
    xt, yt = torch.from_numpy(x), torch.from_numpy(labels.astype(np.float32))
    generator = torch.Generator().manual_seed(seed)
    loss_value = float("nan")
    for _ in range(epochs):
        order = torch.randperm(len(xt), generator=generator)
        for start in range(0, len(xt), 512):
            batch = order[start : start + 512]
            loss = ((model(xt[batch]) - yt[batch]) ** 2).mean()
            optimiser.zero_grad()
            loss.backward()
            optimiser.step()
        with torch.no_grad():
            loss_value = float(((model(xt) - yt) ** 2).mean())
    linears = [m for m in model if isinstance(m, nn.Linear)]
    layers = tuple(
        (m.weight.detach().numpy().astype(np.float32), m.bias.detach().numpy().astype(np.float32))
        for m in linears
    )
    one = np.ones(labels.shape[1], np.float32)
    network = Network(layers, "tanh", False, -one, one, mean, var, clip, eps)
    return network, loss_value


def distill(
    env_id: str,
    rounds: int,
    episodes: int,
    history: int,
    privileged: bool,
    epochs: int,
    seed: int = 0,
    probe: float = 0.0,
    base: Any = None,
) -> tuple[Network, list[dict[str, Any]]]:
    """DAgger: ``rounds`` rounds of ``episodes`` episodes; (the student, per-round records).
    With ``base``, a residual student of it."""
    data_x: list[np.ndarray] = []
    data_y: list[np.ndarray] = []
    student: Network | None = None
    log = []
    for r in range(rounds):
        started = time.perf_counter()
        x, y, acting = collect(
            env_id,
            student,
            episodes,
            DISTILL_SEED + seed * 10_000 + r * episodes,
            history,
            privileged,
            probe,
            base,
        )
        data_x.append(x)
        data_y.append(y)
        student, loss = fit(np.concatenate(data_x), np.concatenate(data_y), epochs, seed + r)
        log.append(
            {
                "round": r,
                "acting": "teacher" if r == 0 else "student",
                "acting_return": acting,
                "samples": int(sum(len(d) for d in data_x)),
                "loss": loss,
                "seconds": round(time.perf_counter() - started, 1),
            }
        )
        print(
            f"round {r}: {log[-1]['acting']} acted, return {acting:.3f}; "
            f"{log[-1]['samples']} samples, loss {loss:.4f} ({log[-1]['seconds']:.0f} s)",
            flush=True,
        )
    assert student is not None
    return student, log


def rollout_returns(
    env_id: str,
    act: Any,
    episodes: int,
    seed: int,
    history: int,
    privileged: bool,
    probe: float = 0.0,
) -> list[float]:
    """Each episode's return of ``act`` (on the observation, with the privileged channel
    appended when ``privileged``), the episodes seeded ``seed`` …: the harness's episodes and
    returns, for an input the harness does not give."""
    venv = WaveGliderVectorEnv(
        episodes, env_id=env_id, privileged_info=privileged, **sensors(history, probe)
    )
    keys = privileged_keys(list(venv.task_spec["info_keys"])) if privileged else []
    obs, info = venv.reset(seed=seed)
    extra = np.stack([info[k] for k in keys], axis=1) if keys else None
    total = np.zeros(episodes)
    alive = np.ones(episodes, dtype=bool)
    for _ in range(int(venv.task_spec["config"]["max_episode_steps"])):
        x = obs if extra is None else np.concatenate([obs, extra], axis=1)
        obs, rewards, terminated, truncated, infos = venv.step(act(np.asarray(x, np.float32)))
        total[alive] += rewards[alive]
        alive &= ~(terminated | truncated)
        if keys:
            extra = np.stack([infos[k] for k in keys], axis=1)
        if not alive.any():
            break
    venv.close()
    return total.tolist()


def held_out_score(
    env_id: str,
    student: Network,
    history: int,
    privileged: bool,
    summary: dict[str, Any],
    probe: float = 0.0,
    base: Any = None,
) -> dict[str, Any]:
    """The student on the id's held-out set (the harness's episodes), paired against the
    committed best classical law."""
    h = harness.held_out(env_id)
    act = student_policy(student, base)
    if privileged:
        metric = rollout_returns(env_id, act, h.episodes, h.seed, history, True, probe)
    else:
        eps = harness.run_held_out(act, env_id, **sensors(history, probe))
        metric = [e.metric for e in eps]
    entry = summary["envs"][env_id]
    best = entry["best_classical"]
    classical = entry["policies"][best]["metric_per_episode"]
    return {
        "metric": float(np.mean(metric)),
        "ci95": harness.mean_ci95(metric)[1],
        "metric_per_episode": metric,
        "against": best,
        "paired": harness.paired(metric, classical[: len(metric)], entry["lower_is_better"]),
    }


def save_run(folder: Path, student: Network, record: dict[str, Any]) -> Path:
    """``folder`` as a distilled run: the student's ``network.npz`` and ``record`` as its
    ``student.json`` (what :func:`waveglider.policy.read_run` and the evaluation read)."""
    folder.mkdir(parents=True, exist_ok=True)
    student.save(folder / "network.npz")
    (folder / "student.json").write_text(json.dumps(record, indent=1, default=str) + "\n")
    return folder


def main(argv: list[str] | None = None) -> dict[str, Any]:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--env", default="WaveGliderWings-v2")
    p.add_argument("--out", required=True)
    p.add_argument("--rounds", type=int, default=4)
    p.add_argument("--episodes", type=int, default=64)
    p.add_argument("--history", type=int, default=4)
    p.add_argument("--privileged", action="store_true")
    p.add_argument(
        "--probe",
        type=float,
        default=0.0,
        help="a towed wave probe this far ahead in the student's observation (wave_probe_m, m)",
    )
    p.add_argument(
        "--residual",
        action="store_true",
        help="learn the teacher's action minus the tuned law's (played on top of the law)",
    )
    p.add_argument("--epochs", type=int, default=40)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--no-eval", dest="evaluate", action="store_false")
    args = p.parse_args(argv)
    import torch

    torch.set_num_threads(1)
    base, gains = residual_base(args.env) if args.residual else (None, None)
    student, log = distill(
        args.env,
        args.rounds,
        args.episodes,
        args.history,
        args.privileged,
        args.epochs,
        args.seed,
        args.probe,
        base,
    )
    name = "dagger_" + (args.env.replace("WaveGlider", "").lower().replace("-", "_").strip("_"))
    name += "_privileged" if args.privileged else f"_h{args.history}"
    name += f"_probe{args.probe:g}" if args.probe > 0 else ""
    name += "_residual" if args.residual else ""
    out = Path(args.out) / name
    record: dict[str, Any] = {
        "env_id": args.env,
        "env_kwargs": sensors(args.history, args.probe),
        "privileged": args.privileged,
        "sensor": f"wave_probe_m={args.probe:g}" if args.probe > 0 else None,
        "teacher": "train.planner.planner_for",
        **({"residual": 1.0, "residual_base_gains": gains} if args.residual else {}),
        "rounds": log,
        "options": {k: v for k, v in vars(args).items() if k != "out"},
    }
    if args.evaluate:
        summary = json.loads((RESULTS / "summary.json").read_text())
        record["held_out"] = held_out_score(
            args.env, student, args.history, args.privileged, summary, args.probe, base
        )
        r = record["held_out"]
        lo, hi = r["paired"]["relative_ci95"]
        print(
            f"{name}: {r['metric']:.4f} on the held-out set, {100 * r['paired']['relative_gain']:+.1f} % "
            f"[{100 * lo:+.1f}, {100 * hi:+.1f}] against {r['against']}",
            flush=True,
        )
    save_run(out, student, record)
    print(f"wrote {out}")
    return record


if __name__ == "__main__":
    main()
