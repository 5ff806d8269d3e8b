"""The training tables of README.md and docs/training.md, and the main job's
``summary.md`` and printed tables, written from a ``summary.json``.

    python -m train.report [--summary train/results/summary.json] [--detail | --write]

prints the Markdown block that README.md holds between its ``training-table`` markers: one
row per env id, its best learned and best classical policy on the main metric. ``--detail``
prints the block of docs/training.md (between its ``training-detail`` markers): every policy
of every id. ``--write`` puts both blocks into those files in place. Tests check that both
files hold these blocks for the committed summary. The main job (``train.main``) writes the
same tables to ``<out>/summary.md`` (:func:`markdown`) and prints them as aligned text
(:func:`text_table`) with the same comparison lines (:func:`comparison_line`).
"""

from __future__ import annotations

import argparse
import json
from collections.abc import Collection
from pathlib import Path
from typing import Any

ORDER = (
    "WaveGliderWings-v0",
    "WaveGlider-v0",
    "WaveGliderWings-v1",
    "WaveGlider-v1",
    "WaveGliderWaypoint-v0",
    "WaveGliderStation-v0",
    "WaveGliderWings-v2",
    "WaveGlider-v2",
    "WaveGliderWaypoint-v1",
    "WaveGliderStation-v1",
    "WaveGliderTethered-v0",
    "WaveGliderTetheredWaypoint-v0",
    "WaveGliderTetheredStation-v0",
)


ROOT = Path(__file__).resolve().parent.parent
MARKERS = {
    "README.md": "training-table",
    "docs/training.md": "training-detail",
}


def number(x: float) -> str:
    return f"{x:.3f}".replace("-", "−")


def verdict(gain: float, paired: dict[str, Any] | None = None) -> str:
    """Learning wins by 10 % on the main metric, and (where the episodes are paired) the 95 %
    interval of the paired difference lies above zero."""
    above = paired is None or paired["ci95"][0] > 0
    if gain >= 0.10 and above:
        return "learning wins"
    if gain >= 0.10:
        return "learning does not win: the paired interval reaches zero"
    return "learning does not win by 10 %"


def percent(x: float) -> str:
    return f"{100 * x:+.1f}".replace("-", "−")


def paired_text(env: dict[str, Any]) -> str:
    """The paired relative gain's 95 % interval and its episode count ("" without one)."""
    pair = env.get("paired")
    if not pair or pair.get("relative_ci95", [None])[0] is None:
        return ""
    lo, hi = pair["relative_ci95"]
    return f"paired [{percent(lo)}, {percent(hi)}] %, n = {pair['n']}"


def block(summary: dict[str, Any]) -> str:
    """The README's table: per id, the best learned and best classical policy and the gain."""
    rows = [
        "| id | main metric | best learned | best classical | learned vs classical |",
        "|---|---|---|---|---|",
    ]
    for env_id in ORDER:
        env = summary["envs"].get(env_id)
        if env is None or env.get("learned_gain") is None:
            continue
        lower = ", lower is better" if env["lower_is_better"] else ""
        cells = []
        for name in (env["best_learned"], env["best_classical"]):
            p = env["policies"][name]
            lo, hi = p["ci95"]
            cells.append(f"`{name}` {number(p['metric'])} [{number(lo)}, {number(hi)}]")
        gain = env["learned_gain"]
        pair = paired_text(env)
        rows.append(
            f"| `{env_id}` | {env['metric']}{lower} | {cells[0]} | {cells[1]} "
            f"| {percent(gain)} %{f'; {pair}' if pair else ''} "
            f"({verdict(gain, env.get('paired'))}) |"
        )
    return "\n".join(rows) + "\n" + ceiling_block(summary)


def ceiling_cells(env: dict[str, Any], key: str = "planner") -> tuple[str, str, str]:
    """An id's ceiling in words: its value with the 95 % interval, its paired gain over the
    best classical law, and the share of that headroom the best learned policy takes (``key``
    ``"planner_spectrum"``: the same of the realistic planner)."""
    c = env[key]
    pair = c["paired_vs_classical"]
    lo, hi = pair["relative_ci95"]
    share = c["learned_share"]
    return (
        f"{number(c['metric'])} [{number(c['ci95'][0])}, {number(c['ci95'][1])}]",
        (
            f"{percent(pair['relative_gain'])} %; paired [{percent(lo)}, {percent(hi)}] %, "
            f"n = {pair['n']}"
        ),
        "n/a" if share is None else f"{100 * share:.0f} %",
    )


def ceiling_block(summary: dict[str, Any]) -> str:
    """The ceilings under the README's table: per id with one, the planner that knows the sea
    against the best classical law (paired), the headroom between them and the share of it
    the best learned policy takes ("" when no id has one)."""
    rows = []
    for env_id in ORDER:
        env = summary["envs"].get(env_id, {})
        if "planner" not in env:
            continue
        value, gain, share = ceiling_cells(env)
        realistic = "—"
        if "planner_spectrum" in env:
            r_value, r_gain, _ = ceiling_cells(env, "planner_spectrum")
            realistic = f"{r_value}: {r_gain}"
        rows.append(
            f"| `{env_id}` | {value} | `{env['best_classical']}` | {gain} | {share} "
            f"(`{env['best_learned']}`) | {realistic} |"
        )
    if not rows:
        return ""
    return (
        "\n".join(
            [
                "",
                "The ceiling: a planner that knows the sea (receding-horizon predictive sampling on",
                "copies of the true state, the future waves included; not a policy a glider can run),",
                "and beside it the same planner knowing only the sea's spectrum (the phases imagined):",
                "",
                (
                    "| id | planner (knows the sea) | best classical | headroom over it "
                    "| best learned takes | planner (knows the spectrum): over the best classical |"
                ),
                "|---|---|---|---|---|---|",
                *rows,
            ]
        )
        + "\n"
    )


def detail(summary: dict[str, Any]) -> str:
    """docs/training.md's tables: every policy of every id."""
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
        line = comparison_line(env)
        if line:
            rows.append("")
            rows.append(line)
        if "planner" in env:
            value, gain, share = ceiling_cells(env)
            rows.append("")
            rows.append(
                f"Ceiling: `{env['planner']['name']}` {value}; over `{env['best_classical']}` "
                f"{gain}; `{env['best_learned']}` takes {share} of that headroom."
            )
        if "planner_spectrum" in env:
            value, gain, _ = ceiling_cells(env, "planner_spectrum")
            rows.append("")
            rows.append(
                f"Realistic: `{env['planner_spectrum']['name']}` (its phases imagined, on the "
                f"first {env['planner_spectrum']['n']} episodes) {value}; over "
                f"`{env['best_classical']}` {gain}."
            )
        rows.append("")
    return "\n".join(rows).rstrip() + "\n"


def comparison_line(env: dict[str, Any]) -> str:
    """An id's best learned against its best classical policy, the sentence of
    docs/training.md (empty when the id lacks one of the two)."""
    gain = env.get("learned_gain")
    if gain is None:
        return ""
    pair = paired_text(env)
    return (
        f"Best learned `{env['best_learned']}` against best classical "
        f"`{env['best_classical']}`: {100 * gain:+.1f} % on the main metric"
        f"{f' ({pair} on the same held-out episodes)' if pair else ''} "
        f"({verdict(gain, env.get('paired'))})."
    )


def text_table(header: list[str], rows: list[list[str]], right: Collection[int] = ()) -> str:
    """A plain-text table whose columns are as wide as their longest cell (header included),
    two spaces apart; the columns numbered in ``right`` are right-aligned."""
    cells = [header, *rows]
    widths = [max(len(row[i]) for row in cells) for i in range(len(header))]
    lines = []
    for row in cells:
        parts = [
            c.rjust(w) if i in right else c.ljust(w)
            for i, (c, w) in enumerate(zip(row, widths, strict=True))
        ]
        lines.append("  ".join(parts).rstrip())
    return "\n".join(lines)


def short_run_line(short: dict[str, Any], env: dict[str, Any]) -> str:
    """The short training run of ``train.main`` beside the committed best of its id."""

    def score(name: str | None) -> str:
        p = env["policies"].get(name) if name else None
        return f"{p['metric']:.4f}" if p else "n/a"

    lo, hi = short["ci95"]
    return (
        f"short run `{short['run']}` ({short['timesteps']:,} steps, {short['training_s']:.0f} s) "
        f"on `{short['env_id']}`: {short['metric']:.4f} [{lo:.4f}, {hi:.4f}]; committed best "
        f"learned `{env.get('best_learned')}` {score(env.get('best_learned'))}, best classical "
        f"`{env.get('best_classical')}` {score(env.get('best_classical'))}"
    )


def markdown(summary: dict[str, Any], short: dict[str, Any] | None = None) -> str:
    """``summary.md`` of an evaluation: the README's table (:func:`block`), the short run
    (:func:`short_run_line`) when there is one, and every policy of every id
    (:func:`detail`, with the comparison lines of docs/training.md)."""
    parts = [
        "# Evaluation on the held-out episodes",
        "",
        "Best learned against best classical policy per id (the table of README.md):",
        "",
        block(summary).rstrip(),
        "",
    ]
    if short is not None:
        env = summary["envs"].get(short["env_id"], {"policies": {}})
        parts += [short_run_line(short, env) + ".", ""]
    parts += ["## Every policy", "", detail(summary).rstrip(), ""]
    return "\n".join(parts)


def write_markdown(
    out: str | Path, summary: dict[str, Any], short: dict[str, Any] | None = None
) -> Path:
    """Writes :func:`markdown` to ``out/summary.md`` and returns its path."""
    path = Path(out) / "summary.md"
    path.write_text(markdown(summary, short))
    return path


def between(text: str, marker: str) -> tuple[int, int]:
    """The span of ``text`` between ``<!-- marker:begin -->`` and ``<!-- marker:end -->``."""
    begin, end = f"<!-- {marker}:begin -->\n", f"<!-- {marker}:end -->"
    start = text.index(begin) + len(begin)
    return start, text.index(end, start)


def written(text: str, marker: str, content: str) -> str:
    """``text`` with its ``marker`` block replaced by ``content``."""
    start, stop = between(text, marker)
    return text[:start] + content + text[stop:]


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument(
        "--summary", type=Path, default=Path(__file__).parent / "results" / "summary.json"
    )
    which = p.add_mutually_exclusive_group()
    which.add_argument("--detail", action="store_true", help="print docs/training.md's block")
    which.add_argument("--write", action="store_true", help="write both blocks in place")
    args = p.parse_args(argv)
    summary = json.loads(args.summary.read_text())
    if args.write:
        for name, content in (("README.md", block(summary)), ("docs/training.md", detail(summary))):
            path = ROOT / name
            path.write_text(written(path.read_text(), MARKERS[name], content))
            print(f"wrote {path}")
        return 0
    print((detail if args.detail else block)(summary), end="")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
