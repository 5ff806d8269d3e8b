//! The vehicle seam of the env: what the loop ([`crate::env::Env`], [`crate::batch::Batch`])
//! and the tasks ([`crate::tasks`]) need of a vehicle's simulator, as a trait ([`Body`]).
//! They reach the vehicle only through it, so a task file serves every vehicle that
//! implements it; the paper's vehicle is [`waveglider_sim::Simulator`]'s implementation
//! below, each method its simulator's own (bitwise as before the seam).
//!
//! A vehicle reads as one body at the surface (the paper's hull, the tethered glider's
//! float): its pose, velocity and rates are the observation's, its actuators the two stop
//! groups, a thrust and a rudder ([`Command`]).

use nalgebra::Vector3;
use waveglider_sim::model::Perturbation;
use waveglider_sim::params::{CurrentParams, SeaParams};
use waveglider_sim::sea::Sea;
use waveglider_sim::simd::kernel::{self, LANES, PackResults};
use waveglider_sim::{Command, ConfigError, SimError, Simulator, State};

use crate::config::{EnvConfig, VehicleConfig};

/// What a vehicle's surface body reads now: the values the observation and the rewards take.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Reading {
    /// Time (s).
    pub time: f64,
    /// Position, inertial NED (m).
    pub position: Vector3<f64>,
    /// Roll, pitch, yaw (ZYX, rad).
    pub rpy: [f64; 3],
    /// Body-frame twist [u v w p q r] (m/s, rad/s).
    pub twist: [f64; 6],
    /// Velocity over ground, inertial NED (m/s).
    pub velocity: Vector3<f64>,
    /// The two stop groups' wing angles (rad).
    pub joints: [f64; 2],
    /// Their rates (rad/s).
    pub joint_rates: [f64; 2],
    /// The stop angles now (rad).
    pub limits: [f64; 2],
    /// The thrust now (N).
    pub thrust: f64,
    /// The rudder's deflection now (rad).
    pub rudder: f64,
}

/// The ranges a vehicle's actuators take.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Actuation {
    /// The largest stop angle a command may set (rad).
    pub stop_max: f64,
    /// The stop angle at rest (rad).
    pub stop_rest: f64,
    /// The largest thrust (N).
    pub thrust_max: f64,
    /// The largest rudder deflection either way (rad).
    pub rudder_max: f64,
}

/// A simulator's error about its `dt` as the env argument it comes from, `physics_dt`.
pub(crate) fn as_physics_dt(e: ConfigError) -> ConfigError {
    match e {
        ConfigError::OutOfRange {
            field,
            value,
            range,
        } if field == "dt" => ConfigError::OutOfRange {
            field: "physics_dt".into(),
            value,
            range,
        },
        other => other,
    }
}

/// The env arguments of vehicle `B`'s envs.
pub type ConfigOf<B> = EnvConfig<<B as Body>::Config>;

/// A vehicle's simulator as the env and the tasks see it.
pub trait Body: Clone + std::fmt::Debug + Send + Sync + Sized + 'static {
    /// What a saved env keeps of the simulator (with its [`Command`]).
    type State: Copy + std::fmt::Debug + PartialEq + Send + Sync;
    /// Whether [`Body::step_pack`] is a lane kernel (false: the default, one env after
    /// another, whichever kernel a batch asks for).
    const LANE_KERNEL: bool = false;
    /// Its parameters as an env holds them (the `vehicle` argument).
    type Config: VehicleConfig;

    /// The simulator an env of `config` steps (at `config.physics_dt`), or the error naming
    /// the argument.
    fn build(config: &ConfigOf<Self>) -> Result<Self, ConfigError>;
    /// Its surface body now.
    fn reading(&self) -> Reading;
    /// The time (s).
    fn time(&self) -> f64;
    /// The surface body's position (inertial NED, m).
    fn position(&self) -> Vector3<f64>;
    /// Its roll, pitch and yaw (rad).
    fn rpy(&self) -> [f64; 3];
    /// The heading (rad) and the yaw rate (rad/s, body frame) the autopilot steers by: the
    /// body the rudder turns.
    fn steering(&self) -> [f64; 2];
    /// The propeller's (thruster's) electrical energy since the start (J).
    fn propeller_energy(&self) -> f64;
    /// The rudder actuator's electrical energy since the start (J).
    fn rudder_energy(&self) -> f64;
    /// The sea it moves in.
    fn sea(&self) -> &Sea;
    /// The physics step (s).
    fn dt(&self) -> f64;
    /// Its actuators' ranges.
    fn actuation(&self) -> Actuation;
    /// An upper bound of the propeller's electrical power (W).
    fn max_propeller_power(&self) -> f64;
    /// The fastest its surface body may move in an accepted state (m/s).
    fn max_speed(&self) -> f64;
    /// An accepted physics step moves the surface body at most this times
    /// [`Body::max_speed`] × dt and uses at most this times [`Body::max_propeller_power`] × dt.
    fn step_factor(&self) -> f64;
    /// Replaces the sea and the current.
    fn set_sea(&mut self, sea: SeaParams, current: CurrentParams) -> Result<(), ConfigError>;
    /// Scales the model's parameters by `p` (the domain randomisation).
    fn perturb(&mut self, p: &Perturbation) -> Result<(), ConfigError>;
    /// Starts over at rest: the surface body at `xy` (m, NED) and its own start height plus
    /// `dz` (m, down), with `rpy`, the stop groups' wings at `joints`, the stops at rest, no
    /// thrust, the time and the energies zero.
    fn start(
        &mut self,
        xy: [f64; 2],
        dz: f64,
        rpy: [f64; 3],
        joints: [f64; 2],
    ) -> Result<(), SimError>;
    /// The command held.
    fn command(&self) -> Command;
    /// Holds `command` from now on, or says which value is out of its range.
    fn set_command(&mut self, command: Command) -> Result<(), SimError>;
    /// `n` physics steps.
    fn step(&mut self, n: usize) -> Result<(), SimError>;
    /// The state to save.
    fn state(&self) -> Self::State;
    /// Checks a caller's state for this simulator.
    fn check_state(&self, state: &Self::State) -> Result<(), SimError>;
    /// Puts back a saved state.
    fn set_state(&mut self, state: Self::State) -> Result<(), SimError>;
    /// `n` physics steps of each simulator in `bodies` (None: a lane left empty), in one pack
    /// where the vehicle has a lane kernel (bitwise each one's [`Body::step`]); by default
    /// one after the other.
    fn step_pack(bodies: &mut [Option<&mut Self>; LANES], n: usize) -> PackResults {
        std::array::from_fn(|i| bodies[i].as_mut().map(|b| b.step(n)))
    }
    /// Whether this simulator steps in the lane kernel's packs: its vehicle has one
    /// ([`Body::LANE_KERNEL`]) and its configuration lets it (a batch's envs share theirs).
    fn packs(&self) -> bool {
        Self::LANE_KERNEL
    }
}

/// The paper's hull's start height on the irregular-sea tasks (m, down): its centre 5 cm
/// below the mean surface.
pub const START_Z_M: f64 = 0.05;

/// The paper's vehicle.
impl Body for Simulator {
    type State = State;
    type Config = waveglider_sim::Config;
    const LANE_KERNEL: bool = true;

    fn build(config: &EnvConfig) -> Result<Self, ConfigError> {
        // The simulator checks the physics step against the vehicle's stiffest mode; here
        // the step is the task's `physics_dt`.
        Simulator::new(config.vehicle.clone(), config.physics_dt).map_err(as_physics_dt)
    }
    #[inline]
    fn reading(&self) -> Reading {
        let s = Simulator::state(self);
        let t = &s.twist;
        Reading {
            time: s.time,
            position: s.position,
            rpy: s.rpy(),
            twist: [t[0], t[1], t[2], t[3], t[4], t[5]],
            velocity: s.inertial_velocity(),
            joints: s.joints,
            joint_rates: s.joint_rates,
            limits: s.limits,
            thrust: s.thrust,
            rudder: s.rudder,
        }
    }
    #[inline]
    fn time(&self) -> f64 {
        Simulator::state(self).time
    }
    #[inline]
    fn position(&self) -> Vector3<f64> {
        Simulator::state(self).position
    }
    #[inline]
    fn rpy(&self) -> [f64; 3] {
        Simulator::state(self).rpy()
    }
    /// The hull's: it carries the rudder.
    #[inline]
    fn steering(&self) -> [f64; 2] {
        let s = Simulator::state(self);
        [s.rpy()[2], s.twist[5]]
    }
    #[inline]
    fn propeller_energy(&self) -> f64 {
        Simulator::state(self).propeller_energy
    }
    #[inline]
    fn rudder_energy(&self) -> f64 {
        Simulator::state(self).rudder_energy
    }
    #[inline]
    fn sea(&self) -> &Sea {
        Simulator::sea(self)
    }
    #[inline]
    fn dt(&self) -> f64 {
        Simulator::dt(self)
    }
    #[inline]
    fn actuation(&self) -> Actuation {
        let p = &self.model().physics;
        Actuation {
            stop_max: p.joint.limit_max,
            stop_rest: p.joint.limit,
            thrust_max: p.propeller.max_thrust,
            rudder_max: p.rudder.max_deflection,
        }
    }
    fn max_propeller_power(&self) -> f64 {
        Simulator::max_propeller_power(self)
    }
    fn max_speed(&self) -> f64 {
        waveglider_sim::state::envelope::MAX_SPEED_M_S
    }
    fn step_factor(&self) -> f64 {
        waveglider_sim::sim::MAX_STEP_FACTOR
    }
    fn set_sea(&mut self, sea: SeaParams, current: CurrentParams) -> Result<(), ConfigError> {
        Simulator::set_sea(self, sea, current)
    }
    fn perturb(&mut self, p: &Perturbation) -> Result<(), ConfigError> {
        Simulator::perturb(self, p)
    }
    /// The hull's start height is [`START_Z_M`].
    fn start(
        &mut self,
        xy: [f64; 2],
        dz: f64,
        rpy: [f64; 3],
        joints: [f64; 2],
    ) -> Result<(), SimError> {
        let limit = self.model().physics.joint.limit;
        let position = Vector3::new(xy[0], xy[1], START_Z_M + dz);
        self.reset(State::at_rest(position, rpy, joints, limit))
    }
    #[inline]
    fn command(&self) -> Command {
        Simulator::command(self)
    }
    #[inline]
    fn set_command(&mut self, command: Command) -> Result<(), SimError> {
        Simulator::set_command(self, command)
    }
    #[inline]
    fn step(&mut self, n: usize) -> Result<(), SimError> {
        Simulator::step(self, n)
    }
    #[inline]
    fn state(&self) -> State {
        *Simulator::state(self)
    }
    fn check_state(&self, state: &State) -> Result<(), SimError> {
        Simulator::check_state(self, state)
    }
    #[inline]
    fn set_state(&mut self, state: State) -> Result<(), SimError> {
        Simulator::set_state(self, state)
    }
    #[inline]
    fn step_pack(bodies: &mut [Option<&mut Self>; LANES], n: usize) -> PackResults {
        kernel::step_pack(bodies, n)
    }
}
