"""Classical controllers of the irregular-sea ids, written as a marine-robotics engineer
would, and their tuning on seeds disjoint from the held-out set.

Each controller is a plain function of the observation, read by name from the id's exported
layout (``waveglider.spec(env_id)["observation"]``), and returns actions in [−1, 1] built from
physical commands (degrees, newtons) through the id's action table. Any user can play one as
a scripted policy: ``policy = controller_policy("WaveGliderWaypoint-v0", gains)``.

- :func:`transit` (``WaveGlider-v1``, ``WaveGliderWings-v1``; the Rust autopilot holds the
  course with the rudder): a base stop limit scheduled on the sensed heave rate and pitch
  rate (the wave motion a glider can measure, no wave phase), and a thrust that is constant
  or falls with the speed over ground.
- :func:`waypoint` (``WaveGliderWaypoint-v0``): line-of-sight guidance — the rudder steers
  the *course over ground* (heading plus the crab angle the current causes) onto the bearing
  of the active waypoint, PD on the course error and the yaw rate; the stops and the thrust
  as in transit.
- :func:`station` (``WaveGliderStation-v0``): the same line-of-sight steering onto the
  station, with a speed command that grows with the distance outside a dead band (stops
  closed and no thrust inside it, so the glider drifts instead of overshooting).

Tuning (``python -m train.guidance --out DIR``): a seeded random search over the gains (60 %
of the budget) followed by a coordinate refinement, every candidate scored by its mean episode
reward — the objective the learners get — on the tuning seeds ``harness.TUNING_SEED`` …;
the number of evaluations and the time are stored with the gains.
"""

from __future__ import annotations

import argparse
import json
import time
from dataclasses import asdict, dataclass, fields
from functools import cache
from pathlib import Path
from typing import Any

import numpy as np

import waveglider
from train import harness
from train.controllers import search


@cache
def layout(env_id: str) -> dict[str, int]:
    """Observation name → column, from the core's spec."""
    return {o["name"]: i for i, o in enumerate(waveglider.spec(env_id)["observation"])}


@cache
def action_table(env_id: str) -> tuple[tuple[str, float, float], ...]:
    """(name, low, high) of each action entry, from the core's spec."""
    return tuple((a["name"], a["low"], a["high"]) for a in waveglider.spec(env_id)["actions"])


def to_actions(env_id: str, commands: dict[str, np.ndarray], n: int) -> np.ndarray:
    """Physical commands (by action name; absent ones at their low end) → actions in [−1, 1]."""
    table = action_table(env_id)
    out = np.empty((n, len(table)), np.float32)
    for k, (name, low, high) in enumerate(table):
        value = np.clip(np.broadcast_to(commands.get(name, low), (n,)), low, high)
        out[:, k] = 2.0 * (value - low) / (high - low) - 1.0
    return out


def wrap(angle: np.ndarray) -> np.ndarray:
    return (angle + np.pi) % (2 * np.pi) - np.pi


@dataclass(frozen=True)
class Gains:
    """Every controller's numbers (each controller reads the ones it uses)."""

    base_deg: float = 25.0
    """L₀, the base stop limit of both wings."""
    heave_deg_per_m_s: float = 0.0
    """Stop change per m/s of heave rate (upward positive)."""
    pitch_rate_deg_per_rad_s: float = 0.0
    """Stop change per rad/s of pitch rate."""
    thrust_n: float = 0.0
    """Constant thrust (ids with a propeller)."""
    thrust_per_speed_n_s_m: float = 0.0
    """Thrust reduction per m/s of forward speed over ground."""
    kp: float = 1.0
    """Rudder (deg) per degree of course error."""
    kd_s: float = 0.0
    """Rudder (deg) per deg/s of yaw rate (damping)."""
    crab: float = 1.0
    """Weight of the crab angle in the course over ground (0: steer the heading)."""
    dead_band_m: float = 3.0
    """Station: distance inside which the glider idles."""
    ramp_m: float = 5.0
    """Station: distance over which the speed command ramps from idle to full."""


def stops_and_thrust(o: np.ndarray, ix: dict[str, int], g: Gains, drive: Any = 1.0):
    """The scheduled stop limit (deg) and thrust (N), scaled by ``drive`` ∈ [0, 1]."""
    limit = (
        g.base_deg
        + g.heave_deg_per_m_s * o[:, ix["heave_rate"]]
        + g.pitch_rate_deg_per_rad_s * o[:, ix["q"]]
    )
    thrust = g.thrust_n - g.thrust_per_speed_n_s_m * o[:, ix["ground_forward"]]
    return limit * drive, np.maximum(thrust, 0.0) * drive


def course_error(o: np.ndarray, ix: dict[str, int], g: Gains) -> np.ndarray:
    """Bearing of the goal minus the course over ground, both relative to the heading (rad,
    positive: the goal lies to starboard of the track)."""
    bearing = np.arctan2(o[:, ix["goal_starboard"]], o[:, ix["goal_forward"]])
    forward, starboard = o[:, ix["ground_forward"]], o[:, ix["ground_starboard"]]
    moving = np.hypot(forward, starboard) > 0.05
    crab = np.where(moving, np.arctan2(starboard, np.maximum(forward, 1e-3)), 0.0)
    return wrap(bearing - g.crab * crab)


def rudder_deg(o: np.ndarray, ix: dict[str, int], g: Gains) -> np.ndarray:
    """PD of the course error and the yaw rate (positive turns to starboard)."""
    error = np.degrees(course_error(o, ix, g))
    return g.kp * error - g.kd_s * np.degrees(o[:, ix["r"]])


def transit(obs: np.ndarray, g: Gains, env_id: str = "WaveGlider-v1") -> np.ndarray:
    """Scheduled stops and thrust; the course is the Rust autopilot's."""
    ix = layout(env_id)
    limit, thrust = stops_and_thrust(obs, ix, g)
    commands = {"limit1": limit, "limit2": limit, "thrust": thrust}
    return to_actions(env_id, commands, obs.shape[0])


def waypoint(obs: np.ndarray, g: Gains, env_id: str = "WaveGliderWaypoint-v0") -> np.ndarray:
    """Line-of-sight guidance onto the active waypoint, scheduled stops and thrust."""
    return steered(obs, g, env_id, 1.0)


def station(obs: np.ndarray, g: Gains, env_id: str = "WaveGliderStation-v0") -> np.ndarray:
    """Line-of-sight onto the station, the speed command ramping with the distance outside
    the dead band."""
    ix = layout(env_id)
    distance = np.hypot(obs[:, ix["goal_forward"]], obs[:, ix["goal_starboard"]])
    drive = np.clip((distance - g.dead_band_m) / max(g.ramp_m, 1e-6), 0.0, 1.0)
    return steered(obs, g, env_id, drive)


def steered(obs: np.ndarray, g: Gains, env_id: str, drive: Any) -> np.ndarray:
    """The rudder on the line of sight, the scheduled stops and thrust scaled by ``drive``."""
    ix = layout(env_id)
    limit, thrust = stops_and_thrust(obs, ix, g, drive)
    rudder = rudder_deg(obs, ix, g)
    commands = {"limit1": limit, "limit2": limit, "thrust": thrust, "rudder": rudder}
    return to_actions(env_id, commands, obs.shape[0])


CONTROLLERS = {"TransitV1": transit, "WaypointV0": waypoint, "StationV0": station}
"""The controller of each task kind."""


def controller_policy(env_id: str, g: Gains):
    """The controller of ``env_id``'s task with gains ``g``, as a batch policy."""
    controller = CONTROLLERS[waveglider.spec(env_id)["task"]]
    return lambda obs: controller(obs, g, env_id)


def fixed_policy(env_id: str, limit_deg: float, thrust_n: float = 0.0):
    """Both stops at ``limit_deg`` and a constant thrust (the rudder, if any, centred)."""

    def policy(obs: np.ndarray) -> np.ndarray:
        commands = {"limit1": limit_deg, "limit2": limit_deg, "thrust": thrust_n, "rudder": 0.0}
        return to_actions(env_id, commands, obs.shape[0])

    return policy


# The search space per task kind: (gain, low, high); the thrust ranges only where there is a
# propeller.
STOPS = [("base_deg", 5.0, 60.0), ("heave_deg_per_m_s", -60.0, 60.0)]
STOPS += [("pitch_rate_deg_per_rad_s", -60.0, 60.0)]
THRUST = [("thrust_n", 0.0, 2.0), ("thrust_per_speed_n_s_m", 0.0, 4.0)]
STEERING = [("kp", 0.2, 4.0), ("kd_s", -2.0, 4.0), ("crab", 0.0, 1.0)]
SPACES = {
    "TransitV1": STOPS,
    "WaypointV0": STOPS + STEERING,
    "StationV0": STOPS + STEERING + [("dead_band_m", 0.0, 8.0), ("ramp_m", 1.0, 15.0)],
}


def has_propeller(env_id: str) -> bool:
    return any(name == "thrust" for name, _, _ in action_table(env_id))


def search_space(env_id: str) -> list[tuple[str, float, float]]:
    space = list(SPACES[waveglider.spec(env_id)["task"]])
    return space + (THRUST if has_propeller(env_id) else [])


def score(env_id: str, g: Gains, episodes: int) -> float:
    """Mean episode reward on the tuning seeds."""
    stats = harness.run(controller_policy(env_id, g), env_id, episodes, seed=harness.TUNING_SEED)
    return float(np.mean([e.reward for e in stats]))


def tune(env_id: str, budget: int, episodes: int, seed: int = 0, start: Gains | None = None):
    """:func:`train.controllers.search` from ``start`` (scored first) on the tuning seeds.
    Returns (best gains, its tuning score, evaluations used)."""
    objective = lambda g: score(env_id, g, episodes)
    return search(objective, start or Gains(), search_space(env_id), budget, seed, True)


TUNING = {
    # id: (evaluations, tuning episodes per evaluation)
    "WaveGliderWings-v1": (60, 16),
    "WaveGlider-v1": (60, 16),
    "WaveGliderWaypoint-v0": (40, 8),
    "WaveGliderStation-v0": (40, 8),
}
"""The search budget of each id (episodes are 60 s for transit, 600 s waypoints, 240 s
station)."""

START = {
    "TransitV1": Gains(base_deg=30.0),
    "WaypointV0": Gains(base_deg=30.0, thrust_n=0.5, kp=1.0, kd_s=1.0),
    "StationV0": Gains(base_deg=30.0, thrust_n=0.5, kp=1.0, kd_s=1.0),
}
"""Where each search starts: an engineer's first guess."""


def gains_from(entry: dict[str, Any]) -> Gains:
    known = {f.name for f in fields(Gains)}
    return Gains(**{k: v for k, v in entry.items() if k in known})


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description="Tune the irregular-sea controllers.")
    parser.add_argument("--out", type=Path, default=Path("train-out"))
    parser.add_argument("--env", action="append", help="id(s) to tune (default: all four)")
    parser.add_argument("--budget-scale", type=float, default=1.0)
    args = parser.parse_args(argv)
    path = args.out / "guidance.json"
    result = json.loads(path.read_text()) if path.exists() else {}
    for env_id in args.env or list(TUNING):
        budget, episodes = TUNING[env_id]
        budget = max(2, int(budget * args.budget_scale))
        started = time.perf_counter()
        kind = waveglider.spec(env_id)["task"]
        gains, tuned, used = tune(env_id, budget, episodes, start=START[kind])
        result[env_id] = {
            "controller": CONTROLLERS[kind].__name__,
            "gains": asdict(gains),
            "tuning_reward": tuned,
            "evaluations": used,
            "episodes_per_evaluation": episodes,
            "tuning_seeds": [harness.TUNING_SEED, harness.TUNING_SEED + episodes - 1],
            "tuning_s": round(time.perf_counter() - started, 1),
        }
        print(f"{env_id}: reward {tuned:.3f} after {used} evaluations; {asdict(gains)}", flush=True)
        args.out.mkdir(parents=True, exist_ok=True)
        path.write_text(json.dumps(result, indent=1) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
