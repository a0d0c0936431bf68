//! The Otter's matrices and one-step derivative against Fossen's Python Vehicle
//! Simulator (tests/data/reference/fossen/otter_matrices_pvs.json), to 1e-9 relative.

mod dynamics_support;

use dynamics_support::*;
use vessel_sim::config::vessel::VesselConfig;
use vessel_sim::model::kinematics::{h_matrix, rotation_zyx, t_zyx};
use vessel_sim::model::vessel::{hoerner_cd_2d, m2c, Restoring};
use vessel_sim::model::{Vector3, Vector6};

const TOL: f64 = 1e-9;

fn otter() -> vessel_sim::config::vessel::LoadedVessel {
    VesselConfig::from_catalogue("otter").unwrap().unwrap()
}

#[test]
fn mass_damping_and_restoring_matrices() {
    let r = fossen_json("otter_matrices_pvs.json");
    let v = otter().vessel;
    for (name, ours, theirs) in [
        ("M_RB", v.rigid_body.m_rb, mat6(&r["M_RB"])),
        ("M_A", v.m_a, mat6(&r["M_A"])),
        ("M", v.m, mat6(&r["M"])),
        ("Minv", v.m_inv, mat6(&r["Minv"])),
        ("D_linear", v.damping.linear, mat6(&r["D_linear"])),
    ] {
        let e = rel_err(&ours, &theirs);
        println!("{name}: relative error {e:e}");
        assert!(e < TOL, "{name}: relative error {e:e}");
    }
    let Restoring::Surface { g } = v.restoring else {
        panic!("the Otter is a surface vessel")
    };
    let e = rel_err(&g, &mat6(&r["G"]));
    assert!(e < TOL, "G: relative error {e:e}");
}

#[test]
fn coriolis_matrices_at_the_test_velocity() {
    let r = fossen_json("otter_matrices_pvs.json");
    let v = otter().vessel;
    let nu = vec6(&r["test_nu"]);
    let nu_r = vec6(&r["test_nu_r"]);
    let c_rb = v.rigid_body.c_rb(&nu);
    let e = rel_err(&c_rb, &mat6(key(&r, "C_RB_linear_velocity_independent")));
    println!("C_RB (8): {e:e}");
    assert!(e < TOL, "C_RB (8): {e:e}");
    let e = rel_err(
        &m2c(&v.rigid_body.m_rb, &nu),
        &mat6(&r["m2c(M_RB, test_nu)"]),
    );
    assert!(e < TOL, "C_RB (7): {e:e}");
    let e = rel_err(&v.c_a(&nu_r), &mat6(key(&r, "m2c(M_A, test_nu_r)")));
    println!("C_A(nu_r): {e:e}");
    assert!(e < TOL, "C_A(nu_r): {e:e}");
    let e = rel_err(&v.c_a(&nu), &mat6(&r["m2c(M_A, test_nu)"]));
    assert!(e < TOL, "C_A(nu): {e:e}");
    // The matrix-free products the step uses agree with the matrices.
    let f = v.rigid_body.coriolis_force(&nu);
    assert!((f - c_rb * nu).norm() < 1e-12 * (c_rb * nu).norm());
    let ca = vessel_sim::model::vessel::m2c_times(&v.m_a, &nu_r);
    assert!((ca - v.c_a(&nu_r) * nu_r).norm() < 1e-12 * ca.norm());
}

#[test]
fn cross_flow_drag_and_hoerner() {
    let r = fossen_json("otter_matrices_pvs.json");
    let p = &r["params"];
    let cd = hoerner_cd_2d(0.25, p["draft_T"].as_f64().unwrap());
    let cd_ref = key(p, "Hoerner_Cd2D").as_f64().unwrap();
    assert!(
        (cd - cd_ref).abs() < TOL * cd_ref,
        "Hoerner {cd} vs {cd_ref}"
    );
    let v = otter().vessel;
    let nu_r = vec6(&r["test_nu_r"]);
    let tau = v.damping.cross_flow.as_ref().unwrap().force(&nu_r);
    let reference = vec6(&r["crossFlowDrag(L, B_pont, T, test_nu_r)"]);
    let e = rel_err(&tau, &reference);
    println!("cross-flow drag: relative error {e:e}");
    assert!(e < TOL, "cross-flow drag {tau:?} vs {reference:?}: {e:e}");
}

#[test]
fn kinematics_and_underwater_restoring() {
    let r = fossen_json("otter_matrices_pvs.json");
    let eta = vec6(&r["test_eta"]);
    let rot = rotation_zyx(eta[3], eta[4], eta[5]);
    assert!(rel_err(&rot, &mat3(&r["Rzyx(eta[3],eta[4],eta[5])"])) < TOL);
    assert!(rel_err(&t_zyx(eta[3], eta[4]), &mat3(&r["Tzyx(eta[3],eta[4])"])) < TOL);
    let rg = Vector3::new(0.153125, 0.0, -0.246875);
    assert!(rel_err(&h_matrix(&rg), &mat6(&r["Hmtrx(r_g_total)"])) < TOL);
    let g = Restoring::Underwater {
        weight_n: 1000.0 * 9.81,
        buoyancy_n: 1010.0 * 9.81,
        r_g_m: Vector3::new(0.0, 0.0, 0.02),
        r_b_m: Vector3::zeros(),
    }
    .load_lhs(&eta, &rot);
    let e = rel_err(&g, &vec6(key(&r, "gvect(")));
    assert!(e < TOL, "gvect: {e:e}");
}

/// PVS's `dynamics()` at the test state, with the propellers at u_actual = [80, 60] rad/s
/// and a current of 0.3 m/s toward -30 deg. PVS takes the current in BODY as
/// [V cos(beta - psi), V sin(beta - psi), 0] and its derivative as [r v_c, -r u_c, 0]; we
/// give our eq. (32) the same BODY current and the exact derivative -S(nu2) v_c. By
/// Theorem 2 (C_RB(nu) nu_c = -M_RB nu_c_dot) both then differ by exactly the part of the
/// current's derivative PVS leaves out: nu_dot_ours = nu_dot_pvs + (nu_c_dot - Dnu_c_pvs).
#[test]
fn one_step_derivative() {
    let r = fossen_json("otter_matrices_pvs.json");
    let loaded = otter();
    let v = &loaded.vessel;
    let eta = vec6(&r["test_eta"]);
    let nu = vec6(&r["test_nu"]);
    let rot = rotation_zyx(eta[3], eta[4], eta[5]);
    let cur = &r["current_for_nu_r"];
    let u_c = key(cur, "u_c").as_f64().unwrap();
    let v_c = key(cur, "v_c").as_f64().unwrap();
    let nu_c = Vector6::new(u_c, v_c, 0.0, 0.0, 0.0, 0.0);
    let vc = Vector3::new(u_c, v_c, 0.0);
    let omega = Vector3::new(nu[3], nu[4], nu[5]);
    let d = -omega.cross(&vc);
    let nu_c_dot = Vector6::new(d.x, d.y, d.z, 0.0, 0.0, 0.0);
    let dnu_c_pvs = Vector6::new(nu[5] * v_c, -nu[5] * u_c, 0.0, 0.0, 0.0, 0.0);

    let mut tau = Vector6::zeros();
    for (th, n) in loaded.thrusters.iter().zip([80.0, 60.0]) {
        tau += th.generalized_force(th.thrust_n(n), 0.0);
    }
    let nu_dot = v.acceleration(&eta, &rot, &nu, &nu_c, &nu_c_dot, &tau);
    let expected = vec6(key(&r["one_step"], "nu_dot")) + (nu_c_dot - dnu_c_pvs);
    for i in 0..6 {
        let e = (nu_dot[i] - expected[i]).abs() / expected[i].abs();
        println!("nu_dot[{i}]: relative error {e:e}");
        assert!(
            e < TOL,
            "nu_dot[{i}] = {} vs {}: {e:e}",
            nu_dot[i],
            expected[i]
        );
    }
    // Shaft dynamics: PVS's Euler step of n_dot = (n_c - n)/T_n from [80, 60] to [100, 90].
    let next = vec6(&{
        let mut a = r["one_step"]["u_actual_next"].as_array().unwrap().clone();
        a.extend([0.0.into(), 0.0.into(), 0.0.into(), 0.0.into()]);
        serde_json::Value::Array(a)
    });
    for (i, (n0, nc)) in [(80.0, 100.0), (60.0, 90.0)].into_iter().enumerate() {
        let t = loaded.thrusters[i].time_constant_s;
        assert!((n0 + 0.02 * (nc - n0) / t - next[i]).abs() < 1e-12);
    }
}
