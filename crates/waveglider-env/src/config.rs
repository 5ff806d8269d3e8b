//! The task's parameters (docs/task.md, Defaults), every one a constructor argument, validated.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};
use waveglider_sim::autopilot::HeadingHold;
use waveglider_sim::model::Perturbation;
use waveglider_sim::params::{Wavenumber, WavenumberRule};
use waveglider_sim::{Config, ConfigError, Preset};

use crate::task::{EnvId, RudderMode, TaskId};

/// Most waypoints of a course.
pub const MAX_WAYPOINTS: usize = 8;

/// The task's default physics step (s): 2 ms, twice the simulator's 1 ms. For this task it
/// is converged: the paper's case results move by < 10⁻⁵ m/s from 1 ms, and mean episode
/// returns over 32 seeded episodes by < 1 % (the per-episode spread, set by the yaw
/// instability, is larger than that at any step size), for half the cost per env step.
pub const PHYSICS_DT: f64 = 0.002;

/// Parameters of the WaveGlider task. The vehicle itself is [`EnvConfig::vehicle`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct EnvConfig {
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
    /// The task (set by the env id, not an argument).
    #[serde(skip)]
    pub task: TaskId,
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
    /// (`stabilised` on the irregular-sea tasks).
    #[serde(skip)]
    pub vehicle: Config,
}

impl Default for EnvConfig {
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
            task: TaskId::UpwaveV0,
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
            randomize: BTreeMap::new(),
            waypoint_count: 4,
            leg_length_range_m: [20.0, 30.0],
            arrival_radius_m: 5.0,
            arrival_bonus: 10.0,
            station_radius_m: 10.0,
            vehicle: Config::default(),
        }
    }
}

/// Documented validity range of the sea: A ∈ [0, 1] m, ω_w ∈ [0.5, 4] rad/s.
pub const AMPLITUDE_VALID_M: [f64; 2] = [0.0, 1.0];
/// Documented validity range of the wave frequency (rad/s).
pub const FREQUENCY_VALID_RAD_S: [f64; 2] = [0.5, 4.0];

fn out_of_range(field: &str, value: f64, range: String) -> ConfigError {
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

fn check(field: &str, value: f64, lo: f64, hi: f64) -> Result<(), ConfigError> {
    if value.is_finite() && value >= lo && value <= hi {
        Ok(())
    } else {
        Err(out_of_range(field, value, format!("[{lo}, {hi}]")))
    }
}

fn check_interval(field: &str, v: [f64; 2], valid: [f64; 2]) -> Result<(), ConfigError> {
    check(&format!("{field}[0]"), v[0], valid[0], valid[1])?;
    check(&format!("{field}[1]"), v[1], v[0], valid[1])
}

impl EnvConfig {
    /// The default arguments of a registered id (with its default vehicle).
    pub fn defaults(id: EnvId) -> Self {
        let base = EnvConfig {
            task: id.task,
            propeller: id.propeller,
            vehicle: Preset::from_name(id.task.default_vehicle())
                .map(|p| p.config())
                .unwrap_or_default(),
            ..EnvConfig::default()
        };
        match id.task {
            TaskId::UpwaveV0 => base,
            TaskId::TransitV1 => EnvConfig {
                rudder: RudderMode::Autopilot,
                ..base
            },
            TaskId::WaypointV0 => EnvConfig {
                rudder: RudderMode::Action,
                // 600 s: four legs of up to 30 m at 0.2 m/s made good.
                max_episode_steps: 2400,
                ..base
            },
            TaskId::StationV0 => EnvConfig {
                rudder: RudderMode::Action,
                max_episode_steps: 960,
                current_speed_range_m_s: [0.0, 0.1],
                ..base
            },
        }
    }

    /// Parses the arguments of the env `id` from a TOML table (keys as the field names) onto
    /// its defaults; a key the task does not take is an error naming it and the keys it takes.
    pub fn for_id(id: EnvId, table: toml::Table, vehicle: Config) -> Result<Self, ConfigError> {
        let keys = id.task.keys();
        if let Some(bad) = table.keys().find(|k| !keys.contains(&k.as_str())) {
            return Err(ConfigError::Parse {
                message: format!(
                    "`{bad}` is not an argument of {}; it takes {}",
                    id.id,
                    keys.join(", ")
                ),
            });
        }
        let defaults = EnvConfig::defaults(id);
        let mut merged = match toml::Value::try_from(&defaults) {
            Ok(toml::Value::Table(t)) => t,
            _ => toml::Table::new(),
        };
        merged.extend(table);
        let mut config: EnvConfig = serde_path_to_error::deserialize(toml::Value::Table(merged))
            .map_err(|e| {
                let field = e.path().to_string();
                ConfigError::Parse {
                    message: format!("field `{field}`: {}", e.into_inner()),
                }
            })?;
        config.task = id.task;
        config.vehicle = vehicle;
        config.validate()?;
        Ok(config)
    }

    /// Parses the arguments of `WaveGlider-v0` from a TOML table, onto its defaults.
    pub fn from_table(table: toml::Table, vehicle: Config) -> Result<Self, ConfigError> {
        EnvConfig::for_id(crate::task::ENV_IDS[0], table, vehicle)
    }

    /// Physics steps per env step.
    pub fn substeps(&self) -> usize {
        (self.control_dt / self.physics_dt).round() as usize
    }

    /// Length of the action vector: the two stops, the propeller where the agent commands
    /// it, and the rudder or the autopilot's heading where the task has them.
    pub fn action_dim(&self) -> usize {
        let steer = match (self.rudder, self.task.has_goal()) {
            (RudderMode::Action, _) | (RudderMode::Autopilot, true) => 1,
            _ => 0,
        };
        2 + usize::from(self.propeller) + steer
    }

    /// Checks every field.
    pub fn validate(&self) -> Result<(), ConfigError> {
        check("physics_dt", self.physics_dt, 1e-5, 0.05)?;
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
        check_interval(
            "amplitude_range_m",
            self.amplitude_range_m,
            AMPLITUDE_VALID_M,
        )?;
        check_interval(
            "frequency_range_rad_s",
            self.frequency_range_rad_s,
            FREQUENCY_VALID_RAD_S,
        )?;
        if let Wavenumber::Explicit(k) = self.wavenumber_rad_m {
            check("wavenumber_rad_m", k, 1e-6, 10.0)?;
        }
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
        self.vehicle.validate()?;
        if self.task != TaskId::UpwaveV0 {
            self.validate_sea_task()?;
        }
        Ok(())
    }

    /// The arguments of the irregular-sea tasks.
    fn validate_sea_task(&self) -> Result<(), ConfigError> {
        if self.rudder == RudderMode::None {
            return Err(ConfigError::OutOfRange {
                field: "rudder".into(),
                value: 0.0,
                range: "\"autopilot\" or \"action\" (\"none\" only on the v0 ids)".into(),
            });
        }
        if !self.vehicle.rudder.enabled {
            return Err(ConfigError::Parse {
                message: "field `rudder`: this task steers with the rudder, but the vehicle \
                          has none (set `rudder.enabled = true` or use the `stabilised` preset)"
                    .into(),
            });
        }
        check("autopilot_kp", self.autopilot_kp, 0.0, 1e3)?;
        check("autopilot_kd", self.autopilot_kd, 0.0, 1e3)?;
        check_interval(
            "significant_height_range_m",
            self.significant_height_range_m,
            [0.0, 3.0],
        )?;
        check_interval("peak_period_range_s", self.peak_period_range_s, [1.5, 15.0])?;
        // The steepest sea a draw can give: the largest H_s at the shortest T_p.
        let g = self.vehicle.sea.gravity_m_s2;
        let tp = self.peak_period_range_s[0];
        let steepness =
            2.0 * std::f64::consts::PI * self.significant_height_range_m[1] / (g * tp * tp);
        if steepness > 1.0 / 7.0 {
            return Err(out_of_range(
                "significant_height_range_m[1]",
                self.significant_height_range_m[1],
                format!(
                    "at most {:.3} m with peak_period_range_s[0] = {tp} s (steepness \
                     2π H_s / (g T_p²) ≤ 1/7)",
                    g * tp * tp / (7.0 * 2.0 * std::f64::consts::PI)
                ),
            ));
        }
        check("gamma", self.gamma, 1.0, 10.0)?;
        check("components", self.components as f64, 1.0, 1024.0)?;
        check_interval("spreading_s_range", self.spreading_s_range, [1.0, 1000.0])?;
        check_interval(
            "direction_range_deg",
            self.direction_range_deg,
            [-180.0, 180.0],
        )?;
        check_interval(
            "current_speed_range_m_s",
            self.current_speed_range_m_s,
            [0.0, 1.5],
        )?;
        check("sensor_noise", self.sensor_noise, 0.0, 100.0)?;
        for (name, range) in &self.randomize {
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
        check(
            "waypoint_count",
            self.waypoint_count as f64,
            1.0,
            MAX_WAYPOINTS as f64,
        )?;
        check_interval("leg_length_range_m", self.leg_length_range_m, [1.0, 1e4])?;
        check("arrival_radius_m", self.arrival_radius_m, 0.1, 1e3)?;
        check("arrival_bonus", self.arrival_bonus, 0.0, 1e6)?;
        check("station_radius_m", self.station_radius_m, 0.1, 1e4)?;
        Ok(())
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_validate_and_give_125_substeps() {
        let c = EnvConfig::default();
        c.validate().unwrap();
        assert_eq!(c.substeps(), 125);
        assert_eq!(c.action_dim(), 3);
    }

    #[test]
    fn bad_fields_are_named() {
        let mut t = toml::Table::new();
        t.insert("control_dt".into(), toml::Value::Float(0.2505));
        let e = EnvConfig::from_table(t, Config::default()).unwrap_err();
        assert!(e.to_string().contains("control_dt"), "{e}");
        let mut t = toml::Table::new();
        t.insert(
            "amplitude_range_m".into(),
            toml::Value::Array(vec![toml::Value::Float(0.1), toml::Value::Float(1.5)]),
        );
        let e = EnvConfig::from_table(t, Config::default()).unwrap_err();
        assert!(e.to_string().contains("amplitude_range_m[1]"), "{e}");
        let mut t = toml::Table::new();
        t.insert("energy_wieght".into(), toml::Value::Float(0.1));
        let e = EnvConfig::from_table(t, Config::default()).unwrap_err();
        assert!(e.to_string().contains("energy_wieght"), "{e}");
    }
}
