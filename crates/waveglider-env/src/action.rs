//! The action map: a ∈ [−1, 1]ⁿ (float32) onto the physical commands.
//!
//! Wing i's stop angle L_i = (a_i + 1)/2 · L_max (L_max = `joint.limit_max_deg`, 70° by
//! default); thrust T = (a₃ + 1)/2 · T_max (`propeller.max_thrust_n`, 2 N). Finite values
//! outside [−1, 1] are clipped; NaN and ±inf are errors.

use waveglider_sim::Command;

use crate::body::Actuation;

use crate::config::{EnvConfig, RudderMode, VehicleConfig};
use crate::error::EnvError;

/// One action entry: what it commands and how [−1, 1] maps onto it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ActionEntry {
    /// Short name.
    pub name: &'static str,
    /// What it commands.
    pub description: &'static str,
    /// The physical value at a = −1.
    pub low: f64,
    /// The physical value at a = +1.
    pub high: f64,
    /// Unit of the physical value.
    pub unit: &'static str,
}

/// The entries every task has: the two stops, and the thrust where the agent commands the
/// propeller.
pub fn stops_and_thrust<V: VehicleConfig>(config: &EnvConfig<V>) -> Vec<ActionEntry> {
    let limit_max = config.vehicle.stop_max_deg();
    let [stop1, stop2] = config.vehicle.stop_descriptions();
    let mut a = vec![
        ActionEntry {
            name: "limit1",
            description: stop1,
            low: 0.0,
            high: limit_max,
            unit: "deg",
        },
        ActionEntry {
            name: "limit2",
            description: stop2,
            low: 0.0,
            high: limit_max,
            unit: "deg",
        },
    ];
    if config.propeller {
        a.push(ActionEntry {
            name: "thrust",
            description: "propeller thrust command",
            low: 0.0,
            high: config.vehicle.max_thrust_n(),
            unit: "N",
        });
    }
    a
}

/// The steering entry after [`stops_and_thrust`], if any: the rudder where it is an action;
/// on a task with a goal (`goal`) under the autopilot, the heading it holds relative to the
/// goal's bearing.
pub fn steering<V: VehicleConfig>(config: &EnvConfig<V>, goal: bool) -> Option<ActionEntry> {
    match (config.rudder, goal) {
        (RudderMode::Action, _) => {
            let max = config.vehicle.max_rudder_deg();
            Some(ActionEntry {
                name: "rudder",
                description: "rudder deflection command (positive turns to starboard)",
                low: -max,
                high: max,
                unit: "deg",
            })
        }
        (RudderMode::Autopilot, true) => Some(ActionEntry {
            name: "heading_offset",
            description: "heading the autopilot holds, relative to the bearing of the goal \
                          (positive: to starboard of it)",
            low: -180.0,
            high: 180.0,
            unit: "deg",
        }),
        _ => None,
    }
}

/// Checks length and finiteness. `offset` is added to the index in error messages (the
/// action's position in a flat batch).
pub fn validate(action: &[f32], expected: usize, offset: usize) -> Result<(), EnvError> {
    if action.len() != expected {
        return Err(EnvError::ActionShape {
            expected,
            got: action.len(),
        });
    }
    match action.iter().position(|a| !a.is_finite()) {
        Some(i) => Err(EnvError::NonFiniteAction {
            index: offset + i,
            value: action[i],
        }),
        None => Ok(()),
    }
}

/// [−1, 1] → [0, 1], clipping.
#[inline]
fn unit(a: f32) -> f64 {
    ((f64::from(a).clamp(-1.0, 1.0)) + 1.0) * 0.5
}

/// The simulator command for a validated action: the stops from entries 0 and 1, the thrust
/// from entry 2 when the agent commands the `propeller` (otherwise none). Later entries (the
/// rudder's) are the task's.
#[inline]
pub fn to_command(actuation: &Actuation, action: &[f32], propeller: bool) -> Command {
    let limit_max = actuation.stop_max;
    let thrust = match action.get(2) {
        Some(a) if propeller => unit(*a) * actuation.thrust_max,
        _ => 0.0,
    };
    Command {
        limits: [unit(action[0]) * limit_max, unit(action[1]) * limit_max],
        thrust,
        rudder: 0.0,
    }
}

/// The action that would command `command` (inverse of [`to_command`], for baselines).
pub fn from_command(actuation: &Actuation, command: &Command, with_propeller: bool) -> Vec<f32> {
    let to_action = |x: f64, max: f64| {
        if max > 0.0 {
            (2.0 * x / max - 1.0) as f32
        } else {
            -1.0
        }
    };
    let mut a = vec![
        to_action(command.limits[0], actuation.stop_max),
        to_action(command.limits[1], actuation.stop_max),
    ];
    if with_propeller {
        a.push(to_action(command.thrust, actuation.thrust_max));
    }
    a
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::body::Body;
    use waveglider_sim::{Config, Simulator};

    #[test]
    fn map_is_linear_clipped_and_invertible() {
        let model = Simulator::new(Config::default(), 0.002)
            .unwrap()
            .actuation();
        let c = to_command(&model, &[-1.0, 1.0, 0.0], true);
        assert_eq!(c.limits[0], 0.0);
        assert!((c.limits[1] - 70f64.to_radians()).abs() < 1e-12);
        assert!((c.thrust - 1.0).abs() < 1e-12);
        assert_eq!(
            to_command(&model, &[5.0, -7.0, 3.0], true),
            to_command(&model, &[1.0, -1.0, 1.0], true)
        );
        let back = from_command(&model, &c, true);
        assert_eq!(to_command(&model, &back, true), c);
        assert_eq!(to_command(&model, &[0.0, 0.0], false).thrust, 0.0);
        assert_eq!(to_command(&model, &[0.0, 0.0, 1.0], false).thrust, 0.0);
    }

    #[test]
    fn bad_actions_name_shape_and_index() {
        assert_eq!(
            validate(&[0.0, 0.0], 3, 0),
            Err(EnvError::ActionShape {
                expected: 3,
                got: 2
            })
        );
        let e = validate(&[0.0, f32::NAN, 0.0], 3, 6).unwrap_err();
        assert!(matches!(e, EnvError::NonFiniteAction { index: 7, .. }));
    }
}
