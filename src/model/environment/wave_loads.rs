//! First-order (23) and second-order drift loads
//! from wave components and a vessel's RAO tables.
//!
//! Contract with `Environment` (env owner calls this once per step):
//! `WaveLoadModel::new(raos, components)` precomputes what depends only on the sea
//! (frequency interpolation per component); `evaluate` gives the loads at one instant.
//!
//! The sea is a field in space and time. Component k, travelling toward chi_k (clockwise
//! from North), has at the craft's CO (N, E) the phase
//!   theta_k = omega_k t - k_k (N cos chi_k + E sin chi_k) + eps_k,
//! and meets the hull at heading beta_k = chi_k - psi. With tables X (complex RAO,
//! N/m) and F2 (mean drift, N/m^2), SI and in Fossen axes (module `rao`):
//! - first order (23): tau1 = Re sum_k X(omega_k, beta_k) A_k e^{i theta_k};
//! - drift, Newman's approximation T_jk = (T_jj + T_kk)/2, T_kk = F2(omega_k, beta_k):
//!   tau2 = Re[P conj(Q)], P = sum_j A_j T_jj e^{i theta_j}, Q = sum_k A_k e^{i theta_k}:
//!   O(N), its time mean is the mean drift sum_k F2 A_k^2. Positive along + BODY axes.
//!
//! The tables are dimensional (rho g, and WAMIT's length scale, applied when they were
//! read), so no rho g appears here. A craft moving at U over ground sees d theta_k/dt =
//! omega_k - k_k U cos beta_k = the encounter frequency (25) in deep water: the encounter
//! frequency is not a separate input, it is how the phase at the moving CO changes. The
//! RAOs are looked up at the wave frequency omega_k (zero-speed tables).

// Per-DOF and per-lane arrays advance in lockstep: indexing reads clearer than zips.
#![allow(clippy::needless_range_loop)]

use std::sync::Arc;

use super::rao::{VesselRaos, DOF};
use super::waves::{WaveComponent, WaveField};
use crate::model::Vector6;

/// Wave loads at one instant, BODY at CO, SI.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct WaveLoads {
    pub first_order: Vector6,
    /// Mean plus slowly varying (Newman) drift.
    pub drift: Vector6,
}

/// A run of consecutive components travelling the same way: they share one heading cell.
#[derive(Clone, Copy, Debug, Default)]
struct Run {
    /// First component and count.
    start: usize,
    len: usize,
    /// Their direction of travel (toward), rad.
    direction_rad: f64,
    /// Where the run's tables begin in `force_re`, `force_im` and `drift`: heading j, DOF d
    /// at `offset + (j * DOF + d) * len`, one value per component of the run.
    offset: usize,
}

/// A vessel's RAOs prepared for one sea (one set of components).
///
/// `new` interpolates the tables in frequency once per component, on the force table's
/// headings (a drift table on other headings is resampled there), and lays them out per
/// run of components of one direction, per heading and DOF, one contiguous array over the
/// run's components: `evaluate` then streams through two headings' arrays per run (one
/// heading cell per direction and step, a sea of N frequencies x M directions needs M
/// look-ups, not N M) in sums the compiler vectorises.
#[derive(Clone, Debug)]
/// The tables are shared (`Arc`) between clones: craft of one type in one sea read one copy
/// (a few MB for a fine table), each clone with its own scratch.
pub struct WaveLoadModel {
    raos: Arc<VesselRaos>,
    /// The components given to `new` (for `evaluate`; `evaluate_in` takes the sea's own).
    field: Arc<WaveField>,
    n_headings: usize,
    runs: Arc<[Run]>,
    force_re: Arc<[f64]>,
    force_im: Arc<[f64]>,
    drift: Arc<[f64]>,
    has_drift: bool,
    /// Scratch for A_k e^{i theta_k} (allocated once, in `new`), in the components' order.
    re: Vec<f64>,
    im: Vec<f64>,
    /// When the sea's components are not grouped by direction: the component behind each
    /// place of the grouped order, and the phasors gathered into that order.
    order: Option<Arc<[usize]>>,
    grouped_re: Vec<f64>,
    grouped_im: Vec<f64>,
}

impl WaveLoadModel {
    pub fn new(raos: Arc<VesselRaos>, components: &[WaveComponent]) -> Self {
        // Empty tables (`VesselRaos::default()`) give no loads.
        let heads: &[f64] = if raos.force.is_empty() {
            &[]
        } else {
            &raos.force.headings_rad
        };
        let nh = heads.len();
        let has_drift = raos.drift.as_ref().is_some_and(|d| !d.is_empty());
        // Components of one direction side by side (first appearance first, stable).
        let mut directions: Vec<f64> = Vec::new();
        for c in components {
            if !directions.contains(&c.direction_to_rad) {
                directions.push(c.direction_to_rad);
            }
        }
        let mut order: Vec<usize> = (0..components.len()).collect();
        order.sort_by_key(|&k| {
            directions
                .iter()
                .position(|d| *d == components[k].direction_to_rad)
        });
        let grouped: Vec<WaveComponent> = order.iter().map(|&k| components[k]).collect();
        let identity = order.iter().enumerate().all(|(i, &k)| i == k);
        let mut runs: Vec<Run> = Vec::new();
        for (k, c) in grouped.iter().enumerate() {
            match runs.last_mut() {
                Some(r) if r.direction_rad == c.direction_to_rad => r.len += 1,
                _ => runs.push(Run {
                    start: k,
                    len: 1,
                    direction_rad: c.direction_to_rad,
                    offset: 0,
                }),
            }
        }
        let size = components.len() * nh * DOF;
        let (mut force_re, mut force_im) = (vec![0.0; size], vec![0.0; size]);
        let mut drift = vec![0.0; if has_drift { size } else { 0 }];
        let mut offset = 0;
        for r in &mut runs {
            r.offset = offset;
            for i in 0..r.len {
                let c = &grouped[r.start + i];
                let fw = raos.force.frequency_weight(c.omega_rad_s);
                for (j, &b) in heads.iter().enumerate() {
                    let x = raos.force.interpolate_at(fw, b);
                    let t = if has_drift {
                        raos.drift
                            .as_ref()
                            .map(|d| d.interpolate(c.omega_rad_s, b))
                            .unwrap_or_default()
                    } else {
                        [0.0; DOF]
                    };
                    for d in 0..DOF {
                        let at = offset + (j * DOF + d) * r.len + i;
                        force_re[at] = x[d].re;
                        force_im[at] = x[d].im;
                        if has_drift {
                            drift[at] = t[d];
                        }
                    }
                }
            }
            offset += r.len * nh * DOF;
        }
        Self {
            raos,
            field: Arc::new(WaveField::from_components(components.to_vec())),
            n_headings: nh,
            runs: runs.into(),
            force_re: force_re.into(),
            force_im: force_im.into(),
            drift: drift.into(),
            has_drift,
            re: vec![0.0; components.len()],
            im: vec![0.0; components.len()],
            grouped_re: vec![0.0; if identity { 0 } else { components.len() }],
            grouped_im: vec![0.0; if identity { 0 } else { components.len() }],
            order: (!identity).then(|| order.into()),
        }
    }

    /// The tables this model uses.
    pub fn raos(&self) -> &Arc<VesselRaos> {
        &self.raos
    }

    /// Loads at `time_s` on a craft at `eta` (NED, rad) moving with `nu` (BODY).
    /// `components` must be the ones given to `new` (same order). `nu` is not needed:
    /// the motion enters through the position in `eta` (see the module docs).
    /// Allocation-free.
    pub fn evaluate(
        &mut self,
        components: &[WaveComponent],
        time_s: f64,
        eta: &Vector6,
        _nu: &Vector6,
    ) -> WaveLoads {
        debug_assert_eq!(components.len(), self.re.len());
        if self.n_headings == 0 {
            return WaveLoads::default();
        }
        self.field
            .phasors_into(time_s, eta[0], eta[1], &mut self.re, &mut self.im);
        self.gather();
        self.loads(eta[5])
    }

    /// The phasors into the grouped order, if it is not the components' own.
    #[inline]
    fn gather(&mut self) {
        if let Some(order) = &self.order {
            for ((g_re, g_im), &k) in self
                .grouped_re
                .iter_mut()
                .zip(self.grouped_im.iter_mut())
                .zip(order.iter())
            {
                *g_re = self.re[k];
                *g_im = self.im[k];
            }
        }
    }

    /// Loads at `time_s` on a craft at `eta` in `field` (the sea whose components were
    /// given to `new`), and the elevation there, sum A_k cos(theta_k) (not ramped): one
    /// pass over the components for both, the elevation bit for bit `field.elevation`.
    pub fn evaluate_in(
        &mut self,
        field: &WaveField,
        time_s: f64,
        eta: &Vector6,
    ) -> (WaveLoads, f64) {
        debug_assert_eq!(field.components().len(), self.re.len());
        field.phasors_into(time_s, eta[0], eta[1], &mut self.re, &mut self.im);
        let zeta = sum(&self.re);
        if self.n_headings == 0 {
            return (WaveLoads::default(), zeta);
        }
        self.gather();
        (self.loads(eta[5]), zeta)
    }

    /// The loads from the phasors in `re`, `im` at heading `psi` (the same values on every
    /// CPU: a wider SIMD level runs the same operations in the same order).
    fn loads(&self, psi: f64) -> WaveLoads {
        #[cfg(target_arch = "x86_64")]
        if avx2() {
            // SAFETY: the CPU has AVX2 (detected at run time).
            return unsafe { self.loads_avx2(psi) };
        }
        self.loads_portable(psi)
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    fn loads_avx2(&self, psi: f64) -> WaveLoads {
        self.loads_with::<Avx2>(psi)
    }

    fn loads_portable(&self, psi: f64) -> WaveLoads {
        self.loads_with::<Portable>(psi)
    }

    #[inline(always)]
    fn loads_with<K: Sums>(&self, psi: f64) -> WaveLoads {
        let table = &self.raos.force;
        let mut tau1 = [0.0; DOF];
        let (mut p_re, mut p_im) = ([0.0; DOF], [0.0; DOF]);
        for r in self.runs.iter() {
            let (j0, j1, v) = table.heading_weight(r.direction_rad - psi);
            let (re, im) = match self.order {
                None => (&self.re, &self.im),
                Some(_) => (&self.grouped_re, &self.grouped_im),
            };
            let (re, im) = (&re[r.start..][..r.len], &im[r.start..][..r.len]);
            let at = |j: usize, d: usize| r.offset + (j * DOF + d) * r.len;
            // Re{X a} summed over the run at both headings, then weighted:
            // X = (1 - v) X_j0 + v X_j1.
            let len = r.len;
            if len < LANES {
                // A direction of its own (a sea of many directions): no sums to vectorise.
                let (a, b) = (at(j0, 0), at(j1, 0));
                let (ar, ai) = (
                    &self.force_re[a..][..DOF * len],
                    &self.force_im[a..][..DOF * len],
                );
                let (br, bi) = (
                    &self.force_re[b..][..DOF * len],
                    &self.force_im[b..][..DOF * len],
                );
                for i in 0..len {
                    let (x, y) = (re[i], im[i]);
                    let (ux, uy, vx, vy) = ((1.0 - v) * x, (1.0 - v) * y, v * x, v * y);
                    for d in 0..DOF {
                        let j = d * len + i;
                        tau1[d] += (ar[j] * ux - ai[j] * uy) + (br[j] * vx - bi[j] * vy);
                    }
                    if self.has_drift {
                        let (ta, tb) =
                            (&self.drift[a..][..DOF * len], &self.drift[b..][..DOF * len]);
                        for d in 0..DOF {
                            let j = d * len + i;
                            p_re[d] += ta[j] * ux + tb[j] * vx;
                            p_im[d] += ta[j] * uy + tb[j] * vy;
                        }
                    }
                }
                continue;
            }
            let (a, b) = (at(j0, 0), at(j1, 0));
            let (s0, s1) = K::first_order(
                &self.force_re[a..][..DOF * len],
                &self.force_im[a..][..DOF * len],
                &self.force_re[b..][..DOF * len],
                &self.force_im[b..][..DOF * len],
                re,
                im,
            );
            for d in 0..DOF {
                tau1[d] += (1.0 - v) * s0[d] + v * s1[d];
            }
            if self.has_drift {
                for d in 0..DOF {
                    let (a, b) = (at(j0, d), at(j1, d));
                    let (ta, tb) = (&self.drift[a..][..len], &self.drift[b..][..len]);
                    let [a_re, a_im, b_re, b_im] = K::drift(ta, tb, re, im);
                    p_re[d] += (1.0 - v) * a_re + v * b_re;
                    p_im[d] += (1.0 - v) * a_im + v * b_im;
                }
            }
        }
        let mut drift = Vector6::zeros();
        if self.has_drift {
            // Q = sum_k A_k e^{i theta_k}, in the components' order.
            let (q_re, q_im) = (sum(&self.re), sum(&self.im));
            for d in 0..DOF {
                drift[d] = p_re[d] * q_re + p_im[d] * q_im;
            }
        }
        WaveLoads {
            first_order: Vector6::from_column_slice(&tau1),
            drift,
        }
    }
}

/// The CPU has AVX2 (4 doubles per operation); detected once, then a cached flag.
#[cfg(target_arch = "x86_64")]
#[inline]
pub(crate) fn avx2() -> bool {
    std::is_x86_feature_detected!("avx2")
}

/// The component sums of the loads, each in LANES = 4 partial sums (lane l takes
/// components l, l + 4, ..), combined as (s0 + s2) + (s1 + s3), then the remainder in
/// order: a fixed order, so every implementation gives the same bits. One pass over a run
/// carries all the sums of its two headings (independent chains, and the phasors loaded
/// once).
trait Sums {
    /// Per DOF d, sum_k Re(X_k) Re(a_k) - Im(X_k) Im(a_k) at heading A and at heading B;
    /// the tables hold DOF arrays of the run's length each, one after the other.
    fn first_order(
        a_re: &[f64],
        a_im: &[f64],
        b_re: &[f64],
        b_im: &[f64],
        re: &[f64],
        im: &[f64],
    ) -> ([f64; DOF], [f64; DOF]);
    /// [sum T_a re, sum T_a im, sum T_b re, sum T_b im].
    fn drift(ta: &[f64], tb: &[f64], re: &[f64], im: &[f64]) -> [f64; 4];
}

const LANES: usize = 4;

#[inline(always)]
fn combine(l: &[f64; LANES]) -> f64 {
    (l[0] + l[2]) + (l[1] + l[3])
}

/// Plain Rust (what the compiler makes of it on any CPU).
struct Portable;

impl Sums for Portable {
    #[inline(always)]
    fn first_order(
        a_re: &[f64],
        a_im: &[f64],
        b_re: &[f64],
        b_im: &[f64],
        re: &[f64],
        im: &[f64],
    ) -> ([f64; DOF], [f64; DOF]) {
        let n = re.len();
        let im = &im[..n];
        let whole = n - n % LANES;
        let (mut s0, mut s1) = ([0.0; DOF], [0.0; DOF]);
        for d in 0..DOF {
            let (ar, ai) = (&a_re[d * n..][..n], &a_im[d * n..][..n]);
            let (br, bi) = (&b_re[d * n..][..n], &b_im[d * n..][..n]);
            let (mut acc0, mut acc1) = ([0.0; LANES], [0.0; LANES]);
            for k in (0..whole).step_by(LANES) {
                for l in 0..LANES {
                    let i = k + l;
                    acc0[l] += ar[i] * re[i] - ai[i] * im[i];
                    acc1[l] += br[i] * re[i] - bi[i] * im[i];
                }
            }
            let (mut x0, mut x1) = (combine(&acc0), combine(&acc1));
            for i in whole..n {
                x0 += ar[i] * re[i] - ai[i] * im[i];
                x1 += br[i] * re[i] - bi[i] * im[i];
            }
            s0[d] = x0;
            s1[d] = x1;
        }
        (s0, s1)
    }

    #[inline(always)]
    fn drift(ta: &[f64], tb: &[f64], re: &[f64], im: &[f64]) -> [f64; 4] {
        let n = re.len();
        let (ta, tb, im) = (&ta[..n], &tb[..n], &im[..n]);
        let whole = n - n % LANES;
        let mut acc = [[0.0; LANES]; 4];
        for k in (0..whole).step_by(LANES) {
            for l in 0..LANES {
                let i = k + l;
                acc[0][l] += ta[i] * re[i];
                acc[1][l] += ta[i] * im[i];
                acc[2][l] += tb[i] * re[i];
                acc[3][l] += tb[i] * im[i];
            }
        }
        let mut out = [0.0; 4];
        for (o, a) in out.iter_mut().zip(&acc) {
            *o = combine(a);
        }
        for i in whole..n {
            out[0] += ta[i] * re[i];
            out[1] += ta[i] * im[i];
            out[2] += tb[i] * re[i];
            out[3] += tb[i] * im[i];
        }
        out
    }
}

/// The same sums, four lanes in one AVX register (only called once AVX2 is detected).
#[cfg(target_arch = "x86_64")]
struct Avx2;

#[cfg(target_arch = "x86_64")]
impl Sums for Avx2 {
    #[inline(always)]
    fn first_order(
        a_re: &[f64],
        a_im: &[f64],
        b_re: &[f64],
        b_im: &[f64],
        re: &[f64],
        im: &[f64],
    ) -> ([f64; DOF], [f64; DOF]) {
        use std::arch::x86_64::*;
        let n = re.len();
        let im = &im[..n];
        assert!(a_re.len() >= DOF * n && a_im.len() >= DOF * n);
        assert!(b_re.len() >= DOF * n && b_im.len() >= DOF * n);
        let whole = n - n % LANES;
        let (mut s0, mut s1) = ([0.0; DOF], [0.0; DOF]);
        // SAFETY: AVX2 was detected before any call (`avx2()`); every load reads 4
        // elements at k + d n <= whole - 4 + d n < (d + 1) n, inside slices of DOF n.
        unsafe {
            let mut acc0 = [_mm256_setzero_pd(); DOF];
            let mut acc1 = [_mm256_setzero_pd(); DOF];
            for k in (0..whole).step_by(LANES) {
                let x = _mm256_loadu_pd(re.as_ptr().add(k));
                let y = _mm256_loadu_pd(im.as_ptr().add(k));
                for d in 0..DOF {
                    let i = d * n + k;
                    let ta = _mm256_sub_pd(
                        _mm256_mul_pd(_mm256_loadu_pd(a_re.as_ptr().add(i)), x),
                        _mm256_mul_pd(_mm256_loadu_pd(a_im.as_ptr().add(i)), y),
                    );
                    let tb = _mm256_sub_pd(
                        _mm256_mul_pd(_mm256_loadu_pd(b_re.as_ptr().add(i)), x),
                        _mm256_mul_pd(_mm256_loadu_pd(b_im.as_ptr().add(i)), y),
                    );
                    acc0[d] = _mm256_add_pd(acc0[d], ta);
                    acc1[d] = _mm256_add_pd(acc1[d], tb);
                }
            }
            for d in 0..DOF {
                s0[d] = combine(&lanes(acc0[d]));
                s1[d] = combine(&lanes(acc1[d]));
            }
        }
        for d in 0..DOF {
            let (ar, ai) = (&a_re[d * n..][..n], &a_im[d * n..][..n]);
            let (br, bi) = (&b_re[d * n..][..n], &b_im[d * n..][..n]);
            for i in whole..n {
                s0[d] += ar[i] * re[i] - ai[i] * im[i];
                s1[d] += br[i] * re[i] - bi[i] * im[i];
            }
        }
        (s0, s1)
    }

    #[inline(always)]
    fn drift(ta: &[f64], tb: &[f64], re: &[f64], im: &[f64]) -> [f64; 4] {
        use std::arch::x86_64::*;
        let n = re.len();
        let (ta, tb, im) = (&ta[..n], &tb[..n], &im[..n]);
        let whole = n - n % LANES;
        let mut out = [0.0; 4];
        // SAFETY: as in `first_order`; loads at k <= whole - 4 of slices n long.
        unsafe {
            let mut acc = [_mm256_setzero_pd(); 4];
            for k in (0..whole).step_by(LANES) {
                let x = _mm256_loadu_pd(re.as_ptr().add(k));
                let y = _mm256_loadu_pd(im.as_ptr().add(k));
                let a = _mm256_loadu_pd(ta.as_ptr().add(k));
                let b = _mm256_loadu_pd(tb.as_ptr().add(k));
                acc[0] = _mm256_add_pd(acc[0], _mm256_mul_pd(a, x));
                acc[1] = _mm256_add_pd(acc[1], _mm256_mul_pd(a, y));
                acc[2] = _mm256_add_pd(acc[2], _mm256_mul_pd(b, x));
                acc[3] = _mm256_add_pd(acc[3], _mm256_mul_pd(b, y));
            }
            for (o, a) in out.iter_mut().zip(acc) {
                *o = combine(&lanes(a));
            }
        }
        for i in whole..n {
            out[0] += ta[i] * re[i];
            out[1] += ta[i] * im[i];
            out[2] += tb[i] * re[i];
            out[3] += tb[i] * im[i];
        }
        out
    }
}

/// The four lanes of a register.
#[cfg(target_arch = "x86_64")]
#[inline(always)]
unsafe fn lanes(v: std::arch::x86_64::__m256d) -> [f64; LANES] {
    let mut l = [0.0; LANES];
    // SAFETY: stores 4 doubles into an array of 4 (AVX is there, see the callers).
    unsafe { std::arch::x86_64::_mm256_storeu_pd(l.as_mut_ptr(), v) };
    l
}

/// A sum in LANES partial sums (lane l takes the values l, l + 4, .. of the whole
/// sequence), fed in pieces whose lengths are multiples of LANES but the last, combined
/// as (s0 + s2) + (s1 + s3) plus the remainder in order: the same bits however the
/// sequence is cut.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct LaneSum {
    acc: [f64; LANES],
    rest: f64,
}

impl LaneSum {
    #[inline(always)]
    pub(crate) fn add(&mut self, x: &[f64]) {
        let whole = x.len() - x.len() % LANES;
        for c in x[..whole].chunks_exact(LANES) {
            for l in 0..LANES {
                self.acc[l] += c[l];
            }
        }
        for v in &x[whole..] {
            self.rest += v;
        }
    }

    #[inline(always)]
    pub(crate) fn total(&self) -> f64 {
        combine(&self.acc) + self.rest
    }
}

/// The sum of `x` as `LaneSum` sums it.
#[inline(always)]
fn sum(x: &[f64]) -> f64 {
    let mut s = LaneSum::default();
    s.add(x);
    s.total()
}

/// sin and cos of `x` together, branch-free so that the phase loop vectorises (the phase
/// of every component is needed at every step). x = n pi/2 + r, |r| <= pi/4, with pi/2
/// split into a 33-bit head (exact times n < 2^20, i.e. |x| < 1.6e6; beyond, the error
/// grows like |x| 1e-22, far below the rounding of omega t itself) and a tail; then the
/// Taylor series of sin r and cos r to r^15 and r^16 (truncation below 5e-17). The
/// quadrant n mod 4 is read from the low bits of the rounded n and applied with bit masks
/// (integer lane operations every SIMD level has).
#[inline(always)]
pub(crate) fn sin_cos(x: f64) -> (f64, f64) {
    const PIO2_HI: f64 = 1.570_796_326_734_125_6; // pi/2 to 33 bits
    const PIO2_LO: f64 = 6.077_100_506_506_192e-11; // pi/2 - PIO2_HI
    const ROUND: f64 = 6_755_399_441_055_744.0; // 1.5 * 2^52: adding it rounds to an integer
    const S: [f64; 7] = [
        -1.0 / 6.0,
        1.0 / 120.0,
        -1.0 / 5_040.0,
        1.0 / 362_880.0,
        -1.0 / 39_916_800.0,
        1.0 / 6_227_020_800.0,
        -1.0 / 1_307_674_368_000.0,
    ];
    const C: [f64; 8] = [
        -1.0 / 2.0,
        1.0 / 24.0,
        -1.0 / 720.0,
        1.0 / 40_320.0,
        -1.0 / 3_628_800.0,
        1.0 / 479_001_600.0,
        -1.0 / 87_178_291_200.0,
        1.0 / 20_922_789_888_000.0,
    ];
    let shifted = x * std::f64::consts::FRAC_2_PI + ROUND;
    let n = shifted - ROUND;
    let r = (x - n * PIO2_HI) - n * PIO2_LO;
    let z = r * r;
    let ps = S[0] + z * (S[1] + z * (S[2] + z * (S[3] + z * (S[4] + z * (S[5] + z * S[6])))));
    let sr = r + r * z * ps;
    let pc = C[0]
        + z * (C[1] + z * (C[2] + z * (C[3] + z * (C[4] + z * (C[5] + z * (C[6] + z * C[7]))))));
    let cr = 1.0 + z * pc;
    // Quadrant q = n mod 4 (the low mantissa bits of `shifted`, two's complement for
    // negative n): (sin, cos) = (sr, cr), (cr, -sr), (-sr, -cr), (-cr, sr).
    let q = shifted.to_bits();
    let odd = 0u64.wrapping_sub(q & 1); // all ones in quadrants 1 and 3
    let (sb, cb) = (sr.to_bits(), cr.to_bits());
    let s0 = (cb & odd) | (sb & !odd);
    let c0 = (sb & odd) | (cb & !odd);
    let sign_s = (q & 2) << 62;
    let sign_c = ((q + 1) & 2) << 62;
    (f64::from_bits(s0 ^ sign_s), f64::from_bits(c0 ^ sign_c))
}

#[cfg(test)]
mod tests {
    use super::sin_cos;

    #[test]
    fn fast_sin_cos_agrees_with_libm() {
        let mut worst: f64 = 0.0;
        let mut x = -2.0e6;
        while x < 2.0e6 {
            let (s, c) = sin_cos(x);
            worst = worst.max((s - x.sin()).abs()).max((c - x.cos()).abs());
            x += 12.345_678_9;
        }
        for i in 0..100_000 {
            let x = -20.0 + i as f64 * 4e-4;
            let (s, c) = sin_cos(x);
            worst = worst.max((s - x.sin()).abs()).max((c - x.cos()).abs());
        }
        assert!(worst < 1e-15, "worst {worst:e}");
        assert!(sin_cos(f64::NAN).0.is_nan());
    }

    #[test]
    fn every_simd_level_gives_the_same_bits() {
        use super::*;
        use crate::model::environment::rao::froude_krylov::{froude_krylov_raos, BoxPontoon};
        let p = |y| BoxPontoon {
            length_m: 2.0,
            beam_m: 0.19,
            draft_m: 0.1,
            x_m: -0.2,
            y_m: y,
        };
        let freqs: Vec<f64> = (0..60).map(|i| 0.1 + 0.1 * i as f64).collect();
        let raos = froude_krylov_raos(&[p(-0.4), p(0.4)], &freqs, 36, 1025.0, 9.81).unwrap();
        // 3 directions of 7 components (runs not a multiple of the lanes) and a lone one.
        let mut comps = Vec::new();
        for (m, chi) in [0.3, 2.0, -1.0, 2.9].iter().enumerate() {
            for i in 0..if m == 3 { 1 } else { 7 } {
                let w = 0.4 + 0.3 * i as f64 + 0.05 * m as f64;
                comps.push(WaveComponent {
                    omega_rad_s: w,
                    amplitude_m: 0.1 + 0.01 * i as f64,
                    direction_to_rad: *chi,
                    wavenumber_rad_m: w * w / 9.81,
                    phase_rad: 0.7 * i as f64 + m as f64,
                });
            }
        }
        let mut model = WaveLoadModel::new(Arc::new(raos), &comps);
        let field = WaveField::from_components(comps.clone());
        let (mut re, mut im) = (vec![0.0; comps.len()], vec![0.0; comps.len()]);
        for k in 0..50 {
            let t = 3.7 * k as f64;
            let eta = Vector6::new(10.0 * k as f64, -3.0, 0.0, 0.0, 0.0, 0.2 * k as f64);
            let l = model.evaluate(&comps, t, &eta, &Vector6::zeros());
            assert_eq!(l, model.loads_portable(eta[5]), "loads at step {k}");
            field.phasors_portable(t, eta[0], eta[1], &mut re, &mut im);
            assert_eq!(
                (re.clone(), im.clone()),
                (model.re.clone(), model.im.clone())
            );
            let z = field.elevation(t, eta[0], eta[1]);
            assert_eq!(
                z.to_bits(),
                field.elevation_portable(t, eta[0], eta[1]).to_bits()
            );
            assert_eq!(z.to_bits(), sum(&re).to_bits());
        }
    }

    #[test]
    fn empty_tables_give_no_loads() {
        use super::*;
        let c = WaveComponent {
            omega_rad_s: 0.8,
            amplitude_m: 1.0,
            direction_to_rad: 1.0,
            wavenumber_rad_m: 0.065,
            phase_rad: 0.0,
        };
        let mut m = WaveLoadModel::new(Arc::new(VesselRaos::default()), &[c]);
        let l = m.evaluate(&[c], 3.0, &Vector6::zeros(), &Vector6::zeros());
        assert_eq!(l, WaveLoads::default());
    }
}
