//! The episode end every task shares (a task's own ends, such as completing a course, are
//! set by the task).
//!
//! Termination: a non-finite state (`diverged`), |roll| or |pitch| beyond the capsize angle
//! (`capsized`), the hull centre deeper than the maximum depth below the local surface
//! (`sank`), the course done (`completed`). Truncation: the episode length.

use crate::body::Body;
use crate::config::{EnvConfig, VehicleConfig};

/// Why an episode terminated.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Termination {
    /// It did not.
    #[default]
    None,
    /// The integration produced a non-finite state (the last finite one is observed).
    Diverged,
    /// |roll| or |pitch| exceeded the capsize angle.
    Capsized,
    /// The hull sank deeper than the maximum depth.
    Sank,
    /// The last waypoint was reached.
    Completed,
}

impl Termination {
    /// The names reported in `info["termination"]`, in code order ("" when not terminated;
    /// a batch's `termination_code` indexes this list).
    pub const NAMES: [&'static str; 5] = ["", "diverged", "capsized", "sank", "completed"];

    /// The name reported in `info["termination"]`.
    pub fn as_str(self) -> &'static str {
        Termination::NAMES[self as usize]
    }

    /// A small integer code (the index into [`Termination::NAMES`]) for batched infos.
    pub fn code(self) -> u8 {
        self as u8
    }
}

/// The termination condition of the current state (after a finite step).
pub fn check<B: Body, V: VehicleConfig>(config: &EnvConfig<V>, sim: &B) -> Termination {
    let [roll, pitch, _] = sim.rpy();
    let capsize = config.capsize_angle_deg.to_radians();
    if roll.abs() > capsize || pitch.abs() > capsize {
        return Termination::Capsized;
    }
    let p = sim.position();
    let surface = sim.sea().height(p.x, p.y, sim.time());
    if p.z - surface > config.max_depth_m {
        return Termination::Sank;
    }
    Termination::None
}
