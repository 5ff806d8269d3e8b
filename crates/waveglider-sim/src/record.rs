//! Sampled trajectories: the columns a user plots (paper Figs. 6–10) and a CSV writes.
//!
//! Angles in radians, velocities in m/s, forces in N. Yaw is unwrapped (continuous) so that
//! a glider heading 180° does not jump between ±π.

use std::f64::consts::PI;

use crate::error::SimError;
use crate::sim::{Command, Simulator};

/// Column names, in the order of [`Trajectory::columns`].
pub const COLUMNS: [&str; 42] = [
    "t",
    "x",
    "y",
    "z",
    "roll",
    "pitch",
    "yaw",
    "vx",
    "vy",
    "vz",
    "u",
    "v",
    "w",
    "p",
    "q",
    "r",
    "q1",
    "q2",
    "dq1",
    "dq2",
    "lift1",
    "lift2",
    "drag1",
    "drag2",
    "aoa1",
    "aoa2",
    "submerged_fraction",
    "wave_height",
    "depth",
    "limit1",
    "limit2",
    "thrust",
    "propeller_power",
    "propeller_energy",
    "energy",
    "current_x",
    "current_y",
    "rudder",
    "rudder_force",
    "fin_force",
    "rudder_torque",
    "rudder_energy",
];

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
        let yaw = match self.columns[6].last() {
            Some(prev) => prev + wrap(yaw - prev),
            None => yaw,
        };
        let vel = s.inertial_velocity();
        let t = &s.twist;
        let dry = sim.model().hull.dry_volume;
        let row = [
            s.time,
            s.position.x,
            s.position.y,
            s.position.z,
            roll,
            pitch,
            yaw,
            vel.x,
            vel.y,
            vel.z,
            t[0],
            t[1],
            t[2],
            t[3],
            t[4],
            t[5],
            s.joints[0],
            s.joints[1],
            s.joint_rates[0],
            s.joint_rates[1],
            l.foils[0].lift,
            l.foils[1].lift,
            l.foils[0].drag,
            l.foils[1].drag,
            l.foils[0].angle_of_attack,
            l.foils[1].angle_of_attack,
            (l.hydrostatics.volume / dry).clamp(0.0, 1.0),
            l.surface_height,
            s.position.z - l.surface_height,
            s.limits[0],
            s.limits[1],
            s.thrust,
            l.propeller_power,
            s.propeller_energy,
            sim.energy(),
            sim.sea().current().velocity.x,
            sim.sea().current().velocity.y,
            s.rudder,
            l.rudder.force.y,
            l.fin.force.y,
            l.rudder.hinge_torque,
            s.rudder_energy,
        ];
        for (col, v) in self.columns.iter_mut().zip(row) {
            col.push(v);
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
