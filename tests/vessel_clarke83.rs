//! A ship from its main dimensions (Clarke, Gedling and Hine 1983) against Fossen's PVS
//! `clarke83` and `shipClarke83` for two ships (tests/data/clarke83_pvs.json, made by running
//! PVS unmodified): the model's M and N(U), the vessel file `vessel-sim vessel clarke83`
//! writes (loaded as any vessel file) in surge, sway and yaw, and its rudder; that file's
//! propeller, sized by the generator for U, driving the simulated craft to U (its own
//! sizing, run: a self-consistency check).

mod dynamics_support;

use std::path::Path;

use dynamics_support::mat3;
use vessel_sim::config::scenario::Scenario;
use vessel_sim::config::sensors::SensorConfig;
use vessel_sim::config::vessel::VesselConfig;
use vessel_sim::model::environment::Environment;
use vessel_sim::model::simulator::{Commands, Simulator, State};
use vessel_sim::model::vessel::clarke83::{clarke83, yaw_radius_of_gyration_m, MainDimensions};
use vessel_sim::model::{Matrix3, Vector6};

fn ships() -> Vec<serde_json::Value> {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/clarke83_pvs.json");
    let v: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(p).unwrap()).unwrap();
    v["ships"].as_array().unwrap().clone()
}

fn dims(s: &serde_json::Value) -> (MainDimensions, f64) {
    let f = |k: &str| s[k].as_f64().unwrap();
    (
        MainDimensions {
            length_m: f("L"),
            beam_m: f("B"),
            draft_m: f("T"),
            block_coefficient: f("Cb"),
        },
        f("U"),
    )
}

/// max |a - b| / max |b|.
fn rel(a: &Matrix3, b: &Matrix3) -> f64 {
    (a - b).abs().max() / b.abs().max()
}

#[test]
fn clarke83_matrices_equal_pvs() {
    for s in ships() {
        let (d, u) = dims(&s);
        let r66 = yaw_radius_of_gyration_m(d.length_m);
        assert_eq!(r66, s["R66"].as_f64().unwrap());
        let c = clarke83(&d, u, 1025.0, r66, 0.0, d.length_m);
        let (em, en) = (
            rel(&(c.m_rb + c.m_a), &mat3(&s["M"])),
            rel(&c.n, &mat3(&s["N"])),
        );
        println!("L = {} m: M {em:e}, N {en:e}", d.length_m);
        assert!(
            em < 1e-9 && en < 1e-9,
            "L = {}: M {em:e}, N {en:e}",
            d.length_m
        );
    }
}

/// The file the CLI writes, read back by the binary's own loader: surge, sway and yaw of
/// M (symmetrised, as the file must be) and D equal PVS's M and N(U); the rudder's sway force
/// and yaw moment per radian equal PVS's (which uses rho = 1026 and sin 2 delta).
#[test]
fn clarke83_vessel_file_equals_pvs_in_surge_sway_yaw() {
    let dir = std::env::temp_dir().join(format!("vessel_clarke83_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for (k, s) in ships().iter().enumerate() {
        let (d, u) = dims(s);
        let out = dir.join(format!("ship{k}.yaml"));
        let status = std::process::Command::new(env!("CARGO_BIN_EXE_vessel-sim"))
            .args(["vessel", "clarke83", "--length-m", &d.length_m.to_string()])
            .args([
                "--beam-m",
                &d.beam_m.to_string(),
                "--draft-m",
                &d.draft_m.to_string(),
            ])
            .args(["--block-coefficient", &d.block_coefficient.to_string()])
            .args(["--speed-mps", &u.to_string(), "--name", "ship"])
            .arg("--out")
            .arg(&out)
            .status()
            .unwrap();
        assert!(status.success());
        let loaded = VesselConfig::from_file(&out).unwrap();
        let text = std::fs::read_to_string(&out).unwrap();
        assert!(text.contains("ESTIMATE") && text.contains("Clarke, Gedling"));
        let v = &loaded.vessel;
        let dofs = [0usize, 1, 5];
        let pick = |m: &vessel_sim::model::Matrix6| Matrix3::from_fn(|i, j| m[(dofs[i], dofs[j])]);
        let pvs_m = mat3(&s["M"]);
        let pvs_m_sym = 0.5 * (pvs_m + pvs_m.transpose());
        let (em, en) = (
            rel(&pick(&v.m), &pvs_m_sym),
            rel(&pick(&v.damping.linear), &mat3(&s["N"])),
        );
        println!("file L = {} m: M {em:e}, D {en:e}", d.length_m);
        assert!(
            em < 1e-9 && en < 1e-9,
            "L = {}: M {em:e}, D {en:e}",
            d.length_m
        );
        // The linear model: no Coriolis terms (N(U) holds them linearised).
        let nu = Vector6::new(u, 0.3, 0.0, 0.0, 0.0, 0.01);
        assert_eq!(v.rigid_body.coriolis_force(&nu), Vector6::zeros());
        assert_eq!(v.c_a_force(&nu), Vector6::zeros());

        let delta = s["rudder_delta_rad"].as_f64().unwrap();
        let rudder = &loaded.fins[0];
        let tau = rudder.generalized_force(delta, &Vector6::new(u, 0.0, 0.0, 0.0, 0.0, 0.0));
        let pvs = &s["tau_rudder_XYN"];
        let scale = 1026.0 / 1025.0 * (2.0 * delta).sin() / (2.0 * delta);
        for (i, dof) in [(1usize, 1usize), (2, 5)] {
            let want = pvs[i].as_f64().unwrap();
            let ours = tau[dof] * scale;
            assert!(
                (ours - want).abs() < 1e-9 * want.abs(),
                "DOF {dof}: {ours} vs PVS {want}"
            );
        }
        // PVS's rudder adds surge thrust (a sign slip); ours is a drag.
        assert!(pvs[0].as_f64().unwrap() > 0.0 && tau[0] < 0.0);
        // The propeller, sized for U, holds about U straight ahead (its thrust balances N_11 U).
        let th = &loaded.thrusters[0];
        let n_design = 0.85 * th.speed_max;
        let thrust = th.thrust_n(n_design);
        let drag = v.damping.linear[(0, 0)] * u;
        assert!((thrust - drag).abs() < 1e-9 * drag, "{thrust} vs {drag}");
        // That restates the generator's sizing; the craft must also get there: the file in
        // the simulator from rest, the propeller at its design speed, the rudder amidships,
        // for 25 surge time constants M_11 / N_11 (what is left of the approach: e^-25 = 1.4e-11;
        // reached 1.5e-11).
        let tau_surge = v.m[(0, 0)] / v.damping.linear[(0, 0)];
        let h = 0.1;
        let mut sim = Simulator::new(
            v.clone(),
            loaded.thrusters.clone(),
            Environment::calm(),
            State::at_rest(),
            h,
        )
        .with_fins(loaded.fins.clone());
        let straight = Commands {
            thruster_speed: vec![n_design],
            thruster_angle_rad: vec![0.0],
            fin_angle_rad: vec![0.0],
            ..Default::default()
        };
        let steps = (25.0 * tau_surge / h).ceil() as usize;
        for _ in 0..steps {
            sim.step(&straight).unwrap();
        }
        let st = sim.state();
        let e = (st.nu[0] - u).abs() / u;
        println!(
            "L = {} m: straight run of {:.0} s (surge time constant {tau_surge:.1} s): \
             u {:.9} m/s for U = {u}, relative {e:.2e}; v {:.1e}, r {:.1e}",
            d.length_m,
            steps as f64 * h,
            st.nu[0],
            st.nu[1],
            st.nu[5]
        );
        assert!(e < 1e-10, "L = {}: u {} vs U = {u}", d.length_m, st.nu[0]);
        assert!(
            st.nu[1].abs() < 1e-9 && st.nu[5].abs() < 1e-9,
            "{:?}",
            st.nu
        );

        // Its sensor suite: a scenario on the file builds it (rates, noise, the dual-antenna
        // baseline all validated), every sensor inside the hull's plan and above the water,
        // the baseline the vector from the forward antenna to the aft one.
        let text = format!("simulation: {{rate_hz: 10}}\nvessel: {}\n", out.display());
        let scenario = Scenario::from_yaml_str(&text, "ship.yaml", &dir).unwrap();
        let mut sim = scenario.build_simulator().unwrap();
        let mut suite = scenario.build_sensor_suite();
        let names: Vec<&str> = suite.sensors().iter().map(|x| x.name()).collect();
        assert_eq!(names, ["gnss_fwd", "gnss_aft", "imu", "anemometer"]);
        let cfg: Vec<SensorConfig> = loaded
            .config
            .sensors
            .iter()
            .map(|y| serde_yaml::from_value(y.clone()).unwrap())
            .collect();
        for c in &cfg {
            let [x, y, z] = c.position_m;
            assert!(
                x.abs() <= 0.5 * d.length_m && y.abs() <= 0.5 * d.beam_m && z < 0.0,
                "{} at {:?}",
                c.name,
                c.position_m
            );
        }
        let fwd = cfg.iter().find(|c| c.name == "gnss_fwd").unwrap();
        let aft = cfg.iter().find(|c| c.name == "gnss_aft").unwrap();
        let baseline = fwd.dual_antenna.as_ref().unwrap().baseline_m;
        for (i, b) in baseline.iter().enumerate() {
            assert_eq!(*b, aft.position_m[i] - fwd.position_m[i]);
        }
        let c = scenario.initial_commands();
        for _ in 0..20 {
            sim.step(&c).unwrap();
            suite.sample_state(sim.state(), &sim.last_output().environment);
        }
        assert!(suite.sensors().iter().all(|x| x.latest().is_some()));
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn clarke83_cli_refuses_bad_dimensions() {
    let run = |args: &[&str]| {
        std::process::Command::new(env!("CARGO_BIN_EXE_vessel-sim"))
            .args(["vessel", "clarke83"])
            .args(args)
            .output()
            .unwrap()
    };
    let o = run(&["--length-m", "50", "--beam-m", "7", "--draft-m", "5"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("missing --block-coefficient"));
    let o = run(&[
        "--length-m",
        "50",
        "--beam-m",
        "7",
        "--draft-m",
        "5",
        "--block-coefficient",
        "1.3",
    ]);
    assert!(String::from_utf8_lossy(&o.stderr)
        .contains("--block-coefficient: expected 0.3 to 0.95, got 1.3"));
    let o = run(&[
        "--length-m",
        "50",
        "--beam-m",
        "40",
        "--draft-m",
        "5",
        "--block-coefficient",
        "0.7",
    ]);
    assert!(String::from_utf8_lossy(&o.stderr).contains("expected a ship's proportions"));
}
