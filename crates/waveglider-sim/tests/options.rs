//! The physics options beyond the paper (docs/model.md §2.3, §3.4, §4.3): the hull's
//! Froude–Krylov and added-mass inertia forces, the wings' added mass, Wheeler stretching.
//! Each is checked against a closed form or an invariant, and the lane kernel against the
//! scalar path with them on. Run in release mode.

use nalgebra::{Cholesky, Quaternion, Vector3, Vector6};
use proptest::prelude::*;
use waveglider_sim::dynamics::{forward, mass_matrix};
use waveglider_sim::kinematics::Kinematics;
use waveglider_sim::loads::{self, Actuation, Generalized};
use waveglider_sim::model::{JOINT_AXIS, Model};
use waveglider_sim::params::{CurrentParams, SeaKind, Spreading, Stretching, Wavenumber};
use waveglider_sim::sea::Sea;
use waveglider_sim::sim::{Command, velocity_of};
use waveglider_sim::simd::kernel::{self, Isa};
use waveglider_sim::{Config, DEFAULT_DT, Simulator, State};

/// Every option on.
fn with_options(mut c: Config) -> Config {
    c.hull.froude_krylov = true;
    c.wing.added_mass_factor = 1.0;
    c.sea.stretching = Stretching::Wheeler;
    c
}

/// Calm water, no damping, no friction, no foil forces, elastic stops (as the invariants).
fn conservative_config() -> Config {
    let mut c = Config::default();
    c.sea.amplitude_m = 0.0;
    c.hull.linear_damping = [0.0; 6];
    c.hull.quadratic_damping = [0.0; 6];
    c.joint.friction_n_m_s_rad = 0.0;
    c.joint.stop_damping_n_m_s_rad = 0.0;
    c.wing.area_factor = 0.0;
    c.propeller.max_thrust_n = 0.0;
    c
}

#[test]
fn every_preset_has_the_options_off() {
    for c in [
        Config::default(),
        Config::paper_literal(),
        Config::stabilised(),
    ] {
        assert!(!c.hull.froude_krylov);
        assert_eq!(c.wing.added_mass_factor, 0.0);
        assert_eq!(c.sea.stretching, Stretching::Clamp);
    }
}

/// A sphere of radius R held fixed at depth z₀ in a regular deep-water wave: the incident
/// pressure p = ρ (A ω²/k) e^{−kz} cos θ (linearised Bernoulli, −ρ ∂φ/∂t with
/// φ = (A ω/k) e^{−kz} sin θ, NED) integrated over the sphere, F = −∮ p n dS, against the
/// code's Froude–Krylov force; with the sphere's added mass ½ ρ V the total is 3/2 of it.
#[test]
fn a_held_sphere_feels_the_froude_krylov_force_of_the_closed_form() {
    let radius = 0.3;
    let mut c = Config::default();
    c.sea.amplitude_m = 0.2;
    c.sea.frequency_rad_s = 2.0;
    c.sea.wavenumber_rad_m = Wavenumber::Explicit(2.0 * 2.0 / 9.81);
    c.hull.semi_axes_m = [radius; 3];
    c.hull.centre_of_gravity_m = [0.0; 3];
    c.hull.inertia_kg_m2 = Some([1.0; 3]);
    c.hull.reserve_buoyancy_kg = 10.0;
    let rho = c.sea.density_kg_m3;
    let volume = 4.0 / 3.0 * std::f64::consts::PI * radius.powi(3);
    c.hull.linear_damping = [0.0; 6];
    c.hull.quadratic_damping = [0.0; 6];
    c.wing.area_factor = 0.0;
    c.propeller.max_thrust_n = 0.0;
    let (a, w, k) = (0.2, 2.0, 2.0 * 2.0 / 9.81);
    for (froude_krylov, added) in [(true, 0.0), (true, 0.5), (false, 0.5)] {
        let mut c = c.clone();
        c.hull.froude_krylov = froude_krylov;
        c.hull.added_mass = [
            added * rho * volume,
            added * rho * volume,
            added * rho * volume,
            0.0,
            0.0,
            0.0,
        ];
        let sea = Sea::new(&c.sea, &c.current).unwrap();
        let model = Model::new(c).unwrap();
        for (x0, z0, t) in [(0.0, 1.0, 0.0), (1.3, 0.8, 0.7), (-2.0, 2.0, 3.1)] {
            let kin = Kinematics::new(
                &model.physics,
                &Vector3::new(x0, 0.0, z0),
                &Quaternion::identity(),
                &[0.0, 0.0],
            );
            let act = Actuation {
                limits: [0.3; 2],
                thrust: 0.0,
                rudder: 0.0,
                rudder_rate: 0.0,
            };
            let l = loads::compute(
                &model.physics,
                &sea,
                &kin,
                &Generalized::zeros(),
                &act,
                t,
                false,
            );
            // The closed form: the pressure over the sphere, midpoint rule in cos(polar) and
            // azimuth.
            let (n_mu, n_phi) = (400, 64);
            let mut f = Vector3::zeros();
            for i in 0..n_mu {
                let mu = -1.0 + (i as f64 + 0.5) * 2.0 / n_mu as f64;
                let s = (1.0 - mu * mu).sqrt();
                for j in 0..n_phi {
                    let phi = (j as f64 + 0.5) * 2.0 * std::f64::consts::PI / n_phi as f64;
                    let n = Vector3::new(s * phi.cos(), s * phi.sin(), mu);
                    let p = Vector3::new(x0, 0.0, z0) + n * radius;
                    let theta = k * p.x - w * t;
                    let pressure = rho * a * w * w / k * (-k * p.z).exp() * theta.cos();
                    let area = radius
                        * radius
                        * (2.0 / n_mu as f64)
                        * (2.0 * std::f64::consts::PI / n_phi as f64);
                    f -= n * pressure * area;
                }
            }
            let expected = if froude_krylov {
                f * (1.0 + added)
            } else {
                Vector3::zeros()
            };
            let got = Vector3::new(l.hull[0], l.hull[1], l.hull[2]);
            let scale = f.norm();
            assert!(scale > 10.0, "the wave must push: {scale} N");
            if froude_krylov {
                assert!(
                    (got - expected).norm() < 1e-4 * scale,
                    "added {added}: {got} vs {expected}"
                );
                // A sphere takes no moment about its centre.
                assert!(Vector3::new(l.hull[3], l.hull[4], l.hull[5]).norm() < 1e-9 * scale);
            } else {
                // Without the option only the (zero-velocity, isotropic) added-mass Coriolis
                // is there, which vanishes.
                assert!(got.norm() < 1e-9 * scale, "{got}");
            }
        }
    }
}

/// The joint angle's mean period over `cycles` oscillations from `q0`, both wings started
/// together (the symmetric mode), in calm water on the stop springs of a zero stop angle.
fn flapping_period(config: &Config, q0: f64, cycles: usize) -> f64 {
    let dt = 2e-5;
    let mut sim = Simulator::new(config.clone(), dt).unwrap();
    let start = State::at_rest(
        Vector3::new(0.0, 0.0, 0.06),
        [0.0, 0.0, std::f64::consts::PI],
        [q0, q0],
        0.0,
    );
    sim.reset(start).unwrap();
    let (mut crossings, mut last, mut first) = (0usize, q0, None);
    let mut t_last = 0.0;
    while crossings < 2 * cycles + 1 {
        sim.step(1).unwrap();
        let q = sim.state().joints[0];
        let t = sim.state().time;
        if q.signum() != last.signum() {
            // Linear interpolation of the crossing time.
            let tc = t - dt * q / (q - last);
            if first.is_none() {
                first = Some(tc);
            }
            t_last = tc;
            crossings += 1;
        }
        last = q;
    }
    (t_last - first.unwrap()) / cycles as f64
}

/// The effective inertia of the wings' symmetric mode at q = 0 from M⁻¹ (the hull free).
fn symmetric_mode_inertia(config: &Config) -> f64 {
    let model = Model::new(config.clone()).unwrap();
    let kin = Kinematics::new(
        &model.physics,
        &Vector3::zeros(),
        &Quaternion::identity(),
        &[0.0, 0.0],
    );
    let inv = mass_matrix::composite(&model, &kin)
        .to_dense()
        .try_inverse()
        .unwrap();
    1.0 / (inv[(6, 6)] + inv[(6, 7)])
}

#[test]
fn added_mass_lowers_a_wings_natural_frequency_as_the_inertia_predicts() {
    let mut c = conservative_config();
    c.joint.limit_deg = 0.0;
    let mut heavy = c.clone();
    heavy.wing.added_mass_factor = 1.0;
    let q0 = 4f64.to_radians();
    let (p0, p1) = (flapping_period(&c, q0, 4), flapping_period(&heavy, q0, 4));
    let (i0, i1) = (symmetric_mode_inertia(&c), symmetric_mode_inertia(&heavy));
    // A conservative one-degree-of-freedom oscillator's period at a given amplitude scales
    // as √I for the same potential (T = ∮ dq √(I / 2(E − V))); the hull, 30× slower, barely
    // takes part.
    let (measured, predicted) = (p1 / p0, (i1 / i0).sqrt());
    eprintln!("periods {p0:.5} s, {p1:.5} s: ratio {measured:.4}, √(I₁/I₀) = {predicted:.4}");
    assert!(
        measured > 1.5,
        "added mass must slow the flapping: {measured}"
    );
    assert!(
        (measured / predicted - 1.0).abs() < 0.01,
        "{measured} vs {predicted}"
    );
    // The added inertia about the hinge, Sᵀ I_a S = m_a x_m² + I_θ (flat plate, strip
    // theory), is what the mode gains, up to the hull's share of the motion.
    let (chord, span, rho) = (c.wing.chord_m, c.wing.span_m, c.sea.density_kg_m3);
    let pi = std::f64::consts::PI;
    let hinge_added = rho * pi * chord * chord / 4.0 * span * (0.5 * chord).powi(2)
        + rho * pi * chord.powi(4) / 128.0 * span;
    let model = Model::new(heavy.clone()).unwrap();
    let i_a = model.physics.wings[0].added_inertia[(JOINT_AXIS, JOINT_AXIS)];
    assert!((i_a - hinge_added).abs() < 1e-12 * hinge_added);
    // The joint's own diagonal of M gains exactly that; the symmetric mode gains less,
    // because the plates' heave added mass also drags the hull along.
    let m_of = |c: &Config| {
        let model = Model::new(c.clone()).unwrap();
        let kin = Kinematics::new(
            &model.physics,
            &Vector3::zeros(),
            &Quaternion::identity(),
            &[0.0, 0.0],
        );
        mass_matrix::composite(&model, &kin).to_dense()
    };
    let gained = m_of(&heavy)[(6, 6)] - m_of(&c)[(6, 6)];
    assert!(
        (gained - hinge_added).abs() < 1e-12,
        "{gained} vs {hinge_added}"
    );
    assert!(i1 - i0 > 0.4 * hinge_added && i1 - i0 < hinge_added);
    // And the stop's frequency √(k/I) with the stiffness beyond the onset.
    let k = c.joint.stop_stiffness_n_m_rad;
    let omega = 2.0 * pi / p1;
    assert!(
        (omega / (k / i1).sqrt() - 1.0).abs() < 0.1,
        "{omega} vs {}",
        (k / i1).sqrt()
    );
}

/// Runs `sim` for `seconds` and returns (largest |E − E₀|, largest kinetic energy).
fn energy_drift(sim: &mut Simulator, seconds: f64) -> (f64, f64) {
    let e0 = sim.energy();
    let (mut drift, mut kinetic) = (0.0f64, 0.0f64);
    let stride = (0.01 / sim.dt()).round() as usize;
    for _ in 0..(seconds / 0.01).round() as usize {
        sim.step(stride).unwrap();
        drift = drift.max((sim.energy() - e0).abs());
        let v = velocity_of(sim.state());
        kinetic = kinetic.max(0.5 * v.dot(&(sim.mass_matrix() * v)));
    }
    (drift, kinetic)
}

#[test]
fn energy_is_conserved_in_calm_water_with_every_option_on() {
    // As the invariant without the options: heave, pitch and roll released from a small
    // offset, the frictionless wings (now with their added mass) swing freely.
    let mut config = with_options(conservative_config());
    config.joint.limit_deg = 70.0;
    let mut sim = Simulator::new(config, DEFAULT_DT).unwrap();
    let limit = sim.model().physics.joint.limit;
    let start = State::at_rest(
        Vector3::new(0.0, 0.0, 0.06),
        [0.01, 0.02, std::f64::consts::PI],
        [0.0, 0.0],
        limit,
    );
    sim.reset(start).unwrap();
    let (drift, kinetic) = energy_drift(&mut sim, 20.0);
    let relative = drift / kinetic;
    assert!(kinetic > 0.01, "the vehicle must move: {kinetic} J");
    assert!(sim.state().joints[0].abs() > 0.01 || sim.state().joint_rates[0].abs() > 0.01);
    assert!(relative < 1e-6, "relative drift {relative:e}");
}

#[test]
fn momentum_with_the_wings_added_mass_is_conserved_without_gravity() {
    // Kirchhoff: body plus fluid impulse is conserved in an unbounded fluid at rest.
    let mut c = with_options(conservative_config());
    c.sea.gravity_m_s2 = 0.0;
    c.hull.added_mass = [0.0; 6];
    c.joint.stop_damping_n_m_s_rad = 5.0;
    c.joint.friction_n_m_s_rad = 0.1;
    let mut sim = Simulator::new(c, DEFAULT_DT).unwrap();
    let limit = sim.model().physics.joint.limit;
    let mut s = State::at_rest(
        Vector3::new(0.0, 0.0, 0.12),
        [0.04, 0.06, std::f64::consts::PI],
        [0.1, -0.05],
        limit,
    );
    s.twist = Vector6::new(0.2, 0.05, -0.1, 0.3, -0.1, 0.05);
    s.joint_rates = [2.0, -3.0];
    sim.reset(s).unwrap();
    let (l0, a0) = sim.momentum();
    let mut swing = 0.0f64;
    for _ in 0..300 {
        sim.step(10).unwrap();
        let (l, a) = sim.momentum();
        assert!((l - l0).norm() < 1e-7 * l0.norm(), "{l} vs {l0}");
        assert!((a - a0).norm() < 1e-7 * a0.norm(), "{a} vs {a0}");
        swing = swing.max(sim.state().joint_rates[0].abs());
    }
    assert!(swing > 0.5, "the wings must swing during the test");
}

#[test]
fn algorithm1_and_the_fast_path_agree_with_every_option_on() {
    for mut config in [Config::default(), Config::paper_literal()] {
        config.sea.kind = SeaKind::Jonswap;
        config.current.speed_m_s = 0.3;
        config.current.direction_deg = 40.0;
        config.sea.direction_deg = 20.0;
        let config = with_options(config);
        let sea = Sea::new(&config.sea, &config.current).unwrap();
        let model = Model::new(config).unwrap();
        for n in 0..20 {
            let f = n as f64;
            let mut s = State::at_rest(
                Vector3::new(0.3 * f - 2.0, 0.1 * f, 0.1 + 0.02 * f),
                [0.02 * f - 0.2, 0.3 - 0.03 * f, 0.3 * f],
                [0.05 * f - 0.5, 0.4 - 0.04 * f],
                model.physics.joint.limit,
            );
            s.twist = Vector6::from_fn(|i, _| ((i as f64 + 1.0) * 0.7 * (f + 1.0)).sin());
            s.joint_rates = [(f * 1.3).cos() * 2.0, (f * 0.9).sin() * 2.0];
            s.time = 0.37 * f;
            let kin = Kinematics::new(&model.physics, &s.position, &s.attitude, &s.joints);
            let act = Actuation {
                limits: s.limits,
                thrust: 1.0,
                rudder: 0.0,
                rudder_rate: 0.0,
            };
            let fast = mass_matrix::composite(&model, &kin).to_dense();
            let reference = mass_matrix::algorithm1(&model, &sea, &kin, &act, s.time);
            assert!((fast - fast.transpose()).norm() < 1e-12);
            assert!(Cholesky::new(fast).is_some());
            assert!((fast - reference).norm() < 1e-10 * fast.norm());
            let v = velocity_of(&s);
            let l = loads::compute(&model.physics, &sea, &kin, &v, &act, s.time, true);
            let a_fast = forward::accelerations(&model, &kin, &v, &l).unwrap();
            let a_ref = forward::accelerations_algorithm1(&model, &sea, &kin, &v, &l, &act, s.time)
                .unwrap();
            let rel = (a_fast - a_ref).norm() / (1.0 + a_ref.norm());
            assert!(rel < 1e-10, "accelerations differ by {rel:e}");
            let residual = waveglider_sim::dynamics::rnea::inverse_dynamics(
                &model,
                &kin,
                &v,
                &a_fast,
                Some(&l),
            );
            assert!(residual.norm() < 1e-9 * (1.0 + l.hull.norm()), "{residual}");
        }
    }
}

#[test]
fn the_flow_sample_is_the_ordinary_sample_with_the_clamp_and_its_rate_is_the_velocitys() {
    for kind in [SeaKind::Regular, SeaKind::Jonswap] {
        for direction in [0.0, 35.0] {
            let mut params = Config::default().sea;
            params.kind = kind;
            params.direction_deg = direction;
            params.spreading_s = Spreading::CosTwoS(2.0);
            let current = CurrentParams {
                speed_m_s: 0.4,
                direction_deg: 10.0,
            };
            let sea = Sea::new(&params, &current).unwrap();
            for (x, y, z, t) in [
                (0.3, 0.2, 0.4, 1.1),
                (-3.0, 1.0, -0.1, 7.5),
                (5.0, -2.0, 1.2, 0.2),
            ] {
                let p = Vector3::new(x, y, z);
                let (a, b) = (sea.sample(&p, t), sea.sample_flow(&p, t));
                assert_eq!(a.height.to_bits(), b.height.to_bits());
                for i in 0..3 {
                    assert_eq!(a.velocity[i].to_bits(), b.velocity[i].to_bits());
                }
                let eps = 1e-5;
                let rate = (sea.sample(&p, t + eps).velocity - sea.sample(&p, t - eps).velocity)
                    / (2.0 * eps);
                assert!(
                    (rate - b.acceleration).norm() < 1e-6 * (1.0 + rate.norm()),
                    "{rate} vs {}",
                    b.acceleration
                );
            }
        }
    }
}

#[test]
fn wheeler_stretching_puts_the_surface_velocity_at_the_surface() {
    let mut params = Config::default().sea;
    params.stretching = Stretching::Wheeler;
    let sea = Sea::new(&params, &CurrentParams::NONE).unwrap();
    let clamp = Sea::new(&Config::default().sea, &CurrentParams::NONE).unwrap();
    let (a, w, k) = (
        params.amplitude_m,
        params.frequency_rad_s,
        params.wavenumber(),
    );
    for (x, t) in [(0.0, 0.0), (1.0, 0.4), (2.5, 3.3), (-1.7, 0.9)] {
        let h = sea.height(x, 0.0, t);
        // At the instantaneous surface the speed is the linear surface speed A ω, crest or
        // trough; the clamp gives A ω in a crest and A ω e^{−k h} in a trough.
        let at_surface = sea.sample_flow(&Vector3::new(x, 0.0, h), t).velocity.norm();
        assert!((at_surface - a * w).abs() < 1e-12, "{at_surface}");
        let below = sea
            .sample_flow(&Vector3::new(x, 0.0, h + 0.5), t)
            .velocity
            .norm();
        assert!((below - a * w * (-k * 0.5f64).exp()).abs() < 1e-12);
        let clamped = clamp.sample(&Vector3::new(x, 0.0, h), t).velocity.norm();
        let expected = a * w * (-k * h.max(0.0)).exp();
        assert!((clamped - expected).abs() < 1e-12);
    }
}

/// One lane's sea and start.
#[derive(Debug, Clone)]
struct Draw {
    kind: u8,
    amplitude: f64,
    frequency: f64,
    direction: f64,
    seed: u64,
    current: f64,
    wheeler: bool,
    start_x: f64,
    limits: [f64; 2],
}

fn draw() -> impl Strategy<Value = Draw> {
    (
        (
            0u8..2,
            0.05..0.5f64,
            1.2..3.2f64,
            -180.0..180.0f64,
            0u64..500,
        ),
        (
            0.0..0.6f64,
            any::<bool>(),
            -20.0..20.0f64,
            0.1..1.2f64,
            0.1..1.2f64,
        ),
    )
        .prop_map(
            |(
                (kind, amplitude, frequency, direction, seed),
                (current, wheeler, start_x, l1, l2),
            )| {
                Draw {
                    kind,
                    amplitude,
                    frequency,
                    direction,
                    seed,
                    current,
                    wheeler,
                    start_x,
                    limits: [l1, l2],
                }
            },
        )
}

fn lane_sim(d: &Draw) -> Simulator {
    let mut c = with_options(Config::calibrated());
    c.sea.stretching = if d.wheeler {
        Stretching::Wheeler
    } else {
        Stretching::Clamp
    };
    c.sea.kind = if d.kind == 0 {
        SeaKind::Regular
    } else {
        SeaKind::Jonswap
    };
    c.sea.amplitude_m = d.amplitude;
    c.sea.frequency_rad_s = d.frequency;
    c.sea.direction_deg = if d.seed % 3 == 0 { 0.0 } else { d.direction };
    c.sea.seed = d.seed;
    c.sea.significant_height_m = 2.0 * d.amplitude + 0.1;
    c.sea.peak_period_s = 3.0 + d.frequency;
    c.current = CurrentParams {
        speed_m_s: if d.seed % 2 == 0 { 0.0 } else { d.current },
        direction_deg: d.direction * 0.5,
    };
    let mut sim = Simulator::new(c, DEFAULT_DT).expect("a valid configuration");
    let mut state = *sim.state();
    state.position.x = d.start_x;
    sim.set_state(state).unwrap();
    let max = sim.model().physics.joint.limit_max;
    sim.set_command(Command {
        limits: [d.limits[0].min(max), d.limits[1].min(max)],
        thrust: 0.5,
        rudder: 0.0,
    })
    .unwrap();
    sim
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 24, ..ProptestConfig::default() })]

    #[test]
    fn every_lane_is_its_scalar_env_bit_for_bit_with_the_options_on(
        draws in prop::array::uniform4(draw()),
        n in 1usize..40,
    ) {
        let lanes: [Option<Simulator>; 4] = std::array::from_fn(|l| Some(lane_sim(&draws[l])));
        for isa in [Isa::Portable, Isa::Avx2].into_iter().filter(|i| i.available()) {
            let mut packed = lanes.clone();
            let mut scalar = lanes.clone();
            for _ in 0..2 {
                let mut refs = packed.each_mut().map(|s| s.as_mut());
                let results = kernel::step_pack_on(isa, &mut refs, n).expect("available");
                for l in 0..4 {
                    let expected = scalar[l].as_mut().map(|s| s.step(n));
                    prop_assert_eq!(&results[l], &expected, "{:?} lane {} result", isa, l);
                    let bits = |s: &Simulator| -> Vec<u64> {
                        s.state().to_array().iter().map(|v| v.to_bits()).collect()
                    };
                    prop_assert_eq!(
                        bits(packed[l].as_ref().unwrap()),
                        bits(scalar[l].as_ref().unwrap()),
                        "{:?} lane {} state", isa, l
                    );
                }
            }
        }
    }
}

#[test]
fn the_options_change_the_motion_in_waves() {
    // Each option alone makes a difference in the nominal sea (none is a no-op).
    let run = |c: Config| {
        let mut sim = Simulator::new(c, DEFAULT_DT).unwrap();
        sim.step(3000).unwrap();
        *sim.state()
    };
    let base = run(Config::default());
    let mut fk = Config::default();
    fk.hull.froude_krylov = true;
    let mut wings = Config::default();
    wings.wing.added_mass_factor = 1.0;
    let mut wheeler = Config::default();
    wheeler.sea.stretching = Stretching::Wheeler;
    for (name, c) in [
        ("froude_krylov", fk),
        ("wings", wings),
        ("wheeler", wheeler),
    ] {
        let s = run(c);
        let dx = (s.position - base.position).norm();
        assert!(dx > 1e-3, "{name} changes nothing: {dx}");
    }
}
