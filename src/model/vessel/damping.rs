//! Hydrodynamic damping D(nu_r) nu_r: linear 6x6, diagonal quadratic terms and
//! cross-flow drag by strip theory (Fossen 2021, Section 6.7; Hoerner 1965).

use crate::model::{Matrix6, Vector6};

/// Hoerner's 2-D cross-flow drag coefficient of a hull section against B/(2T):
/// points digitised from Hoerner (1965), "Fluid-Dynamic Drag", as tabulated in
/// Fossen's Python Vehicle Simulator (gnc.Hoerner). Linear interpolation, clamped.
const HOERNER_B_OVER_2T: [f64; 20] = [
    0.0109, 0.1766, 0.3530, 0.4519, 0.4728, 0.4929, 0.4933, 0.5585, 0.6464, 0.8336, 0.9880, 1.3081,
    1.6392, 1.8600, 2.3129, 2.6000, 3.0088, 3.4508, 3.7379, 4.0031,
];
const HOERNER_CD: [f64; 20] = [
    1.9661, 1.9657, 1.8976, 1.7872, 1.5837, 1.2786, 1.2108, 1.0836, 0.9986, 0.8796, 0.8284, 0.7599,
    0.6914, 0.6571, 0.6307, 0.5962, 0.5868, 0.5859, 0.5599, 0.5593,
];

/// Hoerner's 2-D drag coefficient for a section of beam `beam_m` and draft `draft_m`.
pub fn hoerner_cd_2d(beam_m: f64, draft_m: f64) -> f64 {
    interp_clamped(&HOERNER_B_OVER_2T, &HOERNER_CD, beam_m / (2.0 * draft_m))
}

/// Linear interpolation in a table with increasing `xs`, clamped at the ends.
pub fn interp_clamped(xs: &[f64], ys: &[f64], x: f64) -> f64 {
    let n = xs.len();
    if x <= xs[0] {
        return ys[0];
    }
    if x >= xs[n - 1] {
        return ys[n - 1];
    }
    let i = xs.partition_point(|&xi| xi <= x).clamp(1, n - 1);
    let (x0, x1, y0, y1) = (xs[i - 1], xs[i], ys[i - 1], ys[i]);
    y0 + (y1 - y0) * (x - x0) / (x1 - x0)
}

/// How the strip integral over the length is sampled.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum StripRule {
    /// n strips of width L/n evaluated at their centres: the strip-theory integral.
    #[default]
    Midpoint,
    /// n + 1 stations x_i = -L/2 + i L/n, each weighted L/n, as PVS's crossFlowDrag
    /// does; it weighs the ends by L/(2n) more than the trapezoid rule.
    PvsStations,
}

/// Cross-flow drag in sway and yaw:
/// Y = -1/2 rho T Cd_2D int |v_r + x r| (v_r + x r) dx, N = the same with an extra x.
#[derive(Clone, Debug, PartialEq)]
pub struct CrossFlowDrag {
    /// 1/2 rho T Cd_2D, kg/m^2... times dx: the weight of each station, kg/m.
    station_x_m: Vec<f64>,
    station_weight: Vec<f64>,
}

impl CrossFlowDrag {
    pub fn new(
        length_m: f64,
        draft_m: f64,
        cd_2d: f64,
        water_density_kg_m3: f64,
        strips: usize,
        rule: StripRule,
    ) -> Self {
        let n = strips.max(1);
        let dx = length_m / n as f64;
        let k = 0.5 * water_density_kg_m3 * draft_m * cd_2d * dx;
        let station_x_m: Vec<f64> = match rule {
            StripRule::Midpoint => (0..n)
                .map(|i| -0.5 * length_m + (i as f64 + 0.5) * dx)
                .collect(),
            StripRule::PvsStations => (0..=n).map(|i| -0.5 * length_m + i as f64 * dx).collect(),
        };
        let station_weight = vec![k; station_x_m.len()];
        Self {
            station_x_m,
            station_weight,
        }
    }

    /// The drag load [0, Y, 0, 0, 0, N] (a force on the craft, N and N m).
    #[inline]
    pub fn force(&self, nu_r: &Vector6) -> Vector6 {
        let (v, r) = (nu_r[1], nu_r[5]);
        let (mut y, mut n) = (0.0, 0.0);
        for (&x, &k) in self.station_x_m.iter().zip(&self.station_weight) {
            let vx = v + x * r;
            let f = k * vx.abs() * vx;
            y -= f;
            n -= x * f;
        }
        Vector6::new(0.0, y, 0.0, 0.0, 0.0, n)
    }
}

/// D(nu_r) nu_r = D_lin nu_r + diag(d_quad) |nu_r| nu_r - cross-flow drag.
#[derive(Clone, Debug, PartialEq)]
pub struct Damping {
    /// Linear damping matrix D (positive: the load is -D nu_r).
    pub linear: Matrix6,
    /// Quadratic coefficients d_i >= 0: the load is -d_i |nu_r,i| nu_r,i (d_i = -X_|u|u, ...).
    pub quadratic: Vector6,
    pub cross_flow: Option<CrossFlowDrag>,
}

impl Damping {
    pub fn none() -> Self {
        Self {
            linear: Matrix6::zeros(),
            quadratic: Vector6::zeros(),
            cross_flow: None,
        }
    }

    /// The damping load -D(nu_r) nu_r on the craft, BODY, N and N m.
    #[inline]
    pub fn load(&self, nu_r: &Vector6) -> Vector6 {
        let mut tau = -(self.linear * nu_r);
        for i in 0..6 {
            tau[i] -= self.quadratic[i] * nu_r[i].abs() * nu_r[i];
        }
        if let Some(cf) = &self.cross_flow {
            tau += cf.force(nu_r);
        }
        tau
    }
}
