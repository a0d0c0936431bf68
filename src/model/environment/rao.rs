//! Force RAO and drift tables, SI, Fossen axes.
//!
//! Conventions of every table here (whatever file it came from):
//! - BODY axes at CO, Fossen: x forward, y starboard, z down; DOF order surge, sway,
//!   heave, roll, pitch, yaw; moments right-handed about those axes.
//! - Heading beta (rad) = the direction the waves TRAVEL relative to the bow, measured
//!   from +x towards +y (starboard), i.e. clockwise seen from above: 0 following sea,
//!   pi/2 waves travelling towards starboard (coming from port), pi head sea,
//!   3 pi/2 waves travelling towards port. beta = direction_to - psi with both angles
//!   clockwise from North.
//! - First-order force RAO X (complex, N/m and N m/m per metre of wave amplitude): a
//!   regular wave with elevation Re{A e^{i(omega t + eps)}} at CO gives the load
//!   Re{X A e^{i(omega t + eps)}} = |X| A cos(omega t + arg X + eps) (e^{+i omega t},
//!   phase leads the crest over CO when positive), as (23) of physics.md.
//! - Mean drift F2 (real, N/m^2 and N m/m^2 per square metre of amplitude): a regular
//!   wave of amplitude A gives the mean load F2 A^2, positive along the + BODY axes
//!   (a head sea pushes a ship astern: surge F2 < 0 at beta = pi).
//! - Tables cover the whole circle of headings (a table given on 0..180 deg is mirrored
//!   at load time for a port/starboard-symmetric hull, see `RaoTable::mirrored_half_circle`).
//! - Interpolation is linear in omega and in beta (periodic) on the real and imaginary
//!   parts, never on amplitude and phase (phases wrap). Outside the tabulated frequencies
//!   the value at the nearest end is held (no extrapolation).
//! - Build tables with `RaoTable::new` (it validates and indexes the headings).

pub mod froude_krylov;

use std::f64::consts::{PI, TAU};
use std::ops::{Add, Mul};

pub use nalgebra::Complex;

/// Number of degrees of freedom of every table.
pub const DOF: usize = 6;

/// Sign of each DOF under the mirror y -> -y (port <-> starboard): sway, roll, yaw flip.
pub const MIRROR_Y_SIGN: [f64; DOF] = [1.0, -1.0, 1.0, -1.0, 1.0, -1.0];

/// Widest heading step a table may leave (rad): interpolating across a wider gap would
/// invent the loads of the missing headings.
pub const MAX_HEADING_GAP_RAD: f64 = PI / 4.0 + 1e-9;

/// Values that can be tabulated and interpolated linearly (f64 drift, complex RAOs).
pub trait TableValue: Copy + Default + Add<Output = Self> + Mul<f64, Output = Self> {
    fn is_finite_value(&self) -> bool;
}
impl TableValue for f64 {
    fn is_finite_value(&self) -> bool {
        self.is_finite()
    }
}
impl TableValue for Complex<f64> {
    fn is_finite_value(&self) -> bool {
        self.re.is_finite() && self.im.is_finite()
    }
}

/// Linear-interpolation position in the frequency axis: `value = (1 - w) v[i] + w v[i + 1]`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct FrequencyWeight {
    pub index: usize,
    pub weight: f64,
}

/// One 6-DOF quantity tabulated on frequency x heading (Fossen beta, full circle).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RaoTable<T> {
    /// Wave frequencies, rad/s, strictly ascending.
    pub freqs_rad_s: Vec<f64>,
    /// Headings beta, rad, strictly ascending in [0, 2 pi), periodic.
    pub headings_rad: Vec<f64>,
    /// `values[i_freq * headings.len() + i_heading][dof]`.
    pub values: Vec<[T; DOF]>,
    /// Heading step when the headings are 0, h, 2h, ... (index found without a search).
    uniform_step_rad: Option<f64>,
}

impl<T: TableValue> RaoTable<T> {
    /// A validated table: frequencies finite, > 0 and ascending; headings in [0, 2 pi),
    /// ascending, no gap wider than `MAX_HEADING_GAP_RAD` around the circle.
    pub fn new(
        freqs_rad_s: Vec<f64>,
        headings_rad: Vec<f64>,
        values: Vec<[T; DOF]>,
    ) -> Result<Self, String> {
        if freqs_rad_s.is_empty() || headings_rad.is_empty() {
            return Err("the table has no frequencies or no headings".into());
        }
        if values.len() != freqs_rad_s.len() * headings_rad.len() {
            return Err(format!(
                "{} values for {} frequencies x {} headings",
                values.len(),
                freqs_rad_s.len(),
                headings_rad.len()
            ));
        }
        if let Some(w) = freqs_rad_s.iter().find(|w| !w.is_finite() || **w <= 0.0) {
            return Err(format!("frequency {w} rad/s is not a positive number"));
        }
        if freqs_rad_s.windows(2).any(|p| p[1] <= p[0]) {
            return Err("frequencies are not strictly ascending".into());
        }
        if let Some(b) = headings_rad
            .iter()
            .find(|b| !b.is_finite() || **b < 0.0 || **b >= TAU)
        {
            return Err(format!("heading {b} rad is outside [0, 2 pi)"));
        }
        if headings_rad.windows(2).any(|p| p[1] <= p[0]) {
            return Err("headings are not strictly ascending".into());
        }
        // Largest gap around the circle, including the wrap from the last to the first.
        let n = headings_rad.len();
        let mut widest = (headings_rad[0] + TAU - headings_rad[n - 1], n - 1, 0);
        for j in 0..n - 1 {
            let gap = headings_rad[j + 1] - headings_rad[j];
            if gap > widest.0 {
                widest = (gap, j, j + 1);
            }
        }
        if widest.0 > MAX_HEADING_GAP_RAD {
            return Err(format!(
                "the headings leave a gap of {:.1} deg between {:.1} and {:.1} deg (Fossen beta); \
                 at most {:.0} deg is allowed: tabulate the whole circle, or 0..180 deg for a \
                 port/starboard-symmetric hull",
                widest.0.to_degrees(),
                headings_rad[widest.1].to_degrees(),
                headings_rad[widest.2].to_degrees(),
                MAX_HEADING_GAP_RAD.to_degrees()
            ));
        }
        if values.iter().flatten().any(|v| !v.is_finite_value()) {
            return Err("the table holds a value that is not finite".into());
        }
        let step = TAU / n as f64;
        let uniform = headings_rad
            .iter()
            .enumerate()
            .all(|(j, b)| (b - j as f64 * step).abs() < 1e-9);
        Ok(Self {
            freqs_rad_s,
            headings_rad,
            values,
            uniform_step_rad: uniform.then_some(step),
        })
    }

    /// Complete a table given on headings within [0, pi] (both ends included) to the whole
    /// circle for a hull symmetric port/starboard: the load at -beta is the mirror image
    /// (sway, roll and yaw change sign, `MIRROR_Y_SIGN`).
    pub fn mirrored_half_circle(
        freqs_rad_s: Vec<f64>,
        headings_rad: Vec<f64>,
        values: Vec<[T; DOF]>,
    ) -> Result<Self, String> {
        let nh = headings_rad.len();
        let tol = 1e-9;
        if nh < 2 || headings_rad[0].abs() > tol || (headings_rad[nh - 1] - PI).abs() > tol {
            return Err("a half-circle table must run from 0 to 180 deg".into());
        }
        let mut full_h = headings_rad.clone();
        full_h[0] = 0.0;
        full_h[nh - 1] = PI;
        // Mirrored headings 2 pi - beta for the interior ones, in ascending order.
        let interior: Vec<usize> = (1..nh - 1).rev().collect();
        full_h.extend(interior.iter().map(|&j| TAU - headings_rad[j]));
        let nf = freqs_rad_s.len();
        let mut full_v = Vec::with_capacity(nf * full_h.len());
        for i in 0..nf {
            let row = &values[i * nh..(i + 1) * nh];
            full_v.extend_from_slice(row);
            for &j in &interior {
                let mut v = row[j];
                for (d, s) in MIRROR_Y_SIGN.iter().enumerate() {
                    v[d] = v[d] * *s;
                }
                full_v.push(v);
            }
        }
        Self::new(freqs_rad_s, full_h, full_v)
    }

    /// No frequencies or no headings (e.g. `VesselRaos::default()`): no loads.
    pub fn is_empty(&self) -> bool {
        self.freqs_rad_s.is_empty() || self.headings_rad.is_empty()
    }

    /// Where `omega_rad_s` falls in the frequency axis. Outside the table the value of the
    /// nearest tabulated frequency is held (no extrapolation).
    pub fn frequency_weight(&self, omega_rad_s: f64) -> FrequencyWeight {
        let f = &self.freqs_rad_s;
        let n = f.len();
        if n <= 1 || omega_rad_s.is_nan() || omega_rad_s <= f[0] {
            return FrequencyWeight::default();
        }
        if omega_rad_s >= f[n - 1] {
            return FrequencyWeight {
                index: n - 2,
                weight: 1.0,
            };
        }
        let i = f.partition_point(|w| *w <= omega_rad_s) - 1;
        FrequencyWeight {
            index: i,
            weight: (omega_rad_s - f[i]) / (f[i + 1] - f[i]),
        }
    }

    /// The two headings around `beta_rad` (any angle, wrapped) and the weight of the second.
    #[inline]
    pub fn heading_weight(&self, beta_rad: f64) -> (usize, usize, f64) {
        let h = &self.headings_rad;
        let n = h.len();
        // Wrap into [0, 2 pi) without fmod: subtract the nearest whole number of turns
        // (adding 1.5 * 2^52 rounds to an integer), then fold [-pi, 0) up.
        const ROUND: f64 = 6_755_399_441_055_744.0;
        let mut b = if beta_rad.abs() < 1e12 {
            beta_rad - TAU * ((beta_rad * (1.0 / TAU) + ROUND) - ROUND)
        } else {
            beta_rad.rem_euclid(TAU)
        };
        if b < 0.0 {
            b += TAU;
        }
        if b >= TAU {
            b = 0.0;
        }
        if let Some(step) = self.uniform_step_rad {
            // Headings 0, h, 2h, ...: the cell and the weight without a search.
            let x = b * (1.0 / step);
            let j = (x as usize).min(n - 1);
            let j1 = if j + 1 < n { j + 1 } else { 0 };
            return (j, j1, (x - j as f64).min(1.0));
        }
        let j = h.partition_point(|x| *x <= b).saturating_sub(1);
        if b < h[0] {
            // Before the first heading: the cell wraps from the last one.
            let span = h[0] + TAU - h[n - 1];
            return (n - 1, 0, (b + TAU - h[n - 1]) / span);
        }
        let (j1, hi) = if j + 1 < n {
            (j + 1, h[j + 1])
        } else {
            (0, h[0] + TAU)
        };
        let span = hi - h[j];
        (j, j1, if span > 0.0 { (b - h[j]) / span } else { 0.0 })
    }

    /// Bilinear interpolation of the real (and imaginary) parts at a frequency position
    /// and heading.
    #[inline]
    pub fn interpolate_at(&self, fw: FrequencyWeight, beta_rad: f64) -> [T; DOF] {
        let nh = self.headings_rad.len();
        let (j0, j1, v) = self.heading_weight(beta_rad);
        let nf = self.freqs_rad_s.len();
        let i1 = (fw.index + 1).min(nf - 1);
        let a = &self.values[fw.index * nh + j0];
        let b = &self.values[fw.index * nh + j1];
        let c = &self.values[i1 * nh + j0];
        let d = &self.values[i1 * nh + j1];
        let (w, u) = (fw.weight, 1.0 - fw.weight);
        let mut out = [T::default(); DOF];
        for k in 0..DOF {
            out[k] = (a[k] * (1.0 - v) + b[k] * v) * u + (c[k] * (1.0 - v) + d[k] * v) * w;
        }
        out
    }

    /// The interpolated value at a wave frequency and heading.
    pub fn interpolate(&self, omega_rad_s: f64, beta_rad: f64) -> [T; DOF] {
        self.interpolate_at(self.frequency_weight(omega_rad_s), beta_rad)
    }

    /// The tabulated value at grid point (frequency index, heading index).
    pub fn at(&self, i_freq: usize, i_heading: usize) -> [T; DOF] {
        self.values[i_freq * self.headings_rad.len() + i_heading]
    }
}

/// One vessel's first-order force RAOs and mean-drift coefficients, SI, Fossen axes
/// (see the module docs for every convention).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct VesselRaos {
    /// Where the tables came from (file paths or "Froude-Krylov pontoons ...").
    pub source: String,
    /// Water density used to make the tables dimensional, kg/m^3.
    pub rho_kg_m3: f64,
    /// Gravity used to make the tables dimensional, m/s^2.
    pub g_mps2: f64,
    /// First-order force RAOs X: N/m (surge, sway, heave), N m/m (roll, pitch, yaw).
    pub force: RaoTable<Complex<f64>>,
    /// Mean drift coefficients F2: N/m^2, N m/m^2. `None`: no drift (zero).
    pub drift: Option<RaoTable<f64>>,
}
