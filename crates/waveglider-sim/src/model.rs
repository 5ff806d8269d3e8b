//! The derived model: everything the physics needs, computed once from a [`Config`].
//!
//! Nothing here changes during a rollout; a new config means a new `Model`.

use nalgebra::{Matrix3, Matrix6, Vector3, Vector6};

use crate::error::ConfigError;
use crate::foil::Foil;
use crate::params::{BuoyancyModel, Config};
use crate::simd::{Lane, Pack, pack_fields};
use crate::spatial::{RigidInertia, Transform, skew};

/// Index of the joint axis (+y of the wing frame) in a Fossen-order spatial vector.
pub const JOINT_AXIS: usize = 4;

/// Hull quantities.
#[derive(Debug, Clone, PartialEq)]
pub struct HullModel<T: Lane = f64> {
    /// (a, b, c) semi-axes (m).
    pub semi_axes: Vector3<T>,
    /// V_dry (m³).
    pub dry_volume: T,
    /// m (kg).
    pub mass: T,
    /// r_G (m, body).
    pub centre_of_gravity: Vector3<T>,
    /// M_RB at the body origin (Fossen order).
    pub rigid_inertia: Matrix6<T>,
    /// M_A diagonal.
    pub added_mass: Vector6<T>,
    /// M_RB + M_A: the hull's inertia against acceleration.
    pub total_inertia: Matrix6<T>,
    /// The part of the vehicle's composite inertia at the body origin that does not depend on
    /// the joint angles: M_RB + M_A plus both wings' masses in the linear block.
    pub fixed_vehicle_inertia: Matrix6<T>,
    /// D⁻¹: the inverse of that matrix's linear block, which is diagonal
    /// ((m + Σ m_i) + X_u̇, ... ; kg⁻¹).
    pub linear_inertia_inverse: Vector3<T>,
    /// h₀ with S(h₀) its lower-left block: the hull's first moment of mass m r_G (kg m).
    pub fixed_first_moment: Vector3<T>,
    /// Its rotational block: the hull's inertia at the origin plus the rotational added mass.
    pub fixed_rotational: Matrix3<T>,
    /// D_l diagonal.
    pub linear_damping: Vector6<T>,
    /// D_q diagonal.
    pub quadratic_damping: Vector6<T>,
    /// Buoyancy model.
    pub buoyancy_model: BuoyancyModel,
    /// Slices of the strip model.
    pub strip_slices: usize,
    /// Whether the hull feels the wave's Froude–Krylov and added-mass inertia forces
    /// (`hull.froude_krylov`).
    pub froude_krylov: bool,
}

/// One wing's quantities (wing frame: origin on the hinge at mid-span, x toward the leading
/// edge at q = 0, y along the hinge axis = y_B).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WingModel<T: Lane = f64> {
    /// Hinge point in the body frame (m).
    pub hinge: Vector3<T>,
    /// The wing as a rigid body, in wing axes.
    pub body: RigidInertia<T>,
    /// Its 6×6 spatial inertia at the hinge, wing axes.
    pub inertia: Matrix6<T>,
    /// The wing's contributions to the mass matrix as polynomials in (cos q, sin q).
    pub inertia_in_body: WingInertiaInBody<T>,
    /// Centre of pressure in wing axes (m).
    pub pressure_centre: Vector3<T>,
    /// S used by the foil forces (m²).
    pub area: T,
    /// The wing's added mass as a 6×6 inertia at the hinge, wing axes (zero without it):
    /// flat-plate strip theory, I_a = m_a n nᵀ + I_roll e₃e₃ᵀ + I_θ e₄e₄ᵀ (docs/model.md §4.3).
    pub added_inertia: Matrix6<T>,
    /// ρ V of the wing's own volume (kg), on which the water's acceleration acts as a
    /// Froude–Krylov force (zero without added mass).
    pub displaced_mass: T,
    /// Whether the wing has added mass (`wing.added_mass_factor` > 0): then the mass matrix
    /// takes the general path and the loads add the added-mass and water-acceleration terms.
    pub added_mass: bool,
}

/// A wing's contributions to M(q), body frame, as exact polynomials in (c, s) = (cos q, sin q):
/// its first moment m p (linear), its rotational inertia about the body origin
/// I_c' + m (|p|² 1 − p pᵀ) (quadratic: K₀ + c K₁ + s K₂ + c² K₃ + c s K₄ + s² K₅) and its
/// coupling column F = X_qᵀ I S (linear). The coefficients are found once, by evaluating the
/// general formulas (which are these polynomials) at (c, s) ∈ {0, ±1}², so that a mass matrix
/// costs a few multiply–adds per entry instead of rotating and translating an inertia.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WingInertiaInBody<T: Lane = f64> {
    /// m p = a₀ + c a₁ + s a₂ (kg m).
    pub first_moment: [Vector3<T>; 3],
    /// K₀ … K₅ (kg m²).
    pub rotational: [Matrix3<T>; 6],
    /// F = f₀ + c f₁ + s f₂.
    pub coupling: [Vector6<T>; 3],
}

impl WingInertiaInBody {
    fn of(body: &RigidInertia, hinge: &Vector3<f64>) -> Self {
        // I S, the wing's momentum per unit joint rate, in its own axes.
        let joint_axis_inertia = body.matrix().column(JOINT_AXIS).into_owned();
        // The general formulas, as functions of an unconstrained (c, s).
        let at = |c: f64, s: f64| {
            let frame = Transform {
                sin: s,
                cos: c,
                origin: *hinge,
            };
            let moved = body.to_parent(&frame);
            (
                moved.com * moved.mass,
                moved.rotational_at_origin(),
                frame.force_to_parent(&joint_axis_inertia),
            )
        };
        let (m0, r0, f0) = at(0.0, 0.0);
        let (mc, rc, fc) = at(1.0, 0.0);
        let (mc_neg, rc_neg, _) = at(-1.0, 0.0);
        let (ms, rs, fs) = at(0.0, 1.0);
        let (_, rs_neg, _) = at(0.0, -1.0);
        let (_, rcs, _) = at(1.0, 1.0);
        let (k1, k3) = ((rc - rc_neg) * 0.5, (rc + rc_neg) * 0.5 - r0);
        let (k2, k5) = ((rs - rs_neg) * 0.5, (rs + rs_neg) * 0.5 - r0);
        let k4 = rcs - r0 - k1 - k2 - k3 - k5;
        WingInertiaInBody {
            first_moment: [m0, (mc - mc_neg) * 0.5, ms - m0],
            rotational: [r0, k1, k2, k3, k4, k5],
            coupling: [f0, fc - f0, fs - f0],
        }
    }
}

impl<T: Lane> WingInertiaInBody<T> {
    /// (m p, rotational inertia about the body origin, F) at joint angle q, from (sin q, cos q).
    #[inline(always)]
    pub fn at(&self, sin: T, cos: T) -> (Vector3<T>, Matrix3<T>, Vector6<T>) {
        let (c, s) = (cos, sin);
        let [a0, a1, a2] = &self.first_moment;
        let [k0, k1, k2, k3, k4, k5] = &self.rotational;
        let [f0, f1, f2] = &self.coupling;
        (
            a0 + a1 * c + a2 * s,
            k0 + k1 * c + k2 * s + k3 * (c * c) + k4 * (c * s) + k5 * (s * s),
            f0 + f1 * c + f2 * s,
        )
    }
}

/// Joint and stop quantities, in SI and radians.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointModel<T: Lane = f64> {
    /// Viscous friction (N m s/rad).
    pub friction: T,
    /// Configured stop angle (rad).
    pub limit: T,
    /// Largest commandable stop angle (rad).
    pub limit_max: T,
    /// Stop rate (rad/s).
    pub limit_rate: T,
    /// Stop stiffness (N m/rad).
    pub stop_stiffness: T,
    /// Stop damping (N m s/rad).
    pub stop_damping: T,
    /// Penetration over which the stop engages smoothly (rad).
    pub stop_transition: T,
}

/// Propeller quantities.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PropellerModel<T: Lane = f64> {
    /// T_max (N).
    pub max_thrust: T,
    /// Lag time constant (s).
    pub time_constant: T,
    /// Disk area π D²/4 (m²).
    pub disk_area: T,
    /// η_p.
    pub efficiency: T,
    /// Point of application (m, body).
    pub position: Vector3<T>,
}

/// A vertical foil on the hull (rudder or fin): its span along z_B, its chord in the x–y
/// plane at the deflection δ (0 for the fin).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VerticalFoilModel<T: Lane = f64> {
    /// Whether the part is fitted.
    pub enabled: bool,
    /// The stock (rudder) or the quarter-chord point (fin) at mid-span, body frame (m).
    pub stock: Vector3<T>,
    /// Signed distance along the chord (toward the leading edge) from the stock to the centre
    /// of pressure (m): (stock fraction − 1/4) × chord; negative when the centre of pressure
    /// is behind the stock.
    pub pressure_centre_ahead: T,
    /// Planform area S = chord × span (m²).
    pub area: T,
    /// Largest deflection (rad); 0 for the fin.
    pub max_deflection: T,
    /// Deflection rate (rad/s); 0 for the fin.
    pub rate: T,
    /// Actuator efficiency (–).
    pub efficiency: T,
}

impl VerticalFoilModel {
    /// Nothing fitted.
    pub const NONE: VerticalFoilModel = VerticalFoilModel {
        enabled: false,
        stock: Vector3::new(0.0, 0.0, 0.0),
        pressure_centre_ahead: 0.0,
        area: 0.0,
        max_deflection: 0.0,
        rate: 0.0,
        efficiency: 1.0,
    };
}

/// Every number the physics reads, for one env (`T = f64`) or for a pack of envs side by
/// side ([`crate::simd::F64x4`]). The structural choices (buoyancy model, strip count, which
/// vertical foils are fitted) are plain values: a pack holds envs that agree on them.
#[derive(Debug, Clone, PartialEq)]
pub struct Physics<T: Lane = f64> {
    /// ρ (kg/m³).
    pub density: T,
    /// g (m/s²).
    pub gravity: T,
    /// The hull.
    pub hull: HullModel<T>,
    /// Wing 1 (starboard, +y) and wing 2 (port, −y).
    pub wings: [WingModel<T>; 2],
    /// Joints.
    pub joint: JointModel<T>,
    /// Propeller.
    pub propeller: PropellerModel<T>,
    /// The rudder.
    pub rudder: VerticalFoilModel<T>,
    /// The fin.
    pub fin: VerticalFoilModel<T>,
    /// Lift and drag tables.
    pub foil: Foil<T>,
}

/// The complete derived model: the configuration and the physics derived from it. Its
/// fields read through to [`Physics`] (`model.hull`, `model.joint`, …).
#[derive(Debug, Clone, PartialEq)]
pub struct Model {
    /// The configuration it was built from.
    pub config: Config,
    /// The numbers the physics reads.
    pub physics: Physics,
}

pack_fields!(HullModel {
    semi_axes, dry_volume, mass, centre_of_gravity, rigid_inertia, added_mass, total_inertia,
    fixed_vehicle_inertia, linear_inertia_inverse, fixed_first_moment, fixed_rotational,
    linear_damping, quadratic_damping
} keep { buoyancy_model, strip_slices, froude_krylov });
pack_fields!(WingModel {
    hinge, body, inertia, inertia_in_body, pressure_centre, area, added_inertia, displaced_mass
} keep { added_mass });
pack_fields!(WingInertiaInBody {
    first_moment,
    rotational,
    coupling
});
pack_fields!(JointModel {
    friction,
    limit,
    limit_max,
    limit_rate,
    stop_stiffness,
    stop_damping,
    stop_transition
});
pack_fields!(PropellerModel {
    max_thrust,
    time_constant,
    disk_area,
    efficiency,
    position
});
pack_fields!(VerticalFoilModel {
    stock, pressure_centre_ahead, area, max_deflection, rate, efficiency
} keep { enabled });
pack_fields!(Physics {
    density,
    gravity,
    hull,
    wings,
    joint,
    propeller,
    rudder,
    fin,
    foil
});

impl Physics {
    /// True when `other` makes the same structural choices (the buoyancy model, the strip
    /// count, which vertical foils are fitted: every `keep` field above), so that the two can
    /// share a pack.
    pub fn same_structure(&self, other: &Physics) -> bool {
        self.packable(other)
    }
}

/// Factors on model parameters that can change in place, without rebuilding the model: the
/// ones an env's domain randomisation draws per episode (docs/model.md §8). Each factor
/// multiplies the configured value; all 1 is the configured model, bit for bit. Parameters
/// that enter the mass matrix (mass, added mass, reserve buoyancy) are not among them: the
/// model's structured inertia is derived from them once.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Perturbation {
    /// Hull linear and quadratic damping.
    pub hull_damping: f64,
    /// Lift coefficient of every foil (wings, rudder, fin).
    pub foil_lift: f64,
    /// Drag coefficient of every foil.
    pub foil_drag: f64,
    /// Joint viscous friction.
    pub joint_friction: f64,
    /// Stop stiffness.
    pub stop_stiffness: f64,
    /// Propeller propulsive efficiency.
    pub propeller_efficiency: f64,
}

impl Perturbation {
    /// No change.
    pub const NONE: Perturbation = Perturbation {
        hull_damping: 1.0,
        foil_lift: 1.0,
        foil_drag: 1.0,
        joint_friction: 1.0,
        stop_stiffness: 1.0,
        propeller_efficiency: 1.0,
    };

    /// The factors in a fixed order (the order of [`Perturbation::NAMES`]).
    pub fn to_array(&self) -> [f64; 6] {
        [
            self.hull_damping,
            self.foil_lift,
            self.foil_drag,
            self.joint_friction,
            self.stop_stiffness,
            self.propeller_efficiency,
        ]
    }

    /// The factors from [`Perturbation::to_array`]'s order.
    pub fn from_array(a: [f64; 6]) -> Self {
        Perturbation {
            hull_damping: a[0],
            foil_lift: a[1],
            foil_drag: a[2],
            joint_friction: a[3],
            stop_stiffness: a[4],
            propeller_efficiency: a[5],
        }
    }

    /// Names of the factors, in order.
    pub const NAMES: [&'static str; 6] = [
        "hull_damping",
        "foil_lift",
        "foil_drag",
        "joint_friction",
        "stop_stiffness",
        "propeller_efficiency",
    ];
}

impl Default for Perturbation {
    fn default() -> Self {
        Perturbation::NONE
    }
}

impl Model {
    /// Applies `p` to the configured values (not cumulative: each call starts from the
    /// config). Allocates nothing.
    pub fn perturb(&mut self, p: &Perturbation) {
        let (config, physics) = (&self.config, &mut self.physics);
        let h = &config.hull;
        for k in 0..6 {
            physics.hull.linear_damping[k] = h.linear_damping[k] * p.hull_damping;
            physics.hull.quadratic_damping[k] = h.quadratic_damping[k] * p.hull_damping;
        }
        physics.foil.set_scales(p.foil_lift, p.foil_drag);
        physics.joint.friction = config.joint.friction_n_m_s_rad * p.joint_friction;
        physics.joint.stop_stiffness = config.joint.stop_stiffness_n_m_rad * p.stop_stiffness;
        physics.propeller.efficiency = config.propeller.efficiency * p.propeller_efficiency;
    }

    /// Validates `config` and derives the model.
    pub fn new(config: Config) -> Result<Self, ConfigError> {
        config.validate()?;
        let mut hull = hull_model(&config);
        let wings = [wing_model(&config, 1.0), wing_model(&config, -1.0)];
        for wing in &wings {
            for k in 0..3 {
                hull.fixed_vehicle_inertia[(k, k)] += wing.body.mass;
            }
        }
        let fixed = &hull.fixed_vehicle_inertia;
        hull.linear_inertia_inverse = Vector3::new(
            1.0 / fixed[(0, 0)],
            1.0 / fixed[(1, 1)],
            1.0 / fixed[(2, 2)],
        );
        hull.fixed_first_moment = Vector3::new(fixed[(5, 1)], fixed[(3, 2)], fixed[(4, 0)]);
        hull.fixed_rotational = fixed.fixed_view::<3, 3>(3, 3).into_owned();
        let j = &config.joint;
        let joint = JointModel {
            friction: j.friction_n_m_s_rad,
            limit: j.limit_deg.to_radians(),
            limit_max: j.limit_max_deg.to_radians(),
            limit_rate: j.limit_rate_deg_s.to_radians(),
            stop_stiffness: j.stop_stiffness_n_m_rad,
            stop_damping: j.stop_damping_n_m_s_rad,
            stop_transition: j.stop_transition_deg.to_radians(),
        };
        let p = &config.propeller;
        let propeller = PropellerModel {
            max_thrust: p.max_thrust_n,
            time_constant: p.time_constant_s,
            disk_area: std::f64::consts::PI * p.disk_diameter_m * p.disk_diameter_m / 4.0,
            efficiency: p.efficiency,
            position: Vector3::from(p.position_m),
        };
        let r = &config.rudder;
        let rudder = VerticalFoilModel {
            enabled: r.enabled,
            stock: Vector3::from(r.position_m),
            pressure_centre_ahead: (r.stock_chord_fraction - 0.25) * r.chord_m,
            area: r.chord_m * r.span_m,
            // Without a rudder the only deflection is 0.
            max_deflection: if r.enabled {
                r.max_deg.to_radians()
            } else {
                0.0
            },
            rate: if r.enabled {
                r.rate_deg_s.to_radians()
            } else {
                0.0
            },
            efficiency: r.actuator_efficiency,
        };
        let f = &config.fin;
        let fin = VerticalFoilModel {
            enabled: f.enabled,
            stock: Vector3::from(f.position_m),
            area: f.chord_m * f.span_m,
            ..VerticalFoilModel::NONE
        };
        Ok(Model {
            physics: Physics {
                rudder,
                fin,
                density: config.sea.density_kg_m3,
                gravity: config.sea.gravity_m_s2,
                hull,
                wings,
                joint,
                propeller,
                foil: Foil::default(),
            },
            config,
        })
    }
}

fn hull_model(config: &Config) -> HullModel {
    let h = &config.hull;
    let semi_axes = Vector3::from(h.semi_axes_m);
    let mass = config.hull_mass();
    let r_g = Vector3::from(h.centre_of_gravity_m);
    let [a, b, c] = h.semi_axes_m;
    let inertia_origin = match h.inertia_kg_m2 {
        Some(i) => Vector3::from(i),
        None => Vector3::new(b * b + c * c, a * a + c * c, a * a + b * b) * (mass / 5.0),
    };
    // M_RB at the origin (Fossen 2.91), with the paper's rotational inertia taken at the origin.
    let s = skew(&r_g);
    let mut rigid = Matrix6::zeros();
    rigid
        .fixed_view_mut::<3, 3>(0, 0)
        .copy_from(&(Matrix3::identity() * mass));
    rigid.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-mass * s));
    rigid.fixed_view_mut::<3, 3>(3, 0).copy_from(&(mass * s));
    rigid
        .fixed_view_mut::<3, 3>(3, 3)
        .copy_from(&Matrix3::from_diagonal(&inertia_origin));
    let added_mass = Vector6::from_row_slice(&h.added_mass);
    HullModel {
        semi_axes,
        dry_volume: config.hull_dry_volume(),
        mass,
        centre_of_gravity: r_g,
        rigid_inertia: rigid,
        added_mass,
        total_inertia: rigid + Matrix6::from_diagonal(&added_mass),
        fixed_vehicle_inertia: rigid + Matrix6::from_diagonal(&added_mass),
        linear_inertia_inverse: Vector3::zeros(),
        fixed_first_moment: Vector3::zeros(),
        fixed_rotational: Matrix3::zeros(),
        linear_damping: Vector6::from_row_slice(&h.linear_damping),
        quadratic_damping: Vector6::from_row_slice(&h.quadratic_damping),
        buoyancy_model: h.buoyancy_model,
        strip_slices: h.strip_slices,
        froude_krylov: h.froude_krylov,
    }
}

fn wing_model(config: &Config, side: f64) -> WingModel {
    let w = &config.wing;
    let (c, span, t, m) = (w.chord_m, w.span_m, w.thickness_m, w.mass_kg);
    // x_w points toward the leading edge; the hinge is `hinge_chord_fraction` chords behind it.
    let leading_edge = w.hinge_chord_fraction * c;
    let centroid = Vector3::new(leading_edge - 0.5 * c, 0.0, 0.0);
    let pressure_centre = Vector3::new(
        leading_edge - w.pressure_centre_chord_fraction * c,
        0.0,
        0.0,
    );
    let box_inertia = Matrix3::from_diagonal(&Vector3::new(
        m * (span * span + t * t) / 12.0,
        m * (c * c + t * t) / 12.0,
        m * (c * c + span * span) / 12.0,
    ));
    let body = RigidInertia {
        mass: m,
        com: centroid,
        inertia_com: box_inertia,
    };
    let hinge = Vector3::new(w.hinge_m[0], side * w.hinge_m[1], w.hinge_m[2]);
    let rho = config.sea.density_kg_m3;
    WingModel {
        hinge,
        body,
        inertia: body.matrix(),
        inertia_in_body: WingInertiaInBody::of(&body, &hinge),
        pressure_centre,
        area: w.area_factor * c * span,
        added_inertia: flat_plate_added_inertia(rho, w.added_mass_factor, c, span, centroid.x),
        displaced_mass: if w.added_mass_factor > 0.0 {
            rho * c * span * t
        } else {
            0.0
        },
        added_mass: w.added_mass_factor > 0.0,
    }
}

/// A flat plate's added mass by 2-D strip theory, as a 6×6 inertia at the wing frame's
/// origin (the hinge at mid-span), wing axes: a strip of chord c at span station y moving
/// with normal velocity w_n = v_z + ω_x y − ω_y x_m at its mid-chord x_m carries
/// m' = C_a ρ π c²/4 per unit span, and pitching about its mid-chord I' = C_a ρ π c⁴/128 per
/// unit span (Newman 1977, §4.13, the ellipse of zero thickness). Over the span the terms in
/// y cancel and ∫ y² dy = span³/12, so with m_a = m' span and n = e₂ − x_m e₄ (Fossen order):
/// I_a = m_a n nᵀ + m_a span²/12 e₃ e₃ᵀ + I' span e₄ e₄ᵀ. Chordwise and spanwise motion carry
/// none.
pub fn flat_plate_added_inertia(
    density: f64,
    factor: f64,
    chord: f64,
    span: f64,
    mid_chord: f64,
) -> Matrix6<f64> {
    let pi = std::f64::consts::PI;
    let mass = factor * density * pi * chord * chord / 4.0 * span;
    let pitch = factor * density * pi * chord.powi(4) / 128.0 * span;
    let n = Vector6::new(0.0, 0.0, 1.0, 0.0, -mid_chord, 0.0);
    let mut out = n * n.transpose() * mass;
    out[(3, 3)] += mass * span * span / 12.0;
    out[(JOINT_AXIS, JOINT_AXIS)] += pitch;
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paper_literal_mass_matrix_is_the_papers() {
        let m = Model::new(Config::paper_literal()).unwrap();
        let rb = m.physics.hull.rigid_inertia;
        assert!((rb[(0, 0)] - 30.0).abs() < 1e-9);
        assert!((rb[(0, 4)] - 1.5).abs() < 1e-9);
        assert!((rb[(1, 3)] + 1.5).abs() < 1e-9);
        assert!((rb[(4, 0)] - 1.5).abs() < 1e-9);
        assert!((rb[(4, 4)] - 7.3).abs() < 1e-12);
        assert!((rb - rb.transpose()).norm() < 1e-15);
    }

    #[test]
    fn derived_inertia_reproduces_the_papers_value() {
        let m = Model::new(Config::paper_literal()).unwrap();
        let mut c = Config::paper_literal();
        c.hull.inertia_kg_m2 = None;
        let derived = Model::new(c).unwrap();
        assert!(
            (derived.physics.hull.rigid_inertia[(4, 4)] - m.physics.hull.rigid_inertia[(4, 4)])
                .abs()
                < 0.01
        );
    }

    #[test]
    fn fixed_inertia_has_the_block_structure_the_solve_assumes() {
        for config in [Config::calibrated(), Config::paper_literal()] {
            let hull = Model::new(config).unwrap().physics.hull;
            let s = skew(&hull.fixed_first_moment);
            let mut rebuilt = Matrix6::zeros();
            for k in 0..3 {
                rebuilt[(k, k)] = 1.0 / hull.linear_inertia_inverse[k];
            }
            rebuilt.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-s));
            rebuilt.fixed_view_mut::<3, 3>(3, 0).copy_from(&s);
            rebuilt
                .fixed_view_mut::<3, 3>(3, 3)
                .copy_from(&hull.fixed_rotational);
            let err = (rebuilt - hull.fixed_vehicle_inertia).norm();
            assert!(err < 1e-12 * hull.fixed_vehicle_inertia.norm(), "{err}");
        }
    }

    #[test]
    fn wing_inertia_polynomials_equal_the_general_transforms() {
        let model = Model::new(Config::calibrated()).unwrap();
        for wing in &model.physics.wings {
            for q in [-1.3, -0.4, 0.0, 0.2, 0.7, 1.2, 3.0] {
                let frame = Transform::about_y(q, wing.hinge);
                let moved = wing.body.to_parent(&frame);
                let (first, rotational, coupling) = wing.inertia_in_body.at(frame.sin, frame.cos);
                assert!((first - moved.com * moved.mass).norm() < 1e-15);
                assert!((rotational - moved.rotational_at_origin()).norm() < 1e-14);
                let f = frame.force_to_parent(&wing.inertia.column(JOINT_AXIS).into_owned());
                assert!((coupling - f).norm() < 1e-14);
            }
        }
    }

    #[test]
    fn wings_mirror_and_hinge_at_leading_edge() {
        let m = Model::new(Config::calibrated()).unwrap();
        assert_eq!(m.physics.wings[0].hinge.y, -m.physics.wings[1].hinge.y);
        assert!((m.physics.wings[0].body.com.x + 0.1).abs() < 1e-15);
        assert!((m.physics.wings[0].pressure_centre.x + 0.05).abs() < 1e-15);
    }
}
