//! Every force on the vehicle that is not inertia: hydrostatics, hull damping and added-mass
//! Coriolis (relative velocity), foil lift and drag, joint friction, the stops, the propeller.
//!
//! These enter the Newton–Euler recursion as external wrenches (paper §IV). They depend on
//! position and velocity only, never on the vehicle's acceleration. Cost: three wave samples
//! (the hull and each wing), one closed-form hydrostatics, two foil evaluations.
//!
//! Beyond the paper, each off in every preset (docs/model.md §3.4, §4.3):
//! the hull's Froude–Krylov and added-mass inertia forces from the water's acceleration
//! ([`hull_wave_inertia`]), the wings' added-mass loads ([`wing_added_mass_load`]), and
//! Wheeler stretching of the velocities. They sample the sea through [`Flow`](crate::sea::Flow) (a slower
//! path, taken only when one of them is on).

use nalgebra::{Vector3, Vector6};

use crate::foil::FoilForce;
use crate::hull::{self, Hydrostatics};
use crate::kinematics::Kinematics;
use crate::model::{JOINT_AXIS, JointModel, Physics, PropellerModel, VerticalFoilModel};
use crate::params::BuoyancyModel;
use crate::sea::{Probe, Water, WaveSample};
use crate::simd::{Lane, cross, dot, if_else, tr_mul};
use crate::spatial::{ang, cross_force, join, lin};

/// Generalised velocity or acceleration: [ν (6, body), q̇₁, q̇₂].
pub type Generalized = nalgebra::SVector<f64, 8>;

/// [`Generalized`] for one env or a pack of envs.
pub type GeneralizedOf<T> = nalgebra::SVector<T, 8>;

/// The actuators' present values (not their commands).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Actuation<T: Lane = f64> {
    /// Stop angles L₁, L₂ (rad).
    pub limits: [T; 2],
    /// Propeller thrust (N).
    pub thrust: T,
    /// Rudder deflection δ (rad).
    pub rudder: T,
    /// Rudder deflection rate over the step (rad/s), for the actuator's power.
    pub rudder_rate: T,
}

/// The load on a vertical foil of the hull (rudder or fin).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VerticalFoilLoad<T: Lane = f64> {
    /// Force on the hull (N), body axes.
    pub force: Vector3<T>,
    /// The foil law's lift, drag and angle of attack (in the foil's own axes).
    pub foil: FoilForce<T>,
    /// Moment of the force about the stock, along z_B (N m): what the actuator holds.
    pub hinge_torque: T,
}

impl<T: Lane> Default for VerticalFoilLoad<T> {
    fn default() -> Self {
        VerticalFoilLoad {
            force: crate::simd::zeros(),
            foil: FoilForce::default(),
            hinge_torque: T::zero(),
        }
    }
}

/// External loads and the quantities they came from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Loads<T: Lane = f64> {
    /// Wrench on the hull at the body origin, body axes, Fossen order.
    pub hull: Vector6<T>,
    /// Wrench on each wing at its hinge, wing axes.
    pub wings: [Vector6<T>; 2],
    /// Torque on each joint from friction and the stops (N m).
    pub joints: [T; 2],
    /// Submerged volume and centre of buoyancy.
    pub hydrostatics: Hydrostatics<T>,
    /// Wave height above the hull centre (m, NED).
    pub surface_height: T,
    /// ν_r, hull twist relative to the water.
    pub relative_twist: Vector6<T>,
    /// Foil forces of each wing.
    pub foils: [FoilForce<T>; 2],
    /// Spatial velocity of each wing in its own axes (X_i ν + S q̇_i), reused by the
    /// inverse dynamics at the same velocity.
    pub wing_velocities: [Vector6<T>; 2],
    /// Propeller electrical power (W).
    pub propeller_power: T,
    /// The rudder's load (zero without a rudder).
    pub rudder: VerticalFoilLoad<T>,
    /// The fin's load (zero without a fin).
    pub fin: VerticalFoilLoad<T>,
    /// Rudder actuator electrical power |τ δ̇| / η (W).
    pub rudder_power: T,
}

/// The hull's twist ν, the first six generalised velocities (built element by element: a
/// view's `into_owned` goes through an iterator that is slow for packed lanes).
#[inline(always)]
pub fn twist_of<T: Lane>(velocity: &GeneralizedOf<T>) -> Vector6<T> {
    let v = velocity;
    Vector6::new(v[0], v[1], v[2], v[3], v[4], v[5])
}

/// Spatial velocity of wing `i` in its own axes: X_i ν + S q̇_i.
#[inline(always)]
pub fn wing_velocity<T: Lane>(
    kin: &Kinematics<T>,
    velocity: &GeneralizedOf<T>,
    i: usize,
) -> Vector6<T> {
    let twist = twist_of(velocity);
    let mut v = kin.wings[i].motion_to_child(&twist);
    v[JOINT_AXIS] += velocity[6 + i];
    v
}

/// All external loads at the given configuration and velocity. With `gravity` false, weight
/// and buoyancy are left out (Algorithm 1's "g ← 0").
#[inline(always)]
pub fn compute<T: Lane, W: Water<T>>(
    model: &Physics<T>,
    sea: &W,
    kin: &Kinematics<T>,
    velocity: &GeneralizedOf<T>,
    actuation: &Actuation<T>,
    time: T,
    gravity: bool,
) -> Loads<T> {
    let inertial =
        model.hull.froude_krylov || model.wings[0].added_mass || model.wings[1].added_mass;
    let (wave_at_hull, hull_water_rate) = water_at(sea, inertial, Probe::Hull, &kin.position, time);
    let down = kin.down_in_body();
    let hydrostatics = match model.hull.buoyancy_model {
        BuoyancyModel::Plane => hull::ellipsoid_below_plane(
            &model.hull.semi_axes,
            &down,
            wave_at_hull.height - kin.position.z,
        ),
        BuoyancyModel::Strip => sea.strip_hydrostatics(
            &model.hull.semi_axes,
            &kin.rotation,
            &kin.position,
            time,
            model.hull.strip_slices,
        ),
    };
    let wet_fraction = (hydrostatics.volume / model.hull.dry_volume).clamp(T::zero(), T::one());

    let twist = twist_of(velocity);
    let current_body = tr_mul(&kin.rotation, &wave_at_hull.velocity);
    let relative_twist = twist - join(&current_body, &crate::simd::zeros());

    let mut hull_wrench = hull::damping(
        &model.hull.linear_damping,
        &model.hull.quadratic_damping,
        &relative_twist,
        wet_fraction,
    );
    let added_momentum = model.hull.added_mass.component_mul(&relative_twist);
    hull_wrench -= cross_force(&relative_twist, &added_momentum);
    hull_wrench = if_else(
        sea.current_flowing(),
        #[inline(always)]
        || {
            // M_A ν̇_c: the added mass reacts to the acceleration relative to the water, and a
            // constant inertial current turns in the body frame at ν̇_c = −ω × ν_c
            // (sea/current.rs).
            let current_rate = -cross(
                &ang(&twist),
                &tr_mul(&kin.rotation, &sea.current_velocity()),
            );
            let mut w = hull_wrench;
            for k in 0..3 {
                w[k] += model.hull.added_mass[k] * current_rate[k];
            }
            w
        },
        #[inline(always)]
        || hull_wrench,
    );
    if model.hull.froude_krylov {
        hull_wrench += hull_wave_inertia(
            model,
            sea,
            kin,
            &twist,
            &hydrostatics,
            &wave_at_hull,
            &hull_water_rate,
        );
    }
    if gravity {
        hull_wrench += weight_and_buoyancy(model, &down, &hydrostatics);
    }
    hull_wrench += propeller_wrench(&model.propeller, actuation.thrust);
    let mut rudder = VerticalFoilLoad::default();
    let mut rudder_power = T::zero();
    if model.rudder.enabled {
        let (wrench, load) = vertical_foil_load(
            model,
            sea,
            kin,
            &twist,
            &model.rudder,
            actuation.rudder,
            time,
            Probe::Rudder,
        );
        hull_wrench += wrench;
        rudder_power = (load.hinge_torque * actuation.rudder_rate).abs() / model.rudder.efficiency;
        rudder = load;
    }
    let mut fin = VerticalFoilLoad::default();
    if model.fin.enabled {
        let (wrench, load) = vertical_foil_load(
            model,
            sea,
            kin,
            &twist,
            &model.fin,
            T::zero(),
            time,
            Probe::Fin,
        );
        hull_wrench += wrench;
        fin = load;
    }

    // Written out per wing rather than by `[0, 1].map(..)`, which the optimiser does not
    // flatten (it cost about 500 instructions per call).
    let wing_velocities = [
        wing_velocity(kin, velocity, 0),
        wing_velocity(kin, velocity, 1),
    ];
    let (mut wing_1, foil_1) = wing_load(model, sea, kin, &wing_velocities[0], 0, time);
    let (mut wing_2, foil_2) = wing_load(model, sea, kin, &wing_velocities[1], 1, time);
    if model.wings[0].added_mass {
        wing_1 += wing_added_mass_load(model, sea, kin, &wing_velocities[0], 0, time);
    }
    if model.wings[1].added_mass {
        wing_2 += wing_added_mass_load(model, sea, kin, &wing_velocities[1], 1, time);
    }
    let (j, q) = (&model.joint, &kin.joints);
    let joints = [
        joint_torque(j, velocity[6], actuation.limits[0], q[0]),
        joint_torque(j, velocity[7], actuation.limits[1], q[1]),
    ];
    let (wings, foils) = ([wing_1, wing_2], [foil_1, foil_2]);

    Loads {
        hull: hull_wrench,
        wings,
        joints,
        hydrostatics,
        surface_height: wave_at_hull.height,
        relative_twist,
        foils,
        wing_velocities,
        propeller_power: propeller_power(
            &model.propeller,
            actuation.thrust,
            relative_twist[0],
            model.density,
        ),
        rudder,
        fin,
        rudder_power,
    }
}

/// Weight m g at r_G and buoyancy ρ g V_sub at r_B, body axes.
#[inline(always)]
fn weight_and_buoyancy<T: Lane>(
    model: &Physics<T>,
    down: &Vector3<T>,
    hydro: &Hydrostatics<T>,
) -> Vector6<T> {
    let weight = down * (model.hull.mass * model.gravity);
    let buoyancy = -down * (model.density * model.gravity * hydro.volume);
    join(
        &(weight + buoyancy),
        &(cross(&model.hull.centre_of_gravity, &weight) + cross(&hydro.centroid, &buoyancy)),
    )
}

/// Thrust T along +x_B at the propeller's position.
#[inline(always)]
fn propeller_wrench<T: Lane>(propeller: &PropellerModel<T>, thrust: T) -> Vector6<T> {
    let force = Vector3::new(thrust, T::zero(), T::zero());
    join(&force, &cross(&propeller.position, &force))
}

/// Electrical power from actuator-disk theory: P = T (u_a + v_i)/η_p with
/// v_i = ½(−u_a + √(u_a² + 2T/(ρ A))), u_a = max(0, surge speed through the water).
#[inline(always)]
pub fn propeller_power<T: Lane>(
    propeller: &PropellerModel<T>,
    thrust: T,
    surge: T,
    density: T,
) -> T {
    let c = T::splat;
    if_else(
        thrust.le(T::zero()),
        T::zero,
        #[inline(always)]
        || {
            let ua = surge.max(T::zero());
            let induced = c(0.5)
                * (-ua + (ua * ua + c(2.0) * thrust / (density * propeller.disk_area)).sqrt());
            thrust * (ua + induced) / propeller.efficiency
        },
    )
}

/// Joint friction plus the stop spring–damper outside ±limit. The stop only pushes.
///
/// The spring engages smoothly over the first `transition` of penetration δ (its stiffness
/// ramps up as smoothstep(δ/w) = 3x² − 2x³), so the torque is C² in δ and RK4 keeps its order
/// through a contact; past w it is −k (δ − w/2). The damping is weighted the same way.
#[inline(always)]
pub fn joint_torque<T: Lane>(joint: &JointModel<T>, rate: T, limit: T, angle: T) -> T {
    let friction = joint_friction(joint, rate);
    let over = angle.abs() - limit;
    if_else(
        over.le(T::zero()),
        #[inline(always)]
        || friction,
        #[inline(always)]
        || friction - stop_push(joint, rate, over, angle),
    )
}

/// The friction part of [`joint_torque`]: −b q̇.
#[inline(always)]
pub fn joint_friction<T: Lane>(joint: &JointModel<T>, rate: T) -> T {
    -joint.friction * rate
}

/// The stop part of [`joint_torque`] (its spring–damper, zero inside ±limit), which the
/// `rk4-split` integrator integrates apart from the rest.
#[inline(always)]
pub fn stop_torque<T: Lane>(joint: &JointModel<T>, rate: T, limit: T, angle: T) -> T {
    let over = angle.abs() - limit;
    if_else(
        over.le(T::zero()),
        T::zero,
        #[inline(always)]
        || -stop_push(joint, rate, over, angle),
    )
}

/// The stop's push back inside, along the side it is penetrated (`over` > 0).
#[inline(always)]
fn stop_push<T: Lane>(joint: &JointModel<T>, rate: T, over: T, angle: T) -> T {
    let side = angle.signum();
    let (spring, engagement) = stop_ramp(over, joint.stop_transition);
    let push = joint.stop_stiffness * spring + joint.stop_damping * engagement * rate * side;
    side * push.max(T::zero())
}

/// (r(δ), r'(δ)) of the C² stop ramp: r = w (x³ − x⁴/2) for x = δ/w < 1, δ − w/2 beyond.
#[inline(always)]
fn stop_ramp<T: Lane>(over: T, transition: T) -> (T, T) {
    let c = T::splat;
    if_else(
        over.ge(transition),
        #[inline(always)]
        || (over - c(0.5) * transition, T::one()),
        #[inline(always)]
        || {
            let x = over / transition;
            (
                transition * x * x * x * (c(1.0) - c(0.5) * x),
                x * x * (c(3.0) - c(2.0) * x),
            )
        },
    )
}

/// Elastic energy stored in a stop penetrated by δ (J): ∫ k r(δ) dδ.
#[inline(always)]
pub fn stop_energy(joint: &JointModel, limit: f64, angle: f64) -> f64 {
    let over = angle.abs() - limit;
    if over <= 0.0 {
        return 0.0;
    }
    let w = joint.stop_transition;
    let k = joint.stop_stiffness;
    if over >= w {
        k * (0.025 * w * w + 0.5 * (over - 0.5 * w) * (over - 0.5 * w))
    } else {
        let x = over / w;
        k * w * w * (0.25 * x.powi(4) - 0.1 * x.powi(5))
    }
}

/// Lift and drag on a vertical foil of the hull at deflection `deflection` (positive: trailing
/// edge to starboard), at its centre of pressure with the water's velocity there (waves and
/// current) relative to the hull's, as a wrench at the body origin (body axes).
///
/// The foil's own axes, for the wings' force law (span along y): x_f along the chord toward
/// the leading edge, (cos δ, −sin δ, 0) in the body; y_f = z_B along the span; z_f = x_f × y_f.
/// The water is sampled at `probe`.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub fn vertical_foil_load<T: Lane, W: Water<T>>(
    model: &Physics<T>,
    sea: &W,
    kin: &Kinematics<T>,
    twist: &Vector6<T>,
    part: &VerticalFoilModel<T>,
    deflection: T,
    time: T,
    probe: Probe,
) -> (Vector6<T>, VerticalFoilLoad<T>) {
    let (s, c) = deflection.sin_cos();
    let chord = Vector3::new(c, -s, T::zero());
    let normal = Vector3::new(-s, -c, T::zero());
    let offset = chord * part.pressure_centre_ahead;
    let r = part.stock + offset;
    let point_velocity = lin(twist) + cross(&ang(twist), &r);
    let point = kin.position + crate::simd::mat_vec(&kin.rotation, &r);
    let water = tr_mul(&kin.rotation, &velocity_at(sea, probe, &point, time));
    let relative = water - point_velocity;
    let in_foil = Vector3::new(dot(&chord, &relative), relative.z, dot(&normal, &relative));
    let foil = model.foil.force(&in_foil, part.area, model.density);
    let force = chord * foil.force.x + normal * foil.force.z;
    let hinge_torque = offset.x * force.y - offset.y * force.x;
    (
        join(&force, &cross(&r, &force)),
        VerticalFoilLoad {
            force,
            foil,
            hinge_torque,
        },
    )
}

/// Lift and drag on wing `i` at its centre of pressure, as a wrench at the hinge (wing axes).
#[inline(always)]
fn wing_load<T: Lane, W: Water<T>>(
    model: &Physics<T>,
    sea: &W,
    kin: &Kinematics<T>,
    v: &Vector6<T>,
    i: usize,
    time: T,
) -> (Vector6<T>, FoilForce<T>) {
    let wing = &model.wings[i];
    if_else(
        wing.area.eq_mask(T::zero()),
        #[inline(always)]
        || (crate::simd::zeros(), FoilForce::default()),
        #[inline(always)]
        || {
            let r = wing.pressure_centre;
            let point_velocity = lin(v) + cross(&ang(v), &r);
            let point = kin.wing_point_inertial(i, &r);
            let water = velocity_at(sea, Probe::wing(i), &point, time);
            let water_in_body = tr_mul(&kin.rotation, &water);
            let relative = kin.wings[i].to_child_axes(&water_in_body) - point_velocity;
            let foil = model.foil.force(&relative, wing.area, model.density);
            (join(&foil.force, &cross(&r, &foil.force)), foil)
        },
    )
}

/// The sea's sample at `p` for the loads, and the water's acceleration there: through [`Flow`](crate::sea::Flow)
/// when the sea is stretched or `inertial` (an option needs the acceleration), else the
/// ordinary sample and no acceleration.
#[inline(always)]
fn water_at<T: Lane, W: Water<T>>(
    sea: &W,
    inertial: bool,
    probe: Probe,
    p: &Vector3<T>,
    t: T,
) -> (WaveSample<T>, Vector3<T>) {
    if inertial || sea.stretched() {
        let f = sea.sample_flow(p, t);
        let s = WaveSample {
            height: f.height,
            velocity: f.velocity,
        };
        (s, f.acceleration)
    } else {
        (sea.sample_at(probe, p, t), crate::simd::zeros())
    }
}

/// The water's velocity at `p` (inertial), sampled by `probe`: stretched when the sea says so.
#[inline(always)]
fn velocity_at<T: Lane, W: Water<T>>(sea: &W, probe: Probe, p: &Vector3<T>, t: T) -> Vector3<T> {
    if sea.stretched() {
        sea.sample_flow(p, t).velocity
    } else {
        sea.sample_at(probe, p, t).velocity
    }
}

/// The incident wave's inertia forces on the hull (`hull.froude_krylov`), body axes, at the
/// body origin, from the water's acceleration a_w and wave velocity u_w at the hull centre
/// (a small body in linear theory):
/// - Froude–Krylov beyond the waterplane: ρ V_sub Rᵀ a_w at the centre of buoyancy. The
///   incident pressure integrated over the wetted surface is, by Gauss, the pressure at the
///   local surface times the waterplane (what the local-surface buoyancy already carries) plus
///   ρ ∫ a_w dV over the submerged volume (this term);
/// - the added mass against the water's acceleration: M_A,lin (Rᵀ a_w − ω × Rᵀ u_w), the
///   body-frame rate of the wave velocity (the current's −ω × Rᵀ u_c is already a load).
#[inline(always)]
pub fn hull_wave_inertia<T: Lane, W: Water<T>>(
    model: &Physics<T>,
    sea: &W,
    kin: &Kinematics<T>,
    twist: &Vector6<T>,
    hydro: &Hydrostatics<T>,
    wave: &WaveSample<T>,
    water_rate: &Vector3<T>,
) -> Vector6<T> {
    let zero = crate::simd::zeros::<T, 3, 1>();
    let current = crate::simd::Select::select(sea.current_flowing(), sea.current_velocity(), zero);
    let a = tr_mul(&kin.rotation, water_rate);
    let u = tr_mul(&kin.rotation, &(wave.velocity - current));
    let rate = a - cross(&ang(twist), &u);
    let force = a * (model.density * hydro.volume);
    let mut w = join(&force, &cross(&hydro.centroid, &force));
    for k in 0..3 {
        w[k] += model.hull.added_mass[k] * rate[k];
    }
    w
}

/// The added-mass loads on wing `i` (`wing.added_mass_factor` > 0), wing axes, at the hinge,
/// with the water's velocity u and acceleration a at its mid-chord (uniform over the wing),
/// v the wing's spatial velocity and I_a its added inertia:
/// - against the water's acceleration: I_a [Rᵀa − ω × Rᵀu; 0] (the wing-frame rate of the
///   water's velocity; the added mass against the wing's own acceleration is in M);
/// - the added mass's velocity terms relative to the water, −v_r ×* I_a v_r with
///   v_r = v − [Rᵀu; 0] (Kirchhoff; in calm water these with I_a in M conserve energy);
/// - Froude–Krylov on the wing's own volume: ρ V_w Rᵀ a at the mid-chord.
#[inline(always)]
pub fn wing_added_mass_load<T: Lane, W: Water<T>>(
    model: &Physics<T>,
    sea: &W,
    kin: &Kinematics<T>,
    v: &Vector6<T>,
    i: usize,
    time: T,
) -> Vector6<T> {
    let wing = &model.wings[i];
    let r = wing.body.com;
    let flow = sea.sample_flow(&kin.wing_point_inertial(i, &r), time);
    let frame = &kin.wings[i];
    let u = frame.to_child_axes(&tr_mul(&kin.rotation, &flow.velocity));
    let a = frame.to_child_axes(&tr_mul(&kin.rotation, &flow.acceleration));
    let zero = crate::simd::zeros::<T, 3, 1>();
    let relative = v - join(&u, &zero);
    let rate = a - cross(&ang(v), &u);
    let added = &wing.added_inertia;
    let mut f = crate::simd::mat_vec(added, &join(&rate, &zero))
        - cross_force(&relative, &crate::simd::mat_vec(added, &relative));
    let fk = a * wing.displaced_mass;
    f += join(&fk, &cross(&r, &fk));
    f
}
