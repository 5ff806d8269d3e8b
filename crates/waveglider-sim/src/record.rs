//! Sampled trajectories: the columns a user plots (paper Figs. 6–10) and a CSV writes.
//!
//! Angles in radians, velocities in m/s, forces in N. Yaw is unwrapped (continuous) so that
//! a glider heading 180° does not jump between ±π.

use std::f64::consts::PI;

use nalgebra::Vector3;

use crate::error::SimError;
use crate::loads::Loads;
use crate::sim::{Command, Simulator};
use crate::state::State;

/// What one sample's columns are computed from: the state, its loads and the quantities
/// several columns share.
struct Sample<'a> {
    sim: &'a Simulator,
    s: &'a State,
    l: Loads,
    /// (roll, pitch, yaw), yaw unwrapped against the previous sample.
    rpy: [f64; 3],
    /// Hull velocity in the inertial frame.
    vel: Vector3<f64>,
}

/// A column's value in a sample.
type Column = fn(&Sample<'_>) -> f64;

/// Every column, written once: its name and its value, in order.
const TABLE: [(&str, Column); 42] = [
    ("t", |x| x.s.time),
    ("x", |x| x.s.position.x),
    ("y", |x| x.s.position.y),
    ("z", |x| x.s.position.z),
    ("roll", |x| x.rpy[0]),
    ("pitch", |x| x.rpy[1]),
    ("yaw", |x| x.rpy[2]),
    ("vx", |x| x.vel.x),
    ("vy", |x| x.vel.y),
    ("vz", |x| x.vel.z),
    ("u", |x| x.s.twist[0]),
    ("v", |x| x.s.twist[1]),
    ("w", |x| x.s.twist[2]),
    ("p", |x| x.s.twist[3]),
    ("q", |x| x.s.twist[4]),
    ("r", |x| x.s.twist[5]),
    ("q1", |x| x.s.joints[0]),
    ("q2", |x| x.s.joints[1]),
    ("dq1", |x| x.s.joint_rates[0]),
    ("dq2", |x| x.s.joint_rates[1]),
    ("lift1", |x| x.l.foils[0].lift),
    ("lift2", |x| x.l.foils[1].lift),
    ("drag1", |x| x.l.foils[0].drag),
    ("drag2", |x| x.l.foils[1].drag),
    ("aoa1", |x| x.l.foils[0].angle_of_attack),
    ("aoa2", |x| x.l.foils[1].angle_of_attack),
    ("submerged_fraction", |x| {
        let dry = x.sim.model().physics.hull.dry_volume;
        (x.l.hydrostatics.volume / dry).clamp(0.0, 1.0)
    }),
    ("wave_height", |x| x.l.surface_height),
    ("depth", |x| x.s.position.z - x.l.surface_height),
    ("limit1", |x| x.s.limits[0]),
    ("limit2", |x| x.s.limits[1]),
    (State::KEYS.thrust, |x| x.s.thrust),
    ("propeller_power", |x| x.l.propeller_power),
    (State::KEYS.propeller_energy, |x| x.s.propeller_energy),
    ("energy", |x| x.sim.energy()),
    ("current_x", |x| x.sim.sea().current().velocity.x),
    ("current_y", |x| x.sim.sea().current().velocity.y),
    (State::KEYS.rudder, |x| x.s.rudder),
    ("rudder_force", |x| x.l.rudder.force.y),
    ("fin_force", |x| x.l.fin.force.y),
    ("rudder_torque", |x| x.l.rudder.hinge_torque),
    (State::KEYS.rudder_energy, |x| x.s.rudder_energy),
];

/// Column names, in the order of [`Trajectory::columns`].
pub const COLUMNS: [&str; TABLE.len()] = {
    let mut names = [""; TABLE.len()];
    let mut i = 0;
    while i < TABLE.len() {
        names[i] = TABLE[i].0;
        i += 1;
    }
    names
};

/// A trajectory sampled at fixed intervals, column by column.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Trajectory {
    /// One vector per entry of [`COLUMNS`].
    pub columns: Vec<Vec<f64>>,
}

impl Trajectory {
    fn with_capacity(n: usize) -> Self {
        Trajectory {
            columns: (0..COLUMNS.len()).map(|_| Vec::with_capacity(n)).collect(),
        }
    }

    /// The column called `name`.
    pub fn column(&self, name: &str) -> Option<&[f64]> {
        COLUMNS
            .iter()
            .position(|c| *c == name)
            .map(|i| self.columns[i].as_slice())
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.columns.first().map_or(0, Vec::len)
    }

    /// True when empty.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    fn push(&mut self, sim: &Simulator) {
        let s = sim.state();
        let (_, l) = sim.loads();
        let [roll, pitch, yaw] = s.rpy();
        let yaw = match self.column("yaw").and_then(<[f64]>::last) {
            Some(prev) => prev + wrap(yaw - prev),
            None => yaw,
        };
        let sample = Sample {
            sim,
            s,
            l,
            rpy: [roll, pitch, yaw],
            vel: s.inertial_velocity(),
        };
        for (col, (_, value)) in self.columns.iter_mut().zip(TABLE) {
            col.push(value(&sample));
        }
    }
}

fn wrap(angle: f64) -> f64 {
    (angle + PI).rem_euclid(2.0 * PI) - PI
}

/// Most samples one [`run`] keeps (42 columns of 8 bytes each: about 3.4 GB).
pub const MAX_SAMPLES: usize = 10_000_000;

/// Runs `sim` for `duration` seconds under `command`, sampling the state at t₀ and every
/// `sample_every` seconds (rounded to whole physics steps, at least one).
pub fn run(
    sim: &mut Simulator,
    duration: f64,
    sample_every: f64,
    command: Command,
) -> Result<Trajectory, SimError> {
    for (name, value) in [("duration", duration), ("sample_every", sample_every)] {
        if !value.is_finite() || value <= 0.0 {
            return Err(SimError::OutOfRange {
                name: name.into(),
                value,
                range: "(0, inf)".into(),
            });
        }
    }
    let dt = sim.dt();
    let total = (duration / dt).round() as usize;
    let stride = ((sample_every / dt).round() as usize).max(1);
    let samples = total / stride + 1;
    if samples > MAX_SAMPLES {
        return Err(SimError::OutOfRange {
            name: "samples (duration / sample_every)".into(),
            value: samples as f64,
            range: format!("[1, {MAX_SAMPLES}]; sample less often or run in pieces"),
        });
    }
    sim.set_command(command)?;
    let mut out = Trajectory::with_capacity(total / stride + 1);
    out.push(sim);
    let mut done = 0;
    while done < total {
        let n = stride.min(total - done);
        sim.step(n)?;
        done += n;
        out.push(sim);
    }
    Ok(out)
}
