"""The project's main job: train the default agents, evaluate them against the baselines on
the held-out sea states, print the table.

    python -m train.main [--long] [--out DIR]

Default budget (7 minutes on a 2-core machine, evaluation included): PPO, wings only,
1 000 000 steps, and PPO with the propeller, 600 000 steps. ``--long`` trains 4 000 000 and
2 000 000 steps (about 27 minutes). Training is deterministic for a given seed.
Models, logs and the evaluation (``summary.json``, plots) go to ``DIR`` (default
``train-out``); the committed models in ``train/results`` are left alone unless
``--out train/results`` is given.
"""

from __future__ import annotations

import argparse

from train import evaluate
from train.config import TrainConfig
from train.train import train

BUDGETS = {
    "default": {"ppo_wings": 1_000_000, "ppo_propeller": 600_000},
    "long": {"ppo_wings": 4_000_000, "ppo_propeller": 2_000_000},
}


def main(argv: list[str] | None = None) -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--long", action="store_true", help="the longer budget")
    p.add_argument("--out", default="train-out", help="output folder")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--no-progress", dest="progress", action="store_false")
    args = p.parse_args(argv)
    budget = BUDGETS["long" if args.long else "default"]
    for run, timesteps in budget.items():
        config = TrainConfig(
            propeller=run.endswith("propeller"),
            timesteps=timesteps,
            seed=args.seed,
            out=args.out,
            progress=args.progress,
        )
        print(f"training {run}: {timesteps:,} steps")
        train(config)
    evaluate.main(["--out", args.out, "--models", args.out])


if __name__ == "__main__":
    main()
