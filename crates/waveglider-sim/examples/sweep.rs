//! Runs the paper's nominal case and four sweeps (docs/model.md §7) and prints mean_vx for each.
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
            wet += l.hydrostatics.volume / sim.model().physics.hull.dry_volume;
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
    let quiet = std::env::var("SWEEP_QUIET").is_ok();
    let report = |name: &str, c: Config| {
        let (vx, depth, wet) = mean_vx(&c, duration);
        if !quiet {
            println!("{name:<24} mean_vx {vx:+.4} m/s   depth {depth:.3} m   wet {wet:.3}");
        }
        vx
    };
    let nominal = report("nominal", base.clone());
    let sweep = |values: &[f64], set: &dyn Fn(&mut Config, f64), label: &str| {
        values
            .iter()
            .map(|v| {
                let mut c = base.clone();
                set(&mut c, *v);
                report(&format!("{label} {v}"), c)
            })
            .collect::<Vec<_>>()
    };
    let lim = sweep(
        &[20.0, 30.0, 45.0, 60.0],
        &|c, v| c.joint.limit_deg = v,
        "joint_limit",
    );
    let area = sweep(&[1.0, 2.0, 4.0], &|c, v| c.wing.area_factor = v, "area x");
    let freq = sweep(
        &[1.5, 2.0, 2.5, 3.0],
        &|c, v| c.sea.frequency_rad_s = v,
        "omega",
    );
    let amp = sweep(
        &[0.15, 0.20, 0.25, 0.30],
        &|c, v| c.sea.amplitude_m = v,
        "amplitude",
    );
    let best = |v: &[f64]| v.iter().copied().fold(f64::INFINITY, f64::min);
    let trends = [
        (-0.20..=-0.05).contains(&nominal),
        lim[0] < 0.0,
        lim[1] < 0.0,
        lim[2] > 0.0,
        lim[3] > 0.0,
        area[1] < area[0],
        area[1] - area[2] < area[0] - area[1],
        freq[0] > best(&freq[1..3]),
        freq[3] > best(&freq[1..3]),
        amp[0] > best(&amp[1..3]),
        amp[3] > best(&amp[1..3]),
    ];
    let met = trends.iter().filter(|t| **t).count();
    println!(
        "trends {met}/11 {:?} nominal {nominal:+.4} lim {lim:+.3?} area {area:+.3?} freq {freq:+.3?} amp {amp:+.3?}",
        trends.map(|t| t as u8)
    );
}
