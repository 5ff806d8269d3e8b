//! Property tests (proptest) over configurations anywhere in the validated ranges, states and
//! action sequences. A configuration is either refused (its physics step beyond the stability
//! bound, with the bound in the error) or runs stably: no panic, no divergence, observations
//! within their bounds, every step's reward terms within what the vehicle can do in one step
//! and the state inside the physical envelope.
//!
//! `cargo test --release -p waveglider-env --test fuzz`; more cases with
//! `PROPTEST_CASES=5000 cargo test --release -p waveglider-env --test fuzz`.

use std::sync::Arc;

use proptest::prelude::*;
use waveglider_env::env::{Env, ResetOptions};
use waveglider_env::episode::Termination;
use waveglider_env::observation::{OBS_DIM, bounds};
use waveglider_env::{EnvConfig, EnvError};
use waveglider_sim::{Config, ConfigError};

/// 10^x for x uniform in [lo, hi).
fn log_uniform(lo: f64, hi: f64) -> impl Strategy<Value = f64> {
    (lo..hi).prop_map(|x| 10f64.powf(x))
}

/// A vehicle anywhere in the validated ranges (log-uniform where a range spans decades):
/// wing mass 1 g – 10 t, area factor 0 – 100, stop stiffness 0.1 – 10⁷ N m/rad, stop damping
/// 0 – 10⁵ N m s/rad, joint friction 0 – 10⁴, hull damping and added mass scaled by up to
/// 100, thrust 0 – 10⁴ N, lag 1 ms – 10 s.
fn vehicle() -> impl Strategy<Value = Config> {
    (
        (
            log_uniform(-1.3, 0.5),
            log_uniform(-1.7, -0.3),
            -5.0f64..10.0,
        ),
        (
            log_uniform(-2.0, 0.3),
            log_uniform(-2.0, 0.3),
            log_uniform(-3.0, 4.0),
            0.0f64..100.0,
        ),
        (-1.0f64..1.0, 0.0f64..1.0, -1.0f64..1.0),
        (
            log_uniform(-1.0, 7.0),
            log_uniform(0.0, 5.0),
            log_uniform(-3.0, 4.0),
            log_uniform(-2.0, 2.0),
        ),
        (
            log_uniform(-2.0, 4.0),
            log_uniform(-3.0, 1.0),
            log_uniform(-2.0, 2.0),
        ),
    )
        .prop_map(|(hull, wing, hinge, joint, prop)| {
            let mut c = Config::default();
            c.hull.semi_axes_m = [hull.0, hull.1, hull.1];
            let capacity = c.sea.density_kg_m3 * c.hull_dry_volume();
            c.hull.reserve_buoyancy_kg = hull.2.min(0.9 * capacity);
            c.wing.chord_m = wing.0;
            c.wing.span_m = wing.1;
            c.wing.mass_kg = wing.2;
            c.wing.area_factor = wing.3;
            c.wing.hinge_m = [hinge.0, 0.1 + hinge.1, hinge.2];
            c.joint.stop_stiffness_n_m_rad = joint.0;
            c.joint.stop_damping_n_m_s_rad = joint.1 - 1.0;
            c.joint.friction_n_m_s_rad = joint.2 - 1e-3;
            c.hull.quadratic_damping = c.hull.quadratic_damping.map(|d| d * joint.3);
            c.hull.linear_damping = c.hull.linear_damping.map(|d| d * joint.3);
            c.propeller.max_thrust_n = prop.0;
            c.propeller.time_constant_s = prop.1;
            c.hull.added_mass = c.hull.added_mass.map(|m| m * prop.2);
            c
        })
}

fn task(vehicle: Config, physics_dt: f64, propeller: bool) -> EnvConfig {
    EnvConfig {
        physics_dt,
        control_dt: physics_dt * (0.25 / physics_dt).round().max(1.0),
        max_episode_steps: 12,
        propeller,
        vehicle,
        ..EnvConfig::default()
    }
}

fn physics_dt() -> impl Strategy<Value = f64> {
    prop::sample::select(vec![
        0.0002, 0.0005, 0.001, 0.002, 0.004, 0.0125, 0.025, 0.05,
    ])
}

/// A refusal must name the field and state the bound: the physics step against the stiffest
/// mode, or a thrust that would drive the hull out of the envelope.
fn is_stability_refusal(e: &EnvError) -> bool {
    matches!(e, EnvError::Config(ConfigError::OutOfRange { field, range, .. })
        if field == "physics_dt" && range.contains("stiffest mode")
            || field == "propeller.max_thrust_n" && range.contains("envelope")
            || field == "joint.stop_stiffness_n_m_rad" && range.contains("hold"))
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 40, ..ProptestConfig::default() })]

    #[test]
    fn every_accepted_configuration_runs_stably_within_bounds(
        vehicle in vehicle(),
        dt in physics_dt(),
        propeller in any::<bool>(),
        amplitude in 0.0f64..=1.0,
        frequency in 0.5f64..=4.0,
        seed in any::<u64>(),
        actions in prop::collection::vec(prop::array::uniform3(-3.0f32..3.0), 12),
    ) {
        let config = task(vehicle, dt, propeller);
        prop_assume!(waveglider_env::tasks::validate(&config).is_ok());
        let mut env = match Env::new(Arc::new(config)) {
            Ok(env) => env,
            Err(e) => {
                prop_assert!(is_stability_refusal(&e), "{e}");
                return Ok(());
            }
        };
        let (low, high) = bounds(env.simulator().model().physics.propeller.max_thrust);
        let (max_progress, max_energy) = env.step_bounds();
        let mut obs = [0.0f32; OBS_DIM];
        let options = ResetOptions::default().with("amplitude", amplitude).with("frequency", frequency);
        env.reset(Some(seed), &options, &mut obs).unwrap();
        let dim = if propeller { 3 } else { 2 };
        for a in &actions {
            let info = env.step(&a[..dim], &mut obs).unwrap();
            for (k, v) in obs.iter().enumerate() {
                prop_assert!(v.is_finite() && *v >= low[k] && *v <= high[k], "obs[{k}] = {v}");
            }
            prop_assert!(info.progress_m.abs() <= max_progress, "progress {}", info.progress_m);
            prop_assert!((0.0..=max_energy).contains(&info.energy_j), "energy {}", info.energy_j);
            prop_assert!(info.reward.is_finite());
            prop_assert!(env.simulator().state().is_physical());
            prop_assert_eq!(info.terminated, info.termination != Termination::None);
            if info.terminated || info.truncated {
                prop_assert_eq!(env.step(&a[..dim], &mut obs), Err(EnvError::NotReset));
                break;
            }
        }
    }

    #[test]
    fn non_finite_actions_are_rejected_without_moving(
        index in 0usize..3,
        value in prop::sample::select(vec![f32::NAN, f32::INFINITY, f32::NEG_INFINITY]),
    ) {
        let mut env = Env::new(Arc::new(EnvConfig::default())).unwrap();
        let mut obs = [0.0f32; OBS_DIM];
        env.reset(Some(0), &ResetOptions::default(), &mut obs).unwrap();
        let before = env.state();
        let mut a = [0.0f32; 3];
        a[index] = value;
        let is_non_finite = matches!(env.step(&a, &mut obs), Err(EnvError::NonFiniteAction { index: i, .. }) if i == index);
        prop_assert!(is_non_finite);
        prop_assert_eq!(env.state(), before);
    }
}

#[test]
fn a_physics_step_beyond_the_stability_bound_is_refused_with_the_bound() {
    // 25 and 50 ms steps with the default 2000 N m/rad stops: RK4 would be far outside its
    // stability region as soon as a wing reaches a stop.
    for dt in [0.025, 0.05] {
        let e = Env::new(Arc::new(task(Config::default(), dt, true))).unwrap_err();
        assert!(is_stability_refusal(&e), "{e}");
        let text = e.to_string();
        assert!(
            text.contains("physics_dt") && text.contains("3.535e-3"),
            "{text}"
        );
    }
    // The defaults (2 ms) and the simulator's 1 ms are well inside the bound.
    for dt in [0.001, 0.002] {
        Env::new(Arc::new(task(Config::default(), dt, true))).unwrap();
    }
}

#[test]
fn a_state_leaving_the_envelope_ends_the_episode_with_bounded_terms() {
    // A hull heavier than the water it displaces, sinking through the envelope's depth
    // (sinking is only reported beyond max_depth_m, which lies deeper than the start).
    let mut vehicle = Config::default();
    vehicle.hull.reserve_buoyancy_kg = -20.0;
    let config = EnvConfig {
        max_depth_m: 1000.0,
        ..task(vehicle, 0.002, true)
    };
    let mut env = Env::new(Arc::new(config)).unwrap();
    let mut obs = [0.0f32; OBS_DIM];
    env.reset(Some(1), &ResetOptions::default(), &mut obs)
        .unwrap();
    let mut state = env.state();
    state.sim.position.z = 1999.95;
    state.sim.twist[2] = 2.0;
    env.set_state(&state).unwrap();
    let info = env.step(&[0.0, 0.0, 1.0], &mut obs).unwrap();
    assert_eq!(info.termination, Termination::Diverged);
    assert!(info.terminated);
    let s = env.simulator().state();
    assert!(s.is_physical() && s.position.z <= 2000.0 && s.position.z > 1999.95);
    let (max_progress, max_energy) = env.step_bounds();
    assert!(info.progress_m.abs() <= max_progress);
    assert!((0.0..=max_energy).contains(&info.energy_j));
    assert!(obs.iter().all(|v| v.is_finite()));
}

#[test]
fn bad_states_are_refused_naming_the_value_and_leave_the_env_as_it_was() {
    let mut env = Env::new(Arc::new(EnvConfig::default())).unwrap();
    let mut obs = [0.0f32; OBS_DIM];
    env.reset(Some(2), &ResetOptions::default(), &mut obs)
        .unwrap();
    let good = env.state();
    type Spoil = fn(&mut waveglider_env::env::EnvState);
    let cases: [(&str, Spoil); 8] = [
        ("state.limits[0]", |s| s.sim.limits[0] = 2.0),
        ("state.thrust", |s| s.sim.thrust = -0.5),
        ("attitude_wxyz", |s| s.sim.attitude.w = 3.0),
        ("hull speed", |s| s.sim.twist[0] = 11.0),
        ("joint rate", |s| s.sim.joint_rates[1] = -501.0),
        ("state.twist[3]", |s| s.sim.twist[3] = f64::NAN),
        ("command_thrust", |s| s.command.thrust = 9.0),
        ("sea[0]", |s| s.sea.amplitude = 2.0),
    ];
    for (name, spoil) in cases {
        let mut bad = good.clone();
        spoil(&mut bad);
        let e = env.set_state(&bad).unwrap_err();
        assert!(matches!(e, EnvError::InvalidState(_)), "{e}");
        assert!(e.to_string().contains(name), "{name}: {e}");
        assert_eq!(env.state(), good);
    }
}

/// How the configurations drawn from [`vehicle`] and [`physics_dt`] fare, counted over a fixed
/// sample (seeded): (invalid, refused, ran, diverged).
fn outcomes(samples: usize) -> [usize; 4] {
    use proptest::strategy::ValueTree;
    use proptest::test_runner::{Config as RunnerConfig, RngAlgorithm, TestRng, TestRunner};
    let rng = TestRng::from_seed(RngAlgorithm::ChaCha, &[7; 32]);
    let mut runner = TestRunner::new_with_rng(RunnerConfig::default(), rng);
    let strategy = (vehicle(), physics_dt(), 0.0f64..=1.0, 0.5f64..=4.0);
    let mut counts = [0usize; 4];
    for i in 0..samples {
        let (vehicle, dt, amplitude, frequency) = strategy.new_tree(&mut runner).unwrap().current();
        let config = task(vehicle, dt, true);
        if waveglider_env::tasks::validate(&config).is_err() {
            counts[0] += 1;
            continue;
        }
        let mut env = match Env::new(Arc::new(config)) {
            Ok(env) => env,
            Err(e) => {
                assert!(is_stability_refusal(&e), "{e}");
                counts[1] += 1;
                continue;
            }
        };
        let mut obs = [0.0f32; OBS_DIM];
        let options = ResetOptions::default()
            .with("amplitude", amplitude)
            .with("frequency", frequency);
        env.reset(Some(i as u64), &options, &mut obs).unwrap();
        let mut diverged = false;
        for k in 0..12 {
            // Stops slammed between closed and fully open, full thrust.
            let a = if k % 2 == 0 { 1.0 } else { -1.0 };
            let info = env.step(&[a, -a, 1.0], &mut obs).unwrap();
            let (max_progress, max_energy) = env.step_bounds();
            assert!(info.progress_m.abs() <= max_progress);
            assert!((0.0..=max_energy).contains(&info.energy_j));
            assert!(env.simulator().state().is_physical());
            if info.termination == Termination::Diverged {
                diverged = true;
                eprintln!("diverged: dt {dt}, {:?}", env.simulator().model().config);
            }
            if info.terminated || info.truncated {
                break;
            }
        }
        counts[if diverged { 3 } else { 2 }] += 1;
    }
    counts
}

/// Over a fixed sample of 4000 draws from the validated ranges (stops slammed open and shut,
/// full thrust): 1208 are invalid, 2658 refused with their bound and 134 run, none of them
/// leaving the envelope. (Before the wings' coupled mode entered the bound, a sinking 280 kg
/// hull carrying two 1.2 t wings was accepted at 4 ms and left it; it is refused now.)
#[test]
fn no_accepted_configuration_leaves_the_envelope_over_a_sample_of_the_validated_range() {
    let [invalid, refused, ran, diverged] = outcomes(4000);
    eprintln!("invalid {invalid}, refused {refused}, ran {ran}, diverged {diverged}");
    assert!(ran >= 60, "too few accepted to mean anything: {ran}");
    assert_eq!(
        diverged,
        0,
        "{diverged} of {} accepted diverged",
        ran + diverged
    );
}
