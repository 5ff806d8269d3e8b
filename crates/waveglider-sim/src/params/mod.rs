//! Parameters of the vehicle and the sea: plain serde data, validated once.
//!
//! One table declares every field: its symbol, unit, default, range and source are written
//! once, in [`schema`], which generates the section structs, their docs, their defaults and
//! the range visitor. SI units throughout, except angles at the user-facing edge, which are in
//! degrees and say so in their name (`*_deg`). A [`Config`] is immutable during a rollout;
//! [`crate::model::Model`] derives everything the physics needs from it once.
//!
//! Three named presets exist (see [`Preset`]), each a TOML file in `params/presets/` read by
//! the same code as a user's config file:
//! - `default`: the table's defaults, the calibrated vehicle that reproduces the paper's case
//!   studies (reserve buoyancy 2.0 kg, wings on a link 0.35 m below the hull axis; see
//!   [`HullParams`] and [`WingParams`] for the reasoning);
//! - `paper-literal`: the paper's numbers as printed (30 kg hull, ≈0.23 kg reserve,
//!   inertia diag(0.08, 7.3, 7.3) kg m²);
//! - `stabilised`: the default vehicle with its rudder fitted.
//!
//! Overrides come as a TOML table (from a file or a Python dict) merged onto a preset
//! ([`overrides`]); unknown keys, wrong types and out-of-range values are [`ConfigError`]s
//! that name the field ([`validate`]).

use std::sync::OnceLock;

use serde::{Deserialize, Serialize};

use crate::error::ConfigError;

pub mod overrides;
pub mod schema;
pub mod validate;

pub use schema::{
    CurrentParams, Field, FinParams, HullParams, IntegratorParams, JointParams, PropellerParams,
    Range, RudderParams, SeaParams, Spec, Visitor, WingParams,
};

/// The most components a spectral sea may have.
pub const MAX_COMPONENTS: usize = 1024;

/// The steepest spectral sea accepted, 2π H_s / (g T_p²) (–): 1/7, the breaking limit of a
/// single wave (Michell 1893); real seas stay below about 1/15. The one owner of this limit:
/// the env's sea draws check against it too.
pub const MAX_STEEPNESS: f64 = 1.0 / 7.0;

/// The most substeps `integrator.max_stop_substeps` allows.
pub const MAX_STOP_SUBSTEPS: usize = 1024;

/// Which integrator the physics step uses (docs/model.md, "Integrators").
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum IntegratorMethod {
    /// Classical fourth-order Runge–Kutta on the whole vector field (written `"rk4"`).
    #[default]
    Rk4,
    /// Strang splitting (written `"rk4-split"`): half a step of the stops' spring–damper
    /// (RK4 substeps), one RK4 step of everything else, another half step of the stops.
    /// Second order; stable up to the slow modes' RK4 bound.
    Rk4Split,
}

impl IntegratorMethod {
    /// The names accepted in a config.
    pub const NAMES: [&'static str; 2] = ["rk4", "rk4-split"];

    /// The config name.
    pub fn as_str(self) -> &'static str {
        Self::NAMES[self as usize]
    }
}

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

/// How the orbital velocity's depth attenuation is taken above the mean level (docs/model.md
/// §2.3).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum Stretching {
    /// The paper's choice (it is silent there): e^{−k max(z, 0)}, the attenuation clamped at
    /// its z = 0 value inside a crest.
    #[default]
    Clamp,
    /// Wheeler (1970): the depth measured from the instantaneous surface, e^{−k max(z − h, 0)}
    /// (deep water), so the surface always carries the linear surface velocity.
    Wheeler,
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

/// How a spectral sea's sum over its components is evaluated (docs/model.md §2,
/// "Summation").
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum Summation {
    /// Every sample sums every component afresh (one sin/cos pair and one exp each).
    #[default]
    Direct,
    /// Each probe of the vehicle keeps its components' phasors and depth factors and advances
    /// them to the next sample by small rotations, resynchronising with the direct sum at
    /// least every few samples; within a stated bound of the direct sum.
    Incremental,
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
    /// A long-crested sea (`"none"`).
    pub const LONG_CRESTED: Spreading = Spreading::Named(SpreadingRule::None);

    /// The s of cos-2s, or `None` for a long-crested sea.
    pub fn s(self) -> Option<f64> {
        match self {
            Spreading::CosTwoS(s) => Some(s),
            Spreading::Named(SpreadingRule::None) => None,
        }
    }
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
}

impl CurrentParams {
    /// No current.
    pub const NONE: CurrentParams = CurrentParams {
        speed_m_s: 0.0,
        direction_deg: 0.0,
    };
}

/// Everything that describes a simulated glider in its sea. Immutable during a rollout.
/// [`Default`] is the table's defaults, the `default` preset.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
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
    /// The integrator (absent in a file: the default, RK4).
    #[serde(default)]
    pub integrator: IntegratorParams,
}

impl Config {
    /// Every section's rows, in the order of the sections and of [`Config::visit`].
    pub const SECTIONS: [&'static [Spec]; 9] = [
        SeaParams::SPECS,
        CurrentParams::SPECS,
        HullParams::SPECS,
        WingParams::SPECS,
        JointParams::SPECS,
        PropellerParams::SPECS,
        RudderParams::SPECS,
        FinParams::SPECS,
        IntegratorParams::SPECS,
    ];

    /// Every row of the field table, section by section.
    pub fn specs() -> impl Iterator<Item = &'static Spec> {
        Self::SECTIONS.into_iter().flatten()
    }

    /// The row of the field `name` (dotted, `section.key`), if the table declares it.
    pub fn spec(name: &str) -> Option<&'static Spec> {
        Self::specs().find(|s| s.name == name)
    }

    /// Every numeric field's name (array elements as `name[i]`) with its range, from the
    /// table, in the order [`Config::visit`] reports them.
    pub fn ranges() -> Vec<(String, Range)> {
        let mut out = Vec::new();
        for spec in Self::specs() {
            let Some(range) = spec.range else { continue };
            match spec.elements {
                None => out.push((spec.name.to_string(), range)),
                Some(n) => out.extend((0..n).map(|i| (format!("{}[{i}]", spec.name), range))),
            }
        }
        out
    }

    /// Every number of the configuration with its declared range, section by section (see
    /// [`Field`]): what [`Config::validate`] checks one field at a time before the rules
    /// that tie fields together.
    pub fn visit(&self, f: Visitor<'_>) -> Result<(), ConfigError> {
        self.sea.visit(f)?;
        self.current.visit(f)?;
        self.visit_vehicle(f)
    }

    /// Every section but the sea and the current: the vehicle's, then the integrator's.
    fn visit_vehicle(&self, f: Visitor<'_>) -> Result<(), ConfigError> {
        self.hull.visit(f)?;
        self.wing.visit(f)?;
        self.joint.visit(f)?;
        self.propeller.visit(f)?;
        self.rudder.visit(f)?;
        self.fin.visit(f)?;
        self.integrator.visit(f)?;
        Ok(())
    }

    /// The calibrated default preset.
    pub fn calibrated() -> Self {
        Preset::Default.config()
    }

    /// The calibrated vehicle with its rudder fitted: the vehicle of the course-keeping tasks.
    pub fn stabilised() -> Self {
        Preset::Stabilised.config()
    }

    /// The paper's numbers as printed: a 30 kg hull (reserve buoyancy ρV − 30 ≈ 0.226 kg),
    /// inertia diag(0.08, 7.3, 7.3) kg m², wings hinged just outboard of the hull at
    /// (0, ±0.305, 0).
    pub fn paper_literal() -> Self {
        Preset::PaperLiteral.config()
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

/// The named presets.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Preset {
    /// The calibrated default (reproduces the paper's trends; docs/model.md §7).
    Default,
    /// The paper's numbers as printed.
    PaperLiteral,
    /// The calibrated default with a rudder (the vehicle of the course-keeping tasks).
    Stabilised,
    /// `stabilised` on the fast numerics: the `rk4-split` integrator and the incremental
    /// sea sum (the vehicle of the fast ids).
    StabilisedFast,
}

impl Preset {
    /// Every preset, in the order of [`Preset::NAMES`].
    pub const ALL: [Preset; 4] = [
        Preset::Default,
        Preset::PaperLiteral,
        Preset::Stabilised,
        Preset::StabilisedFast,
    ];

    /// All preset names, as accepted by [`Preset::from_name`].
    pub const NAMES: [&'static str; 4] =
        ["default", "paper-literal", "stabilised", "stabilised-fast"];

    /// The preset files, in the order of [`Preset::NAMES`].
    const FILES: [&'static str; 4] = [
        include_str!("presets/default.toml"),
        include_str!("presets/paper-literal.toml"),
        include_str!("presets/stabilised.toml"),
        include_str!("presets/stabilised-fast.toml"),
    ];

    /// Looks a preset up by name.
    pub fn from_name(name: &str) -> Result<Self, ConfigError> {
        match Self::NAMES.iter().position(|n| *n == name) {
            Some(i) => Ok(Self::ALL[i]),
            None => Err(ConfigError::UnknownPreset {
                name: name.to_string(),
                known: Self::NAMES.join(", "),
            }),
        }
    }

    /// The preset's name.
    pub fn name(self) -> &'static str {
        Self::NAMES[self as usize]
    }

    /// The preset's file, `params/presets/<name>.toml`.
    pub fn toml(self) -> &'static str {
        Self::FILES[self as usize]
    }

    /// The preset's configuration: its file read once, as a user's file is read, and
    /// copied out. `default` is overrides onto the table's defaults, every other preset
    /// overrides onto `default`.
    pub fn config(self) -> Config {
        static LOADED: [OnceLock<Config>; Preset::ALL.len()] =
            [const { OnceLock::new() }; Preset::ALL.len()];
        LOADED[self as usize]
            .get_or_init(|| {
                let base = match self {
                    Preset::Default => Config::default(),
                    _ => Preset::Default.config(),
                };
                overrides::parse(self.toml())
                    .and_then(|table| overrides::apply(&base, &table))
                    .unwrap_or_else(|e| panic!("the built-in preset `{}`: {e}", self.name()))
            })
            .clone()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// FNV-1a over every bit of a configuration: its Debug text (every f64 printed so that it
    /// reads back to the same bits, −0 included) and every visited number's bits.
    fn fingerprint(c: &Config) -> u64 {
        fingerprint_of(c, |text| text, |_| true)
    }

    /// The fields added with the physics options (docs/model.md §2.3, §3.4, §4.3), as their
    /// Debug text at the off value and their visited names.
    const OPTION_FIELDS_TEXT: [&str; 3] = [
        ", stretching: Clamp",
        ", froude_krylov: false",
        ", added_mass_factor: 0.0",
    ];

    /// [`fingerprint`] of the configuration without the option fields: what it was before
    /// they were added.
    fn fingerprint_before_the_options(c: &Config) -> u64 {
        fingerprint_of(
            c,
            |text| {
                let mut t = text;
                for f in OPTION_FIELDS_TEXT {
                    assert_eq!(t.matches(f).count(), 1, "{f}");
                    t = t.replacen(f, "", 1);
                }
                t
            },
            |name| name != "wing.added_mass_factor",
        )
    }

    fn fingerprint_of(
        c: &Config,
        text: impl Fn(String) -> String,
        keep: impl Fn(&str) -> bool,
    ) -> u64 {
        let mut h: u64 = 0xcbf2_9ce4_8422_2325;
        let mut eat = |bytes: &[u8]| {
            for b in bytes {
                h = (h ^ u64::from(*b)).wrapping_mul(0x0100_0000_01b3);
            }
        };
        // The sections the literals had, as `{c:?}` wrote them before the integrator section
        // came (every preset's integrator is the default: see the test below); fields added
        // to them since at their defaults (the old behaviour) are left out of the text, so the
        // fingerprints still pin every old value.
        let Config {
            sea,
            current,
            hull,
            wing,
            joint,
            propeller,
            rudder,
            fin,
            integrator: _,
        } = c;
        eat(text(
            format!(
                "Config {{ sea: {sea:?}, current: {current:?}, hull: {hull:?}, wing: {wing:?}, \
                 joint: {joint:?}, propeller: {propeller:?}, rudder: {rudder:?}, fin: {fin:?} }}"
            )
            .replace(ADDED_AT_DEFAULT, ""),
        )
        .as_bytes());
        let mut bits = Vec::new();
        c.visit(&mut |f| {
            if keep(f.name) && !f.name.starts_with("integrator.") {
                bits.push((f.full_name(), f.value.map(f64::to_bits)));
            }
            Ok(())
        })
        .unwrap();
        for (name, v) in bits {
            eat(name.as_bytes());
            eat(&v.map_or([0xff; 8], u64::to_le_bytes));
        }
        h
    }

    /// The Debug text of the fields added since the fingerprints were taken, at their
    /// defaults (the sea's summation).
    const ADDED_AT_DEFAULT: &str = "summation: Direct, ";

    /// The presets' fingerprints before the physics options were added, taken from the
    /// literal functions the preset files replaced.
    const FINGERPRINTS_BEFORE_THE_OPTIONS: [(Preset, u64); 3] = [
        (Preset::Default, 0x413f_85de_3841_8ad4),
        (Preset::PaperLiteral, 0xd7f4_29af_e23f_1677),
        (Preset::Stabilised, 0x2a44_0ac2_8318_cbfd),
    ];

    #[test]
    fn presets_without_the_option_fields_are_bitwise_what_they_were() {
        for (preset, expected) in FINGERPRINTS_BEFORE_THE_OPTIONS {
            assert_eq!(
                fingerprint_before_the_options(&preset.config()),
                expected,
                "{preset:?}"
            );
        }
    }

    /// The presets' fingerprints, with the option fields (off).
    const FINGERPRINTS: [(Preset, u64); 3] = [
        (Preset::Default, 0x586e_d962_2ecd_7c03),
        (Preset::PaperLiteral, 0x8029_7ebf_68e9_4230),
        (Preset::Stabilised, 0xe648_4670_f7e1_eae8),
    ];

    #[test]
    fn presets_are_bitwise_the_literals_they_replaced() {
        for (preset, expected) in FINGERPRINTS {
            assert_eq!(fingerprint(&preset.config()), expected, "{preset:?}");
            // The section the literals had not: RK4 with the table's defaults.
            assert_eq!(preset.config().integrator, IntegratorParams::DEFAULT);
        }
        assert_eq!(IntegratorParams::DEFAULT.method, IntegratorMethod::Rk4);
        assert_eq!(Config::default().integrator, IntegratorParams::DEFAULT);
        assert_eq!(fingerprint(&Config::default()), FINGERPRINTS[0].1);
        assert_eq!(fingerprint(&Config::calibrated()), FINGERPRINTS[0].1);
        assert_eq!(fingerprint(&Config::paper_literal()), FINGERPRINTS[1].1);
        assert_eq!(fingerprint(&Config::stabilised()), FINGERPRINTS[2].1);
        // The fingerprint sees a single bit.
        let mut c = Config::default();
        c.sea.gravity_m_s2 = f64::from_bits(c.sea.gravity_m_s2.to_bits() + 1);
        assert_ne!(fingerprint(&c), FINGERPRINTS[0].1);
        let mut c = Config::default();
        c.hull.centre_of_gravity_m[0] = -0.0;
        assert_ne!(fingerprint(&c), FINGERPRINTS[0].1);
        // An added field away from its default is seen too.
        let mut c = Config::default();
        assert!(format!("{c:?}").contains(ADDED_AT_DEFAULT));
        c.sea.summation = Summation::Incremental;
        assert_ne!(fingerprint(&c), FINGERPRINTS[0].1);
    }

    #[test]
    fn every_preset_file_read_as_a_user_file_gives_the_preset() {
        assert_eq!(Preset::ALL.len(), Preset::NAMES.len());
        for preset in Preset::ALL {
            assert_eq!(Preset::from_name(preset.name()).unwrap(), preset);
            let read = Config::from_toml_str(preset.toml()).unwrap();
            assert_eq!(
                fingerprint(&read),
                fingerprint(&preset.config()),
                "{preset:?}"
            );
        }
        assert!(Preset::from_name("calibrated").is_err());
    }

    #[test]
    fn paper_literal_reserve_is_rho_v_minus_thirty_to_the_bit() {
        let c = Config::paper_literal();
        let reserve = c.sea.density_kg_m3 * c.hull_dry_volume() - 30.0;
        assert_eq!(c.hull.reserve_buoyancy_kg.to_bits(), reserve.to_bits());
    }

    #[test]
    fn ranges_from_the_table_are_what_the_visit_reports() {
        let mut visited = Vec::new();
        Config::paper_literal()
            .visit(&mut |field| {
                visited.push((field.full_name(), field.range));
                Ok(())
            })
            .unwrap();
        assert_eq!(Config::ranges(), visited);
        // 82 before the wings' added mass and the integrator's substep limit.
        assert_eq!(visited.len(), 84);
    }

    #[test]
    fn every_row_is_complete_and_named_once() {
        let mut names = std::collections::BTreeSet::new();
        for spec in Config::specs() {
            assert!(names.insert(spec.name), "{} twice", spec.name);
            assert!(!spec.what.is_empty() && !spec.source.is_empty(), "{spec:?}");
            assert!(!spec.default.is_empty(), "{spec:?}");
            // A number has a unit; a name or a switch has none.
            assert_eq!(spec.unit.is_empty(), spec.range.is_none(), "{spec:?}");
            let (section, key) = spec.name.split_once('.').unwrap();
            let table = Config::paper_literal().to_table();
            assert!(
                table[section].as_table().unwrap().contains_key(key),
                "{spec:?}"
            );
        }
        let inertia = Config::spec("hull.inertia_kg_m2").unwrap();
        assert_eq!(inertia.elements, Some(3));
        assert_eq!(inertia.symbol, "(I_xx, I_yy, I_zz)");
        assert_eq!(
            Config::spec("sea.components").unwrap().range.unwrap().high,
            1024.0
        );
        assert!(Config::spec("sea.kind").unwrap().range.is_none());
        assert!(Config::spec("sea.nothing").is_none());
    }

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
