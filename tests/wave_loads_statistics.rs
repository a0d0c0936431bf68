//! Wave loads from RAO tables: a long run's mean drift equals rho g sum F2 A_k^2 (the tables
//! are dimensional, so F2 already holds rho g), Newman's O(N) form equals the double sum,
//! a regular wave reproduces the table, the craft's motion gives the encounter frequency.

// DOF-indexed tables side by side read clearer with indices.
#![allow(clippy::needless_range_loop)]

#[path = "dynamics_support/csv.rs"]
mod csv_table;
mod rao_support;

use std::f64::consts::PI;
use std::sync::Arc;

use csv_table::read_csv;
use rao_support::{reference_dir, repo_config};
use vessel_sim::config::rao_files::read_mss_json;
use vessel_sim::model::environment::rao::{Complex, RaoTable, VesselRaos};
use vessel_sim::model::environment::wave_loads::WaveLoadModel;
use vessel_sim::model::environment::waves::{encounter_frequency, WaveComponent};
use vessel_sim::model::rng::Rng;
use vessel_sim::model::Vector6;

const G: f64 = 9.81;

fn supply() -> Arc<VesselRaos> {
    Arc::new(read_mss_json(&repo_config().join("raos/supply_mss_vessel.json")).unwrap())
}

/// JONSWAP (Hs, omega0, gamma = 3.3) per physics.md section 5, in m^2 s.
fn jonswap(omega: f64, hs: f64, omega0: f64) -> f64 {
    let t0 = 2.0 * PI / omega0;
    let (a, b) = (487.0 * hs * hs / t0.powi(4), 1949.0 / t0.powi(4));
    let gamma: f64 = 3.3;
    let sigma = if omega <= omega0 { 0.07 } else { 0.09 };
    let r = (-(omega - omega0).powi(2) / (2.0 * sigma * sigma * omega0 * omega0)).exp();
    (1.0 - 0.287 * gamma.ln()) * a * omega.powi(-5) * (-b * omega.powi(-4)).exp() * gamma.powf(r)
}

/// A sea of n_freq x directions components, frequencies drawn inside each bin (so the sum
/// does not repeat), cos^2 spreading over the given directions (one direction: long-crested).
fn sea(seed: u64, n_freq: usize, mean_to: f64, spread: &[f64]) -> Vec<WaveComponent> {
    let mut rng = Rng::new(seed);
    let (w_lo, w_hi) = (0.25, 2.0);
    let dw = (w_hi - w_lo) / n_freq as f64;
    let weights: Vec<f64> = spread.iter().map(|m| m.cos().powi(2)).collect();
    let wsum: f64 = weights.iter().sum();
    let mut out = Vec::new();
    let nm = spread.len() as f64;
    for i in 0..n_freq {
        for (k, (m, w)) in spread.iter().zip(&weights).enumerate() {
            // Each component its own frequency, random within its own slice of the bin:
            // equal (or nearly equal) frequencies would leave Newman cross terms at
            // difference frequencies too low to average out over the run.
            let slot = (k as f64 + 0.5 + 0.6 * (rng.uniform() - 0.5)) / nm;
            let omega = w_lo + dw * (i as f64 + slot);
            out.push(WaveComponent {
                omega_rad_s: omega,
                amplitude_m: (2.0 * jonswap(omega, 4.0, 0.63) * dw * w / wsum).sqrt(),
                direction_to_rad: mean_to + m,
                wavenumber_rad_m: omega * omega / G,
                phase_rad: rng.uniform_in(0.0, 2.0 * PI),
            });
        }
    }
    out
}

/// The supply vessel's MSS JSON read here with serde_json alone (not the crate's reader):
/// first-order force RAOs as Re/Im and mean drift, on the file's (omega, heading) grid.
struct RawTables {
    w_force: Vec<f64>,
    w_drift: Vec<f64>,
    headings: Vec<f64>,
    /// [dof][i][j] -> (Re, Im), N/m.
    force: Vec<Vec<Vec<(f64, f64)>>>,
    /// [cell][i][j], N/m^2; cells 0, 1, 2 = surge, sway, yaw (MSS's order).
    drift: Vec<Vec<Vec<f64>>>,
}

fn raw_tables() -> RawTables {
    let text = std::fs::read_to_string(repo_config().join("raos/supply_mss_vessel.json")).unwrap();
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    let vec1 = |x: &serde_json::Value| -> Vec<f64> {
        x.as_array()
            .unwrap()
            .iter()
            .map(|y| y.as_f64().unwrap())
            .collect()
    };
    let grid = |x: &serde_json::Value| -> Vec<Vec<f64>> {
        x.as_array().unwrap().iter().map(&vec1).collect()
    };
    let force = (0..6)
        .map(|d| {
            let amp = grid(&v["forceRAO"]["amp"][d]);
            let ph = grid(&v["forceRAO"]["phase"][d]);
            amp.iter()
                .zip(&ph)
                .map(|(ra, rp)| {
                    ra.iter()
                        .zip(rp)
                        .map(|(a, p)| (a * p.cos(), a * p.sin()))
                        .collect()
                })
                .collect()
        })
        .collect();
    RawTables {
        w_force: vec1(&v["forceRAO"]["w"]),
        w_drift: vec1(&v["driftfrc"]["w"]),
        headings: vec1(&v["headings_rad"]),
        force,
        drift: (0..3).map(|c| grid(&v["driftfrc"]["amp"][c])).collect(),
    }
}

/// Bilinear weights on the grid: linear in omega (end values held), linear in the heading
/// on the file's uniform 0-350 deg grid, periodic.
fn weights(w: &[f64], headings: &[f64], omega: f64, beta: f64) -> [(usize, usize, f64); 4] {
    let (i, ti) = if omega <= w[0] {
        (0, 0.0)
    } else if omega >= w[w.len() - 1] {
        (w.len() - 2, 1.0)
    } else {
        let i = w.iter().rposition(|x| *x <= omega).unwrap();
        (i, (omega - w[i]) / (w[i + 1] - w[i]))
    };
    let step = 2.0 * PI / headings.len() as f64;
    assert!((headings[1] - headings[0] - step).abs() < 1e-9);
    let b = beta.rem_euclid(2.0 * PI) / step;
    let j = (b.floor() as usize) % headings.len();
    let tj = b - b.floor();
    let j1 = (j + 1) % headings.len();
    [
        (i, j, (1.0 - ti) * (1.0 - tj)),
        (i + 1, j, ti * (1.0 - tj)),
        (i, j1, (1.0 - ti) * tj),
        (i + 1, j1, ti * tj),
    ]
}

impl RawTables {
    /// Mean drift coefficient F2 (BODY, 6 DOF) at (omega, beta).
    fn drift(&self, omega: f64, beta: f64) -> [f64; 6] {
        let mut out = [0.0; 6];
        for (i, j, wt) in weights(&self.w_drift, &self.headings, omega, beta) {
            for (cell, dof) in [(0, 0), (1, 1), (2, 5)] {
                out[dof] += wt * self.drift[cell][i][j];
            }
        }
        out
    }

    /// |X(omega, beta)|^2 of the first-order force RAO, Re and Im interpolated.
    fn force_norm_sqr(&self, omega: f64, beta: f64) -> [f64; 6] {
        let mut out = [0.0; 6];
        for d in 0..6 {
            let (mut re, mut im) = (0.0, 0.0);
            for (i, j, wt) in weights(&self.w_force, &self.headings, omega, beta) {
                re += wt * self.force[d][i][j].0;
                im += wt * self.force[d][i][j].1;
            }
            out[d] = re * re + im * im;
        }
        out
    }
}

/// Run `duration_s` at `dt_s`: time means of first order and drift, variance of first order.
fn run(
    raos: &Arc<VesselRaos>,
    comps: &[WaveComponent],
    eta: Vector6,
    duration_s: f64,
    dt_s: f64,
) -> (Vector6, Vector6, Vector6) {
    let mut model = WaveLoadModel::new(raos.clone(), comps);
    let n = (duration_s / dt_s) as usize;
    let (mut m1, mut m2, mut sq) = (Vector6::zeros(), Vector6::zeros(), Vector6::zeros());
    for i in 0..n {
        let l = model.evaluate(comps, i as f64 * dt_s, &eta, &Vector6::zeros());
        m1 += l.first_order;
        m2 += l.drift;
        sq += l.first_order.component_mul(&l.first_order);
    }
    let nf = n as f64;
    (
        m1 / nf,
        m2 / nf,
        sq / nf - (m1 / nf).component_mul(&(m1 / nf)),
    )
}

#[test]
fn long_run_mean_drift_is_sum_of_f2_a_squared() {
    let raos = supply();
    let table = raw_tables();
    // Head sea, long-crested: ship heading North, waves travelling South (beta = 180 deg);
    // then a short-crested sea from the port bow on a ship heading 30 deg.
    let cases = [
        (0.0, PI, vec![0.0]),
        (
            30.0_f64.to_radians(),
            30.0_f64.to_radians() + 135.0_f64.to_radians(),
            vec![-1.2, -0.6, 0.0, 0.6, 1.2],
        ),
    ];
    for (psi, to, spread) in cases {
        let comps = sea(7, 200 / spread.len(), to, &spread);
        let mut expected = Vector6::zeros();
        let mut variance = Vector6::zeros();
        for c in &comps {
            // The expectation from the raw table: F2 and |X|^2 at the wave's heading
            // relative to the bow, beta = direction of travel - psi.
            let beta = c.direction_to_rad - psi;
            let f2 = table.drift(c.omega_rad_s, beta);
            let x2 = table.force_norm_sqr(c.omega_rad_s, beta);
            for d in 0..6 {
                expected[d] += f2[d] * c.amplitude_m.powi(2);
                variance[d] += 0.5 * x2[d] * c.amplitude_m.powi(2);
            }
        }
        let eta = Vector6::new(120.0, -40.0, 0.0, 0.0, 0.0, psi);
        let (m1, m2, var1) = run(&raos, &comps, eta, 12.0 * 3600.0, 0.5);
        let big = expected.amax();
        println!("psi {psi:.2}: mean drift {m2:?}\n  expected {expected:?}");
        for d in 0..6 {
            if expected[d].abs() > 0.05 * big {
                let rel = (m2[d] - expected[d]).abs() / expected[d].abs();
                println!("  dof {d}: mean drift relative error {rel:.4}");
                assert!(rel <= 0.02, "dof {d}: mean {} vs {}", m2[d], expected[d]);
            }
            if variance[d] > 0.0 {
                let sd = variance[d].sqrt();
                assert!(
                    m1[d].abs() < 0.02 * sd,
                    "dof {d}: first order mean {}",
                    m1[d]
                );
                let rel = (var1[d] - variance[d]).abs() / variance[d];
                println!("  dof {d}: first-order variance relative error {rel:.4}");
                assert!(
                    rel <= 0.05,
                    "dof {d}: variance {} vs {}",
                    var1[d],
                    variance[d]
                );
            }
        }
        if spread.len() == 1 {
            assert!(m2[0] < 0.0, "a head sea pushes the ship astern: {}", m2[0]);
        } else {
            // Waves from the port bow travel to starboard: pushed to starboard.
            assert!(m2[1] > 0.0, "sway drift {}", m2[1]);
        }
    }
}

#[test]
fn regular_wave_reproduces_the_table() {
    let raos = supply();
    let json: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(repo_config().join("raos/supply_mss_vessel.json")).unwrap(),
    )
    .unwrap();
    let (i, j) = (14, 15); // a grid point: omega = w[14], beta = 150 deg
    let omega = json["forceRAO"]["w"][i].as_f64().unwrap();
    let beta = json["headings_rad"][j].as_f64().unwrap();
    let psi = 0.4;
    let c = WaveComponent {
        omega_rad_s: omega,
        amplitude_m: 1.5,
        direction_to_rad: beta + psi,
        wavenumber_rad_m: omega * omega / G,
        phase_rad: 0.7,
    };
    let mut model = WaveLoadModel::new(raos.clone(), &[c]);
    let (n, e) = (35.0, -12.0);
    let eta = Vector6::new(n, e, 0.0, 0.0, 0.0, psi);
    let f2 = json["driftfrc"]["amp"][0][i][j].as_f64().unwrap();
    for t in [0.0, 1.3, 7.7, 100.1] {
        let l = model.evaluate(&[c], t, &eta, &Vector6::zeros());
        let theta = omega * t
            - c.wavenumber_rad_m * (n * c.direction_to_rad.cos() + e * c.direction_to_rad.sin())
            + c.phase_rad;
        for d in 0..6 {
            let amp = json["forceRAO"]["amp"][d][i][j].as_f64().unwrap();
            let ph = json["forceRAO"]["phase"][d][i][j].as_f64().unwrap();
            let expect = amp * c.amplitude_m * (theta + ph).cos();
            assert!(
                (l.first_order[d] - expect).abs() <= 1e-9 * amp * c.amplitude_m + 1e-9,
                "t {t} dof {d}: {} vs {expect}",
                l.first_order[d]
            );
        }
        // One component: the Newman drift is its mean drift, constant.
        // (driftfrc.w is forceRAO.w rounded to 4 digits: a hair off the grid point.)
        assert!(
            (l.drift[0] - f2 * 1.5 * 1.5).abs() <= 2e-3 * f2.abs(),
            "{} vs {}",
            l.drift[0],
            f2 * 2.25
        );
        let yaw = json["driftfrc"]["amp"][2][i][j].as_f64().unwrap();
        assert!(
            (l.drift[5] - yaw * 1.5 * 1.5).abs() <= 2e-3 * yaw.abs(),
            "yaw {} vs {}",
            l.drift[5],
            yaw * 2.25
        );
    }
}

#[test]
fn newman_form_equals_the_double_sum() {
    let raos = supply();
    let drift = raos.drift.clone().unwrap();
    let comps = sea(3, 3, 2.5, &[-0.8, 0.1, 0.9]);
    let psi = -0.3;
    let eta = Vector6::new(-15.0, 60.0, 0.0, 0.0, 0.0, psi);
    let mut model = WaveLoadModel::new(raos.clone(), &comps);
    for t in [0.0, 11.0, 123.4] {
        let l = model.evaluate(&comps, t, &eta, &Vector6::zeros());
        let theta: Vec<f64> = comps
            .iter()
            .map(|c| {
                c.omega_rad_s * t
                    - c.wavenumber_rad_m
                        * (eta[0] * c.direction_to_rad.cos() + eta[1] * c.direction_to_rad.sin())
                    + c.phase_rad
            })
            .collect();
        let tkk: Vec<[f64; 6]> = comps
            .iter()
            .map(|c| drift.interpolate(c.omega_rad_s, c.direction_to_rad - psi))
            .collect();
        for d in 0..6 {
            let mut sum = 0.0;
            for (a, ca) in comps.iter().enumerate() {
                for (b, cb) in comps.iter().enumerate() {
                    sum += ca.amplitude_m
                        * cb.amplitude_m
                        * 0.5
                        * (tkk[a][d] + tkk[b][d])
                        * (theta[a] - theta[b]).cos();
                }
            }
            assert!(
                (l.drift[d] - sum).abs() <= 1e-9 * sum.abs().max(1.0),
                "t {t} dof {d}"
            );
        }
    }
}

#[test]
fn encounter_frequency_matches_mss_and_arises_from_motion() {
    // Eq. (25) against MSS's encounter.m.
    let mss = read_csv(&reference_dir().join("fossen/encounter_frequency_mss.csv"));
    for v in &mss.rows {
        let we = encounter_frequency(v[0], v[1], v[2].to_radians());
        assert!(
            (we - v[3]).abs() <= 1e-12 * v[3].abs().max(1.0),
            "{v:?}: {we}"
        );
    }
    // A craft sailing at U through one component: the load's zero crossings count omega_e.
    let raos = supply();
    let omega = 0.8;
    for (beta, u) in [(PI, 4.0), (0.0, 3.0), (PI / 3.0, 5.0)] {
        let psi = 0.2;
        let c = WaveComponent {
            omega_rad_s: omega,
            amplitude_m: 1.0,
            direction_to_rad: beta + psi,
            wavenumber_rad_m: omega * omega / G,
            phase_rad: 0.3,
        };
        let mut model = WaveLoadModel::new(raos.clone(), &[c]);
        let (dt, duration) = (0.01, 2000.0);
        let (mut crossings, mut prev, mut first, mut last) = (0usize, 0.0_f64, None, 0.0);
        let n = (duration / dt) as usize;
        for i in 0..n {
            let t = i as f64 * dt;
            let eta = Vector6::new(u * t * psi.cos(), u * t * psi.sin(), 0.0, 0.0, 0.0, psi);
            let x = model.evaluate(&[c], t, &eta, &Vector6::zeros()).first_order[2];
            if i > 0 && (prev < 0.0) != (x < 0.0) {
                crossings += 1;
                first.get_or_insert(t);
                last = t;
            }
            prev = x;
        }
        let measured = PI * (crossings - 1) as f64 / (last - first.unwrap());
        let expected = encounter_frequency(omega, u, beta);
        assert!(
            (measured - expected).abs() <= 2e-3 * expected,
            "beta {beta}: measured {measured} vs (25) {expected}"
        );
    }
}

#[test]
fn loads_depend_on_the_relative_heading_only() {
    let raos = supply();
    let comps = sea(11, 20, 1.0, &[-0.5, 0.0, 0.5]);
    let turned: Vec<WaveComponent> = comps
        .iter()
        .map(|c| WaveComponent {
            direction_to_rad: c.direction_to_rad + 2.0,
            ..*c
        })
        .collect();
    let mut a = WaveLoadModel::new(raos.clone(), &comps);
    let mut b = WaveLoadModel::new(raos.clone(), &turned);
    for t in [0.0, 5.5, 77.0] {
        let la = a.evaluate(
            &comps,
            t,
            &Vector6::new(0.0, 0.0, 0.0, 0.0, 0.0, 0.1),
            &Vector6::zeros(),
        );
        let lb = b.evaluate(
            &turned,
            t,
            &Vector6::new(0.0, 0.0, 0.0, 0.0, 0.0, 2.1),
            &Vector6::zeros(),
        );
        assert!((la.first_order - lb.first_order).amax() <= 1e-6 * la.first_order.amax());
        assert!((la.drift - lb.drift).amax() <= 1e-6 * la.drift.amax());
    }
}

#[test]
fn heading_interpolation_is_on_real_and_imaginary_parts_across_the_wrap() {
    // Phases 170 deg at beta = 0 and -170 deg at the last heading (350 deg): half-way
    // (355 deg) the complex mean, amplitude cos 10 deg, phase 180 deg (not 0).
    let heads: Vec<f64> = (0..36).map(|j| (j as f64 * 10.0).to_radians()).collect();
    let mut values = vec![[Complex::new(0.0, 0.0); 6]; 2 * 36];
    for i in 0..2 {
        values[i * 36] = [Complex::from_polar(1.0, 170f64.to_radians()); 6];
        values[i * 36 + 35] = [Complex::from_polar(1.0, -170f64.to_radians()); 6];
    }
    let t = RaoTable::new(vec![0.5, 1.0], heads, values).unwrap();
    let x = t.interpolate(0.75, 355f64.to_radians())[0];
    assert!((x.norm() - 10f64.to_radians().cos()).abs() < 1e-12, "{x}");
    assert!((x.arg().abs() - PI).abs() < 1e-12, "{x}");
    let y = t.interpolate(0.75, -5f64.to_radians())[0];
    assert!((x - y).norm() < 1e-12);
}
