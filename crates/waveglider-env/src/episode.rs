//! Reward and episode end.
//!
//! Reward per step: progress − w · energy, with progress the displacement against the wave
//! direction (waves travel toward +x, so progress = −Δx, in m) and energy the propeller's
//! electrical energy during the step (J). Termination: a non-finite state (`diverged`), |roll|
//! or |pitch| beyond the capsize angle (`capsized`), the hull centre deeper than the
//! maximum depth below the local surface (`sank`). Truncation: the episode length.

use waveglider_sim::Simulator;

use crate::config::EnvConfig;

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
    /// The name reported in `info["termination"]` ("" when not terminated).
    pub fn as_str(self) -> &'static str {
        match self {
            Termination::None => "",
            Termination::Diverged => "diverged",
            Termination::Capsized => "capsized",
            Termination::Sank => "sank",
            Termination::Completed => "completed",
        }
    }

    /// A small integer code (0 none, 1 diverged, 2 capsized, 3 sank, 4 completed; the index into
    /// [`crate::task::TERMINATION_NAMES`]) for batched infos.
    pub fn code(self) -> u8 {
        self as u8
    }
}

/// The termination condition of the current state (after a finite step).
pub fn check(config: &EnvConfig, sim: &Simulator) -> Termination {
    let s = sim.state();
    let [roll, pitch, _] = s.rpy();
    let capsize = config.capsize_angle_deg.to_radians();
    if roll.abs() > capsize || pitch.abs() > capsize {
        return Termination::Capsized;
    }
    let surface = sim.sea().height(s.position.x, s.position.y, s.time);
    if s.position.z - surface > config.max_depth_m {
        return Termination::Sank;
    }
    Termination::None
}

/// The reward for a step with `progress` (m) and `energy` (J).
#[inline]
pub fn reward(config: &EnvConfig, progress: f64, energy: f64) -> f64 {
    progress - config.energy_weight * energy
}
