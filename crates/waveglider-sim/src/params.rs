//! Parameters of the vehicle and the sea: plain serde data, validated once.
//!
//! Every field states its symbol, unit, default and source. SI units throughout, except angles
//! at the user-facing edge, which are in degrees and say so in their name (`*_deg`). A
//! [`Config`] is immutable during a rollout; [`crate::model::Model`] derives everything the
//! physics needs from it once.
//!
//! Two named presets exist (see [`Preset`]):
//! - `default`: the calibrated vehicle that reproduces the paper's case studies (reserve
//!   buoyancy 2.0 kg, wings on a link 0.35 m below the hull axis; see [`HullParams`] and
//!   [`WingParams`] for the reasoning);
//! - `paper-literal`: the paper's numbers as printed (30 kg hull, ≈0.23 kg reserve,
//!   inertia diag(0.08, 7.3, 7.3) kg m²).
//!
//! Overrides come as a TOML table (from a file or a Python dict) merged onto a preset; unknown
//! keys, wrong types and out-of-range values are [`ConfigError`]s that name the field.

use serde::{Deserialize, Serialize};

use crate::error::ConfigError;

/// How the wavenumber k is chosen.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum Wavenumber {
    /// An explicit wavenumber k (rad/m). The paper's case studies keep k = 0.6 rad/m while
    /// sweeping ω_w.
    Explicit(f64),
    /// Deep-water dispersion k = ω_w² / g (paper eq. 4). Written `"dispersion"`.
    Rule(WavenumberRule),
}

/// Named wavenumber rules.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum WavenumberRule {
    /// k = ω_w² / g (deep water, paper eq. 4).
    Dispersion,
}

/// How the hull's submerged volume is computed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum BuoyancyModel {
    /// The paper's model: the surface is a horizontal plane at the wave height above the hull
    /// centre ("wave assumed locally constant"); exact closed-form ellipsoid/plane cut.
    Plane,
    /// Beyond the paper: the hull is sliced along x_B and each slice is cut by the wave height
    /// at its own position (better when the hull is a sizeable fraction of a wavelength).
    Strip,
}

/// Which sea the glider sails in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum SeaKind {
    /// The paper's regular Airy wave (keys `amplitude_m`, `frequency_rad_s`,
    /// `wavenumber_rad_m`, `phase_rad`).
    #[default]
    Regular,
    /// An irregular sea from the JONSWAP spectrum (Hasselmann et al. 1973; DNV-RP-C205 §3.5.5):
    /// `significant_height_m`, `peak_period_s`, `gamma`.
    Jonswap,
    /// An irregular, fully developed sea from the Pierson–Moskowitz spectrum (JONSWAP with
    /// γ = 1): `significant_height_m`, `peak_period_s`.
    PiersonMoskowitz,
}

impl SeaKind {
    /// The names accepted in a config.
    pub const NAMES: [&'static str; 3] = ["regular", "jonswap", "pierson_moskowitz"];

    /// The config name.
    pub fn as_str(self) -> &'static str {
        Self::NAMES[self as usize]
    }

    /// True for the spectral (irregular) kinds.
    pub fn is_spectral(self) -> bool {
        self != SeaKind::Regular
    }
}

/// Directional spreading of an irregular sea.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum Spreading {
    /// cos-2s spreading with this s (–): D(θ) ∝ cos^{2s}((θ − θ_m)/2); the circular spread is
    /// σ = √(2/(s + 1)) rad. Larger s, narrower.
    CosTwoS(f64),
    /// Long-crested: every component travels along the mean direction. Written `"none"`.
    Named(SpreadingRule),
}

/// Named spreading rules.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum SpreadingRule {
    /// Long-crested (no spreading).
    None,
}

impl Spreading {
    /// The s of cos-2s, or `None` for a long-crested sea.
    pub fn s(self) -> Option<f64> {
        match self {
            Spreading::CosTwoS(s) => Some(s),
            Spreading::Named(SpreadingRule::None) => None,
        }
    }
}

/// The sea and the water (paper §II-C for the regular wave; docs/model.md §2 for the rest).
///
/// Directions are compass directions in the NED frame: clockwise from +x (north) toward +y
/// (east), the direction the waves travel *toward*. The regular wave of the paper travels
/// toward +x (direction 0).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SeaParams {
    /// Which sea: `"regular"` (default, the paper's), `"jonswap"` or `"pierson_moskowitz"`.
    pub kind: SeaKind,
    /// A, regular wave amplitude (m). Default 0.25 (paper §IV nominal case). Range [0, 1].
    pub amplitude_m: f64,
    /// ω_w, regular wave angular frequency (rad/s). Default 2.5 (paper §IV nominal case).
    /// Range [0, 4] (0 only in calm water).
    pub frequency_rad_s: f64,
    /// k, regular wavenumber (rad/m) or `"dispersion"`. Default 0.6 (paper §IV: λ ≈ 10 m).
    /// Range [0, 10].
    pub wavenumber_rad_m: Wavenumber,
    /// φ₀, regular wave phase at the origin, t = 0 (rad): h = −A cos(k x − ω_w t + φ₀).
    /// Default 0 (paper). Range [−1e6, 1e6].
    pub phase_rad: f64,
    /// H_s, significant wave height of a spectral sea, 4 √m₀ (m). Default 0.6. Range [0, 3];
    /// with the steepness 2π H_s / (g T_p²) at most 1/7 (the breaking limit of a single wave).
    pub significant_height_m: f64,
    /// T_p, peak period of a spectral sea (s). Default 3.0. Range [1.5, 15].
    pub peak_period_s: f64,
    /// γ, JONSWAP peak enhancement factor (–). Default 3.3 (the JONSWAP mean; DNV-RP-C205).
    /// Range [1, 10]; ignored by `pierson_moskowitz` (γ = 1).
    pub gamma: f64,
    /// N, number of wave components of a spectral sea (–). Default 32. Range [1, 1024].
    pub components: usize,
    /// Directional spreading of a spectral sea: `"none"` (long-crested, default) or the s of
    /// cos-2s, in [1, 1000].
    pub spreading_s: Spreading,
    /// Mean direction the waves travel toward, clockwise from +x (deg). Default 0 (the
    /// paper's waves, toward +x). Range [−360, 360]. Applies to every kind.
    pub direction_deg: f64,
    /// Seed of a spectral sea's random phases, frequency jitter and directions (–). Default 0.
    /// The same seed gives the same sea, bit for bit.
    pub seed: u64,
    /// ρ, water density (kg/m³). Default 1025 (sea water; docs/model.md §3). Range (0, 1e4].
    pub density_kg_m3: f64,
    /// g, gravitational acceleration (m/s²). Default 9.81 (paper §II-F). Range [0, 100].
    pub gravity_m_s2: f64,
}

impl SeaParams {
    /// Every number of the sea with its range (see [`Field`]).
    pub fn visit(
        &self,
        f: &mut dyn FnMut(Field) -> Result<(), ConfigError>,
    ) -> Result<(), ConfigError> {
        let explicit_k = match self.wavenumber_rad_m {
            Wavenumber::Explicit(k) => Some(k),
            Wavenumber::Rule(_) => None,
        };
        f(Field::of(
            "sea.amplitude_m",
            self.amplitude_m,
            Range::closed(0.0, 1.0),
        ))?;
        f(Field::of(
            "sea.frequency_rad_s",
            self.frequency_rad_s,
            Range::closed(0.0, 4.0),
        ))?;
        f(Field::maybe(
            "sea.wavenumber_rad_m",
            explicit_k,
            Range::closed(0.0, 10.0),
        ))?;
        f(Field::of(
            "sea.phase_rad",
            self.phase_rad,
            Range::closed(-1e6, 1e6),
        ))?;
        f(Field::of(
            "sea.significant_height_m",
            self.significant_height_m,
            Range::closed(0.0, 3.0),
        ))?;
        f(Field::of(
            "sea.peak_period_s",
            self.peak_period_s,
            Range::closed(1.5, 15.0),
        ))?;
        f(Field::of("sea.gamma", self.gamma, Range::closed(1.0, 10.0)))?;
        let most = MAX_COMPONENTS as f64;
        f(Field::of(
            "sea.components",
            self.components as f64,
            Range::integer(1.0, most),
        ))?;
        f(Field::maybe(
            "sea.spreading_s",
            self.spreading_s.s(),
            Range::closed(1.0, 1000.0),
        ))?;
        f(Field::of(
            "sea.direction_deg",
            self.direction_deg,
            Range::closed(-360.0, 360.0),
        ))?;
        f(Field::of(
            "sea.seed",
            self.seed as f64,
            Range::integer(0.0, i64::MAX as f64),
        ))?;
        f(Field::of(
            "sea.density_kg_m3",
            self.density_kg_m3,
            Range::above(0.0, 1e4),
        ))?;
        f(Field::of(
            "sea.gravity_m_s2",
            self.gravity_m_s2,
            Range::closed(0.0, 100.0),
        ))
    }
}

/// A uniform, steady current (docs/model.md §2): the water moves at this velocity everywhere,
/// and every velocity relative to the water (hull damping, added-mass Coriolis, the wings'
/// foils, the propeller's inflow) sees it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CurrentParams {
    /// Current speed (m/s). Default 0. Range [0, 1.5] (strong tidal streams; a glider
    /// makes about 0.5 m/s through the water).
    pub speed_m_s: f64,
    /// Direction the current flows toward, clockwise from +x (deg). Default 0.
    /// Range [−360, 360].
    pub direction_deg: f64,
}

impl CurrentParams {
    /// No current.
    pub const NONE: CurrentParams = CurrentParams {
        speed_m_s: 0.0,
        direction_deg: 0.0,
    };

    /// Checks the current's values, allocating nothing unless one is bad.
    pub fn validate(&self) -> Result<(), ConfigError> {
        check_fields(|f| self.visit(f))
    }

    /// Every number of the current with its range (see [`Field`]).
    pub fn visit(
        &self,
        f: &mut dyn FnMut(Field) -> Result<(), ConfigError>,
    ) -> Result<(), ConfigError> {
        f(Field::of(
            "current.speed_m_s",
            self.speed_m_s,
            Range::closed(0.0, 1.5),
        ))?;
        f(Field::of(
            "current.direction_deg",
            self.direction_deg,
            Range::closed(-360.0, 360.0),
        ))
    }
}

/// The hull: an ellipsoid with rigid-body and added mass, hydrostatics and damping
/// (paper §II-D, II-F, II-G, III).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HullParams {
    /// (a, b, c), ellipsoid semi-axes along x_B, y_B, z_B (m). Default [1.1, 0.08, 0.08]
    /// (paper §III: "1.1 m along x and 8 cm along the other directions", read as semi-axes:
    /// they reproduce the paper's I_yy = m(a²+c²)/5 = 7.3 kg m²).
    pub semi_axes_m: [f64; 3],
    /// Reserve buoyancy ρ V_dry − m (kg): the hull mass is derived from it. Default 2.0
    /// (calibrated; docs/model.md, Calibration). The paper's "≈0.3 kg" with a 30 kg hull is
    /// 0.226 kg; with so little reserve the wings drag the hull under in the nominal sea and
    /// the paper's trends are lost (see README, "Calibration").
    pub reserve_buoyancy_kg: f64,
    /// r_G, centre of gravity in the body frame (m). Default [0, 0, 0.05] (paper eq. 10).
    pub centre_of_gravity_m: [f64; 3],
    /// (I_xx, I_yy, I_zz) about the body origin (kg m²), or absent to derive the uniform
    /// ellipsoid's m/5·(b²+c², a²+c², a²+b²) from the hull mass. Default: derived.
    /// `paper-literal`: [0.08, 7.3, 7.3] (paper §III).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub inertia_kg_m2: Option<[f64; 3]>,
    /// M_A diagonal, added mass [X_u̇, Y_v̇, Z_ẇ, K_ṗ, M_q̇, N_ṙ] (kg, kg m²), taken positive.
    /// Default [0.65, 28.76, 28.76, 0, 6.42, 6.42] (paper §III).
    pub added_mass: [f64; 6],
    /// D_l diagonal, linear damping (N s/m, N m s/rad). Default [2.5, 15, 15, 5, 10, 10]
    /// (paper §III).
    pub linear_damping: [f64; 6],
    /// D_q diagonal, quadratic damping (N s²/m², N m s²/rad²). Default
    /// [25, 325, 325, 10, 40, 40] (paper §III).
    pub quadratic_damping: [f64; 6],
    /// How the submerged volume is computed. Default `"plane"` (the paper's).
    pub buoyancy_model: BuoyancyModel,
    /// Number of slices of the `"strip"` buoyancy model (–). Default 40.
    pub strip_slices: usize,
}

impl HullParams {
    /// Every number of this section with its range (see [`Field`]).
    pub fn visit(
        &self,
        f: &mut dyn FnMut(Field) -> Result<(), ConfigError>,
    ) -> Result<(), ConfigError> {
        let h = self;
        for (i, v) in h.semi_axes_m.iter().enumerate() {
            f(Field::at(
                "hull.semi_axes_m",
                i,
                *v,
                Range::above(0.0, 100.0),
            ))?;
        }
        f(Field::of(
            "hull.reserve_buoyancy_kg",
            h.reserve_buoyancy_kg,
            Range::closed(-1e4, 1e4),
        ))?;
        for (i, v) in h.centre_of_gravity_m.iter().enumerate() {
            f(Field::at(
                "hull.centre_of_gravity_m",
                i,
                *v,
                Range::closed(-100.0, 100.0),
            ))?;
        }
        for i in 0..3 {
            let v = h.inertia_kg_m2.map(|inertia| inertia[i]);
            f(Field {
                index: Some(i),
                ..Field::maybe("hull.inertia_kg_m2", v, Range::above(0.0, 1e6))
            })?;
        }
        for (name, values) in [
            ("hull.added_mass", &h.added_mass),
            ("hull.linear_damping", &h.linear_damping),
            ("hull.quadratic_damping", &h.quadratic_damping),
        ] {
            for (i, v) in values.iter().enumerate() {
                f(Field::at(name, i, *v, Range::closed(0.0, 1e6)))?;
            }
        }
        f(Field::of(
            "hull.strip_slices",
            h.strip_slices as f64,
            Range::integer(2.0, 10_000.0),
        ))?;
        Ok(())
    }
}

/// The two wings (paper §II-E, III). Wing 1 is at +y_B (starboard), wing 2 mirrored at −y_B.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WingParams {
    /// c, chord (m). Default 0.20 (paper §III: 20 × 45 × 3 cm).
    pub chord_m: f64,
    /// Span (m). Default 0.45 (paper §III).
    pub span_m: f64,
    /// Thickness (m), used for the inertia only. Default 0.03 (paper §III).
    pub thickness_m: f64,
    /// Mass of one wing (kg). Default 3.0 (paper §III). Neutrally buoyant with centre of
    /// gravity = centre of buoyancy: weight and buoyancy cancel (paper §III).
    pub mass_kg: f64,
    /// Factor on the planform area S = c × span used in the lift and drag only (–). Default 1.
    /// The paper's wing-area sweep (×1, ×2, ×4) changes S in eqs. 7–8 and leaves the wing's
    /// inertia alone ("their dynamics is not affected by the area", §IV-C).
    pub area_factor: f64,
    /// Hinge of wing 1 in the body frame, at mid-span (m); wing 2 mirrored in y. Default
    /// [0, 0.305, 0.35]: lateral wings on a fixed, neutrally buoyant link 0.35 m below the
    /// hull axis (calibrated; the paper's Fig. 1 is not available; see README, "Calibration").
    pub hinge_m: [f64; 3],
    /// Hinge position along the chord, as a fraction from the leading edge (–). Default 0
    /// (hinge at the leading edge, so the wing trails the flow like a weathervane).
    pub hinge_chord_fraction: f64,
    /// Centre of pressure along the chord, as a fraction from the leading edge (–).
    /// Default 0.25 (quarter chord, thin-aerofoil theory).
    pub pressure_centre_chord_fraction: f64,
}

impl WingParams {
    /// Every number of this section with its range (see [`Field`]).
    pub fn visit(
        &self,
        f: &mut dyn FnMut(Field) -> Result<(), ConfigError>,
    ) -> Result<(), ConfigError> {
        let w = self;
        f(Field::of(
            "wing.chord_m",
            w.chord_m,
            Range::above(0.0, 10.0),
        ))?;
        f(Field::of("wing.span_m", w.span_m, Range::above(0.0, 10.0)))?;
        f(Field::of(
            "wing.thickness_m",
            w.thickness_m,
            Range::above(0.0, 10.0),
        ))?;
        f(Field::of("wing.mass_kg", w.mass_kg, Range::above(0.0, 1e4)))?;
        f(Field::of(
            "wing.area_factor",
            w.area_factor,
            Range::closed(0.0, 100.0),
        ))?;
        for (i, v) in w.hinge_m.iter().enumerate() {
            f(Field::at("wing.hinge_m", i, *v, Range::closed(-10.0, 10.0)))?;
        }
        f(Field::of(
            "wing.hinge_chord_fraction",
            w.hinge_chord_fraction,
            Range::closed(0.0, 1.0),
        ))?;
        let cp = w.pressure_centre_chord_fraction;
        f(Field::of(
            "wing.pressure_centre_chord_fraction",
            cp,
            Range::closed(0.0, 1.0),
        ))?;
        Ok(())
    }
}

/// The hinge joints and their mechanical stops (paper §III; docs/model.md §4–5).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct JointParams {
    /// Viscous joint friction coefficient (N m s/rad): τ_f = −b q̇. Default 0.1 (paper §III).
    pub friction_n_m_s_rad: f64,
    /// L, the configured symmetric stop angle ±L (deg). Default 20 (paper §IV nominal).
    pub limit_deg: f64,
    /// Upper end of the commandable stop range [0, max] (deg). Default 70 (paper §III: "a range
    /// typically smaller than ±70 deg").
    pub limit_max_deg: f64,
    /// Rate at which an actuated stop moves toward its command (deg/s). Default 60
    /// (docs/model.md §5).
    pub limit_rate_deg_s: f64,
    /// k_s, stop spring stiffness outside the limit (N m/rad). Default 2000: penetration
    /// stays below 1° in the nominal sea (the largest hydrodynamic hinge torque is ≈ 10 N m).
    pub stop_stiffness_n_m_rad: f64,
    /// c_s, stop damping, acting only while the wing penetrates the stop (N m s/rad).
    /// Default 20 (about critical, 2√(k_s I) ≈ 18, for the wing alone about its hinge: the wing
    /// lands on the stop without bouncing, like a rubber stop). The stop never pulls: its
    /// torque is clamped to push the wing back inside.
    pub stop_damping_n_m_s_rad: f64,
    /// w, penetration over which the stop's stiffness ramps from 0 to k_s (deg). Default 0.5:
    /// a C² onset keeps RK4 fourth-order through contacts; past w the spring is linear.
    /// Range (0, 10].
    pub stop_transition_deg: f64,
}

impl JointParams {
    /// Every number of this section with its range (see [`Field`]).
    pub fn visit(
        &self,
        f: &mut dyn FnMut(Field) -> Result<(), ConfigError>,
    ) -> Result<(), ConfigError> {
        let j = self;
        f(Field::of(
            "joint.friction_n_m_s_rad",
            j.friction_n_m_s_rad,
            Range::closed(0.0, 1e4),
        ))?;
        f(Field::of(
            "joint.limit_deg",
            j.limit_deg,
            Range::closed(0.0, 90.0),
        ))?;
        f(Field::of(
            "joint.limit_max_deg",
            j.limit_max_deg,
            Range::closed(0.0, 90.0),
        ))?;
        f(Field::of(
            "joint.limit_rate_deg_s",
            j.limit_rate_deg_s,
            Range::above(0.0, 1e5),
        ))?;
        let k = j.stop_stiffness_n_m_rad;
        f(Field::of(
            "joint.stop_stiffness_n_m_rad",
            k,
            Range::above(0.0, 1e7),
        ))?;
        let c = j.stop_damping_n_m_s_rad;
        f(Field::of(
            "joint.stop_damping_n_m_s_rad",
            c,
            Range::closed(0.0, 1e5),
        ))?;
        f(Field::of(
            "joint.stop_transition_deg",
            j.stop_transition_deg,
            Range::above(0.0, 10.0),
        ))?;
        Ok(())
    }
}

/// The stern propeller (docs/model.md §5; not in the paper's passive runs).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PropellerParams {
    /// T_max, maximum thrust along +x_B (N). Default 2.0 (docs/model.md §5).
    pub max_thrust_n: f64,
    /// τ_T, first-order lag of the thrust toward its command (s). Default 0.3.
    pub time_constant_s: f64,
    /// Disk diameter for actuator-disk theory (m). Default 0.1 (docs/model.md §5).
    pub disk_diameter_m: f64,
    /// η_p, propulsive efficiency: electrical power = ideal power / η_p (–). Default 0.5.
    pub efficiency: f64,
    /// Point of application in the body frame (m). Default [−1.1, 0, 0] (the stern).
    pub position_m: [f64; 3],
}

impl PropellerParams {
    /// Every number of this section with its range (see [`Field`]).
    pub fn visit(
        &self,
        f: &mut dyn FnMut(Field) -> Result<(), ConfigError>,
    ) -> Result<(), ConfigError> {
        let p = self;
        f(Field::of(
            "propeller.max_thrust_n",
            p.max_thrust_n,
            Range::closed(0.0, 1e4),
        ))?;
        f(Field::of(
            "propeller.time_constant_s",
            p.time_constant_s,
            Range::above(0.0, 1e3),
        ))?;
        f(Field::of(
            "propeller.disk_diameter_m",
            p.disk_diameter_m,
            Range::above(0.0, 10.0),
        ))?;
        f(Field::of(
            "propeller.efficiency",
            p.efficiency,
            Range::closed(1e-3, 1.0),
        ))?;
        for (i, v) in p.position_m.iter().enumerate() {
            f(Field::at(
                "propeller.position_m",
                i,
                *v,
                Range::closed(-10.0, 10.0),
            ))?;
        }
        Ok(())
    }
}

/// The rudder (docs/model.md §4.1; not in the paper): a movable vertical foil at the stern,
/// its stock vertical (along z_B). A positive deflection δ swings the trailing edge to
/// starboard and turns the glider to starboard (yaw increasing). Its mass is taken as part
/// of the hull's (the hull mass derives from the reserve buoyancy, which is unchanged).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RudderParams {
    /// Whether the vehicle has a rudder. Default false (`default`, `paper-literal`); true in
    /// `stabilised`.
    pub enabled: bool,
    /// Chord (m). Default 0.3. Range (0, 2].
    pub chord_m: f64,
    /// Span, vertical (m). Default 0.3 (area 0.09 m²: sized in the README, "Course
    /// keeping"; smaller blades lose head and quartering seas, larger ones stall the same).
    /// Range (0, 2].
    pub span_m: f64,
    /// The stock at mid-span, body frame (m). Default [−1.4, 0, 0.45]: on a strut 0.3 m
    /// behind the stern, the blade 0.3–0.6 m below the hull axis, under the wave-orbital
    /// flow near the surface and beyond the wings' depth. Range [−10, 10] each.
    pub position_m: [f64; 3],
    /// Where the stock crosses the chord, as a fraction from the leading edge (–). Default
    /// 0.2 (a partly balanced blade: the quarter-chord centre of pressure just behind the
    /// stock, so the hinge torque is small). Range [0, 1].
    pub stock_chord_fraction: f64,
    /// δ_max, the largest deflection either way (deg). Default 35. Range (0, 60].
    pub max_deg: f64,
    /// The rate at which δ moves toward its command (deg/s). Default 30 (a small
    /// electric servo). Range (0, 360].
    pub rate_deg_s: f64,
    /// Actuator efficiency: electrical power = |hinge torque × δ̇| / η (–). Default 0.5.
    /// Range [1e-3, 1].
    pub actuator_efficiency: f64,
}

impl RudderParams {
    /// Every number of this section with its range (see [`Field`]).
    pub fn visit(
        &self,
        f: &mut dyn FnMut(Field) -> Result<(), ConfigError>,
    ) -> Result<(), ConfigError> {
        let r = self;
        f(Field::of(
            "rudder.chord_m",
            r.chord_m,
            Range::above(0.0, 2.0),
        ))?;
        f(Field::of("rudder.span_m", r.span_m, Range::above(0.0, 2.0)))?;
        for (i, v) in r.position_m.iter().enumerate() {
            f(Field::at(
                "rudder.position_m",
                i,
                *v,
                Range::closed(-10.0, 10.0),
            ))?;
        }
        let stock = r.stock_chord_fraction;
        f(Field::of(
            "rudder.stock_chord_fraction",
            stock,
            Range::closed(0.0, 1.0),
        ))?;
        f(Field::of(
            "rudder.max_deg",
            r.max_deg,
            Range::above(0.0, 60.0),
        ))?;
        f(Field::of(
            "rudder.rate_deg_s",
            r.rate_deg_s,
            Range::above(0.0, 360.0),
        ))?;
        let eta = r.actuator_efficiency;
        f(Field::of(
            "rudder.actuator_efficiency",
            eta,
            Range::closed(1e-3, 1.0),
        ))?;
        Ok(())
    }
}

/// A fixed vertical fin (docs/model.md §4.1; not in the paper), for studies of passive course
/// stability: the rudder's force law at zero deflection. Its mass is taken as the hull's.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FinParams {
    /// Whether the vehicle has a fin. Default false.
    pub enabled: bool,
    /// Chord (m). Default 0.2. Range (0, 2].
    pub chord_m: f64,
    /// Span, vertical (m). Default 0.2. Range (0, 2].
    pub span_m: f64,
    /// Its quarter-chord point at mid-span, body frame (m). Default [−0.95, 0, 0.2].
    /// Range [−10, 10] each.
    pub position_m: [f64; 3],
}

impl FinParams {
    /// Every number of this section with its range (see [`Field`]).
    pub fn visit(
        &self,
        f: &mut dyn FnMut(Field) -> Result<(), ConfigError>,
    ) -> Result<(), ConfigError> {
        let fin = self;
        f(Field::of(
            "fin.chord_m",
            fin.chord_m,
            Range::above(0.0, 2.0),
        ))?;
        f(Field::of("fin.span_m", fin.span_m, Range::above(0.0, 2.0)))?;
        for (i, v) in fin.position_m.iter().enumerate() {
            f(Field::at(
                "fin.position_m",
                i,
                *v,
                Range::closed(-10.0, 10.0),
            ))?;
        }
        Ok(())
    }
}

/// Everything that describes a simulated glider in its sea. Immutable during a rollout.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Config {
    /// The sea and the water.
    pub sea: SeaParams,
    /// The current.
    pub current: CurrentParams,
    /// The hull.
    pub hull: HullParams,
    /// The wings.
    pub wing: WingParams,
    /// The hinge joints and stops.
    pub joint: JointParams,
    /// The propeller.
    pub propeller: PropellerParams,
    /// The rudder.
    pub rudder: RudderParams,
    /// The fin.
    pub fin: FinParams,
}

impl SeaParams {
    /// The regular wave's wavenumber k (rad/m): as given, or ω_w²/g by dispersion.
    pub fn wavenumber(&self) -> f64 {
        match self.wavenumber_rad_m {
            Wavenumber::Explicit(k) => k,
            Wavenumber::Rule(WavenumberRule::Dispersion) => {
                self.frequency_rad_s * self.frequency_rad_s / self.gravity_m_s2
            }
        }
    }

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
                range: "(0, 4] when sea.amplitude_m > 0".into(),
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
                    range: "(0, 100] for a spectral sea (deep-water dispersion)".into(),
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

/// The most components a spectral sea may have.
pub const MAX_COMPONENTS: usize = 1024;

/// The steepest spectral sea accepted, 2π H_s / (g T_p²) (–): 1/7, the breaking limit of a
/// single wave (Michell 1893); real seas stay below about 1/15.
pub const MAX_STEEPNESS: f64 = 1.0 / 7.0;

/// The named presets.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Preset {
    /// The calibrated default (reproduces the paper's trends; docs/model.md §7).
    Default,
    /// The paper's numbers as printed.
    PaperLiteral,
    /// The calibrated default with a rudder (the vehicle of the course-keeping tasks).
    Stabilised,
}

impl Preset {
    /// All preset names, as accepted by [`Preset::from_name`].
    pub const NAMES: [&'static str; 3] = ["default", "paper-literal", "stabilised"];

    /// Looks a preset up by name.
    pub fn from_name(name: &str) -> Result<Self, ConfigError> {
        match name {
            "default" => Ok(Preset::Default),
            "paper-literal" => Ok(Preset::PaperLiteral),
            "stabilised" => Ok(Preset::Stabilised),
            other => Err(ConfigError::UnknownPreset {
                name: other.to_string(),
                known: Self::NAMES.join(", "),
            }),
        }
    }

    /// The preset's configuration.
    pub fn config(self) -> Config {
        match self {
            Preset::Default => Config::calibrated(),
            Preset::PaperLiteral => Config::paper_literal(),
            Preset::Stabilised => Config::stabilised(),
        }
    }
}

impl Default for Config {
    fn default() -> Self {
        Config::calibrated()
    }
}

impl Config {
    /// The calibrated default preset.
    pub fn calibrated() -> Self {
        Config {
            sea: SeaParams {
                kind: SeaKind::Regular,
                amplitude_m: 0.25,
                frequency_rad_s: 2.5,
                wavenumber_rad_m: Wavenumber::Explicit(0.6),
                phase_rad: 0.0,
                significant_height_m: 0.6,
                peak_period_s: 3.0,
                gamma: 3.3,
                components: 32,
                spreading_s: Spreading::Named(SpreadingRule::None),
                direction_deg: 0.0,
                seed: 0,
                density_kg_m3: 1025.0,
                gravity_m_s2: 9.81,
            },
            current: CurrentParams::NONE,
            hull: HullParams {
                semi_axes_m: [1.1, 0.08, 0.08],
                reserve_buoyancy_kg: 2.0,
                centre_of_gravity_m: [0.0, 0.0, 0.05],
                inertia_kg_m2: None,
                added_mass: [0.65, 28.76, 28.76, 0.0, 6.42, 6.42],
                linear_damping: [2.5, 15.0, 15.0, 5.0, 10.0, 10.0],
                quadratic_damping: [25.0, 325.0, 325.0, 10.0, 40.0, 40.0],
                buoyancy_model: BuoyancyModel::Plane,
                strip_slices: 40,
            },
            wing: WingParams {
                chord_m: 0.20,
                span_m: 0.45,
                thickness_m: 0.03,
                mass_kg: 3.0,
                area_factor: 1.0,
                hinge_m: [0.0, 0.305, 0.35],
                hinge_chord_fraction: 0.0,
                pressure_centre_chord_fraction: 0.25,
            },
            joint: JointParams {
                friction_n_m_s_rad: 0.1,
                limit_deg: 20.0,
                limit_max_deg: 70.0,
                limit_rate_deg_s: 60.0,
                stop_stiffness_n_m_rad: 2000.0,
                stop_damping_n_m_s_rad: 20.0,
                stop_transition_deg: 0.5,
            },
            propeller: PropellerParams {
                max_thrust_n: 2.0,
                time_constant_s: 0.3,
                disk_diameter_m: 0.1,
                efficiency: 0.5,
                position_m: [-1.1, 0.0, 0.0],
            },
            rudder: RudderParams {
                enabled: false,
                chord_m: 0.3,
                span_m: 0.3,
                position_m: [-1.4, 0.0, 0.45],
                stock_chord_fraction: 0.2,
                max_deg: 35.0,
                rate_deg_s: 30.0,
                actuator_efficiency: 0.5,
            },
            fin: FinParams {
                enabled: false,
                chord_m: 0.2,
                span_m: 0.2,
                position_m: [-0.95, 0.0, 0.2],
            },
        }
    }

    /// The calibrated vehicle with its rudder fitted: the vehicle of the course-keeping tasks.
    pub fn stabilised() -> Self {
        let mut c = Config::calibrated();
        c.rudder.enabled = true;
        c
    }

    /// The paper's numbers as printed: a 30 kg hull (reserve buoyancy ρV − 30 ≈ 0.226 kg),
    /// inertia diag(0.08, 7.3, 7.3) kg m², wings hinged just outboard of the hull at
    /// (0, ±0.305, 0).
    pub fn paper_literal() -> Self {
        let mut c = Config::calibrated();
        let [a, b, cc] = c.hull.semi_axes_m;
        let dry_volume = 4.0 / 3.0 * std::f64::consts::PI * a * b * cc;
        c.hull.reserve_buoyancy_kg = c.sea.density_kg_m3 * dry_volume - 30.0;
        c.hull.inertia_kg_m2 = Some([0.08, 7.3, 7.3]);
        c.wing.hinge_m = [0.0, 0.305, 0.0];
        c
    }

    /// A preset with a TOML table of overrides merged onto it (nested tables merge key by key).
    pub fn from_preset_with_overrides(
        preset: Preset,
        overrides: &toml::Table,
    ) -> Result<Self, ConfigError> {
        let mut base = toml::Table::try_from(preset.config()).map_err(|e| ConfigError::Parse {
            message: e.to_string(),
        })?;
        merge_tables(&mut base, overrides, "")?;
        Self::from_table(base)
    }

    /// Parses a TOML document. A top-level `preset = "name"` key selects the base preset
    /// (default `"default"`); every other key overrides it.
    pub fn from_toml_str(text: &str) -> Result<Self, ConfigError> {
        let mut table: toml::Table =
            text.parse()
                .map_err(|e: toml::de::Error| ConfigError::Parse {
                    message: e.to_string(),
                })?;
        Self::from_overrides(&mut table)
    }

    /// Like [`Config::from_toml_str`] for an already parsed table: an optional `preset` key
    /// picks the base, the rest overrides it.
    pub fn from_overrides(table: &mut toml::Table) -> Result<Self, ConfigError> {
        let preset = match table.remove("preset") {
            None => Preset::Default,
            Some(toml::Value::String(name)) => Preset::from_name(&name)?,
            Some(other) => {
                return Err(ConfigError::InvalidType {
                    field: "preset".into(),
                    expected: "a preset name string".into(),
                    got: other.type_str().into(),
                });
            }
        };
        Self::from_preset_with_overrides(preset, table)
    }

    fn from_table(table: toml::Table) -> Result<Self, ConfigError> {
        let value = toml::Value::Table(table);
        let config: Config = serde_path_to_error::deserialize(value).map_err(|e| {
            let field = e.path().to_string();
            ConfigError::Parse {
                message: format!("field `{field}`: {}", e.into_inner()),
            }
        })?;
        config.validate()?;
        Ok(config)
    }

    /// The configuration as a TOML table (all effective values).
    pub fn to_table(&self) -> toml::Table {
        toml::Table::try_from(self).expect("a Config always serialises")
    }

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

    /// Every number of the configuration with its declared range, section by section (see
    /// [`Field`]): what [`Config::validate`] checks one field at a time before the rules
    /// that tie fields together.
    pub fn visit(
        &self,
        f: &mut dyn FnMut(Field) -> Result<(), ConfigError>,
    ) -> Result<(), ConfigError> {
        self.sea.visit(f)?;
        self.current.visit(f)?;
        self.visit_vehicle(f)
    }

    fn visit_vehicle(
        &self,
        f: &mut dyn FnMut(Field) -> Result<(), ConfigError>,
    ) -> Result<(), ConfigError> {
        self.hull.visit(f)?;
        self.wing.visit(f)?;
        self.joint.visit(f)?;
        self.propeller.visit(f)?;
        self.rudder.visit(f)?;
        self.fin.visit(f)?;
        Ok(())
    }

    /// Every numeric field's name (array elements as `name[i]`) with its range.
    pub fn ranges() -> Vec<(String, Range)> {
        let mut out = Vec::new();
        let _ = Config::paper_literal().visit(&mut |field| {
            out.push((field.full_name(), field.range));
            Ok(())
        });
        out
    }

    /// Dry volume of the hull ellipsoid, 4/3 π a b c (m³).
    pub fn hull_dry_volume(&self) -> f64 {
        let [a, b, c] = self.hull.semi_axes_m;
        4.0 / 3.0 * std::f64::consts::PI * a * b * c
    }

    /// Hull mass m = ρ V_dry − reserve (kg).
    pub fn hull_mass(&self) -> f64 {
        self.sea.density_kg_m3 * self.hull_dry_volume() - self.hull.reserve_buoyancy_kg
    }
}

/// The values a numeric field accepts: [low, high], or (low, high] with an open lower end;
/// integers (counts, seeds) are whole numbers in [low, high].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Range {
    /// The lower end.
    pub low: f64,
    /// The upper end (always included).
    pub high: f64,
    /// True when `low` itself is excluded.
    pub low_open: bool,
    /// True for whole numbers.
    pub integer: bool,
}

impl Range {
    /// [low, high].
    pub const fn closed(low: f64, high: f64) -> Self {
        Range {
            low,
            high,
            low_open: false,
            integer: false,
        }
    }

    /// (low, high].
    pub const fn above(low: f64, high: f64) -> Self {
        Range {
            low,
            high,
            low_open: true,
            integer: false,
        }
    }

    /// The whole numbers in [low, high].
    pub const fn integer(low: f64, high: f64) -> Self {
        Range {
            low,
            high,
            low_open: false,
            integer: true,
        }
    }

    /// True when `value` is accepted (never for NaN).
    pub fn contains(&self, value: f64) -> bool {
        let above_low = if self.low_open {
            value > self.low
        } else {
            value >= self.low
        };
        above_low && value <= self.high
    }

    /// "[0, 1]" or "(0, 10]", with large ends in scientific notation.
    pub fn describe(&self) -> String {
        let number = |v: f64| {
            if v != 0.0 && (v.abs() >= 1e6 || v.abs() < 1e-3) {
                format!("{v:e}")
            } else {
                format!("{v}")
            }
        };
        let open = if self.low_open { "(" } else { "[" };
        format!("{open}{}, {}]", number(self.low), number(self.high))
    }
}

/// One numeric field as [`Config::visit`] reports it: its dotted name, the element of an
/// array, its value (`None` for an optional field that is absent) and its range.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Field {
    /// Dotted path, without the element index.
    pub name: &'static str,
    /// The element of an array field.
    pub index: Option<usize>,
    /// The value, if the field is present.
    pub value: Option<f64>,
    /// What it accepts.
    pub range: Range,
}

impl Field {
    fn of(name: &'static str, value: f64, range: Range) -> Self {
        Field {
            name,
            index: None,
            value: Some(value),
            range,
        }
    }

    fn maybe(name: &'static str, value: Option<f64>, range: Range) -> Self {
        Field {
            name,
            index: None,
            value,
            range,
        }
    }

    fn at(name: &'static str, index: usize, value: f64, range: Range) -> Self {
        Field {
            name,
            index: Some(index),
            value: Some(value),
            range,
        }
    }

    /// `name` or `name[i]`.
    pub fn full_name(&self) -> String {
        match self.index {
            Some(i) => format!("{}[{i}]", self.name),
            None => self.name.to_string(),
        }
    }
}

/// The one checker: every field a visit reports must be finite and inside its range. Only a
/// bad field allocates (its error message).
fn check_fields(
    visit: impl FnOnce(&mut dyn FnMut(Field) -> Result<(), ConfigError>) -> Result<(), ConfigError>,
) -> Result<(), ConfigError> {
    visit(&mut |field| {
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

/// Merges `overrides` into `base`, table by table; a key absent from `base` is an error that
/// names the full dotted path.
fn merge_tables(
    base: &mut toml::Table,
    overrides: &toml::Table,
    prefix: &str,
) -> Result<(), ConfigError> {
    for (key, value) in overrides {
        let path = if prefix.is_empty() {
            key.clone()
        } else {
            format!("{prefix}.{key}")
        };
        match (base.get_mut(key), value) {
            (Some(toml::Value::Table(b)), toml::Value::Table(o)) => merge_tables(b, o, &path)?,
            (Some(toml::Value::Table(_)), other) => {
                return Err(ConfigError::InvalidType {
                    field: path,
                    expected: "a table".into(),
                    got: other.type_str().into(),
                });
            }
            (Some(slot), v) => *slot = coerce_like(slot, v.clone()),
            (None, v) if is_optional_field(&path) => {
                base.insert(key.clone(), v.clone());
            }
            (None, _) => {
                let known = base.keys().cloned().collect::<Vec<_>>().join(", ");
                return Err(ConfigError::UnknownField { field: path, known });
            }
        }
    }
    Ok(())
}

/// Optional fields that a preset may leave out of its table.
fn is_optional_field(path: &str) -> bool {
    path == "hull.inertia_kg_m2"
}

/// An integer written where the preset holds a float (a Python `20` for `limit_deg`) is taken
/// as that float; everything else is left for serde to judge.
fn coerce_like(slot: &toml::Value, value: toml::Value) -> toml::Value {
    match (slot, value) {
        (toml::Value::Float(_), toml::Value::Integer(i)) => toml::Value::Float(i as f64),
        (toml::Value::Array(template), toml::Value::Array(items)) => {
            let float_array = template.iter().all(|v| v.is_float());
            toml::Value::Array(
                items
                    .into_iter()
                    .map(|v| match v {
                        toml::Value::Integer(i) if float_array => toml::Value::Float(i as f64),
                        other => other,
                    })
                    .collect(),
            )
        }
        (_, v) => v,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every numeric leaf of a table, arrays element by element, as dotted names.
    fn numeric_leaves(table: &toml::Table, prefix: &str, out: &mut Vec<String>) {
        for (key, value) in table {
            let name = format!("{prefix}{key}");
            match value {
                toml::Value::Table(t) => numeric_leaves(t, &format!("{name}."), out),
                toml::Value::Array(items) => {
                    for (i, item) in items.iter().enumerate() {
                        if item.is_float() || item.is_integer() {
                            out.push(format!("{name}[{i}]"));
                        }
                    }
                }
                v if v.is_float() || v.is_integer() => out.push(name),
                _ => {}
            }
        }
    }

    #[test]
    fn every_numeric_field_has_a_range_and_every_range_a_field() {
        let ranges: std::collections::BTreeSet<String> =
            Config::ranges().into_iter().map(|(name, _)| name).collect();
        let mut leaves = Vec::new();
        numeric_leaves(&Config::paper_literal().to_table(), "", &mut leaves);
        let mut spectral = Config::stabilised();
        spectral.sea.spreading_s = Spreading::CosTwoS(2.0);
        numeric_leaves(&spectral.to_table(), "", &mut leaves);
        let leaves: std::collections::BTreeSet<String> = leaves.into_iter().collect();
        let missing: Vec<_> = leaves.difference(&ranges).collect();
        assert!(
            missing.is_empty(),
            "fields without a declared range: {missing:?}"
        );
        let stale: Vec<_> = ranges.difference(&leaves).collect();
        assert!(stale.is_empty(), "ranges without a field: {stale:?}");
    }

    #[test]
    fn every_field_refuses_nan_infinities_and_values_beyond_its_range() {
        let base = Config::paper_literal().to_table();
        let mut tried = 0;
        for (name, range) in Config::ranges() {
            let step = if range.integer {
                1.0
            } else {
                (range.high - range.low).abs().max(1.0) * 1e-3
            };
            let below = if range.low_open {
                range.low
            } else {
                range.low - step
            };
            let mut bad = vec![below, range.high + step];
            if !range.integer {
                bad.extend([f64::NAN, f64::INFINITY, f64::NEG_INFINITY]);
            }
            for value in bad {
                let (path, index) = match name.find('[') {
                    Some(i) => (
                        &name[..i],
                        name[i + 1..name.len() - 1].parse::<usize>().ok(),
                    ),
                    None => (name.as_str(), None),
                };
                let (section, key) = path.split_once('.').unwrap();
                let mut table = base.clone();
                let slot = table[section].as_table_mut().unwrap();
                let number = if range.integer && value.abs() < 9e18 {
                    toml::Value::Integer(value as i64)
                } else {
                    toml::Value::Float(value)
                };
                match index {
                    Some(i) => slot.get_mut(key).unwrap().as_array_mut().unwrap()[i] = number,
                    None => {
                        slot.insert(key.to_string(), number);
                    }
                }
                let err = Config::from_preset_with_overrides(Preset::Default, &table)
                    .expect_err(&format!("{name} = {value} was accepted"));
                assert!(err.to_string().contains(path), "{name} = {value}: {err}");
                tried += 1;
            }
        }
        assert!(tried > 300, "{tried}");
    }

    #[test]
    fn presets_validate() {
        Config::calibrated().validate().unwrap();
        Config::paper_literal().validate().unwrap();
    }

    #[test]
    fn paper_literal_hull_is_thirty_kg() {
        let c = Config::paper_literal();
        assert!((c.hull_mass() - 30.0).abs() < 1e-9);
        // The paper's "≈0.3 kg" of positive buoyancy is ρ V_dry − 30 = 0.226 kg.
        assert!((c.hull.reserve_buoyancy_kg - 0.2262).abs() < 1e-3);
    }

    #[test]
    fn unknown_key_names_the_path() {
        let err = Config::from_toml_str("[wing]\nchrod_m = 0.3\n").unwrap_err();
        let text = err.to_string();
        assert!(text.contains("wing.chrod_m"), "{text}");
        assert!(matches!(err, ConfigError::UnknownField { .. }));
    }

    #[test]
    fn negative_mass_and_zero_chord_and_nan_name_the_field() {
        let e = Config::from_toml_str("[wing]\nmass_kg = -1.0\n").unwrap_err();
        assert!(matches!(&e, ConfigError::OutOfRange { field, .. } if field == "wing.mass_kg"));
        let e = Config::from_toml_str("[wing]\nchord_m = 0.0\n").unwrap_err();
        assert!(matches!(&e, ConfigError::OutOfRange { field, .. } if field == "wing.chord_m"));
        let e = Config::from_toml_str("[sea]\namplitude_m = nan\n").unwrap_err();
        assert!(matches!(&e, ConfigError::NotFinite { field, .. } if field == "sea.amplitude_m"));
    }

    #[test]
    fn wrong_type_names_the_field() {
        let e = Config::from_toml_str("[joint]\nlimit_deg = \"twenty\"\n").unwrap_err();
        assert!(e.to_string().contains("joint.limit_deg"), "{e}");
    }

    #[test]
    fn overrides_merge_and_integers_become_floats() {
        let c = Config::from_toml_str(
            "preset = \"paper-literal\"\n[joint]\nlimit_deg = 45\n[sea]\nwavenumber_rad_m = \"dispersion\"\n",
        )
        .unwrap();
        assert_eq!(c.joint.limit_deg, 45.0);
        assert_eq!(c.hull.inertia_kg_m2, Some([0.08, 7.3, 7.3]));
        assert_eq!(
            c.sea.wavenumber_rad_m,
            Wavenumber::Rule(WavenumberRule::Dispersion)
        );
    }

    #[test]
    fn round_trips_through_toml() {
        let c = Config::paper_literal();
        let text = toml::to_string(&c).unwrap();
        assert_eq!(
            Config::from_toml_str(&format!("preset = \"default\"\n{text}")).unwrap(),
            c
        );
    }
}
