//! A heading autopilot for the rudder: a plain PD law on the heading error and the yaw rate,
//! δ = −K_p e − K_d r, saturated at the rudder's limit (docs/model.md §4.1).
//!
//! Headings are compass headings (the yaw ψ of the ZYX attitude, clockwise from +x seen from
//! above); e = ψ − ψ_target wrapped into (−π, π]; r is the body yaw rate. A positive rudder
//! deflection turns the glider to starboard (ψ increasing), so the law's minus signs steer
//! back toward the target.

use std::f64::consts::PI;

use crate::sim::{Command, Simulator};

/// PD gains of the heading hold.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HeadingHold {
    /// K_p, rudder per heading error (rad/rad).
    pub kp: f64,
    /// K_d, rudder per yaw rate (rad per rad/s, i.e. s).
    pub kd: f64,
}

impl Default for HeadingHold {
    /// K_p = 10, K_d = 5 s: tuned on the `stabilised` vehicle at headings 0–180° to the
    /// nominal regular sea (docs/simulator.md, "Course keeping"); a 3.5° error asks for full
    /// rudder.
    fn default() -> Self {
        HeadingHold { kp: 10.0, kd: 5.0 }
    }
}

/// `angle` wrapped into (−π, π].
#[inline]
pub fn wrap(angle: f64) -> f64 {
    let a = (angle + PI).rem_euclid(2.0 * PI) - PI;
    if a == -PI { PI } else { a }
}

impl HeadingHold {
    /// The rudder command (rad) for heading `heading` and yaw rate `yaw_rate` toward
    /// `target` (rad), within ±`max_deflection`.
    #[inline]
    pub fn rudder(&self, heading: f64, yaw_rate: f64, target: f64, max_deflection: f64) -> f64 {
        let error = wrap(heading - target);
        (-self.kp * error - self.kd * yaw_rate).clamp(-max_deflection, max_deflection)
    }

    /// The rudder command for the simulator's present state.
    pub fn rudder_for(&self, sim: &Simulator, target: f64) -> f64 {
        let s = sim.state();
        let [_, _, yaw] = s.rpy();
        self.rudder(
            yaw,
            s.twist[5],
            target,
            sim.model().physics.rudder.max_deflection,
        )
    }

    /// `command` with the rudder set for the simulator's present state.
    pub fn steer(&self, sim: &Simulator, target: f64, command: Command) -> Command {
        Command {
            rudder: self.rudder_for(sim, target),
            ..command
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wraps_and_steers_back_within_the_limit() {
        assert!((wrap(3.0 * PI) - PI).abs() < 1e-12);
        assert!((wrap(-0.5) + 0.5).abs() < 1e-15);
        let pd = HeadingHold::default();
        // Heading 10° right of the target: steer left (negative rudder).
        assert!(pd.rudder(0.2, 0.0, 0.0245, 0.6) < 0.0);
        // Across ±π: 179° against a target of −179° is 2° right of it.
        let r = pd.rudder(179f64.to_radians(), 0.0, -179f64.to_radians(), 0.6);
        assert!((r - pd.kp * 2f64.to_radians()).abs() < 1e-12, "{r}");
        assert_eq!(pd.rudder(2.0, 0.0, 0.0, 0.6), -0.6);
    }
}
