//! RK4 against `rk4-split` (docs/model.md, "Integrators"): the largest physics step each
//! accepts on the `default` and `stabilised` presets, the mean v_x of the paper's cases (the
//! nominal run and the four sweeps, 30 s each, v_x from the displacement over the last 20 s
//! as `waveglider cases` computes it) at RK4 1 ms and 2 ms and `rk4-split` 5 ms and 10 ms, and
//! the cost per physics step and per simulated second.
//!
//! `cargo run --release -p waveglider-sim --example integrators`

use std::time::Instant;

use waveglider_sim::params::{IntegratorMethod, Preset};
use waveglider_sim::sim::modes;
use waveglider_sim::{Config, Simulator};

/// (method, dt) of the comparison.
const RUNS: [(IntegratorMethod, f64); 4] = [
    (IntegratorMethod::Rk4, 0.001),
    (IntegratorMethod::Rk4, 0.002),
    (IntegratorMethod::Rk4Split, 0.005),
    (IntegratorMethod::Rk4Split, 0.010),
];

fn with(mut config: Config, method: IntegratorMethod) -> Config {
    config.integrator.method = method;
    config
}

/// Mean v_x (m/s) over the last 20 s of a 30 s run at `dt`, or at the largest step the
/// configuration accepts if that is smaller (returned too).
fn mean_vx(config: &Config, dt: f64) -> (f64, f64) {
    let dt = dt.min(Simulator::largest_dt(config).expect("a valid config"));
    let mut sim = Simulator::new(config.clone(), dt).expect("a valid config");
    let to = |t: f64| (t / dt).round() as usize;
    sim.step(to(10.0)).expect("inside the envelope");
    let (x0, t0) = (sim.state().position.x, sim.state().time);
    sim.step(to(30.0) - to(10.0)).expect("inside the envelope");
    let vx = (sim.state().position.x - x0) / (sim.state().time - t0);
    (vx, dt)
}

/// Wall time (s) of `steps` physics steps, the best of three.
fn time_steps(config: &Config, dt: f64, steps: usize) -> f64 {
    (0..3)
        .map(|_| {
            let mut sim = Simulator::new(config.clone(), dt).expect("a valid config");
            let start = Instant::now();
            sim.step(steps).expect("inside the envelope");
            start.elapsed().as_secs_f64()
        })
        .fold(f64::INFINITY, f64::min)
}

fn main() {
    println!("Largest physics step accepted:");
    for preset in [Preset::Default, Preset::Stabilised] {
        let config = preset.config();
        let model = waveglider_sim::model::Model::new(config.clone()).unwrap();
        let m = modes(&model);
        let split = with(config.clone(), IntegratorMethod::Rk4Split);
        let rk4_dt = Simulator::largest_dt(&config).unwrap();
        let split_dt = Simulator::largest_dt(&split).unwrap();
        let substeps = |dt: f64| Simulator::new(split.clone(), dt).unwrap().stop_substeps();
        println!(
            "  {:<10} rk4 {:.3} ms (λ = {:.0} 1/s, {}); rk4-split {:.3} ms (slow λ = {:.1} 1/s, \
             {}); stop substeps per half step at 5 / 10 ms: {} / {}",
            preset.name(),
            rk4_dt * 1e3,
            m.all.rate,
            m.all.mode,
            split_dt * 1e3,
            m.slow.rate,
            m.slow.mode,
            substeps(0.005),
            substeps(0.01),
        );
    }

    println!("\nMean v_x (m/s) of the paper's cases:");
    let mut cases: Vec<(String, Config)> = vec![("nominal".into(), Config::default())];
    let mut add = |label: &str, values: &[f64], set: &dyn Fn(&mut Config, f64)| {
        for v in values {
            let mut c = Config::default();
            set(&mut c, *v);
            cases.push((format!("{label} {v}"), c));
        }
    };
    add("joint_limit_deg", &[20.0, 30.0, 45.0, 60.0], &|c, v| {
        c.joint.limit_deg = v
    });
    add("area_factor", &[1.0, 2.0, 4.0], &|c, v| {
        c.wing.area_factor = v
    });
    add("omega_rad_s", &[1.5, 2.0, 2.5, 3.0], &|c, v| {
        c.sea.frequency_rad_s = v
    });
    add("amplitude_m", &[0.15, 0.20, 0.25, 0.30], &|c, v| {
        c.sea.amplitude_m = v
    });
    print!("  {:<22}", "case");
    for (method, dt) in RUNS {
        print!(" {:>16}", format!("{} {} ms", method.as_str(), dt * 1e3));
    }
    println!("   largest |Δ| against RK4 1 ms");
    for (name, config) in &cases {
        let runs: Vec<(f64, f64)> = RUNS
            .iter()
            .map(|(method, dt)| mean_vx(&with(config.clone(), *method), *dt))
            .collect();
        let vx: Vec<f64> = runs.iter().map(|r| r.0).collect();
        print!("  {name:<22}");
        for ((v, used), (_, dt)) in runs.iter().zip(RUNS) {
            // Marked: run at the largest step the configuration accepts, below the column's.
            let mark = if *used < dt {
                format!(" (at {:.2} ms)", used * 1e3)
            } else {
                String::new()
            };
            print!(" {:>16}", format!("{v:.5}{mark}"));
        }
        let worst = vx[1..]
            .iter()
            .map(|v| ((v - vx[0]) / vx[0]).abs())
            .fold(0.0, f64::max);
        println!("   {:.2} %", 100.0 * worst);
    }

    println!("\nCost on the nominal case (one simulator, scalar path, best of 3):");
    let steps = 20_000;
    let config = Config::default();
    for dt in [0.001, 0.002] {
        let rk4 = time_steps(&config, dt, steps) / steps as f64;
        let split_config = with(config.clone(), IntegratorMethod::Rk4Split);
        let split = time_steps(&split_config, dt, steps) / steps as f64;
        println!(
            "  at H = {} ms: rk4 {:.2} µs per step, rk4-split {:.2} µs per step ({:.2}×)",
            dt * 1e3,
            rk4 * 1e6,
            split * 1e6,
            split / rk4
        );
    }
    for (method, dt) in RUNS {
        let c = with(config.clone(), method);
        let n = (10.0 / dt).round() as usize;
        let per_second = time_steps(&c, dt, n) / 10.0;
        println!(
            "  {} at {} ms: {:.2} ms of wall time per simulated second",
            method.as_str(),
            dt * 1e3,
            per_second * 1e3
        );
    }
}
