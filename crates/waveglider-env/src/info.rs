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
    /// What the simulator knows and a glider does not, after the step, in the order of
    /// [`PRIVILEGED`] (zeros unless the env was built with `privileged_info`).
    pub privileged: [f64; PRIVILEGED_LEN],
}

/// Most reward terms of a task.
pub const MAX_REWARD_TERMS: usize = 3;

/// Entries of the privileged info.
pub const PRIVILEGED_LEN: usize = 10;

macro_rules! privileged_fields {
    ($($i:literal $name:literal),*) => {
        [$(InfoField {
            name: $name,
            get: InfoGet::Float(|i| i.privileged[$i]),
        }),*]
    };
}

/// The privileged info (`privileged_info=True`), in order: the surface's elevation above the
/// mean level over the hull (m, up positive) and its rate (m/s, up positive) — together the
/// phase of the local wave —, the water's velocity at the hull (waves and current) ahead and
/// to starboard of the heading (m/s), the current ahead and to starboard (m/s), the sea's
/// true H_s (m) and T_p (s), and the sin and cos of the direction the mean waves come from
/// relative to the heading (1: from dead ahead).
pub const PRIVILEGED: [InfoField; PRIVILEGED_LEN] = privileged_fields!(
    0 "privileged_elevation_m",
    1 "privileged_elevation_rate_m_s",
    2 "privileged_water_forward_m_s",
    3 "privileged_water_starboard_m_s",
    4 "privileged_current_forward_m_s",
    5 "privileged_current_starboard_m_s",
    6 "privileged_significant_height_m",
    7 "privileged_peak_period_s",
    8 "privileged_sin_wave_from",
    9 "privileged_cos_wave_from"
);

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
