//! Hull hydrostatics and damping (paper §II-F, II-G).
//!
//! **Closed form (default, the paper's "wave locally constant" model).** The hull is the
//! ellipsoid x²/a² + y²/b² + z²/c² ≤ 1 in body axes; the water is the half-space below a
//! horizontal plane. In body axes the wet part is {x : n·x > d} with n = Rᵀ e_z (inertial
//! "down" in body axes) and d = h − z_hull. The affine map x = S u, S = diag(a, b, c), takes
//! the ellipsoid to the unit ball and the plane to the plane (S n)·u > d, at distance
//! s = d/|S n| from the centre. The spherical cap of height H = 1 − s has volume
//! π H² (3 − H)/3 and centroid 3(2 − H)²/(4(3 − H)) from the centre along the plane normal;
//! mapping back multiplies the volume by abc and the centroid by S. Cost: one sqrt, no loop.
//!
//! **Sliced model (test oracle, and the `strip` option).** The hull is cut into slices along
//! x_B; each elliptic section is cut exactly by its water line (a circular segment after the
//! same affine map) and the slices are summed by the midpoint rule. With one plane for every
//! slice it converges to the closed form as the slices are refined; with the wave height at
//! each slice's own position it is strip theory.

use nalgebra::{Matrix3, Vector3, Vector6};

use crate::simd::{Lane, Select, if_else};

/// Submerged volume and its centroid.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hydrostatics<T: Lane = f64> {
    /// V_sub, submerged volume (m³).
    pub volume: T,
    /// r_B, centre of buoyancy in the body frame (m); the body origin when nothing is wet.
    pub centroid: Vector3<T>,
}

impl<T: Lane> Hydrostatics<T> {
    /// Nothing wet.
    #[inline(always)]
    pub fn dry() -> Self {
        Hydrostatics {
            volume: T::zero(),
            centroid: crate::simd::zeros(),
        }
    }
}

impl Hydrostatics {
    const DRY: Hydrostatics = Hydrostatics {
        volume: 0.0,
        centroid: Vector3::new(0.0, 0.0, 0.0),
    };
}

impl<T: Lane> Select<T> for Hydrostatics<T> {
    #[inline(always)]
    fn select(m: T::Mask, a: Self, b: Self) -> Self {
        Hydrostatics {
            volume: T::select(m, a.volume, b.volume),
            centroid: Select::select(m, a.centroid, b.centroid),
        }
    }
}

/// Exact ellipsoid/plane cut. `down_in_body` = Rᵀ e_z (unit), `depth_of_surface` = h − z_hull
/// (m, NED: positive when the surface is below the hull centre).
#[inline(always)]
pub fn ellipsoid_below_plane<T: Lane>(
    semi_axes: &Vector3<T>,
    down_in_body: &Vector3<T>,
    depth_of_surface: T,
) -> Hydrostatics<T> {
    let m = semi_axes.component_mul(down_in_body);
    // |m| as nalgebra's `norm` computes it (0 + the dot product, then the root).
    let mu = (T::zero() + crate::simd::dot(&m, &m)).sqrt();
    let s = depth_of_surface / mu;
    let c = T::splat;
    if_else(
        s.ge(c(1.0)),
        Hydrostatics::dry,
        #[inline(always)]
        || {
            let h = (c(1.0) - s).min(c(2.0));
            let unit_volume = c(std::f64::consts::PI) * h * h * (c(3.0) - h) / c(3.0);
            let centroid_distance = c(3.0) * (c(2.0) - h) * (c(2.0) - h) / (c(4.0) * (c(3.0) - h));
            let volume = semi_axes.x * semi_axes.y * semi_axes.z * unit_volume;
            let centroid = semi_axes.component_mul(&m) * (centroid_distance / mu);
            Hydrostatics { volume, centroid }
        },
    )
}

/// Area and centroid of the part of the ellipse y²/B² + z²/C² ≤ 1 where
/// n_y y + n_z z > e. Returns (area, centroid y, centroid z).
fn ellipse_segment(big_b: f64, big_c: f64, ny: f64, nz: f64, e: f64) -> (f64, f64, f64) {
    let (my, mz) = (ny * big_b, nz * big_c);
    let mu = (my * my + mz * mz).sqrt();
    let full_area = std::f64::consts::PI * big_b * big_c;
    if mu < 1e-14 * (big_b + big_c) {
        // The water line is parallel to the section: all or nothing.
        return if e < 0.0 {
            (full_area, 0.0, 0.0)
        } else {
            (0.0, 0.0, 0.0)
        };
    }
    let s = e / mu;
    if s >= 1.0 {
        return (0.0, 0.0, 0.0);
    }
    if s <= -1.0 {
        return (full_area, 0.0, 0.0);
    }
    let root = (1.0 - s * s).sqrt();
    let unit_area = s.acos() - s * root;
    let distance = 2.0 / 3.0 * root * root * root / unit_area;
    let area = big_b * big_c * unit_area;
    (area, big_b * my / mu * distance, big_c * mz / mu * distance)
}

/// Midpoint-rule slicing of the ellipsoid along x_B. `depth_at(x_slice)` gives d = h − z_hull
/// for the slice at body abscissa x_slice (a constant for the plane model).
pub fn ellipsoid_sliced(
    semi_axes: &Vector3<f64>,
    down_in_body: &Vector3<f64>,
    slices: usize,
    mut depth_at: impl FnMut(f64) -> f64,
) -> Hydrostatics {
    let (a, b, c) = (semi_axes.x, semi_axes.y, semi_axes.z);
    let width = 2.0 * a / slices as f64;
    let mut volume = 0.0;
    let mut moment = Vector3::zeros();
    for j in 0..slices {
        let x = -a + (j as f64 + 0.5) * width;
        let radius2 = 1.0 - (x / a) * (x / a);
        let radius = radius2.max(0.0).sqrt();
        let e = depth_at(x) - down_in_body.x * x;
        let (area, y_c, z_c) =
            ellipse_segment(b * radius, c * radius, down_in_body.y, down_in_body.z, e);
        let dv = area * width;
        volume += dv;
        moment += Vector3::new(x, y_c, z_c) * dv;
    }
    if volume <= 0.0 {
        return Hydrostatics::DRY;
    }
    Hydrostatics {
        volume,
        centroid: moment / volume,
    }
}

/// Strip buoyancy: each slice cut by the wave height at its own inertial position, where
/// `surface(x, y)` is the surface's height h (NED z) at the inertial point (x, y) (the
/// sea's height at the time of the evaluation).
pub fn ellipsoid_strips(
    semi_axes: &Vector3<f64>,
    rotation: &Matrix3<f64>,
    position: &Vector3<f64>,
    surface: impl Fn(f64, f64) -> f64,
    slices: usize,
) -> Hydrostatics {
    let down_in_body = rotation.row(2).transpose();
    let forward = rotation.column(0).into_owned();
    ellipsoid_sliced(semi_axes, &down_in_body, slices, |x| {
        let p = position + forward * x;
        surface(p.x, p.y) - position.z
    })
}

/// Submerged volume (m³) and centre of buoyancy (inertial NED, m) of an ellipsoid hull at
/// `position` (NED) with body-to-inertial `rotation`, under a horizontal water plane at
/// z = `surface_z`. The centre is the hull position when nothing is wet.
pub fn pose_hydrostatics(
    semi_axes: &Vector3<f64>,
    position: &Vector3<f64>,
    rotation: &Matrix3<f64>,
    surface_z: f64,
) -> (f64, Vector3<f64>) {
    let down = rotation.row(2).transpose();
    let h = ellipsoid_below_plane(semi_axes, &down, surface_z - position.z);
    (h.volume, position + rotation * h.centroid)
}

/// Hull damping wrench (eq. 9), in the body frame, Fossen order [force; moment]:
/// −α (D_l ν_r + D_q |ν_r| ν_r), α = V_sub / V_dry.
#[inline(always)]
pub fn damping<T: Lane>(
    linear: &Vector6<T>,
    quadratic: &Vector6<T>,
    relative_twist: &Vector6<T>,
    wet_fraction: T,
) -> Vector6<T> {
    let mut out = crate::simd::zeros();
    for i in 0..6 {
        let v = relative_twist[i];
        out[i] = -wet_fraction * (linear[i] * v + quadratic[i] * v.abs() * v);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn axes() -> Vector3<f64> {
        Vector3::new(1.1, 0.08, 0.08)
    }

    fn dry_volume() -> f64 {
        4.0 / 3.0 * std::f64::consts::PI * 1.1 * 0.08 * 0.08
    }

    #[test]
    fn level_hull_half_submerged_has_half_volume_and_centroid_below() {
        let h = ellipsoid_below_plane(&axes(), &Vector3::z(), 0.0);
        assert!((h.volume / dry_volume() - 0.5).abs() < 1e-12);
        // Half ellipsoid centroid: 3c/8 below the centre.
        assert!((h.centroid.z - 3.0 * 0.08 / 8.0).abs() < 1e-12);
        assert!(h.centroid.x.abs() < 1e-15 && h.centroid.y.abs() < 1e-15);
    }

    #[test]
    fn fully_wet_and_fully_dry() {
        let wet = ellipsoid_below_plane(&axes(), &Vector3::z(), -1.0);
        assert!((wet.volume - dry_volume()).abs() < 1e-15);
        assert!(wet.centroid.norm() < 1e-15);
        let dry = ellipsoid_below_plane(&axes(), &Vector3::z(), 1.0);
        assert_eq!(dry.volume, 0.0);
    }

    #[test]
    fn sliced_oracle_converges_to_closed_form_on_tilted_poses() {
        let n = Vector3::new(0.3, -0.2, 0.9).normalize();
        for d in [-0.2, -0.05, 0.0, 0.03, 0.1] {
            let exact = ellipsoid_below_plane(&axes(), &n, d);
            let mut last_err = f64::INFINITY;
            for slices in [50, 200, 800, 3200] {
                let s = ellipsoid_sliced(&axes(), &n, slices, |_| d);
                let err = (s.volume - exact.volume).abs() / dry_volume();
                assert!(
                    err <= last_err * 1.0001 + 1e-15,
                    "d={d} slices={slices} {err}"
                );
                last_err = err;
                if slices == 3200 {
                    assert!(err < 1e-5, "d={d}: {err}");
                    if exact.volume > 1e-4 * dry_volume() {
                        assert!((s.centroid - exact.centroid).norm() < 1e-4, "d={d}");
                    }
                }
            }
        }
    }

    #[test]
    fn damping_opposes_motion_and_scales_with_wet_fraction() {
        let dl = Vector6::from_row_slice(&[2.5, 15.0, 15.0, 5.0, 10.0, 10.0]);
        let dq = Vector6::from_row_slice(&[25.0, 325.0, 325.0, 10.0, 40.0, 40.0]);
        let v = Vector6::from_row_slice(&[0.1, -0.2, 0.3, -0.4, 0.5, -0.6]);
        let full = damping(&dl, &dq, &v, 1.0);
        let half = damping(&dl, &dq, &v, 0.5);
        for i in 0..6 {
            assert!(full[i] * v[i] < 0.0);
            assert!((half[i] - 0.5 * full[i]).abs() < 1e-15);
        }
        assert!((full[0] + 2.5 * 0.1 + 25.0 * 0.01).abs() < 1e-12);
    }
}
