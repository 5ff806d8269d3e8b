//! The tethered glider's parameters: one table, each row a key, its symbol, unit, default
//! (the SV2-like preset), range and source, written once ([`ROWS`]); [`TetheredParams`] is
//! the table's values, read and written by key ([`TetheredParams::get`],
//! [`TetheredParams::set`], which checks the range), so every part changes without
//! recompiling.
//!
//! Sources, by the keys the rows use:
//! - MW10: Manley & Willcox 2010, "The Wave Glider: a persistent platform for ocean science",
//!   IEEE Instrum. Meas. Mag. 13(6) (7 m umbilical, six wing pairs on the sub);
//! - T18: Thomson et al. 2018, J. Atmos. Oceanic Technol. 35(2) (umbilical typically 8 m;
//!   SV3 with a rudder and a thruster on the sub);
//! - SND: Soundings, "Roboboats could be wave of the future" (a "7-foot" float);
//! - SMI: Smithsonian 2012 on the PacX crossing (a "200-pound" vehicle, a "20-foot cable");
//! - WG-RL: an open four-DoF float + four-DoF sub model of an SV2 (github wp6726454/waveglider_RL,
//!   `Environment/Model`), whose inputs are the only public numbers found for the float's
//!   added mass and damping and the sub's wings and net weight (not peer reviewed);
//! - est.: estimated here, the reason in the row's note.

use serde::{Deserialize, Serialize};

use crate::error::ConfigError;

/// One row of the table.
#[derive(Debug, Clone, Copy)]
pub struct Row {
    /// The key (`part.name_unit`).
    pub key: &'static str,
    /// The symbol in docs/model.md.
    pub symbol: &'static str,
    /// SI unit.
    pub unit: &'static str,
    /// What it is.
    pub what: &'static str,
    /// The SV2-like preset's value.
    pub default: f64,
    /// Closed range [lo, hi].
    pub range: (f64, f64),
    /// Where the default comes from.
    pub source: &'static str,
}

macro_rules! table {
    ($( $field:ident : $key:literal, $sym:literal, $unit:literal, $what:literal,
        $default:expr, ($lo:expr, $hi:expr), $src:literal; )*) => {
        /// The tethered glider's parameters (SI units, radians). Defaults: the SV2-like
        /// preset ([`ROWS`]).
        #[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
        #[serde(deny_unknown_fields, default)]
        pub struct TetheredParams {
            $( #[doc = $what] pub $field: f64, )*
        }

        impl Default for TetheredParams {
            fn default() -> Self {
                TetheredParams { $( $field: $default, )* }
            }
        }

        /// Every parameter, in the order of [`TetheredParams`]'s fields.
        pub const ROWS: &[Row] = &[
            $( Row { key: $key, symbol: $sym, unit: $unit, what: $what, default: $default,
                     range: ($lo, $hi), source: $src }, )*
        ];

        impl TetheredParams {
            /// The value of `key`.
            pub fn get(&self, key: &str) -> Option<f64> {
                match key { $( $key => Some(self.$field), )* _ => None }
            }

            /// Whether every parameter has the same bits as `other`'s (so that −0 and +0, or
            /// two NaN payloads, are not taken for the same physics).
            pub fn same_bits(&self, other: &TetheredParams) -> bool {
                true $( && self.$field.to_bits() == other.$field.to_bits() )*
            }

            fn slot(&mut self, key: &str) -> Option<&mut f64> {
                match key { $( $key => Some(&mut self.$field), )* _ => None }
            }
        }
    };
}

table! {
    float_length: "float.length_m", "L_f", "m", "float length", 2.1, (1.0, 4.0), "SND (a 7-foot float); WG-RL 2.1 m";
    float_beam: "float.beam_m", "B_f", "m", "float beam", 0.6, (0.3, 1.2), "est.: SV2 photographs, beam about L_f/3.5";
    float_height: "float.height_m", "H_f", "m", "float hull depth (deck to bottom)", 0.25, (0.1, 0.6), "est.: SV2 photographs";
    float_mass: "float.mass_kg", "m_f", "kg", "float mass with its payload", 55.0, (20.0, 250.0), "WG-RL; float + sub 90 kg as SMI's 200-pound vehicle";
    float_added_surge: "float.added_mass_surge_kg", "X_u̇f", "kg", "float surge added mass", 4.6, (0.0, 100.0), "WG-RL";
    float_added_sway: "float.added_mass_sway_kg", "Y_v̇f", "kg", "float sway added mass", 50.0, (0.0, 500.0), "WG-RL";
    float_added_heave: "float.added_mass_heave_kg", "Z_ẇf", "kg", "float heave added mass", 490.0, (0.0, 2000.0), "WG-RL";
    float_heave_damping: "float.heave_damping_n_s_m", "Z_wf", "N s/m", "float heave (radiation) damping on the velocity relative to the water", 966.0, (0.0, 10000.0), "WG-RL";
    float_surge_drag: "float.surge_drag_area_m2", "(C_D A)_xf", "m²", "float surge drag area", 0.054, (0.0, 2.0), "WG-RL (C_D 0.6 on 0.09 m²)";
    float_sway_drag: "float.sway_drag_area_m2", "(C_D A)_yf", "m²", "float sway drag area", 0.21, (0.0, 5.0), "WG-RL (C_D 0.7 on 0.3 m²)";
    float_rotational_damping: "float.rotational_damping_n_m_s", "K_pf", "N m s/rad", "float roll, pitch and yaw damping (linear, each axis)", 60.0, (0.0, 5000.0), "est.: a roll decay of a few periods";
    float_added_inertia: "float.added_inertia_factor", "k_If", "1", "float rotational added inertia as a fraction of its rigid inertia", 1.0, (0.0, 10.0), "est.: as the heave added mass is about 9 times the mass for a flat float, roll and pitch take about as much again as the rigid inertia";
    sub_mass: "sub.mass_kg", "m_s", "kg", "sub mass in air", 35.0, (10.0, 200.0), "WG-RL";
    sub_net_weight: "sub.net_weight_n", "W_s", "N", "sub weight in water (mass g − buoyancy)", 200.0, (0.0, 1500.0), "WG-RL";
    sub_length: "sub.length_m", "L_s", "m", "sub length (its wing rack)", 1.9, (0.5, 4.0), "WG-RL";
    sub_added_surge: "sub.added_mass_surge_kg", "X_u̇s", "kg", "sub surge added mass", 5.0, (0.0, 100.0), "est.: slender frame";
    sub_added_sway: "sub.added_mass_sway_kg", "Y_v̇s", "kg", "sub sway added mass", 30.0, (0.0, 300.0), "est.: the rudder and the frame's side";
    sub_added_heave: "sub.added_mass_heave_kg", "Z_ẇs", "kg", "sub heave added mass (the wings' flat plates)", 100.0, (0.0, 500.0), "est.: between WG-RL's 20 kg and a flat-plate bound of about 260 kg";
    sub_surge_drag: "sub.surge_drag_area_m2", "(C_D A)_xs", "m²", "sub frame surge drag area", 0.05, (0.0, 1.0), "est.: frame and fairings";
    sub_sway_drag: "sub.sway_drag_area_m2", "(C_D A)_ys", "m²", "sub sway drag area", 0.5, (0.0, 3.0), "est.: C_D 1.2 on the side of the rack";
    sub_heave_drag: "sub.heave_drag_area_m2", "(C_D A)_zs", "m²", "sub frame heave drag area (the wings' own forces apart)", 0.2, (0.0, 3.0), "est.";
    sub_rotational_damping: "sub.rotational_damping_n_m_s", "K_ps", "N m s/rad", "sub roll, pitch and yaw damping (linear, each axis)", 20.0, (0.0, 2000.0), "est.";
    sub_buoyancy_height: "sub.buoyancy_height_m", "h_Bs", "m", "centre of buoyancy above the sub's centre of gravity", 0.1, (0.0, 0.5), "est.: floats on top of the rack";
    sub_roll_radius: "sub.roll_radius_m", "r_xs", "m", "sub roll radius of gyration", 0.3, (0.05, 1.0), "est.: the wings' half-span";
    wing_pairs: "wing.pairs", "n_w", "1", "wing pairs on the sub (1 to 6)", 6.0, (1.0, 6.0), "MW10, WG-RL: six pairs";
    wing_area: "wing.pair_area_m2", "S_w", "m²", "planform area of one pair (both sides)", 0.226, (0.0, 1.0), "WG-RL (0.113 m² a wing)";
    wing_chord: "wing.chord_m", "c_w", "m", "wing chord", 0.24, (0.05, 0.6), "WG-RL";
    wing_lift_slope: "wing.lift_slope_per_rad", "C_Lα", "1/rad", "lift slope of a pair's plates (C_L = C_Lα sin α cos α)", 2.6, (0.5, 6.3), "Helmbold's low-aspect-ratio slope 2πA/(2 + √(A² + 4)) for the wings' aspect ratio A = 2 (WG-RL)";
    wing_drag_zero: "wing.drag_zero", "C_D0", "1", "a pair's drag coefficient at zero incidence", 0.02, (0.0, 0.2), "a thin plate's skin friction at Re ~ 10⁵ (Hoerner, Fluid-Dynamic Drag)";
    wing_drag_normal: "wing.drag_normal", "C_D90", "1", "a pair's drag coefficient broadside (C_D = C_D0 + C_D90 sin² α)", 1.2, (0.5, 2.0), "a flat plate of aspect ratio 2 normal to the flow (Hoerner, Fluid-Dynamic Drag)";
    wing_pivot: "wing.pivot_to_pressure_m", "d_w", "m", "hinge to centre of pressure, aft", 0.06, (0.0, 0.3), "est.: hinge at the leading edge, pressure at the quarter chord (c/4)";
    wing_inertia: "wing.pair_inertia_kg_m2", "J_w", "kg m²", "one pair's pitch inertia about its hinge, added inertia included", 0.05, (0.001, 1.0), "est.: plate and its added inertia";
    wing_spring: "wing.spring_n_m_rad", "k_w", "N m/rad", "torsion spring returning a pair to level", 5.0, (0.0, 1000.0), "est.: soft enough that the wings reach their stops in a 1 m sea, as the deployed wings do";
    wing_friction: "wing.friction_n_m_s_rad", "b_w", "N m s/rad", "hinge friction", 0.5, (0.0, 50.0), "est.";
    wing_limit: "wing.limit_rad", "θ_max", "rad", "stop angle (both groups) of the preset; the action moves it", 0.349, (0.05, 1.0), "est.: ±20° (wing-angle studies range 15–40°)";
    wing_limit_max: "wing.limit_max_rad", "θ̄", "rad", "largest commandable stop angle", 0.7, (0.1, 1.2), "est.";
    wing_limit_rate: "wing.limit_rate_rad_s", "θ̇_lim", "rad/s", "stop actuator rate", 0.5, (0.01, 5.0), "est.: the paper's stop rate";
    wing_stop_stiffness: "wing.stop_stiffness_n_m_rad", "k_stop", "N m/rad", "stop stiffness", 2000.0, (10.0, 1e5), "est.";
    wing_stop_damping: "wing.stop_damping_n_m_s_rad", "c_stop", "N m s/rad", "stop damping", 5.0, (0.0, 1000.0), "est.";
    wing_stop_transition: "wing.stop_transition_rad", "δ_stop", "rad", "stop engagement width", 0.02, (0.001, 0.2), "est.";
    rudder_area: "rudder.area_m2", "S_r", "m²", "rudder area", 0.04, (0.0, 0.3), "WG-RL";
    rudder_arm: "rudder.arm_m", "x_r", "m", "rudder behind the sub's centre", 0.94, (0.1, 2.0), "WG-RL";
    rudder_max: "rudder.max_rad", "δ_max", "rad", "largest rudder deflection", 0.6, (0.05, 1.2), "est.";
    rudder_rate: "rudder.rate_rad_s", "δ̇_max", "rad/s", "rudder rate", 0.5, (0.01, 5.0), "est.";
    thrust_max: "thruster.max_n", "T_max", "N", "largest thrust (0: no thruster, as SV2)", 0.0, (0.0, 100.0), "SV2 has none (MW10); SV3 preset: est.";
    thrust_time_constant: "thruster.time_constant_s", "τ_T", "s", "thrust lag", 0.5, (0.05, 5.0), "est.";
    thrust_disk_area: "thruster.disk_area_m2", "A_T", "m²", "thruster disk area (ideal power T^1.5 / √(2ρA))", 0.02, (0.001, 0.2), "est.";
    tether_length: "tether.length_m", "L_0", "m", "umbilical unstretched length", 7.0, (2.0, 12.0), "MW10 (7 m); T18 (typically 8 m)";
    tether_stiffness: "tether.stiffness_n_m", "k_t", "N/m", "umbilical axial stiffness", 1.7e6, (1e3, 1e7), "WG-RL";
    tether_damping: "tether.damping_n_s_m", "c_t", "N s/m", "umbilical axial damping (while taut)", 1500.0, (0.0, 1e5), "est.: about 5 % of critical for the float–sub mode";
    tether_diameter: "tether.diameter_m", "D_t", "m", "umbilical diameter", 0.03, (0.005, 0.1), "est.: a faired armoured cable";
    tether_line_mass: "tether.line_mass_kg_m", "μ_t", "kg/m", "umbilical mass per length", 1.5, (0.0, 10.0), "est.";
    tether_drag: "tether.drag_coefficient", "C_Dt", "1", "umbilical normal drag coefficient", 0.5, (0.0, 2.0), "est.: a faired cable (a bare cylinder has 1.2)";
    water_density: "water.density_kg_m3", "ρ", "kg/m³", "sea water density", 1025.0, (990.0, 1050.0), "ITTC";
    gravity: "water.gravity_m_s2", "g", "m/s²", "gravity", 9.81, (9.7, 9.9), "standard";
}

impl TetheredParams {
    /// The SV2-like preset: the table's defaults.
    pub fn sv2() -> Self {
        Self::default()
    }

    /// The SV3-like preset: a larger float, an 8 m umbilical (T18) and a thruster on the
    /// sub. Its dimensions beyond the umbilical are estimates scaled from the SV2-like
    /// preset (no public table was found).
    pub fn sv3() -> Self {
        TetheredParams {
            float_length: 3.05,
            float_beam: 0.81,
            float_height: 0.23,
            float_mass: 95.0,
            float_added_sway: 90.0,
            float_added_heave: 900.0,
            float_heave_damping: 1800.0,
            float_surge_drag: 0.08,
            float_sway_drag: 0.35,
            sub_mass: 60.0,
            sub_net_weight: 300.0,
            sub_length: 2.13,
            tether_length: 8.0,
            thrust_max: 20.0,
            ..Self::default()
        }
    }

    /// A preset by name (`"sv2"`, `"sv3"`).
    pub fn preset(name: &str) -> Result<Self, ConfigError> {
        match name {
            "sv2" => Ok(Self::sv2()),
            "sv3" => Ok(Self::sv3()),
            other => Err(ConfigError::UnknownPreset {
                name: other.to_string(),
                known: "sv2, sv3".to_string(),
            }),
        }
    }

    /// The same vehicle with every damping and drag off (hull, sub, umbilical and hinge
    /// damping, drag areas, the wings' and the rudder's areas): what the calm-water energy
    /// checks integrate.
    pub fn without_damping(&self) -> Self {
        TetheredParams {
            float_heave_damping: 0.0,
            float_surge_drag: 0.0,
            float_sway_drag: 0.0,
            float_rotational_damping: 0.0,
            sub_surge_drag: 0.0,
            sub_sway_drag: 0.0,
            sub_heave_drag: 0.0,
            sub_rotational_damping: 0.0,
            wing_friction: 0.0,
            wing_stop_damping: 0.0,
            wing_area: 0.0,
            rudder_area: 0.0,
            tether_damping: 0.0,
            tether_drag: 0.0,
            ..*self
        }
    }

    /// Sets `key` to `value`, checked against its range.
    pub fn set(&mut self, key: &str, value: f64) -> Result<(), ConfigError> {
        let row = ROWS
            .iter()
            .find(|r| r.key == key)
            .ok_or_else(|| ConfigError::UnknownField {
                field: key.to_string(),
                known: ROWS.iter().map(|r| r.key).collect::<Vec<_>>().join(", "),
            })?;
        check(row, value)?;
        *self.slot(key).expect("every row has a field") = value;
        Ok(())
    }

    /// Every value inside its range, and the preset physically possible (the sub sinks, the
    /// float carries the sub and the umbilical, the wing pair count whole).
    pub fn validate(&self) -> Result<(), ConfigError> {
        for row in ROWS {
            check(row, self.get(row.key).expect("every row has a field"))?;
        }
        if self.wing_pairs.fract() != 0.0 {
            return Err(ConfigError::InvalidType {
                field: "wing.pairs".to_string(),
                expected: "a whole number".to_string(),
                got: self.wing_pairs.to_string(),
            });
        }
        if self.sub_net_weight >= self.sub_mass * self.gravity {
            return Err(ConfigError::OutOfRange {
                field: "sub.net_weight_n".to_string(),
                value: self.sub_net_weight,
                range: format!(
                    "[0, {:.1}) (below the sub's weight in air)",
                    self.sub_mass * self.gravity
                ),
            });
        }
        let carried =
            self.float_mass * self.gravity + self.sub_net_weight + self.tether_wet_weight();
        let most = self.water_density
            * self.gravity
            * self.float_length
            * self.float_beam
            * self.float_height;
        if carried >= 0.8 * most {
            return Err(ConfigError::Parse {
                message: format!(
                    "float: its full displacement {most:.0} N must exceed 1.25 × the weight it carries, {carried:.0} N"
                ),
            });
        }
        Ok(())
    }

    /// The umbilical's weight in water (N).
    pub fn tether_wet_weight(&self) -> f64 {
        let area = std::f64::consts::PI * 0.25 * self.tether_diameter * self.tether_diameter;
        (self.tether_line_mass - self.water_density * area) * self.gravity * self.tether_length
    }
}

fn check(row: &Row, value: f64) -> Result<(), ConfigError> {
    let (lo, hi) = row.range;
    if !value.is_finite() {
        return Err(ConfigError::NotFinite {
            field: row.key.to_string(),
            value,
        });
    }
    if !(lo..=hi).contains(&value) {
        return Err(ConfigError::OutOfRange {
            field: row.key.to_string(),
            value,
            range: format!("[{lo}, {hi}] {}", row.unit),
        });
    }
    Ok(())
}
