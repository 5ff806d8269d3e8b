//! Lift and drag coefficient tables and the wing's hydrodynamic force (paper §II-E).
//!
//! Tables: Sheldahl & Klimas (1981), SAND80-2114, Re = 160 000, α = 0…180°: C_L from NACA 0012,
//! C_D from NACA 0015 (the paper's Figs. 3–4). Both are resampled once onto a uniform 1° grid;
//! because every source node lies on an integer degree, the resampled piecewise-linear table is
//! the same function as linear interpolation of the source. Extended to (−180°, 180°] by
//! symmetry (C_L odd, C_D even). The NACA 0012 table stalls abruptly between 9° and 10°; it is
//! used as published (no smoothing).
//!
//! Force (eqs. 7–8) with v the water velocity relative to the centre of pressure, projected on
//! the chord-normal plane, in wing axes (x toward the leading edge, z toward the pressure side
//! of positive α): α = atan2(v_z, −v_x); drag ½ρ S C_D |v| v along the flow; lift
//! ½ρ S C_L |v|² normal to it, on the unit vector (sin α, cos α) in the (x, z) plane, so that
//! positive C_L pushes toward +z for small positive α and the reversed-flow half of the table
//! (C_L < 0 between 90° and 180°) keeps the physical sign. Cost: one atan2
//! ([`crate::trig::atan2`]), one sqrt.

use nalgebra::Vector3;

use crate::simd::{Lane, Lane4, Pack, Select, if_else};

const LIFT_CSV: &str = include_str!("../data/naca0012_re160k.csv");
const DRAG_CSV: &str = include_str!("../data/naca0015_re160k.csv");

/// A coefficient sampled every degree over 0…180°.
#[derive(Debug, Clone, PartialEq)]
pub struct CoefficientTable {
    values: [f64; 181],
}

/// Which column of a Sheldahl CSV (alpha_deg, cl, cd) to read.
#[derive(Debug, Clone, Copy)]
enum Column {
    Lift = 1,
    Drag = 2,
}

impl CoefficientTable {
    fn from_csv(text: &str, column: Column) -> Self {
        let mut nodes: Vec<(f64, f64)> = text
            .lines()
            .skip(1)
            .filter(|l| !l.trim().is_empty())
            .map(|line| {
                let cells: Vec<f64> = line
                    .split(',')
                    .map(|c| c.trim().parse().expect("foil tables are numeric"))
                    .collect();
                (cells[0], cells[column as usize])
            })
            .collect();
        nodes.sort_by(|a, b| a.0.total_cmp(&b.0));
        let mut values = [0.0; 181];
        for (deg, slot) in values.iter_mut().enumerate() {
            *slot = interpolate(&nodes, deg as f64);
        }
        CoefficientTable { values }
    }

    /// The coefficient at |α| = `alpha_abs` radians, 0 ≤ α ≤ π, linearly interpolated.
    #[inline(always)]
    pub fn at_abs(&self, alpha_abs: f64) -> f64 {
        self.at(GridPoint::of(alpha_abs))
    }

    #[inline(always)]
    fn at(&self, p: GridPoint) -> f64 {
        self.values[p.index] + p.fraction * (self.values[p.index + 1] - self.values[p.index])
    }
}

/// Where |α| falls on the 1° grid: the cell and the fraction across it (shared by the lift
/// and drag lookups).
#[derive(Debug, Clone, Copy)]
struct GridPoint {
    index: usize,
    fraction: f64,
}

impl GridPoint {
    #[inline(always)]
    fn of(alpha_abs: f64) -> Self {
        let deg = alpha_abs.to_degrees().clamp(0.0, 180.0);
        let index = (deg as usize).min(179);
        GridPoint {
            index,
            fraction: deg - index as f64,
        }
    }
}

fn interpolate(nodes: &[(f64, f64)], x: f64) -> f64 {
    let j = nodes
        .windows(2)
        .position(|w| x >= w[0].0 && x <= w[1].0)
        .expect("foil tables span 0..180 degrees");
    let (x0, y0) = nodes[j];
    let (x1, y1) = nodes[j + 1];
    y0 + (x - x0) / (x1 - x0) * (y1 - y0)
}

/// The two coefficient tables, built once per process from the embedded data.
#[derive(Debug, PartialEq)]
pub struct FoilTables {
    lift: CoefficientTable,
    drag: CoefficientTable,
}

fn tables() -> &'static FoilTables {
    static TABLES: std::sync::OnceLock<FoilTables> = std::sync::OnceLock::new();
    TABLES.get_or_init(|| FoilTables {
        lift: CoefficientTable::from_csv(LIFT_CSV, Column::Lift),
        drag: CoefficientTable::from_csv(DRAG_CSV, Column::Drag),
    })
}

/// The lift (NACA 0012) and drag (NACA 0015) tables of the paper, with a factor on each, for
/// one env or per lane of a pack.
#[derive(Debug, Clone, PartialEq)]
pub struct Foil<T: Lane = f64> {
    tables: &'static FoilTables,
    /// Factors on C_L and C_D (1 by default; domain randomisation changes them in place).
    scales: [T; 2],
}

impl Default for Foil {
    fn default() -> Self {
        Foil {
            tables: tables(),
            scales: [1.0, 1.0],
        }
    }
}

// By hand, not by `pack_fields!`: the tables are the process's one pair (nothing to compare;
// any two foils can share a pack).
impl Pack for Foil {
    type Packed<L: Lane4> = Foil<L>;
    fn pack<L: Lane4>(l: [&Self; 4]) -> Foil<L> {
        Foil {
            tables: l[0].tables,
            scales: Pack::pack(l.map(|f| &f.scales)),
        }
    }
}

/// The hydrodynamic force on one wing, in wing axes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FoilForce<T: Lane = f64> {
    /// Force on the wing (N), wing axes.
    pub force: Vector3<T>,
    /// α, angle of attack (rad), in (−π, π].
    pub angle_of_attack: T,
    /// Signed lift ½ρ S C_L |v|² (N).
    pub lift: T,
    /// Drag ½ρ S C_D |v|² (N), ≥ 0.
    pub drag: T,
}

impl<T: Lane> Default for FoilForce<T> {
    fn default() -> Self {
        FoilForce {
            force: crate::simd::zeros(),
            angle_of_attack: T::zero(),
            lift: T::zero(),
            drag: T::zero(),
        }
    }
}

impl<T: Lane> Select<T> for FoilForce<T> {
    #[inline(always)]
    fn select(m: T::Mask, a: Self, b: Self) -> Self {
        FoilForce {
            force: Select::select(m, a.force, b.force),
            angle_of_attack: T::select(m, a.angle_of_attack, b.angle_of_attack),
            lift: T::select(m, a.lift, b.lift),
            drag: T::select(m, a.drag, b.drag),
        }
    }
}

impl Foil {
    /// Sets the factors on the lift and drag coefficients (both 1 for the tables as given).
    pub fn set_scales(&mut self, lift: f64, drag: f64) {
        self.scales = [lift, drag];
    }
}

impl<T: Lane> Foil<T> {
    /// (C_L, C_D) at a signed angle of attack α ∈ (−π, π] (rad). The table lookup is a
    /// gather: lane by lane.
    #[inline(always)]
    pub fn coefficients(&self, alpha: T) -> (T, T) {
        // One grid point per lane for both tables.
        let (lift, drag) = T::from_lane_pairs(|l| {
            let p = GridPoint::of(alpha.lane(l).abs());
            (self.tables.lift.at(p), self.tables.drag.at(p))
        });
        // × 1 (the default scales) is exact: the nominal tables' values, bit for bit.
        let cl = lift * self.scales[0];
        (
            T::select(alpha.lt(T::zero()), -cl, cl),
            drag * self.scales[1],
        )
    }

    /// Force of the water flowing at `relative_velocity` (wing axes; spanwise part ignored)
    /// on a foil of area `area` in water of density `density`.
    #[inline(always)]
    pub fn force(&self, relative_velocity: &Vector3<T>, area: T, density: T) -> FoilForce<T> {
        let (vx, vz) = (relative_velocity.x, relative_velocity.z);
        let speed2 = vx * vx + vz * vz;
        let still = speed2.lt(T::splat(1e-24)) | area.eq_mask(T::zero());
        if_else(
            still,
            FoilForce::default,
            #[inline(always)]
            || {
                let speed = speed2.sqrt();
                let alpha = vz.atan2(-vx);
                let (cl, cd) = self.coefficients(alpha);
                let q = T::splat(0.5) * density * area;
                FoilForce {
                    force: Vector3::new(
                        q * speed * (cd * vx + cl * vz),
                        T::zero(),
                        q * speed * (cd * vz - cl * vx),
                    ),
                    angle_of_attack: alpha,
                    lift: q * cl * speed2,
                    drag: q * cd * speed2,
                }
            },
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tables_hit_the_published_nodes() {
        let f = Foil::default();
        let at = |deg: f64| f.coefficients(deg.to_radians());
        assert!((at(9.0).0 - 0.8527).abs() < 1e-12);
        assert!((at(10.0).0 - 0.1325).abs() < 1e-12);
        assert!((at(45.0).1 - 1.075).abs() < 1e-12);
        // Between the 5° nodes: linear.
        assert!((at(32.5).0 - 0.5 * (0.915 + 1.02)).abs() < 1e-12);
        assert!((at(180.0).1 - 0.025).abs() < 1e-12);
    }

    #[test]
    fn lift_is_odd_and_drag_even() {
        let f = Foil::default();
        for deg in [3.0, 17.5, 60.0, 135.0, 171.0] {
            let (lp, dp) = f.coefficients(f64::to_radians(deg));
            let (ln, dn) = f.coefficients(-f64::to_radians(deg));
            assert_eq!(lp, -ln);
            assert_eq!(dp, dn);
        }
    }

    #[test]
    fn drag_is_along_the_flow_and_lift_normal_to_it() {
        let f = Foil::default();
        let v = Vector3::new(-1.0, 0.3, 0.25); // mostly head-on, a little from below
        let out = f.force(&v, 0.09, 1025.0);
        let flow = Vector3::new(v.x, 0.0, v.z).normalize();
        let along = out.force.dot(&flow);
        let normal = out.force - flow * along;
        assert!((along - out.drag).abs() < 1e-9);
        assert!((normal.norm() - out.lift.abs()).abs() < 1e-9);
        // Small positive α (flow toward +z): lift pushes toward +z.
        assert!(out.angle_of_attack > 0.0 && normal.z > 0.0);
        assert!(out.force.y == 0.0);
    }

    #[test]
    fn reversed_flow_keeps_the_physical_sign() {
        // Flow from the trailing edge, toward +z: the wing is pushed toward +z.
        let f = Foil::default();
        let out = f.force(&Vector3::new(1.0, 0.0, 0.18), 0.09, 1025.0);
        let flow = Vector3::new(1.0, 0.0, 0.18).normalize();
        let normal = out.force - flow * out.force.dot(&flow);
        assert!(normal.z > 0.0);
    }
}
