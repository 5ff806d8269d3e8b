//! Runs the paper's nominal case and four sweeps (MODEL.md §7) and prints mean_vx for each.
//!
//! `cargo run --release -p waveglider-sim --example sweep -- [TOML overrides] [duration_s]`
//! e.g. `-- 'preset = "paper-literal"' 30`. The Python `waveglider cases` command is the full
//! version (CSV, figures, summary.json); this is a quick calibration aid.

use waveglider_sim::{Config, DEFAULT_DT, Simulator};

fn mean_vx(config: &Config, duration: f64) -> (f64, f64, f64) {
    let mut sim = Simulator::new(config.clone(), DEFAULT_DT).expect("valid config");
    let steps = (duration / DEFAULT_DT).round() as usize;
    let tail_start = steps.saturating_sub((20.0 / DEFAULT_DT) as usize);
    let (mut x0, mut t0) = (0.0, 0.0);
    let mut depth = 0.0;
    let mut wet = 0.0;
    let mut n = 0.0;
    for i in 0..steps {
        if i == tail_start {
            x0 = sim.state().position.x;
            t0 = sim.state().time;
        }
        if sim.step(1).is_err() {
            return (f64::NAN, f64::NAN, f64::NAN);
        }
        if i >= tail_start && i % 10 == 0 {
            let (_, l) = sim.loads();
            depth += sim.state().position.z - l.surface_height;
            wet += l.hydrostatics.volume / sim.model().hull.dry_volume;
            n += 1.0;
        }
    }
    let s = sim.state();
    ((s.position.x - x0) / (s.time - t0), depth / n, wet / n)
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let overrides = args.get(1).cloned().unwrap_or_default();
    let duration: f64 = args
        .get(2)
        .map(|d| d.parse().expect("duration"))
        .unwrap_or(30.0);
    let base = Config::from_toml_str(&overrides).expect("valid overrides");
    let report = |name: &str, c: Config| {
        let (vx, depth, wet) = mean_vx(&c, duration);
        println!("{name:<24} mean_vx {vx:+.4} m/s   depth {depth:.3} m   wet {wet:.3}");
    };
    report("nominal", base.clone());
    for l in [20.0, 30.0, 45.0, 60.0] {
        let mut c = base.clone();
        c.joint.limit_deg = l;
        report(&format!("joint_limit {l}"), c);
    }
    for f in [1.0, 2.0, 4.0] {
        let mut c = base.clone();
        c.wing.area_factor = f;
        report(&format!("area x{f}"), c);
    }
    for w in [1.5, 2.0, 2.5, 3.0] {
        let mut c = base.clone();
        c.sea.frequency_rad_s = w;
        report(&format!("omega {w}"), c);
    }
    for a in [0.15, 0.20, 0.25, 0.30] {
        let mut c = base.clone();
        c.sea.amplitude_m = a;
        report(&format!("amplitude {a}"), c);
    }
}
