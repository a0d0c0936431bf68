//! A timeline event that changes one environment source leaves the others running: the
//! Gauss-Markov current goes on with its state when only the sea state changes.

use std::path::Path;

mod dynamics_support;
use dynamics_support::parse_csv;

use vessel_sim::config::scenario::Scenario;
use vessel_sim::io::batch;

const BASE: &str = "\
simulation: {rate_hz: 20, seed: 5}
vessel: otter_consistent
environment:
  waves: {spectrum: jonswap, hs_m: 0.5, tp_s: 4.0, n_frequencies: 30}
  current:
    speed_mps: 0.3
    direction_to_deg: 90.0
    gauss_markov:
      speed: {mu_per_s: 0.05, sigma_mps_per_sqrt_s: 0.05, min_mps: 0.0, max_mps: 1.0}
      direction: {mu_per_s: 0.05, sigma_deg_per_sqrt_s: 5.0}
";

fn columns(text: &str, names: &[&str]) -> Vec<Vec<f64>> {
    let table = parse_csv(text, "batch output").unwrap();
    let idx: Vec<usize> = names.iter().map(|n| table.col(n)).collect();
    table
        .rows
        .iter()
        .map(|v| idx.iter().map(|&i| v[i]).collect())
        .collect()
}

fn run(text: &str) -> String {
    let s = Scenario::from_yaml_str(text, "s.yaml", Path::new(".")).unwrap();
    let mut buf = Vec::new();
    batch::run(&s, 30.0, 1, &mut buf).unwrap();
    String::from_utf8(buf).unwrap()
}

#[test]
fn changing_the_sea_keeps_the_current_process() {
    let plain = run(BASE);
    let with_event = run(&format!(
        "{BASE}timeline:\n  - at_s: 10.0\n    waves: {{spectrum: jonswap, hs_m: 1.5, tp_s: 6.0, n_frequencies: 30}}\n"
    ));
    let cols = ["t", "current_vel_N", "current_vel_E"];
    let (a, b) = (columns(&plain, &cols), columns(&with_event, &cols));
    assert_eq!(a.len(), b.len());
    // The current really varies, and is the same process in both runs, before and after 10 s.
    let spread = a.iter().map(|r| r[2]).fold(f64::NEG_INFINITY, f64::max)
        - a.iter().map(|r| r[2]).fold(f64::INFINITY, f64::min);
    assert!(spread > 0.01, "current should wander, spread {spread}");
    assert_eq!(a, b);
    // The sea did change at 10 s.
    let elev = ["t", "wave_elevation"];
    let (ea, eb) = (columns(&plain, &elev), columns(&with_event, &elev));
    assert!(ea
        .iter()
        .zip(&eb)
        .filter(|(x, _)| x[0] < 10.0)
        .all(|(x, y)| x == y));
    assert!(ea.iter().zip(&eb).any(|(x, y)| x[0] > 10.5 && x[1] != y[1]));
}

#[test]
fn changing_the_current_takes_the_new_value() {
    let with_event = run(&format!(
        "{BASE}timeline:\n  - at_s: 10.0\n    current: {{speed_mps: 0.8, direction_to_deg: 0.0}}\n"
    ));
    let rows = columns(&with_event, &["t", "current_vel_N", "current_vel_E"]);
    let after = rows.iter().find(|r| r[0] > 11.0).unwrap();
    assert!(
        (after[1] - 0.8).abs() < 1e-9 && after[2].abs() < 1e-9,
        "{after:?}"
    );
}
