//! The data of one environment that a task reads and writes ([`EnvCore`]): its arguments, the
//! simulator, the random streams and what the latest reset drew. [`crate::env::Env`] owns one
//! and runs the loop; a [`crate::tasks::Task`] fills in what is particular to its mission.

use std::sync::Arc;

use waveglider_sim::Simulator;
use waveglider_sim::autopilot::HeadingHold;

use crate::body::{Body, ConfigOf};

use crate::draw::{Episode, SeaState};
use crate::rng::{Stream, StreamPosition};
use crate::sensed::{MotionHistory, SensedEntry};

/// One environment's data, its vehicle `B`.
#[derive(Debug, Clone)]
pub struct EnvCore<B: Body = Simulator> {
    /// The arguments.
    pub config: Arc<ConfigOf<B>>,
    /// The vehicle's simulator.
    pub sim: B,
    /// The episode stream (resets draw from it).
    pub rng: Stream,
    /// The regular sea the latest reset drew (the upwave task).
    pub sea: SeaState,
    /// The episode the latest reset drew (the irregular-sea tasks).
    pub episode: Episode,
    /// The sensor-noise stream.
    pub noise: Stream,
    /// The noise stream's position before the latest observation's draws.
    pub noise_mark: StreamPosition,
    /// The sensed observation's layout (empty for a task whose observation is not sensed).
    pub layout: Vec<SensedEntry>,
    /// The heading autopilot (used where the rudder mode is `autopilot`).
    pub autopilot: HeadingHold,
    /// Physics steps per env step.
    pub substeps: usize,
    /// The latest observations' motion readings (`motion_history`).
    pub history: MotionHistory,
    /// Whether the next observation is a new one (after a reset or a step), not the latest
    /// written again; the loop sets it, the observation clears it.
    pub fresh: bool,
}

/// What a step's reward needs from before its physics.
#[derive(Debug, Clone, Copy)]
pub struct StepStart {
    /// The surface body's position before the physics (m).
    pub position: nalgebra::Vector3<f64>,
    /// The propeller's energy before the physics (J).
    pub propeller_energy: f64,
    /// The rudder's energy before the physics (J).
    pub rudder_energy: f64,
    /// The distance to the goal before the physics (0 without a goal).
    pub distance_before: f64,
}

impl<B: Body> EnvCore<B> {
    /// Distance from the hull to the goal it is measured against (m), 0 without one.
    #[inline]
    pub fn goal_distance(&self) -> f64 {
        let p = self.sim.position();
        self.episode
            .target()
            .map_or(0.0, |g| (g[0] - p.x).hypot(g[1] - p.y))
    }

    /// Duration of one env step (s).
    #[inline]
    pub fn period(&self) -> f64 {
        self.substeps as f64 * self.sim.dt()
    }
}
