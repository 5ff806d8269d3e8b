//! The observation of the irregular-sea tasks: what a real glider measures (docs/tasks.md,
//! "Observations"). An attitude and heading reference (roll, pitch, rates, compass heading),
//! GPS (velocity over ground), a pressure sensor (depth below the local surface) and its rate,
//! the wings' and actuators' own sensors, the goal from GPS and the mission plan, and
//! optionally a wave sensor's sea-state estimate. No wave phase and nothing of the future.
//!
//! Each channel has a documented noise standard deviation; `sensor_noise` scales them all
//! (0, the default, gives exact values). The noise comes from the episode's own stream, drawn
//! in layout order every observation, so episodes stay bitwise reproducible.

use std::f64::consts::{FRAC_PI_2, PI};

use waveglider_sim::state::envelope::{MAX_BODY_RATE_RAD_S as RATE, MAX_SPEED_M_S as SPEED};

use crate::config::{
    EnvConfig, MAX_WAYPOINTS, PEAK_PERIOD_VALID_S, RudderMode, SIGNIFICANT_HEIGHT_VALID_M,
    VehicleConfig,
};
use crate::observation::Entry;
use crate::rng::Stream;

/// Bound of the goal coordinates (m); farther goals are clipped (their bearing is kept by the
/// other coordinate only approximately, so courses stay within it).
pub const GOAL_RANGE_M: f64 = 1000.0;

/// Farthest a towed wave probe may be ahead of the hull (m, [`EnvConfig::wave_probe_m`]).
pub const MAX_PROBE_M: f64 = 50.0;

/// Most control steps of motion history ([`EnvConfig::motion_history`]).
pub const MAX_HISTORY: usize = 8;

/// The motion channels a history keeps, in order.
pub const MOTION: [Channel; MOTION_LEN] = [
    Channel::Roll,
    Channel::Pitch,
    Channel::Rate(0),
    Channel::Rate(1),
    Channel::Rate(2),
    Channel::Depth,
    Channel::HeaveRate,
    Channel::Joint(0),
    Channel::Joint(1),
    Channel::JointRate(0),
    Channel::JointRate(1),
];

/// Channels in [`MOTION`].
pub const MOTION_LEN: usize = 11;

/// The names of the history entries: `HISTORY_NAMES[k - 1][j]` is motion channel j as it was
/// sensed k control steps ago.
macro_rules! history_names {
    ($($k:literal),*) => {
        [$([
            concat!("roll_prev", $k),
            concat!("pitch_prev", $k),
            concat!("p_prev", $k),
            concat!("q_prev", $k),
            concat!("r_prev", $k),
            concat!("depth_prev", $k),
            concat!("heave_rate_prev", $k),
            concat!("q1_prev", $k),
            concat!("q2_prev", $k),
            concat!("dq1_prev", $k),
            concat!("dq2_prev", $k),
        ]),*]
    };
}

/// Names of the history entries (see [`MAX_HISTORY`]).
pub const HISTORY_NAMES: [[&str; MOTION_LEN]; MAX_HISTORY] = history_names!(1, 2, 3, 4, 5, 6, 7, 8);

/// Most entries of a sensed observation (the base layout's at most 28 with the wave probe,
/// then the history).
pub const MAX_SENSED: usize = 32 + MAX_HISTORY * MOTION_LEN;

/// Most entries of any task's observation (sensed, or upwave's fixed layout).
pub const MAX_OBS_DIM: usize = if crate::observation::OBS_DIM > MAX_SENSED {
    crate::observation::OBS_DIM
} else {
    MAX_SENSED
};

/// What an entry measures.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Channel {
    /// Roll φ (rad).
    Roll,
    /// Pitch θ (rad).
    Pitch,
    /// Body rates p, q, r (rad/s).
    Rate(usize),
    /// sin of the compass heading ψ.
    SinHeading,
    /// cos of ψ.
    CosHeading,
    /// Velocity over ground along the heading (m/s).
    GroundForward,
    /// Velocity over ground to starboard of the heading (m/s).
    GroundStarboard,
    /// Depth of the hull centre below the local surface (m).
    Depth,
    /// Vertical velocity, down positive (m/s).
    HeaveRate,
    /// Wing angle (rad).
    Joint(usize),
    /// Wing rate (rad/s).
    JointRate(usize),
    /// Stop angle (rad).
    Limit(usize),
    /// Propeller thrust (N).
    Thrust,
    /// Rudder deflection (rad).
    Rudder,
    /// The goal ahead of the hull (m).
    GoalForward,
    /// The goal to starboard (m).
    GoalStarboard,
    /// Waypoints not yet reached.
    WaypointsLeft,
    /// Estimated H_s (m).
    SignificantHeight,
    /// Estimated T_p (s).
    PeakPeriod,
    /// sin of the direction the mean waves come from, relative to the heading.
    SinWaveFrom,
    /// cos of it (1: waves from dead ahead).
    CosWaveFrom,
    /// The surface's elevation above the mean level at the wave probe ahead (m).
    ProbeElevation,
    /// Its rate of rise (m/s): the water's vertical velocity at the mean level there.
    ProbeRiseRate,
    /// Motion channel `motion` of [`MOTION`] as it was sensed `steps_ago` control steps ago
    /// (from the [`MotionHistory`]; no noise of its own).
    Past {
        /// 1 … [`MAX_HISTORY`].
        steps_ago: usize,
        /// Index into [`MOTION`].
        motion: usize,
    },
}

/// The motion readings of the latest observations (what [`Channel::Past`] entries read).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct MotionHistory {
    /// The latest observation's motion readings.
    pub latest: [f32; MOTION_LEN],
    /// `past[k]`: the readings k + 1 observations before the latest.
    pub past: [[f32; MOTION_LEN]; MAX_HISTORY],
    /// Whether an observation of this episode has been recorded (after a reset the first
    /// fills the whole history with itself).
    pub filled: bool,
}

impl MotionHistory {
    /// Records the motion readings of the observation just written (`obs`, of `layout`):
    /// a new step's moves the latest into the past; a repeated observation (the same
    /// step's, replayed) changes nothing. Then writes the [`Channel::Past`] entries of
    /// `obs`.
    pub fn record(&mut self, layout: &[SensedEntry], obs: &mut [f32], new_step: bool) {
        let mut current = [0.0f32; MOTION_LEN];
        for (e, v) in layout.iter().zip(obs.iter()) {
            if let Some(j) = MOTION.iter().position(|c| *c == e.channel) {
                current[j] = *v;
            }
        }
        if !self.filled {
            self.latest = current;
            self.past = [current; MAX_HISTORY];
            self.filled = true;
        } else if new_step {
            self.past.rotate_right(1);
            self.past[0] = self.latest;
            self.latest = current;
        }
        for (e, slot) in layout.iter().zip(obs.iter_mut()) {
            if let Channel::Past { steps_ago, motion } = e.channel {
                *slot = self.past[steps_ago - 1][motion];
            }
        }
    }

    /// The state as numbers: latest, then the past, row by row.
    pub fn to_vec(&self) -> Vec<f32> {
        let mut out = self.latest.to_vec();
        for row in &self.past {
            out.extend_from_slice(row);
        }
        out
    }

    /// The history of [`MotionHistory::to_vec`]'s numbers, or None for a wrong length.
    pub fn from_slice(values: &[f32], filled: bool) -> Option<Self> {
        if values.len() != MOTION_LEN * (MAX_HISTORY + 1) {
            return None;
        }
        let mut h = MotionHistory {
            filled,
            ..Default::default()
        };
        h.latest.copy_from_slice(&values[..MOTION_LEN]);
        for (k, row) in h.past.iter_mut().enumerate() {
            let start = MOTION_LEN * (k + 1);
            row.copy_from_slice(&values[start..start + MOTION_LEN]);
        }
        Some(h)
    }
}

/// One sensed entry: its name, unit, bounds and noise.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SensedEntry {
    /// Name, unit and bounds.
    pub entry: Entry,
    /// What it measures.
    pub channel: Channel,
    /// Noise standard deviation at `sensor_noise = 1`, in the entry's unit (for sin/cos
    /// pairs: of the angle, rad).
    pub noise: f64,
}

const fn sensed(
    name: &'static str,
    unit: &'static str,
    low: f64,
    high: f64,
    channel: Channel,
    noise: f64,
) -> SensedEntry {
    SensedEntry {
        entry: Entry {
            name,
            unit,
            low,
            high,
        },
        channel,
        noise,
    }
}

const DEG: f64 = PI / 180.0;
const JOINT_RATE: f64 = 100.0;

/// The layout for `config` (in order): `goal` adds the goal's position relative to the hull,
/// `waypoints` the count of waypoints left.
pub fn layout<V: VehicleConfig>(
    config: &EnvConfig<V>,
    goal: bool,
    waypoints: bool,
) -> Vec<SensedEntry> {
    use Channel::*;
    let max_thrust = config.vehicle.max_thrust_n().max(1e-6);
    let max_rudder = config.vehicle.max_rudder_deg().to_radians().max(1e-6);
    let mut l = vec![
        sensed("roll", "rad", -PI, PI, Roll, 0.5 * DEG),
        sensed("pitch", "rad", -FRAC_PI_2, FRAC_PI_2, Pitch, 0.5 * DEG),
        sensed("p", "rad/s", -RATE, RATE, Rate(0), 0.005),
        sensed("q", "rad/s", -RATE, RATE, Rate(1), 0.005),
        sensed("r", "rad/s", -RATE, RATE, Rate(2), 0.005),
        sensed("sin_heading", "-", -1.0, 1.0, SinHeading, 1.0 * DEG),
        sensed("cos_heading", "-", -1.0, 1.0, CosHeading, 1.0 * DEG),
        sensed("ground_forward", "m/s", -SPEED, SPEED, GroundForward, 0.05),
        sensed(
            "ground_starboard",
            "m/s",
            -SPEED,
            SPEED,
            GroundStarboard,
            0.05,
        ),
        sensed("depth", "m", -10.0, 10.0, Depth, 0.02),
        sensed("heave_rate", "m/s", -SPEED, SPEED, HeaveRate, 0.02),
        sensed("q1", "rad", -PI, PI, Joint(0), 0.5 * DEG),
        sensed("q2", "rad", -PI, PI, Joint(1), 0.5 * DEG),
        sensed("dq1", "rad/s", -JOINT_RATE, JOINT_RATE, JointRate(0), 0.05),
        sensed("dq2", "rad/s", -JOINT_RATE, JOINT_RATE, JointRate(1), 0.05),
        sensed("limit1", "rad", 0.0, FRAC_PI_2, Limit(0), 0.0),
        sensed("limit2", "rad", 0.0, FRAC_PI_2, Limit(1), 0.0),
        sensed("thrust", "N", 0.0, max_thrust, Thrust, 0.0),
    ];
    if config.rudder != RudderMode::None {
        l.push(sensed(
            "rudder",
            "rad",
            -max_rudder,
            max_rudder,
            Rudder,
            0.0,
        ));
    }
    if goal {
        l.push(sensed(
            "goal_forward",
            "m",
            -GOAL_RANGE_M,
            GOAL_RANGE_M,
            GoalForward,
            1.0,
        ));
        l.push(sensed(
            "goal_starboard",
            "m",
            -GOAL_RANGE_M,
            GOAL_RANGE_M,
            GoalStarboard,
            1.0,
        ));
    }
    if waypoints {
        l.push(sensed(
            "waypoints_left",
            "-",
            0.0,
            MAX_WAYPOINTS as f64,
            WaypointsLeft,
            0.0,
        ));
    }
    if config.observe_sea_state {
        l.push(sensed(
            "significant_height",
            "m",
            0.0,
            SIGNIFICANT_HEIGHT_VALID_M[1],
            SignificantHeight,
            0.05,
        ));
        l.push(sensed(
            "peak_period",
            "s",
            0.0,
            PEAK_PERIOD_VALID_S[1],
            PeakPeriod,
            0.2,
        ));
        l.push(sensed(
            "sin_wave_from",
            "-",
            -1.0,
            1.0,
            SinWaveFrom,
            10.0 * DEG,
        ));
        l.push(sensed(
            "cos_wave_from",
            "-",
            -1.0,
            1.0,
            CosWaveFrom,
            10.0 * DEG,
        ));
    }
    if config.wave_probe_m > 0.0 {
        l.push(sensed(
            "probe_elevation",
            "m",
            -10.0,
            10.0,
            ProbeElevation,
            0.02,
        ));
        l.push(sensed(
            "probe_rise_rate",
            "m/s",
            -SPEED,
            SPEED,
            ProbeRiseRate,
            0.02,
        ));
    }
    for steps_ago in 1..=config.motion_history.min(MAX_HISTORY) {
        let names = HISTORY_NAMES[steps_ago - 1];
        for (motion, name) in names.into_iter().enumerate() {
            let now = l
                .iter()
                .find(|e| e.channel == MOTION[motion])
                .map(|e| e.entry)
                .expect("every motion channel is in the base layout");
            l.push(SensedEntry {
                entry: Entry { name, ..now },
                channel: Channel::Past { steps_ago, motion },
                noise: 0.0,
            });
        }
    }
    l
}

/// What the observation needs besides the simulator: the goal and the sea-state estimate.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Context {
    /// The active goal (x, y) in m, if the task has one.
    pub goal: Option<[f64; 2]>,
    /// Waypoints not yet reached.
    pub waypoints_left: f64,
    /// H_s (m).
    pub significant_height: f64,
    /// T_p (s).
    pub peak_period: f64,
    /// Direction the mean waves travel toward (rad, compass).
    pub wave_direction: f64,
    /// How far ahead the wave probe is (m; 0: none).
    pub probe_m: f64,
}

/// Writes the observation of `sim` for `layout` into `out`, clipped to the bounds, with
/// `scale` × each channel's noise drawn from `noise` (no draws when `scale` is 0).
pub fn write<B: crate::body::Body>(
    layout: &[SensedEntry],
    sim: &B,
    context: &Context,
    scale: f64,
    noise: &mut Stream,
    out: &mut [f32],
) {
    let s = sim.reading();
    let [roll, pitch, yaw] = s.rpy;
    let velocity = s.velocity;
    let (sin_yaw, cos_yaw) = yaw.sin_cos();
    let surface = sim.sea().height(s.position.x, s.position.y, s.time);
    let goal = context.goal.map(|g| {
        let (dx, dy) = (g[0] - s.position.x, g[1] - s.position.y);
        (dx * cos_yaw + dy * sin_yaw, -dx * sin_yaw + dy * cos_yaw)
    });
    // Angles of the sin/cos pairs carry one noise draw per pair (drawn at the sin entry).
    let mut heading_noise = 0.0;
    let mut wave_noise = 0.0;
    let wave_from = context.wave_direction + PI - yaw;
    // The wave probe ahead along the heading, sampled only when the layout has it.
    let probe = (context.probe_m > 0.0).then(|| {
        let (px, py) = (
            s.position.x + context.probe_m * cos_yaw,
            s.position.y + context.probe_m * sin_yaw,
        );
        let at_mean = sim
            .sea()
            .sample(&nalgebra::Vector3::new(px, py, 0.0), s.time);
        (-sim.sea().height(px, py, s.time), -at_mean.velocity.z)
    });
    for (slot, e) in out.iter_mut().zip(layout) {
        let n = if scale > 0.0 && e.noise > 0.0 {
            scale * e.noise * noise.normal()
        } else {
            0.0
        };
        use Channel::*;
        let v = match e.channel {
            Roll => roll + n,
            Pitch => pitch + n,
            Rate(k) => s.twist[3 + k] + n,
            SinHeading => {
                heading_noise = n;
                (yaw + n).sin()
            }
            CosHeading => (yaw + heading_noise).cos(),
            GroundForward => velocity.x * cos_yaw + velocity.y * sin_yaw + n,
            GroundStarboard => -velocity.x * sin_yaw + velocity.y * cos_yaw + n,
            Depth => s.position.z - surface + n,
            HeaveRate => velocity.z + n,
            Joint(k) => s.joints[k] + n,
            JointRate(k) => s.joint_rates[k] + n,
            Limit(k) => s.limits[k],
            Thrust => s.thrust,
            Rudder => s.rudder,
            GoalForward => goal.map_or(0.0, |g| g.0) + n,
            GoalStarboard => goal.map_or(0.0, |g| g.1) + n,
            WaypointsLeft => context.waypoints_left,
            SignificantHeight => context.significant_height + n,
            PeakPeriod => context.peak_period + n,
            SinWaveFrom => {
                wave_noise = n;
                (wave_from + n).sin()
            }
            CosWaveFrom => (wave_from + wave_noise).cos(),
            ProbeElevation => probe.map_or(0.0, |p| p.0) + n,
            ProbeRiseRate => probe.map_or(0.0, |p| p.1) + n,
            // Written by the history afterwards.
            Past { .. } => 0.0,
        };
        let (lo, hi) = (e.entry.low, e.entry.high);
        *slot = if v.is_finite() {
            v.clamp(lo, hi) as f32
        } else {
            0.0
        };
    }
}
