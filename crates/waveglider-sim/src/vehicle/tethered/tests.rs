use super::*;
use crate::params::SeaKind;
use nalgebra::Vector3;

fn calm() -> SeaParams {
    SeaParams {
        amplitude_m: 0.0,
        frequency_rad_s: 0.0,
        ..SeaParams::default()
    }
}

fn jonswap(hs: f64, tp: f64) -> SeaParams {
    SeaParams {
        kind: SeaKind::Jonswap,
        significant_height_m: hs,
        peak_period_s: tp,
        ..SeaParams::default()
    }
}

#[test]
fn at_rest_in_calm_water_it_stays_at_rest() {
    let mut sim = TetheredSimulator::new(
        TetheredParams::sv2(),
        calm(),
        CurrentParams::default(),
        0.01,
    )
    .unwrap();
    let (f0, s0) = (sim.float_position(), sim.sub_position());
    sim.step(2000).unwrap();
    assert!(
        (sim.float_position() - f0).norm() < 1e-6,
        "{}",
        sim.float_position() - f0
    );
    assert!(
        (sim.sub_position() - s0).norm() < 1e-6,
        "{}",
        sim.sub_position() - s0
    );
    let hanging =
        sim.physics().params.sub_net_weight + 0.5 * sim.physics().params.tether_wet_weight();
    assert!(
        (sim.tension() - hanging).abs() < 1e-3 * hanging,
        "{}",
        sim.tension()
    );
}

/// The largest energy error over 10 s of a perturbed glider with every damping off in calm
/// water, at the physics step `dt` (s), and the energy.
fn energy_error(dt: f64, tether_stiffness: f64) -> (f64, f64) {
    let mut p = TetheredParams::sv2().without_damping();
    p.tether_stiffness = tether_stiffness;
    let mut sim = TetheredSimulator::new(p, calm(), CurrentParams::default(), dt).unwrap();
    let mut y = *sim.coordinates();
    // Small enough that every column stays wet and the umbilical taut (no kink in the
    // forces, so RK4 keeps its order).
    y[FLOAT_POSITION + 2] += 0.01; // pushed down
    y[FLOAT_VELOCITY] = 0.3;
    y[FLOAT_RATE] = 0.05;
    y[SUB_VELOCITY] = 0.2;
    y[SUB_VELOCITY + 1] = -0.1;
    y[SUB_RATE + 1] = 0.3;
    y[WING_RATES] = 1.0;
    y[WING_ANGLES + 3] = 0.1;
    sim.set_coordinates(y).unwrap();
    let e0 = sim.calm_energy();
    let mut worst: f64 = 0.0;
    let per = (0.2 / dt).round() as usize;
    for _ in 0..50 {
        sim.step(per).unwrap();
        worst = worst.max((sim.calm_energy() - e0).abs());
        assert!(sim.tension() >= 0.0);
        let most = sim.wing_angles().iter().fold(0.0f64, |m, a| m.max(a.abs()));
        assert!(
            most < sim.physics().params.wing_limit,
            "the stops stay apart: {most}"
        );
    }
    (worst, e0)
}

#[test]
fn with_damping_off_calm_water_conserves_energy_to_the_integrators_order() {
    // The energy is conserved by the equations; RK4 loses it at O(dt⁴), so halving the step
    // divides the error by about 16 (a non-conservative term would leave an error that does
    // not shrink). With a soft umbilical (its static stretch 2 cm) it stays taut and every
    // force is smooth.
    let (coarse, e0) = energy_error(0.004, 1e4);
    let (fine, _) = energy_error(0.002, 1e4);
    assert!(fine < 1e-6 * e0.abs(), "energy moved {fine} J of {e0}");
    let ratio = coarse / fine;
    assert!(ratio > 12.0, "error ratio {ratio} ({coarse} J / {fine} J)");
}

#[test]
fn with_the_stiff_umbilical_going_slack_the_energy_still_converges() {
    // The default umbilical is stiff (its static stretch a tenth of a millimetre), so the
    // sub's motion takes it slack and taut again: its tension is continuous but not smooth
    // there, and RK4's error shrinks more slowly (measured: 4.2× for half the step; 32× with the soft umbilical), yet
    // shrinks.
    let k = TetheredParams::sv2().tether_stiffness;
    let (coarse, e0) = energy_error(0.004, k);
    let (fine, _) = energy_error(0.002, k);
    assert!(fine < 1e-4 * e0.abs(), "energy moved {fine} J of {e0}");
    let ratio = coarse / fine;
    assert!(ratio > 3.0, "error ratio {ratio} ({coarse} J / {fine} J)");
}

#[test]
fn the_plate_lifts_normal_to_the_flow_and_drags_along_it_with_the_low_aspect_ratio_slope() {
    let p = TetheredParams::sv2();
    let q = 0.5 * p.water_density * 0.2;
    // Head-on flow from slightly below (α small and positive): lift up (−z is up? no: the
    // foil axes' +z), its slope C_Lα.
    let alpha: f64 = 0.02;
    let flow = Vector3::new(-alpha.cos(), 0.0, alpha.sin());
    let f = physics::plate_force(&p, &flow, 0.2);
    let along = f.dot(&flow);
    let normal = f - flow * along;
    let cl = normal.norm() / q;
    let cd = along / q;
    assert!(
        (cl / alpha - p.wing_lift_slope).abs() < 0.01 * p.wing_lift_slope,
        "{cl}"
    );
    assert!(normal.z > 0.0);
    assert!((cd - (p.wing_drag_zero + p.wing_drag_normal * alpha.sin().powi(2))).abs() < 1e-12);
    // Broadside: no lift, the plate's normal drag.
    let f = physics::plate_force(&p, &Vector3::new(0.0, 0.0, 1.0), 0.2);
    assert!(f.x.abs() < 1e-12 && (f.z / q - (p.wing_drag_zero + p.wing_drag_normal)).abs() < 1e-12);
}

#[test]
fn a_step_too_long_for_the_stiffest_mode_is_refused_naming_it() {
    let mut p = TetheredParams::sv2();
    p.wing_inertia = 0.02; // the wing on its stop at 316 rad/s
    let err = TetheredSimulator::new(p, calm(), CurrentParams::default(), 0.01).unwrap_err();
    assert!(
        err.to_string().contains("dt") && err.to_string().contains("316"),
        "{err}"
    );
    let ok = TetheredSimulator::largest_dt(&Physics::new(&p));
    assert!(TetheredSimulator::new(p, calm(), CurrentParams::default(), ok).is_ok());
    assert!(
        TetheredSimulator::largest_dt(&Physics::new(&TetheredParams::sv2())) >= DEFAULT_TETHERED_DT
    );
}

#[test]
fn in_a_two_metre_sea_the_umbilical_never_pushes_and_the_glider_makes_way() {
    let mut sim = TetheredSimulator::new(
        TetheredParams::sv2(),
        jonswap(2.0, 7.0),
        CurrentParams::default(),
        0.01,
    )
    .unwrap();
    let (mut slack, mut most) = (0, 0.0f64);
    let mut start = sim.float_position();
    for k in 0..6000 {
        sim.step(1).unwrap();
        let t = sim.tension();
        assert!(t >= 0.0, "tension {t} at {} s", sim.time());
        slack += usize::from(t == 0.0);
        most = most.max(t);
        if k == 2999 {
            start = sim.float_position();
        }
    }
    // Jerked taut and going slack: the wave glider's stroke.
    assert!(
        slack > 100 && most > 5.0 * sim.physics().params.sub_net_weight,
        "{slack} {most}"
    );
    let speed = (sim.float_position() - start).xy().norm() / 30.0;
    assert!((0.15..0.8).contains(&speed), "{speed} m/s");
}

/// The float's mean horizontal speed (m/s) over 240 s after 60 s in JONSWAP seas of H_s 1 m
/// and T_p 5 s (the study's shortest waves) with the sea seeds 0–3, reading the water as
/// `water` says.
fn mean_speed(water: WaterSampling) -> f64 {
    let runs = (0..4).map(|seed| {
        let sea = SeaParams {
            seed,
            ..jonswap(1.0, 5.0)
        };
        let mut sim =
            TetheredSimulator::new(TetheredParams::sv2(), sea, CurrentParams::default(), 0.01)
                .unwrap();
        sim.set_water(water).unwrap();
        sim.step(6000).unwrap();
        let start = sim.float_position();
        sim.step(24000).unwrap();
        (sim.float_position() - start).xy().norm() / 240.0
    });
    runs.sum::<f64>() / 4.0
}

#[test]
fn reading_the_water_once_near_each_body_keeps_the_mean_speed() {
    // The sub's wing pairs and rudder lie within 1 m of its centre and the float's columns
    // within 1.1 m of its. One run's speed moves by a few per cent with either reading, as it
    // does when the step is halved (the stroke is sensitive to small changes); the mean
    // over seeds stays: measured −0.9 % (with the columns' heights to first order only, a
    // reading summed every stage was 7.9 % low; docs/model.md §9, "Reading the water").
    let points = mean_speed(WaterSampling::Points);
    let local = mean_speed(WaterSampling::Local);
    assert!(
        (local - points).abs() < 0.025 * points,
        "{local} against {points} m/s"
    );
    // In calm water both read the same (flat, still) water: the same bits.
    let mut a = TetheredSimulator::new(
        TetheredParams::sv2(),
        calm(),
        CurrentParams::default(),
        0.01,
    )
    .unwrap();
    let mut b = a.clone();
    b.set_water(WaterSampling::Local).unwrap();
    let mut y = *a.coordinates();
    y[FLOAT_POSITION + 2] += 0.02;
    y[SUB_VELOCITY] = 0.2;
    a.set_coordinates(y).unwrap();
    b.set_coordinates(y).unwrap();
    a.step(500).unwrap();
    b.step(500).unwrap();
    assert_eq!(a.coordinates(), b.coordinates());
}

#[test]
fn the_local_water_refuses_a_stretched_sea_naming_the_field() {
    let mut sea = jonswap(1.0, 7.0);
    sea.stretching = crate::params::Stretching::Wheeler;
    let mut sim =
        TetheredSimulator::new(TetheredParams::sv2(), sea, CurrentParams::default(), 0.01).unwrap();
    let err = sim.set_water(WaterSampling::Local).unwrap_err().to_string();
    assert!(err.contains("water") && err.contains("wheeler"), "{err}");
    assert_eq!(sim.water(), WaterSampling::Points);
    assert_eq!(
        WaterSampling::from_name("local"),
        Some(WaterSampling::Local)
    );
    assert!(
        WaterSampling::NAMES
            .iter()
            .all(|n| WaterSampling::from_name(n).unwrap().name() == *n)
    );
}

#[test]
fn an_impossible_state_is_refused_naming_the_tethered_envelope() {
    let mut sim = TetheredSimulator::new(
        TetheredParams::sv2(),
        calm(),
        CurrentParams::default(),
        0.01,
    )
    .unwrap();
    let mut y = *sim.coordinates();
    y[SUB_POSITION + 2] += 2.0; // the umbilical stretched 2 m
    let err = sim.set_coordinates(y).unwrap_err().to_string();
    assert!(
        err.contains("umbilical") && err.contains("sub") && !err.contains("hull"),
        "{err}"
    );
}

/// The SV3-like glider at rest in `sea`, at the default 10 ms step.
fn sv3(sea: SeaParams) -> TetheredSimulator {
    TetheredSimulator::new(TetheredParams::sv3(), sea, CurrentParams::default(), 0.01).unwrap()
}

#[test]
fn a_positive_rudder_turns_the_sub_and_the_float_to_starboard() {
    // The SV3-like glider under thrust in calm water: with +δ the sub's heading rises, with
    // −δ it falls, by the same amount (the vehicle is symmetric).
    let turned = |rudder: f64| {
        let mut sim = sv3(calm());
        sim.set_command(Command {
            limits: [0.35; 2],
            thrust: 20.0,
            rudder,
        })
        .unwrap();
        sim.step(1000).unwrap();
        sim.sub_heading()
    };
    let (right, left, straight) = (turned(0.3), turned(-0.3), turned(0.0));
    assert!(straight.abs() < 1e-9, "{straight}");
    assert!(right > 0.2, "+δ turned it to {right} rad");
    assert!((right + left).abs() < 1e-6 * right.abs(), "{right} {left}");
}

#[test]
fn a_start_is_at_rest_at_its_pose_and_a_saved_state_continues_bitwise() {
    let mut sim = sv3(jonswap(1.0, 6.0));
    sim.start([3.0, -2.0], 0.02, [0.0, 0.0, 2.0], [0.1, -0.1])
        .unwrap();
    let rest = TetheredSimulator::rest(sim.physics());
    assert_eq!(sim.time(), 0.0);
    assert!((sim.heading() - 2.0).abs() < 1e-12);
    let f = sim.float_position();
    assert!(
        (f - nalgebra::Vector3::new(3.0, -2.0, rest[2] + 0.02)).norm() < 1e-12,
        "{f}"
    );
    // The umbilical as taut as at rest: the same tension as the origin's rest.
    let mut at_rest = sv3(calm());
    at_rest
        .start([3.0, -2.0], 0.0, [0.0, 0.0, 2.0], [0.0, 0.0])
        .unwrap();
    let origin = sv3(calm());
    assert!((at_rest.tension() - origin.tension()).abs() < 1e-6 * origin.tension());
    assert!(sim.wing_angles()[..3].iter().all(|&w| w == 0.1));
    assert!(sim.wing_angles()[3..].iter().all(|&w| w == -0.1));
    sim.step(200).unwrap();
    let saved = sim.state();
    let command = sim.command();
    sim.step(300).unwrap();
    let after = *sim.coordinates();
    let mut other = sim.clone();
    other.start([0.0, 0.0], 0.0, [0.0; 3], [0.0; 2]).unwrap();
    other.set_state(saved).unwrap();
    other.set_command(command).unwrap();
    other.step(300).unwrap();
    assert_eq!(*other.coordinates(), after);
    // A state it cannot be in is refused, naming the entry.
    let mut bad = saved;
    bad.limits[1] = 2.0;
    let e = other.set_state(bad).unwrap_err().to_string();
    assert!(e.contains("limits[1]"), "{e}");
    let mut bad = saved;
    bad.y[crate::vehicle::tethered::physics::FLOAT_ATTITUDE] = 3.0;
    let e = other.set_state(bad).unwrap_err().to_string();
    assert!(e.contains("float_attitude"), "{e}");
}

#[test]
fn a_sea_in_other_water_is_refused_naming_the_field() {
    let mut sim = sv3(calm());
    let other = SeaParams {
        gravity_m_s2: 9.78,
        ..jonswap(1.0, 6.0)
    };
    let e = sim
        .set_sea(other, CurrentParams::default())
        .unwrap_err()
        .to_string();
    assert!(e.contains("sea.gravity_m_s2"), "{e}");
    sim.set_sea(jonswap(1.0, 6.0), CurrentParams::default())
        .unwrap();
    assert_eq!(sim.sea().params().significant_height_m, 1.0);
}

mod lanes {
    //! The lane kernel's water and derivative, lane by lane against one glider's: the paths
    //! the whole-step tests do not reach (a sample out of every sum's reach, a lane whose
    //! quaternion is degenerate beside valid ones, every lane degenerate).

    use super::*;
    use crate::sea::lanes::LaneTable;
    use crate::sea::{LocalFlow, Water};
    use crate::simd::{F64x4, Lane4, Pack, lane_of};
    use physics::{Actuators, Coordinates, FLOAT_ATTITUDE, Through};
    use water::{NearWater, NearWaterPack, PackSeas};

    /// Four gliders in different seas (component counts 32, 16, 45, 32; currents), a while
    /// into their runs.
    fn gliders() -> Vec<TetheredSimulator> {
        (0..4)
            .map(|l| {
                let sea = SeaParams {
                    seed: l as u64,
                    components: [32, 16, 45, 32][l],
                    direction_deg: 20.0 * l as f64,
                    ..jonswap(1.0 + 0.2 * l as f64, 7.0)
                };
                let current = CurrentParams {
                    speed_m_s: 0.1 * l as f64,
                    direction_deg: 30.0,
                };
                let mut s =
                    TetheredSimulator::new(TetheredParams::sv3(), sea, current, 0.01).unwrap();
                s.set_water(WaterSampling::Local).unwrap();
                s.start(
                    [l as f64, -2.0 * l as f64],
                    0.0,
                    [0.0, 0.0, 0.3 * l as f64],
                    [0.1, 0.0],
                )
                .unwrap();
                s.step(37).unwrap();
                s
            })
            .collect()
    }

    fn flow_lane(f: &LocalFlow<F64x4>, l: usize) -> LocalFlow {
        let at = |v: F64x4| v.to_array()[l];
        LocalFlow {
            flow: crate::sea::FlowSample {
                height: at(f.flow.height),
                velocity: lane_of(&f.flow.velocity, l),
                acceleration: lane_of(&f.flow.acceleration, l),
            },
            slope: f.slope.map(at),
            curvature: f.curvature.map(at),
            rate: at(f.rate),
            rate2: at(f.rate2),
            slope_rate: f.slope_rate.map(at),
            jerk: lane_of(&f.jerk, l),
            gradient: lane_of(&f.gradient, l),
        }
    }

    fn bits<const N: usize>(v: &nalgebra::SVector<f64, N>) -> Vec<u64> {
        v.iter().map(|x| x.to_bits()).collect()
    }

    #[test]
    fn a_packs_water_is_each_gliders_own_within_reach_and_beyond_it() {
        let sims = gliders();
        let mut table = LaneTable::default();
        let seas: [&Sea; 4] = std::array::from_fn(|l| sims[l].sea());
        let spectral = table.fill_spectral::<F64x4>(seas);
        assert!(
            spectral.is_some(),
            "every sea is spectral: the sums run in lanes"
        );
        let pack_seas = PackSeas::new(seas, spectral);
        let ys: [Coordinates; 4] = std::array::from_fn(|l| *sims[l].coordinates());
        let times: [f64; 4] = std::array::from_fn(|l| sims[l].time());
        let ph = sims[0].physics();
        let near = NearWaterPack::new(
            &pack_seas,
            ph,
            F64x4::from_array(times),
            &Pack::pack(ys.each_ref()),
        );
        let alone: Vec<NearWater> = (0..4)
            .map(|l| NearWater::new(seas[l], ph, times[l], &ys[l]))
            .collect();
        // Near the float (lanes 0, 2) and two metres from every sum (lanes 1, 3: summed
        // there); then every lane near its sub; then every lane out of reach.
        let offsets: [[Vector3<f64>; 4]; 3] = [
            std::array::from_fn(|l| {
                sims[l].float_position()
                    + if l % 2 == 0 {
                        Vector3::new(0.05, -0.02, 0.01)
                    } else {
                        Vector3::new(2.0, 0.0, 0.0)
                    }
            }),
            std::array::from_fn(|l| sims[l].sub_position() + Vector3::new(0.1, 0.05, 0.0)),
            std::array::from_fn(|l| sims[l].float_position() + Vector3::new(0.0, 3.0, 1.0)),
        ];
        for points in offsets {
            let stage: [f64; 4] = times.map(|t| t + 0.005);
            let got = physics::TetheredWater::local(
                &near,
                &Pack::pack(points.each_ref()),
                F64x4::from_array(stage),
            );
            for l in 0..4 {
                let want = Water::local_flow(&alone[l], &points[l], stage[l]);
                assert_eq!(
                    format!("{:?}", flow_lane(&got, l)),
                    format!("{want:?}"),
                    "lane {l}"
                );
            }
        }
    }

    #[test]
    fn a_degenerate_lane_gives_a_zero_derivative_beside_valid_ones() {
        let sims = gliders();
        let mut table = LaneTable::default();
        let seas: [&Sea; 4] = std::array::from_fn(|l| sims[l].sea());
        let pack_seas = PackSeas::new(seas, table.fill_spectral::<F64x4>(seas));
        let ph = sims[0].physics();
        let times: [f64; 4] = std::array::from_fn(|l| sims[l].time());
        let a = Actuators {
            limits: [0.3, 0.4],
            thrust_cmd: 2.0,
            rudder: 0.1,
        };
        let a4 = Actuators {
            limits: a.limits.map(F64x4::splat),
            thrust_cmd: F64x4::splat(a.thrust_cmd),
            rudder: F64x4::splat(a.rudder),
        };
        for degenerate in [[false, false, true, false], [true; 4]] {
            let ys: [Coordinates; 4] = std::array::from_fn(|l| {
                let mut y = *sims[l].coordinates();
                if degenerate[l] {
                    for k in 0..4 {
                        y[FLOAT_ATTITUDE + k] = 0.0;
                    }
                }
                y
            });
            let y4: Coordinates<F64x4> = Pack::pack(ys.each_ref());
            let t4 = F64x4::from_array(times);
            let near = NearWaterPack::new(&pack_seas, ph, t4, &y4);
            let (dy, ok, out) = physics::derivative(ph, &near, t4, &y4, &a4);
            let ok = F64x4::mask_to_array(ok);
            for l in 0..4 {
                let alone = NearWater::new(seas[l], ph, times[l], &ys[l]);
                let (dy1, ok1, out1) =
                    physics::derivative(ph, &Through(&alone), times[l], &ys[l], &a);
                assert_eq!(ok[l], ok1, "lane {l}");
                assert_eq!(ok1, !degenerate[l]);
                assert_eq!(bits(&lane_of(&dy, l)), bits(&dy1), "lane {l}");
                let o = |x: F64x4| x.to_array()[l].to_bits();
                assert_eq!(
                    [o(out.tension), o(out.stretch), o(out.wing_thrust)],
                    [out1.tension, out1.stretch, out1.wing_thrust].map(f64::to_bits),
                    "lane {l}"
                );
            }
        }
    }
}
