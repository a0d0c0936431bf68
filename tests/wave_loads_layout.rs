//! The wave loads and elevation after their restructuring for speed (arrays per quantity,
//! per-direction runs of tables, vectorised sums, one pass for the elevation and the loads)
//! against the form they had before it, written out here as it was: per component the
//! phase and libm-free sin/cos, the heading weights on the phasor, the rows interpolated in
//! frequency at the table's headings; the elevation with libm's cos. Equal within 1e-12 of
//! the load's size, on the supply vessel's MSS table with drift (a long-crested and a
//! spread sea, and 200 components of 200 directions) and on the Otter's Froude-Krylov
//! pontoons in the default scenario's sea, at times up to a day and positions kilometres
//! out, while the craft turns through every heading.

#![allow(clippy::needless_range_loop)]

use std::f64::consts::PI;
use std::path::Path;
use std::sync::Arc;

use vessel_sim::config::rao_files::read_mss_json;
use vessel_sim::config::scenario::Scenario;
use vessel_sim::model::environment::rao::{VesselRaos, DOF};
use vessel_sim::model::environment::wave_loads::WaveLoadModel;
use vessel_sim::model::environment::waves::{WaveComponent, WaveField};
use vessel_sim::model::rng::Rng;
use vessel_sim::model::Vector6;

/// The loads as computed before: (first order, drift).
fn reference_loads(
    raos: &VesselRaos,
    comps: &[WaveComponent],
    time_s: f64,
    eta: &Vector6,
) -> ([f64; DOF], [f64; DOF]) {
    let table = &raos.force;
    let heads = &table.headings_rad;
    let has_drift = raos.drift.as_ref().is_some_and(|d| !d.is_empty());
    let (mut tau1, mut p_re, mut p_im) = ([0.0; DOF], [0.0; DOF], [0.0; DOF]);
    let (mut q_re, mut q_im) = (0.0, 0.0);
    for c in comps {
        let fw = table.frequency_weight(c.omega_rad_s);
        let (s, co) = c.direction_to_rad.sin_cos();
        let (kn, ke) = (c.wavenumber_rad_m * co, c.wavenumber_rad_m * s);
        let theta = c.omega_rad_s * time_s - (kn * eta[0] + ke * eta[1]) + c.phase_rad;
        let (ar, ai) = (c.amplitude_m * theta.cos(), c.amplitude_m * theta.sin());
        let (j0, j1, v) = table.heading_weight(c.direction_to_rad - eta[5]);
        let xa = table.interpolate_at(fw, heads[j0]);
        let xb = table.interpolate_at(fw, heads[j1]);
        let (ua_r, ua_i, vb_r, vb_i) = ((1.0 - v) * ar, (1.0 - v) * ai, v * ar, v * ai);
        for d in 0..DOF {
            tau1[d] += xa[d].re * ua_r - xa[d].im * ua_i + xb[d].re * vb_r - xb[d].im * vb_i;
        }
        if has_drift {
            let dr = raos.drift.as_ref().unwrap();
            let (ta, tb) = (
                dr.interpolate(c.omega_rad_s, heads[j0]),
                dr.interpolate(c.omega_rad_s, heads[j1]),
            );
            for d in 0..DOF {
                p_re[d] += ta[d] * ua_r + tb[d] * vb_r;
                p_im[d] += ta[d] * ua_i + tb[d] * vb_i;
            }
            q_re += ar;
            q_im += ai;
        }
    }
    let mut drift = [0.0; DOF];
    for d in 0..DOF {
        drift[d] = p_re[d] * q_re + p_im[d] * q_im;
    }
    (tau1, drift)
}

fn reference_elevation(comps: &[WaveComponent], time_s: f64, north: f64, east: f64) -> f64 {
    comps
        .iter()
        .map(|c| c.amplitude_m * c.phase_at(time_s, north, east).cos())
        .sum()
}

fn close(got: &[f64], want: &[f64], what: &str) -> f64 {
    let scale = want.iter().fold(0.0f64, |a, x| a.max(x.abs()));
    let worst = got
        .iter()
        .zip(want)
        .fold(0.0f64, |a, (g, w)| a.max((g - w).abs()));
    assert!(
        worst <= 1e-12 * scale,
        "{what}: {got:?} against {want:?} (difference {worst:e}, scale {scale:e})"
    );
    if scale > 0.0 {
        worst / scale
    } else {
        0.0
    }
}

fn check(raos: Arc<VesselRaos>, comps: Vec<WaveComponent>, name: &str) {
    let mut model = WaveLoadModel::new(raos.clone(), &comps);
    let field = WaveField::from_components(comps.clone());
    let mut rng = Rng::new(5);
    let (mut worst, mut drift_seen, mut load_seen) = (0.0f64, 0.0f64, 0.0f64);
    for k in 0..400 {
        let t = if k < 200 {
            0.37 * k as f64
        } else {
            rng.uniform_in(0.0, 86_400.0)
        };
        let eta = Vector6::new(
            rng.uniform_in(-3000.0, 3000.0),
            rng.uniform_in(-3000.0, 3000.0),
            0.0,
            0.0,
            0.0,
            // every heading, and angles beyond a turn
            -7.0 + 14.0 * k as f64 / 400.0,
        );
        let (tau1, drift) = reference_loads(&raos, &comps, t, &eta);
        let l = model.evaluate(&comps, t, &eta, &Vector6::zeros());
        worst = worst.max(close(
            l.first_order.as_slice(),
            &tau1,
            &format!("{name} first order, t = {t}"),
        ));
        worst = worst.max(close(
            l.drift.as_slice(),
            &drift,
            &format!("{name} drift, t = {t}"),
        ));
        let (l2, zeta) = model.evaluate_in(&field, t, &eta);
        assert_eq!(l2, l, "evaluate_in and evaluate give the same loads");
        let z_ref = reference_elevation(&comps, t, eta[0], eta[1]);
        let a_sum: f64 = comps.iter().map(|c| c.amplitude_m).sum();
        assert!(
            (zeta - z_ref).abs() <= 1e-12 * a_sum,
            "{name} elevation {zeta} against {z_ref}"
        );
        assert_eq!(zeta.to_bits(), field.elevation(t, eta[0], eta[1]).to_bits());
        load_seen = load_seen.max(l.first_order.norm());
        drift_seen = drift_seen.max(l.drift.norm());
    }
    assert!(load_seen > 0.0, "{name}: loads at all");
    if raos.drift.is_some() {
        assert!(drift_seen > 0.0, "{name}: drift at all");
    }
    println!("{name}: worst difference {worst:e} of the load's size");
}

fn components(n_freq: usize, directions: &[f64], seed: u64) -> Vec<WaveComponent> {
    let mut rng = Rng::new(seed);
    let mut out = Vec::new();
    for &chi in directions {
        for i in 0..n_freq {
            let omega = 0.3 + 1.5 * (i as f64 + rng.uniform()) / n_freq as f64;
            out.push(WaveComponent {
                omega_rad_s: omega,
                amplitude_m: 0.05 + 0.1 * rng.uniform(),
                direction_to_rad: chi,
                wavenumber_rad_m: omega * omega / 9.81,
                phase_rad: rng.uniform_in(0.0, 2.0 * PI),
            });
        }
    }
    out
}

#[test]
fn supply_vessel_with_drift_as_before() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("config/raos/supply_mss_vessel.json");
    let raos = Arc::new(read_mss_json(&path).unwrap());
    check(raos.clone(), components(200, &[2.5], 1), "long-crested");
    check(
        raos.clone(),
        components(40, &[2.1, 2.5, 2.9, -3.0, 0.4], 2),
        "spread",
    );
    let mut rng = Rng::new(3);
    let dirs: Vec<f64> = (0..200).map(|_| rng.uniform_in(-PI, PI)).collect();
    let mut comps = Vec::new();
    for (i, d) in dirs.iter().enumerate() {
        comps.extend(components(1, &[*d], 10 + i as u64));
    }
    check(raos, comps, "200 directions");
}

#[test]
fn otter_pontoons_in_the_default_sea_as_before() {
    let scenario = Scenario::embedded_default().unwrap();
    let env = scenario.build_environment(&scenario.environment).unwrap();
    let comps = env.waves().unwrap().field.components().to_vec();
    assert_eq!(comps.len(), 500);
    check(scenario.raos().unwrap(), comps, "otter default sea");
}
