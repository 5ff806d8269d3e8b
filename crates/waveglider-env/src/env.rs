//! One WaveGlider environment: a simulator, a seeded RNG and the episode's bookkeeping.

use std::f64::consts::{PI, TAU};
use std::sync::Arc;

use nalgebra::Vector3;
use waveglider_sim::autopilot::HeadingHold;
use waveglider_sim::model::Perturbation;
use waveglider_sim::params::{CurrentParams, SeaKind, SeaParams, Spreading};
use waveglider_sim::{Command, ConfigError, SimError, Simulator, State};

use crate::action;
use crate::config::{AMPLITUDE_VALID_M, EnvConfig, FREQUENCY_VALID_RAD_S, MAX_WAYPOINTS};
use crate::episode::{self, Termination};
use crate::error::EnvError;
use crate::observation::{self, Entry, OBS_DIM};
use crate::rng::{Stream, StreamPosition};
use crate::sensed::{self, Context, SensedEntry};
use crate::task::{RudderMode, TaskId};

/// The episode of an irregular-sea task: what its reset drew (all of it plain data, so a
/// saved env restores bitwise).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Episode {
    /// H_s (m).
    pub significant_height_m: f64,
    /// T_p (s).
    pub peak_period_s: f64,
    /// Mean direction the waves travel toward (deg, compass, from +x).
    pub direction_deg: f64,
    /// s of the cos-2s spreading.
    pub spreading_s: f64,
    /// Current speed (m/s).
    pub current_speed_m_s: f64,
    /// Direction the current flows toward (deg).
    pub current_direction_deg: f64,
    /// Seed of the sea's phases and directions.
    pub sea_seed: u64,
    /// The goals (x, y) in m: the waypoints in order, or the station as the first.
    pub waypoints: [[f64; 2]; MAX_WAYPOINTS],
    /// Goals in use.
    pub waypoint_count: u32,
    /// Index of the active goal (= `waypoint_count` once the last is reached).
    pub active: u32,
    /// The model factors of this episode.
    pub perturbation: Perturbation,
}

impl Default for Episode {
    fn default() -> Self {
        Episode {
            significant_height_m: 0.6,
            peak_period_s: 3.0,
            direction_deg: 0.0,
            spreading_s: 10.0,
            current_speed_m_s: 0.0,
            current_direction_deg: 0.0,
            sea_seed: 0,
            waypoints: [[0.0; 2]; MAX_WAYPOINTS],
            waypoint_count: 0,
            active: 0,
            perturbation: Perturbation::NONE,
        }
    }
}

impl Episode {
    /// Number of f64 values of [`Episode::to_array`].
    pub const LEN: usize = 9 + 2 * MAX_WAYPOINTS + 6;

    /// Every value as f64 (the seed and counts exactly: they are below 2⁵³ or split), for
    /// saving: [H_s, T_p, direction, s, current speed, current direction, seed high 32 bits,
    /// seed low 32 bits, count·2¹⁶ + active, waypoints (x, y)…, perturbation…].
    pub fn to_array(&self) -> [f64; Episode::LEN] {
        let mut a = [0.0; Episode::LEN];
        a[0] = self.significant_height_m;
        a[1] = self.peak_period_s;
        a[2] = self.direction_deg;
        a[3] = self.spreading_s;
        a[4] = self.current_speed_m_s;
        a[5] = self.current_direction_deg;
        a[6] = (self.sea_seed >> 32) as f64;
        a[7] = (self.sea_seed & 0xffff_ffff) as f64;
        a[8] = f64::from(self.waypoint_count) * 65536.0 + f64::from(self.active);
        for (k, w) in self.waypoints.iter().enumerate() {
            a[9 + 2 * k] = w[0];
            a[10 + 2 * k] = w[1];
        }
        a[9 + 2 * MAX_WAYPOINTS..].copy_from_slice(&self.perturbation.to_array());
        a
    }

    /// The episode from [`Episode::to_array`], or a message naming the bad entry.
    pub fn from_array(a: &[f64]) -> Result<Self, String> {
        if a.len() != Episode::LEN {
            return Err(format!(
                "`state.episode` must have {} values, got {}",
                Episode::LEN,
                a.len()
            ));
        }
        if let Some(i) = a.iter().position(|v| !v.is_finite()) {
            return Err(format!("`state.episode[{i}]` must be finite, got {}", a[i]));
        }
        let whole = |i: usize, max: f64| {
            if a[i] >= 0.0 && a[i] <= max && a[i].fract() == 0.0 {
                Ok(a[i] as u64)
            } else {
                Err(format!(
                    "`state.episode[{i}]` must be a whole number in [0, {max}], got {}",
                    a[i]
                ))
            }
        };
        let seed = (whole(6, 4294967295.0)? << 32) | whole(7, 4294967295.0)?;
        let counts = whole(8, 65536.0 * MAX_WAYPOINTS as f64 + MAX_WAYPOINTS as f64)?;
        let (count, active) = ((counts >> 16) as u32, (counts & 0xffff) as u32);
        if count as usize > MAX_WAYPOINTS || active > count {
            return Err(format!(
                "`state.episode[8]` holds {count} goals with {active} active: at most \
                 {MAX_WAYPOINTS} goals, active ≤ count"
            ));
        }
        let mut waypoints = [[0.0; 2]; MAX_WAYPOINTS];
        for (k, w) in waypoints.iter_mut().enumerate() {
            *w = [a[9 + 2 * k], a[10 + 2 * k]];
        }
        let mut p = [0.0; 6];
        p.copy_from_slice(&a[9 + 2 * MAX_WAYPOINTS..]);
        Ok(Episode {
            significant_height_m: a[0],
            peak_period_s: a[1],
            direction_deg: a[2],
            spreading_s: a[3],
            current_speed_m_s: a[4],
            current_direction_deg: a[5],
            sea_seed: seed,
            waypoints,
            waypoint_count: count,
            active,
            perturbation: Perturbation::from_array(p),
        })
    }

    /// The active goal, if any is left.
    pub fn goal(&self) -> Option<[f64; 2]> {
        (self.active < self.waypoint_count).then(|| self.waypoints[self.active as usize])
    }

    /// The goal the glider is measured against: the active one, or after the last waypoint
    /// the last (None without goals).
    pub fn target(&self) -> Option<[f64; 2]> {
        let last = self.waypoint_count.min(self.active + 1).checked_sub(1)?;
        Some(self.waypoints[last as usize])
    }
}

/// The sea of one episode.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SeaState {
    /// A (m).
    pub amplitude: f64,
    /// ω_w (rad/s).
    pub frequency: f64,
    /// φ₀ (rad).
    pub phase: f64,
}

/// Values that fix the sea for the next episode instead of drawing them.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ResetOptions {
    /// A (m), within [0, 1] (v0 tasks).
    pub amplitude: Option<f64>,
    /// ω_w (rad/s), within [0.5, 4] (v0 tasks).
    pub frequency: Option<f64>,
    /// φ₀ (rad), any finite value (v0 tasks).
    pub phase: Option<f64>,
    /// H_s (m) (irregular-sea tasks).
    pub significant_height_m: Option<f64>,
    /// T_p (s).
    pub peak_period_s: Option<f64>,
    /// Mean direction the waves travel toward (deg).
    pub direction_deg: Option<f64>,
    /// s of the cos-2s spreading.
    pub spreading_s: Option<f64>,
    /// Current speed (m/s).
    pub current_speed_m_s: Option<f64>,
    /// Direction the current flows toward (deg).
    pub current_direction_deg: Option<f64>,
}

/// A reset option's name and accepted range.
type OptionRange = (&'static str, [f64; 2]);

/// The v0 tasks' reset options with their ranges, in order.
const V0_OPTIONS: [OptionRange; 3] = [
    ("amplitude", AMPLITUDE_VALID_M),
    ("frequency", FREQUENCY_VALID_RAD_S),
    ("phase", [-1e6, 1e6]),
];

/// The irregular-sea tasks' reset options with their ranges, in order.
const SEA_OPTIONS: [OptionRange; 6] = [
    ("significant_height_m", [0.0, 3.0]),
    ("peak_period_s", [1.5, 15.0]),
    ("direction_deg", [-360.0, 360.0]),
    ("spreading_s", [1.0, 1000.0]),
    ("current_speed_m_s", [0.0, 1.5]),
    ("current_direction_deg", [-360.0, 360.0]),
];

impl ResetOptions {
    /// The v0 options, in [`V0_OPTIONS`] order.
    fn v0_values(&self) -> [Option<f64>; 3] {
        [self.amplitude, self.frequency, self.phase]
    }

    /// The irregular-sea options, in [`SEA_OPTIONS`] order.
    fn sea_values(&self) -> [Option<f64>; 6] {
        [
            self.significant_height_m,
            self.peak_period_s,
            self.direction_deg,
            self.spreading_s,
            self.current_speed_m_s,
            self.current_direction_deg,
        ]
    }
}

/// The options a task takes (`own`, checked against their ranges) from all it was given:
/// one of the other group's (`other`) is refused, `why` saying so.
fn checked_options<const N: usize, const M: usize>(
    own: ([Option<f64>; N], &[OptionRange; N]),
    other: ([Option<f64>; M], &[OptionRange; M]),
    why: &str,
) -> Result<[Option<f64>; N], EnvError> {
    if let Some((value, (name, _))) = other.0.iter().zip(other.1).find(|(v, _)| v.is_some()) {
        return Err(EnvError::ResetOption {
            name,
            value: value.unwrap_or(f64::NAN),
            range: why.into(),
        });
    }
    let mut values = own.0;
    for (value, (name, range)) in values.iter_mut().zip(own.1) {
        *value = value.map(|v| check_option(name, v, *range)).transpose()?;
    }
    Ok(values)
}

/// The reset options of a task, in order (the keys of `reset(options=...)`).
pub fn reset_option_names(task: TaskId) -> Vec<&'static str> {
    match task {
        TaskId::UpwaveV0 => V0_OPTIONS.iter().map(|o| o.0).collect(),
        _ => SEA_OPTIONS.iter().map(|o| o.0).collect(),
    }
}

/// The start noise, drawn in this order: height (m), yaw (rad), the two joint angles (rad).
fn start_noise(rng: &mut Stream, c: &EnvConfig) -> (f64, f64, [f64; 2]) {
    let dz = rng.uniform(-1.0, 1.0) * c.start_noise_z_m;
    let dyaw = rng.uniform(-1.0, 1.0) * c.start_noise_yaw_deg.to_radians();
    let joint_noise = c.start_noise_joint_deg.to_radians();
    let q1 = rng.uniform(-1.0, 1.0) * joint_noise;
    let q2 = rng.uniform(-1.0, 1.0) * joint_noise;
    (dz, dyaw, [q1, q2])
}

/// What one env step produced (besides the observation).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct StepInfo {
    /// The reward.
    pub reward: f64,
    /// Displacement against the wave direction during the step (m).
    pub progress_m: f64,
    /// Propeller electrical energy during the step (J).
    pub energy_j: f64,
    /// The reward terms, in the order of the task's `reward_terms` (unused entries 0); they
    /// sum to the reward.
    pub terms: [f64; 3],
    /// Distance to the active goal after the step (m; 0 without a goal).
    pub distance_m: f64,
    /// Index of the active waypoint after the step.
    pub waypoint: u32,
    /// The episode ended in a terminal state.
    pub terminated: bool,
    /// The episode hit its length limit.
    pub truncated: bool,
    /// Why it terminated.
    pub termination: Termination,
    /// Env steps since the reset.
    pub elapsed_steps: u32,
}

/// A saved environment: restore it with [`Env::set_state`] for a bitwise-identical future.
#[derive(Debug, Clone, PartialEq)]
pub struct EnvState {
    /// The simulator's state.
    pub sim: State,
    /// The simulator's command.
    pub command: Command,
    /// The random stream's position.
    pub rng: StreamPosition,
    /// The episode's sea (v0 tasks).
    pub sea: SeaState,
    /// The episode (irregular-sea tasks).
    pub episode: Episode,
    /// The sensor-noise stream's position before the latest observation's draws.
    pub noise: StreamPosition,
    /// Env steps since the reset.
    pub elapsed_steps: u32,
    /// Whether the env is between a reset and the end of its episode.
    pub ready: bool,
}

/// One environment.
#[derive(Debug, Clone)]
pub struct Env {
    config: Arc<EnvConfig>,
    sim: Simulator,
    rng: Stream,
    sea: SeaState,
    episode: Episode,
    noise: Stream,
    /// The noise stream's position before the latest observation's draws.
    noise_mark: StreamPosition,
    /// The sensed observation's layout (empty on the v0 tasks, whose layout is fixed).
    layout: Vec<SensedEntry>,
    autopilot: HeadingHold,
    elapsed_steps: u32,
    ready: bool,
    substeps: usize,
}

/// What a step keeps between its command and its physics ([`Env::begin_step`]).
#[derive(Debug, Clone)]
pub(crate) struct Pending {
    /// The simulator's state before the physics.
    before: State,
    /// The distance to the goal before the physics (the irregular-sea tasks).
    distance_before: f64,
    /// Whether the simulator accepted the command; the physics runs only if it did.
    pub(crate) commanded: Result<(), SimError>,
}

fn check_option(name: &'static str, value: f64, range: [f64; 2]) -> Result<f64, EnvError> {
    if value.is_finite() && value >= range[0] && value <= range[1] {
        Ok(value)
    } else {
        Err(EnvError::ResetOption {
            name,
            value,
            range: format!("[{}, {}]", range[0], range[1]),
        })
    }
}

impl Env {
    /// A new environment (seeded with 0 until the first seeded reset).
    pub fn new(config: Arc<EnvConfig>) -> Result<Self, EnvError> {
        config.validate()?;
        // The simulator checks the physics step against the vehicle's stiffest mode; here the
        // step is the task's `physics_dt`.
        let sim =
            Simulator::new(config.vehicle.clone(), config.physics_dt).map_err(|e| match e {
                ConfigError::OutOfRange {
                    field,
                    value,
                    range,
                } if field == "dt" => ConfigError::OutOfRange {
                    field: "physics_dt".into(),
                    value,
                    range,
                },
                other => other,
            })?;
        let mut sim = sim;
        if config.task != TaskId::UpwaveV0 {
            // Every draw of the randomisation must give a stable model: its extremes are
            // checked here (each factor's effect on the stiffest mode is monotonic).
            for high in [false, true] {
                sim.perturb(&config.perturbation_extreme(high))
                    .map_err(|e| ConfigError::Parse {
                        message: format!(
                            "field `randomize`: the {} end of the ranges gives an unstable \
                             model: {e}",
                            if high { "high" } else { "low" }
                        ),
                    })?;
            }
            sim.perturb(&Perturbation::NONE)?;
        }
        let layout = if config.task == TaskId::UpwaveV0 {
            Vec::new()
        } else {
            sensed::layout(&config)
        };
        Ok(Env {
            substeps: config.substeps(),
            autopilot: HeadingHold {
                kp: config.autopilot_kp,
                kd: config.autopilot_kd,
            },
            sim,
            config,
            rng: Stream::new(0),
            sea: SeaState::default(),
            episode: Episode::default(),
            noise: Stream::new(0),
            noise_mark: StreamPosition::default(),
            layout,
            elapsed_steps: 0,
            ready: false,
        })
    }

    /// Length of the observation.
    pub fn obs_dim(&self) -> usize {
        if self.config.task == TaskId::UpwaveV0 {
            OBS_DIM
        } else {
            self.layout.len()
        }
    }

    /// The sensed layout (empty on the v0 tasks: see [`observation::LAYOUT`]).
    pub fn sensed_layout(&self) -> &[SensedEntry] {
        &self.layout
    }

    /// The observation's entries in order (name, unit, bounds as clipped) with each one's
    /// noise σ at `sensor_noise = 1` (0 on the v0 tasks, which have none).
    pub fn observation_entries(&self) -> Vec<(Entry, f64)> {
        if self.config.task == TaskId::UpwaveV0 {
            let (_, high) = observation::bounds(self.config.vehicle.propeller.max_thrust_n);
            observation::LAYOUT
                .iter()
                .zip(high)
                .map(|(e, hi)| {
                    let entry = Entry {
                        high: f64::from(hi),
                        ..*e
                    };
                    (entry, 0.0)
                })
                .collect()
        } else {
            self.layout.iter().map(|e| (e.entry, e.noise)).collect()
        }
    }

    /// (low, high) observation bounds.
    pub fn bounds(&self) -> (Vec<f32>, Vec<f32>) {
        self.observation_entries()
            .iter()
            .map(|(e, _)| (e.low as f32, e.high as f32))
            .unzip()
    }

    /// The names of the observation entries, in order.
    pub fn observation_names(&self) -> Vec<&'static str> {
        self.observation_entries()
            .iter()
            .map(|(e, _)| e.name)
            .collect()
    }

    /// The current episode (irregular-sea tasks).
    pub fn episode(&self) -> &Episode {
        &self.episode
    }

    /// Reseeds the RNG; the next unseeded reset draws from the new stream.
    pub fn seed(&mut self, seed: u64) {
        self.rng = Stream::new(seed);
    }

    /// The task configuration.
    pub fn config(&self) -> &EnvConfig {
        &self.config
    }

    /// The simulator.
    pub fn simulator(&self) -> &Simulator {
        &self.sim
    }

    /// The current episode's sea.
    pub fn sea(&self) -> SeaState {
        self.sea
    }

    /// Env steps since the last reset.
    pub fn elapsed_steps(&self) -> u32 {
        self.elapsed_steps
    }

    /// Whether the env can be stepped (reset and not yet at the end of its episode).
    pub fn is_ready(&self) -> bool {
        self.ready
    }

    /// Starts an episode: reseeds if `seed` is given, draws (or takes from `options`) the sea
    /// and the start noise, and writes the first observation into `obs`.
    ///
    /// The draws, always in this order from the env's RNG: A, ω_w, φ₀, start z, start yaw,
    /// joint 1, joint 2.
    pub fn reset(
        &mut self,
        seed: Option<u64>,
        options: &ResetOptions,
        obs: &mut [f32],
    ) -> Result<(), EnvError> {
        if self.config.task != TaskId::UpwaveV0 {
            return self.reset_sensed(seed, options, obs);
        }
        let [amplitude, frequency, phase] = checked_options(
            (options.v0_values(), &V0_OPTIONS),
            (options.sea_values(), &SEA_OPTIONS),
            "none: a v0 task's options are amplitude, frequency and phase",
        )?;
        if let Some(s) = seed {
            self.seed(s);
        }
        let c = &self.config;
        let rng = &mut self.rng;
        let drawn_a = rng.uniform(c.amplitude_range_m[0], c.amplitude_range_m[1]);
        let drawn_w = rng.uniform(c.frequency_range_rad_s[0], c.frequency_range_rad_s[1]);
        let drawn_phase = rng.uniform(0.0, TAU);
        let (dz, dyaw, [q1, q2]) = start_noise(rng, c);
        self.sea = SeaState {
            amplitude: amplitude.unwrap_or(drawn_a),
            frequency: frequency.unwrap_or(drawn_w),
            phase: phase.unwrap_or(drawn_phase),
        };
        self.sim
            .set_sea(regular_sea(c, &self.sea), c.vehicle.current)?;
        let limit = self.sim.model().joint.limit;
        let start = State::at_rest(
            Vector3::new(0.0, 0.0, 0.05 + dz),
            [0.0, 0.0, PI + dyaw],
            [q1, q2],
            limit,
        );
        self.sim
            .reset(start)
            .map_err(|e| EnvError::InvalidState(e.to_string()))?;
        self.elapsed_steps = 0;
        self.ready = true;
        observation::write(&self.sim, obs);
        Ok(())
    }

    /// The reset of an irregular-sea task. The draws, always in this order from the env's
    /// stream: H_s, T_p, mean wave direction, ln s, current speed, current direction, the
    /// sea's seed, start z, start yaw, joint 1, joint 2; then the goals (waypoints: three
    /// draws shuffling the four quadrants, then per leg a bearing jitter and a length), one
    /// draw per randomised factor (in [`Perturbation::NAMES`] order) and the noise stream's
    /// seed. Options replace draws, never skip them.
    fn reset_sensed(
        &mut self,
        seed: Option<u64>,
        options: &ResetOptions,
        obs: &mut [f32],
    ) -> Result<(), EnvError> {
        let [
            hs,
            tp,
            direction,
            spreading,
            current_speed,
            current_direction,
        ] = checked_options(
            (options.sea_values(), &SEA_OPTIONS),
            (options.v0_values(), &V0_OPTIONS),
            "none: only the v0 tasks take it (this task's sea is irregular)",
        )?;
        let config = Arc::clone(&self.config);
        let c = &*config;
        let g = c.vehicle.sea.gravity_m_s2;
        if let Some(s) = seed {
            self.seed(s);
        }
        let rng = &mut self.rng;
        let [h0, h1] = c.significant_height_range_m;
        let [t0, t1] = c.peak_period_range_s;
        let [d0, d1] = c.direction_range_deg;
        let [s0, s1] = c.spreading_s_range;
        let [c0, c1] = c.current_speed_range_m_s;
        let drawn_hs = rng.uniform(h0, h1);
        let drawn_tp = rng.uniform(t0, t1);
        let drawn_dir = rng.uniform(d0, d1);
        let drawn_s = rng.uniform(s0.ln(), s1.ln()).exp();
        let drawn_cs = rng.uniform(c0, c1);
        let drawn_cd = rng.uniform(0.0, 360.0);
        // The sea takes seeds below 2⁶³.
        let sea_seed = rng.next_u64() >> 1;
        let (dz, dyaw, [q1, q2]) = start_noise(rng, c);
        let mut e = Episode {
            significant_height_m: hs.unwrap_or(drawn_hs),
            peak_period_s: tp.unwrap_or(drawn_tp),
            direction_deg: direction.unwrap_or(drawn_dir),
            spreading_s: spreading.unwrap_or(drawn_s),
            current_speed_m_s: current_speed.unwrap_or(drawn_cs),
            current_direction_deg: current_direction.unwrap_or(drawn_cd),
            sea_seed,
            ..Episode::default()
        };
        let steepness = 2.0 * PI * e.significant_height_m / (g * e.peak_period_s.powi(2));
        if steepness > 1.0 / 7.0 {
            return Err(EnvError::ResetOption {
                name: "significant_height_m",
                value: e.significant_height_m,
                range: format!(
                    "[0, {:.3}] with T_p = {} s (steepness 2π H_s / (g T_p²) ≤ 1/7)",
                    g * e.peak_period_s.powi(2) / (7.0 * TAU),
                    e.peak_period_s
                ),
            });
        }
        // The upwave direction: where the mean waves come from.
        let upwave = e.direction_deg.to_radians() + PI;
        match c.task {
            TaskId::WaypointV0 => {
                let mut quadrants = [0.0, 0.5 * PI, PI, 1.5 * PI];
                for k in (1..4).rev() {
                    let j = ((rng.uniform(0.0, 1.0) * (k + 1) as f64) as usize).min(k);
                    quadrants.swap(k, j);
                }
                let mut at = [0.0f64, 0.0];
                let [l0, l1] = c.leg_length_range_m;
                for k in 0..c.waypoint_count {
                    let jitter = rng.uniform(-1.0, 1.0) * 15f64.to_radians();
                    let length = rng.uniform(l0, l1);
                    let bearing = upwave + quadrants[k % 4] + jitter;
                    at = [
                        at[0] + length * bearing.cos(),
                        at[1] + length * bearing.sin(),
                    ];
                    e.waypoints[k] = at;
                }
                e.waypoint_count = c.waypoint_count as u32;
            }
            TaskId::StationV0 => {
                e.waypoint_count = 1;
            }
            _ => {}
        }
        let mut factors = Perturbation::NONE.to_array();
        for (k, name) in Perturbation::NAMES.iter().enumerate() {
            if let Some([lo, hi]) = c.randomize.get(*name) {
                factors[k] = rng.uniform(*lo, *hi);
            }
        }
        e.perturbation = Perturbation::from_array(factors);
        let noise_seed = rng.next_u64();
        let heading = match c.task {
            TaskId::WaypointV0 => e.waypoints[0][1].atan2(e.waypoints[0][0]),
            TaskId::StationV0 => upwave,
            _ => PI,
        };
        self.sim.set_sea(sensed_sea(c, &e), sensed_current(&e))?;
        self.sim.perturb(&e.perturbation)?;
        let limit = self.sim.model().joint.limit;
        let start = State::at_rest(
            Vector3::new(0.0, 0.0, 0.05 + dz),
            [0.0, 0.0, heading + dyaw],
            [q1, q2],
            limit,
        );
        self.sim
            .reset(start)
            .map_err(|e| EnvError::InvalidState(e.to_string()))?;
        self.episode = e;
        self.noise = Stream::new(noise_seed);
        self.elapsed_steps = 0;
        self.ready = true;
        self.observe_sensed(obs);
        Ok(())
    }

    fn context(&self) -> Context {
        let e = &self.episode;
        Context {
            goal: e.target(),
            waypoints_left: f64::from(e.waypoint_count - e.active),
            significant_height: e.significant_height_m,
            peak_period: e.peak_period_s,
            wave_direction: e.direction_deg.to_radians(),
        }
    }

    fn observe_sensed(&mut self, obs: &mut [f32]) {
        self.noise_mark = self.noise.position();
        let context = self.context();
        sensed::write(
            &self.layout,
            &self.sim,
            &context,
            self.config.sensor_noise,
            &mut self.noise,
            obs,
        );
    }

    /// Distance from the hull to the active goal (m), 0 without one.
    fn goal_distance(&self) -> f64 {
        let p = self.sim.state().position;
        self.episode
            .target()
            .map_or(0.0, |g| (g[0] - p.x).hypot(g[1] - p.y))
    }

    /// The start of an irregular-sea task's step (action validated): the command, from the
    /// action and the autopilot, set on the simulator.
    fn begin_sensed(&mut self, action: &[f32]) -> Pending {
        let c = &self.config;
        let model = self.sim.model();
        let mut command = action::to_command(model, action, c.propeller);
        let steer = action.get(2 + usize::from(c.propeller)).copied();
        let state = self.sim.state();
        let yaw = state.rpy()[2];
        let max_rudder = model.rudder.max_deflection;
        command.rudder = match c.rudder {
            RudderMode::Action => f64::from(steer.unwrap_or(0.0)).clamp(-1.0, 1.0) * max_rudder,
            RudderMode::Autopilot => {
                let target = match self.episode.target() {
                    Some(g) => {
                        let bearing = (g[1] - state.position.y).atan2(g[0] - state.position.x);
                        bearing + f64::from(steer.unwrap_or(0.0)).clamp(-1.0, 1.0) * PI
                    }
                    // Transit: the course, against the mean waves of the task's frame (−x).
                    _ => PI,
                };
                self.autopilot
                    .rudder(yaw, state.twist[5], target, max_rudder)
            }
            RudderMode::None => 0.0,
        };
        let before = *self.sim.state();
        let distance_before = self.goal_distance();
        let commanded = self.sim.set_command(command);
        Pending {
            before,
            distance_before,
            commanded,
        }
    }

    /// The rest of an irregular-sea task's step, once the physics ran (`physics`: its result).
    fn finish_sensed(
        &mut self,
        pending: Pending,
        physics: Result<(), SimError>,
        obs: &mut [f32],
    ) -> StepInfo {
        let Pending {
            before,
            distance_before,
            ..
        } = pending;
        let mut termination = match physics {
            Ok(()) => Termination::None,
            Err(_) => Termination::Diverged,
        };
        if termination == Termination::None {
            termination = episode::check(&self.config, &self.sim);
        }
        let after = *self.sim.state();
        let energy_j = (after.propeller_energy - before.propeller_energy)
            + (after.rudder_energy - before.rudder_energy);
        let c = &self.config;
        let energy_term = -(c.energy_weight * energy_j);
        let distance_after = self.goal_distance();
        let mut distance_m = distance_after;
        let (progress_m, terms) = match c.task {
            TaskId::WaypointV0 => {
                let progress = distance_before - distance_after;
                let mut bonus = 0.0;
                if distance_after <= c.arrival_radius_m && self.episode.goal().is_some() {
                    bonus = c.arrival_bonus;
                    self.episode.active += 1;
                    distance_m = self.goal_distance();
                    if self.episode.goal().is_none() && termination == Termination::None {
                        termination = Termination::Completed;
                    }
                }
                (progress, [progress, energy_term, bonus])
            }
            TaskId::StationV0 => {
                let period = self.substeps as f64 * self.sim.dt();
                let distance_term = -(period * distance_after / c.station_radius_m);
                (
                    distance_before - distance_after,
                    [distance_term, energy_term, 0.0],
                )
            }
            _ => {
                // Made good along the course (−x, against the mean waves' frame).
                let progress = -(after.position.x - before.position.x);
                (progress, [progress, energy_term, 0.0])
            }
        };
        let n = c.task.reward_terms().len();
        let reward = terms[..n].iter().sum();
        self.elapsed_steps += 1;
        let terminated = termination != Termination::None;
        let truncated = !terminated && self.elapsed_steps >= self.config.max_episode_steps;
        self.ready = !(terminated || truncated);
        self.observe_sensed(obs);
        StepInfo {
            reward,
            progress_m,
            energy_j,
            terms,
            distance_m,
            waypoint: self.episode.active,
            terminated,
            truncated,
            termination,
            elapsed_steps: self.elapsed_steps,
        }
    }

    /// Applies `action` for one control period and writes the next observation into `obs`.
    pub fn step(&mut self, action: &[f32], obs: &mut [f32]) -> Result<StepInfo, EnvError> {
        if !self.ready {
            return Err(EnvError::NotReset);
        }
        action::validate(action, self.config.action_dim(), 0)?;
        Ok(self.step_validated(action, obs))
    }

    /// [`Env::step`] for an action already validated (length and finiteness).
    #[inline]
    pub(crate) fn step_validated(&mut self, action: &[f32], obs: &mut [f32]) -> StepInfo {
        let pending = self.begin_step(action);
        let physics = pending
            .commanded
            .clone()
            .and_then(|()| self.sim.step(self.substeps));
        self.finish_step(pending, physics, obs)
    }

    /// The first part of a step (action validated): the command set on the simulator. The
    /// physics ([`Simulator::step`] of [`Env::substeps`], only when the command was accepted)
    /// and [`Env::finish_step`] follow; a batch runs the physics of several envs in one pack.
    #[inline]
    pub(crate) fn begin_step(&mut self, action: &[f32]) -> Pending {
        if self.config.task != TaskId::UpwaveV0 {
            return self.begin_sensed(action);
        }
        let command = action::to_command(self.sim.model(), action, self.config.propeller);
        let before = *self.sim.state();
        let commanded = self.sim.set_command(command);
        Pending {
            before,
            distance_before: 0.0,
            commanded,
        }
    }

    /// The last part of a step: termination, reward and the next observation, from the
    /// physics' result.
    #[inline]
    pub(crate) fn finish_step(
        &mut self,
        pending: Pending,
        physics: Result<(), SimError>,
        obs: &mut [f32],
    ) -> StepInfo {
        if self.config.task != TaskId::UpwaveV0 {
            return self.finish_sensed(pending, physics, obs);
        }
        let before = pending.before;
        let mut termination = match physics {
            Ok(()) => Termination::None,
            // The env never installs an interrupt check, so the only step error is a
            // divergence.
            Err(_) => Termination::Diverged,
        };
        if termination == Termination::None {
            termination = episode::check(&self.config, &self.sim);
        }
        // After a divergence the simulator holds the last physical state, so the step's
        // terms are those of the physics steps that completed: bounded by
        // [`Env::step_bounds`], never the blow-up's.
        let after = self.sim.state();
        let progress_m = -(after.position.x - before.position.x);
        let energy_j = after.propeller_energy - before.propeller_energy;
        self.elapsed_steps += 1;
        let terminated = termination != Termination::None;
        let truncated = !terminated && self.elapsed_steps >= self.config.max_episode_steps;
        self.ready = !(terminated || truncated);
        observation::write(&self.sim, obs);
        StepInfo {
            reward: episode::reward(&self.config, progress_m, energy_j),
            progress_m,
            energy_j,
            terms: [progress_m, -(self.config.energy_weight * energy_j), 0.0],
            distance_m: 0.0,
            waypoint: 0,
            terminated,
            truncated,
            termination,
            elapsed_steps: self.elapsed_steps,
        }
    }

    /// Physics steps per env step.
    #[inline]
    pub(crate) fn substeps(&self) -> usize {
        self.substeps
    }

    /// The simulator, for a batch's pack step between [`Env::begin_step`] and
    /// [`Env::finish_step`].
    #[inline]
    pub(crate) fn simulator_mut(&mut self) -> &mut Simulator {
        &mut self.sim
    }

    /// (|progress| bound in m, energy bound in J) of one env step: what the vehicle can do
    /// in one control period inside the physical envelope (every accepted physics step moves
    /// the hull at most `MAX_STEP_FACTOR` × the envelope speed × dt and uses at most
    /// `MAX_STEP_FACTOR` × the propeller's power bound × dt).
    pub fn step_bounds(&self) -> (f64, f64) {
        use waveglider_sim::sim::MAX_STEP_FACTOR;
        use waveglider_sim::state::envelope::MAX_SPEED_M_S;
        let period = self.substeps as f64 * self.sim.dt();
        (
            MAX_STEP_FACTOR * MAX_SPEED_M_S * period,
            MAX_STEP_FACTOR * self.sim.max_propeller_power() * period,
        )
    }

    /// The observation of the current state (with sensor noise, a fresh draw).
    /// The latest observation again, bitwise (its noise is replayed, not drawn anew).
    pub fn observe(&mut self, obs: &mut [f32]) {
        if self.config.task == TaskId::UpwaveV0 {
            observation::write(&self.sim, obs);
        } else {
            self.noise = Stream::at(self.noise_mark);
            self.observe_sensed(obs);
        }
    }

    /// Puts the noise stream where it was after the latest observation (from the mark).
    fn resync_noise(&mut self, mark: StreamPosition) {
        self.noise = Stream::at(mark);
        if self.config.task != TaskId::UpwaveV0 {
            let mut scratch = [0.0f32; sensed::MAX_SENSED];
            let n = self.layout.len();
            self.observe_sensed(&mut scratch[..n]);
        }
    }

    /// A fresh observation buffer.
    pub fn observation_buffer() -> [f32; OBS_DIM] {
        [0.0; OBS_DIM]
    }

    /// Everything needed to continue bitwise identically.
    pub fn state(&self) -> EnvState {
        EnvState {
            sim: *self.sim.state(),
            command: self.sim.command(),
            rng: self.rng.position(),
            sea: self.sea,
            episode: self.episode,
            noise: self.noise_mark,
            elapsed_steps: self.elapsed_steps,
            ready: self.ready,
        }
    }

    /// Puts back a state this env had (taken with [`Env::state`]), without the checks of
    /// [`Env::set_state`]: it was valid when taken.
    pub(crate) fn restore(&mut self, state: &EnvState) {
        // Not `set_state`: a fresh env's placeholder sea (all zeros) is no episode's sea, but
        // it is a valid simulator sea, and it must come back too.
        let sea = self.apply_sea(&state.sea, &state.episode);
        let sim = self
            .sim
            .set_state(state.sim)
            .and_then(|()| self.sim.set_command(state.command));
        self.rng = Stream::at(state.rng);
        self.sea = state.sea;
        self.episode = state.episode;
        self.resync_noise(state.noise);
        self.elapsed_steps = state.elapsed_steps;
        // Unreachable failures for a state this env had; the env then asks for a reset.
        self.ready = state.ready && sea.is_ok() && sim.is_ok();
    }

    /// Restores a saved state.
    pub fn set_state(&mut self, state: &EnvState) -> Result<(), EnvError> {
        // Checked before anything changes: a bad state leaves the env as it was.
        self.sim
            .check_state(&state.sim)
            .map_err(|e| EnvError::InvalidState(e.to_string()))?;
        let max = self.sim.model().joint.limit_max;
        let t_max = self.sim.model().propeller.max_thrust;
        for (name, value, hi) in [
            ("command_limits[0]", state.command.limits[0], max),
            ("command_limits[1]", state.command.limits[1], max),
            ("command_thrust", state.command.thrust, t_max),
        ] {
            if !(value.is_finite() && (0.0..=hi).contains(&value)) {
                return Err(EnvError::InvalidState(format!(
                    "`state.{name}` must be in [0, {hi}], got {value}"
                )));
            }
        }
        let max_rudder = self.sim.model().rudder.max_deflection;
        if !(state.command.rudder.is_finite() && state.command.rudder.abs() <= max_rudder) {
            return Err(EnvError::InvalidState(format!(
                "`state.command_rudder` must be in [-{max_rudder}, {max_rudder}], got {}",
                state.command.rudder
            )));
        }
        if self.config.task == TaskId::UpwaveV0 {
            let sea = &state.sea;
            for (name, value, [lo, hi]) in [
                ("sea[0] (amplitude, m)", sea.amplitude, AMPLITUDE_VALID_M),
                (
                    "sea[1] (frequency, rad/s)",
                    sea.frequency,
                    FREQUENCY_VALID_RAD_S,
                ),
                ("sea[2] (phase, rad)", sea.phase, [-1e6, 1e6]),
            ] {
                if !(value.is_finite() && (lo..=hi).contains(&value)) {
                    return Err(EnvError::InvalidState(format!(
                        "`state.{name}` must be in [{lo}, {hi}], got {value}"
                    )));
                }
            }
        }
        // The sea (and model factors) first: an invalid one is refused before the rest
        // changes; then put back what was there if the state itself is refused.
        let (old_sea, old_episode) = (self.sea, self.episode);
        self.apply_sea(&state.sea, &state.episode)
            .map_err(|e| EnvError::InvalidState(format!("`state.episode`: {e}")))?;
        if let Err(e) = self
            .sim
            .set_state(state.sim)
            .and_then(|()| self.sim.set_command(state.command))
        {
            let _ = self.apply_sea(&old_sea, &old_episode);
            return Err(EnvError::InvalidState(e.to_string()));
        }
        self.rng = Stream::at(state.rng);
        self.sea = state.sea;
        self.episode = state.episode;
        self.resync_noise(state.noise);
        self.elapsed_steps = state.elapsed_steps;
        self.ready = state.ready;
        Ok(())
    }
}

impl Env {
    /// Installs the sea of a v0 episode or of an irregular-sea episode (with its current and
    /// model factors).
    fn apply_sea(&mut self, sea: &SeaState, episode: &Episode) -> Result<(), ConfigError> {
        let c = &self.config;
        if c.task == TaskId::UpwaveV0 {
            self.sim.set_sea(regular_sea(c, sea), c.vehicle.current)
        } else {
            self.sim
                .set_sea(sensed_sea(c, episode), sensed_current(episode))?;
            self.sim.perturb(&episode.perturbation)
        }
    }
}

/// The irregular sea of an episode: JONSWAP with the episode's H_s, T_p, direction,
/// spreading and seed, the task's γ and component count, the vehicle's water.
fn sensed_sea(config: &EnvConfig, e: &Episode) -> SeaParams {
    SeaParams {
        kind: SeaKind::Jonswap,
        significant_height_m: e.significant_height_m,
        peak_period_s: e.peak_period_s,
        gamma: config.gamma,
        components: config.components,
        spreading_s: Spreading::CosTwoS(e.spreading_s),
        direction_deg: e.direction_deg,
        seed: e.sea_seed,
        ..config.vehicle.sea
    }
}

/// The current of an episode.
fn sensed_current(e: &Episode) -> CurrentParams {
    CurrentParams {
        speed_m_s: e.current_speed_m_s,
        direction_deg: e.current_direction_deg,
    }
}

/// The task's regular sea toward +x with the episode's amplitude, frequency and phase; the
/// water (density, gravity) from the vehicle's config.
fn regular_sea(config: &EnvConfig, sea: &SeaState) -> SeaParams {
    SeaParams {
        kind: SeaKind::Regular,
        amplitude_m: sea.amplitude,
        frequency_rad_s: sea.frequency,
        wavenumber_rad_m: config.wavenumber_rad_m,
        phase_rad: sea.phase,
        direction_deg: 0.0,
        ..config.vehicle.sea
    }
}
