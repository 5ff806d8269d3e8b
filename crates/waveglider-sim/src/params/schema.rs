//! The field table: every parameter's name, symbol, unit, default, range and source, written
//! once.
//!
//! `parameters!` turns one section's table into
//! - the struct, each field's doc comment generated from its row ("symbol, what (unit).
//!   Default `…` (source). Range …." and any prose written above the row);
//! - `DEFAULT` and [`Default`]: the table's defaults (the `default` preset);
//! - `SPECS`: the rows as data ([`Spec`]), which [`Config::ranges`](super::Config::ranges)
//!   and the Python `config_ranges()` read;
//! - `visit`: every number with its range, in table order (see [`Field`]), which the one
//!   checker ([`super::validate`]) applies.
//!
//! A row reads
//!
//! ```text
//! /// Prose, if any.
//! amplitude_m: f64 {
//!     symbol: "A",                        // optional
//!     what: "regular wave amplitude",
//!     unit: "m",                          // optional (absent for names and switches)
//!     default: 0.25,
//!     range: closed(0.0, 1.0),            // closed, above (open low end), integer, or none
//!     source: "paper §IV nominal case",
//! }
//! ```
//!
//! `integer(lo, hi)` takes whole-number bounds (a `usize` or `i64` constant is fine); `none`
//! marks a field that holds no number (a name or a switch). Arrays and optional arrays apply
//! the range to each element.

use serde::{Deserialize, Serialize};

use super::{
    BuoyancyModel, IntegratorMethod, MAX_COMPONENTS, MAX_STOP_SUBSTEPS, SeaKind, Spreading,
    Stretching, Summation, Wavenumber,
};
use crate::error::ConfigError;

/// One row of the field table, as data.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Spec {
    /// Dotted name, `section.key`.
    pub name: &'static str,
    /// Its symbol in the paper or docs/model.md (empty when it has none).
    pub symbol: &'static str,
    /// What it is, in words.
    pub what: &'static str,
    /// Its unit (`–` for a pure number; empty for a name or a switch).
    pub unit: &'static str,
    /// The default as the table writes it.
    pub default: &'static str,
    /// The range of each of its numbers; `None` for a name or a switch.
    pub range: Option<Range>,
    /// Where the default comes from.
    pub source: &'static str,
    /// How many numbers an array holds; `None` for a single value.
    pub elements: Option<usize>,
}

/// The [low, high] of the row `name` (`section.key`) of `specs`, at compile time: for the
/// constants other crates derive from the table (a missing row or range fails the build).
pub const fn range_of(specs: &[Spec], name: &str) -> [f64; 2] {
    let mut i = 0;
    while i < specs.len() {
        if same(specs[i].name, name) {
            match specs[i].range {
                Some(r) => return [r.low, r.high],
                None => panic!("the row has no range"),
            }
        }
        i += 1;
    }
    panic!("no row of that name")
}

/// `a == b`, in a constant context.
const fn same(a: &str, b: &str) -> bool {
    let (a, b) = (a.as_bytes(), b.as_bytes());
    if a.len() != b.len() {
        return false;
    }
    let mut i = 0;
    while i < a.len() {
        if a[i] != b[i] {
            return false;
        }
        i += 1;
    }
    true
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

/// One numeric field as a `visit` reports it: its dotted name, the element of an array, its
/// value (`None` for an optional field that is absent) and its range.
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

/// A visitor's callback: one [`Field`] at a time, stopping at the first error.
pub type Visitor<'a> = &'a mut dyn FnMut(Field) -> Result<(), ConfigError>;

/// A field type that holds numbers: how many, and how each is reported to a visitor.
pub(crate) trait Numbers {
    /// How many numbers an array holds; `None` for a single value.
    const ELEMENTS: Option<usize>;

    /// Reports every number to `f` under `name` with `range`.
    fn visit_numbers(
        &self,
        name: &'static str,
        range: Range,
        f: Visitor<'_>,
    ) -> Result<(), ConfigError>;
}

impl Numbers for f64 {
    const ELEMENTS: Option<usize> = None;
    fn visit_numbers(
        &self,
        name: &'static str,
        range: Range,
        f: Visitor<'_>,
    ) -> Result<(), ConfigError> {
        f(Field::of(name, *self, range))
    }
}

impl Numbers for usize {
    const ELEMENTS: Option<usize> = None;
    fn visit_numbers(
        &self,
        name: &'static str,
        range: Range,
        f: Visitor<'_>,
    ) -> Result<(), ConfigError> {
        f(Field::of(name, *self as f64, range))
    }
}

impl Numbers for u64 {
    const ELEMENTS: Option<usize> = None;
    fn visit_numbers(
        &self,
        name: &'static str,
        range: Range,
        f: Visitor<'_>,
    ) -> Result<(), ConfigError> {
        f(Field::of(name, *self as f64, range))
    }
}

impl<const N: usize> Numbers for [f64; N] {
    const ELEMENTS: Option<usize> = Some(N);
    fn visit_numbers(
        &self,
        name: &'static str,
        range: Range,
        f: Visitor<'_>,
    ) -> Result<(), ConfigError> {
        for (i, v) in self.iter().enumerate() {
            f(Field::at(name, i, *v, range))?;
        }
        Ok(())
    }
}

/// An optional array: every element reported, absent (`value: None`) when the array is.
impl<const N: usize> Numbers for Option<[f64; N]> {
    const ELEMENTS: Option<usize> = Some(N);
    fn visit_numbers(
        &self,
        name: &'static str,
        range: Range,
        f: Visitor<'_>,
    ) -> Result<(), ConfigError> {
        for i in 0..N {
            let v = self.map(|values| values[i]);
            f(Field {
                index: Some(i),
                ..Field::maybe(name, v, range)
            })?;
        }
        Ok(())
    }
}

/// An explicit wavenumber is ranged; `"dispersion"` is reported absent.
impl Numbers for Wavenumber {
    const ELEMENTS: Option<usize> = None;
    fn visit_numbers(
        &self,
        name: &'static str,
        range: Range,
        f: Visitor<'_>,
    ) -> Result<(), ConfigError> {
        let explicit_k = match *self {
            Wavenumber::Explicit(k) => Some(k),
            Wavenumber::Rule(_) => None,
        };
        f(Field::maybe(name, explicit_k, range))
    }
}

/// The s of cos-2s is ranged; `"none"` is reported absent.
impl Numbers for Spreading {
    const ELEMENTS: Option<usize> = None;
    fn visit_numbers(
        &self,
        name: &'static str,
        range: Range,
        f: Visitor<'_>,
    ) -> Result<(), ConfigError> {
        f(Field::maybe(name, self.s(), range))
    }
}

/// A row's range as a `Range`.
macro_rules! range_expr {
    (integer($lo:expr, $hi:expr)) => {
        Range::integer($lo as f64, $hi as f64)
    };
    ($kind:ident($lo:expr, $hi:expr)) => {
        Range::$kind($lo, $hi)
    };
}

/// A row's range as an `Option<Range>` (`None` for `none`).
macro_rules! range_value {
    (none) => {
        None
    };
    ($kind:ident($lo:expr, $hi:expr)) => {
        Some(range_expr!($kind($lo, $hi)))
    };
}

/// A row's range as doc text.
macro_rules! range_doc {
    (none) => {
        ""
    };
    (closed($lo:expr, $hi:expr)) => {
        concat!(" Range [", stringify!($lo), ", ", stringify!($hi), "].")
    };
    (above($lo:expr, $hi:expr)) => {
        concat!(" Range (", stringify!($lo), ", ", stringify!($hi), "].")
    };
    (integer($lo:expr, $hi:expr)) => {
        concat!(
            " Whole numbers in [",
            stringify!($lo),
            ", ",
            stringify!($hi),
            "]."
        )
    };
}

/// How many numbers a row's type holds (`None` for a single value or no number).
macro_rules! elements {
    ($ty:ty, none) => {
        None
    };
    ($ty:ty, $kind:ident) => {
        <$ty as Numbers>::ELEMENTS
    };
}

/// Reports a row's numbers to a visitor (nothing for `none`).
macro_rules! visit_row {
    ($value:expr, $name:expr, $f:ident, none) => {};
    ($value:expr, $name:expr, $f:ident, $kind:ident($lo:expr, $hi:expr)) => {
        Numbers::visit_numbers(&$value, $name, range_expr!($kind($lo, $hi)), $f)?;
    };
}

/// Declares one parameter section from its table (see the module docs).
macro_rules! parameters {
    (
        $(#[$meta:meta])*
        pub struct $name:ident in $section:literal {
            $(
                $(#[$attr:meta])*
                $field:ident: $ty:ty {
                    $(symbol: $symbol:literal,)?
                    what: $what:literal,
                    $(unit: $unit:literal,)?
                    default: $default:expr,
                    range: $kind:ident $(($lo:expr, $hi:expr))?,
                    source: $source:literal $(,)?
                }
            )*
        }
    ) => {
        $(#[$meta])*
        pub struct $name {
            $(
                #[doc = concat!(
                    $($symbol, ", ",)? $what, $(" (", $unit, ")",)? ". Default `",
                    stringify!($default), "` (", $source, ").",
                    range_doc!($kind $(($lo, $hi))?)
                )]
                $(#[$attr])*
                pub $field: $ty,
            )*
        }

        impl $name {
            /// The table's defaults (the `default` preset's values).
            pub const DEFAULT: Self = $name {
                $($field: $default,)*
            };

            /// The section's rows, in table order.
            pub const SPECS: &[Spec] = &[$(
                Spec {
                    name: concat!($section, ".", stringify!($field)),
                    symbol: concat!($($symbol)?),
                    what: $what,
                    unit: concat!($($unit)?),
                    default: stringify!($default),
                    range: range_value!($kind $(($lo, $hi))?),
                    source: $source,
                    elements: elements!($ty, $kind),
                },
            )*];

            /// Every number of this section with its range (see [`Field`]), in table order.
            pub fn visit(&self, f: Visitor<'_>) -> Result<(), ConfigError> {
                $(
                    visit_row!(
                        self.$field,
                        concat!($section, ".", stringify!($field)),
                        f,
                        $kind $(($lo, $hi))?
                    );
                )*
                Ok(())
            }
        }

        impl Default for $name {
            fn default() -> Self {
                Self::DEFAULT
            }
        }
    };
}

parameters! {
    /// The sea and the water (paper §II-C for the regular wave; docs/model.md §2 for the rest).
    ///
    /// Directions are compass directions in the NED frame: clockwise from +x (north) toward +y
    /// (east), the direction the waves travel *toward*. The regular wave of the paper travels
    /// toward +x (direction 0).
    #[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
    #[serde(deny_unknown_fields)]
    pub struct SeaParams in "sea" {
        /// `"regular"` (the paper's), `"jonswap"` or `"pierson_moskowitz"`.
        kind: SeaKind {
            what: "Which sea",
            default: SeaKind::Regular,
            range: none,
            source: "paper §II-C",
        }
        amplitude_m: f64 {
            symbol: "A",
            what: "regular wave amplitude",
            unit: "m",
            default: 0.25,
            range: closed(0.0, 1.0),
            source: "paper §IV nominal case",
        }
        /// 0 only in calm water.
        frequency_rad_s: f64 {
            symbol: "ω_w",
            what: "regular wave angular frequency",
            unit: "rad/s",
            default: 2.5,
            range: closed(0.0, 4.0),
            source: "paper §IV nominal case",
        }
        /// `"dispersion"` sets k = ω_w²/g (paper eq. 4).
        wavenumber_rad_m: Wavenumber {
            symbol: "k",
            what: "regular wavenumber, or `\"dispersion\"`",
            unit: "rad/m",
            default: Wavenumber::Explicit(0.6),
            range: closed(0.0, 10.0),
            source: "paper §IV: λ ≈ 10 m",
        }
        /// h = −A cos(k x − ω_w t + φ₀).
        phase_rad: f64 {
            symbol: "φ₀",
            what: "regular wave phase at the origin, t = 0",
            unit: "rad",
            default: 0.0,
            range: closed(-1e6, 1e6),
            source: "paper",
        }
        /// With the steepness 2π H_s / (g T_p²) at most [`MAX_STEEPNESS`](super::MAX_STEEPNESS)
        /// = 1/7 (the breaking limit of a single wave).
        significant_height_m: f64 {
            symbol: "H_s",
            what: "significant wave height of a spectral sea, 4 √m₀",
            unit: "m",
            default: 0.6,
            range: closed(0.0, 3.0),
            source: "project",
        }
        peak_period_s: f64 {
            symbol: "T_p",
            what: "peak period of a spectral sea",
            unit: "s",
            default: 3.0,
            range: closed(1.5, 15.0),
            source: "project",
        }
        /// Ignored by `pierson_moskowitz` (γ = 1).
        gamma: f64 {
            symbol: "γ",
            what: "JONSWAP peak enhancement factor",
            unit: "–",
            default: 3.3,
            range: closed(1.0, 10.0),
            source: "the JONSWAP mean; DNV-RP-C205",
        }
        components: usize {
            symbol: "N",
            what: "number of wave components of a spectral sea",
            unit: "–",
            default: 32,
            range: integer(1, MAX_COMPONENTS),
            source: "project",
        }
        /// `"none"` is a long-crested sea.
        spreading_s: Spreading {
            symbol: "s",
            what: "directional spreading of a spectral sea: `\"none\"` or the s of cos-2s",
            unit: "–",
            default: Spreading::LONG_CRESTED,
            range: closed(1.0, 1000.0),
            source: "project",
        }
        /// Applies to every kind.
        direction_deg: f64 {
            symbol: "θ_m",
            what: "mean direction the waves travel toward, clockwise from +x",
            unit: "deg",
            default: 0.0,
            range: closed(-360.0, 360.0),
            source: "the paper's waves, toward +x",
        }
        /// The same seed gives the same sea, bit for bit.
        seed: u64 {
            what: "Seed of a spectral sea's random phases, frequency jitter and directions",
            unit: "–",
            default: 0,
            range: integer(0, i64::MAX),
            source: "project",
        }
        /// `"incremental"` tracks each probe's phasors between samples (docs/model.md §2).
        summation: Summation {
            what: "How a spectral sea's sum is evaluated: `\"direct\"` or `\"incremental\"`",
            default: Summation::Direct,
            range: none,
            source: "project",
        }
        density_kg_m3: f64 {
            symbol: "ρ",
            what: "water density",
            unit: "kg/m³",
            default: 1025.0,
            range: above(0.0, 1e4),
            source: "sea water; docs/model.md §3",
        }
        gravity_m_s2: f64 {
            symbol: "g",
            what: "gravitational acceleration",
            unit: "m/s²",
            default: 9.81,
            range: closed(0.0, 100.0),
            source: "paper §II-F",
        }
        /// Beyond the paper (docs/model.md §2.3): `"clamp"` (the paper's silence read as
        /// e^{−k max(z, 0)}) or `"wheeler"` (depth from the instantaneous surface). Off
        /// (`"clamp"`) in every preset.
        stretching: Stretching {
            what: "How the orbital velocity decays above the mean level",
            default: Stretching::Clamp,
            range: none,
            source: "paper §II-C (clamp); Wheeler 1970",
        }
    }
}

parameters! {
    /// A uniform, steady current (docs/model.md §2.2): the water moves at this velocity
    /// everywhere, and every velocity relative to the water (hull damping, added-mass
    /// Coriolis, the wings' foils, the propeller's inflow) sees it.
    #[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
    #[serde(deny_unknown_fields)]
    pub struct CurrentParams in "current" {
        /// The range reaches strong tidal streams; a glider makes about 0.5 m/s through the
        /// water.
        speed_m_s: f64 {
            what: "Current speed",
            unit: "m/s",
            default: 0.0,
            range: closed(0.0, 1.5),
            source: "project",
        }
        direction_deg: f64 {
            what: "Direction the current flows toward, clockwise from +x",
            unit: "deg",
            default: 0.0,
            range: closed(-360.0, 360.0),
            source: "project",
        }
    }
}

parameters! {
    /// The hull: an ellipsoid with rigid-body and added mass, hydrostatics and damping
    /// (paper §II-D, II-F, II-G, III).
    #[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
    #[serde(deny_unknown_fields)]
    pub struct HullParams in "hull" {
        /// The paper's "1.1 m along x and 8 cm along the other directions", read as
        /// semi-axes: they reproduce the paper's I_yy = m(a²+c²)/5 = 7.3 kg m². The range
        /// applies to each.
        semi_axes_m: [f64; 3] {
            symbol: "(a, b, c)",
            what: "ellipsoid semi-axes along x_B, y_B, z_B",
            unit: "m",
            default: [1.1, 0.08, 0.08],
            range: above(0.0, 100.0),
            source: "paper §III",
        }
        /// The hull mass is derived from it and must be > 0. The paper's "≈0.3 kg" with a
        /// 30 kg hull is 0.226 kg (`paper-literal`); with so little reserve the wings drag
        /// the hull under in the nominal sea and the paper's trends are lost (see docs/model.md,
        /// "Calibration").
        reserve_buoyancy_kg: f64 {
            what: "Reserve buoyancy ρ V_dry − m",
            unit: "kg",
            default: 2.0,
            range: closed(-1e4, 1e4),
            source: "calibrated; docs/model.md, Calibration",
        }
        /// Each also within ± its semi-axis.
        centre_of_gravity_m: [f64; 3] {
            symbol: "r_G",
            what: "centre of gravity in the body frame",
            unit: "m",
            default: [0.0, 0.0, 0.05],
            range: closed(-100.0, 100.0),
            source: "paper eq. 10",
        }
        /// Absent: the uniform ellipsoid's m/5·(b²+c², a²+c², a²+b²) from the hull mass.
        /// `paper-literal`: [0.08, 7.3, 7.3] (paper §III). The range applies to each.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        inertia_kg_m2: Option<[f64; 3]> {
            symbol: "(I_xx, I_yy, I_zz)",
            what: "inertia about the body origin, or absent to derive it",
            unit: "kg m²",
            default: None,
            range: above(0.0, 1e6),
            source: "derived",
        }
        /// [X_u̇, Y_v̇, Z_ẇ, K_ṗ, M_q̇, N_ṙ], taken positive. The range applies to each.
        added_mass: [f64; 6] {
            symbol: "M_A",
            what: "added-mass diagonal",
            unit: "kg, kg m²",
            default: [0.65, 28.76, 28.76, 0.0, 6.42, 6.42],
            range: closed(0.0, 1e6),
            source: "paper §III",
        }
        /// The range applies to each.
        linear_damping: [f64; 6] {
            symbol: "D_l",
            what: "linear damping diagonal",
            unit: "N s/m, N m s/rad",
            default: [2.5, 15.0, 15.0, 5.0, 10.0, 10.0],
            range: closed(0.0, 1e6),
            source: "paper §III",
        }
        /// The range applies to each.
        quadratic_damping: [f64; 6] {
            symbol: "D_q",
            what: "quadratic damping diagonal",
            unit: "N s²/m², N m s²/rad²",
            default: [25.0, 325.0, 325.0, 10.0, 40.0, 40.0],
            range: closed(0.0, 1e6),
            source: "paper §III",
        }
        /// `"plane"` (the paper's) or `"strip"`.
        buoyancy_model: BuoyancyModel {
            what: "How the submerged volume is computed",
            default: BuoyancyModel::Plane,
            range: none,
            source: "paper §II-F",
        }
        strip_slices: usize {
            what: "Number of slices of the `\"strip\"` buoyancy model",
            unit: "–",
            default: 40,
            range: integer(2, 10_000),
            source: "project",
        }
        /// Beyond the paper (docs/model.md §3.4): the incident wave's pressure gradient on the
        /// submerged volume, ρ V_sub a_w at the centre of buoyancy (Froude–Krylov, beyond the
        /// waterplane part the local-surface buoyancy already carries), and the water's
        /// acceleration on the hull's added mass, M_A (Rᵀ a_w − ω × Rᵀ u_w).
        froude_krylov: bool {
            what: "Whether the hull feels the wave's Froude–Krylov and added-mass inertia forces",
            default: false,
            range: none,
            source: "linear wave theory; Newman 1977 §4.15, Fossen 2011 §10.4",
        }
    }
}

parameters! {
    /// The two wings (paper §II-E, III). Wing 1 is at +y_B (starboard), wing 2 mirrored at
    /// −y_B.
    #[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
    #[serde(deny_unknown_fields)]
    pub struct WingParams in "wing" {
        chord_m: f64 {
            symbol: "c",
            what: "chord",
            unit: "m",
            default: 0.20,
            range: above(0.0, 10.0),
            source: "paper §III: 20 × 45 × 3 cm",
        }
        span_m: f64 {
            what: "Span",
            unit: "m",
            default: 0.45,
            range: above(0.0, 10.0),
            source: "paper §III",
        }
        thickness_m: f64 {
            what: "Thickness, used for the inertia only",
            unit: "m",
            default: 0.03,
            range: above(0.0, 10.0),
            source: "paper §III",
        }
        /// Neutrally buoyant with centre of gravity = centre of buoyancy: weight and buoyancy
        /// cancel (paper §III).
        mass_kg: f64 {
            symbol: "m_w",
            what: "mass of one wing",
            unit: "kg",
            default: 3.0,
            range: above(0.0, 1e4),
            source: "paper §III",
        }
        /// The paper's wing-area sweep (×1, ×2, ×4) changes S in eqs. 7–8 and leaves the
        /// wing's inertia alone ("their dynamics is not affected by the area", §IV-C).
        area_factor: f64 {
            what: "Factor on the planform area S = c × span used in the lift and drag only",
            unit: "–",
            default: 1.0,
            range: closed(0.0, 100.0),
            source: "paper §IV-C sweep",
        }
        /// Lateral wings on a fixed, neutrally buoyant link 0.35 m below the hull axis (the
        /// paper's Fig. 1 is not available). `paper-literal`: [0, 0.305, 0]. The range
        /// applies to each.
        hinge_m: [f64; 3] {
            what: "Hinge of wing 1 in the body frame, at mid-span; wing 2 mirrored in y",
            unit: "m",
            default: [0.0, 0.305, 0.35],
            range: closed(-10.0, 10.0),
            source: "calibrated; docs/model.md, \"Calibration\"",
        }
        /// 0 puts the hinge at the leading edge, so the wing trails the flow like a
        /// weathervane.
        hinge_chord_fraction: f64 {
            what: "Hinge position along the chord, as a fraction from the leading edge",
            unit: "–",
            default: 0.0,
            range: closed(0.0, 1.0),
            source: "project",
        }
        pressure_centre_chord_fraction: f64 {
            what: "Centre of pressure along the chord, as a fraction from the leading edge",
            unit: "–",
            default: 0.25,
            range: closed(0.0, 1.0),
            source: "quarter chord, thin-aerofoil theory",
        }
        /// Beyond the paper (docs/model.md §4.3): 0 leaves the wings without added mass (every
        /// preset). 1 is 2-D flat-plate strip theory: ρ π c²/4 per unit span
        /// for motion normal to the plate at mid-chord, ρ π c⁴/128 per unit span for pitch
        /// about mid-chord; the water's acceleration then acts on that added mass and on the
        /// wing's displaced volume c × span × thickness. Real chord and span are used
        /// (`area_factor` does not scale it). A finite plate of aspect ratio 2.25 has about
        /// 0.7 of the 2-D value.
        added_mass_factor: f64 {
            symbol: "C_a",
            what: "factor on the wings' flat-plate strip-theory added mass",
            unit: "–",
            default: 0.0,
            range: closed(0.0, 2.0),
            source: "Newman 1977 §4.13; Brennen 1982",
        }
    }
}

parameters! {
    /// The hinge joints and their mechanical stops (paper §III; docs/model.md §4–5).
    #[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
    #[serde(deny_unknown_fields)]
    pub struct JointParams in "joint" {
        /// τ_f = −b q̇.
        friction_n_m_s_rad: f64 {
            symbol: "b",
            what: "viscous joint friction coefficient",
            unit: "N m s/rad",
            default: 0.1,
            range: closed(0.0, 1e4),
            source: "paper §III",
        }
        /// Also at most `limit_max_deg`.
        limit_deg: f64 {
            symbol: "L",
            what: "the configured symmetric stop angle ±L",
            unit: "deg",
            default: 20.0,
            range: closed(0.0, 90.0),
            source: "paper §IV nominal",
        }
        limit_max_deg: f64 {
            symbol: "L_max",
            what: "upper end of the commandable stop range [0, L_max]",
            unit: "deg",
            default: 70.0,
            range: closed(0.0, 90.0),
            source: "paper §III: \"a range typically smaller than ±70 deg\"",
        }
        limit_rate_deg_s: f64 {
            symbol: "L̇_max",
            what: "rate at which an actuated stop moves toward its command",
            unit: "deg/s",
            default: 60.0,
            range: above(0.0, 1e5),
            source: "docs/model.md §5",
        }
        /// Penetration stays below 1° in the nominal sea (the largest hydrodynamic hinge
        /// torque is ≈ 10 N m).
        stop_stiffness_n_m_rad: f64 {
            symbol: "k_s",
            what: "stop spring stiffness outside the limit",
            unit: "N m/rad",
            default: 2000.0,
            range: above(0.0, 1e7),
            source: "project",
        }
        /// About critical, 2√(k_s I) ≈ 18, for the wing alone about its hinge: the wing lands
        /// on the stop without bouncing, like a rubber stop. The stop never pulls: its torque
        /// is clamped to push the wing back inside.
        stop_damping_n_m_s_rad: f64 {
            symbol: "c_s",
            what: "stop damping, acting only while the wing penetrates the stop",
            unit: "N m s/rad",
            default: 20.0,
            range: closed(0.0, 1e5),
            source: "calibrated",
        }
        /// A C² onset keeps RK4 fourth-order through contacts; past w the spring is linear.
        stop_transition_deg: f64 {
            symbol: "w",
            what: "penetration over which the stop's stiffness ramps from 0 to k_s",
            unit: "deg",
            default: 0.5,
            range: above(0.0, 10.0),
            source: "project",
        }
    }
}

parameters! {
    /// The stern propeller (docs/model.md §5; not in the paper's passive runs).
    #[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
    #[serde(deny_unknown_fields)]
    pub struct PropellerParams in "propeller" {
        max_thrust_n: f64 {
            symbol: "T_max",
            what: "maximum thrust along +x_B",
            unit: "N",
            default: 2.0,
            range: closed(0.0, 1e4),
            source: "docs/model.md §5",
        }
        time_constant_s: f64 {
            symbol: "τ_T",
            what: "first-order lag of the thrust toward its command",
            unit: "s",
            default: 0.3,
            range: above(0.0, 1e3),
            source: "docs/model.md §5",
        }
        disk_diameter_m: f64 {
            symbol: "D",
            what: "disk diameter for actuator-disk theory",
            unit: "m",
            default: 0.1,
            range: above(0.0, 10.0),
            source: "docs/model.md §5",
        }
        efficiency: f64 {
            symbol: "η_p",
            what: "propulsive efficiency: electrical power = ideal power / η_p",
            unit: "–",
            default: 0.5,
            range: closed(1e-3, 1.0),
            source: "docs/model.md §5",
        }
        /// The range applies to each.
        position_m: [f64; 3] {
            symbol: "r_p",
            what: "point of application in the body frame",
            unit: "m",
            default: [-1.1, 0.0, 0.0],
            range: closed(-10.0, 10.0),
            source: "the stern",
        }
    }
}

parameters! {
    /// The rudder (docs/model.md §4.1; not in the paper): a movable vertical foil at the
    /// stern, its stock vertical (along z_B). A positive deflection δ swings the trailing edge
    /// to starboard and turns the glider to starboard (yaw increasing). Its mass is taken as
    /// part of the hull's (the hull mass derives from the reserve buoyancy, which is
    /// unchanged).
    #[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
    #[serde(deny_unknown_fields)]
    pub struct RudderParams in "rudder" {
        /// Off in `default` and `paper-literal`; on in `stabilised`.
        enabled: bool {
            what: "Whether the vehicle has a rudder",
            default: false,
            range: none,
            source: "project",
        }
        chord_m: f64 {
            what: "Chord",
            unit: "m",
            default: 0.3,
            range: above(0.0, 2.0),
            source: "project",
        }
        /// Area 0.09 m²: smaller blades lose head and quartering seas, larger ones stall the
        /// same.
        span_m: f64 {
            what: "Span, vertical",
            unit: "m",
            default: 0.3,
            range: above(0.0, 2.0),
            source: "sized in docs/simulator.md, \"Course keeping\"",
        }
        /// On a strut 0.3 m behind the stern, the blade 0.3–0.6 m below the hull axis, under
        /// the wave-orbital flow near the surface and beyond the wings' depth. The range
        /// applies to each.
        position_m: [f64; 3] {
            what: "The stock at mid-span, body frame",
            unit: "m",
            default: [-1.4, 0.0, 0.45],
            range: closed(-10.0, 10.0),
            source: "project",
        }
        /// A partly balanced blade: the quarter-chord centre of pressure just behind the
        /// stock, so the hinge torque is small.
        stock_chord_fraction: f64 {
            what: "Where the stock crosses the chord, as a fraction from the leading edge",
            unit: "–",
            default: 0.2,
            range: closed(0.0, 1.0),
            source: "project",
        }
        max_deg: f64 {
            symbol: "δ_max",
            what: "the largest deflection either way",
            unit: "deg",
            default: 35.0,
            range: above(0.0, 60.0),
            source: "project",
        }
        rate_deg_s: f64 {
            what: "The rate at which δ moves toward its command",
            unit: "deg/s",
            default: 30.0,
            range: above(0.0, 360.0),
            source: "a small electric servo",
        }
        actuator_efficiency: f64 {
            symbol: "η",
            what: "actuator efficiency: electrical power = |hinge torque × δ̇| / η",
            unit: "–",
            default: 0.5,
            range: closed(1e-3, 1.0),
            source: "project",
        }
    }
}

parameters! {
    /// A fixed vertical fin (docs/model.md §4.1; not in the paper), for studies of passive
    /// course stability: the rudder's force law at zero deflection. Its mass is taken as the
    /// hull's.
    #[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
    #[serde(deny_unknown_fields)]
    pub struct FinParams in "fin" {
        enabled: bool {
            what: "Whether the vehicle has a fin",
            default: false,
            range: none,
            source: "project",
        }
        chord_m: f64 {
            what: "Chord",
            unit: "m",
            default: 0.2,
            range: above(0.0, 2.0),
            source: "project",
        }
        span_m: f64 {
            what: "Span, vertical",
            unit: "m",
            default: 0.2,
            range: above(0.0, 2.0),
            source: "project",
        }
        /// The range applies to each.
        position_m: [f64; 3] {
            what: "Its quarter-chord point at mid-span, body frame",
            unit: "m",
            default: [-0.95, 0.0, 0.2],
            range: closed(-10.0, 10.0),
            source: "project",
        }
    }
}

parameters! {
    /// How the physics step integrates the motion (docs/model.md, "Integrators"): RK4 on the
    /// whole vector field (the default, every preset), or RK4 with the stops' stiff
    /// spring–damper split off and substepped, which lets the physics step grow past the
    /// stops' RK4 bound.
    #[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
    #[serde(deny_unknown_fields)]
    pub struct IntegratorParams in "integrator" {
        /// `"rk4"` (classical RK4 on the whole vector field) or `"rk4-split"` (Strang
        /// splitting: the stops' spring–damper substepped around one RK4 step of the rest).
        method: IntegratorMethod {
            what: "Which integrator the physics step uses",
            default: IntegratorMethod::Rk4,
            range: none,
            source: "project",
        }
        /// The physics step is refused when a half step of the stop flow would need more.
        max_stop_substeps: usize {
            what: "Most RK4 substeps of the stop flow per half step (`\"rk4-split\"`)",
            unit: "–",
            default: 64,
            range: integer(1, MAX_STOP_SUBSTEPS),
            source: "project",
        }
    }
}
