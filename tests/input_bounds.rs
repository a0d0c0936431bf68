//! Physical bounds on every input: absurd but finite values in scenario and vessel files,
//! in ROS parameters and in timeline events are refused with the file, line, key, value and
//! range; the vessel's `tau_max` defaults to its own scale; every shipped file still loads;
//! a failed step holds the craft at its last finite pose at rest and stepping goes on.

use std::path::{Path, PathBuf};

use vessel_sim::config::environment::EnvironmentConfig;
use vessel_sim::config::fleet::AnyScenario;
use vessel_sim::config::scenario::Scenario;
use vessel_sim::config::vessel::{VesselConfig, CATALOGUE};
use vessel_sim::config::ConfigError;
use vessel_sim::model::Vector6;

fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn scenario(text: &str) -> Result<Scenario, ConfigError> {
    Scenario::from_yaml_str(text, "s.yaml", &repo().join("config/scenarios"))
}

fn line_of(text: &str, needle: &str) -> usize {
    text.lines().position(|l| l.contains(needle)).unwrap() + 1
}

/// Refused at `key` on the line holding `needle`, the message naming the value and `range`.
fn refused(text: &str, key: &str, needle: &str, value: &str, range: &str) {
    let e = scenario(text).expect_err(text);
    assert_eq!(e.key_path, key, "{e}");
    assert_eq!(e.line, Some(line_of(text, needle)), "{e}");
    assert!(e.message.contains(&format!("got {value}")), "{e}");
    assert!(e.message.contains(range), "{e}");
}

#[test]
fn the_issue_examples_are_refused_by_check() {
    let text = "vessel: otter\ncommands:\n  tau: {x_n: 1e308}\n";
    refused(
        text,
        "commands.tau.x_n",
        "x_n",
        "1e308",
        "the vessel's tau_max",
    );
    let text = "vessel: otter\nenvironment:\n  wind: {speed_mps: 1e200}\n";
    refused(
        text,
        "environment.wind.speed_mps",
        "speed_mps",
        "1e200",
        ">= 0 and <= 100 m/s",
    );
}

#[test]
fn environment_values_outside_any_real_sea_are_refused() {
    let env = |section: &str| format!("vessel: otter\nenvironment:\n{section}");
    refused(
        &env("  waves: {spectrum: jonswap, hs_m: 45.0, tp_s: 9.0}\n"),
        "environment.waves.hs_m",
        "hs_m",
        "45",
        "> 0 and <= 30 m",
    );
    refused(
        &env("  waves: {spectrum: jonswap, hs_m: 3.0, tp_s: 400.0}\n"),
        "environment.waves.tp_s",
        "tp_s",
        "400",
        ">= 1 and <= 40 s",
    );
    refused(
        &env("  waves: {spectrum: ittc, hs_m: 3.0, tz_s: 0.2}\n"),
        "environment.waves.tz_s",
        "tz_s",
        "0.2",
        ">= 1 and <= 40 s",
    );
    refused(
        &env("  current: {speed_mps: 25.0, direction_to_deg: 90}\n"),
        "environment.current.speed_mps",
        "speed_mps",
        "25",
        "<= 12 m/s",
    );
    refused(
        &env("  wind: {speed_mps: 10.0, air_density_kg_m3: 12.0}\n"),
        "environment.wind.air_density_kg_m3",
        "air_density",
        "12",
        "<= 1.6 kg/m^3",
    );
    refused(
        &env("  wind: {speed_mps: 10.0, direction_from_deg: 1e9}\n"),
        "environment.wind.direction_from_deg",
        "direction_from_deg",
        "1e9",
        "<= 360 deg",
    );
    // The bounds are inclusive: the strongest sea they admit loads.
    scenario(&env(
        "  wind: {speed_mps: 100.0}\n  waves: {spectrum: jonswap, hs_m: 30.0, tp_s: 20.0}\n  current: {speed_mps: 12.0}\n",
    ))
    .unwrap();
}

#[test]
fn a_timeline_event_is_refused_at_the_event() {
    let text = "vessel: otter\ntimeline:\n  - at_s: 5\n    wind: {speed_mps: 1e200}\n";
    refused(
        text,
        "timeline[0].wind.speed_mps",
        "speed_mps",
        "1e200",
        "<= 100 m/s",
    );
    let text =
        "vessel: otter\ntimeline:\n  - at_s: 5\n    wrench: {tau: {n_nm: -1e12}, duration_s: 2}\n";
    refused(
        text,
        "timeline[0].wrench.tau.n_nm",
        "n_nm",
        "-1e12",
        "the vessel's tau_max",
    );
}

#[test]
fn a_ros_parameter_outside_its_range_is_refused_and_changes_nothing() {
    let mut cfg = EnvironmentConfig::default();
    cfg.set_parameter("environment.wind.speed_mps", 12.0)
        .unwrap();
    let before = cfg.clone();
    let e = cfg
        .set_parameter("environment.wind.speed_mps", 1e200)
        .unwrap_err();
    assert!(
        e.contains("environment.wind.speed_mps") && e.contains("1e200") && e.contains("<= 100 m/s"),
        "{e}"
    );
    let e = cfg
        .set_parameter("environment.current.speed_mps", 40.0)
        .unwrap_err();
    assert!(
        e.contains("environment.current.speed_mps") && e.contains("<= 12 m/s"),
        "{e}"
    );
    assert_eq!(cfg, before);
}

#[test]
fn initial_state_and_simulation_numbers_are_bounded() {
    refused(
        "vessel: otter\ninitial:\n  nu: {u_mps: 3e8}\n",
        "initial.nu.u_mps",
        "u_mps",
        "3e8",
        "<= 150 m/s",
    );
    refused(
        "vessel: otter\ninitial:\n  eta: {down_m: 20000}\n",
        "initial.eta.down_m",
        "down_m",
        "20000",
        "<= 11000 m",
    );
    refused(
        "vessel: otter\nsimulation:\n  rate_hz: 1e6\n",
        "simulation.rate_hz",
        "rate_hz",
        "1000000",
        "<= 10000 Hz",
    );
    refused(
        "vessel: otter\ncommands:\n  thruster_speed: {port: 1e300}\n",
        "commands.thruster_speed.port",
        "port",
        "1e300",
        "<= 10000 rad/s",
    );
}

fn otter_text() -> String {
    CATALOGUE
        .iter()
        .find(|(n, _)| *n == "otter")
        .unwrap()
        .1
        .to_string()
}

fn vessel_refused(text: &str, key: &str, needle: &str, range: &str) {
    let e = VesselConfig::from_yaml_str(text, "v.yaml", Path::new(".")).expect_err(key);
    assert_eq!(e.key_path, key, "{e}");
    assert_eq!(e.line, Some(line_of(text, needle)), "{e}");
    assert!(e.message.contains(range), "{e}");
}

#[test]
fn vessel_numbers_are_bounded() {
    let otter = otter_text();
    vessel_refused(
        &otter.replace("mass_kg: 80.0", "mass_kg: 8.0e12"),
        "rigid_body.mass_kg",
        "mass_kg: 8.0e12",
        "<= 1e9 kg",
    );
    vessel_refused(
        &otter.replacen("time_constant_s: 0.1", "time_constant_s: 1e9", 1),
        "thrusters[0].time_constant_s",
        "time_constant_s: 1e9",
        "<= 600 s",
    );
    vessel_refused(
        &otter.replacen("speed_max: 103.93086427398005", "speed_max: 1.0e6", 1),
        "thrusters[0].speed_max",
        "speed_max: 1.0e6",
        "<= 10000 rad/s",
    );
    // A quadratic curve whose thrust at the speed limit is beyond any propeller's.
    let k = otter.replacen("k_ahead: 0.01108", "k_ahead: 1.0e7", 1);
    assert_ne!(k, otter);
    vessel_refused(
        &k,
        "thrusters[0].thrust.k_ahead",
        "k_ahead: 1.0e7",
        "<= 1e8 N",
    );
    vessel_refused(
        &format!("{otter}\ntau_max: {{x_n: 1e300}}\n"),
        "tau_max.x_n",
        "tau_max",
        "<= 1e10 N",
    );
}

/// The Otter's default tau_max from its file alone: F = m g (its weight exceeds both
/// propellers at full speed, 2 K n_max^2), moments F L with L the longest of sqrt(12 I/m)
/// over the CO inertias and twice the farthest thruster.
#[test]
fn the_default_tau_max_is_the_vessels_weight_and_length() {
    let v = VesselConfig::from_catalogue("otter").unwrap().unwrap();
    let m = v.config.rigid_body.mass_kg;
    let g = v.config.gravity_mps2;
    let full_thrust: f64 = v
        .config
        .thrusters
        .iter()
        .map(|t| t.thrust.k_ahead.unwrap() * t.speed_max * t.speed_max)
        .sum();
    assert!(full_thrust < m * g);
    let f = m * g;
    assert_eq!(v.tau_max[0], f);
    assert_eq!(v.tau_max[1], f);
    assert_eq!(v.tau_max[2], f);
    // I about CO from the file's I about CG by the parallel-axis theorem.
    let c = v.config.rigid_body.cg_m;
    let i_cg = &v.config.rigid_body.inertia_kg_m2;
    let r2 = c[0] * c[0] + c[1] * c[1] + c[2] * c[2];
    let i_co = (0..3).map(|k| i_cg[k][k] + m * (r2 - c[k] * c[k]));
    let rod = i_co.map(|i| (12.0 * i / m).sqrt()).fold(0.0, f64::max);
    let reach = v
        .config
        .thrusters
        .iter()
        .map(|t| t.position_m.iter().map(|x| x * x).sum::<f64>().sqrt())
        .fold(0.0, f64::max);
    let l = rod.max(2.0 * reach);
    for k in 3..6 {
        assert!(
            (v.tau_max[k] - f * l).abs() < 1e-9 * f * l,
            "{} vs {}",
            v.tau_max[k],
            f * l
        );
    }
    // Given in the file, a component replaces its default; the others stay.
    let text = format!("{}\ntau_max: {{x_n: 150.0}}\n", otter_text());
    let v2 = VesselConfig::from_yaml_str(&text, "v.yaml", Path::new(".")).unwrap();
    assert_eq!(v2.tau_max[0], 150.0);
    assert_eq!(v2.tau_max[1], f);
}

#[test]
fn every_shipped_scenario_and_vessel_loads() {
    let mut n = 0;
    for dir in ["config/scenarios", "examples/scenarios"] {
        for entry in std::fs::read_dir(repo().join(dir)).unwrap() {
            let path = entry.unwrap().path();
            if path.extension().is_some_and(|e| e == "yaml") {
                AnyScenario::from_file(&path).unwrap_or_else(|e| panic!("{e}"));
                n += 1;
            }
        }
    }
    for (name, _) in CATALOGUE {
        VesselConfig::from_catalogue(name).unwrap().unwrap();
    }
    assert!(n >= 8, "{n} scenarios");
}

/// A box without restoring or damping, Euler angles: a pitch moment within its tau_max
/// turns it past the 89 deg where zyx angles are singular, and the step is refused.
fn pitching_box() -> Scenario {
    let text = "\
simulation: {rate_hz: 100}
vessel:
  name: box
  rigid_body:
    mass_kg: 100.0
    cg_m: [0.0, 0.0, 0.0]
    inertia_about: cg
    inertia_kg_m2: [[10.0, 0.0, 0.0], [0.0, 10.0, 0.0], [0.0, 0.0, 10.0]]
  added_mass: {diagonal: [0, 0, 0, 0, 0, 0]}
  restoring: {}
commands:
  tau: {m_nm: 500.0}
";
    scenario(text).unwrap()
}

#[test]
fn a_failed_step_holds_the_last_finite_pose_at_rest_and_stepping_goes_on() {
    let sc = pitching_box();
    let mut sim = sc.build_simulator().unwrap();
    let mut commands = sc.initial_commands();
    let h = sim.step_s();
    let mut failed = None;
    for k in 0..1000 {
        if let Err(e) = sim.step(&commands) {
            failed = Some((k, e));
            break;
        }
    }
    let (k, e) = failed.expect("the pitch moment reaches the Euler singularity");
    assert!(e.to_string().contains("pitch reached"), "{e}");
    let before = sim.state().clone();
    assert!(before.nu[4] > 1.0, "pitching at {} rad/s", before.nu[4]);
    sim.hold_at_rest();
    let held = sim.state();
    assert_eq!(held.eta, before.eta, "the last finite pose");
    assert_eq!(held.nu, Vector6::zeros(), "at rest");
    assert_eq!(held.time_s, (k + 1) as f64 * h, "the step's time passed");
    // Without the moment it steps on from there (no restoring: it stays where it is).
    commands.tau_body = Vector6::zeros();
    for _ in 0..100 {
        sim.step(&commands).unwrap();
    }
    assert!((sim.state().eta[4] - before.eta[4]).abs() < 1e-12);
    assert_eq!(sim.state().time_s, (k + 101) as f64 * h);
}
