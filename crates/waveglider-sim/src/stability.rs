//! Stability analysis, out of the step: the fastest rates the parameters imply (the
//! linearised dynamics' stiffest modes) and the largest physics step each integrator is
//! stable with. One analysis ([`modes`]) gives both the stops' mode, which bounds RK4, and
//! the stiffest of the others, which bounds `rk4-split` (whose stop flow is substepped).

use nalgebra::{Quaternion, Vector3};

use crate::dynamics::mass_matrix::{self, Matrix8};
use crate::kinematics::Kinematics;
use crate::model::Model;
use crate::params::{IntegratorMethod, IntegratorParams};

/// RK4's stability limit used for the physics step: dt · λ ≤ 2.5 for the fastest rate λ
/// (1/s) that the parameters imply (RK4 is stable to 2.78 on the negative real axis and 2.83
/// on the imaginary axis; the margin covers the estimate).
pub const RK4_STABLE_PRODUCT: f64 = 2.5;

/// Reference speed for the velocity-dependent rates (m/s, and rad/s for the hull's rotation):
/// the fastest wave orbital speed A ω in the validity range (1 m × 4 rad/s).
pub const REFERENCE_SPEED_M_S: f64 = 4.0;

/// Largest force coefficient of the foil tables used for the foils' damping rate (–): the
/// flat plate's drag at 90°, about 2.
pub(crate) const FOIL_COEFFICIENT: f64 = 2.0;

/// The stiffest mode of a model: its rate λ (1/s) and what it is.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StiffestMode {
    /// λ (1/s): the largest eigenvalue magnitude estimated for the linearised dynamics.
    pub rate: f64,
    /// Which mode it is.
    pub mode: &'static str,
}

impl StiffestMode {
    /// The largest physics step RK4 is stable with: [`RK4_STABLE_PRODUCT`] / λ (s).
    pub fn max_dt(&self) -> f64 {
        RK4_STABLE_PRODUCT / self.rate
    }

    /// The accepted dt range, with the bound and its reason, for an error message.
    pub fn stable_range(&self) -> String {
        format!(
            "(0, {:.3e}] s for this configuration (RK4 needs dt·λ ≤ {RK4_STABLE_PRODUCT}; its \
             stiffest mode, {}, has λ = {:.3e} 1/s)",
            self.max_dt(),
            self.mode,
            self.rate
        )
    }
}

/// The fastest rate the parameters imply, from the inverse mass matrix's diagonal at rest
/// (its largest value over joint angles 0 and ±L_max, which gives the lightest effective
/// inertia of each coordinate):
/// - each wing on its stop: the roots of I s² + (c_s + b + c_foil) s + k_s, with I the
///   lightest effective inertia of the wings' modes (from the joints' 2×2 block of M⁻¹), c_foil = ρ S C r² V (foil damping at the reference speed V, r the
///   hinge-to-pressure-centre distance, C = 2); a free wing: (b + c_foil)/I;
/// - the hull's linear and quadratic damping (at the reference speed) and the foils' drag on
///   it, per coordinate: c / m;
/// - the hull's hydrostatic heave, roll and pitch: √(k / m) from the waterplane;
/// - the propeller lag: 1/τ_T;
/// - for `rk4-split`'s slow modes only ([`Modes::slow`]), a fitted rudder's or fin's drag on
///   the hull: ρ S C V times the square of its lever arm (1 for surge and sway), over the
///   inertia of each coordinate.
pub fn stiffest_mode(model: &Model) -> StiffestMode {
    modes(model).all
}

/// The stiffest modes of a model, from one analysis ([`stiffest_mode`] lists the modes).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Modes {
    /// The stiffest of all ([`stiffest_mode`]): what bounds RK4.
    pub all: StiffestMode,
    /// The stiffer wing on its stop: what sets `rk4-split`'s substeps of the stop flow.
    pub stop: StiffestMode,
    /// The stiffest mode other than the stops': what bounds `rk4-split`.
    pub slow: StiffestMode,
}

/// The stiffest modes of `model` (see [`stiffest_mode`] for how each rate is estimated).
pub fn modes(model: &Model) -> Modes {
    let (minv, coupling) = inverse_mass_diagonal(model);
    // The two wings move each other through the hull: their joint rates respond to joint
    // torques through the 2×2 block [[a, b], [b, d]] of M⁻¹, whose largest eigenvalue (not
    // a alone) is the lightest effective inertia of a wing mode (both wings together or
    // against each other).
    let (a, d) = (minv[6], minv[7]);
    let wing_mode = 0.5 * (a + d) + (0.25 * (a - d) * (a - d) + coupling * coupling).sqrt();
    let propeller = StiffestMode {
        rate: 1.0 / model.physics.propeller.time_constant,
        mode: "the propeller lag",
    };
    let (mut worst, mut slow) = (propeller, propeller);
    let mut stop_mode = StiffestMode {
        rate: f64::NEG_INFINITY,
        mode: STOP_MODE,
    };
    // A NaN rate (a degenerate inertia) counts as the stiffest: it is refused.
    let stiffer = |rate: f64, than: &StiffestMode| rate.is_nan() || rate > than.rate;
    let mut consider = |rate: f64, mode: &'static str| {
        if stiffer(rate, &worst) {
            worst = StiffestMode { rate, mode };
        }
        let part = if mode == STOP_MODE {
            &mut stop_mode
        } else {
            &mut slow
        };
        if stiffer(rate, part) {
            *part = StiffestMode { rate, mode };
        }
    };
    let (rho, g, v) = (
        model.physics.density,
        model.physics.gravity,
        REFERENCE_SPEED_M_S,
    );
    let j = &model.physics.joint;
    for wing in &model.physics.wings {
        let inertia = 1.0 / wing_mode;
        let r = wing.pressure_centre.norm();
        let foil = rho * wing.area * FOIL_COEFFICIENT * r * r * v;
        let (k, c) = (j.stop_stiffness, j.stop_damping + j.friction + foil);
        let disc = c * c - 4.0 * k * inertia;
        let stop = if disc >= 0.0 {
            (c + disc.sqrt()) / (2.0 * inertia)
        } else {
            (k / inertia).sqrt()
        };
        consider(stop, STOP_MODE);
        consider(
            (j.friction + foil) / inertia,
            "a free wing (friction and foil damping)",
        );
        let foil_on_hull = rho * wing.area * FOIL_COEFFICIENT * v;
        for (k, &m) in minv.iter().take(3).enumerate() {
            let h = &model.physics.hull;
            let c = h.linear_damping[k] + 2.0 * h.quadratic_damping[k] * v + 2.0 * foil_on_hull;
            consider(c * m, "the hull's damping and the foils' drag on it");
        }
    }
    let h = &model.physics.hull;
    for (k, &m) in minv.iter().enumerate().take(6).skip(3) {
        let c = h.linear_damping[k] + 2.0 * h.quadratic_damping[k] * v;
        consider(c * m, "the hull's rotational damping");
    }
    let (a, b) = (h.semi_axes.x, h.semi_axes.y);
    let area = std::f64::consts::PI * a * b;
    consider((rho * g * area * minv[2]).sqrt(), "the hull's heave");
    consider(
        (rho * g * area * b * b / 4.0 * minv[3]).sqrt(),
        "the hull's roll",
    );
    consider(
        (rho * g * area * a * a / 4.0 * minv[4]).sqrt(),
        "the hull's pitch",
    );
    // The vertical foils' drag on the hull (its surge, sway and rotations, by their lever
    // arms), a slow mode only: RK4's bound has never counted it (its stop mode is the
    // stiffer on every preset), and counting it there would refuse steps RK4 accepted.
    for (part, mode) in [
        (&model.physics.rudder, "the rudder's drag on the hull"),
        (&model.physics.fin, "the fin's drag on the hull"),
    ] {
        if !part.enabled {
            continue;
        }
        let c = rho * part.area * FOIL_COEFFICIENT * v;
        let r = part.stock;
        let x = r.x.abs() + part.pressure_centre_ahead.abs();
        let levers = [1.0, 1.0, 0.0, r.z * r.z, r.z * r.z, x * x + r.y * r.y];
        for (lever, &m) in levers.iter().zip(&minv) {
            let rate = c * lever * m;
            if stiffer(rate, &slow) {
                slow = StiffestMode { rate, mode };
            }
        }
    }
    Modes {
        all: worst,
        stop: stop_mode,
        slow,
    }
}

/// The name of the stops' mode.
const STOP_MODE: &str = "a wing on its stop (stiffness, damping, foil and inertia)";

impl Modes {
    /// m, the RK4 substeps of a half step of `rk4-split`'s stop flow for the physics step
    /// `dt`: the fewest with (dt/2)/m · λ_stop ≤ [`RK4_STABLE_PRODUCT`], at least 1 (NaN when
    /// the stop's rate is NaN).
    pub fn stop_substeps(&self, dt: f64) -> f64 {
        let needed = (0.5 * dt * self.stop.rate / RK4_STABLE_PRODUCT).ceil();
        if needed.is_nan() {
            needed
        } else {
            needed.max(1.0)
        }
    }

    /// The largest physics step `integrator` is stable with (s): RK4's
    /// [`StiffestMode::max_dt`] of the stiffest mode; `rk4-split`'s the smaller of the slow
    /// modes' RK4 bound and the step whose stop flow needs `max_stop_substeps` substeps.
    pub fn max_dt(&self, integrator: &IntegratorParams) -> f64 {
        match integrator.method {
            IntegratorMethod::Rk4 => self.all.max_dt(),
            IntegratorMethod::Rk4Split => {
                self.slow.max_dt().min(self.max_split_stop_dt(integrator))
            }
        }
    }

    /// The largest step whose stop flow needs at most `max_stop_substeps` substeps (s).
    pub fn max_split_stop_dt(&self, integrator: &IntegratorParams) -> f64 {
        2.0 * integrator.max_stop_substeps as f64 * self.stop.max_dt()
    }
}

/// The diagonal of M⁻¹ at rest and its joint-joint coupling |(M⁻¹)₆₇|, each the largest over
/// the joint angles 0 and ±L_max (kg⁻¹, kg⁻¹m⁻²).
fn inverse_mass_diagonal(model: &Model) -> ([f64; 8], f64) {
    let mut out = [0.0f64; 8];
    let mut coupling = 0.0f64;
    let l = model.physics.joint.limit_max;
    for joints in [[0.0, 0.0], [l, -l], [-l, l]] {
        let kin = Kinematics::new(
            &model.physics,
            &Vector3::zeros(),
            &Quaternion::identity(),
            &joints,
        );
        let m = mass_matrix::composite(model, &kin).to_dense();
        // M is symmetric positive definite for every validated config; a failed inverse
        // would mean an infinitely light coordinate, refused by an infinite rate.
        let inv = m
            .try_inverse()
            .unwrap_or_else(|| Matrix8::from_element(f64::INFINITY));
        for (k, o) in out.iter_mut().enumerate() {
            *o = o.max(inv[(k, k)].abs());
        }
        coupling = coupling.max(inv[(6, 7)].abs());
    }
    (out, coupling)
}
