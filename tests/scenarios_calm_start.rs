//! Every shipped scenario starts calm: at rest in calm water the hull stays where it starts
//! (its draft and trim are the restoring model's equilibrium), and in its sea the first
//! seconds move it no more than the sea at full strength does later on (the sea builds up,
//! no jolt). The PVS reference run (config/scenarios/otter_pvs_step.yaml) is left as PVS
//! ran it, from eta = 0, and is not checked here.

use std::path::{Path, PathBuf};

use vessel_sim::config::environment::EnvironmentConfig;
use vessel_sim::config::fleet::AnyScenario;
use vessel_sim::config::scenario::{CommandsConfig, NuConfig, Scenario};
use vessel_sim::io::batch::run_table_columns;
use vessel_sim::io::output::TableFormat;
use vessel_sim::model::kinematics::rotation_zyx;

fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Reference runs whose start is PVS's, compared with PVS's own output.
const LEFT_AS_PVS_RAN_THEM: [&str; 1] = ["otter_pvs_step.yaml"];

/// Every scenario file shipped in examples/scenarios and config/scenarios, with each of its
/// vessels' scenarios (a fleet member's carries the fleet's environment).
fn scenarios() -> Vec<(String, Scenario)> {
    let mut out = Vec::new();
    for dir in ["examples/scenarios", "config/scenarios"] {
        let mut files: Vec<PathBuf> = std::fs::read_dir(repo().join(dir))
            .unwrap()
            .map(|e| e.unwrap().path())
            .filter(|p| p.extension().is_some_and(|e| e == "yaml"))
            .collect();
        files.sort();
        for f in files {
            let name = f.file_name().unwrap().to_string_lossy().into_owned();
            if LEFT_AS_PVS_RAN_THEM.contains(&name.as_str()) {
                continue;
            }
            match AnyScenario::from_file(&f).unwrap() {
                AnyScenario::Single(s) => out.push((format!("{dir}/{name}"), s)),
                AnyScenario::Fleet(fl) => {
                    for m in fl.members {
                        out.push((format!("{dir}/{name} [{}]", m.name), m.scenario));
                    }
                }
            }
        }
    }
    assert!(out.len() >= 12, "{} scenarios", out.len());
    out
}

/// t, D, theta, u of a run of `duration_s`.
fn run(s: &Scenario, duration_s: f64) -> Vec<[f64; 4]> {
    let mut bytes = Vec::new();
    run_table_columns(
        s,
        duration_s,
        1,
        TableFormat::Npy,
        Some("D,theta,u"),
        &mut bytes,
    )
    .unwrap();
    let start = 10 + u16::from_le_bytes([bytes[8], bytes[9]]) as usize;
    bytes[start..]
        .chunks_exact(32)
        .map(|r| {
            let v = |i: usize| f64::from_le_bytes(r[8 * i..8 * i + 8].try_into().unwrap());
            [v(0), v(1), v(2), v(3)]
        })
        .collect()
}

fn calm(s: &Scenario) -> Scenario {
    let mut c = s.clone();
    c.environment = EnvironmentConfig::default();
    c
}

#[test]
fn at_rest_in_calm_water_every_hull_stays_where_it_starts() {
    println!("at rest, calm water, 5 s: max |heave - heave0| m, |pitch - pitch0| deg, |surge| m/s");
    for (name, s) in scenarios() {
        let mut idle = calm(&s);
        idle.commands = CommandsConfig::default();
        idle.timeline.clear();
        idle.initial.nu = NuConfig::default();
        idle.initial.thruster_speed.clear();
        let rows = run(&idle, 5.0);
        let (d0, th0) = (rows[0][1], rows[0][2]);
        // What the restoring model leaves unbalanced at the start in surge: PVS's Otter
        // carries its payload's weight outside G eta, and trimmed, its surge component
        // W_p sin(theta) has nothing to balance it (it creeps ahead). Its surge is then
        // bounded by that force alone over 5 s against the surge mass.
        let eta = idle.initial_state().eta;
        let v = &idle.vessel.vessel;
        let x_left = v.restoring_lhs(&eta, &rotation_zyx(eta[3], eta[4], eta[5]))[0].abs();
        let surge_bound = 1e-6 + x_left * 5.0 / v.m[(0, 0)];
        let (z_bound, th_bound) = if x_left > 0.0 {
            (1e-3, 0.1)
        } else {
            (1e-6, 1e-4)
        };
        let max = |f: &dyn Fn(&[f64; 4]) -> f64| rows.iter().map(f).fold(0.0, f64::max);
        let dz = max(&|r| (r[1] - d0).abs());
        let dth = max(&|r| (r[2] - th0).abs()).to_degrees();
        let du = max(&|r| r[3].abs());
        println!(
            "{name:55} start D {d0:+.4} m, pitch {:+.3} deg: {dz:.2e} m {dth:.2e} deg {du:.2e} m/s (unbalanced surge force {x_left:.2} N)",
            th0.to_degrees()
        );
        // Rounding only: the equilibrium is solved to 1e-12 of the restoring stiffness
        // (with an unbalanced surge force, what the creep it drives does to heave and pitch).
        assert!(
            dz < z_bound && dth < th_bound && du < surge_bound,
            "{name}: the hull moves from its start in calm water: {dz:e} m, {dth:e} deg, {du:e} m/s"
        );
    }
}

#[test]
fn the_sea_builds_up_the_first_seconds_move_no_more_than_the_full_sea() {
    // What the sea alone does: the run in its sea less the same run in calm water (same
    // start, commands and timeline). Once the sea is at full strength (after any ramp,
    // 20..120 s) that difference is the sea's own effect on the hull; a start that is calm
    // stays within it over the first 5 s. A jolt (the full sea's loads on a hull at rest at
    // t = 0) exceeds it: the hull overshoots what the steady sea ever makes it do.
    // Below these no start is a jolt: 1 cm, 0.1 deg, 0.05 m/s, about the resolution of a
    // GNSS height, an AHRS pitch and a speed log. A current alone changes no wave motion
    // later on, but its build-up trims an AUV by a few hundredths of a degree.
    const FLOOR: [f64; 3] = [0.01, 0.1, 0.05];
    println!("first 5 s vs 20..120 s, the sea's share (run - calm run): max |heave| m, |pitch| deg, |surge| m/s");
    for (name, s) in scenarios() {
        let sea = run(&s, 120.0);
        let still = run(&calm(&s), 120.0);
        let share = |from: f64, to: f64, k: usize| {
            sea.iter()
                .zip(&still)
                .filter(|(a, _)| a[0] >= from - 1e-9 && a[0] <= to + 1e-9)
                .map(|(a, b)| (a[k] - b[k]).abs())
                .fold(0.0, f64::max)
        };
        let first = [
            share(0.0, 5.0, 1),
            share(0.0, 5.0, 2).to_degrees(),
            share(0.0, 5.0, 3),
        ];
        let full = [
            share(20.0, 120.0, 1),
            share(20.0, 120.0, 2).to_degrees(),
            share(20.0, 120.0, 3),
        ];
        println!(
            "{name:55} first 5 s: {:.4} m {:.3} deg {:.4} m/s; full sea: {:.4} m {:.3} deg {:.4} m/s",
            first[0], first[1], first[2], full[0], full[1], full[2]
        );
        for (k, what) in ["heave", "pitch", "surge"].iter().enumerate() {
            assert!(
                first[k] <= full[k].max(FLOOR[k]),
                "{name}: {what} in the first 5 s ({:.4}) beyond what the full sea gives ({:.4}): a jolt at the start",
                first[k],
                full[k]
            );
        }
    }
}

#[test]
fn at_equilibrium_is_the_restoring_models_balance() {
    // PVS's Otter: the payload's weight on top of G eta (config/vessels/otter.yaml). In
    // equilibrium G eta balances it: G [0 0 z phi theta 0] = W_p k(phi, theta) in Z, K, M,
    // solved here by hand for the small angles of a linear G (k ~ [-theta, phi, 1]).
    let text = "vessel: otter\ninitial: {at_equilibrium: true}\n";
    let s = Scenario::from_yaml_str(text, "t.yaml", Path::new(&repo().join("config/scenarios")))
        .unwrap();
    let eta = s.initial_state().eta;
    let (w, rg): (f64, [f64; 3]) = (25.0 * 9.81, [0.05, 0.0, -0.35]);
    // With k = [-theta, phi, 1]: M = W (r_z (-theta) - r_x) ... to first order in theta,
    // G33 z + G35 theta = W, G53 z + G55 theta = -W r_x (the moment of W at x = r_x).
    let rho_g: f64 = 1025.0 * 9.81;
    let (awp, v, gml, lcf) = (0.75, 0.07804878048780488, 3.111255081300813, -0.2);
    let g33 = rho_g * awp;
    let g35 = -rho_g * awp * lcf;
    let g55 = rho_g * v * gml + rho_g * awp * lcf * lcf;
    // Moment of the weight about y with k = [-theta, 0, 1]: (r x k)_y = r_z (-theta) - r_x.
    // Balance: G53 z + G55 theta = W (r_z (-theta) - r_x) -> (G55 + W r_z) theta = -W r_x - G53 z.
    let det = g33 * (g55 + w * rg[2]) - g35 * g35;
    let z = (w * (g55 + w * rg[2]) - g35 * (-w * rg[0])) / det;
    let theta = (g33 * (-w * rg[0]) - g35 * w) / det;
    println!(
        "otter at equilibrium: z {:.5} m (by hand {z:.5}), theta {:.4} deg (by hand {:.4})",
        eta[2],
        eta[4].to_degrees(),
        theta.to_degrees()
    );
    assert!(
        (eta[2] - z).abs() < 2e-4 && (eta[4] - theta).abs() < 2e-4,
        "{eta:?}"
    );
    assert_eq!((eta[0], eta[1], eta[3], eta[5]), (0.0, 0.0, 0.0, 0.0));
}
