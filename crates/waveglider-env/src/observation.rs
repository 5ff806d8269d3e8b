//! The observation: 22 float32 entries, each clipped to documented finite bounds.
//!
//! Body velocities and rates come from the hull's body-frame twist ν = [u v w p q r].

use std::f64::consts::{FRAC_PI_2, PI};

use waveglider_sim::Simulator;
use waveglider_sim::sea::Wave;
use waveglider_sim::state::envelope::{MAX_BODY_RATE_RAD_S as RATE, MAX_SPEED_M_S as SPEED};

/// Bound of the joint-rate entries (rad/s); tighter than the envelope's, clipped.
const JOINT_RATE: f64 = 100.0;

/// Number of entries.
pub const OBS_DIM: usize = 22;

/// One entry of the observation vector.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Entry {
    /// Short name (also the info/docs key).
    pub name: &'static str,
    /// Unit.
    pub unit: &'static str,
    /// Lower bound.
    pub low: f64,
    /// Upper bound.
    pub high: f64,
}

const fn entry(name: &'static str, unit: &'static str, low: f64, high: f64) -> Entry {
    Entry {
        name,
        unit,
        low,
        high,
    }
}

/// The layout, in order. Thrust's upper bound is replaced by T_max of the vehicle. The hull's
/// speed and rate bounds are the simulator's physical envelope, so a state the simulator keeps
/// is never clipped there.
pub const LAYOUT: [Entry; OBS_DIM] = [
    entry("u", "m/s", -SPEED, SPEED),
    entry("v", "m/s", -SPEED, SPEED),
    entry("w", "m/s", -SPEED, SPEED),
    entry("p", "rad/s", -RATE, RATE),
    entry("q", "rad/s", -RATE, RATE),
    entry("r", "rad/s", -RATE, RATE),
    entry("roll", "rad", -PI, PI),
    entry("pitch", "rad", -FRAC_PI_2, FRAC_PI_2),
    entry("sin_heading", "-", -1.0, 1.0),
    entry("cos_heading", "-", -1.0, 1.0),
    entry("depth", "m", -10.0, 10.0),
    entry("q1", "rad", -PI, PI),
    entry("q2", "rad", -PI, PI),
    entry("dq1", "rad/s", -JOINT_RATE, JOINT_RATE),
    entry("dq2", "rad/s", -JOINT_RATE, JOINT_RATE),
    entry("limit1", "rad", 0.0, FRAC_PI_2),
    entry("limit2", "rad", 0.0, FRAC_PI_2),
    entry("thrust", "N", 0.0, 1.0),
    entry("sin_wave_phase", "-", -1.0, 1.0),
    entry("cos_wave_phase", "-", -1.0, 1.0),
    entry("amplitude", "m", 0.0, 1.0),
    entry("frequency", "rad/s", 0.0, 4.0),
];

/// Index of the thrust entry.
pub const THRUST: usize = 17;

/// (low, high) bounds for a vehicle with maximum thrust `max_thrust` (N).
pub fn bounds(max_thrust: f64) -> ([f32; OBS_DIM], [f32; OBS_DIM]) {
    let mut low = [0.0f32; OBS_DIM];
    let mut high = [0.0f32; OBS_DIM];
    for (i, e) in LAYOUT.iter().enumerate() {
        low[i] = e.low as f32;
        high[i] = e.high as f32;
    }
    high[THRUST] = max_thrust.max(1e-6) as f32;
    (low, high)
}

/// Writes the observation of `sim` into `out` (length [`OBS_DIM`]), clipped to the bounds.
/// Non-finite values (never produced by a finite state) are written as 0.
#[inline]
pub fn write(sim: &Simulator, out: &mut [f32]) {
    let s = sim.state();
    let model = sim.model();
    // The v0 task's sea is regular (its reset sets it so).
    let wave = sim.sea().regular().unwrap_or(&Wave::CALM);
    let [roll, pitch, yaw] = s.rpy();
    let phase = wave.phase_at(s.position.x, s.time);
    let (sin_phase, cos_phase) = phase.sin_cos();
    let surface = -wave.amplitude * cos_phase;
    let (sin_heading, cos_heading) = yaw.sin_cos();
    let t = &s.twist;
    let values = [
        t[0],
        t[1],
        t[2],
        t[3],
        t[4],
        t[5],
        roll,
        pitch,
        sin_heading,
        cos_heading,
        s.position.z - surface,
        s.joints[0],
        s.joints[1],
        s.joint_rates[0],
        s.joint_rates[1],
        s.limits[0],
        s.limits[1],
        s.thrust,
        sin_phase,
        cos_phase,
        wave.amplitude,
        wave.frequency,
    ];
    let max_thrust = model.physics.propeller.max_thrust.max(1e-6);
    for (i, (slot, v)) in out.iter_mut().zip(values).enumerate() {
        let high = if i == THRUST {
            max_thrust
        } else {
            LAYOUT[i].high
        };
        *slot = if v.is_finite() {
            v.clamp(LAYOUT[i].low, high) as f32
        } else {
            0.0
        };
    }
}
