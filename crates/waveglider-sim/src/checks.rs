//! Validation, out of the step: the physics step against the model's stiffest mode, the
//! propeller and the stops against the physical envelope (at construction and after each
//! perturbation), a caller's commands and states. Each check is written once; the error
//! names the field, the bound and the value.

use crate::error::{ConfigError, SimError};
use crate::model::Model;
use crate::params::IntegratorMethod;
use crate::stability::{
    FOIL_COEFFICIENT, REFERENCE_SPEED_M_S, RK4_STABLE_PRODUCT, modes, stiffest_mode,
};
use crate::state::State;

/// The largest physics step a simulator accepts (s), whatever its model.
pub const MAX_DT: f64 = 0.05;

/// Checks a physics step before any model is built: finite and in (0, [`MAX_DT`]] s.
pub(crate) fn check_dt(dt: f64) -> Result<(), ConfigError> {
    if dt.is_finite() && dt > 0.0 && dt <= MAX_DT {
        Ok(())
    } else {
        Err(ConfigError::OutOfRange {
            field: "dt".into(),
            value: dt,
            range: format!("(0, {MAX_DT}] s"),
        })
    }
}

/// What the in-place parameters can break, checked when a simulator is built and after each
/// perturbation: the stops must hold their wings ([`check_stops_hold`]) and the integrator
/// (`integrator.method`) with step `dt` must be stable: RK4 for the model's stiffest mode;
/// `rk4-split` for its stiffest mode other than the stops', with at most
/// `integrator.max_stop_substeps` substeps of the stop flow. Returns that substep count
/// (1 for RK4).
pub(crate) fn check_stops_and_step(model: &Model, dt: f64) -> Result<f64, ConfigError> {
    check_stops_hold(model)?;
    let integrator = &model.config.integrator;
    match integrator.method {
        IntegratorMethod::Rk4 => {
            let stiffest = stiffest_mode(model);
            let max_dt = stiffest.max_dt();
            if max_dt.is_nan() || dt > max_dt {
                return Err(ConfigError::OutOfRange {
                    field: "dt".into(),
                    value: dt,
                    range: stiffest.stable_range(),
                });
            }
            Ok(1.0)
        }
        IntegratorMethod::Rk4Split => {
            let modes = modes(model);
            let max_dt = modes.max_dt(integrator);
            let slow_dt = modes.slow.max_dt();
            if slow_dt.is_nan() || dt > slow_dt {
                return Err(ConfigError::OutOfRange {
                    field: "dt".into(),
                    value: dt,
                    range: format!(
                        "(0, {max_dt:.3e}] s for this configuration (rk4-split needs dt·λ ≤ \
                         {RK4_STABLE_PRODUCT} for its slow part; its stiffest mode other than \
                         the stops', {}, has λ = {:.3e} 1/s)",
                        modes.slow.mode, modes.slow.rate
                    ),
                });
            }
            let substeps = modes.stop_substeps(dt);
            let most = integrator.max_stop_substeps as f64;
            if substeps.is_nan() || substeps > most {
                return Err(ConfigError::OutOfRange {
                    field: "dt".into(),
                    value: dt,
                    range: format!(
                        "(0, {max_dt:.3e}] s for this configuration (rk4-split's stop flow \
                         needs (dt/2)·λ/m ≤ {RK4_STABLE_PRODUCT} with m ≤ \
                         integrator.max_stop_substeps = {most} substeps; {}, has λ = {:.3e} 1/s)",
                        modes.stop.mode, modes.stop.rate
                    ),
                });
            }
            Ok(substeps)
        }
    }
}

/// Checks that `value` (called `name`) is finite and within [lo, hi].
pub(crate) fn check_range(name: &str, value: f64, lo: f64, hi: f64) -> Result<(), SimError> {
    if !value.is_finite() {
        return Err(SimError::NotFinite {
            name: name.into(),
            value,
        });
    }
    if value < lo || value > hi {
        return Err(SimError::OutOfRange {
            name: name.into(),
            value,
            range: format!("[{lo}, {hi}]"),
        });
    }
    Ok(())
}

/// Checks a caller's state for a simulator of `model`: every entry finite, a unit quaternion,
/// the stop angles within [0, L_max], the thrust within [0, T_max], a non-negative
/// propeller energy and the physical envelope. The error names the entry, the range and
/// the value.
pub(crate) fn check_state(model: &Model, state: &State) -> Result<(), SimError> {
    for (name, value) in State::ENTRY_NAMES.iter().zip(state.to_array()) {
        if !value.is_finite() {
            return Err(SimError::NotFinite {
                name: format!("state.{name}"),
                value,
            });
        }
    }
    let tolerance = crate::state::envelope::QUATERNION_NORM_TOLERANCE;
    let norm = state.attitude.norm();
    if (norm - 1.0).abs() > tolerance {
        return Err(SimError::OutOfRange {
            name: "state.attitude_wxyz (its norm)".into(),
            value: norm,
            range: format!("[1 − {tolerance:e}, 1 + {tolerance:e}] (a unit quaternion)"),
        });
    }
    // The integration may leave a stop angle or the thrust a rounding error past its
    // bound: such a state is the simulator's own and is accepted.
    let within = |name: &str, value: f64, hi: f64, unit: &str| {
        let slack = 1e-9 * hi.max(1.0);
        if (-slack..=hi + slack).contains(&value) {
            Ok(())
        } else {
            Err(SimError::OutOfRange {
                name: name.into(),
                value,
                range: format!("[0, {hi}] {unit}"),
            })
        }
    };
    let max = model.physics.joint.limit_max;
    within("state.limits[0]", state.limits[0], max, "rad")?;
    within("state.limits[1]", state.limits[1], max, "rad")?;
    within(
        "state.thrust",
        state.thrust,
        model.physics.propeller.max_thrust,
        "N",
    )?;
    if state.propeller_energy < 0.0 {
        return Err(SimError::OutOfRange {
            name: "state.propeller_energy".into(),
            value: state.propeller_energy,
            range: "[0, inf) J".into(),
        });
    }
    let rudder_max = model.physics.rudder.max_deflection;
    if state.rudder.abs() > rudder_max + 1e-9 * rudder_max.max(1.0) {
        return Err(SimError::OutOfRange {
            name: "state.rudder".into(),
            value: state.rudder,
            range: format!("[−{rudder_max}, {rudder_max}] rad (0 without a rudder)"),
        });
    }
    if state.rudder_energy < 0.0 {
        return Err(SimError::OutOfRange {
            name: "state.rudder_energy".into(),
            value: state.rudder_energy,
            range: "[0, inf) J".into(),
        });
    }
    if let Some((quantity, value, bound)) = state.envelope_violation() {
        return Err(SimError::OutOfRange {
            name: format!("state: {quantity}"),
            value,
            range: format!("[−{bound}, {bound}] (the physical envelope)"),
        });
    }
    Ok(())
}

/// Refuses a propeller that could drive the hull out of the physical envelope: at full thrust
/// the hull's terminal surge speed (where D_l u + D_q u² = T, the foils' drag left out)
/// must stay within half the envelope speed, and the terminal pitch and yaw rates from the
/// thrust's moment within half the envelope rate (the other half is left to the waves), and
/// the thrust may accelerate the whole vehicle by at most one g. The error states the largest
/// thrust this vehicle allows.
pub(crate) fn check_thrust_within_envelope(model: &Model) -> Result<(), ConfigError> {
    use crate::state::envelope::{MAX_BODY_RATE_RAD_S, MAX_SPEED_M_S};
    let h = &model.physics.hull;
    let p = &model.physics.propeller;
    let resisted = |k: usize, v: f64| h.linear_damping[k] * v + h.quadratic_damping[k] * v * v;
    // The largest thrust per axis: surge force, pitch moment p_z T, yaw moment p_y T.
    let limits = [
        (
            resisted(0, 0.5 * MAX_SPEED_M_S),
            1.0,
            "its terminal surge speed",
        ),
        (
            resisted(4, 0.5 * MAX_BODY_RATE_RAD_S),
            p.position.z.abs(),
            "its terminal pitch rate",
        ),
        (
            resisted(5, 0.5 * MAX_BODY_RATE_RAD_S),
            p.position.y.abs(),
            "its terminal yaw rate",
        ),
    ];
    // And no faster than one g on the whole vehicle (hull, wings, surge added mass): a
    // propeller that accelerates it harder reaches the envelope speed within a second.
    let vehicle_mass = 1.0 / h.linear_inertia_inverse.x;
    let by_mass = [(
        vehicle_mass * model.physics.gravity,
        1.0,
        "its acceleration of the whole vehicle",
    )];
    for (resistance, lever, what) in limits.into_iter().chain(by_mass) {
        if lever > 0.0 && p.max_thrust * lever > resistance {
            let max = resistance / lever;
            return Err(ConfigError::OutOfRange {
                field: "propeller.max_thrust_n".into(),
                value: p.max_thrust,
                range: format!(
                    "[0, {max:.4e}] N for this hull's damping ({what} at full thrust must stay \
                     within half the physical envelope)"
                ),
            });
        }
    }
    Ok(())
}

/// Refuses stops too weak to hold their wing: a stop at L_max must keep the wing short of
/// 180° (the envelope's joint angle) under the foil torque at the reference speed,
/// ½ ρ S C V² r, plus the wing's weight in water times its lever (an acceleration of one g on
/// its centre of mass): k_s (π − L_max − w) ≥ that torque. The error states the least
/// stiffness this wing needs.
fn check_stops_hold(model: &Model) -> Result<(), ConfigError> {
    let j = &model.physics.joint;
    let travel = crate::state::envelope::MAX_JOINT_ANGLE_RAD - j.limit_max - j.stop_transition;
    let v = REFERENCE_SPEED_M_S;
    let torque = model
        .physics
        .wings
        .iter()
        .map(|w| {
            let foil = 0.5 * model.physics.density * w.area * FOIL_COEFFICIENT * v * v;
            foil * w.pressure_centre.norm()
                + w.body.mass * model.physics.gravity * w.body.com.norm()
        })
        .fold(0.0, f64::max);
    let needed = torque / travel.max(f64::MIN_POSITIVE);
    if j.stop_stiffness < needed {
        return Err(ConfigError::OutOfRange {
            field: "joint.stop_stiffness_n_m_rad".into(),
            value: j.stop_stiffness,
            range: format!(
                "[{needed:.4e}, 1e7] N m/rad for this wing (its stops must hold the foil torque \
                 at {v} m/s and the wing's inertia short of 180°)"
            ),
        });
    }
    Ok(())
}
