//! Extreme seas within the documented validity ranges (A up to 1 m, ω 0.5–4 rad/s), the
//! propeller at maximum, stops switching between 0° and 70° every control step: the state
//! stays finite and the energy bounded. And property tests over states and commands: no
//! panic, and a step either succeeds inside the physical envelope or reports divergence and
//! keeps the last physical state.

use nalgebra::{Vector3, Vector6};
use proptest::prelude::*;
use waveglider_sim::params::{Wavenumber, WavenumberRule};
use waveglider_sim::{Command, Config, DEFAULT_DT, SimError, Simulator, State};

fn extreme_sea(amplitude: f64, frequency: f64) -> Config {
    let mut c = Config::default();
    c.sea.amplitude_m = amplitude;
    c.sea.frequency_rad_s = frequency;
    c.sea.wavenumber_rad_m = Wavenumber::Rule(WavenumberRule::Dispersion);
    c
}

#[test]
fn extreme_seas_stay_finite_and_bounded() {
    for (amplitude, frequency) in [(1.0, 0.5), (1.0, 1.5), (1.0, 2.5), (0.6, 4.0), (1.0, 4.0)] {
        let mut sim = Simulator::new(extreme_sea(amplitude, frequency), DEFAULT_DT).unwrap();
        let max_limit = sim.model().physics.joint.limit_max;
        let max_thrust = sim.model().physics.propeller.max_thrust;
        let mut max_energy = 0.0f64;
        for k in 0..240 {
            let limit = if k % 2 == 0 { 0.0 } else { max_limit };
            sim.set_command(Command {
                limits: [limit, max_limit - limit],
                thrust: max_thrust,
                rudder: 0.0,
            })
            .unwrap();
            sim.step(250)
                .unwrap_or_else(|e| panic!("A={amplitude} ω={frequency}: {e}"));
            assert!(sim.state().is_finite());
            max_energy = max_energy.max(sim.energy().abs());
        }
        // Bounded: far below, e.g., the hull's weight lifted 10 m (about 2.8 kJ).
        assert!(
            max_energy < 3.0e3,
            "A={amplitude} ω={frequency}: {max_energy} J"
        );
        let s = sim.state();
        assert!(
            s.twist.norm() < 20.0,
            "A={amplitude} ω={frequency}: {}",
            s.twist
        );
    }
}

#[test]
fn seas_outside_the_ranges_are_config_errors() {
    for (amplitude, frequency) in [(1.1, 2.0), (0.2, 4.5), (-0.1, 2.0)] {
        assert!(Simulator::new(extreme_sea(amplitude, frequency), DEFAULT_DT).is_err());
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]

    #[test]
    fn a_step_is_finite_or_reports_divergence(
        position in prop::array::uniform3(-5.0f64..5.0),
        rpy in prop::array::uniform3(-3.2f64..3.2),
        joints in prop::array::uniform2(-1.5f64..1.5),
        twist in prop::array::uniform6(-10.0f64..10.0),
        rates in prop::array::uniform2(-30.0f64..30.0),
        limits in prop::array::uniform2(0.0f64..1.2),
        thrust in 0.0f64..2.0,
        dt in prop::sample::select(vec![0.0005, 0.001, 0.002, 0.0035]),
        steps in 1usize..400,
    ) {
        let mut sim = Simulator::new(Config::default(), dt).unwrap();
        let mut s = State::at_rest(Vector3::from(position), rpy, joints, 0.3);
        s.twist = Vector6::from_row_slice(&twist);
        s.joint_rates = rates;
        sim.reset(s).unwrap();
        sim.set_command(Command {
            limits,
            thrust,
            rudder: 0.0,
        })
        .unwrap();
        let start = *sim.state();
        match sim.step(steps) {
            Ok(()) => prop_assert!(sim.state().is_physical()),
            // Kept: the last physical state, or the start itself when it was already outside
            // the envelope (these random starts reach 17 m/s and 30 rad/s).
            Err(SimError::Diverged { .. }) => prop_assert!(
                sim.state().is_physical() || (*sim.state() == start && !start.is_physical())
            ),
            Err(other) => prop_assert!(false, "unexpected error {other}"),
        }
    }

    #[test]
    fn commands_out_of_range_are_errors_not_panics(
        limit in prop::num::f64::ANY,
        thrust in prop::num::f64::ANY,
    ) {
        let mut sim = Simulator::new(Config::default(), DEFAULT_DT).unwrap();
        let ok = sim.set_command(Command {
            limits: [limit, 0.1],
            thrust,
            rudder: 0.0,
        }).is_ok();
        let valid = (0.0..=70f64.to_radians()).contains(&limit) && (0.0..=2.0).contains(&thrust);
        prop_assert_eq!(ok, valid);
    }
}
