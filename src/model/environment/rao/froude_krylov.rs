//! Froude-Krylov excitation of rectangular box pontoons in deep water, in closed form: the
//! undisturbed incident-wave pressure integrated over the submerged hull, no diffraction.
//!
//! For small craft whose length is short against the waves (Fossen's 2 m Otter USV in a
//! sea with 20..100 m waves) the incident pressure dominates the excitation and no
//! hydrodynamic code run is needed. BODY axes (x forward, y starboard, z down), CO on the
//! waterline. A wave of heading beta (module `rao`) has, with kx = k cos beta,
//! ky = k sin beta, k = omega^2 / g,
//!   zeta = Re{A e^{i omega t} e^{-i (kx x + ky y)}},
//!   p    = rho g A e^{-k z} e^{-i (kx x + ky y)}   (dynamic pressure at depth z >= 0),
//! and the load is F = -(surface integral of p n), M = -(surface integral of p r x n),
//! n the outward normal: bottom (z = T) gives heave, roll and pitch; the end faces give
//! surge (and pitch, yaw); the side faces give sway (and roll, yaw). Each face integral
//! separates into sinc-type terms over length and beam and e^{-kz} terms over the depth.
//! Long waves: heave -> -rho g A_wp, roll/pitch -> rho g (waterplane moments) times the
//! wave slope; short waves: everything -> 0. Mean drift is zero: without a diffracted
//! (reflected) wave there is no first-order momentum flux change to carry a mean force.

use std::f64::consts::TAU;

use super::{Complex, RaoTable, VesselRaos, DOF};

/// A wall-sided, flat-bottomed box pontoon, BODY axes, metres.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BoxPontoon {
    /// Length along x.
    pub length_m: f64,
    /// Beam along y.
    pub beam_m: f64,
    /// Draft: the bottom is at z = draft below the waterline.
    pub draft_m: f64,
    /// Centre of the waterplane rectangle (x forward, y starboard) relative to CO.
    pub x_m: f64,
    pub y_m: f64,
}

/// sinc(u) = sin(u)/u.
fn sinc(u: f64) -> f64 {
    if u.abs() < 1e-4 {
        1.0 - u * u / 6.0
    } else {
        u.sin() / u
    }
}

/// (sin u - u cos u) / u^2, the odd part of the first-moment integral.
fn odd_moment(u: f64) -> f64 {
    if u.abs() < 1e-3 {
        u / 3.0 - u * u * u / 30.0
    } else {
        (u.sin() - u * u.cos()) / (u * u)
    }
}

/// e^{-i kappa x}.
fn phasor(kappa: f64, x: f64) -> Complex<f64> {
    let (s, c) = (kappa * x).sin_cos();
    Complex::new(c, -s)
}

/// Integral of e^{-i kappa x} over [c - h, c + h].
fn int0(kappa: f64, c: f64, h: f64) -> Complex<f64> {
    phasor(kappa, c) * (2.0 * h * sinc(kappa * h))
}

/// Integral of x e^{-i kappa x} over [c - h, c + h].
fn int1(kappa: f64, c: f64, h: f64) -> Complex<f64> {
    phasor(kappa, c)
        * Complex::new(
            c * 2.0 * h * sinc(kappa * h),
            -2.0 * h * h * odd_moment(kappa * h),
        )
}

/// Integral of e^{-k z} over z in [0, t].
fn depth0(k: f64, t: f64) -> f64 {
    let kt = k * t;
    if kt < 1e-6 {
        t * (1.0 - kt / 2.0)
    } else {
        -(-kt).exp_m1() / k
    }
}

/// Integral of z e^{-k z} over z in [0, t].
fn depth1(k: f64, t: f64) -> f64 {
    let kt = k * t;
    if kt < 1e-3 {
        t * t * (0.5 - kt / 3.0 + kt * kt / 8.0)
    } else {
        (1.0 - (-kt).exp() * (1.0 + kt)) / (k * k)
    }
}

/// Froude-Krylov force RAO (N/m, N m/m per metre of amplitude) of the pontoons at wave
/// frequency omega (deep water) and heading beta, Fossen axes at CO.
pub fn froude_krylov_force(
    pontoons: &[BoxPontoon],
    omega_rad_s: f64,
    beta_rad: f64,
    rho_kg_m3: f64,
    g_mps2: f64,
) -> [Complex<f64>; DOF] {
    let k = omega_rad_s * omega_rad_s / g_mps2;
    let (kx, ky) = (k * beta_rad.cos(), k * beta_rad.sin());
    let rg = rho_kg_m3 * g_mps2;
    let mut f = [Complex::new(0.0, 0.0); DOF];
    for p in pontoons {
        let (hx, hy, t) = (p.length_m / 2.0, p.beam_m / 2.0, p.draft_m);
        let ix = int0(kx, p.x_m, hx);
        let iy = int0(ky, p.y_m, hy);
        let jx = int1(kx, p.x_m, hx);
        let jy = int1(ky, p.y_m, hy);
        let (d0, d1, bottom) = (depth0(k, t), depth1(k, t), (-k * t).exp());
        // Stern minus bow and port minus starboard face phasors.
        let ex = phasor(kx, p.x_m - hx) - phasor(kx, p.x_m + hx);
        let ey = phasor(ky, p.y_m - hy) - phasor(ky, p.y_m + hy);
        f[0] += iy * ex * (rg * d0);
        f[1] += ix * ey * (rg * d0);
        f[2] -= ix * iy * (rg * bottom);
        f[3] += -ix * jy * (rg * bottom) - ix * ey * (rg * d1);
        f[4] += jx * iy * (rg * bottom) + iy * ex * (rg * d1);
        f[5] += jx * ey * (rg * d0) - jy * ex * (rg * d0);
    }
    f
}

/// Tabulate the Froude-Krylov RAOs of the pontoons on `freqs_rad_s` (ascending, > 0) and
/// `n_headings` headings 0, 2 pi/n, ... (whole circle: the layout need not be symmetric).
/// Mean drift: none (zero), see the module docs.
pub fn froude_krylov_raos(
    pontoons: &[BoxPontoon],
    freqs_rad_s: &[f64],
    n_headings: usize,
    rho_kg_m3: f64,
    g_mps2: f64,
) -> Result<VesselRaos, String> {
    if pontoons.is_empty() {
        return Err("no pontoons".into());
    }
    for (i, p) in pontoons.iter().enumerate() {
        for (name, v) in [
            ("length_m", p.length_m),
            ("beam_m", p.beam_m),
            ("draft_m", p.draft_m),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(format!("pontoon {i}: {name} = {v} must be a positive number"));
            }
        }
        if !(p.x_m.is_finite() && p.y_m.is_finite()) {
            return Err(format!("pontoon {i}: x_m, y_m must be finite"));
        }
    }
    let headings: Vec<f64> = (0..n_headings)
        .map(|j| j as f64 * TAU / n_headings as f64)
        .collect();
    let mut values = Vec::with_capacity(freqs_rad_s.len() * n_headings);
    for &w in freqs_rad_s {
        for &b in &headings {
            values.push(froude_krylov_force(pontoons, w, b, rho_kg_m3, g_mps2));
        }
    }
    let force = RaoTable::new(freqs_rad_s.to_vec(), headings, values)?;
    Ok(VesselRaos {
        source: format!(
            "Froude-Krylov excitation of {} box pontoon(s), deep water",
            pontoons.len()
        ),
        rho_kg_m3,
        g_mps2,
        force,
        drift: None,
    })
}
