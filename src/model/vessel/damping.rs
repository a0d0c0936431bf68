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
    /// Station positions along the hull, m (from CO, x forward).
    station_x_m: Vec<f64>,
    /// 1/2 rho T Cd_2D dx of each station, kg/m: its drag is weight |v_x| v_x.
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

/// Lift and drag of a slender hull at an angle of attack in the vertical plane, the hull
/// taken as a low-aspect-ratio wing (R. W. Beard and T. W. McLain, Small Unmanned
/// Aircraft, Princeton 2012, Section 4.2; applied to AUV hulls in Fossen 2021, Section 8.4.2):
/// alpha = atan2(w_r, u_r), U_r = |[u_r, v_r, w_r]|,
/// C_L = C_L_alpha alpha with C_L_alpha = pi AR / (1 + sqrt(1 + (AR/2)^2)), AR = b^2 / S,
/// C_D = C_D0 + C_L^2 / (pi e AR) (parasitic plus induced drag, e the Oswald efficiency),
/// drag 1/2 rho U_r^2 S C_D against the flow, lift 1/2 rho U_r^2 S C_L normal to it in the
/// x-z plane, both at CO: X = -cos(alpha) F_D + sin(alpha) F_L, Z = -sin(alpha) F_D - cos(alpha) F_L.
/// Linear lift, no stall: meant for the small angles of attack of a vehicle in transit.
#[derive(Clone, Debug, PartialEq)]
pub struct HullLiftDrag {
    /// 1/2 rho S, kg/m.
    half_rho_area: f64,
    pub cd_0: f64,
    pub cl_alpha_per_rad: f64,
    /// 1 / (pi e AR).
    induced_drag_factor: f64,
}

impl HullLiftDrag {
    /// A hull of span (diameter) `span_m` and reference area `area_m2`; `cl_alpha_per_rad`
    /// overrides Beard and McLain's slope for the aspect ratio.
    pub fn new(
        water_density_kg_m3: f64,
        span_m: f64,
        area_m2: f64,
        cd_0: f64,
        oswald_efficiency: f64,
        cl_alpha_per_rad: Option<f64>,
    ) -> Self {
        let aspect_ratio = span_m * span_m / area_m2;
        let cl_alpha = cl_alpha_per_rad.unwrap_or_else(|| {
            std::f64::consts::PI * aspect_ratio
                / (1.0 + (1.0 + (0.5 * aspect_ratio).powi(2)).sqrt())
        });
        Self {
            half_rho_area: 0.5 * water_density_kg_m3 * area_m2,
            cd_0,
            cl_alpha_per_rad: cl_alpha,
            induced_drag_factor: 1.0 / (std::f64::consts::PI * oswald_efficiency * aspect_ratio),
        }
    }

    /// The load [X, 0, Z, 0, 0, 0] on the craft in the relative flow `nu_r`, N.
    #[inline]
    pub fn force(&self, nu_r: &Vector6) -> Vector6 {
        let (u, v, w) = (nu_r[0], nu_r[1], nu_r[2]);
        let q = self.half_rho_area * (u * u + v * v + w * w);
        let alpha = w.atan2(u);
        let cl = self.cl_alpha_per_rad * alpha;
        let (lift, drag) = (q * cl, q * (self.cd_0 + cl * cl * self.induced_drag_factor));
        // sin and cos of alpha from the flow itself (cheaper than sin_cos).
        let uw = (u * u + w * w).sqrt();
        let (s, c) = if uw > 0.0 {
            (w / uw, u / uw)
        } else {
            (0.0, 1.0)
        };
        Vector6::new(
            -c * drag + s * lift,
            0.0,
            -s * drag - c * lift,
            0.0,
            0.0,
            0.0,
        )
    }
}

/// Linear damping that fades with the relative speed, as a slender vehicle's does once its
/// quadratic drag and lift take over (Fossen 2021, Section 8.4.2: D_ii exp(-k U_r)):
/// D(U_r) = S D S with S = diag(s_i), s_i = exp(-k U_r / 2) for the faded DOFs and 1
/// otherwise, so a diagonal D_ii becomes D_ii exp(-k U_r) and any dissipative D stays so.
#[derive(Clone, Debug, PartialEq)]
pub struct LinearSpeedFade {
    /// k, s/m.
    pub rate_s_per_m: f64,
    /// Which of the six DOFs fade.
    pub dofs: [bool; 6],
}

/// D(nu_r) nu_r = D_lin(U_r) nu_r + diag(d_quad) |nu_r| nu_r - cross-flow drag - hull lift and drag.
#[derive(Clone, Debug, PartialEq)]
pub struct Damping {
    /// Linear damping matrix D (positive: the load is -D nu_r).
    pub linear: Matrix6,
    /// Quadratic coefficients d_i >= 0: the load is -d_i |nu_r,i| nu_r,i (d_i = -X_|u|u, ...).
    pub quadratic: Vector6,
    pub cross_flow: Option<CrossFlowDrag>,
    /// The fade of `linear` with U_r (none: constant).
    pub linear_fade: Option<LinearSpeedFade>,
    pub hull_lift_drag: Option<HullLiftDrag>,
}

impl Damping {
    pub fn none() -> Self {
        Self {
            linear: Matrix6::zeros(),
            quadratic: Vector6::zeros(),
            cross_flow: None,
            linear_fade: None,
            hull_lift_drag: None,
        }
    }

    /// The damping load -D(nu_r) nu_r on the craft, BODY, N and N m.
    #[inline]
    pub fn load(&self, nu_r: &Vector6) -> Vector6 {
        let mut tau = match &self.linear_fade {
            None => -(self.linear * nu_r),
            Some(fade) => {
                let u_r = (nu_r[0] * nu_r[0] + nu_r[1] * nu_r[1] + nu_r[2] * nu_r[2]).sqrt();
                let s_faded = (-0.5 * fade.rate_s_per_m * u_r).exp();
                let s = Vector6::from_fn(|i, _| if fade.dofs[i] { s_faded } else { 1.0 });
                -(self.linear * nu_r.component_mul(&s)).component_mul(&s)
            }
        };
        for i in 0..6 {
            tau[i] -= self.quadratic[i] * nu_r[i].abs() * nu_r[i];
        }
        if let Some(cf) = &self.cross_flow {
            tau += cf.force(nu_r);
        }
        if let Some(hull) = &self.hull_lift_drag {
            tau += hull.force(nu_r);
        }
        tau
    }
}
