//! `vessel-sim batch`: arguments, the CSV header and rows, timeline events.

use std::path::PathBuf;

mod dynamics_support;
use dynamics_support::read_csv;
use vessel_sim::config::scenario::Scenario;
use vessel_sim::io::batch::{self, BatchArgs};

fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn args(s: &str) -> Vec<String> {
    s.split_whitespace().map(String::from).collect()
}

#[test]
fn parses_arguments_and_refuses_bad_ones() {
    let a = BatchArgs::parse(&args("batch s.yaml --duration 120 --out run.csv --every 5")).unwrap();
    assert_eq!(a.scenario, "s.yaml");
    assert_eq!(a.duration_s, Some(120.0));
    assert_eq!(a.out.as_deref(), Some("run.csv"));
    assert_eq!(a.every, 5);
    assert!(BatchArgs::parse(&args("s.yaml --duration -1")).is_err());
    assert!(BatchArgs::parse(&args("s.yaml --every 0")).is_err());
    assert!(BatchArgs::parse(&args("s.yaml --bogus")).is_err());
    assert!(BatchArgs::parse(&args("--duration 3")).is_err());
}

#[test]
fn writes_the_documented_columns_and_follows_the_timeline() {
    let dir = std::env::temp_dir().join(format!("vessel_sim_batch_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.join("run.csv");
    let scenario = repo().join("config/scenarios/otter_turn_calm.yaml");
    batch::main(&args(&format!(
        "batch {} --duration 30 --out {} --every 10",
        scenario.display(),
        out.display()
    )))
    .unwrap();
    let table = read_csv(&out);
    let header: Vec<&str> = table.header.iter().map(String::as_str).collect();
    let mut expected: Vec<String> = "t,N,E,D,phi,theta,psi,u,v,w,p,q,r"
        .split(',')
        .map(String::from)
        .collect();
    for t in ["port", "starboard"] {
        for s in ["speed", "angle", "thrust"] {
            expected.push(format!("{t}_{s}"));
        }
    }
    for l in ["wind", "waves", "drift", "current", "thrust", "environment"] {
        for d in ["X", "Y", "Z", "K", "M", "N"] {
            expected.push(format!("{l}_{d}"));
        }
    }
    for c in [
        "current_vel_N",
        "current_vel_E",
        "current_vel_D",
        "wind_vel_N",
        "wind_vel_E",
        "wind_vel_D",
        "wave_elevation",
    ] {
        expected.push(c.to_string());
    }
    // Then the Otter's sensors (imu, gnss, compass), each from `<name>_stamp`.
    assert_eq!(header[..expected.len()], expected[..]);
    let sensors = &header[expected.len()..];
    assert_eq!(sensors[0], "imu_stamp");
    assert!(sensors.contains(&"gnss_lat") && sensors.contains(&"compass_mz"));
    // Every column name is unique (a load's yaw moment `wind_N` is not the wind's north velocity).
    let mut unique = header.clone();
    unique.sort();
    unique.dedup();
    assert_eq!(unique.len(), header.len());
    let rows = &table.rows;
    // 100 Hz for 30 s, every 10th step, plus the t = 0 row.
    assert_eq!(rows.len(), 301);
    assert!(rows.iter().all(|r| r.len() == header.len()));
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let at = |t: f64| rows.iter().find(|r| (r[0] - t).abs() < 1e-6).unwrap();
    // Before 20 s: straight ahead; the timeline slows the port propeller at 20 s: the
    // Otter turns to port (negative yaw rate), thrust yaw moment negative.
    assert!(at(19.0)[col("r")].abs() < 1e-9);
    assert!(at(29.0)[col("r")] < -0.01);
    assert!(at(29.0)[col("psi")] < -0.05);
    assert!(at(29.0)[col("thrust_N")] < 0.0);
    assert!((at(29.0)[col("port_speed")] - 60.0).abs() < 1e-6);
    // The thrust load equals the two propellers' thrust in surge.
    let r = at(10.0);
    let fx = r[col("port_thrust")] + r[col("starboard_thrust")];
    assert!((r[col("thrust_X")] - fx).abs() < 1e-6 * fx);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn embedded_default_scenario_runs_from_anywhere() {
    let s = Scenario::embedded_default().unwrap();
    assert_eq!(s.vessel_name(), "otter_consistent");
    assert_eq!(s.thruster_names(), vec!["port", "starboard"]);
    let mut buf = Vec::new();
    let steps = batch::run(&s, 1.0, 1, &mut buf).unwrap();
    assert_eq!(steps, 100);
    assert_eq!(String::from_utf8(buf).unwrap().lines().count(), 102);
}
