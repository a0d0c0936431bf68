//! The WAM-V from VRX's published parameters (config/vessels/wamv.yaml): its restoring is VRX's
//! buoyancy law linearised at VRX's equilibrium (independent: the law is evaluated here), its
//! top speed at full thrust is VRX's design speed and a thrust couple turns it at the rate
//! VRX's yaw damping allows (self-consistency: VRX sized the thrust limit from that speed,
//! so these check the simulated force balance with the file's damping).

use vessel_sim::config::vessel::VesselConfig;
use vessel_sim::model::environment::Environment;
use vessel_sim::model::simulator::{Commands, Simulator, State};
use vessel_sim::model::vessel::Restoring;

const R: f64 = 0.213; // VRX hull_radius, m
const L: f64 = 4.9; // VRX hull_length, m
const RHO: f64 = 997.7735; // VRX Surface fluid density
const G: f64 = 9.81;
/// VRX buoyancy points (x, |y|), two per hull.
const POINTS: [(f64, f64); 4] = [(0.6, 1.03), (-1.4, 1.03), (0.6, -1.03), (-1.4, -1.03)];

/// The area of a circle of radius `r` under a chord at depth `h` from its bottom.
fn segment(r: f64, h: f64) -> f64 {
    r * r * ((r - h) / r).acos() - (r - h) * (2.0 * r * h - h * h).sqrt()
}

/// VRX's heave force, roll and pitch moments on the craft (NED: up is -z) at heave z (down),
/// roll phi and pitch theta (small) about the points' equilibrium depth h0: each point sinks
/// to h0 + z - x theta + y phi and carries up = rho g (L/2) A_seg(h), a force F_z = -up with
/// moments K = y F_z and M = -x F_z.
fn vrx_load(h0: f64, z: f64, phi: f64, theta: f64) -> (f64, f64, f64) {
    let (mut f, mut k, mut m) = (0.0, 0.0, 0.0);
    for (x, y) in POINTS {
        let h = (h0 + z - x * theta + y * phi).clamp(0.0, R);
        let up = RHO * G * 0.5 * L * segment(R, h);
        f -= up;
        k -= y * up;
        m += x * up;
    }
    (f, k, m)
}

#[test]
fn wamv_restoring_is_vrx_buoyancy_linearised() {
    let v = VesselConfig::from_catalogue("wamv")
        .unwrap()
        .unwrap()
        .vessel;
    let Restoring::Surface { g } = v.restoring else {
        panic!("a surface craft")
    };
    // VRX's equilibrium: the four points carry the weight.
    let w = 180.0 * G;
    let (mut lo, mut hi) = (0.0, R);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if -vrx_load(mid, 0.0, 0.0, 0.0).0 < w {
            lo = mid
        } else {
            hi = mid
        }
    }
    let h0 = 0.5 * (lo + hi);
    assert!((h0 - 0.0796).abs() < 1e-4, "draft {h0}");
    // Central differences of VRX's load against G (g(eta) = G eta is minus the load).
    let e = 1e-6;
    let d = |f: &dyn Fn(f64) -> (f64, f64, f64)| {
        let (a, b) = (f(e), f(-e));
        (
            (a.0 - b.0) / (2.0 * e),
            (a.1 - b.1) / (2.0 * e),
            (a.2 - b.2) / (2.0 * e),
        )
    };
    let dz = d(&|s| vrx_load(h0, s, 0.0, 0.0));
    let dphi = d(&|s| vrx_load(h0, 0.0, s, 0.0));
    let dtheta = d(&|s| vrx_load(h0, 0.0, 0.0, s));
    let base = vrx_load(h0, 0.0, 0.0, 0.0);
    for (name, ours, theirs) in [
        ("G33", g[(2, 2)], -dz.0),
        ("G44", g[(3, 3)], -dphi.1),
        ("G55", g[(4, 4)], -(dtheta.2)),
        ("G35", g[(2, 4)], -dtheta.0),
        ("G53", g[(4, 2)], -(dz.2)),
    ] {
        println!("{name}: ours {ours}, VRX {theirs}");
        assert!(
            (ours - theirs).abs() < 1e-5 * ours.abs(),
            "{name}: {ours} vs VRX {theirs}"
        );
    }
    // VRX's points sit aft of the CG: in level trim its buoyancy has a pitch moment (bow down).
    assert!(base.2 < 0.0);
}

#[test]
fn wamv_full_thrust_reaches_vrx_design_speed_and_a_couple_turns_it() {
    let loaded = VesselConfig::from_catalogue("wamv").unwrap().unwrap();
    let max = loaded.thrusters[0].speed_max;
    let run = |left: f64, right: f64| {
        let mut sim = Simulator::new(
            loaded.vessel.clone(),
            loaded.thrusters.clone(),
            Environment::calm(),
            State::at_rest(),
            0.01,
        );
        let c = Commands {
            thruster_speed: vec![left, right],
            thruster_angle_rad: vec![0.0, 0.0],
            ..Default::default()
        };
        for _ in 0..6000 {
            sim.step(&c).unwrap();
        }
        sim.state().nu
    };
    // VRX: max_thrust_cmd = (X_u + X_uu v_max) v_max / 2 with v_max = 7.71667 m/s, and
    // the file's thrust limit is that number: a self-consistency check, not an independent
    // top speed. What it does catch is the simulated surge balance: 2 T_max against the
    // file's X_u u + X_uu u |u| (without the quadratic term the craft would make 91.8 m/s,
    // with X_uu doubled 5.5 m/s). 60 s is hundreds of surge time constants at v_max; the
    // limit is written with 15 digits, so u meets 7.71667 to round-off (8e-14 reached).
    let nu = run(max, max);
    let e = (nu[0] - 7.71667).abs() / 7.71667;
    println!(
        "full thrust: u = {:.12} m/s, relative to 7.71667 {e:.1e}",
        nu[0]
    );
    assert!(e < 1e-12, "u = {}", nu[0]);
    assert!(nu[5].abs() < 1e-12 && nu[1].abs() < 1e-12);
    // Left ahead, right astern, 100 N each at y = -+1.027135 m: N = 2 y T, r = N / N_r
    // (N_r = 400 N m s, VRX's; the couple's yaw rate from the file's own numbers too;
    // 1.2e-14 reached).
    let nu = run(100.0, -100.0);
    let r = 2.0 * 1.027135 * 100.0 / 400.0;
    let e = (nu[5] - r).abs() / r;
    println!(
        "thrust couple: r = {:.12} rad/s vs {r}, relative {e:.1e}",
        nu[5]
    );
    assert!(e < 1e-13, "r = {} vs {r}", nu[5]);
    assert!(nu[0].abs() < 1e-9, "{nu:?}");
}
