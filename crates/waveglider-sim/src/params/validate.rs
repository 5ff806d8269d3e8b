//! The checker: every number the field table declares against its range (finite, inside),
//! then the rules that tie fields together (the regular wave's frequency, the spectral
//! sea's steepness, the reserve buoyancy, the centre of gravity inside the hull, L ≤ L_max).

use super::{Config, CurrentParams, Field, MAX_STEEPNESS, SeaKind, SeaParams, Visitor};
use crate::error::ConfigError;

/// The one checker: every field a visit reports must be finite and inside its range. Only a
/// bad field allocates (its error message).
pub fn check_fields(
    visit: impl FnOnce(Visitor<'_>) -> Result<(), ConfigError>,
) -> Result<(), ConfigError> {
    visit(&mut |field: Field| {
        let Some(value) = field.value else {
            return Ok(());
        };
        if !value.is_finite() {
            return Err(ConfigError::NotFinite {
                field: field.full_name(),
                value,
            });
        }
        if !field.range.contains(value) {
            return Err(ConfigError::OutOfRange {
                field: field.full_name(),
                value,
                range: field.range.describe(),
            });
        }
        Ok(())
    })
}

/// The upper end of a field's range, from the table (for the messages of the rules that
/// narrow it).
fn high(name: &str) -> f64 {
    Config::spec(name)
        .and_then(|spec| spec.range)
        .map_or(f64::NAN, |range| range.high)
}

impl SeaParams {
    /// Checks the sea's values alone, allocating nothing unless one is bad (the env replaces
    /// the sea at every reset): every field against its range, then the rules that tie
    /// fields together.
    pub fn validate(&self) -> Result<(), ConfigError> {
        let s = self;
        check_fields(|f| s.visit(f))?;
        if s.kind == SeaKind::Regular && s.frequency_rad_s == 0.0 && s.amplitude_m > 0.0 {
            return Err(ConfigError::OutOfRange {
                field: "sea.frequency_rad_s".into(),
                value: 0.0,
                range: format!(
                    "(0, {}] when sea.amplitude_m > 0",
                    high("sea.frequency_rad_s")
                ),
            });
        }
        if s.seed > i64::MAX as u64 {
            return Err(ConfigError::OutOfRange {
                field: "sea.seed".into(),
                value: s.seed as f64,
                range: format!("[0, {}]", i64::MAX),
            });
        }
        if s.kind.is_spectral() {
            if s.gravity_m_s2 <= 0.0 && s.significant_height_m > 0.0 {
                return Err(ConfigError::OutOfRange {
                    field: "sea.gravity_m_s2".into(),
                    value: s.gravity_m_s2,
                    range: format!(
                        "(0, {}] for a spectral sea (deep-water dispersion)",
                        high("sea.gravity_m_s2")
                    ),
                });
            }
            let steepness = 2.0 * std::f64::consts::PI * s.significant_height_m
                / (s.gravity_m_s2 * s.peak_period_s * s.peak_period_s);
            if steepness > MAX_STEEPNESS {
                let limit = MAX_STEEPNESS * s.gravity_m_s2 * s.peak_period_s * s.peak_period_s
                    / (2.0 * std::f64::consts::PI);
                return Err(ConfigError::OutOfRange {
                    field: "sea.significant_height_m".into(),
                    value: s.significant_height_m,
                    range: format!(
                        "[0, {limit:.3}] at sea.peak_period_s = {} (steepness 2π H_s/(g T_p²) \
                         ≤ 1/7, the breaking limit)",
                        s.peak_period_s
                    ),
                });
            }
        }
        Ok(())
    }
}

impl CurrentParams {
    /// Checks the current's values, allocating nothing unless one is bad.
    pub fn validate(&self) -> Result<(), ConfigError> {
        check_fields(|f| self.visit(f))
    }
}

impl Config {
    /// Checks every field against its documented range.
    pub fn validate(&self) -> Result<(), ConfigError> {
        let s = &self.sea;
        s.validate()?;
        self.current.validate()?;

        check_fields(|f| self.visit_vehicle(f))?;
        let h = &self.hull;
        let dry_mass_capacity = s.density_kg_m3 * self.hull_dry_volume();
        if dry_mass_capacity - h.reserve_buoyancy_kg <= 0.0
            || h.reserve_buoyancy_kg < -dry_mass_capacity
        {
            return Err(ConfigError::OutOfRange {
                field: "hull.reserve_buoyancy_kg".into(),
                value: h.reserve_buoyancy_kg,
                range: format!(
                    "(−ρ V_dry, ρ V_dry) = (−{dry_mass_capacity:.4}, {dry_mass_capacity:.4}) kg \
                     (the hull mass must be > 0)"
                ),
            });
        }
        for i in 0..3 {
            let (value, bound) = (h.centre_of_gravity_m[i], h.semi_axes_m[i]);
            if value.abs() > bound {
                return Err(ConfigError::OutOfRange {
                    field: format!("hull.centre_of_gravity_m[{i}]"),
                    value,
                    range: format!("[−{bound}, {bound}] (inside the hull's semi-axis)"),
                });
            }
        }
        let j = &self.joint;
        if j.limit_deg > j.limit_max_deg {
            return Err(ConfigError::OutOfRange {
                field: "joint.limit_deg".into(),
                value: j.limit_deg,
                range: format!("[0, {}] (joint.limit_max_deg)", j.limit_max_deg),
            });
        }
        Ok(())
    }
}
