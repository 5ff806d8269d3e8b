//! The physics options beyond the paper (docs/model.md §2.3, §3.4, §4.3) on the paper's cases
//! and a JONSWAP sea state, each alone and all together: mean v_x (last 20 s of 30 s, the
//! cases' measure), mean |lift| of wing 1 and the wing's amplitude (half its peak-to-peak
//! joint angle over the last 6 s), and the count of the paper's 11 findings met.
//!
//! `cargo run --release -p waveglider-sim --example options -- [table|stops] [TOML base]`
//! `table` (default) prints the markdown table; `stops` prints mean v_x against the stop
//! angle (15–65°) for each option set and the 45° diagnostics.

use waveglider_sim::params::{SeaKind, Stretching};
use waveglider_sim::{Config, DEFAULT_DT, Simulator};

const DURATION: f64 = 30.0;
const WINDOW: f64 = 20.0;
const ANGLE_WINDOW: f64 = 6.0;

/// (mean v_x, mean |lift₁|, wing amplitude in degrees, mean pitch amplitude in degrees).
fn run(config: &Config) -> (f64, f64, f64, f64) {
    let mut sim = Simulator::new(config.clone(), DEFAULT_DT).expect("valid config");
    let steps = (DURATION / DEFAULT_DT).round() as usize;
    let tail = steps - (WINDOW / DEFAULT_DT) as usize;
    let angle_tail = steps - (ANGLE_WINDOW / DEFAULT_DT) as usize;
    let (mut x0, mut t0, mut lift, mut n) = (0.0, 0.0, 0.0, 0.0);
    let (mut qmin, mut qmax) = (f64::INFINITY, f64::NEG_INFINITY);
    let (mut pmin, mut pmax) = (f64::INFINITY, f64::NEG_INFINITY);
    for i in 0..steps {
        if i == tail {
            x0 = sim.state().position.x;
            t0 = sim.state().time;
        }
        if sim.step(1).is_err() {
            return (f64::NAN, f64::NAN, f64::NAN, f64::NAN);
        }
        if i >= tail && i % 10 == 0 {
            let (_, l) = sim.loads();
            lift += l.foils[0].lift.abs();
            n += 1.0;
        }
        if i >= angle_tail {
            let s = sim.state();
            qmin = qmin.min(s.joints[0]);
            qmax = qmax.max(s.joints[0]);
            let pitch = s.rpy()[1];
            pmin = pmin.min(pitch);
            pmax = pmax.max(pitch);
        }
    }
    let s = sim.state();
    (
        (s.position.x - x0) / (s.time - t0),
        lift / n,
        0.5 * (qmax - qmin).to_degrees(),
        0.5 * (pmax - pmin).to_degrees(),
    )
}

/// A named change to a config.
type OptionSet = (&'static str, fn(&mut Config));

/// The option sets: name and how each changes a config.
fn option_sets() -> Vec<OptionSet> {
    vec![
        ("none", |_| {}),
        ("froude_krylov", |c| c.hull.froude_krylov = true),
        ("wing_added_mass", |c| c.wing.added_mass_factor = 1.0),
        ("wheeler", |c| c.sea.stretching = Stretching::Wheeler),
        ("all", |c| {
            c.hull.froude_krylov = true;
            c.wing.added_mass_factor = 1.0;
            c.sea.stretching = Stretching::Wheeler;
        }),
    ]
}

/// The paper's findings (docs/model.md §7) from the sweeps' mean v_x.
fn trends(nominal: f64, lim: &[f64], area: &[f64], freq: &[f64], amp: &[f64]) -> usize {
    let best = |v: &[f64]| v.iter().copied().fold(f64::INFINITY, f64::min);
    [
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
    ]
    .iter()
    .filter(|t| **t)
    .count()
}

fn table(base: &Config) {
    println!(
        "| options | nominal v_x | L = 20/30/45/60° v_x | S ×1/2/4 v_x | ω = 1.5/2/2.5/3 v_x | A = 0.15/0.20/0.25/0.30 v_x | JONSWAP H_s 0.6 m T_p 3 s v_x (seeds 0–3) | nominal mean \\|lift\\| (N) | nominal wing amplitude (°) | nominal pitch amplitude (°) | findings |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|---|");
    for (name, set) in option_sets() {
        let mut b = base.clone();
        set(&mut b);
        let with = |f: &dyn Fn(&mut Config)| {
            let mut c = b.clone();
            f(&mut c);
            run(&c)
        };
        let nominal = with(&|_| {});
        let sweep = |values: &[f64], f: fn(&mut Config, f64)| -> Vec<f64> {
            values
                .iter()
                .map(|&v| with(&|c: &mut Config| f(c, v)).0)
                .collect()
        };
        let lim = sweep(&[20.0, 30.0, 45.0, 60.0], |c, v| c.joint.limit_deg = v);
        let area = sweep(&[1.0, 2.0, 4.0], |c, v| c.wing.area_factor = v);
        let freq = sweep(&[1.5, 2.0, 2.5, 3.0], |c, v| c.sea.frequency_rad_s = v);
        let amp = sweep(&[0.15, 0.20, 0.25, 0.30], |c, v| c.sea.amplitude_m = v);
        let sea: Vec<f64> = (0..4)
            .map(|seed| {
                with(&|c: &mut Config| {
                    c.sea.kind = SeaKind::Jonswap;
                    c.sea.significant_height_m = 0.6;
                    c.sea.peak_period_s = 3.0;
                    c.sea.seed = seed;
                })
                .0
            })
            .collect();
        let sea_mean = sea.iter().sum::<f64>() / sea.len() as f64;
        let f = |v: &[f64]| {
            v.iter()
                .map(|x| format!("{x:+.3}"))
                .collect::<Vec<_>>()
                .join(" / ")
        };
        println!(
            "| {name} | {:+.3} | {} | {} | {} | {} | {sea_mean:+.3} ({}) | {:.1} | {:.1} | {:.1} | {}/11 |",
            nominal.0,
            f(&lim),
            f(&area),
            f(&freq),
            f(&amp),
            f(&sea),
            nominal.1,
            nominal.2,
            nominal.3,
            trends(nominal.0, &lim, &area, &freq, &amp)
        );
    }
}

fn stops(base: &Config) {
    let angles = [
        15.0, 20.0, 25.0, 30.0, 35.0, 40.0, 45.0, 50.0, 55.0, 60.0, 65.0,
    ];
    let mut sets = option_sets();
    sets.push(("wing_added_mass, cp mid-chord", |c| {
        c.wing.added_mass_factor = 1.0;
        c.wing.pressure_centre_chord_fraction = 0.5;
    }));
    print!("| options |");
    for a in angles {
        print!(" {a:.0}° |");
    }
    println!();
    println!("|---|{}", "---|".repeat(angles.len()));
    for (name, set) in sets {
        print!("| {name} |");
        for a in angles {
            let mut c = base.clone();
            set(&mut c);
            c.joint.limit_deg = a;
            let (vx, lift, amp, pitch) = run(&c);
            if std::env::var("STOPS_DETAIL").is_ok() {
                eprintln!(
                    "{name} {a}: vx {vx:+.4} lift {lift:.1} wing {amp:.1}° pitch {pitch:.1}°"
                );
            }
            print!(" {vx:+.3} |");
        }
        println!();
    }
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let mode = args.get(1).map(String::as_str).unwrap_or("table");
    let base =
        Config::from_toml_str(args.get(2).map(String::as_str).unwrap_or("")).expect("a config");
    match mode {
        "table" => table(&base),
        "stops" => stops(&base),
        other => panic!("unknown mode {other}: table or stops"),
    }
}
