//! The Otter from rest with both propellers commanded to 100 rad/s, calm water, against
//! PVS's own run (tests/data/reference/fossen/traj_otter_n100_100_nocurrent.csv: forward Euler,
//! h = 0.02 s). Our RK4 must reach PVS's steady surge speed within 0.5 % and x(120 s)
//! within 1 %. The steady heave and trim are set by the payload weight and G: they do
//! not depend on the integrator either.

mod dynamics_support;

use dynamics_support::{read_csv, reference_dir};
use vessel_sim::config::vessel::VesselConfig;
use vessel_sim::model::environment::Environment;
use vessel_sim::model::simulator::{Commands, Simulator, State};
use vessel_sim::model::Vector6;

/// The last row of the reference trajectory: t, x, y, z, phi, theta, psi, u, ...
fn reference_row(t_s: f64) -> Vec<f64> {
    let table = read_csv(&reference_dir().join("fossen/traj_otter_n100_100_nocurrent.csv"));
    assert_eq!(
        &table.header[..8],
        &["t", "x", "y", "z", "phi", "theta", "psi", "u"]
    );
    table
        .rows
        .into_iter()
        .find(|row| (row[0] - t_s).abs() < 1e-9)
        .unwrap()
}

#[test]
fn otter_reaches_pvs_steady_speed_and_distance() {
    let loaded = VesselConfig::from_catalogue("otter").unwrap().unwrap();
    let h = 0.02;
    let mut sim = Simulator::new(
        loaded.vessel,
        loaded.thrusters,
        Environment::calm(),
        State::at_rest(),
        h,
    );
    let commands = Commands {
        tau_body: Vector6::zeros(),
        thruster_speed: vec![100.0, 100.0],
        thruster_angle_rad: vec![0.0, 0.0],
        fin_angle_rad: Vec::new(),
    };
    for _ in 0..6000 {
        sim.step(&commands).unwrap();
    }
    let s = sim.state();
    assert!((s.time_s - 120.0).abs() < 1e-9);
    let r = reference_row(120.0);
    let (x_ref, z_ref, theta_ref, u_ref) = (r[1], r[3], r[5], r[7]);
    assert!(
        (u_ref - 2.982).abs() < 1e-3,
        "reference steady speed {u_ref}"
    );
    let u = s.nu[0];
    let x = s.eta[0];
    println!(
        "u = {u} (PVS {u_ref}), x = {x} (PVS {x_ref}), z = {} ({z_ref}), theta = {} ({theta_ref})",
        s.eta[2], s.eta[4]
    );
    assert!(
        (u - u_ref).abs() < 0.005 * u_ref,
        "steady surge {u} vs {u_ref}"
    );
    assert!((x - x_ref).abs() < 0.01 * x_ref, "x(120 s) {x} vs {x_ref}");
    assert!(
        (s.eta[2] - z_ref).abs() < 0.01 * z_ref.abs(),
        "z {} vs {z_ref}",
        s.eta[2]
    );
    assert!(
        (s.eta[4] - theta_ref).abs() < 0.01 * theta_ref.abs(),
        "theta {} vs {theta_ref}",
        s.eta[4]
    );
    // Symmetric thrust, symmetric hull: no sway, roll or yaw.
    assert!(s.eta[1].abs() < 1e-9 && s.eta[3].abs() < 1e-9 && s.eta[5].abs() < 1e-9);
    // Shaft speeds reached their command.
    assert!((s.thrusters[0].speed - 100.0).abs() < 1e-6);
}

/// The Otter with its payload inside the hydrostatic balance (`otter_consistent`) has
/// thrust = drag at 2 k n^2 / X_u: the steady surge speed of MSS's otter.m run
/// (tests/data/reference/fossen/traj_otter_mss_rk4_n100_100_nocurrent.csv), a model that
/// differs from PVS in added mass and inertia but not in surge thrust and damping.
/// With its propellers stopped it stays where it is.
#[test]
fn consistent_otter_reaches_mss_steady_speed_and_rests_when_stopped() {
    let mss = read_csv(&reference_dir().join("fossen/traj_otter_mss_rk4_n100_100_nocurrent.csv"));
    let u_mss = mss.rows.last().unwrap()[mss.col("u")];
    for (speed, expect) in [(100.0, Some(u_mss)), (0.0, None)] {
        let loaded = VesselConfig::from_catalogue("otter_consistent")
            .unwrap()
            .unwrap();
        let mut sim = Simulator::new(
            loaded.vessel,
            loaded.thrusters,
            Environment::calm(),
            State::at_rest(),
            0.02,
        );
        let c = Commands {
            thruster_speed: vec![speed, speed],
            ..Default::default()
        };
        for _ in 0..6000 {
            sim.step(&c).unwrap();
        }
        let s = sim.state();
        match expect {
            Some(u_ref) => assert!(
                (s.nu[0] - u_ref).abs() < 0.005 * u_ref,
                "u {} vs MSS {u_ref}",
                s.nu[0]
            ),
            None => assert!(s.nu.norm() < 1e-12 && s.eta.norm() < 1e-12, "{:?}", s.eta),
        }
    }
}
