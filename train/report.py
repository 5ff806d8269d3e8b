"""The README's per-id training table, written from a ``summary.json``.

    python -m train.report [--summary train/results/summary.json]

prints the Markdown block that README.md holds between its ``training-table`` markers (a
test checks that the README's block equals this output for the committed summary).
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import Any

ORDER = (
    "WaveGliderWings-v0",
    "WaveGlider-v0",
    "WaveGliderWings-v1",
    "WaveGlider-v1",
    "WaveGliderWaypoint-v0",
    "WaveGliderStation-v0",
)


def number(x: float) -> str:
    return f"{x:.3f}".replace("-", "−")


def block(summary: dict[str, Any]) -> str:
    rows = []
    for env_id in ORDER:
        env = summary["envs"].get(env_id)
        if env is None:
            continue
        lower = ", lower is better" if env["lower_is_better"] else ""
        rows.append(f"**`{env_id}`** — {env['metric']}{lower}; held-out {env['held_out']}")
        rows.append("")
        rows.append("| policy | kind | metric | 95 % interval | energy (J) | reward |")
        rows.append("|---|---|---|---|---|---|")
        best = {env.get("best_learned"), env.get("best_classical")}
        for name, p in env["policies"].items():
            kind = "learned" if p["learned"] else "classical"
            if "oracle" in p.get("note", ""):
                kind = "oracle"
            metric = number(p["metric"])
            if "completion_rate" in p:
                metric += f" ({100 * p['completion_rate']:.0f} % completed, {p['time_s']:.0f} s)"
            name_cell = f"**`{name}`**" if name in best else f"`{name}`"
            lo, hi = p["ci95"]
            rows.append(
                f"| {name_cell} | {kind} | {metric} | [{number(lo)}, {number(hi)}] "
                f"| {p['energy_j']:.1f} | {p['reward']:.2f} |"
            )
        gain = env.get("learned_gain")
        if gain is not None:
            verdict = "learning wins" if gain >= 0.10 else "learning does not win by 10 %"
            rows.append("")
            rows.append(
                f"Best learned `{env['best_learned']}` against best classical "
                f"`{env['best_classical']}`: {100 * gain:+.1f} % on the main metric ({verdict})."
            )
        rows.append("")
    return "\n".join(rows).rstrip() + "\n"


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument(
        "--summary", type=Path, default=Path(__file__).parent / "results" / "summary.json"
    )
    args = p.parse_args(argv)
    print(block(json.loads(args.summary.read_text())), end="")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
