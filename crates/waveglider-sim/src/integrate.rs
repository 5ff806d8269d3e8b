//! Fixed-step integration. Classical fourth-order Runge–Kutta (RK4): four derivative
//! evaluations per step, local error O(h⁵).

use nalgebra::SVector;

/// One RK4 step of y' = f(t, y) from (t, y) over h. Returns None if any stage fails.
#[inline]
pub fn rk4<const N: usize>(
    t: f64,
    y: &SVector<f64, N>,
    h: f64,
    mut f: impl FnMut(f64, &SVector<f64, N>) -> Option<SVector<f64, N>>,
) -> Option<SVector<f64, N>> {
    let half = 0.5 * h;
    let k1 = f(t, y)?;
    let k2 = f(t + half, &(y + k1 * half))?;
    let k3 = f(t + half, &(y + k2 * half))?;
    let k4 = f(t + h, &(y + k3 * h))?;
    Some(y + (k1 + (k2 + k3) * 2.0 + k4) * (h / 6.0))
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector2;

    #[test]
    fn harmonic_oscillator_error_is_fourth_order() {
        let run = |h: f64| {
            let mut y = Vector2::new(1.0, 0.0);
            let n = (1.0 / h).round() as usize;
            for i in 0..n {
                y = rk4(i as f64 * h, &y, h, |_, y| Some(Vector2::new(y[1], -y[0]))).unwrap();
            }
            (y[0] - 1f64.cos()).abs()
        };
        let ratio = run(0.01) / run(0.005);
        assert!((ratio - 16.0).abs() < 1.0, "{ratio}");
    }
}
