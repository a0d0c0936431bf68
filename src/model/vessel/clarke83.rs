//! A ship's linear manoeuvring model from its main dimensions: D. Clarke, P. Gedling and
//! G. Hine, "The application of manoeuvring criteria in hull design using linear theory",
//! Trans. RINA 125 (1983) 45-68, regressions of rotating-arm and PMM model tests, in the
//! dimensional form of Fossen 2021 (Section 6.5 and Appendix D):
//! M nu_dot + N(U) nu = tau in surge, sway and yaw, N(U) the linear damping together with the
//! linearised Coriolis and centripetal terms at the speed U.

use crate::model::Matrix3;

/// Main dimensions of a displacement hull.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MainDimensions {
    /// Length between perpendiculars L, m.
    pub length_m: f64,
    /// Beam B, m.
    pub beam_m: f64,
    /// Draft T, m.
    pub draft_m: f64,
    /// Block coefficient C_b = displaced volume / (L B T).
    pub block_coefficient: f64,
}

/// The 3-DOF (surge, sway, yaw) matrices, about CO on the centreline at midships.
#[derive(Clone, Debug, PartialEq)]
pub struct Clarke83 {
    pub mass_kg: f64,
    /// Yaw moment of inertia about CO, m R66^2 + m x_g^2, kg m^2.
    pub inertia_z_kg_m2: f64,
    pub m_rb: Matrix3,
    /// Added mass, positive (-X_udot, ...); not symmetric: Clarke's Y_rdot and N_vdot differ.
    pub m_a: Matrix3,
    /// N(U), positive (-X_u, ...).
    pub n: Matrix3,
}

/// Clarke's model at speed `speed_mps` for a hull of `dims`, yaw radius of gyration
/// `r66_m`, CG at x = `x_g_m`, surge time constant `surge_time_constant_s` (X_u =
/// -(m - X_udot) / T_surge) and water density `rho`. Surge added mass is 0.1 m (Fossen's
/// estimate; Clarke's regressions are for sway and yaw).
pub fn clarke83(
    dims: &MainDimensions,
    speed_mps: f64,
    rho: f64,
    r66_m: f64,
    x_g_m: f64,
    surge_time_constant_s: f64,
) -> Clarke83 {
    let MainDimensions {
        length_m: l,
        beam_m: b,
        draft_m: t,
        block_coefficient: cb,
    } = *dims;
    let m = rho * cb * l * b * t;
    let iz = m * r66_m * r66_m + m * x_g_m * x_g_m;
    let m_rb = Matrix3::new(m, 0.0, 0.0, 0.0, m, m * x_g_m, 0.0, m * x_g_m, iz);

    // Nondimensional (prime) derivatives, scaled by pi (T/L)^2.
    let s = std::f64::consts::PI * (t / l).powi(2);
    let (b_l, b_t, t_l) = (b / l, b / t, t / l);
    let y_vdot = -s * (1.0 + 0.16 * cb * b_t - 5.1 * b_l * b_l);
    let y_rdot = -s * (0.67 * b_l - 0.0033 * b_t * b_t);
    let n_vdot = -s * (1.1 * b_l - 0.041 * b_t);
    let n_rdot = -s * (1.0 / 12.0 + 0.017 * cb * b_t - 0.33 * b_l);
    let y_v = -s * (1.0 + 0.4 * cb * b_t);
    let y_r = -s * (-0.5 + 2.2 * b_l - 0.08 * b_t);
    let n_v = -s * (0.5 + 2.4 * t_l);
    let n_r = -s * (0.25 + 0.039 * b_t - 0.56 * b_l);

    let x_udot = -0.1 * m;
    let x_u = -(m - x_udot) / surge_time_constant_s;
    // Prime to dimensional: a force derivative with respect to a rate takes a factor L, a
    // moment another L; 1/2 rho L^3 (accelerations) and 1/2 rho L^2 U (velocities).
    let ka = 0.5 * rho * l.powi(3);
    let kn = 0.5 * rho * l * l * speed_mps;
    let m_a = Matrix3::new(
        -x_udot,
        0.0,
        0.0,
        0.0,
        -y_vdot * ka,
        -y_rdot * ka * l,
        0.0,
        -n_vdot * ka * l,
        -n_rdot * ka * l * l,
    );
    let n = Matrix3::new(
        -x_u,
        0.0,
        0.0,
        0.0,
        -y_v * kn,
        -y_r * kn * l,
        0.0,
        -n_v * kn * l,
        -n_r * kn * l * l,
    );
    Clarke83 {
        mass_kg: m,
        inertia_z_kg_m2: iz,
        m_rb,
        m_a,
        n,
    }
}

/// The yaw radius of gyration Fossen's PVS takes for a ship of length `length_m`:
/// 0.25 L up to 100 m, 0.27 L above (tankers).
pub fn yaw_radius_of_gyration_m(length_m: f64) -> f64 {
    if length_m > 100.0 {
        0.27 * length_m
    } else {
        0.25 * length_m
    }
}
