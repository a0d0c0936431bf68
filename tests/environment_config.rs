//! The `environment:` section and a vessel's `wind:` section: bad input is refused with the
//! file, line, key path and reason; run-time parameters; seeds reproduce runs bit for bit;
//! the sample's loads follow their formulas.

use std::f64::consts::PI;

use vessel_sim::config::environment::{
    build_environment, build_environment_with_current_load, EnvironmentConfig, ParameterValue,
    VesselCurrentLoadConfig, VesselWindConfig,
};
use vessel_sim::config::ConfigError;
use vessel_sim::model::environment::Environment;
use vessel_sim::model::kinematics::rotation_zyx;
use vessel_sim::model::vessel::current_in_body;
use vessel_sim::model::{Vector3, Vector6};

fn build(text: &str, seed: u64) -> Result<Environment, ConfigError> {
    let cfg = EnvironmentConfig::from_scenario_yaml("scenario.yaml", text)?;
    build_environment(&cfg, None, None, seed, "scenario.yaml", text)
}

fn refused(text: &str) -> ConfigError {
    match build(text, 1) {
        Ok(_) => panic!("accepted:\n{text}"),
        Err(e) => {
            println!("{e}");
            e
        }
    }
}

const FULL: &str = "\
simulation:
  step_s: 0.01
environment:
  wind:
    speed_mps: 12.0
    direction_from_deg: 45.0
    gusts:
      spectrum: norsok
      n_frequencies: 40
    direction_wander:
      mu_per_s: 0.01
      sigma_deg_per_sqrt_s: 0.5
  waves:
    spectrum: jonswap
    hs_m: 3.0
    tp_s: 9.0
    gamma: 3.3
    direction_from_deg: 200.0
    n_frequencies: 120
    spreading:
      s: 2.0
      n_directions: 5
  current:
    speed_mps: 0.5
    direction_to_deg: 90.0
    angle_of_attack_deg: 2.0
    gauss_markov:
      speed: {mu_per_s: 0.001, sigma_mps_per_sqrt_s: 0.005, min_mps: 0.0, max_mps: 1.0}
      direction: {mu_per_s: 0.001, sigma_deg_per_sqrt_s: 0.1}
      angle_of_attack: {mu_per_s: 0.01, sigma_deg_per_sqrt_s: 0.05}
";

#[test]
fn the_documented_example_builds() {
    let mut env = build(FULL, 42).unwrap();
    assert_eq!(env.waves().unwrap().field.components().len(), 120 * 5);
    let s = env.sample(0.0, &Vector6::zeros(), &Vector6::zeros());
    // Wind FROM 45 deg: the air moves toward 225 deg (south-west).
    assert!(s.wind_ned_mps[0] < 0.0 && s.wind_ned_mps[1] < 0.0);
    // Current TO 90 deg (east) with alpha_c = 2 deg: (47)-(49) give w_c = V sin(alpha) cos(beta),
    // zero for a flow due east, whatever alpha (by value: `three_d_current_follows_46_to_49`).
    let c = s.current_ned_mps;
    assert!((c.norm() - 0.5).abs() < 1e-12 && c[1] > 0.49 && c[2].abs() < 1e-15);
    assert!(s.wave_elevation_m.abs() < 10.0);
    // The calm default and an empty section.
    assert!(build("name: x\n", 1).unwrap().waves().is_none());
    assert_eq!(
        EnvironmentConfig::from_scenario_yaml("s", "environment: {}\n").unwrap(),
        EnvironmentConfig::default()
    );
}

#[test]
fn bad_input_is_refused_with_key_line_and_reason() {
    let e = refused("environment:\n  waves:\n    spectrum: jonswap\n    hs_m: -1.0\n    tp_s: 9\n");
    assert_eq!(e.key_path, "environment.waves.hs_m");
    assert_eq!(e.line, Some(4));
    assert!(e.message.contains("> 0"));

    // A period outside the spectrum's validity: too steep for JONSWAP, too long for Torsethaugen.
    let e =
        refused("environment:\n  waves:\n    spectrum: jonswap\n    hs_m: 8.0\n    tp_s: 6.0\n");
    assert_eq!(
        (e.key_path.as_str(), e.line),
        ("environment.waves.tp_s", Some(5))
    );
    assert!(e.message.contains("1.75"));
    let e = refused(
        "environment:\n  waves:\n    spectrum: torsethaugen\n    hs_m: 2.0\n    tp_s: 27.0\n",
    );
    assert_eq!(e.key_path, "environment.waves.tp_s");
    let e = refused("environment:\n  waves:\n    spectrum: ittc\n    hs_m: 9.0\n    tz_s: 3.0\n");
    assert_eq!(e.key_path, "environment.waves.tz_s");
    assert!(e.message.contains("breaking"));
    let e = refused("environment:\n  waves:\n    spectrum: jonswap\n    hs_m: 2.0\n    tp_s: 8.0\n    gamma: 9\n");
    assert_eq!(e.key_path, "environment.waves.gamma");
    // A key that does not belong to the chosen spectrum, and a missing one.
    let e = refused("environment:\n  waves:\n    spectrum: jonswap\n    hs_m: 2.0\n    tp_s: 8.0\n    tz_s: 6.0\n");
    assert_eq!(e.key_path, "environment.waves.tz_s");
    let e = refused("environment:\n  waves:\n    spectrum: ittc\n    hs_m: 2.0\n");
    assert!(e.key_path.starts_with("environment.waves") && e.message.contains("period"));

    // Unknown keys: the path and the line of the section, the unknown name in the message.
    let e = refused("environment:\n  wind:\n    speed_mps: 5\n    direction_deg: 10\n");
    assert_eq!(e.key_path, "environment.wind.direction_deg");
    assert_eq!(e.line, Some(4));
    assert!(e.message.contains("direction_deg") && e.message.contains("direction_from_deg"));
    let e = refused("environment:\n  currents: {speed_mps: 1}\n");
    assert!(e.message.contains("currents"));
    let e = refused("environment:\n  waves: {spectrum: bretschneider, hs_m: 1}\n");
    assert!(e.key_path.starts_with("environment.waves") && e.message.contains("jonswap"));

    // Current: negative speed, bounds that exclude the mean, a 3-D process without alpha.
    let e = refused("environment:\n  current:\n    speed_mps: -0.2\n");
    assert_eq!(
        (e.key_path.as_str(), e.line),
        ("environment.current.speed_mps", Some(3))
    );
    let e = refused("environment:\n  current:\n    speed_mps: 2\n    gauss_markov:\n      speed: {mu_per_s: 0.1, sigma_mps_per_sqrt_s: 0.1, max_mps: 1}\n");
    assert!(e
        .key_path
        .starts_with("environment.current.gauss_markov.speed"));
    let e = refused("environment:\n  current:\n    speed_mps: 1\n    gauss_markov:\n      angle_of_attack: {mu_per_s: 0.1, sigma_deg_per_sqrt_s: 1}\n");
    assert_eq!(
        e.key_path,
        "environment.current.gauss_markov.angle_of_attack"
    );
    let e = refused("environment:\n  wind:\n    speed_mps: 5\n    gusts: {spectrum: harris, frequency_min_hz: 0.5, frequency_max_hz: 0.1}\n");
    assert_eq!(e.key_path, "environment.wind.gusts.frequency_max_hz");
}

const VESSEL: &str = "\
name: test hull
wind:
  frontal_area_m2: 100
  lateral_area_m2: 300
  length_overall_m: 40
  lateral_centroid_height_m: 4
  frontal_centroid_height_m: 5
  coefficients:
    model: table
    symmetric: true
    rows:
      - {angle_deg: 0, cx: -0.6}
      - {angle_deg: 90, cy: 0.9, ck: 0.1, cn: 0.05, cz: -0.02, cm: 0.01}
      - {angle_deg: 180, cx: 0.5}
";

#[test]
fn vessel_wind_tables_are_checked_and_used() {
    let vw = VesselWindConfig::from_vessel_yaml("hull.yaml", VESSEL)
        .unwrap()
        .unwrap();
    vw.build("hull.yaml", VESSEL, "wind").unwrap();
    // A heading table with a gap (no row at 180 deg).
    let gap = VESSEL.replace("      - {angle_deg: 180, cx: 0.5}\n", "");
    let vw_gap = VesselWindConfig::from_vessel_yaml("hull.yaml", &gap)
        .unwrap()
        .unwrap();
    let e = vw_gap.build("hull.yaml", &gap, "wind").unwrap_err();
    println!("{e}");
    assert_eq!(e.key_path, "wind.coefficients.rows");
    assert_eq!(e.line, Some(11));
    assert!(e.message.contains("gaps"));
    // Out of order.
    let swapped = VESSEL.replace("angle_deg: 90,", "angle_deg: 190,");
    let vw_sw = VesselWindConfig::from_vessel_yaml("hull.yaml", &swapped)
        .unwrap()
        .unwrap();
    let e = vw_sw.build("hull.yaml", &swapped, "wind").unwrap_err();
    assert_eq!(e.key_path, "wind.coefficients.rows[2].angle_deg");
    assert_eq!(e.line, Some(14));
    // Asymmetric hulls need a full turn.
    let asym = VESSEL.replace("symmetric: true", "symmetric: false");
    let vw_as = VesselWindConfig::from_vessel_yaml("hull.yaml", &asym)
        .unwrap()
        .unwrap();
    assert!(vw_as.build("hull.yaml", &asym, "wind").is_err());
    // Unknown keys and unknown classes.
    let e =
        VesselWindConfig::from_vessel_yaml("hull.yaml", &VESSEL.replace("cn: 0.05", "cnn: 0.05"))
            .unwrap_err();
    assert!(
        e.key_path.starts_with("wind.coefficients") && e.message.contains("cnn"),
        "{e}"
    );
    let bl = "wind:\n  frontal_area_m2: 1\n  lateral_area_m2: 1\n  length_overall_m: 1\n  coefficients: {model: blendermann, vessel_class: yacht}\n";
    let e = VesselWindConfig::from_vessel_yaml("hull.yaml", bl)
        .unwrap()
        .unwrap()
        .build("hull.yaml", bl, "wind")
        .unwrap_err();
    assert_eq!(e.key_path, "wind.coefficients.vessel_class");
    assert_eq!(e.line, Some(5));

    // Loads (12) from the table: beam wind from port, q = 1/2 rho V^2.
    let cfg = EnvironmentConfig::from_scenario_yaml(
        "s",
        "environment:\n  wind: {speed_mps: 10, direction_from_deg: 270}\n",
    )
    .unwrap();
    let mut env = build_environment(&cfg, Some(&vw), None, 1, "s", "").unwrap();
    let tau = env
        .sample(0.0, &Vector6::zeros(), &Vector6::zeros())
        .tau_wind;
    let q = 0.5 * 1.224 * 100.0;
    let expect = [
        0.0,
        q * 0.9 * 300.0,
        q * -0.02 * 100.0,
        q * 0.1 * 300.0 * 4.0,
        q * 0.01 * 100.0 * 5.0,
        q * 0.05 * 300.0 * 40.0,
    ];
    for i in 0..6 {
        assert!(
            (tau[i] - expect[i]).abs() < 1e-9 * (1.0 + expect[i].abs()),
            "dof {i}: {} vs {}",
            tau[i],
            expect[i]
        );
    }
    // Heading East into that wind (from West): now a following wind, pushes ahead.
    let eta = Vector6::new(0.0, 0.0, 0.0, 0.0, 0.0, PI / 2.0);
    let tau = env.sample(0.1, &eta, &Vector6::zeros()).tau_wind;
    assert!((tau[0] - q * 0.5 * 100.0).abs() < 1e-9 && tau[1].abs() < 1e-9);
    // Steaming at the wind's speed down-wind: no relative wind, no load.
    let nu = Vector6::new(10.0, 0.0, 0.0, 0.0, 0.0, 0.0);
    assert!(env.sample(0.2, &eta, &nu).tau_wind.norm() < 1e-9);
}

#[test]
fn zero_speed_current_load_follows_39_to_41() {
    let text = "current_load:\n  frontal_area_m2: 50\n  lateral_area_m2: 200\n  length_overall_m: 30\n  symmetric: true\n  rows:\n    - {angle_deg: 0, cx: -0.1}\n    - {angle_deg: 90, cy: 0.8, cn: 0.04}\n    - {angle_deg: 180, cx: 0.12}\n";
    let v: serde_yaml::Value = serde_yaml::from_str(text).unwrap();
    let load: VesselCurrentLoadConfig = serde_yaml::from_value(v["current_load"].clone()).unwrap();
    let cfg = EnvironmentConfig::from_scenario_yaml(
        "s",
        "environment:\n  current: {speed_mps: 0.8, direction_to_deg: 90}\n",
    )
    .unwrap();
    let mut env =
        build_environment_with_current_load(&cfg, None, Some(&load), None, 1, "s", "").unwrap();
    assert!(!env.current_via_relative_velocity());
    // Heading North, water flowing East: the flow comes from port, pushes to starboard.
    let s = env.sample(0.0, &Vector6::zeros(), &Vector6::zeros());
    let q = 0.5 * 1025.0 * 0.64;
    assert!((s.tau_current[1] - q * 200.0 * 0.8).abs() < 1e-9);
    assert!((s.tau_current[5] - q * 200.0 * 30.0 * 0.04).abs() < 1e-9);
    assert!(s.tau_current[0].abs() < 1e-9);
    // Heading East, the water flows the same way: it comes from astern and pushes ahead.
    let eta = Vector6::new(0.0, 0.0, 0.0, 0.0, 0.0, PI / 2.0);
    let s = env.sample(1.0, &eta, &Vector6::zeros());
    assert!((s.tau_current[0] - q * 50.0 * 0.12).abs() < 1e-9 && s.tau_current[1].abs() < 1e-9);
    // Heading West into it: on the bow, pushed astern.
    let eta = Vector6::new(0.0, 0.0, 0.0, 0.0, 0.0, -PI / 2.0);
    let s = env.sample(2.0, &eta, &Vector6::zeros());
    assert!((s.tau_current[0] + q * 50.0 * 0.1).abs() < 1e-9);
    // Without the vessel's table the current acts through relative velocity only.
    assert!(build_environment(&cfg, None, None, 1, "s", "")
        .unwrap()
        .current_via_relative_velocity());
}

#[test]
fn a_seed_reproduces_a_run_bit_for_bit() {
    let run = |seed: u64| {
        let mut env = build(FULL, seed).unwrap();
        let mut out = Vec::new();
        for i in 0..500 {
            let t = i as f64 * 0.05;
            let eta = Vector6::new(2.0 * t, 0.3 * t, 0.0, 0.0, 0.0, 0.1);
            let nu = Vector6::new(2.0, 0.1, 0.0, 0.0, 0.0, 0.0);
            let s = env.sample(t, &eta, &nu);
            out.push((s.wave_elevation_m, s.current_ned_mps, s.wind_ned_mps));
        }
        out
    };
    let (a, b, c) = (run(7), run(7), run(8));
    assert!(a
        .iter()
        .zip(&b)
        .all(|(x, y)| x.0.to_bits() == y.0.to_bits() && x.1 == y.1 && x.2 == y.2));
    assert_ne!(a, c);
}

#[test]
fn parameters_can_be_listed_and_set_by_dotted_name() {
    let mut cfg = EnvironmentConfig::from_scenario_yaml("s", FULL).unwrap();
    let params = cfg.parameters();
    let get = |p: &[(String, ParameterValue)], k: &str| {
        p.iter().find(|(n, _)| n == k).map(|(_, v)| v.clone())
    };
    assert_eq!(
        get(&params, "environment.wind.speed_mps"),
        Some(ParameterValue::Float(12.0))
    );
    assert_eq!(
        get(&params, "environment.waves.spectrum"),
        Some(ParameterValue::String("jonswap".into()))
    );
    assert_eq!(
        get(&params, "environment.waves.n_frequencies"),
        Some(ParameterValue::Integer(120))
    );

    cfg.set_parameter("environment.wind.speed_mps", 15.0)
        .unwrap();
    assert_eq!(cfg.wind.as_ref().unwrap().speed_mps, 15.0);
    // Integer keys accept a whole double (ROS parameters are often doubles).
    cfg.set_parameter("environment.waves.n_frequencies", 80.0)
        .unwrap();
    assert_eq!(cfg.waves.as_ref().unwrap().n_frequencies, 80);
    cfg.set_parameter("waves.spectrum", "torsethaugen")
        .unwrap_err(); // gamma is not Torsethaugen's
    let before = cfg.clone();
    let e = cfg
        .set_parameter("environment.waves.hs_m", -2.0)
        .unwrap_err();
    assert!(
        e.contains("environment.waves.hs_m") && e.contains("> 0"),
        "{e}"
    );
    let e = cfg
        .set_parameter("environment.wind.speed_kts", 3.0)
        .unwrap_err();
    assert!(e.contains("speed_kts"), "{e}");
    assert_eq!(
        cfg, before,
        "a refused change leaves the configuration as it was"
    );
    // Setting a field of an absent section creates it.
    let mut calm = EnvironmentConfig::default();
    calm.set_parameter("environment.current.speed_mps", 0.4)
        .unwrap();
    calm.set_parameter("environment.current.direction_to_deg", 30.0)
        .unwrap();
    let mut env = build_environment(&calm, None, None, 1, "s", "").unwrap();
    let c = env
        .sample(0.0, &Vector6::zeros(), &Vector6::zeros())
        .current_ned_mps;
    assert!((c[0] - 0.4 * 30f64.to_radians().cos()).abs() < 1e-12);
    // Rebuilding after a change keeps the random processes' state.
    let mut old = build(FULL, 3).unwrap();
    for i in 0..100 {
        old.sample(i as f64, &Vector6::zeros(), &Vector6::zeros());
    }
    let mut new = build(FULL, 3).unwrap();
    new.keep_unchanged_sources(&old, true, true);
    let (a, b) = (old.current().unwrap(), new.current().unwrap());
    assert_eq!(a.speed.value(), b.speed.value());
    // ... and goes on from there: both sample the same next value.
    let t = 100.0;
    let z = Vector6::zeros();
    assert_eq!(
        old.sample(t, &z, &z).current_ned_mps,
        new.sample(t, &z, &z).current_ned_mps
    );
    // A changed section is not carried over: the new model starts from its new value.
    let mut fresh = build(FULL, 3).unwrap();
    fresh.keep_unchanged_sources(&old, true, false);
    assert_ne!(
        fresh.current().unwrap().speed.value(),
        old.current().unwrap().speed.value()
    );
}

/// The YAML examples in `config::environment`'s documentation (copied into docs/environment.md).
fn doc_examples() -> Vec<String> {
    let src = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/src/config/environment.rs"
    ))
    .unwrap();
    let mut blocks = Vec::new();
    let mut current: Option<String> = None;
    for line in src.lines().filter_map(|l| l.strip_prefix("//!")) {
        let line = line.strip_prefix(' ').unwrap_or(line);
        match (&mut current, line.trim()) {
            (None, "```yaml") => current = Some(String::new()),
            (Some(_), "```") => blocks.push(current.take().unwrap()),
            (Some(b), _) => {
                b.push_str(line);
                b.push('\n');
            }
            _ => {}
        }
    }
    blocks
}

#[test]
fn the_documented_schema_examples_are_valid() {
    let blocks = doc_examples();
    assert_eq!(blocks.len(), 3, "environment, vessel wind, current load");
    let mut env = build(&blocks[0], 1).unwrap();
    let s = env.sample(0.0, &Vector6::zeros(), &Vector6::zeros());
    assert!(s.wind_ned_mps.norm() > 0.0 && s.current_ned_mps.norm() > 0.0);
    let vw = VesselWindConfig::from_vessel_yaml("doc", &blocks[1])
        .unwrap()
        .unwrap();
    vw.build("doc", &blocks[1], "wind").unwrap();
    let v: serde_yaml::Value = serde_yaml::from_str(&blocks[2]).unwrap();
    let cl: VesselCurrentLoadConfig = serde_yaml::from_value(v["current_load"].clone()).unwrap();
    cl.build("doc", &blocks[2], "current_load").unwrap();
}

/// The NED current of a constant 3-D current section (46)-(49), m/s.
fn current_3d(speed_mps: f64, direction_to_deg: f64, alpha_deg: f64) -> Vector3 {
    let text = format!(
        "environment:\n  current:\n    speed_mps: {speed_mps}\n    direction_to_deg: {direction_to_deg}\n    angle_of_attack_deg: {alpha_deg}\n"
    );
    build(&text, 1)
        .unwrap()
        .sample(0.0, &Vector6::zeros(), &Vector6::zeros())
        .current_ned_mps
}

#[test]
fn three_d_current_follows_46_to_49() {
    let v = 0.8;
    let a = 2.0_f64.to_radians();
    // beta = 0 (toward North), alpha = 2 deg down: V (cos alpha, 0, sin alpha).
    let c = current_3d(v, 0.0, 2.0);
    let expect = Vector3::new(v * a.cos(), 0.0, v * a.sin());
    assert!((c - expect).amax() < 1e-12, "{c:?} vs {expect:?}");
    // beta = 90 deg: u_c = V cos(alpha) cos(beta) and w_c = V sin(alpha) cos(beta) vanish.
    let c = current_3d(v, 90.0, 2.0);
    assert!(
        c[2].abs() < 1e-15 && c[0].abs() < 1e-15 && (c[1] - v).abs() < 1e-15,
        "{c:?}"
    );
    // A general direction, written out from (47)-(49): beta = 150 deg, alpha = -5 deg (up).
    let (b, a) = (150.0_f64.to_radians(), (-5.0_f64).to_radians());
    let c = current_3d(v, 150.0, -5.0);
    let expect = Vector3::new(v * a.cos() * b.cos(), v * b.sin(), v * a.sin() * b.cos());
    assert!((c - expect).amax() < 1e-12, "{c:?} vs {expect:?}");
    // Without angle_of_attack_deg: the 2-D model, horizontal.
    let c2 = build(
        "environment:\n  current: {speed_mps: 0.8, direction_to_deg: 150}\n",
        1,
    )
    .unwrap()
    .sample(0.0, &Vector6::zeros(), &Vector6::zeros())
    .current_ned_mps;
    assert!((c2 - Vector3::new(v * b.cos(), v * b.sin(), 0.0)).amax() < 1e-12);

    // BODY components v_c^b = R(Theta)^T v_c^n at roll 10, pitch -7, yaw 40 deg, from the
    // entries of R = Rz Ry Rx written out (Fossen 2021, (2.18)), and (30) for the derivative.
    let (phi, theta, psi) = (
        10.0_f64.to_radians(),
        (-7.0_f64).to_radians(),
        40.0_f64.to_radians(),
    );
    let (sf, cf) = phi.sin_cos();
    let (st, ct) = theta.sin_cos();
    let (sp, cp) = psi.sin_cos();
    let r = [
        [cp * ct, -sp * cf + cp * st * sf, sp * sf + cp * cf * st],
        [sp * ct, cp * cf + sf * st * sp, -cp * sf + st * sp * cf],
        [-st, ct * sf, ct * cf],
    ];
    let body: Vec<f64> = (0..3)
        .map(|j| (0..3).map(|i| r[i][j] * c[i]).sum())
        .collect();
    let omega = Vector3::new(0.05, -0.02, 0.1);
    let (nu_c, nu_c_dot) = current_in_body(&rotation_zyx(phi, theta, psi), &c, &omega);
    for j in 0..3 {
        assert!(
            (nu_c[j] - body[j]).abs() < 1e-12,
            "body {j}: {} vs {}",
            nu_c[j],
            body[j]
        );
        assert_eq!(nu_c[j + 3], 0.0, "irrotational (27)");
    }
    // A current constant in NED seen from a turning body: d/dt v_c^b = -S(omega) v_c^b.
    let vb = Vector3::new(body[0], body[1], body[2]);
    let expect_dot = -omega.cross(&vb);
    assert!((Vector3::new(nu_c_dot[0], nu_c_dot[1], nu_c_dot[2]) - expect_dot).amax() < 1e-12);
    // Vertical flow shows in BODY: pitched, a horizontal current gains a body-z part.
    assert!(nu_c[2].abs() > 0.01);
}
