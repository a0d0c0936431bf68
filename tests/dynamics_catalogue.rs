//! The supply vessel and the REMUS 100 against Fossen's data, and properties of the
//! underwater model: linear roll/pitch frequencies, quaternion attitude.

mod dynamics_support;

use dynamics_support::*;
use vessel_sim::config::vessel::{LoadedVessel, VesselConfig};
use vessel_sim::model::environment::Environment;
use vessel_sim::model::simulator::{Commands, Simulator, State};
use vessel_sim::model::vessel::{AttitudeRepresentation, Damping, Restoring};
use vessel_sim::model::{Matrix6, Vector6};

const TOL: f64 = 1e-9;

fn catalogue(name: &str) -> LoadedVessel {
    VesselConfig::from_catalogue(name).unwrap().unwrap()
}

#[test]
fn supply_vessel_matches_mss_supply_mat() {
    let r = fossen_json("supply_main_mss.json");
    let v = catalogue("supply").vessel;
    let e = rel_err(&v.rigid_body.m_rb, &mat6(&r["MRB"]));
    assert!(e < TOL, "M_RB {e:e}");
    let e = rel_err(&v.m_a, &mat6(key(&r, "A_at_last_freq")));
    assert!(e < TOL, "M_A {e:e}");
    assert_eq!(v.rigid_body.mass_kg, r["m"].as_f64().unwrap());
    // CG from vessel.main: LCG from Lpp/2, VCG from the keel; CO on the waterline (T = 6 m).
    let cg = &r["CG [LCG,0,VCG] wrt Lpp/2 and keel"];
    let t = r["T"].as_f64().unwrap();
    assert!((v.rigid_body.r_g_m.x - cg[0].as_f64().unwrap()).abs() < 1e-6);
    assert!((v.rigid_body.r_g_m.z - (t - cg[2].as_f64().unwrap())).abs() < 1e-6);
    // Restoring from GM_T, GM_L and displacement (rho g V GM).
    let Restoring::Surface { g } = v.restoring else {
        panic!()
    };
    let rg_v = 1025.0 * r["g"].as_f64().unwrap() * r["nabla"].as_f64().unwrap();
    assert!((g[(3, 3)] - rg_v * r["GM_T"].as_f64().unwrap()).abs() < 1e-9 * g[(3, 3)]);
}

#[test]
fn remus100_matches_pvs() {
    let r = &fossen_json("other_vessels_matrices_pvs.json")["remus100"];
    let v = catalogue("remus100").vessel;
    for (name, ours, theirs) in [
        ("M_RB", v.rigid_body.m_rb, mat6(&r["M_RB"])),
        ("M_A", v.m_a, mat6(&r["M_A"])),
        ("M", v.m, mat6(&r["M"])),
    ] {
        let e = rel_err(&ours, &theirs);
        assert!(e < TOL, "{name}: {e:e}");
    }
    let Restoring::Underwater {
        weight_n,
        buoyancy_n,
        r_g_m,
        r_b_m,
    } = v.restoring
    else {
        panic!("REMUS is an underwater vehicle")
    };
    assert!((weight_n - r["W"].as_f64().unwrap()).abs() < TOL * weight_n);
    assert!((buoyancy_n - r["B"].as_f64().unwrap()).abs() < TOL * buoyancy_n);
    assert!((r_g_m.z - r["r_bg"][2].as_f64().unwrap()).abs() < 1e-15 && r_b_m.norm() == 0.0);
    // Surge drag 1/2 rho S CD_0 U_r^2: the hull's lift-and-drag term at zero angle of attack.
    let d = 0.5 * 1026.0 * r["S"].as_f64().unwrap() * r["CD_0"].as_f64().unwrap();
    let hull = v.damping.hull_lift_drag.as_ref().unwrap();
    let x = -hull.force(&Vector6::new(1.0, 0.0, 0.0, 0.0, 0.0, 0.0))[0];
    assert!((x - d).abs() < TOL * d, "{x} vs {d}");
    assert_eq!(v.attitude, AttitudeRepresentation::Quaternion);
}

/// Undamped small roll and pitch oscillations of the REMUS (CG 2 cm below CB) have the
/// frequencies of the linearised model M x'' + K x = 0: omega^2 = eigenvalues of M^-1 K,
/// K = diag(0, 0, 0, BG W, BG W, 0) (W = B).
#[test]
fn remus_roll_and_pitch_periods_follow_the_linear_model() {
    let mut v = catalogue("remus100").vessel;
    v.damping = Damping::none();
    let Restoring::Underwater {
        weight_n, r_g_m, ..
    } = v.restoring
    else {
        panic!()
    };
    let k = weight_n * r_g_m.z;
    let mut kk = Matrix6::zeros();
    kk[(3, 3)] = k;
    kk[(4, 4)] = k;
    for (dof, angle0) in [(3usize, 3f64.to_radians()), (4, 2f64.to_radians())] {
        // Free DOFs without stiffness are eliminated: omega^2 = k (M^-1)_ii when the
        // roll and pitch blocks of M^-1 decouple (they do for this hull).
        let omega2 = kk[(dof, dof)] * v.m_inv[(dof, dof)];
        assert!(v.m_inv[(3, 4)].abs() < 1e-15);
        let period = 2.0 * std::f64::consts::PI / omega2.sqrt();
        let mut eta = Vector6::zeros();
        eta[dof] = angle0;
        let h = 0.002;
        let mut sim = Simulator::new(
            v.clone(),
            vec![],
            Environment::calm(),
            State::new(eta, Vector6::zeros()),
            h,
        );
        // Upward zero crossings of the angle after the first quarter period.
        let mut crossings = Vec::new();
        let mut prev = angle0;
        while crossings.len() < 4 {
            sim.step(&Commands::default()).unwrap();
            let a = sim.state().eta[dof];
            if prev < 0.0 && a >= 0.0 {
                // Linear interpolation of the crossing time.
                crossings.push(sim.time_s() - h * a / (a - prev));
            }
            prev = a;
            assert!(sim.time_s() < 20.0 * period, "no oscillation");
        }
        let measured = (crossings[3] - crossings[0]) / 3.0;
        println!("dof {dof}: period {measured:.6} s, linear model {period:.6} s");
        // Amplitude 2-3 deg: the pendulum's nonlinear lengthening is < 0.02 %.
        assert!(
            (measured - period).abs() < 1e-3 * period,
            "{measured} vs {period}"
        );
    }
}

/// The same manoeuvre with Euler angles and with a quaternion gives the same motion
/// (the Otter turning at full speed in a steady roll and trim).
#[test]
fn quaternion_and_euler_attitude_agree() {
    let loaded = catalogue("otter");
    let run = |att: AttitudeRepresentation| {
        let mut v = loaded.vessel.clone();
        v.attitude = att;
        let mut sim = Simulator::new(
            v,
            loaded.thrusters.clone(),
            Environment::calm(),
            State::new(
                Vector6::new(0.0, 0.0, 0.0, 0.05, 0.02, 0.4),
                Vector6::zeros(),
            ),
            0.01,
        );
        let c = Commands {
            tau_body: Vector6::new(0.0, 5.0, 0.0, 1.0, 0.0, 0.0),
            thruster_speed: vec![100.0, 40.0],
            ..Default::default()
        };
        for _ in 0..6000 {
            sim.step(&c).unwrap();
        }
        sim.state().clone()
    };
    let a = run(AttitudeRepresentation::Euler);
    let b = run(AttitudeRepresentation::Quaternion);
    // Euler-angle psi is not wrapped, the quaternion's is.
    let mut d = a.eta - b.eta;
    d[5] = vessel_sim::model::kinematics::wrap_pi(d[5]);
    let de = d.abs().max();
    let dn = (a.nu - b.nu).abs().max();
    println!(
        "Euler vs quaternion after 60 s: eta {de:e}, nu {dn:e} (eta {:?})",
        a.eta
    );
    assert!(a.eta[5] > 6.3, "the Otter turned a full circle");
    assert!(de < 1e-8 * a.eta.abs().max() && dn < 1e-8 * a.nu.abs().max());
    let q = b.attitude_wxyz;
    assert!(((q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]).sqrt() - 1.0).abs() < 1e-14);
}

/// A vertical loop: pitch passes +-90 deg, where Euler angles are singular; the
/// quaternion attitude stays finite and unit, and the craft comes back level.
#[test]
fn remus_loops_through_vertical_with_a_quaternion() {
    let loaded = catalogue("remus100");
    let mut sim = Simulator::new(
        loaded.vessel.clone(),
        loaded.thrusters.clone(),
        Environment::calm(),
        State::new(
            Vector6::new(0.0, 0.0, 20.0, 0.0, 0.0, 0.0),
            Vector6::new(1.5, 0.0, 0.0, 0.0, 0.0, 0.0),
        ),
        0.01,
    );
    let c = Commands {
        tau_body: Vector6::new(0.0, 0.0, 0.0, 0.0, 12.0, 0.0),
        thruster_speed: vec![150.0],
        ..Default::default()
    };
    let mut max_pitch: f64 = 0.0;
    let mut upside_down = false;
    for _ in 0..3000 {
        sim.step(&c).unwrap();
        let s = sim.state();
        max_pitch = max_pitch.max(s.eta[4].abs());
        // Body z axis pointing up in NED: R[2][2] = cos(phi) cos(theta) < 0.
        let q = s.attitude_wxyz;
        let r22 = 1.0 - 2.0 * (q[1] * q[1] + q[2] * q[2]);
        upside_down |= r22 < -0.5;
    }
    assert!(
        max_pitch > 85f64.to_radians(),
        "pitch reached {} deg",
        max_pitch.to_degrees()
    );
    assert!(upside_down, "the loop went over the top");
}

/// REMUS 100: "maximum speed of 2.5 m/s at 1525 rpm" (Allen et al. 2000, as PVS quotes
/// it), from the balance of propeller thrust and the CD_0 hull drag, straight and level.
#[test]
fn remus_reaches_its_rated_speed_and_runs_straight() {
    let loaded = catalogue("remus100");
    let mut sim = Simulator::new(
        loaded.vessel.clone(),
        loaded.thrusters.clone(),
        Environment::calm(),
        State::new(
            Vector6::new(0.0, 0.0, 10.0, 0.0, 0.0, 0.0),
            Vector6::new(0.0, 0.0, 0.0, 0.0, 0.0, 0.01),
        ),
        0.01,
    );
    let c = Commands {
        thruster_speed: vec![1525.0 * std::f64::consts::PI / 30.0],
        ..Default::default()
    };
    for _ in 0..9000 {
        sim.step(&c).unwrap();
    }
    let s = sim.state();
    println!("REMUS at 1525 rpm: u = {} m/s", s.nu[0]);
    assert!((s.nu[0] - 2.5).abs() < 0.05 * 2.5, "u = {}", s.nu[0]);
    // A small initial yaw rate dies out: the model is directionally stable.
    assert!(s.nu[5].abs() < 1e-4 && s.eta[4].abs() < 1e-2);
}

/// The same loop with Euler angles is stopped before pitch reaches 90 deg, with a
/// message that names the cure, and the state is kept finite.
#[test]
fn euler_attitude_refuses_the_vertical() {
    let loaded = catalogue("remus100");
    let mut v = loaded.vessel.clone();
    v.attitude = AttitudeRepresentation::Euler;
    let mut sim = Simulator::new(
        v,
        loaded.thrusters.clone(),
        Environment::calm(),
        State::new(
            Vector6::new(0.0, 0.0, 20.0, 0.0, 0.0, 0.0),
            Vector6::new(1.5, 0.0, 0.0, 0.0, 0.0, 0.0),
        ),
        0.01,
    );
    let c = Commands {
        tau_body: Vector6::new(0.0, 0.0, 0.0, 0.0, 12.0, 0.0),
        thruster_speed: vec![150.0],
        ..Default::default()
    };
    let err = (0..3000)
        .find_map(|_| sim.step(&c).err())
        .expect("must stop");
    assert!(err.to_string().contains("attitude: quaternion"), "{err}");
    assert!(sim.state().eta.iter().all(|x| x.is_finite()));
    assert!(sim.state().eta[4].abs() <= 89f64.to_radians());
}
