//! Wind (and current) load coefficients as functions of the relative angle gamma (rad):
//! gamma = 0 the flow comes on the bow, +pi/2 from port (Fossen's gamma_rw = -atan2(v_rw, u_rw)).
//!
//! Each model returns the load per unit dynamic pressure
//! (tau / (1/2 rho V^2), m^2 and m^3), in BODY at CO, so each keeps its own normalisation.

use std::f64::consts::PI;

use super::waves::wrap_pi;

/// Coefficient index in `[C_X, C_Y, C_Z, C_K, C_M, C_N]`.
pub const DOFS: usize = 6;

/// Blendermann (1994) parameters of one vessel class: CD_t, CD_l,AF at the bow and stern, delta, kappa.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BlendermannClass {
    pub name: &'static str,
    pub cd_t: f64,
    pub cd_l_af_bow: f64,
    pub cd_l_af_stern: f64,
    pub delta: f64,
    pub kappa: f64,
}

const fn class(
    name: &'static str,
    cd_t: f64,
    cd_l_af_bow: f64,
    cd_l_af_stern: f64,
    delta: f64,
    kappa: f64,
) -> BlendermannClass {
    BlendermannClass {
        name,
        cd_t,
        cd_l_af_bow,
        cd_l_af_stern,
        delta,
        kappa,
    }
}

/// Blendermann's 17 vessel classes, numbered 1..=17 in this order (Blendermann 1994, Table 1;
/// Fossen 2021, Table 10.x). The drilling vessel's CD_l,AF are the means of his ranges.
pub const BLENDERMANN_CLASSES: [BlendermannClass; 17] = [
    class("car_carrier", 0.95, 0.55, 0.60, 0.80, 1.2),
    class("cargo_vessel_loaded", 0.85, 0.65, 0.55, 0.40, 1.7),
    class(
        "cargo_vessel_container_on_deck",
        0.85,
        0.55,
        0.50,
        0.40,
        1.4,
    ),
    class("container_ship_loaded", 0.90, 0.55, 0.55, 0.40, 1.4),
    class("destroyer", 0.85, 0.60, 0.65, 0.65, 1.1),
    class("diving_support_vessel", 0.90, 0.60, 0.80, 0.55, 1.7),
    class("drilling_vessel", 1.00, 0.85, 0.925, 0.10, 1.7),
    class("ferry", 0.90, 0.45, 0.50, 0.80, 1.1),
    class("fishing_vessel", 0.95, 0.70, 0.70, 0.40, 1.1),
    class("lng_tanker", 0.70, 0.60, 0.65, 0.50, 1.1),
    class("offshore_supply_vessel", 0.90, 0.55, 0.80, 0.55, 1.2),
    class("passenger_liner", 0.90, 0.40, 0.40, 0.80, 1.2),
    class("research_vessel", 0.85, 0.55, 0.65, 0.60, 1.4),
    class("speed_boat", 0.90, 0.55, 0.60, 0.60, 1.1),
    class("tanker_loaded", 0.70, 0.90, 0.55, 0.40, 3.1),
    class("tanker_in_ballast", 0.70, 0.75, 0.55, 0.40, 2.2),
    class("tender", 0.85, 0.55, 0.55, 0.65, 1.1),
];

/// A Blendermann class by its name (as in `BLENDERMANN_CLASSES`) or its number 1..=17.
pub fn blendermann_class(name_or_number: &str) -> Option<BlendermannClass> {
    let key = name_or_number.trim();
    if let Ok(n) = key.parse::<usize>() {
        return (1..=17).contains(&n).then(|| BLENDERMANN_CLASSES[n - 1]);
    }
    BLENDERMANN_CLASSES
        .iter()
        .find(|c| c.name.eq_ignore_ascii_case(key))
        .copied()
}

/// Blendermann (1994) coefficients for one hull.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Blendermann {
    pub class: BlendermannClass,
    /// Frontal and lateral projected wind areas A_Fw, A_Lw, m^2.
    pub frontal_area_m2: f64,
    pub lateral_area_m2: f64,
    pub length_overall_m: f64,
    /// s_H: height of the centroid of A_Lw above the waterline, m.
    pub lateral_centroid_height_m: f64,
    /// s_L: longitudinal position of the centroid of A_Lw from the midship section, + forward, m.
    pub lateral_centroid_x_m: f64,
}

impl Blendermann {
    /// [C_X, C_Y, C_K, C_N] at gamma in [0, pi] (Blendermann's formulas, C_K relative to A_Lw H_M).
    pub fn coefficients_half(&self, gamma: f64) -> [f64; 4] {
        let c = &self.class;
        let cd_l_af = if gamma.abs() <= PI / 2.0 {
            c.cd_l_af_bow
        } else {
            c.cd_l_af_stern
        };
        let cd_l = cd_l_af * self.frontal_area_m2 / self.lateral_area_m2;
        let den = 1.0 - 0.5 * c.delta * (1.0 - cd_l / c.cd_t) * (2.0 * gamma).sin().powi(2);
        let cx = -cd_l_af * gamma.cos() / den;
        let cy = c.cd_t * gamma.sin() / den;
        let h_m = self.lateral_area_m2 / self.length_overall_m;
        let ck = c.kappa * (self.lateral_centroid_height_m / h_m) * cy;
        let cn =
            (self.lateral_centroid_x_m / self.length_overall_m - 0.18 * (gamma - PI / 2.0)) * cy;
        [cx, cy, ck, cn]
    }

    /// Load per dynamic pressure at any gamma: formulas on |gamma|, mirrored (port/starboard symmetric hull).
    pub fn load_per_q(&self, gamma: f64) -> [f64; DOFS] {
        let g = wrap_pi(gamma);
        let sign = if g < 0.0 { -1.0 } else { 1.0 };
        let [cx, cy, ck, cn] = self.coefficients_half(g.abs());
        let h_m = self.lateral_area_m2 / self.length_overall_m;
        [
            cx * self.frontal_area_m2,
            sign * cy * self.lateral_area_m2,
            0.0,
            sign * ck * self.lateral_area_m2 * h_m,
            0.0,
            sign * cn * self.lateral_area_m2 * self.length_overall_m,
        ]
    }
}

/// Isherwood (1972) regression for merchant ships.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Isherwood {
    pub length_overall_m: f64,
    pub beam_m: f64,
    pub lateral_area_m2: f64,
    pub frontal_area_m2: f64,
    /// A_SS: lateral projected area of the superstructure, m^2.
    pub superstructure_lateral_area_m2: f64,
    /// S: perimeter of the lateral projection, waterline and slender bodies excluded, m.
    pub lateral_perimeter_m: f64,
    /// C: distance from the bow of the centroid of the lateral projected area, m.
    pub lateral_centroid_from_bow_m: f64,
    /// M: number of distinct groups of masts or king posts seen in lateral projection.
    pub mast_groups: f64,
}

/// Isherwood's tables at gamma = 0, 10, ..., 180 deg: A0..A6 (C_X), B0..B6 (C_Y), C0..C5 (C_N).
// 3.14 is Isherwood's regression coefficient B1 at 150 deg, not pi.
#[allow(clippy::approx_constant)]
#[rustfmt::skip]
const ISHERWOOD_A: [[f64; 7]; 19] = [
    [2.152, -5.00, 0.243, -0.164, 0.0, 0.0, 0.0],
    [1.714, -3.33, 0.145, -0.121, 0.0, 0.0, 0.0],
    [1.818, -3.97, 0.211, -0.143, 0.0, 0.0, 0.033],
    [1.965, -4.81, 0.243, -0.154, 0.0, 0.0, 0.041],
    [2.333, -5.99, 0.247, -0.190, 0.0, 0.0, 0.042],
    [1.726, -6.54, 0.189, -0.173, 0.348, 0.0, 0.048],
    [0.913, -4.68, 0.0, -0.104, 0.482, 0.0, 0.052],
    [0.457, -2.88, 0.0, -0.068, 0.346, 0.0, 0.043],
    [0.341, -0.91, 0.0, -0.031, 0.0, 0.0, 0.032],
    [0.355, 0.0, 0.0, 0.0, -0.247, 0.0, 0.018],
    [0.601, 0.0, 0.0, 0.0, -0.372, 0.0, -0.020],
    [0.651, 1.29, 0.0, 0.0, -0.582, 0.0, -0.031],
    [0.564, 2.54, 0.0, 0.0, -0.748, 0.0, -0.024],
    [-0.142, 3.58, 0.0, 0.047, -0.700, 0.0, -0.028],
    [-0.677, 3.64, 0.0, 0.069, -0.529, 0.0, -0.032],
    [-0.723, 3.14, 0.0, 0.064, -0.475, 0.0, -0.032],
    [-2.148, 2.56, 0.0, 0.081, 0.0, 1.27, -0.027],
    [-2.707, 3.97, -0.175, 0.126, 0.0, 1.81, 0.0],
    [-2.529, 3.76, -0.174, 0.128, 0.0, 1.55, 0.0],
];
#[rustfmt::skip]
const ISHERWOOD_B: [[f64; 7]; 19] = [
    [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [0.096, 0.22, 0.0, 0.0, 0.0, 0.0, 0.0],
    [0.176, 0.71, 0.0, 0.0, 0.0, 0.0, 0.0],
    [0.225, 1.38, 0.0, 0.023, 0.0, -0.29, 0.0],
    [0.329, 1.82, 0.0, 0.043, 0.0, -0.59, 0.0],
    [1.164, 1.26, 0.121, 0.0, -0.242, -0.95, 0.0],
    [1.163, 0.96, 0.101, 0.0, -0.177, -0.88, 0.0],
    [0.916, 0.53, 0.069, 0.0, 0.0, -0.65, 0.0],
    [0.844, 0.55, 0.082, 0.0, 0.0, -0.54, 0.0],
    [0.889, 0.0, 0.138, 0.0, 0.0, -0.66, 0.0],
    [0.799, 0.0, 0.155, 0.0, 0.0, -0.55, 0.0],
    [0.797, 0.0, 0.151, 0.0, 0.0, -0.55, 0.0],
    [0.996, 0.0, 0.184, 0.0, -0.212, -0.66, 0.34],
    [1.014, 0.0, 0.191, 0.0, -0.280, -0.69, 0.44],
    [0.784, 0.0, 0.166, 0.0, -0.209, -0.53, 0.38],
    [0.536, 0.0, 0.176, -0.029, -0.163, 0.0, 0.27],
    [0.251, 0.0, 0.106, -0.022, 0.0, 0.0, 0.0],
    [0.125, 0.0, 0.046, -0.012, 0.0, 0.0, 0.0],
    [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
];
#[rustfmt::skip]
const ISHERWOOD_C: [[f64; 6]; 19] = [
    [0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [0.0596, 0.061, 0.0, 0.0, 0.0, -0.074],
    [0.1106, 0.204, 0.0, 0.0, 0.0, -0.170],
    [0.2258, 0.245, 0.0, 0.0, 0.0, -0.380],
    [0.2017, 0.457, 0.0, 0.0067, 0.0, -0.472],
    [0.1759, 0.573, 0.0, 0.0118, 0.0, -0.523],
    [0.1925, 0.480, 0.0, 0.0115, 0.0, -0.546],
    [0.2133, 0.315, 0.0, 0.0081, 0.0, -0.526],
    [0.1827, 0.254, 0.0, 0.0053, 0.0, -0.443],
    [0.2627, 0.0, 0.0, 0.0, 0.0, -0.508],
    [0.2102, 0.0, -0.0195, 0.0, 0.0335, -0.492],
    [0.1567, 0.0, -0.0258, 0.0, 0.0497, -0.457],
    [0.0801, 0.0, -0.0311, 0.0, 0.0740, -0.396],
    [-0.0189, 0.0, -0.0488, 0.0101, 0.1128, -0.420],
    [0.0256, 0.0, -0.0422, 0.0100, 0.0889, -0.463],
    [0.0552, 0.0, -0.0381, 0.0109, 0.0689, -0.476],
    [0.0881, 0.0, -0.0306, 0.0091, 0.0366, -0.415],
    [0.0851, 0.0, -0.0122, 0.0025, 0.0, -0.220],
    [0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
];

impl Isherwood {
    /// [C_X, C_Y, C_N] at gamma in [0, pi] (C_Y, C_N as Isherwood tabulates them, >= 0 side).
    pub fn coefficients_half(&self, gamma: f64) -> [f64; 3] {
        let deg = gamma.abs().to_degrees().min(180.0);
        let i = ((deg / 10.0).floor() as usize).min(17);
        let t = (deg - 10.0 * i as f64) / 10.0;
        let lerp = |a: &[f64], b: &[f64], j: usize| a[j] + t * (b[j] - a[j]);
        let (a, b, c) = (
            |j| lerp(&ISHERWOOD_A[i], &ISHERWOOD_A[i + 1], j),
            |j| lerp(&ISHERWOOD_B[i], &ISHERWOOD_B[i + 1], j),
            |j| lerp(&ISHERWOOD_C[i], &ISHERWOOD_C[i + 1], j),
        );
        let l = self.length_overall_m;
        let r_l = 2.0 * self.lateral_area_m2 / (l * l);
        let r_f = 2.0 * self.frontal_area_m2 / (self.beam_m * self.beam_m);
        let l_b = l / self.beam_m;
        let s_l = self.lateral_perimeter_m / l;
        let c_l = self.lateral_centroid_from_bow_m / l;
        let cx = -(a(0)
            + a(1) * r_l
            + a(2) * r_f
            + a(3) * l_b
            + a(4) * s_l
            + a(5) * c_l
            + a(6) * self.mast_groups);
        let cy = b(0)
            + b(1) * r_l
            + b(2) * r_f
            + b(3) * l_b
            + b(4) * s_l
            + b(5) * c_l
            + b(6) * self.superstructure_lateral_area_m2 / self.lateral_area_m2;
        let cn = c(0) + c(1) * r_l + c(2) * r_f + c(3) * l_b + c(4) * s_l + c(5) * c_l;
        [cx, cy, cn]
    }

    /// Load per dynamic pressure at any gamma (mirrored; Isherwood gives no K, Z or M).
    pub fn load_per_q(&self, gamma: f64) -> [f64; DOFS] {
        let g = wrap_pi(gamma);
        let sign = if g < 0.0 { -1.0 } else { 1.0 };
        let [cx, cy, cn] = self.coefficients_half(g.abs());
        [
            cx * self.frontal_area_m2,
            sign * cy * self.lateral_area_m2,
            0.0,
            0.0,
            0.0,
            sign * cn * self.lateral_area_m2 * self.length_overall_m,
        ]
    }
}

/// A user's coefficient table: rows (gamma_rad, [C_X, C_Y, C_Z, C_K, C_M, C_N]), linear in gamma.
/// `symmetric`: the rows cover [0, pi] and are mirrored (C_X, C_Z, C_M even; C_Y, C_K, C_N odd);
/// otherwise they cover one full turn (first and last row the same direction) and wrap.
#[derive(Clone, Debug, PartialEq)]
pub struct CoefficientTable {
    gammas: Vec<f64>,
    coefficients: Vec<[f64; DOFS]>,
    symmetric: bool,
}

/// Odd coefficients change sign when mirrored port <-> starboard.
const ODD: [bool; DOFS] = [false, true, false, true, false, true];

impl CoefficientTable {
    /// Check and build. Angles in rad, strictly increasing.
    pub fn new(rows: Vec<(f64, [f64; DOFS])>, symmetric: bool) -> Result<Self, String> {
        if rows.len() < 2 {
            return Err("a coefficient table needs at least 2 rows".into());
        }
        if let Some((i, _)) = rows
            .iter()
            .enumerate()
            .find(|(_, r)| !r.0.is_finite() || r.1.iter().any(|c| !c.is_finite()))
        {
            return Err(format!("row {i} holds a non-finite number"));
        }
        for (i, w) in rows.windows(2).enumerate() {
            if w[1].0 <= w[0].0 {
                return Err(format!(
                    "angles must increase strictly: row {} ({:.3} deg) after row {} ({:.3} deg)",
                    i + 1,
                    w[1].0.to_degrees(),
                    i,
                    w[0].0.to_degrees()
                ));
            }
        }
        let (first, last) = (rows[0].0, rows[rows.len() - 1].0);
        let tol = 1e-9;
        if symmetric {
            if first.abs() > tol || (last - PI).abs() > tol {
                return Err(format!(
                    "a symmetric table must cover 0 to 180 deg without gaps, it covers {:.3} to {:.3} deg",
                    first.to_degrees(),
                    last.to_degrees()
                ));
            }
        } else {
            if ((last - first) - 2.0 * PI).abs() > tol {
                return Err(format!(
                    "a table for an asymmetric hull must cover a full turn (e.g. -180 to 180 deg) \
                     without gaps, it covers {:.3} to {:.3} deg",
                    first.to_degrees(),
                    last.to_degrees()
                ));
            }
            let (a, b) = (&rows[0].1, &rows[rows.len() - 1].1);
            if a.iter()
                .zip(b)
                .any(|(x, y)| (x - y).abs() > 1e-9 * (1.0 + x.abs()))
            {
                return Err(
                    "the first and last rows are the same direction and must hold the same coefficients"
                        .into(),
                );
            }
        }
        Ok(Self {
            gammas: rows.iter().map(|r| r.0).collect(),
            coefficients: rows.iter().map(|r| r.1).collect(),
            symmetric,
        })
    }

    /// [C_X .. C_N] at any gamma (rad).
    pub fn coefficients(&self, gamma: f64) -> [f64; DOFS] {
        let (g, sign) = if self.symmetric {
            let g = wrap_pi(gamma);
            (g.abs(), if g < 0.0 { -1.0 } else { 1.0 })
        } else {
            let first = self.gammas[0];
            (first + (gamma - first).rem_euclid(2.0 * PI), 1.0)
        };
        // Binary search for the bin [i, i+1] holding g.
        let n = self.gammas.len();
        let i = match self.gammas.partition_point(|&x| x <= g) {
            0 => 0,
            p => (p - 1).min(n - 2),
        };
        let (g0, g1) = (self.gammas[i], self.gammas[i + 1]);
        let t = ((g - g0) / (g1 - g0)).clamp(0.0, 1.0);
        let (a, b) = (&self.coefficients[i], &self.coefficients[i + 1]);
        let mut out = [0.0; DOFS];
        for j in 0..DOFS {
            let c = a[j] + t * (b[j] - a[j]);
            out[j] = if ODD[j] { sign * c } else { c };
        }
        out
    }
}

/// Areas and lever arms that turn table coefficients into loads per dynamic pressure (12).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WindAreas {
    pub frontal_area_m2: f64,
    pub lateral_area_m2: f64,
    /// H_Fw, H_Lw: heights of the centroids of A_Fw and A_Lw above the waterline, m.
    pub frontal_centroid_height_m: f64,
    pub lateral_centroid_height_m: f64,
    pub length_overall_m: f64,
}

/// The coefficient model of one hull.
#[derive(Clone, Debug, PartialEq)]
pub enum WindCoefficients {
    Blendermann(Blendermann),
    Isherwood(Isherwood),
    Table {
        table: CoefficientTable,
        areas: WindAreas,
    },
}

impl WindCoefficients {
    /// tau / (1/2 rho_a V_rw^2) at the relative wind angle gamma (rad), per (12).
    pub fn load_per_q(&self, gamma: f64) -> [f64; DOFS] {
        match self {
            Self::Blendermann(b) => b.load_per_q(gamma),
            Self::Isherwood(i) => i.load_per_q(gamma),
            Self::Table { table, areas } => {
                let c = table.coefficients(gamma);
                let a = areas;
                [
                    c[0] * a.frontal_area_m2,
                    c[1] * a.lateral_area_m2,
                    c[2] * a.frontal_area_m2,
                    c[3] * a.lateral_area_m2 * a.lateral_centroid_height_m,
                    c[4] * a.frontal_area_m2 * a.frontal_centroid_height_m,
                    c[5] * a.lateral_area_m2 * a.length_overall_m,
                ]
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table_interpolates_mirrors_and_wraps() {
        let rows = vec![
            (0.0, [-1.0, 0.0, 0.0, 0.0, 0.0, 0.0]),
            (PI / 2.0, [0.0, 1.0, 0.5, 0.2, 0.1, 0.3]),
            (PI, [1.0, 0.0, 0.0, 0.0, 0.0, 0.0]),
        ];
        let t = CoefficientTable::new(rows.clone(), true).unwrap();
        let c = t.coefficients(PI / 4.0);
        assert!((c[0] + 0.5).abs() < 1e-12 && (c[1] - 0.5).abs() < 1e-12);
        let m = t.coefficients(-PI / 4.0);
        assert!((m[0] - c[0]).abs() < 1e-12 && (m[1] + c[1]).abs() < 1e-12);
        assert!((m[2] - c[2]).abs() < 1e-12 && (m[5] + c[5]).abs() < 1e-12);
        // Gaps are refused.
        assert!(CoefficientTable::new(rows[..2].to_vec(), true).is_err());
        assert!(CoefficientTable::new(rows.clone(), false).is_err());
        let full = vec![
            (-PI, [1.0, 0.0, 0.0, 0.0, 0.0, 0.0]),
            (0.0, [-1.0, 0.2, 0.0, 0.0, 0.0, 0.0]),
            (PI, [1.0, 0.0, 0.0, 0.0, 0.0, 0.0]),
        ];
        let f = CoefficientTable::new(full, false).unwrap();
        let a = f.coefficients(0.3);
        let b = f.coefficients(0.3 + 4.0 * PI);
        for j in 0..DOFS {
            assert!((a[j] - b[j]).abs() < 1e-12);
        }
        assert!((a[0] - (-1.0 + 2.0 * 0.3 / PI)).abs() < 1e-12);
    }

    #[test]
    fn class_lookup_by_name_and_number() {
        assert_eq!(blendermann_class("13").unwrap().name, "research_vessel");
        assert_eq!(
            blendermann_class("Offshore_Supply_Vessel").unwrap().cd_t,
            0.90
        );
        assert!(blendermann_class("18").is_none() && blendermann_class("yacht").is_none());
    }
}
