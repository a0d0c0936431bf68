//! One environment in force, whoever changes it: ROS parameters and timeline events compose
//! in the order they come, the node's parameters always show what is simulated, and a reset
//! restarts the run (timeline changes undone) but keeps the parameters ROS has set.
#![cfg(feature = "ros")]

use std::f64::consts::PI;
use std::path::Path;

use ros2_client::ParameterValue;
use vessel_sim::config::scenario::Scenario;
use vessel_sim::io::ros::host::SimHost;
use vessel_sim::io::ros::sim_host::ScenarioHost;

const TEXT: &str = "\
simulation: {rate_hz: 10}
vessel: otter
environment:
  wind: {speed_mps: 5.0, direction_from_deg: 45}
  current: {speed_mps: 0.3, direction_to_deg: 90}
timeline:
  - at_s: 1.0
    current: {speed_mps: 0.8, direction_to_deg: 180}
  - at_s: 2.0
    wind: {speed_mps: 12.0, direction_from_deg: 0}
";

fn host() -> ScenarioHost {
    let s = Scenario::from_yaml_str(TEXT, "t.yaml", Path::new(".")).unwrap();
    ScenarioHost::new(s).unwrap()
}

fn param(h: &ScenarioHost, name: &str) -> f64 {
    match h.parameters().into_iter().find(|(n, _)| n == name) {
        Some((_, ParameterValue::Double(x))) => x,
        Some((_, ParameterValue::Integer(i))) => i as f64,
        other => panic!("{name}: {other:?}"),
    }
}

/// Run until simulation time `t_s` (10 Hz ticks, no ROS commands).
fn run_to(h: &mut ScenarioHost, t_s: f64) {
    let n = h.thrusters().len();
    let commands = vessel_sim::model::simulator::Commands {
        thruster_speed: vec![0.0; n],
        thruster_angle_rad: vec![0.0; n],
        ..Default::default()
    };
    while h.state().time_s < t_s - 1e-9 {
        h.step(&commands, &vec![false; n], &vec![false; n], &[])
            .unwrap();
    }
}

/// Speed (m/s) and the direction it moves TO (rad from North) of an NED velocity.
fn speed_to(v: &vessel_sim::model::Vector3) -> (f64, f64) {
    (v[0].hypot(v[1]), v[1].atan2(v[0]).rem_euclid(2.0 * PI))
}

#[test]
fn a_parameter_set_survives_a_later_event_in_another_section() {
    let mut h = host();
    let g0 = h.parameters_generation();
    h.set_parameter("environment.wind.speed_mps", &ParameterValue::Double(7.0))
        .unwrap();
    assert_eq!(
        h.parameters_generation(),
        g0,
        "a set is announced by its caller"
    );
    run_to(&mut h, 1.5);
    assert!(h.parameters_generation() > g0, "the event at 1 s is seen");
    assert_eq!(param(&h, "environment.current.speed_mps"), 0.8);
    assert_eq!(param(&h, "environment.current.direction_to_deg"), 180.0);
    assert_eq!(
        param(&h, "environment.wind.speed_mps"),
        7.0,
        "the set wind stays"
    );
    // And the simulation runs what the parameters say.
    let e = &h.output().environment;
    let (vc, to_c) = speed_to(&e.current_ned_mps);
    assert!(
        (vc - 0.8).abs() < 1e-12 && (to_c - PI).abs() < 1e-12,
        "{vc} {to_c}"
    );
    let (vw, to_w) = speed_to(&e.wind_ned_mps);
    // FROM 45 deg: the air moves toward 225 deg.
    assert!((vw - 7.0).abs() < 1e-12 && (to_w - 225f64.to_radians()).abs() < 1e-12);
}

#[test]
fn a_later_event_replaces_a_set_section_whole() {
    let mut h = host();
    h.set_parameter("environment.wind.speed_mps", &ParameterValue::Double(7.0))
        .unwrap();
    run_to(&mut h, 2.5);
    assert_eq!(
        param(&h, "environment.wind.speed_mps"),
        12.0,
        "latest change wins"
    );
    assert_eq!(param(&h, "environment.wind.direction_from_deg"), 0.0);
    let (vw, _) = speed_to(&h.output().environment.wind_ned_mps);
    assert!((vw - 12.0).abs() < 1e-12);
}

#[test]
fn a_reset_undoes_the_timeline_and_keeps_the_parameters_set() {
    let mut h = host();
    h.set_parameter("environment.wind.speed_mps", &ParameterValue::Double(7.0))
        .unwrap();
    h.set_parameter(
        "environment.current.speed_mps",
        &ParameterValue::Double(0.5),
    )
    .unwrap();
    run_to(&mut h, 2.5);
    assert_eq!(param(&h, "environment.wind.speed_mps"), 12.0);
    let g = h.parameters_generation();
    h.reset().unwrap();
    assert!(h.parameters_generation() > g, "a reset is announced");
    // The scenario's environment with the two sets applied, as at start-up.
    assert_eq!(param(&h, "environment.wind.speed_mps"), 7.0);
    assert_eq!(param(&h, "environment.wind.direction_from_deg"), 45.0);
    assert_eq!(param(&h, "environment.current.speed_mps"), 0.5);
    assert_eq!(param(&h, "environment.current.direction_to_deg"), 90.0);
    let t0 = h.state().time_s;
    run_to(&mut h, t0 + 0.5);
    let e = &h.output().environment;
    let (vc, to_c) = speed_to(&e.current_ned_mps);
    assert!((vc - 0.5).abs() < 1e-12 && (to_c - PI / 2.0).abs() < 1e-12);
    assert!((speed_to(&e.wind_ned_mps).0 - 7.0).abs() < 1e-12);
    // The timeline runs again from the reset: its current arrives 1 s later.
    run_to(&mut h, t0 + 1.5);
    assert_eq!(param(&h, "environment.current.speed_mps"), 0.8);
}

#[test]
fn parameters_set_together_are_all_or_nothing_and_a_reset_replays_removals() {
    let text = "vessel: otter\nenvironment:\n  wind: {speed_mps: 5.0}\n  waves: {spectrum: jonswap, hs_m: 1.0, tp_s: 6.0}\n";
    let s = Scenario::from_yaml_str(text, "t.yaml", Path::new(".")).unwrap();
    let mut h = ScenarioHost::new(s).unwrap();
    let names =
        |h: &ScenarioHost| -> Vec<String> { h.parameters().into_iter().map(|p| p.0).collect() };
    let bad = [
        (
            "environment.wind.speed_mps".to_string(),
            ParameterValue::Double(9.0),
        ),
        (
            "environment.waves.hs_m".to_string(),
            ParameterValue::Double(-1.0),
        ),
    ];
    let e = h.set_parameters(&bad).unwrap_err();
    assert!(e.contains("hs_m"), "{e}");
    assert_eq!(
        param(&h, "environment.wind.speed_mps"),
        5.0,
        "nothing changed"
    );
    // Valid only together: ittc takes exactly one of tp_s, t1_s, tz_s.
    let one = [(
        "environment.waves.t1_s".to_string(),
        ParameterValue::Double(5.0),
    )];
    assert!(h.set_parameters(&one).is_err(), "jonswap takes no t1_s");
    let switch = [
        (
            "environment.waves.spectrum".to_string(),
            ParameterValue::String("ittc".into()),
        ),
        (
            "environment.waves.t1_s".to_string(),
            ParameterValue::Double(5.0),
        ),
        ("environment.waves.tp_s".to_string(), ParameterValue::NotSet),
    ];
    h.set_parameters(&switch).unwrap();
    let n = names(&h);
    assert!(n.contains(&"environment.waves.t1_s".to_string()));
    assert!(!n.contains(&"environment.waves.tp_s".to_string()), "{n:?}");
    h.reset().unwrap();
    assert_eq!(names(&h), n, "the reset keeps the switch, removal included");
    assert_eq!(param(&h, "environment.waves.t1_s"), 5.0);
}
