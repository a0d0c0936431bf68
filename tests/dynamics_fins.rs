//! Control surfaces: the REMUS 100's tail rudder and stern planes against Fossen's Python
//! Vehicle Simulator (tests/data/remus100_fins_pvs.json, made by running PVS
//! `remus100.dynamics` itself), their first-order deflection lag and limit, and what they
//! do to the vehicle: a rudder turns it, stern planes pitch it, in the signs the file says.

use std::path::Path;

mod dynamics_support;
use dynamics_support::parse_csv;

use vessel_sim::config::scenario::Scenario;
use vessel_sim::config::vessel::VesselConfig;
use vessel_sim::model::environment::Environment;
use vessel_sim::model::simulator::{Commands, Simulator, State};
use vessel_sim::model::thrusters::ThrustCurve;
use vessel_sim::model::{Vector3, Vector6};

fn json() -> serde_json::Value {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/remus100_fins_pvs.json");
    serde_json::from_str(&std::fs::read_to_string(p).unwrap()).unwrap()
}

fn v6(v: &serde_json::Value) -> Vector6 {
    let a: Vec<f64> = v
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    Vector6::from_column_slice(&a)
}

#[test]
fn remus_fin_loads_equal_pvs() {
    let remus = VesselConfig::from_catalogue("remus100").unwrap().unwrap();
    let (rudder, planes) = (&remus.fins[0], &remus.fins[1]);
    assert_eq!(
        (rudder.name.as_str(), planes.name.as_str()),
        ("rudder", "stern_planes")
    );
    let data = json();
    let cases = data["cases"].as_array().unwrap();
    assert_eq!(cases.len(), 3);
    for c in cases {
        let nu = v6(&c["nu"]);
        // PVS holds the deflection used within +-15 deg; so does Fin::angle_command.
        let dr = rudder.angle_command(c["delta_r_rad"].as_f64().unwrap(), 0.0);
        let ds = planes.angle_command(c["delta_s_rad"].as_f64().unwrap(), 0.0);
        let tau = rudder.generalized_force(dr, &nu) + planes.generalized_force(ds, &nu);
        let want = v6(&c["tau_fins"]);
        let scale = want.norm();
        assert!(
            (tau - want).norm() <= 1e-12 * scale,
            "nu {nu:?}: {tau:?} vs PVS {want:?}"
        );
    }
}

#[test]
fn fin_loads_obey_their_geometry() {
    let remus = VesselConfig::from_catalogue("remus100").unwrap().unwrap();
    for fin in &remus.fins {
        let nu = Vector6::new(1.7, -0.3, 0.4, 0.1, -0.2, 0.3);
        let a = 0.12;
        let tau = fin.generalized_force(a, &nu);
        let f = Vector3::new(tau[0], tau[1], tau[2]);
        // The moment is r x F about CO; no lift along the span; drag opposes surge.
        let m = fin.position_m.cross(&f);
        assert!((Vector3::new(tau[3], tau[4], tau[5]) - m).norm() < 1e-14 * (1.0 + m.norm()));
        assert!(f.dot(&fin.span_axis).abs() < 1e-14, "{}", fin.name);
        assert!(tau[0] < 0.0);
        // Lift odd and drag even in the deflection; both grow as the in-plane speed squared.
        let back = fin.generalized_force(-a, &nu);
        let lift = (f - Vector3::new(back[0], back[1], back[2])) / 2.0;
        assert!(lift.cross(&fin.lift_direction).norm() < 1e-14 * lift.norm());
        assert!(lift.dot(&fin.lift_direction) > 0.0);
        let doubled = fin.generalized_force(a, &(2.0 * nu));
        assert!((doubled - 4.0 * tau).norm() < 1e-12 * tau.norm());
        // Flow along the span only: no force.
        let along = fin.span_axis * 2.0;
        let nu_span = Vector6::new(along.x, along.y, along.z, 0.0, 0.0, 0.0);
        assert_eq!(fin.generalized_force(a, &nu_span).norm(), 0.0);
    }
}

fn remus_sim(nu0: Vector6) -> Simulator {
    let mut remus = VesselConfig::from_catalogue("remus100").unwrap().unwrap();
    // Without the propeller torque's roll moment the hull is mirror-symmetric, port to
    // starboard: what these tests of the fins' geometry rely on.
    for t in &mut remus.thrusters {
        if let ThrustCurve::Propeller(p) = &mut t.curve {
            p.torque_moment_scale = 0.0;
        }
    }
    Simulator::new(
        remus.vessel,
        remus.thrusters,
        Environment::calm(),
        State::new(Vector6::new(0.0, 0.0, 20.0, 0.0, 0.0, 0.0), nu0),
        0.01,
    )
    .with_fins(remus.fins)
}

fn commands(rudder: f64, planes: f64, propeller: f64) -> Commands {
    Commands {
        tau_body: Vector6::zeros(),
        thruster_speed: vec![propeller],
        thruster_angle_rad: vec![0.0],
        fin_angle_rad: vec![rudder, planes],
    }
}

#[test]
fn deflections_follow_a_first_order_lag_within_their_limit() {
    let mut sim = remus_sim(Vector6::zeros());
    let c = commands(0.1, 1.0, 0.0); // the planes asked for 57 deg: held at 15
    for k in 1..=50 {
        sim.step(&c).unwrap();
        let t = k as f64 * 0.01;
        let lag = 1.0 - (-t / 0.1).exp();
        let a = &sim.state().fin_angles_rad;
        assert!((a[0] - 0.1 * lag).abs() < 1e-15, "t = {t}: {}", a[0]);
        assert!((a[1] - 15f64.to_radians() * lag).abs() < 1e-15);
    }
    // A NaN command holds the deflection; a missing one is 0.
    let held = sim.state().fin_angles_rad.clone();
    let mut nan = commands(f64::NAN, 0.0, 0.0);
    nan.fin_angle_rad.truncate(1);
    sim.step(&nan).unwrap();
    let a = &sim.state().fin_angles_rad;
    assert_eq!(a[0], held[0]);
    assert!(a[1] < held[1]);
}

#[test]
fn rudder_turns_and_stern_planes_pitch_the_remus() {
    // Cruising at 1.5 m/s, propeller at the speed that holds it.
    let cruise = Vector6::new(1.5, 0.0, 0.0, 0.0, 0.0, 0.0);
    let n = 1200.0 / 60.0 * 2.0 * std::f64::consts::PI;
    let run = |rudder: f64, planes: f64| {
        let mut sim = remus_sim(cruise);
        let c = commands(rudder, planes, n);
        for _ in 0..500 {
            sim.step(&c).unwrap();
        }
        sim.state().clone()
    };
    let straight = run(0.0, 0.0);
    assert!(
        straight.eta[5].abs() < 1e-9 && straight.nu[5].abs() < 1e-9,
        "no fin, no turn"
    );
    let starboard = run(10f64.to_radians(), 0.0);
    // Positive rudder: lift to port at the tail, the bow swings to starboard.
    assert!(
        starboard.nu[5] > 0.05 && starboard.eta[5] > 0.2,
        "{:?}",
        starboard.eta
    );
    let port = run(-10f64.to_radians(), 0.0);
    assert!(
        (port.eta[5] + starboard.eta[5]).abs() < 1e-9 * starboard.eta[5].abs(),
        "mirror"
    );
    // Positive stern planes: lift up at the tail, bow down (theta < 0), the AUV goes deeper.
    let dive = run(0.0, 10f64.to_radians());
    assert!(dive.eta[4] < -0.05, "{:?}", dive.eta);
    assert!(dive.eta[2] > straight.eta[2] + 0.1);
}

#[test]
fn scenarios_command_fins_by_name_and_refuse_unknown_ones() {
    let text = "vessel: remus100\ninitial: {nu: {u_mps: 1.5}}\ncommands:\n  thruster_speed: {propeller: 120}\n  fin_angle_deg: {rudder: 10}\ntimeline:\n  - at_s: 1.0\n    fin_angle_deg: {rudder: -10, stern_planes: 5}\n";
    let s = Scenario::from_yaml_str(text, "s.yaml", Path::new(".")).unwrap();
    let c = s.initial_commands();
    assert_eq!(c.fin_angle_rad, vec![10f64.to_radians(), 0.0]);
    assert_eq!(
        s.timeline[0].fin_angle_rad,
        vec![(0, -10f64.to_radians()), (1, 5f64.to_radians())]
    );
    let mut out = Vec::new();
    vessel_sim::io::batch::run(&s, 2.0, 100, &mut out).unwrap();
    let table = parse_csv(&String::from_utf8(out).unwrap(), "batch output").unwrap();
    let col = table.col("rudder_deflection");
    assert_eq!(table.header[col + 1], "stern_planes_deflection");
    let last = table.rows.last().unwrap();
    assert_eq!(last[0], 2.0);
    // The closed-form lag (T = 0.1 s): toward +10 deg from rest for 1 s, then toward the
    // event's -10 deg (rudder) and +5 deg (planes) for 1 s.
    let e10 = (-10.0f64).exp();
    let a1 = 10f64.to_radians() * (1.0 - e10);
    let rudder = -10f64.to_radians() + (a1 + 10f64.to_radians()) * e10;
    assert!(
        (last[col] - rudder).abs() < 1e-12,
        "{} vs {rudder}",
        last[col]
    );
    assert!((last[col + 1] - 5f64.to_radians() * (1.0 - e10)).abs() < 1e-12);

    let bad = text.replace(
        "fin_angle_deg: {rudder: 10}",
        "fin_angle_deg: {elevator: 10}",
    );
    let e = Scenario::from_yaml_str(&bad, "s.yaml", Path::new(".")).unwrap_err();
    assert_eq!(e.key_path, "commands.fin_angle_deg.elevator", "{e}");
    assert!(
        e.message.contains("no fin named 'elevator'") && e.message.contains("stern_planes"),
        "{e}"
    );
}
