//! The simulator: an immutable vehicle model, a sea, a state, a physics step. The control period is the caller's: a
//! command (stop angles, thrust) holds until changed, and `step` advances whole physics steps.

use nalgebra::{Quaternion, SVector, UnitQuaternion, Vector3};

use crate::dynamics::forward;
use crate::dynamics::mass_matrix::{self, Matrix8};
use crate::error::{ConfigError, SimError};
use crate::integrate::rk4;
use crate::kinematics::Kinematics;
use crate::loads::{self, Actuation, Generalized, Loads};
use crate::model::Model;
use crate::params::{Config, CurrentParams, SeaParams};
use crate::sea::Sea;
use crate::state::State;

/// Default physics step (s): resolves the stop contacts and the foil stall (docs/model.md §6).
pub const DEFAULT_DT: f64 = 0.001;

/// The integrated coordinates: [η₁ (3), quaternion w x y z (4), q (2), ν (6), q̇ (2),
/// thrust (1), propeller energy (1), rudder energy (1)].
type Coordinates = SVector<f64, 20>;

/// The actuators' commands, held between calls.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Command {
    /// Stop angle commands (rad), each in [0, limit_max].
    pub limits: [f64; 2],
    /// Thrust command (N), in [0, T_max].
    pub thrust: f64,
    /// Rudder deflection command δ (rad; positive turns to starboard), in [−δ_max, δ_max];
    /// 0 without a rudder.
    pub rudder: f64,
}

/// Which forward-dynamics path the integrator uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum DynamicsPath {
    /// Composite rigid bodies, solved through their structure without forming M (default).
    #[default]
    Fast,
    /// The paper's Algorithm 1 (reference; about 4× slower).
    Algorithm1,
}

/// A simulated glider.
#[derive(Debug, Clone)]
pub struct Simulator {
    model: Model,
    sea: Sea,
    state: State,
    command: Command,
    dt: f64,
    path: DynamicsPath,
}

impl Simulator {
    /// A simulator for `config` with physics step `dt` (s), at the paper's initial state.
    pub fn new(config: Config, dt: f64) -> Result<Self, ConfigError> {
        if !(dt.is_finite() && dt > 0.0 && dt <= 0.05) {
            return Err(ConfigError::OutOfRange {
                field: "dt".into(),
                value: dt,
                range: "(0, 0.05] s".into(),
            });
        }
        let sea = Sea::new(&config.sea, &config.current)?;
        let model = Model::new(config)?;
        let limit = model.joint.limit;
        let state = paper_initial_state(limit);
        Ok(Simulator {
            command: Command {
                limits: [limit; 2],
                thrust: 0.0,
                rudder: 0.0,
            },
            model,
            sea,
            state,
            dt,
            path: DynamicsPath::Fast,
        })
    }

    /// The model.
    pub fn model(&self) -> &Model {
        &self.model
    }

    /// The sea.
    pub fn sea(&self) -> &Sea {
        &self.sea
    }

    /// The effective configuration: the vehicle's, with the present sea and current.
    pub fn config(&self) -> Config {
        let mut config = self.model.config.clone();
        config.sea = *self.sea.params();
        config.current = *self.sea.current_params();
        config
    }

    /// The state.
    pub fn state(&self) -> &State {
        &self.state
    }

    /// The physics step (s).
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// The current command.
    pub fn command(&self) -> Command {
        self.command
    }

    /// The forward-dynamics path in use.
    pub fn dynamics_path(&self) -> DynamicsPath {
        self.path
    }

    /// Chooses the forward-dynamics path.
    pub fn set_dynamics_path(&mut self, path: DynamicsPath) {
        self.path = path;
    }

    /// Replaces the sea and the current, validated like a config. A change of water density
    /// or gravity rebuilds the vehicle model (the hull mass derives from them); otherwise only
    /// the sea is replaced, after checking it alone (the rest of the config is unchanged and
    /// was checked when the model was built), with no allocation once the sea's component
    /// count is not larger than any it held before. On error nothing changes.
    pub fn set_sea(&mut self, sea: SeaParams, current: CurrentParams) -> Result<(), ConfigError> {
        let water = &self.model.config.sea;
        let same_water =
            water.density_kg_m3 == sea.density_kg_m3 && water.gravity_m_s2 == sea.gravity_m_s2;
        if same_water {
            self.sea.set(&sea, &current)?;
        } else {
            let mut config = self.model.config.clone();
            config.sea = sea;
            config.current = current;
            let model = Model::new(config)?;
            self.sea.set(&sea, &current)?;
            self.model = model;
        }
        self.model.config.sea = sea;
        self.model.config.current = current;
        Ok(())
    }

    /// Replaces the state (after checking it is finite). A later `step` is bitwise what it
    /// would have been from the original.
    pub fn set_state(&mut self, state: State) -> Result<(), SimError> {
        if !state.is_finite() {
            return Err(SimError::NotFinite {
                name: "state".into(),
                value: state
                    .to_array()
                    .into_iter()
                    .find(|v| !v.is_finite())
                    .unwrap_or(f64::NAN),
            });
        }
        self.state = state;
        Ok(())
    }

    /// Starts over from `state`, with the commands back at the configured stop angle and zero
    /// thrust.
    pub fn reset(&mut self, state: State) -> Result<(), SimError> {
        self.set_state(state)?;
        self.command = Command {
            limits: [self.model.joint.limit; 2],
            thrust: 0.0,
            rudder: 0.0,
        };
        Ok(())
    }

    /// Sets the stop-angle commands (rad) and thrust command (N), validated.
    pub fn set_command(&mut self, command: Command) -> Result<(), SimError> {
        let max = self.model.joint.limit_max;
        // Static names: a valid command allocates nothing (this runs every control step).
        for (name, l) in ["limits[0]", "limits[1]"].iter().zip(command.limits) {
            check_range(name, l, 0.0, max)?;
        }
        check_range(
            "thrust",
            command.thrust,
            0.0,
            self.model.propeller.max_thrust,
        )?;
        // Without a rudder the only valid command is 0 (the range [0, 0]).
        let rudder_max = self.model.rudder.max_deflection;
        check_range("rudder", command.rudder, -rudder_max, rudder_max)?;
        self.command = command;
        Ok(())
    }

    /// Advances `n` physics steps. On a non-finite result the state is left at the last finite
    /// step and [`SimError::Diverged`] is returned.
    pub fn step(&mut self, n: usize) -> Result<(), SimError> {
        for _ in 0..n {
            let next = self.advanced(&self.state).ok_or(SimError::Diverged {
                time: self.state.time,
            })?;
            self.state = next;
        }
        Ok(())
    }

    /// The state one physics step after `state` under the current command.
    fn advanced(&self, state: &State) -> Option<State> {
        let dt = self.dt;
        let limit = |i: usize| {
            let cmd = self.command.limits[i];
            let max_move = self.model.joint.limit_rate * dt;
            state.limits[i] + (cmd - state.limits[i]).clamp(-max_move, max_move)
        };
        let limits = [limit(0), limit(1)];
        // The rudder moves like a stop: toward its command at a limited rate, held at its
        // end-of-step value through the step.
        let max_move = self.model.rudder.rate * dt;
        let rudder = state.rudder + (self.command.rudder - state.rudder).clamp(-max_move, max_move);
        let y = pack(state);
        let (model, sea) = (&self.model, &self.sea);
        let (thrust_cmd, path) = (self.command.thrust, self.path);
        let actuators = Actuators {
            limits,
            thrust_cmd,
            rudder,
            rudder_rate: (rudder - state.rudder) / dt,
        };
        let y1 = rk4(state.time, &y, dt, |t, y| {
            derivative(model, sea, path, t, y, &actuators)
        })?;
        let next = unpack(&y1, state.time + dt, limits, rudder);
        next.is_finite().then_some(next)
    }

    /// Loads and kinematics at the current state (for diagnostics and logging).
    pub fn loads(&self) -> (Kinematics, Loads) {
        let s = &self.state;
        let kin = Kinematics::new(&self.model, &s.position, &s.attitude, &s.joints);
        let act = Actuation {
            limits: s.limits,
            thrust: s.thrust,
            rudder: s.rudder,
            rudder_rate: 0.0,
        };
        let l = loads::compute(
            &self.model,
            &self.sea,
            &kin,
            &velocity_of(s),
            &act,
            s.time,
            true,
        );
        (kin, l)
    }

    /// M(q) at the current state (composite rigid bodies), dense 8×8.
    pub fn mass_matrix(&self) -> Matrix8 {
        let s = &self.state;
        let kin = Kinematics::new(&self.model, &s.position, &s.attitude, &s.joints);
        mass_matrix::composite(&self.model, &kin).to_dense()
    }

    /// Total mechanical energy (J): ½ ζᵀ M ζ (added mass included) + ρ g V_sub (z_B − h)
    /// (buoyancy potential of the plane at the local surface height h) − m g z_G (weight) +
    /// the elastic energy of each penetrated stop. Conserved in calm water without dissipation.
    pub fn energy(&self) -> f64 {
        let s = &self.state;
        let (kin, l) = self.loads();
        let v = velocity_of(s);
        let kinetic = 0.5 * v.dot(&(mass_matrix::composite(&self.model, &kin).to_dense() * v));
        let m = &self.model;
        let centre_of_buoyancy = s.position + kin.rotation * l.hydrostatics.centroid;
        let buoyancy = m.density
            * m.gravity
            * l.hydrostatics.volume
            * (centre_of_buoyancy.z - l.surface_height);
        let centre_of_gravity = s.position + kin.rotation * m.hull.centre_of_gravity;
        let weight = -m.hull.mass * m.gravity * centre_of_gravity.z;
        let stops: f64 = (0..2)
            .map(|i| loads::stop_energy(&m.joint, s.limits[i], s.joints[i]))
            .sum();
        kinetic + buoyancy + weight + stops
    }

    /// Total linear momentum and angular momentum about the inertial origin of hull and wings
    /// (kg m/s, kg m²/s), inertial frame (added mass included, as fluid momentum).
    pub fn momentum(&self) -> (Vector3<f64>, Vector3<f64>) {
        let s = &self.state;
        let kin = Kinematics::new(&self.model, &s.position, &s.attitude, &s.joints);
        let h = mass_matrix::composite(&self.model, &kin).to_dense() * velocity_of(s);
        let linear = kin.rotation * Vector3::new(h[0], h[1], h[2]);
        let angular = kin.rotation * Vector3::new(h[3], h[4], h[5]) + s.position.cross(&linear);
        (linear, angular)
    }
}

/// The paper's initial state (§IV): η₁ = [0, 0, 0.05] m, η₂ = [0, 0, 180°], at rest.
pub fn paper_initial_state(limit: f64) -> State {
    State::at_rest(
        Vector3::new(0.0, 0.0, 0.05),
        [0.0, 0.0, std::f64::consts::PI],
        [0.0, 0.0],
        limit,
    )
}

fn check_range(name: &str, value: f64, lo: f64, hi: f64) -> Result<(), SimError> {
    if !value.is_finite() {
        return Err(SimError::NotFinite {
            name: name.into(),
            value,
        });
    }
    if value < lo || value > hi {
        return Err(SimError::OutOfRange {
            name: name.into(),
            value,
            range: format!("[{lo}, {hi}]"),
        });
    }
    Ok(())
}

/// [ν, q̇] of a state.
pub fn velocity_of(s: &State) -> Generalized {
    let mut v = Generalized::zeros();
    v.fixed_rows_mut::<6>(0).copy_from(&s.twist);
    v[6] = s.joint_rates[0];
    v[7] = s.joint_rates[1];
    v
}

fn pack(s: &State) -> Coordinates {
    let mut y = Coordinates::zeros();
    y.fixed_rows_mut::<3>(0).copy_from(&s.position);
    y[3] = s.attitude.w;
    y[4] = s.attitude.i;
    y[5] = s.attitude.j;
    y[6] = s.attitude.k;
    y[7] = s.joints[0];
    y[8] = s.joints[1];
    y.fixed_rows_mut::<6>(9).copy_from(&s.twist);
    y[15] = s.joint_rates[0];
    y[16] = s.joint_rates[1];
    y[17] = s.thrust;
    y[18] = s.propeller_energy;
    y[19] = s.rudder_energy;
    y
}

fn unpack(y: &Coordinates, time: f64, limits: [f64; 2], rudder: f64) -> State {
    let attitude = UnitQuaternion::new_normalize(Quaternion::new(y[3], y[4], y[5], y[6]));
    State {
        time,
        position: y.fixed_rows::<3>(0).into_owned(),
        attitude: attitude.into_inner(),
        joints: [y[7], y[8]],
        twist: y.fixed_rows::<6>(9).into_owned(),
        joint_rates: [y[15], y[16]],
        limits,
        thrust: y[17],
        propeller_energy: y[18],
        rudder,
        rudder_energy: y[19],
    }
}

/// The actuators through one physics step.
struct Actuators {
    /// Stop angles (rad), held.
    limits: [f64; 2],
    /// Thrust command (N), which the thrust lags.
    thrust_cmd: f64,
    /// Rudder deflection (rad), held.
    rudder: f64,
    /// Rudder rate over the step (rad/s).
    rudder_rate: f64,
}

/// ẏ at (t, y), with the stops and the rudder held and the thrust lagging its command.
#[inline]
fn derivative(
    model: &Model,
    sea: &Sea,
    path: DynamicsPath,
    t: f64,
    y: &Coordinates,
    actuators: &Actuators,
) -> Option<Coordinates> {
    let (limits, thrust_cmd) = (actuators.limits, actuators.thrust_cmd);
    let position = y.fixed_rows::<3>(0).into_owned();
    let attitude = Quaternion::new(y[3], y[4], y[5], y[6]);
    let joints = [y[7], y[8]];
    let velocity: Generalized = y.fixed_rows::<8>(9).into_owned();
    let thrust = y[17];
    let kin = Kinematics::new(model, &position, &attitude, &joints);
    let actuation = Actuation {
        limits,
        thrust,
        rudder: actuators.rudder,
        rudder_rate: actuators.rudder_rate,
    };
    let l = loads::compute(model, sea, &kin, &velocity, &actuation, t, true);
    let acc = match path {
        DynamicsPath::Fast => forward::accelerations(model, &kin, &velocity, &l)?,
        DynamicsPath::Algorithm1 => {
            forward::accelerations_algorithm1(model, sea, &kin, &velocity, &l, &actuation, t)?
        }
    };
    let linear = Vector3::new(velocity[0], velocity[1], velocity[2]);
    let omega = Quaternion::new(0.0, velocity[3], velocity[4], velocity[5]);
    let q_dot = attitude * omega * 0.5;
    let mut dy = Coordinates::zeros();
    dy.fixed_rows_mut::<3>(0)
        .copy_from(&(kin.rotation * linear));
    dy[3] = q_dot.w;
    dy[4] = q_dot.i;
    dy[5] = q_dot.j;
    dy[6] = q_dot.k;
    dy[7] = velocity[6];
    dy[8] = velocity[7];
    dy.fixed_rows_mut::<8>(9).copy_from(&acc);
    dy[17] = (thrust_cmd - thrust) / model.propeller.time_constant;
    dy[18] = l.propeller_power;
    dy[19] = l.rudder_power;
    Some(dy)
}
