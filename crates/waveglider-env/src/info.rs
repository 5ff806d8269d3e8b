//! What a step reports besides the observation ([`StepInfo`]), and the schema a front end
//! builds its info dicts from: each task lists the [`InfoField`]s it reports, in order, and
//! the values its reset drew as [`ResetValue`]s. A binding converts these; it never asks
//! which task it runs.

use crate::episode::Termination;

/// What one env step produced (besides the observation).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct StepInfo {
    /// The reward.
    pub reward: f64,
    /// Displacement against the wave direction during the step (m).
    pub progress_m: f64,
    /// Propeller (and rudder) electrical energy during the step (J).
    pub energy_j: f64,
    /// The reward terms, in the order of the task's `reward_terms` (unused entries 0); they
    /// sum to the reward.
    pub terms: [f64; MAX_REWARD_TERMS],
    /// Distance to the active goal after the step (m; 0 without a goal).
    pub distance_m: f64,
    /// Index of the active waypoint after the step.
    pub waypoint: u32,
    /// The episode ended in a terminal state.
    pub terminated: bool,
    /// The episode hit its length limit.
    pub truncated: bool,
    /// Why it terminated.
    pub termination: Termination,
    /// Env steps since the reset.
    pub elapsed_steps: u32,
}

/// Most reward terms of a task.
pub const MAX_REWARD_TERMS: usize = 3;

/// How a step-info entry is read from a [`StepInfo`]: a real number (float64 in a batch) or
/// a count or an index (int64 in a batch).
#[derive(Clone, Copy)]
pub enum InfoGet {
    /// A real number.
    Float(fn(&StepInfo) -> f64),
    /// A count or an index.
    Int(fn(&StepInfo) -> i64),
}

/// One entry of a task's step info: its key and how it is read.
#[derive(Clone, Copy)]
pub struct InfoField {
    /// The key (`info[key]`).
    pub name: &'static str,
    /// Its value in a step's result.
    pub get: InfoGet,
}

impl std::fmt::Debug for InfoField {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name)
    }
}

/// `progress_m`: displacement made good during the step (m).
pub const PROGRESS: InfoField = InfoField {
    name: "progress_m",
    get: InfoGet::Float(|i| i.progress_m),
};
/// `energy_j`: electrical energy used during the step (J).
pub const ENERGY: InfoField = InfoField {
    name: "energy_j",
    get: InfoGet::Float(|i| i.energy_j),
};
/// `elapsed_steps`: env steps since the reset.
pub const ELAPSED: InfoField = InfoField {
    name: "elapsed_steps",
    get: InfoGet::Int(|i| i64::from(i.elapsed_steps)),
};
/// `distance_m`: distance to the active goal after the step (m).
pub const DISTANCE: InfoField = InfoField {
    name: "distance_m",
    get: InfoGet::Float(|i| i.distance_m),
};
/// `waypoint`: index of the active waypoint after the step.
pub const WAYPOINT: InfoField = InfoField {
    name: "waypoint",
    get: InfoGet::Int(|i| i64::from(i.waypoint)),
};

/// A value a reset drew, for the reset info.
#[derive(Debug, Clone, PartialEq)]
pub enum ResetValue {
    /// A real number.
    Float(f64),
    /// A seed.
    Seed(u64),
    /// Points (x, y) in m.
    Points(Vec<[f64; 2]>),
    /// Named factors.
    Factors(Vec<(&'static str, f64)>),
}
