//! The tethered glider's envs (docs/model.md §9): its simulator
//! ([`waveglider_sim::vehicle::tethered::TetheredSimulator`]) behind the env's vehicle seam
//! ([`Body`]), its parameters as an env holds them ([`TetheredVehicle`]) and its ids
//! ([`TETHERED_IDS`]): the irregular-sea tasks' files, reused.
//!
//! The surface body the observation and the rewards read is the float; the two stop
//! groups are the fore and the aft halves of the sub's wing pairs (their angles and rates
//! the groups' means); thrust and rudder are the sub's.

use nalgebra::{UnitQuaternion, Vector3};
use waveglider_sim::model::Perturbation;
use waveglider_sim::params::{CurrentParams, SeaParams};
use waveglider_sim::sea::Sea;
use waveglider_sim::simd::kernel::{self, LANES, PackResults};
use waveglider_sim::vehicle::tethered::physics::{
    FLOAT_ATTITUDE, FLOAT_RATE, FLOAT_VELOCITY, SUB_RATE, THRUST, WING_ANGLES, WING_RATES,
};
use waveglider_sim::vehicle::tethered::{
    Carried, TetheredParams, TetheredSimulator, WaterSampling,
};
use waveglider_sim::{Command, ConfigError, SimError};

use crate::body::{Actuation, Body, ConfigOf, Reading, as_physics_dt};
use crate::config::{EnvConfig, RudderMode, VehicleConfig};
use crate::tasks::{EnvId, Registered, station, transit, waypoint};

/// The tethered glider's parameters as an env holds them: its table and where it reads
/// the water.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TetheredVehicle {
    /// The parameter table.
    pub params: TetheredParams,
    /// Where the derivative reads the water; the ids read it [`WaterSampling::Local`]
    /// (within 0.9 % of the sampled reading's mean speed at H_s 1 m, at a seventh of its
    /// cost per physics step; docs/model.md §9).
    pub water: WaterSampling,
}

/// The ids' default: the SV3-like preset (it has the thruster the actions command).
impl Default for TetheredVehicle {
    fn default() -> Self {
        TetheredVehicle {
            params: TetheredParams::sv3(),
            water: WaterSampling::Local,
        }
    }
}

impl TetheredVehicle {
    /// Sets `key` (a table key, or `water`: `"points"` or `"local"`) from a TOML value,
    /// checked; the error names the key.
    pub fn set(&mut self, key: &str, value: &toml::Value) -> Result<(), ConfigError> {
        if key == "water" {
            let name = value.as_str().unwrap_or_default();
            self.water = WaterSampling::from_name(name).ok_or_else(|| ConfigError::Parse {
                message: format!(
                    "field `water`: expected one of {:?}, got {value}",
                    WaterSampling::NAMES
                ),
            })?;
            return Ok(());
        }
        let number = value
            .as_float()
            .or_else(|| value.as_integer().map(|i| i as f64))
            .ok_or_else(|| ConfigError::InvalidType {
                field: key.to_string(),
                expected: "a number".to_string(),
                got: value.to_string(),
            })?;
        self.params.set(key, number)
    }

    /// A preset (`preset`, default `sv3`) with `table`'s overrides (the table's keys,
    /// dotted or as nested tables, and `water`), checked.
    pub fn from_overrides(table: &toml::Table) -> Result<Self, ConfigError> {
        let preset = match table.get("preset") {
            None => "sv3",
            Some(v) => v.as_str().ok_or_else(|| ConfigError::InvalidType {
                field: "preset".to_string(),
                expected: "a string".to_string(),
                got: v.to_string(),
            })?,
        };
        let mut vehicle = Self::preset(preset)?;
        fn set_all(
            v: &mut TetheredVehicle,
            prefix: &str,
            t: &toml::Table,
        ) -> Result<(), ConfigError> {
            for (key, value) in t {
                let key = format!("{prefix}{key}");
                match value {
                    toml::Value::Table(inner) => set_all(v, &format!("{key}."), inner)?,
                    _ if key == "preset" => {}
                    _ => v.set(&key, value)?,
                }
            }
            Ok(())
        }
        set_all(&mut vehicle, "", table)?;
        VehicleConfig::validate(&vehicle)?;
        Ok(vehicle)
    }
}

impl VehicleConfig for TetheredVehicle {
    fn preset(name: &str) -> Result<Self, ConfigError> {
        Ok(TetheredVehicle {
            params: TetheredParams::preset(name)?,
            ..TetheredVehicle::default()
        })
    }
    fn validate(&self) -> Result<(), ConfigError> {
        self.params.validate()
    }
    fn stop_max_deg(&self) -> f64 {
        self.params.wing_limit_max.to_degrees()
    }
    fn max_thrust_n(&self) -> f64 {
        self.params.thrust_max
    }
    fn max_rudder_deg(&self) -> f64 {
        self.params.rudder_max.to_degrees()
    }
    fn has_rudder(&self) -> bool {
        self.params.rudder_area > 0.0
    }
    fn stop_descriptions(&self) -> [&'static str; 2] {
        [
            "fore wing pairs' stop angle command",
            "aft wing pairs' stop angle command",
        ]
    }
    fn water(&self) -> SeaParams {
        SeaParams {
            density_kg_m3: self.params.water_density,
            gravity_m_s2: self.params.gravity,
            ..SeaParams::default()
        }
    }
}

/// The mean of the stop group `group`'s entries of `y` from `at`.
fn group_mean(sim: &TetheredSimulator, at: usize, group: usize) -> f64 {
    let ph = sim.physics();
    let y = sim.coordinates();
    let (mut sum, mut n) = (0.0, 0.0);
    for i in (0..ph.pairs).filter(|&i| ph.group(i) == group) {
        sum += y[at + i];
        n += 1.0;
    }
    if n > 0.0 { sum / n } else { 0.0 }
}

fn float_rotation(sim: &TetheredSimulator) -> UnitQuaternion<f64> {
    let y = sim.coordinates();
    let q = nalgebra::Quaternion::new(
        y[FLOAT_ATTITUDE],
        y[FLOAT_ATTITUDE + 1],
        y[FLOAT_ATTITUDE + 2],
        y[FLOAT_ATTITUDE + 3],
    );
    UnitQuaternion::new_unchecked(q)
}

fn rpy(sim: &TetheredSimulator) -> [f64; 3] {
    let (r, p, y) = float_rotation(sim).euler_angles();
    [r, p, y]
}

/// The tethered glider: the float is the surface body.
impl Body for TetheredSimulator {
    type State = Carried;
    type Config = TetheredVehicle;
    const LANE_KERNEL: bool = true;

    fn build(config: &ConfigOf<Self>) -> Result<Self, ConfigError> {
        let v = &config.vehicle;
        let mut sim = TetheredSimulator::new(
            v.params,
            v.water(),
            CurrentParams::default(),
            config.physics_dt,
        )
        .map_err(as_physics_dt)?;
        sim.set_water(v.water)?;
        Ok(sim)
    }
    fn reading(&self) -> Reading {
        let y = self.coordinates();
        let s = self.state();
        Reading {
            time: s.time,
            position: self.float_position(),
            rpy: rpy(self),
            twist: [
                y[FLOAT_VELOCITY],
                y[FLOAT_VELOCITY + 1],
                y[FLOAT_VELOCITY + 2],
                y[FLOAT_RATE],
                y[FLOAT_RATE + 1],
                y[FLOAT_RATE + 2],
            ],
            velocity: self.float_velocity(),
            joints: [
                group_mean(self, WING_ANGLES, 0),
                group_mean(self, WING_ANGLES, 1),
            ],
            joint_rates: [
                group_mean(self, WING_RATES, 0),
                group_mean(self, WING_RATES, 1),
            ],
            limits: s.limits,
            thrust: y[THRUST],
            rudder: s.rudder,
        }
    }
    fn time(&self) -> f64 {
        TetheredSimulator::time(self)
    }
    fn position(&self) -> Vector3<f64> {
        self.float_position()
    }
    fn rpy(&self) -> [f64; 3] {
        rpy(self)
    }
    /// The sub's: it carries the rudder (the float follows it on the umbilical, too
    /// loosely for a heading hold on the float's own heading to stay stable).
    fn steering(&self) -> [f64; 2] {
        [self.sub_heading(), self.coordinates()[SUB_RATE + 2]]
    }
    fn propeller_energy(&self) -> f64 {
        self.thruster_energy()
    }
    /// The model has no rudder actuator's energy: 0.
    fn rudder_energy(&self) -> f64 {
        0.0
    }
    fn sea(&self) -> &Sea {
        TetheredSimulator::sea(self)
    }
    fn dt(&self) -> f64 {
        TetheredSimulator::dt(self)
    }
    fn actuation(&self) -> Actuation {
        let p = &self.physics().params;
        Actuation {
            stop_max: p.wing_limit_max,
            stop_rest: p.wing_limit,
            thrust_max: p.thrust_max,
            rudder_max: p.rudder_max,
        }
    }
    fn max_propeller_power(&self) -> f64 {
        self.max_thruster_power()
    }
    fn max_speed(&self) -> f64 {
        waveglider_sim::vehicle::tethered::envelope::MAX_SPEED_M_S
    }
    /// An accepted step moves the float at most its envelope's speed × dt.
    fn step_factor(&self) -> f64 {
        1.0
    }
    fn set_sea(&mut self, sea: SeaParams, current: CurrentParams) -> Result<(), ConfigError> {
        TetheredSimulator::set_sea(self, sea, current)
    }
    /// The model takes no factors yet: only [`Perturbation::NONE`] (the error names
    /// `randomize`).
    fn perturb(&mut self, p: &Perturbation) -> Result<(), ConfigError> {
        if *p == Perturbation::NONE {
            Ok(())
        } else {
            Err(ConfigError::Parse {
                message: "field `randomize`: the tethered glider's model takes no \
                          randomised factors; expected none"
                    .into(),
            })
        }
    }
    fn start(
        &mut self,
        xy: [f64; 2],
        dz: f64,
        rpy: [f64; 3],
        joints: [f64; 2],
    ) -> Result<(), SimError> {
        TetheredSimulator::start(self, xy, dz, rpy, joints)
    }
    fn command(&self) -> Command {
        TetheredSimulator::command(self)
    }
    fn set_command(&mut self, command: Command) -> Result<(), SimError> {
        TetheredSimulator::set_command(self, command)
    }
    fn step(&mut self, n: usize) -> Result<(), SimError> {
        TetheredSimulator::step(self, n)
    }
    fn state(&self) -> Carried {
        TetheredSimulator::state(self)
    }
    fn check_state(&self, state: &Carried) -> Result<(), SimError> {
        TetheredSimulator::check_state(self, state)
    }
    fn set_state(&mut self, state: Carried) -> Result<(), SimError> {
        TetheredSimulator::set_state(self, state)
    }
    fn step_pack(bodies: &mut [Option<&mut Self>; LANES], n: usize) -> PackResults {
        kernel::step_tethered_pack(bodies, n)
    }
    /// Gliders reading the water `"local"` (the ids' default) pack; `"points"` does not.
    fn packs(&self) -> bool {
        self.water() == WaterSampling::Local
    }
}

/// The seas of the tethered ids: H_s 0.5–2 m, the band its published speeds are for
/// (docs/model.md §9), at T_p 6–10 s, the open ocean's (at most as steep as 2 m at 6 s,
/// 0.036; steeper seas roll its float past the capsize angle in some episodes).
fn open_sea(c: ConfigOf<TetheredSimulator>) -> ConfigOf<TetheredSimulator> {
    EnvConfig {
        significant_height_range_m: [0.5, 2.0],
        peak_period_range_s: [6.0, 10.0],
        ..c
    }
}

/// The goal tasks on the autopilot: the agent commands the heading it holds relative to the
/// goal's bearing. The float's observation does not hold the sub's heading, and a rudder
/// steered from it does badly: on 16 held-out waypoint episodes a fixed 30° stop with the
/// autopilot aimed at the goal returned 81.4 where the tuned line-of-sight rudder law
/// returned 6.9 (and at station −145.8 against −201.5).
fn goal_defaults(c: ConfigOf<TetheredSimulator>) -> ConfigOf<TetheredSimulator> {
    EnvConfig {
        rudder: RudderMode::Autopilot,
        ..open_sea(c)
    }
}

/// Two minutes an episode on the transit.
fn transit_defaults(c: ConfigOf<TetheredSimulator>) -> ConfigOf<TetheredSimulator> {
    EnvConfig {
        max_episode_steps: 480,
        ..open_sea(c)
    }
}

const fn id(
    id: &'static str,
    task: &'static dyn crate::tasks::Task<TetheredSimulator>,
    tune: fn(ConfigOf<TetheredSimulator>) -> ConfigOf<TetheredSimulator>,
) -> EnvId<TetheredSimulator> {
    EnvId {
        id,
        task,
        propeller: true,
        vehicle: Some("sv3"),
        physics_dt: waveglider_sim::vehicle::tethered::DEFAULT_TETHERED_DT,
        tune: Some(tune),
    }
}

/// The tethered glider's ids: transit, waypoints and station keeping with the fast ids'
/// reward and metric, on the SV3-like preset at its 10 ms physics step, every one on the
/// autopilot (on the goal tasks the agent's last action is the heading offset).
pub const TETHERED_IDS: [EnvId<TetheredSimulator>; 3] = [
    id("WaveGliderTethered-v0", &transit::V2, transit_defaults),
    id(
        "WaveGliderTetheredWaypoint-v0",
        &waypoint::V1,
        goal_defaults,
    ),
    id("WaveGliderTetheredStation-v0", &station::V1, goal_defaults),
];

/// The tethered glider's ids: [`TETHERED_IDS`].
impl Registered for TetheredSimulator {
    fn ids() -> &'static [EnvId<Self>] {
        &TETHERED_IDS
    }
}

#[cfg(test)]
mod tests {
    use std::sync::Arc;

    use super::*;
    use crate::batch::{AutoresetMode, Batch, Kernel};
    use crate::env::{Env, ResetOptions};

    fn env(id: &'static str) -> Env<TetheredSimulator> {
        let e = TETHERED_IDS.iter().find(|e| e.id == id).unwrap();
        Env::build(Arc::new(e.defaults())).unwrap()
    }

    /// (return, progress, steps, termination) of one episode at a constant action.
    fn episode(
        env: &mut Env<TetheredSimulator>,
        seed: u64,
        action: &[f32],
    ) -> (f64, f64, u32, String, Vec<f32>) {
        let mut obs = vec![0.0f32; env.obs_dim()];
        env.reset(Some(seed), &ResetOptions::default(), &mut obs)
            .unwrap();
        let (mut ret, mut prog) = (0.0, 0.0);
        let mut all = obs.clone();
        loop {
            let info = env.step(action, &mut obs).unwrap();
            ret += info.reward;
            prog += info.progress_m;
            all.extend_from_slice(&obs);
            if info.terminated || info.truncated {
                return (
                    ret,
                    prog,
                    info.elapsed_steps,
                    info.termination.as_str().to_string(),
                    all,
                );
            }
        }
    }

    #[test]
    fn its_ids_have_their_own_seas_and_the_tasks_actions() {
        for (e, dim) in TETHERED_IDS.iter().zip([3, 4, 4]) {
            let c = e.defaults();
            e.validate(&c).unwrap();
            assert_eq!(c.significant_height_range_m, [0.5, 2.0], "{}", e.id);
            assert_eq!(c.peak_period_range_s, [6.0, 10.0], "{}", e.id);
            assert_eq!(c.substeps(), 25);
            assert_eq!(e.action_dim(&c), dim, "{}", e.id);
            let env = Env::<TetheredSimulator>::build(Arc::new(c)).unwrap();
            let a = env.actions();
            assert!((a[0].high - 0.7f64.to_degrees()).abs() < 1e-12);
            assert_eq!(a[2].high, 20.0);
            assert!(a[0].description.contains("fore"));
            // Its table holds only its keys, and no other vehicle's id is its.
            assert_eq!(e.table(&e.defaults()).len(), e.keys().len());
            assert!(crate::tasks::env_id(e.id).is_none());
        }
        let mut c = TETHERED_IDS[0].defaults();
        c.randomize.insert("foil_lift".into(), [0.9, 1.1]);
        let err = Env::<TetheredSimulator>::build(Arc::new(c))
            .unwrap_err()
            .to_string();
        assert!(err.contains("randomize"), "{err}");
    }

    #[test]
    fn the_transit_makes_way_upwave_on_the_autopilot_without_capsizing() {
        // Sixteen drawn episodes at the stops' middle, no thrust: the autopilot steering
        // the sub holds the course against the waves; the speed made good (currents up to
        // 0.2 m/s either way included) is what the glider makes at H_s 0.5–2 m.
        let mut e = env("WaveGliderTethered-v0");
        let mut speeds = vec![];
        for seed in 0..16 {
            let (_, progress, steps, termination, obs) = episode(&mut e, seed, &[0.0, 0.0, -1.0]);
            assert_eq!((steps, termination.as_str()), (480, ""), "seed {seed}");
            assert!(obs.iter().all(|v| v.is_finite()));
            speeds.push(progress / 120.0);
        }
        let mean = speeds.iter().sum::<f64>() / 16.0;
        assert!((0.08..0.5).contains(&mean), "{speeds:?}");
        assert!(speeds.iter().all(|&s| s > -0.1), "{speeds:?}");
    }

    #[test]
    fn a_saved_env_continues_bitwise_and_a_batch_is_bitwise_across_threads_and_kernels() {
        let mut a = env("WaveGliderTetheredWaypoint-v0");
        assert_eq!(a.config().rudder, RudderMode::Autopilot);
        assert_eq!(a.actions()[3].name, "heading_offset");
        let mut obs = vec![0.0f32; a.obs_dim()];
        a.reset(Some(7), &ResetOptions::default(), &mut obs)
            .unwrap();
        let act = [0.2f32, -0.3, 0.1, 0.4];
        for _ in 0..20 {
            a.step(&act, &mut obs).unwrap();
        }
        let saved = a.state();
        let mut b = a.clone();
        let run = |env: &mut Env<TetheredSimulator>| {
            let mut out = vec![0.0f32; env.obs_dim()];
            let mut all = vec![];
            for _ in 0..40 {
                let info = env.step(&act, &mut out).unwrap();
                all.extend_from_slice(&out);
                all.push(info.reward as f32);
            }
            all
        };
        let first = run(&mut a);
        b.reset(Some(99), &ResetOptions::default(), &mut obs)
            .unwrap();
        b.set_state(&saved).unwrap();
        assert_eq!(run(&mut b), first);

        let c = TETHERED_IDS[2].defaults();
        let batch = |threads: usize, kernel: Kernel| {
            let mut b =
                Batch::<TetheredSimulator>::build(c.clone(), 6, threads, AutoresetMode::NextStep)
                    .unwrap();
            b.set_kernel(kernel);
            b.reset(Some(3), &ResetOptions::default(), None).unwrap();
            let actions: Vec<f32> = (0..6 * 4).map(|i| ((i % 7) as f32 - 3.0) / 3.0).collect();
            for _ in 0..30 {
                b.step(&actions).unwrap();
            }
            b.observations().to_vec()
        };
        let one = batch(1, Kernel::Scalar);
        assert_eq!(batch(2, Kernel::Scalar), one);
        assert_eq!(batch(2, Kernel::Auto), one);
    }
}
