//! The rudder and the fin: their force law against a hand computation, symmetry, momentum
//! balance, and the course-keeping targets of the `stabilised` vehicle. Run in release mode.

use std::f64::consts::PI;

use nalgebra::Vector3;
use waveglider_sim::autopilot::{HeadingHold, wrap};
use waveglider_sim::foil::Foil;
use waveglider_sim::params::{SeaKind, SeaParams};
use waveglider_sim::sim::Command;
use waveglider_sim::{Config, DEFAULT_DT, Preset, Simulator, State};

fn calm_stabilised() -> Config {
    let mut c = Config::stabilised();
    c.sea.amplitude_m = 0.0;
    c
}

/// A simulator gliding forward at `speed` (m/s), level, the rudder already at `rudder`.
fn gliding(config: Config, speed: f64, rudder: f64) -> Simulator {
    let mut sim = Simulator::new(config, DEFAULT_DT).unwrap();
    let mut s = State::at_rest(
        Vector3::new(0.0, 0.0, 0.1),
        [0.0, 0.0, 0.3],
        [0.0, 0.0],
        0.35,
    );
    s.twist[0] = speed;
    s.rudder = rudder;
    sim.set_state(s).unwrap();
    sim
}

#[test]
fn the_rudder_force_is_the_foil_law_by_hand() {
    let c = calm_stabilised();
    let (density, area) = (c.sea.density_kg_m3, c.rudder.chord_m * c.rudder.span_m);
    let foil = Foil::default();
    let speed = 0.6;
    for deg in [2.0, 5.0, 9.0, 15.0, 30.0] {
        let delta = f64::to_radians(deg);
        let sim = gliding(c.clone(), speed, delta);
        let (_, loads) = sim.loads();
        // The water at rest meets the blade at α = δ: drag against the motion, lift to port
        // (the flow is turned to starboard by the trailing edge).
        let (cl, cd) = foil.coefficients(delta);
        let q = 0.5 * density * area * speed * speed;
        let f = loads.rudder.force;
        assert!((f.x + q * cd).abs() < 1e-12 * q, "{deg}°: {f}");
        assert!((f.y + q * cl).abs() < 1e-12 * q, "{deg}°: {f}");
        assert!(f.z.abs() < 1e-15);
        assert!((loads.rudder.foil.angle_of_attack - delta).abs() < 1e-12);
        // Its moment about the stock: the centre of pressure 0.05 chord behind it.
        let lever = (c.rudder.stock_chord_fraction - 0.25) * c.rudder.chord_m;
        let (s, co) = delta.sin_cos();
        let torque = lever * co * f.y + lever * s * f.x;
        assert!((loads.rudder.hinge_torque - torque).abs() < 1e-12, "{deg}°");
    }
}

#[test]
fn no_deflection_no_sideslip_no_side_force_and_mirrored_commands_mirror() {
    let c = calm_stabilised();
    let (_, straight) = gliding(c.clone(), 0.5, 0.0).loads();
    assert_eq!(straight.rudder.force.y, 0.0);
    assert!(straight.rudder.force.x < 0.0, "the blade's drag");
    for delta in [0.05, 0.2, 0.5] {
        let (_, right) = gliding(c.clone(), 0.5, delta).loads();
        let (_, left) = gliding(c.clone(), 0.5, -delta).loads();
        assert_eq!(right.rudder.force.y, -left.rudder.force.y);
        assert_eq!(right.rudder.force.x, left.rudder.force.x);
        assert_eq!(right.rudder.hinge_torque, -left.rudder.hinge_torque);
    }
    let mut with_fin = c.clone();
    with_fin.fin.enabled = true;
    let (_, fin) = gliding(with_fin.clone(), 0.5, 0.0).loads();
    assert_eq!(fin.fin.force.y, 0.0);
    // Sideslip to starboard: the fin pushes back to port.
    let mut sim = gliding(with_fin, 0.5, 0.0);
    let mut s = *sim.state();
    s.twist[1] = 0.1;
    sim.set_state(s).unwrap();
    assert!(sim.loads().1.fin.force.y < 0.0);
}

#[test]
fn a_positive_rudder_turns_the_glider_to_starboard() {
    let mut sim = gliding(calm_stabilised(), 0.5, 0.3);
    sim.set_command(Command {
        limits: [0.35; 2],
        thrust: 1.0,
        rudder: 0.3,
    })
    .unwrap();
    let yaw0 = sim.state().rpy()[2];
    sim.step(3000).unwrap();
    assert!(sim.state().twist[5] > 0.0 && sim.state().rpy()[2] > yaw0 + 0.05);
}

#[test]
fn momentum_changes_by_the_rudder_and_fin_forces_alone() {
    // No gravity, no hull damping or added mass, no wing foils: the only external forces are
    // the rudder's and the fin's, so dP/dt = R (F_rudder + F_fin).
    let mut c = calm_stabilised();
    c.fin.enabled = true;
    c.sea.gravity_m_s2 = 0.0;
    c.hull.added_mass = [0.0; 6];
    c.hull.linear_damping = [0.0; 6];
    c.hull.quadratic_damping = [0.0; 6];
    c.wing.area_factor = 0.0;
    // Without hull damping a propeller could drive the hull out of the envelope: none.
    c.propeller.max_thrust_n = 0.0;
    // The rudder already at its command: held through every step, so the trapezoid rule
    // integrates the same force the integrator applies.
    let mut sim = gliding(c, 0.6, 0.4);
    let mut s = *sim.state();
    s.twist[1] = 0.05;
    s.twist[5] = 0.2;
    sim.set_state(s).unwrap();
    sim.set_command(Command {
        limits: [0.35; 2],
        thrust: 0.0,
        rudder: 0.4,
    })
    .unwrap();
    let force = |sim: &Simulator| {
        let (kin, l) = sim.loads();
        kin.rotation * (l.rudder.force + l.fin.force)
    };
    let (p0, _) = sim.momentum();
    let mut impulse = Vector3::zeros();
    let mut f_prev = force(&sim);
    let mut scale = 0.0;
    for _ in 0..3000 {
        sim.step(1).unwrap();
        let f = force(&sim);
        impulse += (f + f_prev) * (0.5 * DEFAULT_DT);
        scale += f.norm() * DEFAULT_DT;
        f_prev = f;
    }
    let (p, _) = sim.momentum();
    let error = (p - p0 - impulse).norm();
    assert!(scale > 0.05, "the parts must push: {scale}");
    assert!(
        error < 1e-4 * scale,
        "momentum balance off by {error} (impulse {scale})"
    );
}

/// Holds `relative` (deg; 0 = head seas, 180 = following) in `sea` starting 20° off, with
/// the default PD at 10 Hz; (RMS heading error after 20 s in degrees, speed made good along
/// the heading in m/s).
fn hold(sea: SeaParams, relative_deg: f64, duration: f64) -> (f64, f64) {
    let mut config = Config::stabilised();
    config.sea = sea;
    let from = sea.direction_deg.to_radians() + PI;
    let target = wrap(from - relative_deg.to_radians());
    let mut sim = Simulator::new(config, DEFAULT_DT).unwrap();
    let start = State::at_rest(
        Vector3::new(0.0, 0.0, 0.05),
        [0.0, 0.0, target + 20f64.to_radians()],
        [0.0, 0.0],
        sim.model().physics.joint.limit,
    );
    sim.reset(start).unwrap();
    let pd = HeadingHold::default();
    let base = sim.command();
    let (mut sum2, mut n) = (0.0, 0);
    let mut start_position = None;
    let steps = (duration / 0.1) as usize;
    for k in 0..steps {
        let command = pd.steer(&sim, target, base);
        sim.set_command(command).unwrap();
        sim.step(100).unwrap();
        let t = (k + 1) as f64 * 0.1;
        if t > 20.0 {
            let e = wrap(sim.state().rpy()[2] - target).to_degrees();
            sum2 += e * e;
            n += 1;
            start_position.get_or_insert(sim.state().position);
        }
    }
    let travelled = sim.state().position - start_position.unwrap();
    let along = travelled.x * target.cos() + travelled.y * target.sin();
    ((sum2 / n as f64).sqrt(), along / (duration - 20.0))
}

fn nominal_jonswap() -> SeaParams {
    let mut sea = Config::default().sea;
    sea.kind = SeaKind::Jonswap;
    sea.significant_height_m = 4.0 * 0.25 / 2f64.sqrt();
    sea.peak_period_s = 2.0 * PI / 2.5;
    sea.seed = 1;
    sea
}

#[test]
fn the_stabilised_glider_holds_head_and_beam_seas() {
    let regular = Config::default().sea;
    for relative in [0.0, 90.0] {
        let (rms, speed) = hold(regular, relative, 60.0);
        assert!(rms <= 5.0, "regular, {relative}°: RMS {rms:.2}°");
        assert!(speed > 0.0, "regular, {relative}°: speed made good {speed}");
        let (rms, _) = hold(nominal_jonswap(), relative, 60.0);
        assert!(rms <= 8.0, "JONSWAP, {relative}°: RMS {rms:.2}°");
    }
}

#[test]
fn the_rudder_at_zero_costs_little_speed_in_head_seas() {
    let run = |config: Config| {
        let mut sim = Simulator::new(config, DEFAULT_DT).unwrap();
        let command = sim.command();
        let log = waveglider_sim::record::run(&mut sim, 30.0, 0.01, command).unwrap();
        let x = log.column("x").unwrap();
        (x[x.len() - 1] - x[1000]) / 20.0
    };
    let without = run(Preset::Default.config());
    let with = run(Preset::Stabilised.config());
    assert!(without < 0.0 && with < 0.0, "{without} {with}");
    assert!((with / without - 1.0).abs() < 0.05, "{with} vs {without}");
}
