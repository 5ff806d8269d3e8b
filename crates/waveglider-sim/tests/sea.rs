//! The sea's statistical and physical properties: synthesised spectra against their targets,
//! directional spreading, no repeat within an hour, the current's Galilean invariance and
//! drift, seeds. Run in release mode (`cargo test --release`).

use std::f64::consts::PI;

use nalgebra::Vector3;
use waveglider_sim::params::{CurrentParams, SeaKind, SeaParams, Spreading};
use waveglider_sim::sea::{Sea, spectrum};
use waveglider_sim::sim::Command;
use waveglider_sim::{Config, DEFAULT_DT, Simulator, State};

fn spectral(kind: SeaKind, seed: u64) -> SeaParams {
    let mut sea = Config::default().sea;
    sea.kind = kind;
    sea.seed = seed;
    sea
}

/// η(t) at a point, sampled every `dt` for `duration` seconds (elevation up, m).
fn record(sea: &Sea, x: f64, y: f64, duration: f64, dt: f64) -> Vec<f64> {
    let n = (duration / dt) as usize;
    (0..n).map(|i| -sea.height(x, y, i as f64 * dt)).collect()
}

/// The variance of `eta` in each Fourier bin m (rad/s = 2π m / T), m in `bins`.
fn periodogram(eta: &[f64], dt: f64, bins: std::ops::Range<usize>) -> Vec<(f64, f64)> {
    let n = eta.len();
    let duration = n as f64 * dt;
    bins.map(|m| {
        let omega = 2.0 * PI * m as f64 / duration;
        let (step_sin, step_cos) = (omega * dt).sin_cos();
        let (mut c, mut s) = (1.0, 0.0);
        let (mut re, mut im) = (0.0, 0.0);
        for (i, v) in eta.iter().enumerate() {
            re += v * c;
            im -= v * s;
            // Rotate the phasor by ω dt; renormalise now and then.
            let (c2, s2) = (c * step_cos - s * step_sin, s * step_cos + c * step_sin);
            (c, s) = (c2, s2);
            if i % 1024 == 1023 {
                let norm = (c * c + s * s).sqrt();
                (c, s) = (c / norm, s / norm);
            }
        }
        (omega, 2.0 * (re * re + im * im) / (n * n) as f64)
    })
    .collect()
}

#[test]
fn a_long_record_has_the_significant_height_peak_and_spectrum_asked_for() {
    let (duration, dt) = (3600.0, 0.25);
    for (kind, seed) in [
        (SeaKind::Jonswap, 0),
        (SeaKind::Jonswap, 7),
        (SeaKind::PiersonMoskowitz, 3),
    ] {
        let params = spectral(kind, seed);
        let sea = Sea::new(&params, &CurrentParams::NONE).unwrap();
        let eta = record(&sea, 3.0, -2.0, duration, dt);
        let mean = eta.iter().sum::<f64>() / eta.len() as f64;
        let variance = eta.iter().map(|v| (v - mean) * (v - mean)).sum::<f64>() / eta.len() as f64;
        let hs = 4.0 * variance.sqrt();
        assert!(
            (hs / params.significant_height_m - 1.0).abs() < 0.03,
            "{kind:?} seed {seed}: 4 std = {hs}"
        );

        // Periodogram over the synthesised band, then the spectrum smoothed over ±0.1 ω_p.
        let wp = 2.0 * PI / params.peak_period_s;
        let bin = 2.0 * PI / duration;
        let lo = (0.4 * wp / bin) as usize;
        let hi = (4.5 * wp / bin) as usize;
        let p = periodogram(&eta, dt, lo..hi);
        let half = (0.1 * wp / bin) as usize;
        let smoothed: Vec<f64> = (half..p.len() - half)
            .map(|i| p[i - half..=i + half].iter().map(|(_, v)| v).sum::<f64>())
            .collect();
        let peak = (0..smoothed.len())
            .max_by(|&a, &b| smoothed[a].total_cmp(&smoothed[b]))
            .unwrap();
        let peak_period = 2.0 * PI / p[peak + half].0;
        assert!(
            (peak_period / params.peak_period_s - 1.0).abs() < 0.05,
            "{kind:?} seed {seed}: peak period {peak_period}"
        );

        // The record's energy per band against the target spectrum's.
        let target = |a: f64, b: f64| {
            let steps = 400;
            let h = (b - a) / steps as f64;
            (0..steps)
                .map(|i| {
                    let w = a + (i as f64 + 0.5) * h;
                    h * spectrum::density(
                        kind,
                        params.significant_height_m,
                        params.peak_period_s,
                        params.gamma,
                        w,
                    )
                })
                .sum::<f64>()
        };
        let m0 = params.significant_height_m.powi(2) / 16.0;
        for (a, b) in [(0.5, 0.9), (0.9, 1.1), (1.1, 1.6), (1.6, 4.0)] {
            let measured: f64 = p
                .iter()
                .filter(|(w, _)| *w >= a * wp && *w < b * wp)
                .map(|(_, v)| v)
                .sum();
            let expected = target(a * wp, b * wp);
            assert!(
                (measured - expected).abs() < 0.06 * m0 + 0.2 * expected,
                "{kind:?} seed {seed} band [{a}, {b}] ω_p: {measured} vs {expected}"
            );
        }
        // Mean period T_m01 = 2π m0/m1 within 3 % of the target's.
        let (m0r, m1r) = p
            .iter()
            .fold((0.0, 0.0), |(a, b), (w, v)| (a + v, b + w * v));
        let (m0t, m1t) = (0..2000).fold((0.0, 0.0), |(a, b), i| {
            let h = 3.5 * wp / 2000.0;
            let w = 0.5 * wp + (i as f64 + 0.5) * h;
            let s = spectrum::density(
                kind,
                params.significant_height_m,
                params.peak_period_s,
                params.gamma,
                w,
            ) * h;
            (a + s, b + w * s)
        });
        let (tm01_record, tm01_target) = (m0r / m1r, m0t / m1t);
        assert!(
            (tm01_record / tm01_target - 1.0).abs() < 0.03,
            "{kind:?} seed {seed}: T_m01 {tm01_record} vs {tm01_target} (×2π)"
        );
    }
}

#[test]
fn the_sea_does_not_repeat_within_an_hour() {
    let sea = Sea::new(&spectral(SeaKind::Jonswap, 1), &CurrentParams::NONE).unwrap();
    let dt = 0.25;
    let eta = record(&sea, 0.0, 0.0, 2.0 * 3600.0 + 700.0, dt);
    let window = (600.0 / dt) as usize;
    let a = &eta[..window];
    let norm_a = a.iter().map(|v| v * v).sum::<f64>().sqrt();
    let mut worst: f64 = 0.0;
    for lag in (60.0 / dt) as usize..=(3600.0 / dt) as usize {
        let b = &eta[lag..lag + window];
        let dot: f64 = a.iter().zip(b).map(|(x, y)| x * y).sum();
        let norm_b = b.iter().map(|v| v * v).sum::<f64>().sqrt();
        worst = worst.max(dot / (norm_a * norm_b));
    }
    assert!(
        worst < 0.8,
        "a 10-minute window recurs with correlation {worst}"
    );
}

#[test]
fn the_components_spread_as_cos_2s_around_the_mean_direction() {
    for (s, mean_deg, n) in [(2.0, 30.0, 32), (10.0, -45.0, 64), (40.0, 170.0, 32)] {
        let mut params = spectral(SeaKind::Jonswap, 9);
        params.spreading_s = Spreading::CosTwoS(s);
        params.direction_deg = mean_deg;
        params.components = n;
        let sea = Sea::new(&params, &CurrentParams::NONE).unwrap();
        let c = sea.components();
        // Energy-weighted circular moments (the components carry equal energy).
        let (sx, sy) = c
            .direction
            .iter()
            .zip(&c.amplitude)
            .fold((0.0, 0.0), |(x, y), (d, a)| {
                (x + a * a * d.cos(), y + a * a * d.sin())
            });
        let total: f64 = c.amplitude.iter().map(|a| a * a).sum();
        let resultant = (sx * sx + sy * sy).sqrt() / total;
        let mean = sy.atan2(sx).to_degrees();
        let wrapped = (mean - mean_deg + 540.0).rem_euclid(360.0) - 180.0;
        assert!(wrapped.abs() < 3.0, "s = {s}: mean direction {mean}°");
        // For cos-2s the first circular moment is s/(s+1), the spread σ = √(2/(s+1)).
        let spread = (2.0 * (1.0 - resultant)).sqrt();
        let expected = (2.0 / (s + 1.0)).sqrt();
        assert!(
            (spread / expected - 1.0).abs() < 0.08,
            "s = {s}: spread {spread} vs {expected}"
        );
    }
    // Long-crested: every component along the mean direction.
    let mut params = spectral(SeaKind::PiersonMoskowitz, 2);
    params.direction_deg = 60.0;
    let sea = Sea::new(&params, &CurrentParams::NONE).unwrap();
    assert!(
        sea.components()
            .direction
            .iter()
            .all(|d| (d - 60f64.to_radians()).abs() < 1e-15)
    );
}

fn calm_with(current: CurrentParams) -> Config {
    let mut c = Config::default();
    c.sea.amplitude_m = 0.0;
    c.current = current;
    c
}

#[test]
fn relative_to_the_water_a_current_changes_nothing() {
    // Galilean invariance: in calm water, the glider in a uniform current moves relative to
    // the water exactly as in still water.
    let current = CurrentParams {
        speed_m_s: 0.4,
        direction_deg: 35.0,
    };
    let v_c = Vector3::new(
        0.4 * 35f64.to_radians().cos(),
        0.4 * 35f64.to_radians().sin(),
        0.0,
    );
    let mut start = State::at_rest(
        Vector3::new(0.0, 0.0, 0.12),
        [0.05, -0.04, 2.0],
        [0.2, -0.1],
        0.35,
    );
    start.twist[5] = 0.3;
    start.joint_rates = [0.5, -0.2];
    let mut still = Simulator::new(calm_with(CurrentParams::NONE), DEFAULT_DT).unwrap();
    let mut moving = Simulator::new(calm_with(current), DEFAULT_DT).unwrap();
    still.reset(start).unwrap();
    let mut drifting = start;
    let body_current = drifting.unit_attitude().inverse() * v_c;
    for k in 0..3 {
        drifting.twist[k] += body_current[k];
    }
    moving.reset(drifting).unwrap();
    for (i, (l1, l2)) in [(0.1, 0.6), (0.5, 0.2), (0.0, 0.9), (0.3, 0.3)]
        .iter()
        .enumerate()
    {
        let command = Command {
            limits: [*l1, *l2],
            thrust: 0.5 * i as f64,
            rudder: 0.0,
        };
        still.set_command(command).unwrap();
        moving.set_command(command).unwrap();
        still.step(2500).unwrap();
        moving.step(2500).unwrap();
        let (a, b) = (still.state(), moving.state());
        let drift = v_c * b.time;
        assert!(
            (b.position - drift - a.position).norm() < 1e-9,
            "{}",
            (b.position - drift - a.position).norm()
        );
        assert!((b.attitude.coords - a.attitude.coords).norm() < 1e-9);
        let relative = b.twist.fixed_rows::<3>(0) - b.unit_attitude().inverse() * v_c;
        assert!((relative - a.twist.fixed_rows::<3>(0)).norm() < 1e-9);
        assert!((b.twist.fixed_rows::<3>(3) - a.twist.fixed_rows::<3>(3)).norm() < 1e-9);
        for j in 0..2 {
            assert!((b.joints[j] - a.joints[j]).abs() < 1e-9);
        }
        assert!((b.propeller_energy - a.propeller_energy).abs() < 1e-9);
    }
}

#[test]
fn with_its_stops_closed_a_glider_drifts_at_the_current() {
    let current = CurrentParams {
        speed_m_s: 0.3,
        direction_deg: 120.0,
    };
    let mut sim = Simulator::new(calm_with(current), DEFAULT_DT).unwrap();
    sim.set_command(Command {
        limits: [0.0, 0.0],
        thrust: 0.0,
        rudder: 0.0,
    })
    .unwrap();
    sim.step(150_000).unwrap();
    let x0 = sim.state().position;
    sim.step(30_000).unwrap();
    let velocity = (sim.state().position - x0) / 30.0;
    let expected = sim.sea().current().velocity;
    assert!(
        (velocity - expected).norm() < 0.01 * 0.3,
        "{velocity} vs {expected}"
    );
}

#[test]
fn the_same_seed_gives_the_same_voyage_and_another_seed_another() {
    let run = |seed: u64| {
        let mut c = Config {
            sea: spectral(SeaKind::Jonswap, seed),
            ..Config::default()
        };
        c.sea.spreading_s = Spreading::CosTwoS(6.0);
        c.current.speed_m_s = 0.1;
        let mut sim = Simulator::new(c, DEFAULT_DT).unwrap();
        sim.step(3000).unwrap();
        sim.state().to_array().map(f64::to_bits)
    };
    assert_eq!(run(4), run(4));
    assert_ne!(run(4), run(5));
}

#[test]
fn spectral_seas_in_the_validated_range_sail_and_out_of_it_are_refused() {
    for (hs, tp) in [(0.2, 1.5), (0.85, 2.5), (1.5, 4.5), (3.0, 8.0)] {
        let mut c = Config {
            sea: spectral(SeaKind::Jonswap, 1),
            ..Config::default()
        };
        c.sea.significant_height_m = hs;
        c.sea.peak_period_s = tp;
        c.sea.spreading_s = Spreading::CosTwoS(1.0);
        let mut sim = Simulator::new(c, DEFAULT_DT).unwrap();
        sim.set_command(Command {
            limits: [1.2, 0.0],
            thrust: 2.0,
            rudder: 0.0,
        })
        .unwrap();
        sim.step(20_000).unwrap();
        let s = sim.state();
        assert!(
            s.position.norm() < 100.0 && s.twist.norm() < 50.0,
            "Hs {hs} Tp {tp}: {s:?}"
        );
    }
    for (field, edit) in [
        (
            "sea.significant_height_m",
            Box::new(|s: &mut SeaParams| s.significant_height_m = 3.5)
                as Box<dyn Fn(&mut SeaParams)>,
        ),
        (
            "sea.significant_height_m",
            Box::new(|s: &mut SeaParams| s.significant_height_m = 1.0),
        ),
        (
            "sea.peak_period_s",
            Box::new(|s: &mut SeaParams| s.peak_period_s = 1.0),
        ),
        (
            "sea.gamma",
            Box::new(|s: &mut SeaParams| s.gamma = f64::NAN),
        ),
        (
            "sea.components",
            Box::new(|s: &mut SeaParams| s.components = 0),
        ),
        (
            "sea.spreading_s",
            Box::new(|s: &mut SeaParams| s.spreading_s = Spreading::CosTwoS(0.5)),
        ),
        (
            "sea.direction_deg",
            Box::new(|s: &mut SeaParams| s.direction_deg = f64::INFINITY),
        ),
    ] {
        let mut sea = spectral(SeaKind::Jonswap, 0);
        sea.peak_period_s = 2.0;
        edit(&mut sea);
        let err = Sea::new(&sea, &CurrentParams::NONE).unwrap_err();
        assert!(err.to_string().contains(field), "{field}: {err}");
    }
    let err = Sea::new(
        &spectral(SeaKind::Jonswap, 0),
        &CurrentParams {
            speed_m_s: 2.0,
            direction_deg: 0.0,
        },
    )
    .unwrap_err();
    assert!(err.to_string().contains("current.speed_m_s"), "{err}");
}

/// The flow near a point ([`Sea::local_flow`]) is the flow at the point, and its slope and
/// velocity gradient are the central differences of the sampled height and velocity, for a
/// directional spectral sea with a current and a regular wave off the x axis, below the mean
/// level and inside a crest (where the attenuation is clamped: no z derivative).
#[test]
fn the_local_flow_is_the_flow_at_the_point_and_its_derivatives_the_differences() {
    let mut spread = spectral(SeaKind::Jonswap, 7);
    spread.significant_height_m = 2.0;
    spread.peak_period_s = 6.0;
    spread.spreading_s = Spreading::CosTwoS(4.0);
    spread.direction_deg = 30.0;
    let mut regular = Config::default().sea;
    regular.direction_deg = 50.0;
    let current = CurrentParams {
        speed_m_s: 0.4,
        direction_deg: 120.0,
    };
    for params in [spread, regular] {
        let sea = Sea::new(&params, &current).unwrap();
        for (p, t) in [
            (Vector3::new(3.0, -2.0, 4.0), 17.3),
            (Vector3::new(-1.5, 0.7, -0.3), 5.1),
        ] {
            let local = sea.local_flow(&p, t);
            let at = sea.sample_flow(&p, t);
            let scale = at.velocity.norm().max(1e-3);
            assert!(
                (local.flow.height - at.height).abs()
                    < 1e-12 * params.significant_height_m.max(1.0)
            );
            assert!((local.flow.velocity - at.velocity).norm() < 1e-12 * scale);
            assert!((local.flow.acceleration - at.acceleration).norm() < 1e-11 * scale.max(1.0));
            let d = 1e-4;
            for (j, e) in [Vector3::x(), Vector3::y(), Vector3::z()]
                .iter()
                .enumerate()
            {
                if j == 2 && p.z < d {
                    // Inside a crest the attenuation is clamped: u does not vary with z.
                    assert_eq!(local.gradient.column(2).norm(), 0.0);
                    continue;
                }
                let (a, b) = (
                    sea.sample_flow(&(p + e * d), t),
                    sea.sample_flow(&(p - e * d), t),
                );
                let du = (a.velocity - b.velocity) / (2.0 * d);
                let err = (local.gradient.column(j) - du).norm();
                assert!(err < 1e-6 * du.norm().max(1e-2), "∂u/∂x_{j}: {err} of {du}");
                if j < 2 {
                    let dh = (a.height - b.height) / (2.0 * d);
                    assert!(
                        (local.slope[j] - dh).abs() < 1e-7,
                        "slope {j}: {} vs {dh}",
                        local.slope[j]
                    );
                    // The slope's own differences: the curvature (xx, xy; yy).
                    let (la, lb) = (
                        sea.local_flow(&(p + e * d), t),
                        sea.local_flow(&(p - e * d), t),
                    );
                    let ds = [0, 1].map(|i| (la.slope[i] - lb.slope[i]) / (2.0 * d));
                    let c = local.curvature;
                    let want = if j == 0 { [c[0], c[1]] } else { [c[1], c[2]] };
                    for (w, g) in want.iter().zip(ds) {
                        assert!(
                            (w - g).abs() < 1e-6 * g.abs().max(1e-2),
                            "curvature {j}: {w} vs {g}"
                        );
                    }
                }
            }
            let dt = 1e-4;
            let dh = (sea.sample_flow(&p, t + dt).height - sea.sample_flow(&p, t - dt).height)
                / (2.0 * dt);
            assert!(
                (local.rate - dh).abs() < 1e-7,
                "rate {} vs {dh}",
                local.rate
            );
            // The time derivatives of the rate, the slope and the acceleration likewise.
            let (la, lb) = (sea.local_flow(&p, t + dt), sea.local_flow(&p, t - dt));
            let rate2 = (la.rate - lb.rate) / (2.0 * dt);
            assert!(
                (local.rate2 - rate2).abs() < 1e-6 * rate2.abs().max(1.0),
                "{rate2}"
            );
            for i in 0..2 {
                let ds = (la.slope[i] - lb.slope[i]) / (2.0 * dt);
                assert!(
                    (local.slope_rate[i] - ds).abs() < 1e-6 * ds.abs().max(1e-2),
                    "{ds}"
                );
            }
            let jerk = (la.flow.acceleration - lb.flow.acceleration) / (2.0 * dt);
            assert!(
                (local.jerk - jerk).norm() < 1e-6 * jerk.norm().max(1e-2),
                "{jerk}"
            );
            // Shifted 0.3 m and 0.01 s: the sampled flow there to the expansion's order.
            let (d, tau) = (Vector3::new(0.2, -0.1, 0.2), 0.01);
            let there = local.shifted(&d, tau);
            let want = sea.sample_flow(&(p + d), t + tau);
            assert!(
                (there.flow.height - want.height).abs()
                    < 2e-3 * params.significant_height_m.max(1.0)
            );
            assert!((there.flow.velocity - want.velocity).norm() < 0.05 * scale);
            // Only in time (the "local" reading's stages): far closer.
            let later = local.shifted(&Vector3::zeros(), tau);
            let want = sea.sample_flow(&p, t + tau);
            assert!((later.flow.height - want.height).abs() < 1e-5);
            assert!((later.flow.velocity - want.velocity).norm() < 1e-5 * scale.max(1.0));
            assert!((later.flow.acceleration - want.acceleration).norm() < 1e-3 * scale.max(1.0));
            if p.z > 0.0 {
                // Irrotational and incompressible below the mean level.
                let g = local.gradient;
                assert!((g - g.transpose()).norm() < 1e-12 * g.norm());
                assert!(g.trace().abs() < 1e-12 * g.norm());
            }
        }
    }
}
