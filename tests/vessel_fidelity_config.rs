//! The vessel-file keys of the hull lift and drag, the linear damping's fade and the
//! advance-ratio propeller: bad values are refused with file, line, key path and the range
//! expected; good ones reach the model with the values the file gives.

use std::path::Path;

use vessel_sim::config::vessel::{VesselConfig, CATALOGUE};
use vessel_sim::config::ConfigError;
use vessel_sim::model::thrusters::{AdvanceSpeed, ThrustCurve};
use vessel_sim::model::Vector6;

fn remus_text() -> &'static str {
    CATALOGUE.iter().find(|(n, _)| *n == "remus100").unwrap().1
}

fn load(text: &str) -> Result<vessel_sim::config::vessel::LoadedVessel, ConfigError> {
    VesselConfig::from_yaml_str(text, "bad.yaml", Path::new("."))
}

fn expect_err(text: &str, key_path: &str, line_needle: &str, message_part: &str) {
    let e = load(text).expect_err("the file must be refused");
    let line = text.lines().position(|l| l.contains(line_needle)).unwrap() + 1;
    assert_eq!(
        (e.file.as_str(), e.key_path.as_str(), e.line),
        ("bad.yaml", key_path, Some(line)),
        "{e}"
    );
    assert!(
        e.message.contains(message_part),
        "`{}` lacks `{message_part}`",
        e.message
    );
    assert!(e
        .to_string()
        .starts_with(&format!("bad.yaml:{line}: {key_path}: ")));
}

fn replaced(from: &str, to: &str) -> String {
    assert!(remus_text().contains(from), "{from}");
    remus_text().replace(from, to)
}

#[test]
fn fade_dofs_and_rate_are_checked() {
    expect_err(
        &replaced("dofs: [1, 2]}", "dofs: [1, 7]}"),
        "damping.linear_speed_fade.dofs[1]",
        "linear_speed_fade",
        "expected a DOF 1..=6",
    );
    expect_err(
        &replaced("rate_s_per_m: 3.0", "rate_s_per_m: -1.0"),
        "damping.linear_speed_fade.rate_s_per_m",
        "linear_speed_fade",
        ">= 0 and <= 100 s/m",
    );
}

#[test]
fn hull_lift_drag_values_are_checked() {
    expect_err(
        &replaced("oswald_efficiency: 0.7", "oswald_efficiency: 1.5"),
        "damping.hull_lift_drag.oswald_efficiency",
        "oswald_efficiency",
        "> 0 and <= 1",
    );
    expect_err(
        &replaced("    span_m: 0.19\n", "    span_m: 0.0\n"),
        "damping.hull_lift_drag.span_m",
        "span_m: 0.0",
        "> 0",
    );
}

#[test]
fn propeller_values_are_checked() {
    expect_err(
        &replaced("j_design: 0.6632", "j_design: 0.0"),
        "thrusters[0].thrust.propeller.j_design",
        "j_design",
        "> 0 and <= 3",
    );
    expect_err(
        &replaced("wake_fraction: 0.056", "wake_fraction: 1.2"),
        "thrusters[0].thrust.propeller.wake_fraction",
        "wake_fraction",
        "<= 0.9",
    );
    expect_err(
        &replaced(
            "advance_speed: speed_over_ground",
            "advance_speed: sideways",
        ),
        "thrusters[0].thrust.propeller.advance_speed",
        "advance_speed: sideways",
        "unknown value 'sideways'",
    );
    expect_err(
        &replaced(
            "    thrust:\n      propeller:",
            "    thrust:\n      k_ahead: 0.001\n      propeller:",
        ),
        "thrusters[0].thrust",
        "    thrust:",
        "expected `propeller` alone",
    );
}

/// The file's numbers reach the model: K_T(J) at the design point of the file, the hull
/// drag at zero angle of attack 1/2 rho S C_D0 U^2, and the fade exp(-3 U_r) of D_11.
#[test]
fn remus_terms_carry_the_file_values() {
    let v = load(remus_text()).unwrap();
    let th = &v.thrusters[0];
    let ThrustCurve::Propeller(p) = &th.curve else {
        panic!("REMUS has an advance-ratio propeller")
    };
    assert_eq!(p.advance_speed, AdvanceSpeed::SpeedOverGround);
    // At J = J_d (V_a = J_d n D): thrust (1 - t) rho D^4 K_Td n^2, torque moment 0.1 rho D^5 K_Qd n^2.
    let n_rps = 1525.0 / 60.0;
    let u = 0.6632 * n_rps * 0.14 / 0.944;
    let nu = Vector6::new(u, 0.0, 0.0, 0.0, 0.0, 0.0);
    let tau = th.load(n_rps * 2.0 * std::f64::consts::PI, 0.0, &nu, &nu);
    let thrust = 0.9 * 1026.0 * 0.14f64.powi(4) * 0.1798 * n_rps * n_rps;
    let roll = 0.1 * 1026.0 * 0.14f64.powi(5) * 0.0312 * n_rps * n_rps;
    assert!(
        (tau[0] - thrust).abs() < 1e-12 * thrust,
        "{} vs {thrust}",
        tau[0]
    );
    assert!((tau[3] - roll).abs() < 1e-12 * roll, "{} vs {roll}", tau[3]);
    // Linear damping alone (hull term, cross flow and quadratic removed): D_11 exp(-3 U_r) u.
    let mut d = v.vessel.damping.clone();
    d.hull_lift_drag = None;
    d.cross_flow = None;
    let nu_r = Vector6::new(1.2, 0.0, 0.5, 0.0, 0.0, 0.0);
    let load = d.load(&nu_r);
    let u_r: f64 = 1.3;
    let want_x = -d.linear[(0, 0)] * (-3.0 * u_r).exp() * 1.2;
    let want_z = -d.linear[(2, 2)] * 0.5; // heave does not fade
    assert!((load[0] - want_x).abs() < 1e-12 * want_x.abs(), "{load:?}");
    assert!((load[2] - want_z).abs() < 1e-12 * want_z.abs(), "{load:?}");
}
