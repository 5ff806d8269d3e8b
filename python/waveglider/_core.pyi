"""Typed stubs of the compiled core ``waveglider._core`` (the user-facing documentation)."""

import os
from collections.abc import Sequence
from typing import Any, TypeAlias

import numpy as np
import numpy.typing as npt

DEFAULT_DT: float
"""Default physics step (s): 0.001."""

__version__: str

ENVELOPE: dict[str, float]
"""The physical envelope (max_speed_m_s, max_body_rate_rad_s, max_joint_rate_rad_s,
max_joint_angle_rad, max_depth_m): a physics step whose result leaves it is refused like a
non-finite one (``DivergedError``; the env ends the episode as ``"diverged"``)."""

MAX_ENVS: int
"""Most environments in one ``Batch`` (2**20)."""

BYTES_PER_ENV: int
"""Memory a batch reserves per env (bytes); a batch that cannot get it raises
``OutOfMemoryError`` (a ``MemoryError``) with the size asked for."""

MAX_SAMPLES: int
"""Most samples one ``Simulator.run`` keeps (10**7)."""

MAX_STEPS_PER_CALL: int
"""Most physics steps one ``Simulator.step`` call takes (10**10)."""

class WaveGliderError(Exception): ...
class ConfigError(WaveGliderError, ValueError): ...
class InvalidInputError(WaveGliderError, ValueError): ...
class DivergedError(WaveGliderError, RuntimeError): ...
class InternalError(WaveGliderError, RuntimeError): ...
class ResetNeededError(WaveGliderError, RuntimeError): ...
class OutOfMemoryError(WaveGliderError, MemoryError): ...
class ConcurrentUseError(WaveGliderError, RuntimeError): ...

class UnknownArgumentError(ConfigError, TypeError):
    """A keyword argument an environment does not take; the message words it as Python
    words an unexpected keyword argument (``... got an unexpected keyword argument
    'frameskip'; it takes ...``)."""

ConfigLike: TypeAlias = dict[str, Any] | str | os.PathLike[str] | None

class Simulator:
    """The WAVE glider: an ellipsoidal hull (6 DoF) with two hinged wings (2 DoF) in a sea
    (the paper's regular Airy wave by default, or an irregular, directional JONSWAP or
    Pierson–Moskowitz sea; ``[sea]`` and ``[current]`` tables), integrated by RK4 (or, with
    ``{"integrator": {"method": "rk4-split"}}``, by RK4 with the wings' stop contacts split
    off and substepped, which allows steps of 10 ms and more) with quaternion attitude.

    Args:
        config: ``None`` for the calibrated ``"default"`` preset; a preset name
            (``"default"``, ``"paper-literal"``, ``"stabilised"``, ``"stabilised-fast"``); a path
            to a TOML file (an optional top-level
            ``preset = "..."`` key picks the base, every other key overrides it); or a dict of
            overrides in the same nested shape, e.g. ``{"joint": {"limit_deg": 30}}``.
        dt: physics step (s), in (0, 0.05] and within the integrator's stability bound for
            the configuration: for RK4 dt·λ ≤ 2.5 for the stiffest rate λ its parameters imply
            (3.5 ms for the default preset, 2.0 ms for ``paper-literal``); for ``rk4-split``
            the same for every mode but the stops' (25 ms for ``default``, 14 ms for
            ``stabilised-fast``), with the stop substeps at most
            ``integrator.max_stop_substeps``. Default 0.001.

    Raises:
        waveglider.ConfigError: unknown key, wrong type, NaN or out-of-range value, a dt
            beyond the stability bound, a propeller that could drive the hull out of the
            physical envelope or stops too weak to hold their wing; the message names the
            field (``wing.chord_m``), the accepted range and the value.

    A new simulator is at the paper's initial state: position (0, 0, 0.05) m NED, roll/pitch/
    yaw (0, 0, 180°), wings at 0, at rest, stops at the configured limit, no thrust.
    """

    def __init__(self, config: ConfigLike = None, dt: float = 0.001) -> None: ...
    def reset(
        self,
        position: tuple[float, float, float] = (0.0, 0.0, 0.05),
        rpy: tuple[float, float, float] = (0.0, 0.0, 3.141592653589793),
        joints: tuple[float, float] = (0.0, 0.0),
        velocity: tuple[float, ...] | None = None,
        time: float = 0.0,
    ) -> None:
        """Starts over at a pose: position (m, NED), rpy (rad, ZYX), joint angles (rad),
        velocity = [u, v, w, p, q, r, dq1, dq2] (body twist m/s and rad/s, joint rates rad/s;
        None for rest), time (s). Commands return to the configured limits and zero thrust."""
    def step(
        self,
        n: int = 1,
        thrust: float = 0.0,
        limits: tuple[float, float] | None = None,
        rudder: float | None = None,
    ) -> None:
        """Advances ``n`` physics steps with thrust command ``thrust`` (N, in [0, T_max]),
        stop-angle commands ``limits`` = (L1, L2) (rad, in [0, limit_max]; None keeps the
        current ones) and rudder command ``rudder`` (rad, in [−δ_max, δ_max]; positive turns
        to starboard; None keeps the current one; only 0 without a rudder). The stops and
        the rudder move toward their commands at their configured rates and the thrust lags
        its command. Releases the GIL; Ctrl-C stops it within a fraction of a second at the
        last completed physics step (``KeyboardInterrupt``).

        Raises:
            waveglider.InvalidInputError: a non-finite or out-of-range command, or ``n`` not
                an integer in [0, MAX_STEPS_PER_CALL].
            waveglider.DivergedError: a step turned non-finite or left the physical
                envelope (:data:`ENVELOPE`); the last physical state is kept.
            waveglider.ConcurrentUseError: the simulator is in use by another thread.
        """
    def run(
        self,
        duration: float,
        sample_every: float = 0.01,
        thrust: float = 0.0,
        limits: tuple[float, float] | None = None,
        rudder: float | None = None,
    ) -> dict[str, npt.NDArray[np.float64]]:
        """Runs ``duration`` seconds and returns samples at the start and every
        ``sample_every`` seconds. Keys (SI units, angles in rad): t; x, y, z (NED position);
        roll, pitch, yaw (ZYX, yaw unwrapped); vx, vy, vz (inertial velocity); u, v, w, p,
        q, r (body twist); q1, q2, dq1, dq2 (wing angles and rates); lift1, lift2 (signed,
        N), drag1, drag2 (N); aoa1, aoa2 (angle of attack); submerged_fraction (V_sub/V_dry);
        wave_height (surface z above the hull, NED); depth (hull z minus surface z); limit1,
        limit2 (stop angles); thrust (N); propeller_power (W); propeller_energy (J);
        energy (J, as :meth:`energy`); current_x, current_y (the current at the hull, m/s,
        inertial NED); rudder (deflection, rad); rudder_force, fin_force (side forces, N,
        body y); rudder_torque (hinge torque, N m); rudder_energy (actuator energy, J). At
        most :data:`MAX_SAMPLES` samples; a record that cannot be held raises
        ``OutOfMemoryError`` with its size before any step. Ctrl-C stops it like
        :meth:`step` (the samples are dropped; the simulator is at its last completed
        physics step)."""
    def heading_hold(
        self, heading: float, kp: float | None = None, kd: float | None = None
    ) -> float:
        """The built-in PD heading hold's rudder command (rad) toward compass heading
        ``heading`` (rad): −K_p e − K_d r saturated at ±δ_max (defaults K_p = 10,
        K_d = 5 s); 0 without a rudder."""
    @property
    def state(self) -> dict[str, Any]:
        """The full state as plain data: time, position, attitude_wxyz, rpy (informative),
        joints, twist, joint_rates, limits, thrust, propeller_energy, command_limits,
        command_thrust, rudder, rudder_energy, command_rudder. ``set_state(sim.state)`` then
        ``step`` reproduces bitwise (the rudder keys may be absent: 0)."""
    def set_state(self, state: dict[str, Any]) -> None:
        """Restores a state produced by :attr:`state` (``rpy`` is ignored). Every value is
        checked first (finite, a unit quaternion, stop angles in [0, limit_max], thrust in
        [0, T_max], energy ≥ 0, inside the envelope): ``InvalidInputError`` names the value,
        and nothing changes."""
    @property
    def time(self) -> float:
        """Simulation time (s)."""
    @property
    def dt(self) -> float:
        """Physics step (s)."""
    @property
    def rpy(self) -> tuple[float, float, float]:
        """Roll, pitch, yaw (rad, ZYX)."""
    @property
    def dynamics(self) -> str:
        """Forward-dynamics path: ``"fast"`` (composite rigid bodies, default) or
        ``"algorithm1"`` (the paper's Algorithm 1, the reference). Settable."""
    @dynamics.setter
    def dynamics(self, path: str) -> None: ...
    def energy(self) -> float:
        """Total mechanical energy (J): ½ζᵀMζ (added mass included) + buoyancy potential
        ρ g V_sub (z_B − h) − m g z_G + elastic energy in the stops."""
    def momentum(self) -> tuple[list[float], list[float]]:
        """(linear kg m/s, angular about the inertial origin kg m²/s), inertial frame."""
    def mass_matrix(self) -> npt.NDArray[np.float64]:
        """M(q), 8×8, in the coordinates [u v w p q r dq1 dq2]."""
    @property
    def config(self) -> dict[str, Any]:
        """The effective parameters (sections sea, current, hull, wing, joint, propeller)."""
    @property
    def sea(self) -> Any:
        """The sea the simulator sails in, as a :class:`waveglider.Sea` (a copy: sampling it
        gives exactly what the physics sees)."""

class Sea:
    """The core's sea (wrapped by ``waveglider.Sea``, which documents it and broadcasts).

    Args:
        config: as for :class:`Simulator`; only ``[sea]`` and ``[current]`` are used.
    """

    def __init__(self, config: ConfigLike = None) -> None: ...
    def elevation(
        self,
        x: npt.NDArray[np.float64],
        y: npt.NDArray[np.float64],
        t: npt.NDArray[np.float64],
    ) -> npt.NDArray[np.float64]:
        """Surface heights (m, NED) at equal-length, contiguous 1-D arrays."""
    def velocity(
        self,
        x: npt.NDArray[np.float64],
        y: npt.NDArray[np.float64],
        z: npt.NDArray[np.float64],
        t: npt.NDArray[np.float64],
    ) -> npt.NDArray[np.float64]:
        """Water velocities (m/s, inertial NED, current included), shape (n, 3)."""
    @property
    def components(self) -> dict[str, npt.NDArray[np.float64]]:
        """frequency, wavenumber, direction, amplitude, phase of a spectral sea's components."""
    @property
    def config(self) -> dict[str, Any]:
        """{"sea": {...}, "current": {...}}."""
    @property
    def current(self) -> tuple[float, float, float]:
        """The current's velocity (m/s, inertial NED)."""
    @property
    def kind(self) -> str:
        """ "regular", "jonswap" or "pierson_moskowitz"."""

def hydrostatics(
    position: tuple[float, float, float],
    rpy: tuple[float, float, float],
    surface_z: float,
    config: ConfigLike = None,
) -> tuple[float, tuple[float, float, float]]:
    """Submerged volume (m³) and centre of buoyancy (m, NED) of the hull at ``position``
    (NED) and ``rpy`` (rad, ZYX) under a horizontal water plane at z = ``surface_z``; exact
    ellipsoid/plane cut."""

def config_ranges() -> dict[str, dict[str, Any]]:
    """Every numeric config field (array elements as ``name[i]``) with the range the core
    checks: ``low``, ``high`` (always included), ``low_inclusive``, ``integer``."""

def preset_names() -> list[str]:
    """Names of the built-in presets."""

def resolve_config(config: ConfigLike = None) -> dict[str, Any]:
    """The effective, validated parameters for a ``config`` argument."""

def _panic_for_tests() -> None:
    """Panics in Rust inside the binding's guard: raises ``waveglider.InternalError``."""

def spec(env_id: str) -> dict[str, Any]:
    """Everything about a registered id with its default arguments (see ``waveglider.spec``):
    ``observation`` (list of dicts: name, unit, low, high, noise), ``actions`` (name,
    description, low, high, unit), ``reward_terms``, ``info_keys``, ``termination_names``,
    ``reset_options``, ``metric``, ``lower_is_better``, ``default_vehicle``, ``control_dt``,
    ``physics_dt``, ``max_episode_steps``, ``arguments``, ``defaults`` and ``config``."""

def atan2(y: npt.NDArray[np.float64], x: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]:
    """The core's atan2 of 1-D float64 arrays of equal length: the same bits on every machine
    (:mod:`waveglider.portable` broadcasts it)."""

def sin_cos(
    x: npt.NDArray[np.float64],
) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
    """(sin x, cos x) of a 1-D float64 array by the core's own functions."""

class TetheredSimulator:
    """The Wave Glider as it is deployed: a surface float towed by a submerged sub with
    ``wing.pairs`` hinged wing pairs on torsion springs between actuated stops, a rudder and
    a thruster, on an elastic, tension-only umbilical (docs/model.md §9). Stepped by RK4 at
    ``dt`` through the same physics step as :class:`Simulator`; the GIL is released while it
    steps and Ctrl-C stops it at its last completed physics step.

    Args:
        params: overrides of the parameter table by key (``{"tether.length_m": 8.0}``);
            :meth:`table` lists every key with its unit, default, range and source. A key
            not in the table or a value out of its range raises ``ConfigError`` naming it.
        preset: ``"sv2"`` (the table's defaults) or ``"sv3"`` (a larger float, an 8 m
            umbilical and a thruster).
        sea: the sea and current, as the ``config`` of :class:`Simulator` (its ``sea`` and
            ``current`` sections are used; default: the paper's regular wave).
        dt: the physics step (s), in (0, 0.05].
        water: where the physics reads the water: ``"points"`` at every point that needs
            it, every RK4 stage (72 sums over the components a physics step), or ``"local"``
            summed once a step near the float, the umbilical's middle and the sub and
            expanded in space and time (3 sums a step, about 6.5× faster; every mean speed of
            the case study within 0.013 m/s of ``"points"``: docs/model.md §9, "Reading the
            water"). ``"local"`` refuses a Wheeler-stretched sea.
    """

    def __init__(
        self,
        params: dict[str, float] | None = None,
        preset: str = "sv2",
        sea: ConfigLike = None,
        dt: float = 0.01,
        water: str = "points",
    ) -> None: ...
    @staticmethod
    def table() -> list[dict[str, Any]]:
        """The parameter table: one dict per row (key, symbol, unit, what, default, range,
        source)."""
    def params(self) -> dict[str, float]:
        """The parameters in use, by key."""
    def step(
        self,
        n: int | None = None,
        limits: Sequence[float] | None = None,
        thrust: float = 0.0,
        rudder: float | None = None,
    ) -> None:
        """``n`` physics steps (default 1) holding the command: the fore and aft wing pairs'
        stop angles (rad, in [0, ``wing.limit_max_rad``]; default: as held), the thrust (N, in
        [0, ``thruster.max_n``]) and the rudder (rad, ±``rudder.max_rad``; default: as held).
        A refused step raises ``DivergedError`` and keeps the last accepted state."""
    @property
    def time(self) -> float: ...
    @property
    def dt(self) -> float: ...
    @property
    def water(self) -> str:
        """Where the physics reads the water: ``"points"`` or ``"local"``."""
    def float_position(self) -> npt.NDArray[np.float64]:
        """The float's position (NED, m)."""
    def float_velocity(self) -> npt.NDArray[np.float64]:
        """The float's velocity over ground (NED, m/s)."""
    def sub_position(self) -> npt.NDArray[np.float64]:
        """The sub's position (NED, m)."""
    def heading(self) -> float:
        """The float's heading (rad, from north toward east)."""
    def wing_angles(self) -> npt.NDArray[np.float64]:
        """The active wing pairs' angles relative to the sub (rad, nose up positive)."""
    def tension(self) -> float:
        """The umbilical's tension now (N, never negative)."""
    def wing_thrust(self) -> float:
        """The wing pairs' hydrodynamic force along the sub's axis now (N)."""
    def thruster_energy(self) -> float:
        """The thruster's ideal electrical energy so far (J)."""
    def calm_energy(self) -> float:
        """The mechanical energy as calm water counts it (J): conserved with every damping
        off (``TetheredParams.without_damping`` in the core)."""
    def coordinates(self) -> npt.NDArray[np.float64]:
        """The integrated coordinates (the core's layout, docs/model.md §9)."""

class Mlp:
    """A multilayer perceptron evaluated by the core in a fixed order (float64 products and
    sums in index order, the core's tanh): the same bits on every machine.
    ``layers``: ``(weights (outputs, inputs), bias (outputs,))`` float32 pairs, the head
    last; ``activation`` (``"tanh"`` or ``"relu"``) after every layer but the head;
    ``squash``: tanh on the output. Bad shapes or values raise ``InvalidInputError``."""

    def __init__(
        self,
        layers: list[tuple[npt.NDArray[np.float32], npt.NDArray[np.float32]]],
        activation: str = "tanh",
        squash: bool = False,
    ) -> None: ...
    @property
    def inputs(self) -> int: ...
    @property
    def outputs(self) -> int: ...
    def __call__(self, obs: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]:
        """The outputs (n, outputs) for observations (n, inputs)."""

def env_ids() -> list[str]:
    """Every registered id, in order."""

class Env:
    """One environment of a Rust task (wrapped by ``waveglider.WaveGliderEnv`` and the
    classes of ``waveglider.tasks``).

    Args:
        task: the arguments the user set, by their field names (``control_dt``,
            ``energy_weight``, ...; the id's spec lists them); the core fills in the rest.
        vehicle: the vehicle config, as for :class:`Simulator` (default: the id's preset;
            a dict of overrides applies onto it).
        env_id: the registered id whose task and defaults to build.
    """

    def __init__(
        self,
        task: dict[str, Any] | None = None,
        vehicle: ConfigLike = None,
        env_id: str = "WaveGlider-v0",
    ) -> None: ...
    def reset(
        self, seed: int | None = None, options: dict[str, float] | None = None
    ) -> tuple[npt.NDArray[np.float32], dict[str, Any]]:
        """Starts an episode (reseeded when ``seed`` is given; ``options`` fixes some of the
        task's ``reset_options``); returns (obs, what the reset drew)."""
    def step(
        self, action: npt.NDArray[np.float32]
    ) -> tuple[npt.NDArray[np.float32], float, bool, bool, dict[str, Any]]:
        """One control period; releases the GIL. Raises ``InvalidInputError`` for a wrong
        length or a non-finite entry, ``ResetNeededError`` when not reset."""
    def observation_bounds(self) -> tuple[npt.NDArray[np.float32], npt.NDArray[np.float32]]:
        """(low, high) of the observation."""
    def spec(self) -> dict[str, Any]:
        """This env's spec (as :func:`spec`, for its own arguments)."""
    @property
    def control_dt(self) -> float: ...
    @property
    def action_dim(self) -> int: ...
    @property
    def energy_weight(self) -> float: ...
    def snapshot(self, surface_x: list[float] | None = None) -> dict[str, Any]:
        """Pose, wings, stops, thrust, rudder, sea, current, goals and geometry, for
        rendering; ``surface`` is the sea's surface height (m, NED) at the points
        ``surface_x`` along the hull's y."""
    def get_state(self) -> dict[str, Any]:
        """The full state as plain data: ``sim`` (as ``Simulator.state``), ``rng_seed``,
        ``rng_draws``, ``sea`` (A, ω, φ₀), ``episode`` (the irregular-sea tasks' draws),
        ``noise_seed``, ``noise_draws``, ``elapsed_steps``, ``ready``."""
    def set_state(self, state: dict[str, Any]) -> None:
        """Restores a state from :meth:`get_state`; stepping on is bitwise identical."""
    def observe(self) -> npt.NDArray[np.float32]:
        """The latest observation again (its sensor noise replayed)."""

class Batch:
    """``num_envs`` environments stepped in parallel on ``num_threads`` threads (0: one per
    core), autoreset in Rust (``same_step``: in the step that ends an episode; otherwise on
    the next step). Env i is seeded ``seed + i``. ``kernel``: ``"auto"`` (default; the
    physics of four envs at a time in SIMD lanes) or ``"scalar"`` (one at a time): the same
    bits either way."""

    def __init__(
        self,
        num_envs: int,
        num_threads: int = 0,
        same_step: bool = False,
        task: dict[str, Any] | None = None,
        vehicle: ConfigLike = None,
        env_id: str = "WaveGlider-v0",
        kernel: str | None = None,
    ) -> None: ...
    @property
    def num_envs(self) -> int: ...
    @property
    def num_threads(self) -> int: ...
    @property
    def kernel(self) -> str: ...
    @property
    def kernel_resolved(self) -> str: ...
    @property
    def action_dim(self) -> int: ...
    @property
    def obs_dim(self) -> int: ...
    @property
    def control_dt(self) -> float: ...
    @property
    def energy_weight(self) -> float: ...
    def observation_bounds(self) -> tuple[npt.NDArray[np.float32], npt.NDArray[np.float32]]: ...
    def spec(self) -> dict[str, Any]:
        """The envs' spec (as :func:`spec`, for their arguments)."""
    def get_state(self, index: int) -> dict[str, Any]:
        """The full state of env ``index`` (as ``Env.get_state``)."""
    def set_state(self, index: int, state: dict[str, Any]) -> None:
        """Restores env ``index``; an env between episodes waits for its autoreset."""
    def copy_state(self, source: Batch, index: int, lanes: list[int] | None = None) -> None:
        """Copies env ``index`` of ``source`` (this batch or another of the same id and
        arguments) into the envs ``lanes`` (default: all), in the core: bitwise
        ``set_state(l, source.get_state(index))`` on each lane without the dict (the
        planner's copy, :mod:`waveglider.planning`). The state is checked once; a bad lane
        or a batch of another id raises ``InvalidInputError``."""
    def rollout(
        self, actions: npt.NDArray[np.float32]
    ) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.int64], npt.NDArray[np.bool_]]:
        """Steps every env ``horizon`` times with its own actions (N, horizon, action_dim)
        in one call, without Python between the steps (the GIL released; Ctrl-C between
        steps raises ``KeyboardInterrupt``, the envs left where they were): returns (the sum
        of each env's rewards up to and including the step that ended its episode (N,)
        float64; the steps counted (N,) int64, ``horizon`` where it did not end; whether it
        ended (N,) bool). An env past its end goes on with the batch's autoreset, uncounted.
        Bitwise the same steps one by one."""
    def observations(self) -> npt.NDArray[np.float32]:
        """The current observations (N, obs_dim), a new array."""
    def snapshot(self, index: int, surface_x: list[float] | None = None) -> dict[str, Any]:
        """Env ``index``'s pose and sea, as ``Env.snapshot``."""
    def reset(
        self,
        seed: int | None = None,
        options: dict[str, float] | None = None,
        mask: list[bool] | None = None,
    ) -> tuple[npt.NDArray[np.float32], dict[str, npt.NDArray[Any]]]:
        """Resets the envs selected by ``mask`` (all by default); returns (obs (N, obs_dim),
        what each reset drew, key by key)."""
    def reset_infos(self, indices: list[int]) -> dict[str, npt.NDArray[Any]]:
        """What the latest reset of each env at ``indices`` drew (an autoreset's included),
        key by key as ``reset`` returns it, one row per index in order; reads only."""
    def step(
        self,
        actions: npt.NDArray[np.float32],
        obs_out: npt.NDArray[np.float32] | None = None,
    ) -> tuple[
        npt.NDArray[np.float32],
        npt.NDArray[np.float64],
        npt.NDArray[np.bool_],
        npt.NDArray[np.bool_],
        dict[str, npt.NDArray[Any]],
    ]:
        """Steps every env with its row of ``actions`` (N, action_dim); releases the GIL.
        Returns (obs, rewards, terminated, truncated, arrays) where arrays holds
        ``progress_m``, ``energy_j``, the task's reward terms, ``distance_m`` and
        ``waypoint`` where the task has goals, ``termination_code``, ``elapsed_steps``,
        ``was_reset``, ``has_final`` and, when some episode ended in a same-step batch,
        ``final_obs`` (N, obs_dim).

        The actions are copied (under the GIL) into a buffer the batch reuses. With
        ``obs_out`` (writable, C-contiguous float32, shape (N, obs_dim)) the worker threads write
        the observations straight into it while the GIL is released, so no other thread may
        touch it during the call, and it is returned as ``obs``; otherwise ``obs`` is a new
        array."""
