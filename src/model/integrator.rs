//! Fixed-step explicit integrators over a fixed-size state (no allocation).
//!

use nalgebra::SVector;

/// Where inside the step a derivative is evaluated: t, t + h/2 or t + h. Inputs that
/// evolve in closed form over the step (shaft speeds, azimuth angles) use it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stage {
    Start,
    Mid,
    End,
}

impl Stage {
    /// The time offset of the stage in a step of `h` seconds.
    #[inline]
    pub fn offset_s(self, h: f64) -> f64 {
        match self {
            Stage::Start => 0.0,
            Stage::Mid => 0.5 * h,
            Stage::End => h,
        }
    }
}

/// The integration scheme.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Method {
    /// Classical 4th-order Runge-Kutta (4 derivative evaluations per step).
    #[default]
    Rk4,
    /// Forward Euler (1 evaluation; first order, for comparisons only).
    Euler,
}

/// One step of `method`; returns x(t + h) and the step's mean derivative (x(t+h) - x(t))/h.
#[inline]
pub fn step<const N: usize, F>(
    method: Method,
    x: &SVector<f64, N>,
    h: f64,
    f: F,
) -> (SVector<f64, N>, SVector<f64, N>)
where
    F: FnMut(Stage, &SVector<f64, N>) -> SVector<f64, N>,
{
    match method {
        Method::Rk4 => rk4(x, h, f),
        Method::Euler => euler(x, h, f),
    }
}

/// Classical RK4.
#[inline]
pub fn rk4<const N: usize, F>(
    x: &SVector<f64, N>,
    h: f64,
    mut f: F,
) -> (SVector<f64, N>, SVector<f64, N>)
where
    F: FnMut(Stage, &SVector<f64, N>) -> SVector<f64, N>,
{
    let k1 = f(Stage::Start, x);
    let k2 = f(Stage::Mid, &(x + k1 * (0.5 * h)));
    let k3 = f(Stage::Mid, &(x + k2 * (0.5 * h)));
    let k4 = f(Stage::End, &(x + k3 * h));
    let slope = (k1 + (k2 + k3) * 2.0 + k4) * (1.0 / 6.0);
    (x + slope * h, slope)
}

/// Forward Euler.
#[inline]
pub fn euler<const N: usize, F>(
    x: &SVector<f64, N>,
    h: f64,
    mut f: F,
) -> (SVector<f64, N>, SVector<f64, N>)
where
    F: FnMut(Stage, &SVector<f64, N>) -> SVector<f64, N>,
{
    let k1 = f(Stage::Start, x);
    (x + k1 * h, k1)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rk4_is_fourth_order_on_a_harmonic_oscillator() {
        // x'' = -x from (1, 0): error at t = 1 must fall by ~16x when h halves.
        let err = |n: usize| {
            let h = 1.0 / n as f64;
            let mut x = SVector::<f64, 2>::new(1.0, 0.0);
            for _ in 0..n {
                x = rk4(&x, h, |_, y| SVector::<f64, 2>::new(y[1], -y[0])).0;
            }
            (x[0] - 1f64.cos()).abs()
        };
        let ratio = err(10) / err(20);
        assert!((ratio - 16.0).abs() < 1.0, "ratio {ratio}");
    }
}
