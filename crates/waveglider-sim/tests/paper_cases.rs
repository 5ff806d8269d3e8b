//! The paper's case studies (§IV, docs/model.md §7) on the calibrated default preset: the full 30 s
//! runs from the paper's initial state, mean forward velocity over the last 20 s.
//! Run in release mode (`cargo test --release`): 17 runs of 30 000 RK4 steps, ~3 s.

use waveglider_sim::{Config, DEFAULT_DT, Simulator};

struct Outcome {
    mean_vx: f64,
    max_abs_roll: f64,
    max_yaw_error: f64,
    max_stop_penetration: f64,
}

fn run(config: Config, dt: f64) -> Outcome {
    let mut sim = Simulator::new(config, dt).unwrap();
    let steps_per_sample = (0.01 / dt).round() as usize;
    let (mut x10, mut max_abs_roll, mut max_yaw_error, mut max_pen) = (0.0, 0.0f64, 0.0f64, 0.0f64);
    for i in 1..=3000 {
        sim.step(steps_per_sample).unwrap();
        let s = sim.state();
        if i == 1000 {
            x10 = s.position.x;
        }
        let [roll, _, yaw] = s.rpy();
        max_abs_roll = max_abs_roll.max(roll.abs());
        max_yaw_error = max_yaw_error.max((yaw.abs() - std::f64::consts::PI).abs());
        for j in 0..2 {
            max_pen = max_pen.max(s.joints[j].abs() - s.limits[j]);
        }
    }
    Outcome {
        mean_vx: (sim.state().position.x - x10) / 20.0,
        max_abs_roll,
        max_yaw_error,
        max_stop_penetration: max_pen,
    }
}

fn sweep(values: &[f64], set: impl Fn(&mut Config, f64)) -> Vec<f64> {
    values
        .iter()
        .map(|v| {
            let mut c = Config::default();
            set(&mut c, *v);
            run(c, DEFAULT_DT).mean_vx
        })
        .collect()
}

#[test]
fn nominal_case_goes_countercurrent_upright_and_heading_into_the_waves() {
    let o = run(Config::default(), DEFAULT_DT);
    assert!(
        (-0.20..=-0.05).contains(&o.mean_vx),
        "mean_vx {}",
        o.mean_vx
    );
    // Mirror symmetry about the x–z plane: roll stays null and the heading stays 180°.
    assert!(o.max_abs_roll < 1e-9, "roll {}", o.max_abs_roll);
    assert!(o.max_yaw_error < 1e-9, "yaw error {}", o.max_yaw_error);
    // The stops hold the wings to within a degree.
    assert!(
        o.max_stop_penetration < 1f64.to_radians(),
        "{}",
        o.max_stop_penetration
    );
}

#[test]
fn nominal_result_is_converged_in_the_time_step() {
    let coarse = run(Config::default(), DEFAULT_DT).mean_vx;
    let fine = run(Config::default(), DEFAULT_DT / 2.0).mean_vx;
    let change = ((coarse - fine) / fine).abs();
    assert!(
        change < 0.02,
        "mean_vx {coarse} at dt vs {fine} at dt/2: {change}"
    );
}

/// The RL task steps at 2 ms (`waveglider_env::config::PHYSICS_DT`): the cases it spans,
/// from the stiffest stop contacts (60°) to the largest wings, agree with 1 ms to 10⁻⁴ m/s.
#[test]
fn two_millisecond_step_reproduces_the_cases() {
    type Case = (&'static str, fn(&mut Config));
    let cases: [Case; 4] = [
        ("nominal", |_| {}),
        ("60°", |c| c.joint.limit_deg = 60.0),
        ("area ×4", |c| c.wing.area_factor = 4.0),
        ("ω = 3", |c| c.sea.frequency_rad_s = 3.0),
    ];
    for (name, set) in cases {
        let mut config = Config::default();
        set(&mut config);
        let reference = run(config.clone(), DEFAULT_DT).mean_vx;
        let coarse = run(config, 2.0 * DEFAULT_DT).mean_vx;
        assert!(
            (coarse - reference).abs() < 1e-4,
            "{name}: mean_vx {coarse} at 2 ms vs {reference} at 1 ms"
        );
    }
}

#[test]
fn joint_limit_trend() {
    let v = sweep(&[20.0, 30.0, 45.0, 60.0], |c, l| c.joint.limit_deg = l);
    assert!(
        v[0] < 0.0 && v[1] < 0.0,
        "20° and 30° countercurrent: {v:?}"
    );
    assert!(v[3] > 0.0, "60° drifts with the waves: {v:?}");
    // Known departure: at 45° the paper drifts with the waves; this model is much slower
    // than at 30° but still (barely) countercurrent (docs/model.md, "Calibration").
    assert!(v[2] > 0.5 * v[1], "45° much slower than 30°: {v:?}");
}

#[test]
fn wing_area_trend_saturates() {
    let v = sweep(&[1.0, 2.0, 4.0], |c, f| c.wing.area_factor = f);
    assert!(v[1] < v[0], "×2 faster than ×1: {v:?}");
    assert!(v[2] <= v[1] + 0.01, "×4 not slower than ×2: {v:?}");
    assert!(
        v[1] - v[2] < v[0] - v[1],
        "×4 gains less than ×2 did: {v:?}"
    );
}

#[test]
fn wave_frequency_has_an_interior_optimum() {
    let v = sweep(&[1.5, 2.0, 2.5, 3.0], |c, w| c.sea.frequency_rad_s = w);
    let best_middle = v[1].min(v[2]);
    assert!(v[0] > best_middle && v[3] > best_middle, "{v:?}");
    assert!(v.iter().all(|x| *x < 0.0), "all countercurrent: {v:?}");
}

#[test]
fn wave_amplitude_has_an_interior_optimum() {
    let v = sweep(&[0.15, 0.20, 0.25, 0.30], |c, a| c.sea.amplitude_m = a);
    let best_middle = v[1].min(v[2]);
    assert!(v[0] > best_middle && v[3] > best_middle, "{v:?}");
}

#[test]
fn paper_literal_hull_is_dragged_under() {
    // The reason for the calibration: with ≈0.23 kg of reserve the hull sinks to ~0.7 m and
    // the wings barely propel it.
    let o = run(Config::paper_literal(), DEFAULT_DT);
    assert!(o.mean_vx.abs() < 0.03, "{}", o.mean_vx);
}
