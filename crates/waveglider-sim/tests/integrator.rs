//! The `rk4-split` integrator from outside: its stability bound (the checker accepts just
//! below it and refuses just above, naming `dt`, the range and the mode), RK4's bound as it
//! was, and a fuzz test over the validated ranges: wherever RK4 at 1 ms keeps the envelope for
//! a few simulated seconds, `rk4-split` at the largest step its bound accepts (at most 10 ms)
//! keeps it too. Run in release mode.

use waveglider_sim::error::ConfigError;
use waveglider_sim::params::{IntegratorMethod, Preset};
use waveglider_sim::sim::{Command, modes};
use waveglider_sim::{Config, DEFAULT_DT, Simulator};

fn split(mut config: Config) -> Config {
    config.integrator.method = IntegratorMethod::Rk4Split;
    config
}

/// The range text of a refused `dt`.
fn refused_dt(config: &Config, dt: f64) -> String {
    match Simulator::new(config.clone(), dt) {
        Err(ConfigError::OutOfRange {
            field,
            value,
            range,
        }) => {
            assert_eq!(field, "dt");
            assert_eq!(value, dt);
            range
        }
        other => panic!("dt = {dt} was not refused: {other:?}"),
    }
}

#[test]
fn the_split_bound_accepts_just_below_and_refuses_just_above() {
    for preset in [Preset::Default, Preset::Stabilised] {
        let config = split(preset.config());
        let largest = Simulator::largest_dt(&config).unwrap();
        let model = waveglider_sim::model::Model::new(config.clone()).unwrap();
        let m = modes(&model);
        // The slow modes bound it (64 substeps leave the stops far from binding), and it
        // reaches the 10 ms the speed work asks for.
        assert_eq!(largest, m.slow.max_dt());
        assert!(largest >= 0.01, "{preset:?}: {largest}");
        assert!(m.stop.rate > m.slow.rate && m.all == m.stop);
        let sim = Simulator::new(config.clone(), largest * (1.0 - 1e-9)).unwrap();
        assert_eq!(sim.integrator(), IntegratorMethod::Rk4Split);
        assert!(sim.stop_substeps() >= 1);
        let range = refused_dt(&config, largest * (1.0 + 1e-9));
        assert!(
            range.contains("rk4-split") && range.contains(m.slow.mode),
            "{range}"
        );

        // With one substep the stop flow binds: dt/2 · λ_stop ≤ 2.5.
        let mut one = config.clone();
        one.integrator.max_stop_substeps = 1;
        let largest = Simulator::largest_dt(&one).unwrap();
        assert!((largest - 2.0 * m.stop.max_dt()).abs() < 1e-15, "{largest}");
        let sim = Simulator::new(one.clone(), largest * (1.0 - 1e-9)).unwrap();
        assert_eq!(sim.stop_substeps(), 1);
        let range = refused_dt(&one, largest * (1.0 + 1e-9));
        assert!(
            range.contains("max_stop_substeps") && range.contains("on its stop"),
            "{range}"
        );
    }
}

#[test]
fn rk4_keeps_its_bound() {
    // Every preset on RK4 (the fast one's own integrator is the split).
    for preset in Preset::ALL {
        let mut config = preset.config();
        config.integrator.method = IntegratorMethod::Rk4;
        let model = waveglider_sim::model::Model::new(config.clone()).unwrap();
        let largest = Simulator::largest_dt(&config).unwrap();
        let stiffest = waveglider_sim::sim::stiffest_mode(&model);
        assert_eq!(largest, stiffest.max_dt().min(waveglider_sim::sim::MAX_DT));
        assert!(largest < 0.004, "{preset:?}: {largest}");
        Simulator::new(config.clone(), largest * (1.0 - 1e-9)).unwrap();
        let range = refused_dt(&config, largest * (1.0 + 1e-9));
        assert!(
            range.contains("RK4") && range.contains(stiffest.mode),
            "{range}"
        );
    }
}

#[test]
fn the_method_is_read_from_toml_and_refuses_unknown_names() {
    let c = Config::from_toml_str("[integrator]\nmethod = \"rk4-split\"\nmax_stop_substeps = 8\n")
        .unwrap();
    assert_eq!(c.integrator.method, IntegratorMethod::Rk4Split);
    assert_eq!(c.integrator.max_stop_substeps, 8);
    assert_eq!(
        Config::from_toml_str("").unwrap().integrator.method,
        IntegratorMethod::Rk4
    );
    let e = Config::from_toml_str("[integrator]\nmethod = \"euler\"\n").unwrap_err();
    assert!(e.to_string().contains("integrator.method"), "{e}");
    let e = Config::from_toml_str("[integrator]\nmax_stop_substeps = 0\n").unwrap_err();
    assert!(
        e.to_string().contains("integrator.max_stop_substeps"),
        "{e}"
    );
}

/// A denser sea rebuilds the model: `rk4-split`'s substeps follow it (the foils' damping
/// grows with the density), and a step the new water's bound refuses leaves everything as
/// it was.
#[test]
fn a_new_water_density_rechecks_the_split_step() {
    let config = split(Config::default());
    let mut sim = Simulator::new(config.clone(), 0.01).unwrap();
    let before = sim.stop_substeps();
    let (mut sea, current) = (config.sea, config.current);
    sea.density_kg_m3 = 4000.0;
    match sim.set_sea(sea, current) {
        Ok(()) => assert!(sim.stop_substeps() >= before),
        Err(ConfigError::OutOfRange { field, .. }) => {
            assert_eq!(field, "dt");
            assert_eq!(sim.config().sea, config.sea);
            assert_eq!(sim.stop_substeps(), before);
        }
        Err(e) => panic!("{e}"),
    }
    let mut denser = sea;
    denser.density_kg_m3 = 1100.0;
    sim.set_sea(denser, current).unwrap();
    assert_eq!(sim.config().sea.density_kg_m3, 1100.0);
    sim.step(100).unwrap();
}

/// SplitMix64: a small, fixed random stream for the fuzz test.
struct Draw(u64);

impl Draw {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    /// Uniform in [lo, hi).
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * ((self.next() >> 11) as f64 / (1u64 << 53) as f64)
    }

    fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }
}

/// A random configuration: a random sea over the sea's validated ranges (regular,
/// JONSWAP or Pierson–Moskowitz, any direction, spread or not, a current) and a few random
/// vehicle fields, each a factor in [¼, 4] of the default preset's value (a zero default:
/// within ±0.1), clamped into the field's range from the table. None when the checker refuses
/// the draw.
fn random_config(d: &mut Draw) -> Option<Config> {
    let base = if d.below(3) == 0 {
        Preset::Stabilised
    } else {
        Preset::Default
    }
    .config();
    let range = |name: &str| {
        let r = Config::ranges()
            .into_iter()
            .find(|(n, _)| n == name)
            .unwrap_or_else(|| panic!("{name}"))
            .1;
        (r.low, r.high)
    };
    let mut table = base.to_table();
    let set = |table: &mut toml::Table, name: &str, value: toml::Value| {
        let (path, index) = match name.find('[') {
            Some(i) => (
                &name[..i],
                name[i + 1..name.len() - 1].parse::<usize>().ok(),
            ),
            None => (name, None),
        };
        let (section, key) = path.split_once('.').unwrap();
        let slot = table[section].as_table_mut().unwrap();
        match index {
            Some(i) => slot.get_mut(key).unwrap().as_array_mut().unwrap()[i] = value,
            None => {
                slot.insert(key.to_string(), value);
            }
        }
    };
    // The sea.
    let kind = ["regular", "jonswap", "pierson_moskowitz"][d.below(3)];
    set(&mut table, "sea.kind", toml::Value::String(kind.into()));
    let (a_lo, a_hi) = range("sea.amplitude_m");
    set(&mut table, "sea.amplitude_m", d.uniform(a_lo, a_hi).into());
    set(
        &mut table,
        "sea.frequency_rad_s",
        d.uniform(0.5, range("sea.frequency_rad_s").1).into(),
    );
    let (t_lo, t_hi) = range("sea.peak_period_s");
    let tp = d.uniform(t_lo, t_hi.min(8.0));
    // Below the steepness limit 2π H_s / (g T_p²) ≤ 1/7, and within the range.
    let hs_max = (9.81 * tp * tp / (7.0 * 2.0 * std::f64::consts::PI))
        .min(range("sea.significant_height_m").1);
    set(&mut table, "sea.peak_period_s", tp.into());
    set(
        &mut table,
        "sea.significant_height_m",
        d.uniform(0.0, 0.9 * hs_max).into(),
    );
    set(
        &mut table,
        "sea.direction_deg",
        d.uniform(-360.0, 360.0).into(),
    );
    set(
        &mut table,
        "sea.seed",
        toml::Value::Integer(d.below(1 << 20) as i64),
    );
    set(
        &mut table,
        "sea.components",
        toml::Value::Integer(1 + d.below(48) as i64),
    );
    if d.below(2) == 0 {
        set(&mut table, "sea.spreading_s", d.uniform(1.0, 50.0).into());
    }
    if d.below(2) == 0 {
        set(
            &mut table,
            "current.speed_m_s",
            d.uniform(0.0, range("current.speed_m_s").1).into(),
        );
        set(
            &mut table,
            "current.direction_deg",
            d.uniform(-360.0, 360.0).into(),
        );
    }
    // A few vehicle fields.
    let vehicle: Vec<(String, waveglider_sim::params::Range)> = Config::ranges()
        .into_iter()
        .filter(|(n, _)| {
            !n.starts_with("sea.") && !n.starts_with("current.") && !n.starts_with("integrator.")
        })
        .collect();
    let flat = base.to_table();
    for _ in 0..1 + d.below(6) {
        let (name, r) = &vehicle[d.below(vehicle.len())];
        let (path, index) = match name.find('[') {
            Some(i) => (
                &name[..i],
                name[i + 1..name.len() - 1].parse::<usize>().ok(),
            ),
            None => (name.as_str(), None),
        };
        let (section, key) = path.split_once('.').unwrap();
        let Some(current) = flat[section].as_table().unwrap().get(key) else {
            continue; // an optional field absent in the preset
        };
        let current = match index {
            Some(i) => current.as_array().unwrap()[i].clone(),
            None => current.clone(),
        };
        let value = current
            .as_float()
            .or(current.as_integer().map(|i| i as f64))
            .unwrap();
        let drawn = if value == 0.0 {
            d.uniform(-0.1, 0.1)
        } else {
            value * 2f64.powf(d.uniform(-2.0, 2.0))
        };
        let clamped = drawn.clamp(r.low, r.high);
        let v = if r.integer {
            toml::Value::Integer(clamped.round() as i64)
        } else {
            if r.low_open && clamped <= r.low {
                continue;
            }
            toml::Value::Float(clamped)
        };
        set(&mut table, name, v);
    }
    Config::from_preset_with_overrides(Preset::Default, &table).ok()
}

/// A random command for a simulator.
fn random_command(d: &mut Draw, sim: &Simulator) -> Command {
    let p = &sim.model().physics;
    Command {
        limits: [
            d.uniform(0.0, p.joint.limit_max),
            d.uniform(0.0, p.joint.limit_max),
        ],
        thrust: d.uniform(0.0, p.propeller.max_thrust),
        rudder: d.uniform(-1.0, 1.0) * p.rudder.max_deflection,
    }
}

#[test]
fn rk4_split_keeps_the_envelope_wherever_rk4_at_1_ms_does() {
    const COMPARED: usize = 2000;
    const SECONDS: f64 = 2.0;
    let mut d = Draw(0x5eed);
    let (mut drawn, mut compared, mut rk4_failed) = (0, 0, 0);
    let mut at_ten_ms = 0;
    while compared < COMPARED {
        drawn += 1;
        assert!(
            drawn < 20 * COMPARED,
            "too few valid draws: {compared} of {drawn}"
        );
        let Some(config) = random_config(&mut d) else {
            continue;
        };
        let Ok(mut rk4) = Simulator::new(config.clone(), DEFAULT_DT) else {
            continue;
        };
        let command = random_command(&mut d, &rk4);
        rk4.set_command(command).unwrap();
        let steps = (SECONDS / DEFAULT_DT).round() as usize;
        if rk4.step(steps).is_err() {
            rk4_failed += 1;
            continue;
        }
        let config = split(config);
        let dt = Simulator::largest_dt(&config).unwrap().min(0.01);
        // Its own bound accepts it (the largest dt, 1e-12 below for the rounding).
        let dt = dt * (1.0 - 1e-12);
        let mut fast = Simulator::new(config.clone(), dt)
            .unwrap_or_else(|e| panic!("{config:?}\ndt {dt}: {e}"));
        fast.set_command(command).unwrap();
        let steps = (SECONDS / dt).ceil() as usize;
        if let Err(e) = fast.step(steps) {
            panic!(
                "rk4-split at dt = {dt} left the envelope ({e}) where RK4 at 1 ms did not:\n{config:?}\n{command:?}"
            );
        }
        assert!(fast.state().is_physical());
        if dt > 0.0099 {
            at_ten_ms += 1;
        }
        compared += 1;
    }
    // Most draws are compared, most of them at 10 ms.
    assert!(drawn < 2 * COMPARED, "{compared} of {drawn}");
    assert!(at_ten_ms > COMPARED / 2, "{at_ten_ms} at 10 ms");
    println!(
        "{compared} compared of {drawn} drawn ({rk4_failed} left the envelope with RK4), {at_ten_ms} at 10 ms"
    );
}
