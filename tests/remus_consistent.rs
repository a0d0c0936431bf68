//! Galilean invariance in a uniform current: a craft whose every hydrodynamic load (damping,
//! hull lift and drag, C_A, fins, the propeller's inflow) sees only the velocity through the
//! water nu_r moves through the water exactly as in calm water, drifting with the current
//! (Fossen 2012, Theorem 2). `remus100_consistent` does; PVS's `remus100` takes its
//! propeller's advance speed over ground and does not.

use vessel_sim::config::vessel::VesselConfig;
use vessel_sim::model::environment::{Environment, EnvironmentSample};
use vessel_sim::model::kinematics::rotation_from_quaternion;
use vessel_sim::model::simulator::{Commands, Simulator, State};
use vessel_sim::model::{Vector3, Vector6};

/// (position NED, nu_r) after 60 s of a turn at 1525 rpm with 5 deg of rudder and 3 deg of
/// stern planes, starting at rest in the water (drifting with `current_ned`).
fn turn_in(name: &str, current_ned: Vector3) -> (Vector3, Vector6) {
    let loaded = VesselConfig::from_catalogue(name).unwrap().unwrap();
    let nu0 = Vector6::new(current_ned.x, current_ned.y, current_ned.z, 0.0, 0.0, 0.0);
    let h = 0.01;
    let mut sim = Simulator::new(
        loaded.vessel.clone(),
        loaded.thrusters.clone(),
        Environment::calm(),
        State::new(Vector6::new(0.0, 0.0, 5.0, 0.0, 0.0, 0.0), nu0),
        h,
    )
    .with_fins(loaded.fins.clone());
    let c = Commands {
        thruster_speed: vec![1525.0 * std::f64::consts::PI / 30.0],
        fin_angle_rad: vec![5f64.to_radians(), 3f64.to_radians()],
        ..Default::default()
    };
    let sample = EnvironmentSample {
        current_ned_mps: current_ned,
        ..Default::default()
    };
    for _ in 0..6000 {
        sim.step_with_sample(&c, sample.clone()).unwrap();
    }
    let s = sim.state();
    let rot = rotation_from_quaternion(&s.attitude_wxyz);
    let vc = rot.transpose() * current_ned;
    let nu_r = s.nu - Vector6::new(vc.x, vc.y, vc.z, 0.0, 0.0, 0.0);
    // The position relative to the water: minus the water's own travel.
    let p = Vector3::new(s.eta[0], s.eta[1], s.eta[2]) - current_ned * s.time_s;
    (p, nu_r)
}

fn differences(name: &str) -> (f64, f64) {
    let (p0, nu0) = turn_in(name, Vector3::zeros());
    let (p1, nu1) = turn_in(name, Vector3::new(-0.4, 0.3, 0.0));
    let dp = (p1 - p0).norm();
    let dnu = (nu1 - nu0).abs().max();
    println!(
        "{name}: position through the water differs by {dp:e} m, nu_r by {dnu:e} (nu_r {nu0:?})"
    );
    assert!(nu0[0] > 2.0 && nu0[5].abs() > 0.03, "it ran and turned");
    (dp, dnu)
}

#[test]
fn consistent_remus_moves_through_a_current_as_through_still_water() {
    let (dp, dnu) = differences("remus100_consistent");
    assert!(dp < 1e-9 && dnu < 1e-10, "{dp:e} m, {dnu:e}");
}

/// PVS's propeller sees the speed over ground: in a head current it thrusts as if slower.
#[test]
fn pvs_remus_does_not() {
    let (dp, dnu) = differences("remus100");
    assert!(dp > 0.1 && dnu > 1e-3, "{dp:e} m, {dnu:e}");
}
