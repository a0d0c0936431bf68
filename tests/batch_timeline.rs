//! The scenario timeline: commands, tau, timed wrenches and thruster failures, applied
//! at the first tick at or after their time.

use std::path::Path;

use vessel_sim::config::scenario::Scenario;
use vessel_sim::io::timeline::Timeline;

const TEXT: &str = "\
simulation: {rate_hz: 10}
vessel: otter
commands:
  thruster_speed: {port: 50, starboard: 50}
  tau: {y_n: 1.0}
timeline:
  - at_s: 2.0
    wrench: {tau: {x_n: 10.0, n_nm: 3.0}, duration_s: 1.5}
  - at_s: 1.0
    thruster_speed: {port: 80}
  - at_s: 3.0
    tau: {y_n: 2.0}
  - at_s: 4.0
    fail_thrusters: [starboard]
  - at_s: 5.0
    restore_thrusters: [starboard]
";

#[test]
fn events_apply_in_time_order_and_wrenches_expire() {
    let s = Scenario::from_yaml_str(TEXT, "t.yaml", Path::new(".")).unwrap();
    assert_eq!(s.timeline[0].at_s, 1.0, "sorted by time");
    let mut sim = s.build_simulator().unwrap();
    let mut tl = Timeline::new(&s);
    let mut c = s.initial_commands();
    let mut env = s.environment.clone();
    let mut log = Vec::new();
    while sim.time_s() < 6.0 - 1e-9 {
        let t = sim.time_s();
        tl.apply(t, &mut c, &mut sim, &mut env, &s).unwrap();
        sim.step(&c).unwrap();
        log.push((
            t,
            c.clone(),
            sim.thrusters()[1].failed,
            sim.last_output().loads.thrust,
        ));
    }
    assert_eq!(tl.pending(), 0);
    let at = |t: f64| log.iter().find(|e| (e.0 - t).abs() < 1e-9).unwrap();
    assert_eq!(at(0.9).1.thruster_speed, vec![50.0, 50.0]);
    assert_eq!(at(1.0).1.thruster_speed, vec![80.0, 50.0]);
    assert_eq!(at(1.9).1.tau_body[0], 0.0);
    assert_eq!(at(2.0).1.tau_body[0], 10.0);
    assert_eq!(at(2.0).1.tau_body[1], 1.0);
    // At 3 s the held tau is replaced; the wrench still in force stays on top.
    assert_eq!(at(3.0).1.tau_body[1], 2.0);
    assert_eq!(at(3.0).1.tau_body[0], 10.0);
    assert_eq!(at(3.4).1.tau_body[5], 3.0);
    // 2.0 + 1.5 s: gone.
    assert!(at(3.5).1.tau_body[0].abs() < 1e-12 && at(3.5).1.tau_body[5].abs() < 1e-12);
    assert_eq!(at(3.5).1.tau_body[1], 2.0);
    // The thrust load includes the wrench: +10 N surge and +3 N m yaw between 1.9 s and
    // 2.5 s (the port propeller has long settled at 80 rad/s: T = 0.1 s).
    assert!((at(2.5).3[0] - at(1.9).3[0] - 10.0).abs() < 0.05);
    assert!((at(2.5).3[5] - at(1.9).3[5] - 3.0).abs() < 0.05);
    assert!(!at(3.9).2 && at(4.0).2 && at(4.9).2 && !at(5.0).2);
    // A failed starboard propeller: only the port one pushes (plus the wrench-free tau).
    let (_, _, _, thrust) = at(4.5);
    let port_only = sim.thrusters()[0].thrust_n(80.0);
    assert!(
        (thrust[0] - port_only).abs() < 1e-6 * port_only,
        "{} vs {port_only}",
        thrust[0]
    );
}

#[test]
fn environment_events_are_checked_against_the_environment_schema() {
    // A new `current` for the environment is validated when the scenario is read and a
    // bad one reported at the event (the schema denies unknown fields).
    let text =
        "vessel: otter\ntimeline:\n  - at_s: 1.0\n    current: {speed_mps: 0.5, no_such_key: 1}\n";
    let e = Scenario::from_yaml_str(text, "e.yaml", Path::new(".")).unwrap_err();
    assert_eq!(e.key_path, "timeline[0]", "{e}");
    assert_eq!(e.line, Some(3), "{e}");
    assert!(e.message.contains("environment after this event"), "{e}");
}
