//! Property tests (proptest) over configurations within the validated ranges, states and
//! action sequences: no panic, never a non-finite observation or reward, and a diverging
//! integration ends the episode as `diverged`.
//!
//! `cargo test --release -p waveglider-env --test fuzz`; more cases with
//! `PROPTEST_CASES=5000 cargo test --release -p waveglider-env --test fuzz`.

use std::sync::Arc;

use proptest::prelude::*;
use waveglider_env::env::{Env, ResetOptions};
use waveglider_env::episode::Termination;
use waveglider_env::observation::OBS_DIM;
use waveglider_env::{EnvConfig, EnvError};
use waveglider_sim::Config;

/// A vehicle anywhere in the validated ranges (log-uniform where the range spans decades).
fn vehicle() -> impl Strategy<Value = Config> {
    (
        (0.05f64..3.0, 0.02f64..0.5, -5.0f64..10.0),
        (0.01f64..2.0, 0.01f64..2.0, 0.1f64..50.0, 0.0f64..8.0),
        (-1.0f64..1.0, 0.0f64..1.0, -1.0f64..1.0),
        (-1.0f64..6.0, 0.0f64..3.0, 0.0f64..20.0, 0.0f64..10.0),
        (0.0f64..100.0, 0.0f64..5.0, 0.0f64..3.0),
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
            c.joint.stop_stiffness_n_m_rad = 10f64.powf(joint.0);
            c.joint.stop_damping_n_m_s_rad = 10f64.powf(joint.1) - 1.0;
            c.joint.friction_n_m_s_rad = joint.2;
            c.hull.quadratic_damping = c.hull.quadratic_damping.map(|d| d * joint.3);
            c.propeller.max_thrust_n = prop.0;
            c.propeller.time_constant_s = 0.01 + prop.1;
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
    prop::sample::select(vec![0.0005, 0.001, 0.002, 0.005, 0.0125, 0.05])
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 40, ..ProptestConfig::default() })]

    #[test]
    fn env_never_panics_nor_emits_non_finite_values(
        vehicle in vehicle(),
        dt in physics_dt(),
        propeller in any::<bool>(),
        amplitude in 0.0f64..=1.0,
        frequency in 0.5f64..=4.0,
        seed in any::<u64>(),
        actions in prop::collection::vec(prop::array::uniform3(-3.0f32..3.0), 12),
    ) {
        let config = task(vehicle, dt, propeller);
        prop_assume!(config.validate().is_ok());
        let mut env = Env::new(Arc::new(config)).unwrap();
        let mut obs = [0.0f32; OBS_DIM];
        let options = ResetOptions { amplitude: Some(amplitude), frequency: Some(frequency), phase: None };
        env.reset(Some(seed), &options, &mut obs).unwrap();
        prop_assert!(obs.iter().all(|v| v.is_finite()));
        let dim = if propeller { 3 } else { 2 };
        for a in &actions {
            let info = env.step(&a[..dim], &mut obs).unwrap();
            prop_assert!(obs.iter().all(|v| v.is_finite()), "{obs:?}");
            prop_assert!(info.reward.is_finite() && info.progress_m.is_finite());
            prop_assert!(env.simulator().state().is_finite());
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
fn a_diverging_integration_ends_the_episode_as_diverged() {
    // 50 ms steps with the default 2000 N m/rad stops: RK4 is far outside its stability
    // region as soon as a wing reaches a stop.
    let config = task(Config::default(), 0.05, true);
    let mut env = Env::new(Arc::new(config)).unwrap();
    let mut obs = [0.0f32; OBS_DIM];
    let options = ResetOptions {
        amplitude: Some(0.3),
        frequency: Some(2.5),
        phase: None,
    };
    env.reset(Some(1), &options, &mut obs).unwrap();
    let mut last = None;
    for _ in 0..12 {
        let info = env.step(&[1.0, -1.0, 1.0], &mut obs).unwrap();
        assert!(obs.iter().all(|v| v.is_finite()));
        if info.terminated {
            last = Some(info);
            break;
        }
    }
    let info = last.expect("the episode must end");
    assert_eq!(info.termination, Termination::Diverged);
    assert!(env.simulator().state().is_finite());
}
