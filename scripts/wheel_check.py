"""Checks an installed waveglider: a seeded 20-step rollout of every registered id.

Run by scripts/wheel.sh in a clean virtual environment that has only the wheel installed,
from a directory outside the checkout and with ``python -I`` (no script directory, no
PYTHONPATH, no user site on ``sys.path``), so that the package under test is the wheel's:

    python -I wheel_check.py [--outside CHECKOUT] [--wheel FILE] [--readme README.md CMD]

``--outside``: fail unless ``waveglider`` (and its Rust core) is imported from outside that
directory. ``--wheel``: fail unless the wheel's file name is
``waveglider-<version>-cp310-abi3-<platform>.whl``. ``--readme``: fail unless the README says
how to install that wheel without Rust and the command CMD that built it.

Prints one line per id (steps, reward sum, a SHA-256 digest of every observation, reward and
end flag) and exits non-zero on the first failure. The actions come from Python's own
``random.Random(seed)``, so two installations of the same build print the same digests
whatever their numpy or gymnasium versions.
"""

from __future__ import annotations

import argparse
import hashlib
import math
import random
import re
import struct
import sys
import warnings
from pathlib import Path

STEPS = 20
SEED = 0

# How the README's install section tells a user without Rust to install the wheel.
README_INSTALL = "pip install waveglider-<version>-cp310-abi3-<platform>.whl"


def fail(message: str) -> None:
    print(f"wheel check FAILED: {message}", file=sys.stderr)
    sys.exit(1)


def check_location(waveglider, outside: Path) -> None:
    package = Path(waveglider.__file__).resolve()
    core = Path(waveglider._core.__file__).resolve()
    for path in (package, core):
        if path.is_relative_to(outside.resolve()):
            fail(f"{path} is inside the checkout {outside}: the wheel is not what was imported")
    print(f"waveglider {waveglider.__version__} from {package.parent} (core {core.name})")


def check_wheel_name(version: str, wheel: Path) -> None:
    pattern = rf"waveglider-{re.escape(version)}-cp310-abi3-[A-Za-z0-9_.]+\.whl"
    if not re.fullmatch(pattern, wheel.name):
        fail(f"wheel {wheel.name} does not match {pattern} (an abi3 wheel for CPython >= 3.10)")
    print(f"wheel {wheel.name}")


def check_readme(readme: Path, command: str) -> None:
    text = readme.read_text(encoding="utf-8")
    for line in (README_INSTALL, command):
        if f"`{line}`" not in text and f"\n{line}\n" not in text:
            fail(f"{readme} does not say `{line}` (install without Rust)")
    print(f"README: `{command}`, then `{README_INSTALL}`")


def rollout(env_id: str) -> str:
    import gymnasium as gym
    import numpy as np

    env = gym.make(env_id)
    space = env.observation_space
    low, high = env.action_space.low, env.action_space.high
    rng = random.Random(SEED)
    digest = hashlib.sha256()
    obs, _ = env.reset(seed=SEED)
    if obs not in space:
        fail(f"{env_id}: reset observation outside {space}: {obs}")
    digest.update(np.ascontiguousarray(obs).tobytes())
    total = 0.0
    resets = 0
    for step in range(STEPS):
        action = np.array(
            [rng.uniform(float(a), float(b)) for a, b in zip(low, high, strict=True)],
            dtype=env.action_space.dtype,
        )
        obs, reward, terminated, truncated, _ = env.step(action)
        if not math.isfinite(float(reward)):
            fail(f"{env_id}: step {step}: reward {reward} is not finite")
        if not np.all(np.isfinite(obs)):
            fail(f"{env_id}: step {step}: observation is not finite: {obs}")
        if obs not in space:
            fail(f"{env_id}: step {step}: observation outside {space}: {obs}")
        digest.update(np.ascontiguousarray(obs).tobytes())
        digest.update(struct.pack("<d??", float(reward), bool(terminated), bool(truncated)))
        total += float(reward)
        if terminated or truncated:
            obs, _ = env.reset()
            resets += 1
    env.close()
    return (
        f"{env_id:<24} {STEPS} steps  resets {resets}  reward sum {total:+.6e}"
        f"  sha256 {digest.hexdigest()[:16]}"
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--outside", type=Path, help="the checkout the package must not be in")
    parser.add_argument("--wheel", type=Path, help="the installed wheel file")
    parser.add_argument(
        "--readme",
        nargs=2,
        metavar=("README", "COMMAND"),
        help="the checkout's README.md and the command that built the wheel",
    )
    args = parser.parse_args()

    import gymnasium as gym

    import waveglider

    # Gymnasium's note that a -v1 of the -v0 ids exists; both are checked.
    warnings.filterwarnings("ignore", message=".*is out of date", category=DeprecationWarning)
    if args.outside is not None:
        check_location(waveglider, args.outside)
    if args.wheel is not None:
        check_wheel_name(waveglider.__version__, args.wheel)
    if args.readme is not None:
        check_readme(Path(args.readme[0]), args.readme[1])

    ids = list(waveglider._core.env_ids())
    if not ids:
        fail("the core defines no env id")
    registered = sorted(
        env_id
        for env_id, spec in gym.registry.items()
        if str(spec.entry_point).startswith("waveglider.")
    )
    if registered != sorted(ids):
        fail(f"gymnasium registers {registered}, the core defines {sorted(ids)}")
    for env_id in ids:
        print(rollout(env_id), flush=True)
    print(f"wheel check: {len(ids)} ids, {STEPS} steps each, all finite and inside their spaces")


if __name__ == "__main__":
    main()
