//! The simulator: an immutable vehicle model, a sea, a state, a physics step. The control period is the caller's: a
//! command (stop angles, thrust) holds until changed, and `step` advances whole physics steps.

use nalgebra::Vector3;

use crate::checks;
use crate::dynamics::mass_matrix::{self, Matrix8};
use crate::error::{ConfigError, SimError};
use crate::kinematics::Kinematics;
use crate::loads::{self, Actuation, Generalized, Loads};
use crate::model::{Model, Perturbation, Physics};
use crate::params::{Config, CurrentParams, IntegratorMethod, SeaParams};
use crate::sea::{LaneTable, Sea, SeaPack, Tracker};
use crate::simd::{Lane4, Pack, WIDTH};
use crate::state::State;
use crate::step;
use crate::vehicle::paper::accept::StepBounds;
use crate::vehicle::paper::stage::{self, PackSteps};
use crate::vehicle::paper::{Carried, Controls, Paper};

pub use crate::stability::{
    Modes, REFERENCE_SPEED_M_S, RK4_STABLE_PRODUCT, StiffestMode, modes, stiffest_mode,
};

pub use crate::checks::MAX_DT;
pub use crate::vehicle::paper::stage::DynamicsPath;

/// Default physics step (s): resolves the stop contacts and the foil stall (docs/model.md §6).
pub const DEFAULT_DT: f64 = 0.001;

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

/// A simulated glider.
#[derive(Debug, Clone)]
pub struct Simulator {
    model: Model,
    sea: Sea,
    state: State,
    command: Command,
    dt: f64,
    path: DynamicsPath,
    perturbation: Perturbation,
    /// `rk4-split`'s substeps of each half step of the stop flow (1 for RK4).
    stop_substeps: f64,
    /// The incremental sea's probes (docs/model.md §2, "Summation"); idle for a direct sea.
    tracker: Tracker,
}

impl Simulator {
    /// A simulator for `config` with physics step `dt` (s), at the paper's initial state.
    pub fn new(config: Config, dt: f64) -> Result<Self, ConfigError> {
        checks::check_dt(dt)?;
        let sea = Sea::new(&config.sea, &config.current)?;
        let model = Model::new(config)?;
        checks::check_thrust_within_envelope(&model)?;
        let stop_substeps = checks::check_stops_and_step(&model, dt)?;
        let limit = model.physics.joint.limit;
        let state = paper_initial_state(limit);
        let mut tracker = Tracker::default();
        tracker.prepare(&sea, dt);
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
            perturbation: Perturbation::NONE,
            stop_substeps,
            tracker,
        })
    }

    /// The largest physics step (s) a simulator of `config` accepts with its integrator
    /// (`integrator.method`), at most [`MAX_DT`]: what [`Simulator::new`] checks `dt` against.
    pub fn largest_dt(config: &Config) -> Result<f64, ConfigError> {
        let model = Model::new(config.clone())?;
        Ok(modes(&model).max_dt(&model.config.integrator).min(MAX_DT))
    }

    /// The integrator in use (`integrator.method`).
    pub fn integrator(&self) -> IntegratorMethod {
        self.model.config.integrator.method
    }

    /// `rk4-split`'s RK4 substeps of each half step of the stop flow (1 for RK4).
    pub fn stop_substeps(&self) -> usize {
        self.stop_substeps as usize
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
            // The vehicle's config keeps the sea it sails in (`Simulator::config` reads the
            // sea's own copy).
            self.model.config.sea = sea;
            self.model.config.current = current;
        } else {
            let mut config = self.model.config.clone();
            config.sea = sea;
            config.current = current;
            let mut model = Model::new(config)?;
            let p = self.perturbation;
            model.perturb(&p);
            // The stop flow's substeps follow the water's density (the foils' damping); RK4
            // keeps the check it had (none here).
            let stop_substeps = match self.integrator() {
                IntegratorMethod::Rk4 => self.stop_substeps,
                IntegratorMethod::Rk4Split => checks::check_stops_and_step(&model, self.dt)?,
            };
            self.sea.set(&sea, &current)?;
            self.model = model;
            self.stop_substeps = stop_substeps;
        }
        self.tracker.prepare(&self.sea, self.dt);
        Ok(())
    }

    /// Changes the model's in-place parameters by `p` (from the configured values; see
    /// [`Perturbation`]). Allocates nothing. Checked as at construction (the physics step
    /// against the stiffest mode, the stops against the wings' loads); on error nothing
    /// changes.
    pub fn perturb(&mut self, p: &Perturbation) -> Result<(), ConfigError> {
        self.model.perturb(p);
        match checks::check_stops_and_step(&self.model, self.dt) {
            Err(e) => {
                // Back to the perturbation in effect (each application starts from the config).
                let previous = self.perturbation;
                self.model.perturb(&previous);
                Err(e)
            }
            Ok(stop_substeps) => {
                self.perturbation = *p;
                self.stop_substeps = stop_substeps;
                Ok(())
            }
        }
    }

    /// The perturbation in effect (all 1 unless [`Simulator::perturb`] changed it).
    pub fn perturbation(&self) -> Perturbation {
        self.perturbation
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
        // The incremental sea starts over from a direct sum (so a run from a state does not
        // depend on what came before it).
        self.tracker.invalidate();
        Ok(())
    }

    /// Starts over from `state`, with the commands back at the configured stop angle and zero
    /// thrust.
    pub fn reset(&mut self, state: State) -> Result<(), SimError> {
        self.set_state(state)?;
        self.command = Command {
            limits: [self.model.physics.joint.limit; 2],
            thrust: 0.0,
            rudder: 0.0,
        };
        Ok(())
    }

    /// Sets the stop-angle commands (rad) and thrust command (N), validated.
    pub fn set_command(&mut self, command: Command) -> Result<(), SimError> {
        let max = self.model.physics.joint.limit_max;
        // Static names: a valid command allocates nothing (this runs every control step).
        for (name, l) in ["limits[0]", "limits[1]"].iter().zip(command.limits) {
            checks::check_range(name, l, 0.0, max)?;
        }
        checks::check_range(
            "thrust",
            command.thrust,
            0.0,
            self.model.physics.propeller.max_thrust,
        )?;
        // Without a rudder the only valid command is 0 (the range [0, 0]).
        let rudder_max = self.model.physics.rudder.max_deflection;
        checks::check_range("rudder", command.rudder, -rudder_max, rudder_max)?;
        self.command = command;
        Ok(())
    }

    /// Advances `n` physics steps. On a result that is non-finite or outside the physical
    /// [envelope](crate::state::envelope) the state is left at the last physical step and
    /// [`SimError::Diverged`] is returned. Every
    /// [`CHECK_EVERY_STEPS`](crate::interrupt::CHECK_EVERY_STEPS) steps the calling thread's
    /// interrupt check runs, if one is installed ([`crate::interrupt::with_check`]); when it
    /// asks to stop, the state is left at the last completed step and
    /// [`SimError::Interrupted`] is returned.
    pub fn step(&mut self, n: usize) -> Result<(), SimError> {
        let controls = self.controls();
        let (model, sea, path) = (&self.model, &self.sea, self.path);
        let integrator = self.integrator();
        let tracker = self.tracker.cells();
        let mut x = Carried::of(&self.state);
        let mut outcome = Ok(());
        let stopped = |_, time, why: step::Stop| outcome = Err(why.error(time, ENVELOPE));
        // The integrator is chosen once per call, never per stage.
        match integrator {
            IntegratorMethod::Rk4 => step::run::<Paper, f64>(
                &mut x,
                true,
                &controls,
                n,
                |t, y, h, actuators| stage::rk4(model, sea, tracker, path, t, y, h, actuators),
                stopped,
            ),
            IntegratorMethod::Rk4Split => step::run::<Paper, f64>(
                &mut x,
                true,
                &controls,
                n,
                |t, y, h, actuators| {
                    stage::rk4_split(model, sea, tracker, path, t, y, h, actuators)
                },
                stopped,
            ),
        }
        self.state = x.state();
        outcome
    }

    /// What holds through this simulator's physics steps until the command changes.
    pub(crate) fn controls(&self) -> Controls {
        let dt = self.dt;
        Controls {
            dt,
            limits: self.command.limits,
            thrust: self.command.thrust,
            rudder: self.command.rudder,
            stop_move: self.model.physics.joint.limit_rate * dt,
            rudder_move: self.model.physics.rudder.rate * dt,
            stop_substeps: self.stop_substeps,
            bounds: self.step_bounds(),
        }
    }

    /// The bounds an accepted step from this simulator stays within.
    fn step_bounds(&self) -> StepBounds {
        let reach = MAX_STEP_FACTOR * crate::state::envelope::MAX_SPEED_M_S * self.dt;
        StepBounds {
            reach_squared: reach * reach,
            energy: MAX_STEP_FACTOR * self.max_propeller_power() * self.dt,
        }
    }

    /// Loads and kinematics at the current state (for diagnostics and logging).
    pub fn loads(&self) -> (Kinematics, Loads) {
        let s = &self.state;
        let kin = Kinematics::new(&self.model.physics, &s.position, &s.attitude, &s.joints);
        let act = Actuation {
            limits: s.limits,
            thrust: s.thrust,
            rudder: s.rudder,
            rudder_rate: 0.0,
        };
        let l = loads::compute(
            &self.model.physics,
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
        let kin = Kinematics::new(&self.model.physics, &s.position, &s.attitude, &s.joints);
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
        let buoyancy = m.physics.density
            * m.physics.gravity
            * l.hydrostatics.volume
            * (centre_of_buoyancy.z - l.surface_height);
        let centre_of_gravity = s.position + kin.rotation * m.physics.hull.centre_of_gravity;
        let weight = -m.physics.hull.mass * m.physics.gravity * centre_of_gravity.z;
        let stops: f64 = (0..2)
            .map(|i| loads::stop_energy(&m.physics.joint, s.limits[i], s.joints[i]))
            .sum();
        kinetic + buoyancy + weight + stops
    }

    /// Total linear momentum and angular momentum about the inertial origin of hull and wings
    /// (kg m/s, kg m²/s), inertial frame (added mass included, as fluid momentum).
    pub fn momentum(&self) -> (Vector3<f64>, Vector3<f64>) {
        let s = &self.state;
        let kin = Kinematics::new(&self.model.physics, &s.position, &s.attitude, &s.joints);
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

/// [ν, q̇] of a state.
pub fn velocity_of(s: &State) -> Generalized {
    let mut v = Generalized::zeros();
    v.fixed_rows_mut::<6>(0).copy_from(&s.twist);
    v[6] = s.joint_rates[0];
    v[7] = s.joint_rates[1];
    v
}

/// The outcome of a pack step for each lane: None for a lane that held no simulator.
pub type PackResults = [Option<Result<(), SimError>>; WIDTH];

impl Simulator {
    /// True when this simulator and `other` can be stepped in one pack: both on the fast
    /// dynamics path, with the same integrator and the same structural choices (buoyancy
    /// model, strip count, fitted vertical foils). Every number may differ (the physics step
    /// and `rk4-split`'s substep count too).
    pub fn packable_with(&self, other: &Simulator) -> bool {
        self.path == DynamicsPath::Fast
            && other.path == DynamicsPath::Fast
            && self.integrator() == other.integrator()
            && self.model.physics.same_structure(&other.model.physics)
    }
}

/// [`Simulator::step`]`(n)` for up to [`WIDTH`] simulators at once, in lanes, with
/// `steps` the pack step of each integrator (the simulators' own is used). Each lane's result and final state are bitwise those of its
/// own `step(n)`: a lane that diverges keeps its last accepted state and stops while the
/// others go on. Simulators that cannot share a pack ([`Simulator::packable_with`]) are
/// stepped one by one.
#[inline(always)]
pub(crate) fn step_pack_with<L: Lane4>(
    sims: &mut [Option<&mut Simulator>; WIDTH],
    n: usize,
    steps: PackSteps<L>,
) -> PackResults {
    let Some(first) = sims.iter().position(Option::is_some) else {
        return [const { None }; WIDTH];
    };
    let active: [bool; WIDTH] = std::array::from_fn(|l| sims[l].is_some());
    let packable = {
        let lead = sims[first].as_deref().expect("the first active lane");
        sims.iter().flatten().all(|s| lead.packable_with(s))
    };
    if !packable || active.iter().filter(|a| **a).count() < 2 {
        return std::array::from_fn(|l| sims[l].as_deref_mut().map(|s| s.step(n)));
    }
    let mut results: PackResults = std::array::from_fn(|l| active[l].then_some(Ok(())));
    // The pack's interleaved sea components and trackers, in this thread's table: filled here,
    // then read by every physics step of the call. It is moved out and back (not borrowed in
    // a closure, which would leave the pack step outside the kernel's instruction set) and
    // keeps its memory, so only the first call on a thread (or one with more components than
    // any before) allocates.
    let mut table = LANE_TABLE.take();
    let table = &mut table;
    let lanes: [Carried; WIDTH] = {
        let lead: &Simulator = sims[first].as_deref().expect("the first active lane");
        // Empty lanes compute a copy of the first simulator; their results are dropped.
        let refs: [&Simulator; WIDTH] = std::array::from_fn(|l| sims[l].as_deref().unwrap_or(lead));
        let physics: Physics<L> = Physics::pack(refs.map(|s| &s.model.physics));
        let sea = SeaPack::new(refs.map(|s| &s.sea), refs.map(|s| &s.tracker), table);
        let controls = refs.map(|s| s.controls());
        let controls: Controls<L> = Pack::pack(controls.each_ref());
        // The state stays packed through the n steps.
        let carried = refs.map(|s| Carried::of(&s.state));
        let integrate = match lead.integrator() {
            IntegratorMethod::Rk4 => steps.rk4,
            IntegratorMethod::Rk4Split => steps.rk4_split,
        };
        let mut x: Carried<L> = Pack::pack(carried.each_ref());
        step::run::<Paper, L>(
            &mut x,
            L::mask_from_array(active),
            &controls,
            n,
            |t, y, h, actuators| integrate(&physics, &sea, t, y, h, actuators),
            |stopped, time, why| {
                let (stopped, time) = (L::mask_to_array(stopped), time.to_array());
                for l in 0..WIDTH {
                    if stopped[l] {
                        results[l] = Some(Err(why.error(time[l], ENVELOPE)));
                    }
                }
            },
        );
        let lanes = x.lanes();
        for (l, sim) in sims.iter_mut().enumerate() {
            if let Some(sim) = sim {
                table.scatter(l, &sim.sea, &mut sim.tracker);
            }
        }
        lanes
    };
    LANE_TABLE.set(std::mem::take(table));
    for (sim, x) in sims.iter_mut().zip(lanes) {
        if let Some(sim) = sim {
            sim.state = x.state();
        }
    }
    results
}

thread_local! {
    /// The lane kernel's interleaved sea components ([`LaneTable`]), one per thread.
    pub(crate) static LANE_TABLE: std::cell::RefCell<LaneTable> = std::cell::RefCell::new(LaneTable::default());
}

/// What the paper vehicle's physical envelope bounds, as a divergence names it.
pub const ENVELOPE: &str = "hull speed and rates, joint rates and angles, depth, propeller \
     power; `waveglider.ENVELOPE` lists the bounds";

/// Bound of one accepted physics step relative to the envelope: the hull moves at most this
/// times the envelope speed × dt, the propeller uses at most this times its power bound × dt.
pub const MAX_STEP_FACTOR: f64 = 2.0;

impl Simulator {
    /// An upper bound of the propeller's electrical power at full thrust and any speed in the
    /// envelope (W): T (u + √(2T/(ρA))) / η_p ≥ T (u + v_i) / η_p.
    pub fn max_propeller_power(&self) -> f64 {
        let p = &self.model.physics.propeller;
        let t = p.max_thrust;
        let induced = (2.0 * t / (self.model.physics.density * p.disk_area)).sqrt();
        t * (crate::state::envelope::MAX_SPEED_M_S + induced) / p.efficiency
    }

    /// Checks a caller's state for this simulator: every entry finite, a unit quaternion,
    /// the stop angles within [0, L_max], the thrust within [0, T_max], a non-negative
    /// propeller energy and the physical envelope. The error names the entry, the range and
    /// the value.
    pub fn check_state(&self, state: &State) -> Result<(), SimError> {
        checks::check_state(&self.model, state)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::state::envelope::*;
    use crate::vehicle::paper::accept::accepted;

    /// The step acceptance in lanes makes the decision the state's own checks make:
    /// [`State::is_physical`] of the next state, the reach and the energy bound.
    #[test]
    fn acceptance_is_the_states_physical_check_and_the_step_bounds() {
        let sim = Simulator::new(Config::calibrated(), DEFAULT_DT).unwrap();
        let bounds = sim.step_bounds();
        let before = *sim.state();
        let edges = [
            0.0,
            0.5,
            MAX_SPEED_M_S,
            MAX_SPEED_M_S.next_up(),
            MAX_JOINT_ANGLE_RAD,
            MAX_JOINT_ANGLE_RAD.next_up(),
            MAX_JOINT_RATE_RAD_S,
            MAX_JOINT_RATE_RAD_S * 1.01,
            MAX_DEPTH_M.next_up(),
            f64::NAN,
            f64::INFINITY,
            -3.0,
        ];
        let mut seed = 7u64;
        let mut draw = |n: usize| {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 33) as usize % n
        };
        let (mut refused, mut accepted_count) = (0, 0);
        for _ in 0..20_000 {
            let mut next = before;
            next.time += sim.dt();
            // A few entries moved to an edge (or a little past one), the rest as they are.
            for _ in 0..1 + draw(3) {
                let v = edges[draw(edges.len())] * if draw(2) == 0 { 1.0 } else { -1.0 };
                match draw(9) {
                    0 => next.twist[draw(3)] = v,
                    1 => next.twist[3 + draw(3)] = v * 2.0,
                    2 => next.joint_rates[draw(2)] = v * 50.0,
                    3 => next.joints[draw(2)] = v * 0.3,
                    4 => next.position[draw(3)] = v * if draw(2) == 0 { 1e-3 } else { 250.0 },
                    5 => next.propeller_energy = v * 1e-3,
                    6 => next.limits[draw(2)] = v,
                    7 => next.rudder = v,
                    _ => next.rudder_energy = v,
                }
            }
            let gained = next.propeller_energy - before.propeller_energy;
            let expected = next.is_physical()
                && (next.position - before.position).norm_squared() <= bounds.reach_squared
                && (0.0..=bounds.energy).contains(&gained);
            let got = accepted(&Carried::of(&before).y, &Carried::of(&next), &bounds);
            assert_eq!(got, expected, "{next:?}");
            if got {
                accepted_count += 1;
            } else {
                refused += 1;
            }
        }
        assert!(
            refused > 1000 && accepted_count > 1000,
            "{refused} / {accepted_count}"
        );
    }
}
