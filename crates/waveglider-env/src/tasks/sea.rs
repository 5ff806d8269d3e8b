//! What the irregular-sea tasks (transit, waypoints, station) share: their arguments (the
//! sea's ranges, the rudder and autopilot, sensor noise, randomisation), the episode's sea
//! draw and its installation, the steered command, the sensed observation and the reset
//! info. A task in irregular seas implements [`SeaTask`] (its name, own arguments, goals and
//! reward); the [`Task`] implementation around it is this file's.

use std::f64::consts::{PI, TAU};
use std::sync::Arc;

use nalgebra::Vector3;
use waveglider_sim::model::Perturbation;
use waveglider_sim::params::{
    CurrentParams, MAX_COMPONENTS, MAX_STEEPNESS, SeaKind, SeaParams, Spreading,
};
use waveglider_sim::{Command, ConfigError, Simulator};

use crate::action::{self, ActionEntry};
use crate::body::{Body, ConfigOf};
use crate::config::{
    CURRENT_DIRECTION_VALID_DEG, CURRENT_SPEED_VALID_M_S, EnvConfig, PEAK_PERIOD_VALID_S,
    RudderMode, SIGNIFICANT_HEIGHT_VALID_M, SPREADING_VALID, VehicleConfig,
    WAVE_DIRECTION_VALID_DEG, check, check_interval, out_of_range,
};
use crate::core::{EnvCore, StepStart};
use crate::draw::Episode;
use crate::episode::Termination;
use crate::error::EnvError;
use crate::info::{InfoField, PRIVILEGED, PRIVILEGED_LEN, ResetValue};
use crate::observation::Entry;
use crate::rng::Stream;
use crate::sensed::{self, Context, SensedEntry};
use crate::tasks::{Metric, OptionRange, Outcome, StartNoise, Task};

/// A task in irregular seas: what differs between them. Every such type is a [`Task`]
/// through this file's shared parts.
pub trait SeaTask<B: Body = Simulator>: Send + Sync + 'static {
    /// The task's name (`spec["task"]`).
    fn name(&self) -> &'static str;

    /// Its arguments besides [`KEYS`] (and the common ones).
    fn own_arguments(&self) -> &'static [&'static str];

    /// Its defaults on top of the shared ones.
    fn defaults<V: VehicleConfig>(&self, base: EnvConfig<V>) -> EnvConfig<V>;

    /// Checks its own arguments (after [`validate`]).
    fn validate_own<V: VehicleConfig>(&self, config: &EnvConfig<V>) -> Result<(), ConfigError>;

    /// Whether it has a goal point (waypoints or a station).
    fn has_goal(&self) -> bool;

    /// Whether the observation counts the waypoints left.
    fn counts_waypoints(&self) -> bool {
        false
    }

    /// Names of the reward terms, in the order they are summed.
    fn reward_terms(&self) -> &'static [&'static str];

    /// The step info's entries.
    fn info(&self) -> &'static [InfoField];

    /// The main metric.
    fn metric(&self) -> Metric;

    /// Draws the goals of an episode whose sea [`draw_sea`] drew (into `episode`, from
    /// `core.rng`) and returns the start heading (rad, compass).
    fn draw_goals(&self, core: &mut EnvCore<B>, episode: &mut Episode) -> f64;

    /// The reward of a step (see [`Task::outcome`]).
    fn outcome(
        &self,
        core: &mut EnvCore<B>,
        start: &StepStart,
        termination: &mut Termination,
    ) -> Outcome;
}

impl<B: Body, T: SeaTask<B>> Task<B> for T {
    fn name(&self) -> &'static str {
        SeaTask::<B>::name(self)
    }

    fn arguments(&self) -> Vec<&'static str> {
        [&KEYS[..], self.own_arguments()].concat()
    }

    fn default_vehicle(&self) -> &'static str {
        "stabilised"
    }

    fn defaults(&self, base: ConfigOf<B>) -> ConfigOf<B> {
        SeaTask::<B>::defaults(self, base)
    }

    fn validate(&self, config: &ConfigOf<B>) -> Result<(), ConfigError> {
        validate(config)?;
        self.validate_own(config)
    }

    fn check_model(&self, config: &ConfigOf<B>, sim: &mut B) -> Result<(), ConfigError> {
        check_model(config, sim)
    }

    fn actions(&self, config: &ConfigOf<B>) -> Vec<ActionEntry> {
        let mut a = action::stops_and_thrust(config);
        a.extend(action::steering(config, self.has_goal()));
        a
    }

    fn sensed_layout(&self, config: &ConfigOf<B>) -> Vec<SensedEntry> {
        sensed::layout(config, self.has_goal(), self.counts_waypoints())
    }

    fn observation(&self, core: &EnvCore<B>) -> Vec<(Entry, f64)> {
        core.layout.iter().map(|e| (e.entry, e.noise)).collect()
    }

    fn reward_terms(&self) -> &'static [&'static str] {
        SeaTask::<B>::reward_terms(self)
    }

    fn info(&self) -> &'static [InfoField] {
        SeaTask::<B>::info(self)
    }

    fn reset_options(&self) -> &'static [OptionRange] {
        &OPTIONS
    }

    fn metric(&self) -> Metric {
        SeaTask::<B>::metric(self)
    }

    fn reset_info(&self, core: &EnvCore<B>) -> Vec<(&'static str, ResetValue)> {
        let mut info = reset_info(core, self.has_goal());
        let fields = Task::<B>::privileged_fields(self, &core.config);
        let values = privileged(core);
        info.extend(
            fields
                .iter()
                .zip(values)
                .map(|(f, v)| (f.name, ResetValue::Float(v))),
        );
        info
    }

    fn privileged_fields(&self, config: &ConfigOf<B>) -> &'static [InfoField] {
        if config.privileged_info {
            &PRIVILEGED
        } else {
            &[]
        }
    }

    #[inline]
    fn privileged(&self, core: &EnvCore<B>) -> [f64; PRIVILEGED_LEN] {
        privileged(core)
    }

    /// [`draw_sea`], the task's goals ([`SeaTask::draw_goals`]), then [`start`].
    fn reset(&self, core: &mut EnvCore<B>, options: &[Option<f64>]) -> Result<(), EnvError> {
        let (mut e, noise) = draw_sea(core, options)?;
        let heading = self.draw_goals(core, &mut e);
        start(core, e, noise, heading)
    }

    fn install(
        &self,
        config: &ConfigOf<B>,
        sim: &mut B,
        _sea: &crate::draw::SeaState,
        episode: &Episode,
    ) -> Result<(), ConfigError> {
        install(config, sim, episode)
    }

    #[inline]
    fn command(&self, core: &EnvCore<B>, action: &[f32]) -> Command {
        command(core, action)
    }

    #[inline]
    fn outcome(
        &self,
        core: &mut EnvCore<B>,
        start: &StepStart,
        termination: &mut Termination,
    ) -> Outcome {
        SeaTask::<B>::outcome(self, core, start, termination)
    }

    #[inline]
    fn observe(&self, core: &mut EnvCore<B>, obs: &mut [f32]) {
        observe(core, obs);
    }
}

/// What the simulator knows and a glider does not ([`crate::info::PRIVILEGED`]'s order).
pub fn privileged<B: Body>(core: &EnvCore<B>) -> [f64; PRIVILEGED_LEN] {
    let (position, time) = (core.sim.position(), core.sim.time());
    let sea = core.sim.sea();
    let [_, _, yaw] = core.sim.rpy();
    let (sin_yaw, cos_yaw) = yaw.sin_cos();
    let at_surface = Vector3::new(position.x, position.y, 0.0);
    let w = sea.sample(&at_surface, time);
    let at_hull = sea.sample(&position, time).velocity;
    let current = sea.current().velocity;
    let ahead = |v: &Vector3<f64>| v.x * cos_yaw + v.y * sin_yaw;
    let starboard = |v: &Vector3<f64>| -v.x * sin_yaw + v.y * cos_yaw;
    let e = &core.episode;
    let wave_from = e.direction_deg.to_radians() + PI - yaw;
    [
        -w.height,
        -w.velocity.z,
        ahead(&at_hull),
        starboard(&at_hull),
        ahead(&current),
        starboard(&current),
        e.significant_height_m,
        e.peak_period_s,
        wave_from.sin(),
        wave_from.cos(),
    ]
}

/// Arguments of every task in irregular seas.
pub const KEYS: [&str; 16] = [
    "rudder",
    "autopilot_kp",
    "autopilot_kd",
    "significant_height_range_m",
    "peak_period_range_s",
    "gamma",
    "components",
    "spreading_s_range",
    "direction_range_deg",
    "current_speed_range_m_s",
    "sensor_noise",
    "observe_sea_state",
    "motion_history",
    "wave_probe_m",
    "privileged_info",
    "randomize",
];

/// The reset options with their ranges, in order.
pub const OPTIONS: [OptionRange; 6] = [
    ("significant_height_m", SIGNIFICANT_HEIGHT_VALID_M),
    ("peak_period_s", PEAK_PERIOD_VALID_S),
    ("direction_deg", WAVE_DIRECTION_VALID_DEG),
    ("spreading_s", SPREADING_VALID),
    ("current_speed_m_s", CURRENT_SPEED_VALID_M_S),
    ("current_direction_deg", CURRENT_DIRECTION_VALID_DEG),
];

/// The largest H_s (m) of a sea with peak period `tp` (s) within the steepness limit.
fn max_height(g: f64, tp: f64) -> f64 {
    MAX_STEEPNESS * g * tp * tp / TAU
}

/// Checks the shared arguments.
pub fn validate<V: VehicleConfig>(c: &EnvConfig<V>) -> Result<(), ConfigError> {
    if c.rudder == RudderMode::None {
        return Err(ConfigError::OutOfRange {
            field: "rudder".into(),
            value: 0.0,
            range: "\"autopilot\" or \"action\" (\"none\" only on the v0 ids)".into(),
        });
    }
    if !c.vehicle.has_rudder() {
        return Err(ConfigError::Parse {
            message: "field `rudder`: this task steers with the rudder, but the vehicle \
                      has none (set `rudder.enabled = true` or use the `stabilised` preset)"
                .into(),
        });
    }
    check("autopilot_kp", c.autopilot_kp, 0.0, 1e3)?;
    check("autopilot_kd", c.autopilot_kd, 0.0, 1e3)?;
    check_interval(
        "significant_height_range_m",
        c.significant_height_range_m,
        SIGNIFICANT_HEIGHT_VALID_M,
    )?;
    check_interval(
        "peak_period_range_s",
        c.peak_period_range_s,
        PEAK_PERIOD_VALID_S,
    )?;
    // The steepest sea a draw can give: the largest H_s at the shortest T_p.
    let g = c.vehicle.water().gravity_m_s2;
    let tp = c.peak_period_range_s[0];
    let steepness = 2.0 * PI * c.significant_height_range_m[1] / (g * tp * tp);
    if steepness > MAX_STEEPNESS {
        return Err(out_of_range(
            "significant_height_range_m[1]",
            c.significant_height_range_m[1],
            format!(
                "at most {:.3} m with peak_period_range_s[0] = {tp} s (steepness \
                 2π H_s / (g T_p²) ≤ {MAX_STEEPNESS:.4})",
                max_height(g, tp)
            ),
        ));
    }
    check("gamma", c.gamma, 1.0, 10.0)?;
    check(
        "components",
        c.components as f64,
        1.0,
        MAX_COMPONENTS as f64,
    )?;
    check_interval("spreading_s_range", c.spreading_s_range, SPREADING_VALID)?;
    check_interval(
        "direction_range_deg",
        c.direction_range_deg,
        [-180.0, 180.0],
    )?;
    check_interval(
        "current_speed_range_m_s",
        c.current_speed_range_m_s,
        CURRENT_SPEED_VALID_M_S,
    )?;
    check("sensor_noise", c.sensor_noise, 0.0, 100.0)?;
    check(
        "motion_history",
        c.motion_history as f64,
        0.0,
        sensed::MAX_HISTORY as f64,
    )?;
    check("wave_probe_m", c.wave_probe_m, 0.0, sensed::MAX_PROBE_M)?;
    for (name, range) in &c.randomize {
        if !Perturbation::NAMES.contains(&name.as_str()) {
            return Err(ConfigError::Parse {
                message: format!(
                    "field `randomize`: unknown parameter `{name}`; expected some of {}",
                    Perturbation::NAMES.join(", ")
                ),
            });
        }
        check_interval(&format!("randomize.{name}"), *range, [0.1, 10.0])?;
    }
    Ok(())
}

/// Every draw of the randomisation must give a stable model: its extremes are checked (each
/// factor's effect on the stiffest mode is monotonic); the model is left unperturbed.
pub fn check_model<B: Body>(config: &ConfigOf<B>, sim: &mut B) -> Result<(), ConfigError> {
    for high in [false, true] {
        sim.perturb(&config.perturbation_extreme(high))
            .map_err(|e| ConfigError::Parse {
                message: format!(
                    "field `randomize`: the {} end of the ranges gives an unstable model: {e}",
                    if high { "high" } else { "low" }
                ),
            })?;
    }
    sim.perturb(&Perturbation::NONE)
}

/// The first part of an episode's draw, always in this order from the env's stream: H_s,
/// T_p, mean wave direction, ln s, current speed, current direction, the sea's seed, start z,
/// start yaw, joint 1, joint 2 (options replace draws, never skip them). Returns the episode
/// (no goals yet) and the start noise; the steepness of the sea is checked.
pub fn draw_sea<B: Body>(
    core: &mut EnvCore<B>,
    options: &[Option<f64>],
) -> Result<(Episode, StartNoise), EnvError> {
    let &[
        hs,
        tp,
        direction,
        spreading,
        current_speed,
        current_direction,
    ] = options
    else {
        unreachable!("one value per option")
    };
    let c = &*core.config;
    let g = c.vehicle.water().gravity_m_s2;
    let rng = &mut core.rng;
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
    let start = super::start_noise(rng, c);
    let e = Episode {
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
    if steepness > MAX_STEEPNESS {
        return Err(EnvError::ResetOption {
            name: "significant_height_m",
            value: e.significant_height_m,
            range: format!(
                "[0, {:.3}] with T_p = {} s (steepness 2π H_s / (g T_p²) ≤ {MAX_STEEPNESS:.4})",
                max_height(g, e.peak_period_s),
                e.peak_period_s
            ),
        });
    }
    Ok((e, start))
}

/// The direction the mean waves of `e` come from (rad, compass).
pub fn upwave(e: &Episode) -> f64 {
    e.direction_deg.to_radians() + PI
}

/// The rest of an episode's draw once the task drew its goals: one draw per randomised
/// factor (in [`Perturbation::NAMES`] order) and the noise stream's seed; then the sea, the
/// factors and the start (heading `heading` plus the start noise) are installed.
pub fn start<B: Body>(
    core: &mut EnvCore<B>,
    mut e: Episode,
    (dz, dyaw, [q1, q2]): StartNoise,
    heading: f64,
) -> Result<(), EnvError> {
    let config = Arc::clone(&core.config);
    let c = &*config;
    let rng = &mut core.rng;
    let mut factors = Perturbation::NONE.to_array();
    for (k, name) in Perturbation::NAMES.iter().enumerate() {
        if let Some([lo, hi]) = c.randomize.get(*name) {
            factors[k] = rng.uniform(*lo, *hi);
        }
    }
    e.perturbation = Perturbation::from_array(factors);
    let noise_seed = rng.next_u64();
    core.sim.set_sea(sea_of(c, &e), current_of(&e))?;
    core.sim.perturb(&e.perturbation)?;
    core.sim
        .start([0.0, 0.0], dz, [0.0, 0.0, heading + dyaw], [q1, q2])
        .map_err(|e| EnvError::InvalidState(e.to_string()))?;
    core.episode = e;
    core.noise = Stream::new(noise_seed);
    Ok(())
}

/// Installs an episode's sea, current and model factors.
pub fn install<B: Body>(
    config: &ConfigOf<B>,
    sim: &mut B,
    episode: &Episode,
) -> Result<(), ConfigError> {
    sim.set_sea(sea_of(config, episode), current_of(episode))?;
    sim.perturb(&episode.perturbation)
}

/// The irregular sea of an episode: JONSWAP with the episode's H_s, T_p, direction,
/// spreading and seed, the task's γ and component count, the vehicle's water.
fn sea_of<V: VehicleConfig>(config: &EnvConfig<V>, e: &Episode) -> SeaParams {
    SeaParams {
        kind: SeaKind::Jonswap,
        significant_height_m: e.significant_height_m,
        peak_period_s: e.peak_period_s,
        gamma: config.gamma,
        components: config.components,
        spreading_s: Spreading::CosTwoS(e.spreading_s),
        direction_deg: e.direction_deg,
        seed: e.sea_seed,
        ..config.vehicle.water()
    }
}

/// The current of an episode.
fn current_of(e: &Episode) -> CurrentParams {
    CurrentParams {
        speed_m_s: e.current_speed_m_s,
        direction_deg: e.current_direction_deg,
    }
}

/// The command of a validated action: the stops and thrust, and the rudder as the action
/// sets it or as the autopilot steers (toward the goal's bearing plus the action's offset,
/// or on a transit the course against the mean waves of the task's frame, −x).
#[inline]
pub fn command<B: Body>(core: &EnvCore<B>, action: &[f32]) -> Command {
    let c = &core.config;
    let actuation = core.sim.actuation();
    let mut command = action::to_command(&actuation, action, c.propeller);
    let steer = action.get(2 + usize::from(c.propeller)).copied();
    let position = core.sim.position();
    let max_rudder = actuation.rudder_max;
    command.rudder = match c.rudder {
        RudderMode::Action => f64::from(steer.unwrap_or(0.0)).clamp(-1.0, 1.0) * max_rudder,
        RudderMode::Autopilot => {
            let target = match core.episode.target() {
                Some(g) => {
                    let bearing = (g[1] - position.y).atan2(g[0] - position.x);
                    bearing + f64::from(steer.unwrap_or(0.0)).clamp(-1.0, 1.0) * PI
                }
                None => PI,
            };
            let [yaw, yaw_rate] = core.sim.steering();
            core.autopilot.rudder(yaw, yaw_rate, target, max_rudder)
        }
        RudderMode::None => 0.0,
    };
    command
}

/// Electrical energy of a step (J): the propeller's and the rudder's.
#[inline]
pub fn energy<B: Body>(core: &EnvCore<B>, start: &StepStart) -> f64 {
    (core.sim.propeller_energy() - start.propeller_energy)
        + (core.sim.rudder_energy() - start.rudder_energy)
}

/// Writes the sensed observation (marking the noise stream first, so the same observation
/// can be written again bitwise).
#[inline]
pub fn observe<B: Body>(core: &mut EnvCore<B>, obs: &mut [f32]) {
    core.noise_mark = core.noise.position();
    let e = &core.episode;
    let context = Context {
        goal: e.target(),
        waypoints_left: f64::from(e.waypoint_count - e.active),
        significant_height: e.significant_height_m,
        peak_period: e.peak_period_s,
        wave_direction: e.direction_deg.to_radians(),
        probe_m: core.config.wave_probe_m,
    };
    sensed::write(
        &core.layout,
        &core.sim,
        &context,
        core.config.sensor_noise,
        &mut core.noise,
        obs,
    );
    if core.config.motion_history > 0 {
        core.history.record(&core.layout, obs, core.fresh);
    }
    core.fresh = false;
}

/// The reset info: the sea, the current, the goals (`goal`: the task has them) and the
/// randomised model factors.
pub fn reset_info<B: Body>(core: &EnvCore<B>, goal: bool) -> Vec<(&'static str, ResetValue)> {
    let e = &core.episode;
    let mut info = vec![
        (
            "significant_height_m",
            ResetValue::Float(e.significant_height_m),
        ),
        ("peak_period_s", ResetValue::Float(e.peak_period_s)),
        ("direction_deg", ResetValue::Float(e.direction_deg)),
        ("spreading_s", ResetValue::Float(e.spreading_s)),
        ("current_speed_m_s", ResetValue::Float(e.current_speed_m_s)),
        (
            "current_direction_deg",
            ResetValue::Float(e.current_direction_deg),
        ),
        ("sea_seed", ResetValue::Seed(e.sea_seed)),
    ];
    if goal {
        info.push((
            "waypoints",
            ResetValue::Points(e.waypoints[..e.waypoint_count as usize].to_vec()),
        ));
    }
    let randomized = Perturbation::NAMES
        .iter()
        .zip(e.perturbation.to_array())
        .filter(|(name, _)| core.config.randomize.contains_key(**name))
        .map(|(name, value)| (*name, value))
        .collect();
    info.push(("randomized", ResetValue::Factors(randomized)));
    info
}
