//! The REMUS 100, the torpedo (PVS's four-fin variant of it) and the DP semisubmersible
//! against Fossen's Python Vehicle Simulator itself: mass matrices, the whole right-hand
//! side of one step (hull lift and drag, the faded linear damping, cross-flow drag,
//! propeller K_T(J), K_Q(J) and its roll moment, fins, restoring, current; the semisub's
//! linear model and thruster layout) at states away from equilibrium, and 120 s
//! trajectories (straight, turn, and for the AUVs a dive; calm and in a current). The
//! references were made by running PVS unmodified (tests/data/pvs_make_references.py,
//! tests/data/README.md).

mod dynamics_support;

use std::path::Path;

use dynamics_support::{mat6, read_csv, rel_err, vec6};
use vessel_sim::config::vessel::{LoadedVessel, VesselConfig};
use vessel_sim::model::environment::{Environment, EnvironmentSample};
use vessel_sim::model::kinematics::rotation_zyx;
use vessel_sim::model::simulator::{Commands, Simulator, State};
use vessel_sim::model::vessel::{current_in_body, Restoring};
use vessel_sim::model::{Vector3, Vector6};

const RPM: f64 = std::f64::consts::PI / 30.0;

fn data_path(name: &str) -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data")
        .join(name)
}

fn json(name: &str) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(data_path(name)).unwrap()).unwrap()
}

fn catalogue(name: &str) -> LoadedVessel {
    VesselConfig::from_catalogue(name).unwrap().unwrap()
}

fn floats(v: &serde_json::Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

/// PVS's actuator vector as (thruster speeds, fin angles): for the AUVs [fins (rad)...,
/// propeller (rpm)], our propeller speed in rad/s; for the semisub six speeds in rpm, the
/// unit of its vessel file.
fn split_actuators(name: &str, u: &[f64]) -> (Vec<f64>, Vec<f64>) {
    if name == "semisub" {
        return (u.to_vec(), vec![]);
    }
    let (fins, n) = u.split_at(u.len() - 1);
    (vec![n[0] * RPM], fins.to_vec())
}

/// PVS's current: V_c toward beta_c (deg), constant in NED, horizontal.
fn current_ned(v_c: f64, beta_c_deg: f64) -> Vector3 {
    let b = beta_c_deg.to_radians();
    Vector3::new(v_c * b.cos(), v_c * b.sin(), 0.0)
}

fn matrices_equal_pvs(name: &str) {
    let r = json(&format!("{name}_pvs.json"));
    let v = catalogue(name).vessel;
    let mut pairs = vec![
        ("M", v.m, mat6(&r["M"])),
        ("M^-1", v.m_inv, mat6(&r["M_inv"])),
    ];
    if name == "semisub" {
        // PVS keeps M = M_RB + M_A only, and the linear D and G.
        let Restoring::Surface { g } = v.restoring else {
            panic!("the semisub has a G matrix")
        };
        pairs.push(("D", v.damping.linear, mat6(&r["D"])));
        pairs.push(("G", g, mat6(&r["G"])));
    } else {
        pairs.push(("M_RB", v.rigid_body.m_rb, mat6(&r["M_RB"])));
        pairs.push(("M_A", v.m_a, mat6(&r["M_A"])));
    }
    for (what, ours, theirs) in pairs {
        let e = rel_err(&ours, &theirs);
        println!("{name} {what}: {e:e}");
        assert!(e < 1e-9, "{name} {what}: relative error {e:e}");
    }
}

/// nu_dot of the whole model at PVS's states: M^-1 (tau - C nu - D nu - g + ...) with every
/// term, against (nu[k+1] - nu[k]) / h of one PVS dynamics() call with h = 1 s.
fn one_step_equals_pvs(name: &str) -> f64 {
    let r = json(&format!("{name}_pvs.json"));
    let loaded = catalogue(name);
    let v = &loaded.vessel;
    let mut worst: f64 = 0.0;
    for case in r["one_step"].as_array().unwrap() {
        let eta = vec6(&case["eta"]);
        let nu = vec6(&case["nu"]);
        let (speeds, fin_angles) = split_actuators(name, &floats(&case["u_actual"]));
        let rot = rotation_zyx(eta[3], eta[4], eta[5]);
        let current = current_ned(
            case["V_c"].as_f64().unwrap(),
            case["beta_c_deg"].as_f64().unwrap(),
        );
        let omega = Vector3::new(nu[3], nu[4], nu[5]);
        let (nu_c, nu_c_dot) = current_in_body(&rot, &current, &omega);
        let nu_r = nu - nu_c;
        let mut tau = Vector6::zeros();
        assert_eq!(speeds.len(), loaded.thrusters.len());
        for (th, &n) in loaded.thrusters.iter().zip(&speeds) {
            tau += th.load(th.speed_command(n), 0.0, &nu, &nu_r);
        }
        for (fin, &a) in loaded.fins.iter().zip(&fin_angles) {
            tau += fin.generalized_force(fin.angle_command(a, 0.0), &nu_r);
        }
        let ours = v.acceleration(&eta, &rot, &nu, &nu_c, &nu_c_dot, &tau);
        let want = vec6(&case["nu_dot"]);
        let e = (ours - want).abs().max() / want.abs().max();
        println!("{name} one step at nu {nu:?}: {e:e}");
        assert!(
            e < 1e-9,
            "{name} at eta {eta:?} nu {nu:?}: ours {ours:?} vs PVS {want:?} ({e:e})"
        );
        worst = worst.max(e);
    }
    worst
}

/// Run the catalogue craft through a PVS case: same inputs held from rest, RK4 at 0.01 s.
/// (t, eta, nu) every 0.5 s.
type Samples = Vec<(f64, Vector6, Vector6)>;

fn run_case(name: &str, case: &str) -> (Vec<Vec<f64>>, Samples) {
    // A PVS trajectory file: its first line is a comment (the inputs held).
    let table = read_csv(&data_path(&format!("traj_{name}_{case}_pvs.csv")));
    let (header, rows) = (table.header, table.rows);
    assert_eq!(
        &header[..13],
        &["t", "x", "y", "z", "phi", "theta", "psi", "u", "v", "w", "p", "q", "r"]
    );
    // The inputs held, as the file's first line gives them.
    let text = std::fs::read_to_string(data_path(&format!("traj_{name}_{case}_pvs.csv"))).unwrap();
    let comment = text.lines().next().unwrap();
    let i = comment.find("u_control = [").unwrap() + "u_control = [".len();
    let u: Vec<f64> = comment[i..comment[i..].find(']').unwrap() + i]
        .split(',')
        .map(|x| x.trim().parse().unwrap())
        .collect();
    assert_eq!(u.len(), header.len() - 13);
    let (speeds, fins) = split_actuators(name, &u);
    let v_c: f64 = field(comment, "V_c = ");
    let beta_c: f64 = field(comment, "beta_c = ");
    let loaded = catalogue(name);
    let h = 0.01;
    let mut sim = Simulator::new(
        loaded.vessel.clone(),
        loaded.thrusters.clone(),
        Environment::calm(),
        State::at_rest(),
        h,
    )
    .with_fins(loaded.fins.clone());
    let commands = Commands {
        thruster_speed: speeds,
        fin_angle_rad: fins,
        ..Default::default()
    };
    let sample = EnvironmentSample {
        current_ned_mps: current_ned(v_c, beta_c),
        ..Default::default()
    };
    let mut out = vec![(0.0, sim.state().eta, sim.state().nu)];
    let every = 50;
    for k in 1..=12_000 {
        sim.step_with_sample(&commands, sample.clone()).unwrap();
        if k % every == 0 {
            let s = sim.state();
            out.push((s.time_s, s.eta, s.nu));
        }
    }
    (rows, out)
}

fn field(comment: &str, key: &str) -> f64 {
    let i = comment.find(key).unwrap() + key.len();
    let rest = &comment[i..];
    let end = rest.find(' ').unwrap_or(rest.len());
    rest[..end].trim_end_matches(',').parse().unwrap()
}

/// What a trajectory comparison found.
struct Agreement {
    /// Largest relative difference of the steady values (mean over the last 20 s) of u, w
    /// and r (those above 1e-2 of the speed scale) and of roll and pitch (above 1 mrad),
    /// ours vs PVS.
    steady: f64,
    /// Largest distance between the positions at equal times over the 120 s, as a fraction
    /// of the distance PVS's craft travelled.
    path: f64,
}

fn compare(name: &str, case: &str) -> Agreement {
    let (rows, ours) = run_case(name, case);
    assert_eq!(rows.len(), ours.len());
    let mut path: f64 = 0.0;
    let mut travelled: f64 = 0.0;
    for (k, (row, (t, eta, _))) in rows.iter().zip(&ours).enumerate() {
        assert!((row[0] - t).abs() < 1e-9, "times {} vs {t}", row[0]);
        let d = Vector3::new(row[1] - eta[0], row[2] - eta[1], row[3] - eta[2]).norm();
        path = path.max(d);
        if k > 0 {
            let p = &rows[k - 1];
            travelled += Vector3::new(row[1] - p[1], row[2] - p[2], row[3] - p[3]).norm();
        }
    }
    // Steady values: means over the last 20 s (41 samples).
    let tail = rows.len() - 41;
    let mut steady: f64 = 0.0;
    let u_scale = rows.last().unwrap()[7].abs();
    for (col, dof, scale) in [(7usize, 0usize, u_scale), (9, 2, u_scale), (12, 5, 1.0)] {
        let pvs: f64 = rows[tail..].iter().map(|r| r[col]).sum::<f64>() / 41.0;
        let our: f64 = ours[tail..].iter().map(|o| o.2[dof]).sum::<f64>() / 41.0;
        if pvs.abs() > 1e-2 * scale {
            steady = steady.max((our - pvs).abs() / pvs.abs());
        }
        println!("{name} {case}: steady nu[{dof}] ours {our:.6} PVS {pvs:.6}");
    }
    // Steady roll (the propeller torque's) and pitch, where they are more than 1 mrad.
    for (col, dof) in [(4usize, 3usize), (5, 4)] {
        let pvs: f64 = rows[tail..].iter().map(|r| r[col]).sum::<f64>() / 41.0;
        let our: f64 = ours[tail..].iter().map(|o| o.1[dof]).sum::<f64>() / 41.0;
        if pvs.abs() > 1e-3 {
            steady = steady.max((our - pvs).abs() / pvs.abs());
        }
        println!("{name} {case}: steady eta[{dof}] ours {our:.6} PVS {pvs:.6}");
    }
    let end = ours.last().unwrap();
    let pvs_end = rows.last().unwrap().clone();
    println!(
        "{name} {case}: end z ours {:.4} PVS {:.4}, theta ours {:.4} PVS {:.4}; largest position \
         difference {path:.4} m over {travelled:.1} m; steady {steady:e}",
        end.1[2], pvs_end[3], end.1[4], pvs_end[5]
    );
    Agreement {
        steady,
        path: path / travelled,
    }
}

/// The bounds of a case (steady, path), a few times what the deterministic runs reach:
/// - calm water, and the semisub in a current (its linear model takes the current in the
///   horizontal plane like ours): steady values within 1e-4 (reached: <= 2.1e-5, the
///   semisub's surge), positions within 2e-4 of the path (reached: 4.1e-5 REMUS, 4.7e-5
///   torpedo, 7.0e-5 semisub; the rest is PVS's Euler at 5 ms against RK4 at 10 ms and
///   the actuators' first-order lags discretised each its own way);
/// - the AUVs in a current, 1e-3 and 5e-3 (reached: 4.2e-4 and 2.7e-3): PVS turns the
///   current into BODY by the heading alone, so with the propeller torque's roll phi its
///   water has no BODY-z component where ours has about v_c sin(phi): the craft's depth
///   drifts apart by about that times t (0.75 m in 120 s straight ahead; README, Vessels).
///   A difference of models, not of implementation, so its bound is what it makes.
fn bounds(name: &str, case: &str) -> (f64, f64) {
    if case.ends_with("_current") && name != "semisub" {
        (1e-3, 5e-3)
    } else {
        (1e-4, 2e-4)
    }
}

fn check(name: &str, case: &str) -> Agreement {
    let a = compare(name, case);
    let (steady, path) = bounds(name, case);
    println!(
        "{name} {case}: reached steady {:.2e} (bound {steady:e}), path {:.2e} (bound {path:e})",
        a.steady, a.path
    );
    assert!(
        a.steady < steady,
        "{name} {case}: steady values differ by {:e} (bound {steady:e})",
        a.steady
    );
    assert!(
        a.path < path,
        "{name} {case}: positions differ by {:e} of the path (bound {path:e})",
        a.path
    );
    a
}

#[test]
fn remus100_matrices_equal_pvs() {
    matrices_equal_pvs("remus100");
}

#[test]
fn remus100_one_step_equals_pvs() {
    one_step_equals_pvs("remus100");
}

/// PVS gnc.forceLiftDrag itself, against the hull term of the vessel file alone.
#[test]
fn remus100_hull_lift_drag_equals_pvs_force_lift_drag() {
    let r = json("remus100_pvs.json");
    let v = catalogue("remus100").vessel;
    let hull = v.damping.hull_lift_drag.as_ref().unwrap();
    for c in r["force_lift_drag"].as_array().unwrap() {
        let (alpha, u_r) = (c["alpha"].as_f64().unwrap(), c["U_r"].as_f64().unwrap());
        let nu_r = Vector6::new(u_r * alpha.cos(), 0.0, u_r * alpha.sin(), 0.0, 0.0, 0.0);
        let ours = hull.force(&nu_r);
        let want = vec6(&c["tau"]);
        let e = (ours - want).abs().max() / want.abs().max();
        assert!(
            e < 1e-12,
            "alpha {alpha} U_r {u_r}: {ours:?} vs PVS {want:?}"
        );
    }
}

#[test]
fn remus100_straight_turn_dive_follow_pvs() {
    for case in ["straight", "turn", "dive"] {
        check("remus100", case);
    }
}

#[test]
fn remus100_in_a_current_follows_pvs() {
    for case in ["straight_current", "turn_current"] {
        check("remus100", case);
    }
}

#[test]
fn torpedo_matrices_equal_pvs() {
    matrices_equal_pvs("torpedo");
}

#[test]
fn torpedo_one_step_equals_pvs() {
    one_step_equals_pvs("torpedo");
}

#[test]
fn torpedo_straight_turn_dive_follow_pvs() {
    for case in [
        "straight",
        "turn",
        "dive",
        "straight_current",
        "turn_current",
    ] {
        check("torpedo", case);
    }
}

#[test]
fn semisub_matrices_equal_pvs() {
    matrices_equal_pvs("semisub");
}

/// PVS's thrust configuration B (surge, sway and yaw per n|n|, rpm^2) against the vessel
/// file's thrusters: column i is K_i [d_i; r_i x d_i] in those three DOFs.
#[test]
fn semisub_thrusters_equal_pvs_b() {
    let r = json("semisub_pvs.json");
    let loaded = catalogue("semisub");
    assert_eq!(loaded.thrusters.len(), 6);
    for (i, th) in loaded.thrusters.iter().enumerate() {
        let tau = th.load(1.0, 0.0, &Vector6::zeros(), &Vector6::zeros());
        for (row, dof) in [(0usize, 0usize), (1, 1), (2, 5)] {
            let want = r["B"][row][i].as_f64().unwrap();
            assert!(
                (tau[dof] - want).abs() <= 1e-12 * want.abs().max(1.0),
                "thruster {i} DOF {dof}: {} vs {want}",
                tau[dof]
            );
        }
        assert_eq!((tau[2], tau[3], tau[4]), (0.0, 0.0, 0.0));
        let n_max = r["n_max"][i].as_f64().unwrap();
        assert_eq!((th.speed_min, th.speed_max), (-n_max, n_max));
    }
}

#[test]
fn semisub_one_step_equals_pvs() {
    one_step_equals_pvs("semisub");
}

#[test]
fn semisub_ahead_turn_and_current_follow_pvs() {
    for case in ["ahead", "turn", "ahead_current"] {
        check("semisub", case);
    }
}
