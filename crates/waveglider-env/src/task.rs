//! The tasks (docs/task.md): which mission an env flies, the arguments it takes and their
//! defaults, its actions, reward terms and info keys. Each registered env id names one task
//! with its defaults; [`Spec`] is everything a front end needs to know about an id, written
//! here once.
//!
//! - [`TaskId::UpwaveV0`] (`WaveGlider-v0`, `WaveGliderWings-v0`): the paper's vehicle heading
//!   into one regular wave; unchanged since v0.
//! - [`TaskId::TransitV1`] (`WaveGlider-v1`, `WaveGliderWings-v1`): upwave transit of the
//!   `stabilised` vehicle (rudder and fin) in an irregular, directional sea with a current.
//! - [`TaskId::WaypointV0`] (`WaveGliderWaypoint-v0`): a course of waypoints all around the
//!   compass relative to the mean waves.
//! - [`TaskId::StationV0`] (`WaveGliderStation-v0`): holding station near a point.

use serde::{Deserialize, Serialize};

use crate::config::EnvConfig;

/// A task.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum TaskId {
    /// Upwave in a regular sea (v0).
    #[default]
    UpwaveV0,
    /// Upwave transit in irregular, directional seas with a current (v1).
    TransitV1,
    /// Waypoints.
    WaypointV0,
    /// Station keeping.
    StationV0,
}

/// How the rudder is steered.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum RudderMode {
    /// No rudder command (the v0 tasks' vehicle has no rudder).
    #[default]
    None,
    /// The built-in PD heading autopilot steers; on the goal tasks the action carries the
    /// heading it tracks.
    Autopilot,
    /// The rudder deflection is an action.
    Action,
}

/// A registered env id: its task and the defaults that differ between ids of one task.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EnvId {
    /// The Gymnasium id.
    pub id: &'static str,
    /// The task.
    pub task: TaskId,
    /// Whether the agent commands the propeller by default.
    pub propeller: bool,
}

/// Every registered id.
pub const ENV_IDS: [EnvId; 6] = [
    EnvId {
        id: "WaveGlider-v0",
        task: TaskId::UpwaveV0,
        propeller: true,
    },
    EnvId {
        id: "WaveGliderWings-v0",
        task: TaskId::UpwaveV0,
        propeller: false,
    },
    EnvId {
        id: "WaveGlider-v1",
        task: TaskId::TransitV1,
        propeller: true,
    },
    EnvId {
        id: "WaveGliderWings-v1",
        task: TaskId::TransitV1,
        propeller: false,
    },
    EnvId {
        id: "WaveGliderWaypoint-v0",
        task: TaskId::WaypointV0,
        propeller: true,
    },
    EnvId {
        id: "WaveGliderStation-v0",
        task: TaskId::StationV0,
        propeller: true,
    },
];

/// Why an episode ended early, in code order (`info["termination"]` names, the batch's
/// `termination_code` indexes this list).
pub const TERMINATION_NAMES: [&str; 5] = ["", "diverged", "capsized", "sank", "completed"];

/// Arguments every task takes.
const COMMON_KEYS: [&str; 10] = [
    "control_dt",
    "physics_dt",
    "max_episode_steps",
    "energy_weight",
    "propeller",
    "start_noise_z_m",
    "start_noise_yaw_deg",
    "start_noise_joint_deg",
    "capsize_angle_deg",
    "max_depth_m",
];

/// Arguments of the regular-sea v0 task.
const UPWAVE_KEYS: [&str; 3] = [
    "amplitude_range_m",
    "frequency_range_rad_s",
    "wavenumber_rad_m",
];

/// Arguments of every task in irregular seas.
const SEA_KEYS: [&str; 13] = [
    "rudder",
    "autopilot_kp",
    "autopilot_kd",
    "significant_height_range_m",
    "peak_period_range_s",
    "gamma",
    "components",
    "spreading_s_range",
    "direction_range_deg",
    "current_speed_range_m_s",
    "sensor_noise",
    "observe_sea_state",
    "randomize",
];

const WAYPOINT_KEYS: [&str; 4] = [
    "waypoint_count",
    "leg_length_range_m",
    "arrival_radius_m",
    "arrival_bonus",
];

const STATION_KEYS: [&str; 1] = ["station_radius_m"];

impl TaskId {
    /// The registered id with this name, or None.
    pub fn env_id(id: &str) -> Option<EnvId> {
        ENV_IDS.iter().copied().find(|e| e.id == id)
    }

    /// The arguments this task takes (besides `vehicle`).
    pub fn keys(self) -> Vec<&'static str> {
        let mut keys: Vec<&'static str> = COMMON_KEYS.to_vec();
        match self {
            TaskId::UpwaveV0 => keys.extend(UPWAVE_KEYS),
            TaskId::TransitV1 => keys.extend(SEA_KEYS),
            TaskId::WaypointV0 => {
                keys.extend(SEA_KEYS);
                keys.extend(WAYPOINT_KEYS);
            }
            TaskId::StationV0 => {
                keys.extend(SEA_KEYS);
                keys.extend(STATION_KEYS);
            }
        }
        keys
    }

    /// The vehicle preset an env of this task starts from when `vehicle` is not given (or is
    /// a dict of overrides without a `preset`).
    pub fn default_vehicle(self) -> &'static str {
        match self {
            TaskId::UpwaveV0 => "default",
            _ => "stabilised",
        }
    }

    /// Whether the task has a goal point (waypoints or a station).
    pub fn has_goal(self) -> bool {
        matches!(self, TaskId::WaypointV0 | TaskId::StationV0)
    }

    /// Names of the reward terms, in the order they are summed.
    pub fn reward_terms(self) -> &'static [&'static str] {
        match self {
            TaskId::UpwaveV0 | TaskId::TransitV1 => &["reward_progress", "reward_energy"],
            TaskId::WaypointV0 => &["reward_progress", "reward_energy", "reward_arrival"],
            TaskId::StationV0 => &["reward_distance", "reward_energy"],
        }
    }

    /// The step info's keys (besides the reward terms and `termination`).
    pub fn info_keys(self) -> &'static [&'static str] {
        match self {
            TaskId::UpwaveV0 | TaskId::TransitV1 => &["progress_m", "energy_j", "elapsed_steps"],
            TaskId::WaypointV0 => &[
                "progress_m",
                "energy_j",
                "elapsed_steps",
                "distance_m",
                "waypoint",
            ],
            TaskId::StationV0 => &["progress_m", "energy_j", "elapsed_steps", "distance_m"],
        }
    }

    /// The task's main metric for comparing policies: (name and unit, lower is better).
    pub fn metric(self) -> (&'static str, bool) {
        match self {
            TaskId::UpwaveV0 | TaskId::TransitV1 => ("mean speed made good (m/s)", false),
            TaskId::WaypointV0 => ("waypoints reached (fraction)", false),
            TaskId::StationV0 => ("mean distance from the station (m)", true),
        }
    }
}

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

/// The action entries of an env of `config` (a ∈ [−1, 1] each, mapped linearly onto
/// [low, high]).
pub fn action_layout(config: &EnvConfig) -> Vec<ActionEntry> {
    let limit_max = config.vehicle.joint.limit_max_deg;
    let mut a = vec![
        ActionEntry {
            name: "limit1",
            description: "wing 1 (starboard) stop angle command",
            low: 0.0,
            high: limit_max,
            unit: "deg",
        },
        ActionEntry {
            name: "limit2",
            description: "wing 2 (port) stop angle command",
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
            high: config.vehicle.propeller.max_thrust_n,
            unit: "N",
        });
    }
    match (config.rudder, config.task.has_goal()) {
        (RudderMode::Action, _) => {
            let max = config.vehicle.rudder.max_deg;
            a.push(ActionEntry {
                name: "rudder",
                description: "rudder deflection command (positive turns to starboard)",
                low: -max,
                high: max,
                unit: "deg",
            });
        }
        (RudderMode::Autopilot, true) => a.push(ActionEntry {
            name: "heading_offset",
            description: "heading the autopilot holds, relative to the bearing of the goal \
                          (positive: to starboard of it)",
            low: -180.0,
            high: 180.0,
            unit: "deg",
        }),
        _ => {}
    }
    a
}

/// Everything about a registered id that a front end needs, for its default arguments.
#[derive(Debug, Clone)]
pub struct Spec {
    /// The id.
    pub id: EnvId,
    /// The default arguments.
    pub config: EnvConfig,
}

impl Spec {
    /// The spec of a registered id, or None.
    pub fn of(id: &str) -> Option<Spec> {
        let id = TaskId::env_id(id)?;
        Some(Spec {
            id,
            config: EnvConfig::defaults(id),
        })
    }
}
