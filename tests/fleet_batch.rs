//! `vessel-sim batch` on a fleet scenario (io::fleet_batch): one table per vessel, in the
//! single-vessel table's columns, and the encounters table.
//! - Each vessel's table equals a single-vessel batch run of that vessel in the same sea
//!   (same seed), value for value, in every column up to the sensors (whose noise streams
//!   a fleet derives per vessel name; checked to differ between two identical Otters).
//! - The encounters table has one row per pair and written step, and its distance and
//!   closest point of approach are those recomputed here from the two vessels' tables
//!   (position, zyx Euler angles, BODY velocity).
//! - `--out` is required and the file names follow `run.csv` -> `run.<name>.csv`.

use std::path::{Path, PathBuf};

use vessel_sim::config::fleet::FleetScenario;
use vessel_sim::config::scenario::Scenario;
use vessel_sim::io::batch::{self, BatchArgs};
use vessel_sim::io::fleet_batch::{self as fleet_batch, FleetPaths};
use vessel_sim::io::output::Format;

const SEA: &str = "\
simulation: {seed: 4}
environment:
  ramp_s: 5.0
  wind: {speed_mps: 8.0, direction_from_deg: 200.0, gusts: {spectrum: harris}}
  waves: {spectrum: jonswap, hs_m: 1.0, tp_s: 6.0, direction_from_deg: 150.0, n_frequencies: 60, spreading: {s: 2.0, n_directions: 3}}
  current: {speed_mps: 0.4, direction_to_deg: 30.0, gauss_markov: {speed: {mu_per_s: 0.01, sigma_mps_per_sqrt_s: 0.01, max_mps: 1.0}}}
";

/// (name, vessel, north, east, yaw, commands)
const CRAFT: [(&str, &str, f64, f64, f64, &str); 3] = [
    (
        "one",
        "otter_consistent",
        0.0,
        0.0,
        90.0,
        "{thruster_speed: {port: 80, starboard: 80}}",
    ),
    (
        "two",
        "otter_consistent",
        -40.0,
        25.0,
        0.0,
        "{thruster_speed: {port: 85, starboard: 70}}",
    ),
    (
        "three",
        "supply",
        60.0,
        -30.0,
        200.0,
        "{tau: {x_n: 20000, n_nm: 10000}}",
    ),
];

fn fleet_text() -> String {
    let mut t = format!("{SEA}vessels:\n");
    for (name, vessel, n, e, yaw, commands) in CRAFT {
        t += &format!(
            "  - {{name: {name}, vessel: {vessel}, initial: {{eta: {{north_m: {n}, east_m: {e}, yaw_deg: {yaw}}}}}, commands: {commands}}}\n"
        );
    }
    t += "timeline:\n  - {at_s: 4, vessel: two, thruster_speed: {port: 40}}\n  - {at_s: 6, current: {speed_mps: 0.1, direction_to_deg: 300}}\n";
    t
}

fn single_text(i: usize) -> String {
    let (name, vessel, n, e, yaw, commands) = CRAFT[i];
    let mut t = format!(
        "{SEA}vessel: {vessel}\ninitial: {{eta: {{north_m: {n}, east_m: {e}, yaw_deg: {yaw}}}}}\ncommands: {commands}\ntimeline:\n"
    );
    if name == "two" {
        t += "  - {at_s: 4, thruster_speed: {port: 40}}\n";
    }
    t += "  - {at_s: 6, current: {speed_mps: 0.1, direction_to_deg: 300}}\n";
    t
}

fn table(path: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let head: Vec<String> = lines
        .next()
        .unwrap()
        .split(',')
        .map(str::to_string)
        .collect();
    let rows = lines
        .map(|l| l.split(',').map(str::to_string).collect())
        .collect();
    (head, rows)
}

fn num(s: &str) -> f64 {
    s.parse().unwrap()
}

fn out_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("fleet_batch_{name}_{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// R(phi, theta, psi) v, zyx.
fn to_ned(phi: f64, theta: f64, psi: f64, v: [f64; 3]) -> [f64; 3] {
    let (sf, cf) = phi.sin_cos();
    let (st, ct) = theta.sin_cos();
    let (sp, cp) = psi.sin_cos();
    let r = [
        [cp * ct, -sp * cf + cp * st * sf, sp * sf + cp * cf * st],
        [sp * ct, cp * cf + sf * st * sp, -cp * sf + st * sp * cf],
        [-st, ct * sf, ct * cf],
    ];
    let mut out = [0.0; 3];
    for i in 0..3 {
        out[i] = r[i][0] * v[0] + r[i][1] * v[1] + r[i][2] * v[2];
    }
    out
}

#[test]
fn each_vessel_table_is_its_single_run_and_the_encounters_follow_from_them() {
    let base = Path::new(env!("CARGO_MANIFEST_DIR"));
    let fleet = FleetScenario::from_yaml_str(&fleet_text(), "fleet.yaml", base).unwrap();
    let dir = out_dir("tables");
    let out = dir.join("run.csv");
    let paths = FleetPaths::new(out.to_str().unwrap(), Format::Csv, &fleet);
    assert_eq!(
        paths.vessels,
        ["one", "two", "three"].map(|n| dir.join(format!("run.{n}.csv")))
    );
    assert_eq!(paths.encounters, dir.join("run.encounters.csv"));
    let (duration, every) = (10.0, 7);
    let steps = fleet_batch::run(&fleet, duration, every, Format::Csv, &paths).unwrap();
    assert_eq!(steps, 1000);

    let mut tables = Vec::new();
    for (i, path) in paths.vessels.iter().enumerate() {
        let (head, rows) = table(path);
        let single = Scenario::from_yaml_str(&single_text(i), "single.yaml", base).unwrap();
        let mut csv = Vec::new();
        batch::run(&single, duration, every, &mut csv).unwrap();
        let text = String::from_utf8(csv).unwrap();
        let mut lines = text.lines();
        let single_head: Vec<&str> = lines.next().unwrap().split(',').collect();
        assert_eq!(
            head, single_head,
            "{}: the single run's columns",
            CRAFT[i].0
        );
        let shared = head.iter().position(|c| c == "wave_elevation").unwrap() + 1;
        let single_rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
        assert_eq!(rows.len(), single_rows.len());
        assert_eq!(rows.len(), 1 + 1000 / 7 + 1);
        for (k, (a, b)) in rows.iter().zip(&single_rows).enumerate() {
            assert_eq!(&a[..shared], &b[..shared], "{} row {k}", CRAFT[i].0);
        }
        tables.push((head, rows));
    }
    // Two identical Otters' IMUs carry noise of their own.
    let imu = tables[0].0.iter().position(|c| c == "imu_fx").unwrap();
    let last = tables[0].1.len() - 1;
    assert_ne!(tables[0].1[last][imu], tables[1].1[last][imu]);

    // The encounters against the vessels' own rows.
    let (head, rows) = table(&paths.encounters);
    assert_eq!(
        head,
        "t,a,b,distance,clearance,t_cpa,d_cpa,cpa_clearance,overlapping,overlaps"
            .split(',')
            .collect::<Vec<_>>()
    );
    assert_eq!(rows.len(), 3 * tables[0].1.len());
    let col = |h: &[String], name: &str| h.iter().position(|c| c == name).unwrap();
    let names = ["one", "two", "three"];
    let mut closing = 0;
    for (r, e) in rows.iter().enumerate() {
        let k = r / 3;
        let (a, b) = (
            names.iter().position(|n| *n == e[1]).unwrap(),
            names.iter().position(|n| *n == e[2]).unwrap(),
        );
        assert!(a < b);
        let state = |i: usize| {
            let (h, rows) = &tables[i];
            let v = |c: &str| num(&rows[k][col(h, c)]);
            assert_eq!(num(&e[0]), v("t"));
            let p = [v("N"), v("E"), v("D")];
            let vel = to_ned(v("phi"), v("theta"), v("psi"), [v("u"), v("v"), v("w")]);
            (p, vel)
        };
        let ((pa, va), (pb, vb)) = (state(a), state(b));
        let p: Vec<f64> = (0..3).map(|i| pb[i] - pa[i]).collect();
        let v: Vec<f64> = (0..3).map(|i| vb[i] - va[i]).collect();
        let dist = p.iter().map(|x| x * x).sum::<f64>().sqrt();
        let vv: f64 = v.iter().map(|x| x * x).sum();
        let t = (-(0..3).map(|i| p[i] * v[i]).sum::<f64>() / vv).max(0.0);
        let d = (0..3)
            .map(|i| (p[i] + v[i] * t).powi(2))
            .sum::<f64>()
            .sqrt();
        assert!(
            (num(&e[3]) - dist).abs() < 1e-9 * dist,
            "row {r}: {e:?} {dist}"
        );
        assert!(
            (num(&e[5]) - t).abs() < 1e-6 * (1.0 + t),
            "row {r}: t_cpa {t}"
        );
        assert!(
            (num(&e[6]) - d).abs() < 1e-6 * (1.0 + d),
            "row {r}: d_cpa {d}"
        );
        closing += usize::from(t > 0.0);
        assert_eq!(e[8], "0");
    }
    assert!(closing > 10, "some pairs close in: {closing}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_fleet_needs_an_output_path() {
    let dir = out_dir("args");
    let path = dir.join("fleet.yaml");
    std::fs::write(&path, fleet_text()).unwrap();
    assert!(fleet_batch::is_fleet(path.to_str().unwrap()));
    let a = BatchArgs::parse(&[
        path.to_str().unwrap().into(),
        "--duration".into(),
        "1".into(),
    ])
    .unwrap();
    let e = fleet_batch::main(&a).unwrap_err();
    assert!(e.contains("give --out"), "{e}");
    let out = dir.join("x");
    let a = BatchArgs::parse(&[
        path.to_str().unwrap().into(),
        "--duration".into(),
        "0.5".into(),
        "--out".into(),
        out.to_str().unwrap().into(),
    ])
    .unwrap();
    fleet_batch::main(&a).unwrap();
    for n in ["one", "two", "three", "encounters"] {
        assert!(dir.join(format!("x.{n}.csv")).is_file(), "x.{n}.csv");
    }
    std::fs::remove_dir_all(&dir).ok();
}
