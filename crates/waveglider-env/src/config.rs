//! The task's parameters (docs/task.md, Defaults), every one a constructor argument, validated.

use serde::{Deserialize, Serialize};
use waveglider_sim::params::{Wavenumber, WavenumberRule};
use waveglider_sim::{Config, ConfigError};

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
    /// The vehicle (simulator configuration). Default: the calibrated `default` preset.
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
    /// Parses task parameters from a TOML table (keys as the field names), onto the defaults.
    pub fn from_table(table: toml::Table, vehicle: Config) -> Result<Self, ConfigError> {
        let mut config: EnvConfig = serde_path_to_error::deserialize(toml::Value::Table(table))
            .map_err(|e| {
                let field = e.path().to_string();
                ConfigError::Parse {
                    message: format!("field `{field}`: {}", e.into_inner()),
                }
            })?;
        config.vehicle = vehicle;
        config.validate()?;
        Ok(config)
    }

    /// Physics steps per env step.
    pub fn substeps(&self) -> usize {
        (self.control_dt / self.physics_dt).round() as usize
    }

    /// Length of the action vector: 3 with the propeller, 2 without.
    pub fn action_dim(&self) -> usize {
        if self.propeller { 3 } else { 2 }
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
        self.vehicle.validate()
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
