//! The invariants of docs/model.md §8: energy, momentum, equilibrium, the mass matrix, the
//! reference dynamics path, hydrostatics. Run in release mode (`cargo test --release`).

use nalgebra::{Cholesky, UnitQuaternion, Vector3, Vector6};
use waveglider_sim::dynamics::{forward, mass_matrix};
use waveglider_sim::hull::{ellipsoid_below_plane, ellipsoid_sliced, pose_hydrostatics};
use waveglider_sim::kinematics::Kinematics;
use waveglider_sim::loads::{self, Actuation, Generalized};
use waveglider_sim::model::Model;
use waveglider_sim::params::{CurrentParams, SeaKind, Spreading};
use waveglider_sim::sea::Sea;
use waveglider_sim::sim::velocity_of;
use waveglider_sim::{Config, DEFAULT_DT, Simulator, State};

/// Calm water, no damping, no friction, no foil forces, elastic stops.
fn conservative_config() -> Config {
    let mut c = Config::default();
    c.sea.amplitude_m = 0.0;
    c.hull.linear_damping = [0.0; 6];
    c.hull.quadratic_damping = [0.0; 6];
    c.joint.friction_n_m_s_rad = 0.0;
    c.joint.stop_damping_n_m_s_rad = 0.0;
    c.wing.area_factor = 0.0;
    // Without damping nothing would hold a thrusting hull inside the envelope (refused).
    c.propeller.max_thrust_n = 0.0;
    c
}

fn displaced_state(limit: f64) -> State {
    let mut s = State::at_rest(
        Vector3::new(0.0, 0.0, 0.12),
        [0.04, 0.06, std::f64::consts::PI],
        [0.1, -0.05],
        limit,
    );
    s.twist = Vector6::new(0.2, 0.05, -0.1, 0.3, -0.1, 0.05);
    s.joint_rates = [2.0, -3.0];
    s
}

/// Runs `sim` for 20 s and returns (largest |E − E₀|, largest kinetic energy, stop contacts).
fn energy_drift(sim: &mut Simulator) -> (f64, f64, usize) {
    let e0 = sim.energy();
    let (mut max_drift, mut max_kinetic, mut contacts) = (0.0f64, 0.0f64, 0usize);
    let stride = (0.01 / sim.dt()).round() as usize;
    for _ in 0..2000 {
        sim.step(stride).unwrap();
        max_drift = max_drift.max((sim.energy() - e0).abs());
        let v = velocity_of(sim.state());
        max_kinetic = max_kinetic.max(0.5 * v.dot(&(sim.mass_matrix() * v)));
        let s = sim.state();
        contacts += (s.joints[0].abs() > s.limits[0]) as usize;
    }
    assert!((sim.state().time - 20.0).abs() < 1e-9);
    (max_drift, max_kinetic, contacts)
}

#[test]
fn energy_is_conserved_in_calm_water_without_dissipation() {
    // Heave, pitch and roll released from a small offset: the hull rides awash, the
    // frictionless wings swing freely (up to ~22°) without reaching their 70° stops.
    let mut config = conservative_config();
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
    let (drift, kinetic, _) = energy_drift(&mut sim);
    // Relative to the energy exchanged between kinetic and potential forms.
    let relative = drift / kinetic;
    assert!(kinetic > 0.01, "the hull must move: {kinetic} J");
    assert!(
        relative < 1e-6,
        "relative drift {relative:e} (kinetic scale {kinetic} J)"
    );
}

#[test]
fn energy_error_through_stop_contacts_is_fourth_order() {
    // Elastic 20° stops hit repeatedly: the smooth stop onset keeps RK4 at fourth order, so
    // halving dt cuts the drift by ~16 (the stiff stop, ω ≈ 220 rad/s, dominates the error).
    let run = |dt: f64| {
        let mut sim = Simulator::new(conservative_config(), dt).unwrap();
        let limit = sim.model().physics.joint.limit;
        sim.reset(displaced_state(limit)).unwrap();
        energy_drift(&mut sim)
    };
    let (coarse, kinetic, contacts) = run(DEFAULT_DT);
    let (fine, _, _) = run(DEFAULT_DT / 2.0);
    assert!(
        contacts > 20,
        "the wings must hit their stops: {contacts} samples"
    );
    let (relative, ratio) = (coarse / kinetic, coarse / fine);
    eprintln!("stop-contact energy drift {relative:e} at dt, {ratio:.1}x smaller at dt/2");
    assert!(relative < 1e-2, "relative drift {relative:e}");
    assert!(ratio > 10.0, "convergence ratio {ratio}");
}

#[test]
fn momentum_is_conserved_without_gravity_or_fluid() {
    let mut c = conservative_config();
    c.sea.gravity_m_s2 = 0.0;
    c.hull.added_mass = [0.0; 6];
    c.joint.stop_damping_n_m_s_rad = 5.0; // internal: still conserves momentum
    c.joint.friction_n_m_s_rad = 0.1;
    let mut sim = Simulator::new(c, DEFAULT_DT).unwrap();
    let limit = sim.model().physics.joint.limit;
    sim.reset(displaced_state(limit)).unwrap();
    let (l0, a0) = sim.momentum();
    let mut swing = 0.0f64;
    for _ in 0..500 {
        sim.step(10).unwrap();
        let (l, a) = sim.momentum();
        // Exact but for RK4's truncation error, which the stiff stop contacts dominate.
        assert!((l - l0).norm() < 1e-7 * l0.norm(), "{l} vs {l0}");
        assert!((a - a0).norm() < 1e-7 * a0.norm(), "{a} vs {a0}");
        swing = swing.max(sim.state().joint_rates[0].abs());
    }
    assert!(swing > 0.5, "the wings must swing during the test");
}

/// Level draft at which the hull's buoyancy equals its weight (wings are neutrally buoyant).
fn analytic_equilibrium_z(config: &Config) -> f64 {
    let [_, _, c] = config.hull.semi_axes_m;
    let fraction = config.hull_mass() / (config.sea.density_kg_m3 * config.hull_dry_volume());
    // Unit-sphere cap of height H holds π H² (3 − H)/3 = fraction · 4π/3: bisection on H.
    let (mut lo, mut hi) = (0.0f64, 2.0f64);
    for _ in 0..200 {
        let h = 0.5 * (lo + hi);
        if h * h * (3.0 - h) / 4.0 < fraction {
            lo = h;
        } else {
            hi = h;
        }
    }
    // Wet part {z_b > d}: the plane sits at s = 1 − H from the centre, so z_hull = −s c.
    -(1.0 - 0.5 * (lo + hi)) * c
}

#[test]
fn hull_settles_at_the_analytic_draft_with_null_pitch_and_roll() {
    for preset in [Config::default(), Config::paper_literal()] {
        let mut c = preset;
        c.sea.amplitude_m = 0.0;
        let expected = analytic_equilibrium_z(&c);
        let mut sim = Simulator::new(c, DEFAULT_DT).unwrap();
        sim.step(90_000).unwrap();
        let s = sim.state();
        let [roll, pitch, _] = s.rpy();
        assert!(
            (s.position.z - expected).abs() < 1e-4,
            "z {} vs {expected}",
            s.position.z
        );
        assert!(
            roll.abs() < 1e-9 && pitch.abs() < 1e-6,
            "roll {roll} pitch {pitch}"
        );
        assert!(s.twist.norm() < 1e-4);
    }
}

/// A deterministic spread of states for matrix checks.
fn sample_states(model: &Model) -> Vec<State> {
    let mut seed = 0x2545_f491_4f6c_dd1du64;
    let mut next = move || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    };
    (0..50)
        .map(|_| {
            let mut s = State::at_rest(
                Vector3::new(next() * 5.0, next(), 0.1 + 0.3 * next()),
                [0.5 * next(), 0.5 * next(), 3.0 * next()],
                [next(), next()],
                model.physics.joint.limit,
            );
            s.twist = Vector6::from_fn(|_, _| next());
            s.joint_rates = [3.0 * next(), 3.0 * next()];
            s.time = 10.0 * next().abs();
            s
        })
        .collect()
}

#[test]
fn mass_matrix_is_symmetric_positive_definite_and_algorithm1_agrees() {
    for config in [
        Config::default(),
        Config::paper_literal(),
        irregular_with_current(),
    ] {
        let sea = Sea::new(&config.sea, &config.current).unwrap();
        let model = Model::new(config).unwrap();
        for s in sample_states(&model) {
            let kin = Kinematics::new(&model.physics, &s.position, &s.attitude, &s.joints);
            let act = Actuation {
                limits: s.limits,
                thrust: 1.0,
                rudder: s.rudder,
                rudder_rate: 0.0,
            };
            let fast = mass_matrix::composite(&model, &kin).to_dense();
            let reference = mass_matrix::algorithm1(&model, &sea, &kin, &act, s.time);
            assert!((fast - fast.transpose()).norm() < 1e-12);
            assert!(Cholesky::new(fast).is_some(), "M must be positive definite");
            let scale = fast.norm();
            assert!(
                (fast - reference).norm() < 1e-10 * scale,
                "{}",
                (fast - reference).norm()
            );

            let v = velocity_of(&s);
            let l = loads::compute(&model.physics, &sea, &kin, &v, &act, s.time, true);
            let a_fast = forward::accelerations(&model, &kin, &v, &l).unwrap();
            let a_ref = forward::accelerations_algorithm1(&model, &sea, &kin, &v, &l, &act, s.time)
                .unwrap();
            let rel = (a_fast - a_ref).norm() / (1.0 + a_ref.norm());
            assert!(rel < 1e-10, "accelerations differ by {rel:e}");
            // The specialised zero-acceleration RNEA (structured wing inertias) is the general
            // one to rounding.
            let fast_bias = forward::bias(&model, &kin, &v, &l);
            let reference_bias = forward::bias_reference(&model, &kin, &v, &l);
            let rel = (fast_bias - reference_bias).norm() / (1.0 + reference_bias.norm());
            assert!(rel < 1e-13, "bias forces differ by {rel:e}");
        }
    }
}

#[test]
fn forward_dynamics_inverts_inverse_dynamics() {
    let config = irregular_with_current();
    let sea = Sea::new(&config.sea, &config.current).unwrap();
    let model = Model::new(config).unwrap();
    for s in sample_states(&model).into_iter().take(10) {
        let kin = Kinematics::new(&model.physics, &s.position, &s.attitude, &s.joints);
        let act = Actuation {
            limits: s.limits,
            thrust: 0.5,
            rudder: s.rudder,
            rudder_rate: 0.0,
        };
        let v = velocity_of(&s);
        let l = loads::compute(&model.physics, &sea, &kin, &v, &act, s.time, true);
        let a = forward::accelerations(&model, &kin, &v, &l).unwrap();
        let residual =
            waveglider_sim::dynamics::rnea::inverse_dynamics(&model, &kin, &v, &a, Some(&l));
        assert!(residual.norm() < 1e-9 * (1.0 + l.hull.norm()), "{residual}");
    }
    let _ = Generalized::zeros();
}

#[test]
fn fig5_pose_is_91_95_percent_submerged() {
    // The paper reports 88 % from its discretised hull; the exact ellipsoid/plane cut gives
    // 91.95 %, and a fine slicing converges to the same value (below), so the 88 % is the
    // paper's discretisation error (it quotes "an error of the order of the centimetre").
    let c = Config::paper_literal();
    let axes = Vector3::from(c.hull.semi_axes_m);
    let rotation = UnitQuaternion::from_euler_angles(0.0, 20f64.to_radians(), -30f64.to_radians())
        .to_rotation_matrix()
        .into_inner();
    let (volume, _) = pose_hydrostatics(&axes, &Vector3::new(3.0, 3.0, 0.15), &rotation, -0.1);
    let fraction = volume / c.hull_dry_volume();
    assert!((fraction - 0.9195).abs() < 5e-5, "{fraction}");

    let down = rotation.row(2).transpose();
    let exact = ellipsoid_below_plane(&axes, &down, -0.1 - 0.15);
    let mut errors = vec![];
    for slices in [10, 40, 160, 640, 2560] {
        let sliced = ellipsoid_sliced(&axes, &down, slices, |_| -0.25);
        errors.push((sliced.volume - exact.volume).abs() / c.hull_dry_volume());
    }
    assert!(errors.windows(2).all(|w| w[1] < w[0]), "{errors:?}");
    assert!(*errors.last().unwrap() < 1e-5, "{errors:?}");
}

/// A short-crested JONSWAP sea at 20° with a 0.3 m/s cross current.
fn irregular_with_current() -> Config {
    let mut c = Config::default();
    c.sea.kind = SeaKind::Jonswap;
    c.sea.spreading_s = Spreading::CosTwoS(5.0);
    c.sea.direction_deg = 20.0;
    c.current = CurrentParams {
        speed_m_s: 0.3,
        direction_deg: 100.0,
    };
    c
}
