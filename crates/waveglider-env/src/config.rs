//! The task's parameters (docs/tasks.md, Defaults), every one a constructor argument, validated.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};
use waveglider_sim::autopilot::HeadingHold;
use waveglider_sim::model::Perturbation;
use waveglider_sim::params::schema::range_of;
use waveglider_sim::params::{CurrentParams, SeaParams, Wavenumber, WavenumberRule};
use waveglider_sim::{Config, ConfigError};

/// Most waypoints of a course.
pub const MAX_WAYPOINTS: usize = 8;

/// The task's default physics step (s): 2 ms, twice the simulator's 1 ms. For this task it
/// is converged: the paper's case results move by < 10⁻⁵ m/s from 1 ms, and mean episode
/// returns over 32 seeded episodes by < 1 % (the per-episode spread, set by the yaw
/// instability, is larger than that at any step size), for half the cost per env step.
pub const PHYSICS_DT: f64 = 0.002;

/// How the rudder is steered.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum RudderMode {
    /// No rudder command (the v0 tasks' vehicle has no rudder).
    #[default]
    None,
    /// The built-in PD heading autopilot steers; on the goal tasks the action carries the
    /// heading it tracks.
    Autopilot,
    /// The rudder deflection is an action.
    Action,
}

/// What an env needs of a vehicle's parameters ([`EnvConfig::vehicle`]): its presets, its
/// check, the actuator ranges its action entries map onto and the water its seas are built
/// in. The paper's vehicle's are [`Config`]; each vehicle's file implements it for its own.
pub trait VehicleConfig:
    Clone + std::fmt::Debug + PartialEq + Default + Send + Sync + 'static
{
    /// The preset `name`, or the error listing the presets.
    fn preset(name: &str) -> Result<Self, ConfigError>;
    /// Every parameter in its range and the vehicle physically possible.
    fn validate(&self) -> Result<(), ConfigError>;
    /// The largest stop angle an action commands (deg).
    fn stop_max_deg(&self) -> f64;
    /// The largest thrust (N).
    fn max_thrust_n(&self) -> f64;
    /// The largest rudder deflection either way (deg).
    fn max_rudder_deg(&self) -> f64;
    /// Whether it has a rudder (the irregular-sea tasks steer with it).
    fn has_rudder(&self) -> bool;
    /// What the two stop actions move, as the action entries describe them.
    fn stop_descriptions(&self) -> [&'static str; 2];
    /// The sea it sails in when a task sets none: the water's density and gravity (and the
    /// rest of a sea's parameters a task does not draw).
    fn water(&self) -> SeaParams;
}

/// The paper's vehicle.
impl VehicleConfig for Config {
    fn preset(name: &str) -> Result<Self, ConfigError> {
        waveglider_sim::Preset::from_name(name).map(|p| p.config())
    }
    fn validate(&self) -> Result<(), ConfigError> {
        Config::validate(self)
    }
    fn stop_max_deg(&self) -> f64 {
        self.joint.limit_max_deg
    }
    fn max_thrust_n(&self) -> f64 {
        self.propeller.max_thrust_n
    }
    fn max_rudder_deg(&self) -> f64 {
        self.rudder.max_deg
    }
    fn has_rudder(&self) -> bool {
        self.rudder.enabled
    }
    fn stop_descriptions(&self) -> [&'static str; 2] {
        [
            "wing 1 (starboard) stop angle command",
            "wing 2 (port) stop angle command",
        ]
    }
    fn water(&self) -> SeaParams {
        self.sea
    }
}

/// Parameters of the WaveGlider task. The vehicle itself is [`EnvConfig::vehicle`] (the
/// paper's [`Config`] unless `V` names another vehicle's).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct EnvConfig<V: VehicleConfig = Config> {
    /// Control period: one env step (s). Default 0.25.
    pub control_dt: f64,
    /// Physics step (s). Default [`PHYSICS_DT`] (2 ms).
    pub physics_dt: f64,
    /// Episode length in env steps; the episode is truncated after it. Default 240 (60 s).
    pub max_episode_steps: u32,
    /// Price of propeller electrical energy in the reward (m/J): reward = progress (m) −
    /// weight × energy (J). Default 0.06: in the nominal sea some thrust pays and full thrust
    /// does not (see the env docstring; `--example thrust_price` reproduces the numbers).
    pub energy_weight: f64,
    /// Range of the wave amplitude A drawn at reset (m), uniform. Default [0.15, 0.30].
    pub amplitude_range_m: [f64; 2],
    /// Range of the wave frequency ω_w drawn at reset (rad/s), uniform. Default [1.5, 3.0].
    pub frequency_range_rad_s: [f64; 2],
    /// Wavenumber: `"dispersion"` (k = ω²/g, default) or a value (rad/m).
    pub wavenumber_rad_m: Wavenumber,
    /// Whether the agent commands the propeller (action of 3) or only the wings (action of 2).
    pub propeller: bool,
    /// Half-width of the uniform noise on the start height (m). Default 0.01.
    pub start_noise_z_m: f64,
    /// Half-width of the uniform noise on the start yaw (deg). Default 2.
    pub start_noise_yaw_deg: f64,
    /// Half-width of the uniform noise on the start joint angles (deg). Default 2.
    pub start_noise_joint_deg: f64,
    /// Capsize: |roll| or |pitch| beyond this ends the episode (deg). Default 80.
    pub capsize_angle_deg: f64,
    /// Sinking: the hull centre deeper than this below the local surface ends the episode (m).
    /// Default 5.
    pub max_depth_m: f64,
    /// The registered env id these arguments are for (its task and defaults; set by the id,
    /// not an argument). Default `WaveGlider-v0`.
    #[serde(skip)]
    pub id: &'static str,
    /// Rudder: `"autopilot"` (the built-in PD heading hold steers; default of v1) or
    /// `"action"` (the rudder is an action; default of the goal tasks); `"none"` on v0.
    pub rudder: RudderMode,
    /// K_p of the autopilot, rudder per heading error (rad/rad). Default 10.
    pub autopilot_kp: f64,
    /// K_d of the autopilot, rudder per yaw rate (s). Default 5.
    pub autopilot_kd: f64,
    /// Range of H_s drawn per episode (m), uniform. Default [0.4, 0.85].
    pub significant_height_range_m: [f64; 2],
    /// Range of T_p drawn per episode (s), uniform. Default [2, 4.5].
    pub peak_period_range_s: [f64; 2],
    /// JONSWAP γ of every episode's sea. Default 3.3.
    pub gamma: f64,
    /// Wave components of every episode's sea. Default 32.
    pub components: usize,
    /// Range of the cos-2s spreading s drawn per episode, log-uniform. Default [1, 100]:
    /// from short-crested (spread 57°) to nearly long-crested (8°).
    pub spreading_s_range: [f64; 2],
    /// Range of the mean direction the waves travel toward, relative to +x (deg), uniform.
    /// Default [−30, 30]: within ±30° of dead ahead of a glider heading −x.
    pub direction_range_deg: [f64; 2],
    /// Range of the current speed drawn per episode (m/s), uniform; its direction is uniform
    /// over the compass. Default [0, 0.2] (station: [0, 0.1]).
    pub current_speed_range_m_s: [f64; 2],
    /// Factor on every observation channel's documented noise (0: exact observations).
    /// Default 0.
    pub sensor_noise: f64,
    /// Whether the observation ends with the sea-state estimate (H_s, T_p, mean wave
    /// direction). Default true.
    pub observe_sea_state: bool,
    /// The last this many control steps' motion readings (roll, pitch, body rates, depth,
    /// heave rate, wing angles and rates, as they were sensed) appended to the observation,
    /// newest first: what a feed-forward policy needs to estimate the wave's phase. Default
    /// 0, at most [`crate::sensed::MAX_HISTORY`].
    pub motion_history: usize,
    /// A towed wave probe this far ahead of the hull along its heading (m; 0, the default:
    /// none): the observation ends with the surface's elevation there and its rate of rise
    /// (`probe_elevation`, `probe_rise_rate`), what a small buoy on a line ahead, or a wave
    /// radar looking ahead, measures. At most [`crate::sensed::MAX_PROBE_M`].
    pub wave_probe_m: f64,
    /// Whether each step's info (and the reset info) also carries what the simulator knows
    /// and a glider does not ([`crate::tasks::sea::PRIVILEGED`]: the surface and the water at
    /// the hull, the current, the sea's true draw), for a critic or a teacher trained on it;
    /// never part of the observation. Default false.
    pub privileged_info: bool,
    /// Domain randomisation: model factors drawn per episode, uniform in [low, high], by
    /// name (`hull_damping`, `foil_lift`, `foil_drag`, `joint_friction`, `stop_stiffness`,
    /// `propeller_efficiency`). Default none.
    pub randomize: BTreeMap<String, [f64; 2]>,
    /// Waypoints of a course. Default 4.
    pub waypoint_count: usize,
    /// Range of each leg's length (m), uniform. Default [20, 30].
    pub leg_length_range_m: [f64; 2],
    /// A waypoint is reached within this distance (m). Default 5.
    pub arrival_radius_m: f64,
    /// Reward on reaching a waypoint. Default 10.
    pub arrival_bonus: f64,
    /// Radius of the station (m): the distance term is d / radius per second. Default 10.
    pub station_radius_m: f64,
    /// The vehicle (simulator configuration). Default: the calibrated `default` preset
    /// (`stabilised` on the irregular-sea tasks), or the other vehicle's default.
    #[serde(skip)]
    pub vehicle: V,
}

impl<V: VehicleConfig> Default for EnvConfig<V> {
    fn default() -> Self {
        EnvConfig {
            control_dt: 0.25,
            physics_dt: PHYSICS_DT,
            max_episode_steps: 240,
            energy_weight: 0.06,
            amplitude_range_m: [0.15, 0.30],
            frequency_range_rad_s: [1.5, 3.0],
            wavenumber_rad_m: Wavenumber::Rule(WavenumberRule::Dispersion),
            propeller: true,
            start_noise_z_m: 0.01,
            start_noise_yaw_deg: 2.0,
            start_noise_joint_deg: 2.0,
            capsize_angle_deg: 80.0,
            max_depth_m: 5.0,
            id: "WaveGlider-v0",
            rudder: RudderMode::None,
            autopilot_kp: HeadingHold::default().kp,
            autopilot_kd: HeadingHold::default().kd,
            significant_height_range_m: [0.4, 0.85],
            peak_period_range_s: [2.0, 4.5],
            gamma: 3.3,
            components: 32,
            spreading_s_range: [1.0, 100.0],
            direction_range_deg: [-30.0, 30.0],
            current_speed_range_m_s: [0.0, 0.2],
            sensor_noise: 0.0,
            observe_sea_state: true,
            motion_history: 0,
            wave_probe_m: 0.0,
            privileged_info: false,
            randomize: BTreeMap::new(),
            waypoint_count: 4,
            leg_length_range_m: [20.0, 30.0],
            arrival_radius_m: 5.0,
            arrival_bonus: 10.0,
            station_radius_m: 10.0,
            vehicle: V::default(),
        }
    }
}

/// Validity range of the regular sea's amplitude A (m): the vehicle's sea's.
pub const AMPLITUDE_VALID_M: [f64; 2] = range_of(SeaParams::SPECS, "sea.amplitude_m");
/// Documented validity range of the regular task's frequency ω_w (rad/s), narrower than the
/// simulator's: the task's reward and observation bounds are documented for it.
pub const FREQUENCY_VALID_RAD_S: [f64; 2] = [0.5, 4.0];
/// Validity range of the regular sea's phase φ₀ (rad).
pub const PHASE_VALID_RAD: [f64; 2] = range_of(SeaParams::SPECS, "sea.phase_rad");
/// Validity range of an irregular sea's significant height H_s (m).
pub const SIGNIFICANT_HEIGHT_VALID_M: [f64; 2] =
    range_of(SeaParams::SPECS, "sea.significant_height_m");
/// Validity range of an irregular sea's peak period T_p (s).
pub const PEAK_PERIOD_VALID_S: [f64; 2] = range_of(SeaParams::SPECS, "sea.peak_period_s");
/// Validity range of the cos-2s spreading exponent s.
pub const SPREADING_VALID: [f64; 2] = range_of(SeaParams::SPECS, "sea.spreading_s");
/// Validity range of the current speed (m/s).
pub const CURRENT_SPEED_VALID_M_S: [f64; 2] = range_of(CurrentParams::SPECS, "current.speed_m_s");
/// Validity range of the direction the mean waves travel toward (deg).
pub const WAVE_DIRECTION_VALID_DEG: [f64; 2] = range_of(SeaParams::SPECS, "sea.direction_deg");
/// Validity range of the direction the current flows toward (deg).
pub const CURRENT_DIRECTION_VALID_DEG: [f64; 2] =
    range_of(CurrentParams::SPECS, "current.direction_deg");

/// The error for `value` of `field` outside `range` (or not finite).
pub(crate) fn out_of_range(field: &str, value: f64, range: String) -> ConfigError {
    if value.is_finite() {
        ConfigError::OutOfRange {
            field: field.into(),
            value,
            range,
        }
    } else {
        ConfigError::NotFinite {
            field: field.into(),
            value,
        }
    }
}

/// `value` of `field` within [lo, hi].
pub(crate) fn check(field: &str, value: f64, lo: f64, hi: f64) -> Result<(), ConfigError> {
    if value.is_finite() && value >= lo && value <= hi {
        Ok(())
    } else {
        Err(out_of_range(field, value, format!("[{lo}, {hi}]")))
    }
}

/// An interval `v` of `field` ordered and within `valid`.
pub(crate) fn check_interval(field: &str, v: [f64; 2], valid: [f64; 2]) -> Result<(), ConfigError> {
    check(&format!("{field}[0]"), v[0], valid[0], valid[1])?;
    check(&format!("{field}[1]"), v[1], v[0], valid[1])
}

impl<V: VehicleConfig> EnvConfig<V> {
    /// Physics steps per env step.
    pub fn substeps(&self) -> usize {
        (self.control_dt / self.physics_dt).round() as usize
    }

    /// Checks the arguments every task takes and the vehicle (a task checks its own with
    /// [`crate::tasks::Task::validate`]).
    pub fn validate_common(&self) -> Result<(), ConfigError> {
        check(
            "physics_dt",
            self.physics_dt,
            1e-5,
            waveglider_sim::sim::MAX_DT,
        )?;
        check("control_dt", self.control_dt, self.physics_dt, 10.0)?;
        let ratio = self.control_dt / self.physics_dt;
        if (ratio - ratio.round()).abs() > 1e-6 * ratio {
            return Err(out_of_range(
                "control_dt",
                self.control_dt,
                format!("a whole multiple of physics_dt = {}", self.physics_dt),
            ));
        }
        if self.max_episode_steps == 0 {
            return Err(out_of_range("max_episode_steps", 0.0, "[1, 2^32)".into()));
        }
        check("energy_weight", self.energy_weight, 0.0, 1e6)?;
        check("start_noise_z_m", self.start_noise_z_m, 0.0, 0.5)?;
        check("start_noise_yaw_deg", self.start_noise_yaw_deg, 0.0, 180.0)?;
        check(
            "start_noise_joint_deg",
            self.start_noise_joint_deg,
            0.0,
            70.0,
        )?;
        check("capsize_angle_deg", self.capsize_angle_deg, 1.0, 180.0)?;
        check("max_depth_m", self.max_depth_m, 0.1, 1e3)?;
        self.vehicle.validate()
    }

    /// The perturbation with every randomised factor at its low (`high = false`) or high
    /// end, the others 1.
    pub fn perturbation_extreme(&self, high: bool) -> Perturbation {
        let mut a = Perturbation::NONE.to_array();
        for (k, name) in Perturbation::NAMES.iter().enumerate() {
            if let Some(r) = self.randomize.get(*name) {
                a[k] = if high { r[1] } else { r[0] };
            }
        }
        Perturbation::from_array(a)
    }
}
