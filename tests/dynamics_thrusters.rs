//! Thrusters: geometry of the generalized force, thrust curves, shaft lag, saturation,
//! azimuth rate limits, failures; non-finite states refused; reset keeps the clock.

use std::path::Path;

use vessel_sim::config::vessel::{LoadedVessel, VesselConfig, CATALOGUE};
use vessel_sim::model::environment::Environment;
use vessel_sim::model::simulator::{Commands, SimError, Simulator, State};
use vessel_sim::model::Vector6;

fn otter_text() -> &'static str {
    CATALOGUE.iter().find(|(n, _)| *n == "otter").unwrap().1
}

/// The Otter with its thrusters replaced by `thrusters_yaml`.
fn otter_with(thrusters_yaml: &str) -> LoadedVessel {
    let text = otter_text();
    let i = text.find("\nthrusters:").unwrap();
    let t = format!("{}\nthrusters:\n{thrusters_yaml}", &text[..i]);
    VesselConfig::from_yaml_str(&t, "test.yaml", Path::new(".")).unwrap()
}

fn sim_of(v: LoadedVessel, h: f64) -> Simulator {
    Simulator::new(
        v.vessel,
        v.thrusters,
        Environment::calm(),
        State::at_rest(),
        h,
    )
}

#[test]
fn otter_propellers_match_pvs_input_matrix_and_bollard_pull() {
    let v = VesselConfig::from_catalogue("otter").unwrap().unwrap();
    // PVS: tau_X = k_pos (n1|n1| + n2|n2|), tau_N = 0.0043766 (n1|n1| - n2|n2|) (B_prop).
    let (n1, n2) = (80.0, 60.0);
    let tau: Vector6 = v
        .thrusters
        .iter()
        .zip([n1, n2])
        .map(|(t, n)| t.generalized_force(t.thrust_n(n), 0.0))
        .sum();
    let x = 0.01108 * (n1 * n1 + n2 * n2);
    let n = 0.0043766 * (n1 * n1 - n2 * n2);
    assert!((tau[0] - x).abs() < 1e-12 * x);
    assert!((tau[5] - n).abs() < 1e-9 * n);
    assert!(tau[1].abs() + tau[2].abs() + tau[3].abs() + tau[4].abs() < 1e-12);
    // n_max and n_min are where one propeller gives half of the bollard pull,
    // 24.4 kgf ahead and 13.6 kgf astern.
    let p = &v.thrusters[0];
    assert!((p.thrust_n(p.speed_max) - 0.5 * 24.4 * 9.81).abs() < 1e-9);
    assert!((p.thrust_n(p.speed_min) + 0.5 * 13.6 * 9.81).abs() < 1e-9);
}

#[test]
fn shaft_speed_follows_a_first_order_lag_and_saturates() {
    let v = VesselConfig::from_catalogue("otter").unwrap().unwrap();
    let n_max = v.thrusters[0].speed_max;
    let mut sim = sim_of(v, 0.01);
    let c = Commands {
        thruster_speed: vec![50.0, 500.0],
        ..Default::default()
    };
    for _ in 0..10 {
        sim.step(&c).unwrap();
    }
    // n(t) = n_c (1 - exp(-t / T)), T = 0.1 s; the second one saturates at n_max.
    let t = sim.time_s();
    let s = &sim.state().thrusters;
    assert!((s[0].speed - 50.0 * (1.0 - (-t / 0.1f64).exp())).abs() < 1e-12);
    assert!((s[1].speed - n_max * (1.0 - (-t / 0.1f64).exp())).abs() < 1e-9);
    for _ in 0..200 {
        sim.step(&c).unwrap();
    }
    let s = &sim.state().thrusters;
    assert!((s[1].speed - n_max).abs() < 1e-6 && s[1].speed <= n_max);
    assert!((s[0].thrust_n - 0.01108 * 2500.0).abs() < 1e-6);
}

#[test]
fn azimuth_turns_at_its_rate_limit_the_short_way_round() {
    let v = otter_with(
        "  - name: pod\n    position_m: [-0.9, 0.0, 0.2]\n    azimuth: {rate_limit_deg_s: 30.0}\n    thrust: {k_ahead: 0.01, k_astern: 0.005}\n    time_constant_s: 0.0\n    speed_min: -100\n    speed_max: 100\n",
    );
    let mut sim = sim_of(v, 0.01);
    let c = Commands {
        thruster_speed: vec![40.0],
        thruster_angle_rad: vec![90f64.to_radians()],
        ..Default::default()
    };
    for _ in 0..100 {
        sim.step(&c).unwrap();
    }
    let a = sim.state().thrusters[0].angle_rad;
    assert!(
        (a - 30f64.to_radians()).abs() < 1e-9,
        "angle after 1 s: {}",
        a.to_degrees()
    );
    for _ in 0..300 {
        sim.step(&c).unwrap();
    }
    let a = sim.state().thrusters[0].angle_rad;
    assert!(
        (a - 90f64.to_radians()).abs() < 1e-12,
        "no overshoot: {}",
        a.to_degrees()
    );
    // Thrust to starboard from a pod at x = -0.9, z = 0.2: Y > 0, K = -z Y < 0, N = x Y < 0.
    let l = &sim.last_output().loads.thrust;
    let f = 0.01 * 1600.0;
    assert!((l[1] - f).abs() < 1e-9 * f && l[0].abs() < 1e-9 * f);
    assert!((l[3] + 0.2 * f).abs() < 1e-9 && (l[5] + 0.9 * f).abs() < 1e-9);
    // From 90 deg to -150 deg the short way is through 180 deg (+120 deg, not -240 deg).
    let c2 = Commands {
        thruster_angle_rad: vec![(-150f64).to_radians()],
        ..c.clone()
    };
    for _ in 0..100 {
        sim.step(&c2).unwrap();
    }
    let a = sim.state().thrusters[0].angle_rad;
    assert!((a - 120f64.to_radians()).abs() < 1e-9, "{}", a.to_degrees());
}

#[test]
fn thrust_table_interpolates_and_failures_cut_thrust() {
    let v = otter_with(
        "  - name: jet\n    position_m: [-1.0, 0.0, 0.0]\n    direction: [1.0, 0.0, 0.0]\n    thrust: {speed: [-50, 0, 50, 100], thrust_n: [-20, 0, 30, 100]}\n    time_constant_s: 0.0\n    speed_min: -50\n    speed_max: 100\n",
    );
    let t = &v.thrusters[0];
    assert!((t.thrust_n(75.0) - 65.0).abs() < 1e-12);
    assert!((t.thrust_n(-25.0) + 10.0).abs() < 1e-12);
    let mut sim = sim_of(v, 0.01);
    let c = Commands {
        thruster_speed: vec![75.0],
        ..Default::default()
    };
    sim.step(&c).unwrap();
    assert!((sim.last_output().loads.thrust[0] - 65.0).abs() < 1e-12);
    assert!(sim.set_thruster_failed(0, true));
    assert!(!sim.set_thruster_failed(1, true));
    sim.step(&c).unwrap();
    assert_eq!(sim.last_output().loads.thrust[0], 0.0);
    assert_eq!(sim.state().thrusters[0].thrust_n, 0.0);
    sim.set_thruster_failed(0, false);
    sim.step(&c).unwrap();
    sim.step(&c).unwrap();
    assert!((sim.last_output().loads.thrust[0] - 65.0).abs() < 1e-12);
}

#[test]
fn non_finite_state_is_refused_and_reset_keeps_the_clock() {
    let v = VesselConfig::from_catalogue("otter").unwrap().unwrap();
    let mut sim = sim_of(v, 0.01);
    let good = Commands {
        thruster_speed: vec![100.0, 100.0],
        ..Default::default()
    };
    for _ in 0..100 {
        sim.step(&good).unwrap();
    }
    let before = sim.state().clone();
    let bad = Commands {
        tau_body: Vector6::new(f64::NAN, 0.0, 0.0, 0.0, 0.0, 0.0),
        ..good.clone()
    };
    match sim.step(&bad) {
        Err(SimError::NonFinite { time_s, .. }) => assert_eq!(time_s, before.time_s),
        other => panic!("expected NonFinite, got {other:?}"),
    }
    assert_eq!(sim.state(), &before, "the state is kept on a fault");
    // An infinite force overflows too.
    let inf = Commands {
        tau_body: Vector6::new(0.0, f64::INFINITY, 0.0, 0.0, 0.0, 0.0),
        ..good.clone()
    };
    assert!(sim.step(&inf).is_err());
    sim.step(&good).unwrap();
    let t = sim.time_s();
    sim.reset_state();
    assert_eq!(sim.time_s(), t);
    assert_eq!(sim.state().eta, Vector6::zeros());
    assert_eq!(sim.state().nu, Vector6::zeros());
    assert_eq!(sim.state().thrusters[0].speed, 0.0);
}
