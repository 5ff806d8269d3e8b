"""A planner that knows the sea: sampling-based receding-horizon control on the simulator
itself, the upper bound of what a policy of an id can get.

At every control step the planner copies each env's full state — vehicle, sea realisation,
random streams — into ``candidates`` lanes of a batch of its own (``Batch.copy_state``, in the
core), rolls each lane's candidate action sequence ``horizon`` steps ahead in one call
(``Batch.rollout``, no Python between the steps) and commits the first action of the best
one, as MuJoCo MPC's planners do:

- ``method="sampling"`` (predictive sampling): the nominal plan (the last best, shifted one
  step) and ``candidates − 1`` Gaussian perturbations of it; the best becomes the nominal.
- ``method="cem"`` (the cross-entropy method): ``iterations`` rounds of ``candidates``
  samples around a mean plan, the mean and spread refitted to the ``elites`` best; the best
  sample seen is committed.

A plan is parameterised (``parameterisation``) as ``"constant"`` (one action held over the
horizon), ``"spline"`` (``knots`` actions, linearly interpolated over the horizon) or
``"grid"`` (predictive sampling over a fixed list of candidate actions, ``grid``, each held
constant: e.g. both stops at 10°, 15°, …, 60°). ``base`` (a batch policy of the
observation) centres the samples on the base policy's current action instead of the
nominal plan; with ``from_base`` (action indices) those entries are not planned but taken
from the base policy's current action (e.g. the tuned law's thrust while the stops are
planned).

With ``closed_loop=True`` the base policy also acts *inside* the rollout: at every step of
every candidate it reads that lane's observation, and its action fills the ``from_base``
entries and every entry of the plan that is NaN (a grid row of NaN only is the base policy
itself, closed loop). This is the planner of a task whose law steers (waypoints, station):
the stops planned, the course held by the law as it would be, step by step, rather than by
its action of the first step held open loop. With ``residual=True`` as well, a plan's entries
are offsets added to the base policy's action at each step (the sum clipped to [−1, 1]): a grid
row of zeros is the base policy itself, and the candidates stay near what it would do. With
``hold=h`` as well, a candidate's plan acts for its first ``h`` steps and the base policy alone
for the rest of the horizon: each candidate is scored by what it sets going and the base policy
then makes of it (the rollout algorithm of approximate dynamic programming, which improves on
the base policy when the candidates include it and the horizon is long enough to see where a
choice leads — a station's overshoot, a waypoint's turn).

Because it reads the true state and the future sea, its score is a *ceiling* — reported as
``planner (knows the sea)`` — not a baseline a deployable policy is expected to match.

With ``knows="spectrum"`` it knows only what a glider could: its own state and the sea's
spectrum (H_s, T_p, direction, spreading, current), not the waves' phases. Each candidate is
then rolled out in ``imagined`` seas of that spectrum with phases of the planner's own
drawing (new ones every control step, from each env's own seeded stream) and scored by its
mean return over them: a stochastic planner, reported as ``planner (knows the spectrum)``.
Deterministic for a seed: env i of the evaluated batch draws its samples from its own stream
(``seed + i``), so a planner's actions do not depend on the batch's size.

Use it through the evaluation harness (``train.harness.run`` binds it to its batch)::

    from waveglider.planning import Planner
    from train.harness import run_held_out
    planner = Planner("WaveGliderWings-v2", horizon=4, candidates=11)
    episodes = run_held_out(planner, "WaveGliderWings-v2", 16)
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from waveglider.errors import InvalidInputError

METHODS = ("sampling", "cem")
PARAMETERISATIONS = ("constant", "spline", "grid")
KNOWS = ("sea", "spectrum")
SEED_AT = (6, 7)
"""Where a saved env state's ``episode`` holds its sea's seed (high, low 32 bits)."""


@dataclass(frozen=True)
class PlannerConfig:
    """A planner's options (see the module docstring)."""

    method: str = "sampling"
    horizon: int = 4
    """Control steps each candidate is rolled out."""
    candidates: int = 16
    """Candidate plans per env and round."""
    parameterisation: str = "constant"
    knots: int = 2
    """Spline knots (``"spline"``)."""
    noise: float = 0.3
    """Standard deviation of the perturbations (action units, [−1, 1])."""
    iterations: int = 3
    """CEM rounds."""
    elites: int = 4
    """CEM elites."""
    seed: int = 0
    knows: str = "sea"
    """``"sea"``: the true future sea; ``"spectrum"``: its spectrum only, the phases imagined."""
    imagined: int = 4
    """Seas each candidate is scored in with ``knows="spectrum"``."""
    closed_loop: bool = False
    """The base policy acts inside the rollout, step by step (see the module docstring)."""
    residual: bool = False
    """With ``closed_loop``: the plan's entries are offsets to the base policy's action."""
    hold: int | None = None
    """With ``closed_loop``: steps the plan acts for, the base policy alone after them."""

    def check(self) -> None:
        """Raises ``InvalidInputError`` naming the first bad option."""
        if self.method not in METHODS:
            raise InvalidInputError(f"method must be one of {METHODS}, got {self.method!r}")
        if self.parameterisation not in PARAMETERISATIONS:
            raise InvalidInputError(
                f"parameterisation must be one of {PARAMETERISATIONS}, got "
                f"{self.parameterisation!r}"
            )
        if self.knows not in KNOWS:
            raise InvalidInputError(f"knows must be one of {KNOWS}, got {self.knows!r}")
        for name, low in (
            ("horizon", 1),
            ("candidates", 1),
            ("knots", 2),
            ("iterations", 1),
            ("imagined", 1),
        ):
            value = getattr(self, name)
            if not isinstance(value, int) or value < low:
                raise InvalidInputError(f"{name} must be an integer ≥ {low}, got {value!r}")
        if not (1 <= self.elites <= self.candidates):
            raise InvalidInputError(
                f"elites must be in [1, candidates = {self.candidates}], got {self.elites}"
            )
        if not isinstance(self.closed_loop, bool):
            raise InvalidInputError(f"closed_loop must be True or False, got {self.closed_loop!r}")
        if not isinstance(self.residual, bool):
            raise InvalidInputError(f"residual must be True or False, got {self.residual!r}")
        if self.residual and not self.closed_loop:
            raise InvalidInputError(
                "residual: offsets to the base policy's action at each step need "
                "closed_loop=True, got closed_loop=False"
            )
        if self.hold is not None:
            if not self.closed_loop:
                raise InvalidInputError(
                    "hold: the base policy acting after the plan needs closed_loop=True, got "
                    "closed_loop=False"
                )
            if not isinstance(self.hold, int) or not (1 <= self.hold <= self.horizon):
                raise InvalidInputError(
                    f"hold must be an integer in [1, horizon = {self.horizon}], got {self.hold!r}"
                )
        if not (np.isfinite(self.noise) and self.noise >= 0.0):
            raise InvalidInputError(f"noise must be finite and ≥ 0, got {self.noise}")


class Planner:
    """A receding-horizon planner for ``env_id`` (see the module docstring); a batch policy
    once bound to the batch it acts in (:meth:`bind`)."""

    def __init__(
        self,
        env_id: str,
        *,
        grid: Sequence[Sequence[float]] | None = None,
        base: Callable[[np.ndarray], np.ndarray] | None = None,
        from_base: Sequence[int] = (),
        num_threads: int | None = None,
        env_kwargs: dict[str, Any] | None = None,
        **options: Any,
    ) -> None:
        self.config = PlannerConfig(**options)
        self.config.check()
        self.env_id = env_id
        self.env_kwargs = dict(env_kwargs or {})
        self.base = base
        self.from_base = tuple(int(i) for i in from_base)
        if self.from_base and base is None:
            raise InvalidInputError(
                f"from_base: action entries {list(self.from_base)} taken from the base policy "
                "need a base policy, got base=None"
            )
        if self.config.closed_loop and base is None:
            raise InvalidInputError(
                "closed_loop: the base policy acting inside the rollout needs a base policy, "
                "got base=None"
            )
        self._held: np.ndarray | None = None
        self.num_threads = num_threads
        self.grid = None if grid is None else np.asarray(grid, dtype=np.float32)
        if self.config.parameterisation == "grid":
            if self.grid is None or self.grid.ndim != 2 or len(self.grid) == 0:
                raise InvalidInputError(
                    "grid: parameterisation 'grid' needs a list of candidate actions "
                    f"(k, action_dim), got {None if grid is None else np.shape(grid)}"
                )
            if self.config.method != "sampling":
                raise InvalidInputError("grid: a grid of candidates is predictive sampling only")
            if np.isnan(self.grid).any() and not self.config.closed_loop:
                raise InvalidInputError(
                    "grid: NaN entries (the base policy's action) need closed_loop=True"
                )
        self._source: Any = None
        self._lanes: Any = None
        self._nominal: np.ndarray | None = None
        self._rngs: list[np.random.Generator] = []
        self.rollouts = 0
        """Candidate rollouts so far (lanes × rounds)."""

    # --- binding -------------------------------------------------------------------------

    def bind(self, batch: Any) -> None:
        """Acts for the envs of ``batch`` (a ``waveglider._core.Batch``, or a vector env with
        one): builds the planner's own lanes, one set of candidates per env."""
        from waveglider.vector import WaveGliderVectorEnv

        self.close()  # a planner bound again (a new set of episodes) plans with new lanes
        # The lanes are envs of the same arguments as the batch's (a vector env's own), else
        # of env_id with env_kwargs.
        args = dict(
            getattr(batch, "_init_args", None) or {"env_id": self.env_id, **self.env_kwargs}
        )
        for key in ("num_envs", "num_threads", "render_mode", "copy", "autoreset_mode"):
            args.pop(key, None)
        batch = getattr(batch, "_batch", batch)
        n = batch.num_envs
        k = len(self.grid) if self.config.parameterisation == "grid" else self.config.candidates
        self._k = k
        # With the spectrum only, each env's state goes first into `imagined` envs of a
        # staging batch, each with a sea of the planner's own phases, and from there into its
        # candidates' lanes.
        self._m = self.config.imagined if self.config.knows == "spectrum" else 1
        if self.config.knows == "spectrum":
            self._stage_env = WaveGliderVectorEnv(n * self._m, num_threads=1, **args)
            self._stage = self._stage_env._batch
            # Env i imagines its seas from its own stream, as it draws its samples: a
            # planner's actions do not depend on the batch's size.
            self._seas = [np.random.default_rng([self.config.seed, 0x5EA, i]) for i in range(n)]
        self._lanes_env = WaveGliderVectorEnv(n * k * self._m, num_threads=self.num_threads, **args)
        self._lanes = self._lanes_env._batch
        self._source = batch
        self._action_dim = batch.action_dim
        self._nominal = np.zeros((n, self.config.horizon, self._action_dim), np.float32)
        self._rngs = [np.random.default_rng(self.config.seed + i) for i in range(n)]

    def close(self) -> None:
        """Frees the planner's lanes."""
        if self._lanes is not None:
            self._lanes_env.close()
            self._lanes = None
            if getattr(self, "_stage", None) is not None:
                self._stage_env.close()
                self._stage = None

    # --- planning --------------------------------------------------------------------------

    def _plans(self, params: np.ndarray) -> np.ndarray:
        """Plans (…, horizon, action_dim) of parameters (…, P, action_dim)."""
        h = self.config.horizon
        if self.config.parameterisation != "spline":
            return np.broadcast_to(params[..., :1, :], (*params.shape[:-2], h, params.shape[-1]))
        knots = params.shape[-2]
        where = np.linspace(0.0, knots - 1, h)
        lo = np.floor(where).astype(int).clip(0, knots - 2)
        frac = (where - lo)[:, None].astype(np.float32)
        return params[..., lo, :] * (1 - frac) + params[..., lo + 1, :] * frac

    def _load(self) -> None:
        k, m = self._k, self._m
        if self.config.knows == "sea":
            for i in range(self._source.num_envs):
                self._lanes.copy_state(self._source, i, list(range(i * k, (i + 1) * k)))
            return
        # Lane ((i·m + j)·k + c): env i, imagined sea j, candidate c.
        for i in range(self._source.num_envs):
            state = self._source.get_state(i)
            seeds = self._seas[i].integers(0, 2**32, size=m)
            for j in range(m):
                state["episode"][SEED_AT[0]] = 0.0
                state["episode"][SEED_AT[1]] = float(seeds[j])
                self._stage.set_state(i * m + j, state)
                first = (i * m + j) * k
                self._lanes.copy_state(self._stage, i * m + j, list(range(first, first + k)))

    def _evaluate(self, params: np.ndarray) -> np.ndarray:
        """Returns (n, k) of candidate parameters (n, k, P, action_dim), from every env's
        current state: each candidate's return (with the spectrum only, its mean over the
        imagined seas)."""
        n, k = params.shape[:2]
        m = self._m
        self._load()
        plans = self._with_base(np.clip(self._plans(params), -1.0, 1.0).astype(np.float32))
        plans = np.broadcast_to(plans[:, None], (n, m, *plans.shape[1:]))
        plans = np.ascontiguousarray(plans.reshape(n * m * k, self.config.horizon, -1))
        if self.config.hold is not None:
            plans = plans.copy()
            plans[:, self.config.hold :] = np.nan
        if self.config.closed_loop:
            returns = self._closed_loop(plans)
        else:
            returns, _, _ = self._lanes.rollout(plans)
        self.rollouts += n * m * k
        return returns.reshape(n, m, k).mean(axis=1)

    def _closed_loop(self, plans: np.ndarray) -> np.ndarray:
        """Each lane's return over its plan (lanes, horizon, action_dim), its NaN entries the
        base policy's action on the lane's observation at that step (one core call a step)."""
        assert self.base is not None
        lanes = plans.shape[0]
        total = np.zeros(lanes)
        alive = np.ones(lanes, dtype=bool)
        for t in range(plans.shape[1]):
            action = self._fill(plans[:, t], lambda: self._lanes.observations())
            reward, _, ended = self._lanes.rollout(action[:, None, :])
            # A lane past its episode's end goes on with the autoreset, uncounted.
            total += np.where(alive, reward, 0.0)
            alive &= ~ended
        return total

    def _fill(self, step: np.ndarray, observe: Callable[[], np.ndarray]) -> np.ndarray:
        """One closed-loop step's actions from the plans' step (lanes, action_dim): NaN
        entries the base policy's action on ``observe()``, and with ``residual`` the others
        offsets to it."""
        assert self.base is not None
        action = np.array(step, dtype=np.float32, copy=True)
        blank = np.isnan(action)
        if not (blank.any() or self.config.residual):
            return action
        base = np.asarray(self.base(observe()), np.float32)
        if self.config.residual:
            action = np.clip(np.where(blank, 0.0, action) + base, -1.0, 1.0).astype(np.float32)
        else:
            action[blank] = base[blank]
        return action

    def _with_base(self, plans: np.ndarray) -> np.ndarray:
        """Plans (n, …, horizon, action_dim) with the ``from_base`` entries set to the base
        policy's current action, held over the horizon (closed loop: NaN, the base's action
        at each step)."""
        if not self.from_base:
            return plans
        plans = np.array(plans, copy=True)
        idx = list(self.from_base)
        if self.config.closed_loop:
            plans[..., idx] = np.nan
            return plans
        assert self._held is not None
        shape = (plans.shape[0],) + (1,) * (plans.ndim - 2) + (len(idx),)
        plans[..., idx] = self._held.reshape(shape)
        return plans

    def _centre(self, obs: np.ndarray) -> np.ndarray:
        """The plan parameters the samples are centred on (n, P, action_dim)."""
        p = self.config.knots if self.config.parameterisation == "spline" else 1
        if self.base is not None:
            a = np.asarray(self.base(obs), np.float32)
            return np.repeat(a[:, None, :], p, axis=1)
        nominal = self._nominal
        assert nominal is not None
        if p == 1:
            return nominal[:, :1, :].copy()
        idx = np.linspace(0, self.config.horizon - 1, p).round().astype(int)
        return nominal[:, idx, :].copy()

    def _noise(self, shape: tuple[int, ...]) -> np.ndarray:
        return np.stack([r.standard_normal(shape) for r in self._rngs]).astype(np.float32)

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        if self._lanes is None:
            raise InvalidInputError(
                "planner: bind it to the batch it acts in first (Planner.bind(batch); the "
                "evaluation harness does it)"
            )
        cfg = self.config
        n = self._source.num_envs
        if self.from_base and not cfg.closed_loop:
            assert self.base is not None
            self._held = np.asarray(self.base(obs), np.float32)[:, list(self.from_base)]
        if cfg.parameterisation == "grid":
            grid = self.grid
            assert grid is not None
            params = np.broadcast_to(grid[None, :, None, :], (n, len(grid), 1, grid.shape[1]))
            returns = self._evaluate(np.ascontiguousarray(params))
            best = params[np.arange(n), returns.argmax(axis=1)]
        elif cfg.method == "sampling":
            centre = self._centre(obs)
            noise = self._noise((cfg.candidates - 1, *centre.shape[1:]))
            params = np.concatenate([centre[:, None], centre[:, None] + cfg.noise * noise], 1)
            returns = self._evaluate(np.clip(params, -1.0, 1.0))
            best = np.clip(params, -1.0, 1.0)[np.arange(n), returns.argmax(axis=1)]
        else:
            mean = self._centre(obs)
            std = np.full_like(mean, cfg.noise)
            best, best_return = mean.copy(), np.full(n, -np.inf)
            for _ in range(cfg.iterations):
                noise = self._noise((cfg.candidates, *mean.shape[1:]))
                params = np.clip(mean[:, None] + std[:, None] * noise, -1.0, 1.0)
                returns = self._evaluate(params)
                order = np.argsort(-returns, axis=1, kind="stable")
                top = returns[np.arange(n), order[:, 0]]
                better = top > best_return
                best[better] = params[np.arange(n), order[:, 0]][better]
                best_return = np.maximum(best_return, top)
                elites = np.take_along_axis(params, order[:, : cfg.elites, None, None], axis=1)
                mean = elites.mean(axis=1)
                std = elites.std(axis=1) + 1e-3
        plan = self._with_base(np.clip(self._plans(best), -1.0, 1.0).astype(np.float32))
        # The next nominal: this plan shifted one step, its last action held (closed loop:
        # its NaN entries stay NaN, filled at each step of the next rollouts).
        assert self._nominal is not None
        self._nominal[:, :-1] = plan[:, 1:]
        self._nominal[:, -1] = plan[:, -1]
        if cfg.closed_loop:
            # The committed step's NaN entries: the base's action now.
            return self._fill(plan[:, 0], lambda: obs)
        return plan[:, 0].copy()


def stop_grid(env_id: str, limits_deg: Sequence[float], thrust_n: Sequence[float] = (0.0,)):
    """Candidate actions with both stops at each of ``limits_deg`` and each thrust of
    ``thrust_n`` (the rudder, where the id has one, centred), in [−1, 1]."""
    from waveglider.controllers import to_actions

    rows = [
        to_actions(env_id, {"limit1": lim, "limit2": lim, "thrust": t, "rudder": 0.0}, 1)[0]
        for lim in limits_deg
        for t in thrust_n
    ]
    return np.asarray(rows, dtype=np.float32)
