//! `vessel-sim batch --columns` and a sweep's `columns:`: the table's chosen columns, `t`
//! first, each value the full table's own (text for text, bytes for bytes); unknown names
//! refused with the columns there are.

use std::path::{Path, PathBuf};

use vessel_sim::io::batch;
use vessel_sim::io::sweep;

fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn temp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("vessel_sim_columns_{}_{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn args(s: &str) -> Vec<String> {
    s.split_whitespace().map(String::from).collect()
}

fn cells(path: &Path) -> Vec<Vec<String>> {
    std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .map(|l| l.split(',').map(str::to_string).collect())
        .collect()
}

/// The column names and the record bytes of a `.npy` file of float64 fields.
fn npy(path: &Path) -> (Vec<String>, Vec<u8>) {
    let b = std::fs::read(path).unwrap();
    assert_eq!(&b[..6], b"\x93NUMPY");
    let (start, len) = match b[6] {
        1 => (10, u16::from_le_bytes([b[8], b[9]]) as usize),
        _ => (12, u32::from_le_bytes([b[8], b[9], b[10], b[11]]) as usize),
    };
    let dict = std::str::from_utf8(&b[start..start + len]).unwrap();
    let names = dict
        .split("('")
        .skip(1)
        .map(|s| s.split("', '<f8')").next().unwrap().to_string())
        .collect();
    (names, b[start + len..].to_vec())
}

/// The columns of `full` (a header row, then rows) that `kept` names, in its order.
fn project(full: &[Vec<String>], kept: &[String]) -> Vec<Vec<String>> {
    let ix: Vec<usize> = kept
        .iter()
        .map(|k| full[0].iter().position(|h| h == k).unwrap())
        .collect();
    full.iter()
        .map(|r| ix.iter().map(|&i| r[i].clone()).collect())
        .collect()
}

const LIST: &str = "u,eta,*_thrust,wind_*,imu_f?";

#[test]
fn the_chosen_columns_are_the_full_tables_own_t_first() {
    let dir = temp("batch");
    let scenario = repo().join("config/scenarios/otter_turn_calm.yaml");
    let run = |out: &Path, extra: &str| {
        batch::main(&args(&format!(
            "batch {} --duration 25 --every 7 --out {} {extra}",
            scenario.display(),
            out.display()
        )))
        .unwrap()
    };
    run(&dir.join("full.csv"), "");
    run(&dir.join("some.csv"), &format!("--columns {LIST}"));
    let full = cells(&dir.join("full.csv"));
    let some = cells(&dir.join("some.csv"));
    let expected: Vec<&str> = "t,N,E,D,phi,theta,psi,u,port_thrust,starboard_thrust,wind_X,wind_Y,wind_Z,wind_K,wind_M,wind_N,wind_vel_N,wind_vel_E,wind_vel_D,imu_fx,imu_fy,imu_fz"
        .split(',')
        .collect();
    assert_eq!(some[0], expected, "the table's order, t first");
    assert_eq!(some.len(), full.len());
    assert_eq!(some, project(&full, &some[0]));
    // The turn is in it: the thrusters' values change at 20 s.
    assert!(some.iter().skip(1).any(|r| r[8] != r[9]));

    // .npy: each record the full record's fields, bytes for bytes.
    run(&dir.join("full.npy"), "");
    run(&dir.join("some.npy"), &format!("--columns {LIST}"));
    let (names_full, rec_full) = npy(&dir.join("full.npy"));
    let (names_some, rec_some) = npy(&dir.join("some.npy"));
    assert_eq!(names_some, expected);
    let ix: Vec<usize> = names_some
        .iter()
        .map(|k| names_full.iter().position(|h| h == k).unwrap())
        .collect();
    let projected: Vec<u8> = rec_full
        .chunks_exact(8 * names_full.len())
        .flat_map(|r| ix.iter().flat_map(move |&i| r[8 * i..8 * i + 8].to_vec()))
        .collect();
    assert_eq!(rec_some.len(), 8 * ix.len() * (full.len() - 1));
    assert_eq!(rec_some, projected);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn unknown_columns_are_refused_with_the_list() {
    let scenario = repo().join("config/scenarios/otter_turn_calm.yaml");
    let dir = temp("refused");
    let try_run = |extra: &str, out: &str| {
        batch::main(&args(&format!(
            "batch {} --duration 1 --out {} {extra}",
            scenario.display(),
            dir.join(out).display()
        )))
        .unwrap_err()
    };
    let e = try_run("--columns u,port_thrus", "x.csv");
    assert!(
        e.contains("x.csv: --columns: no column `port_thrus` (did you mean `port_thrust`?); the columns are t, N, E, D,"),
        "{e}"
    );
    assert!(
        e.contains("compass_mz") && e.contains("nu = u v w p q r"),
        "{e}"
    );
    let e = try_run("--columns eta_*", "x.npy");
    assert!(
        e.contains("x.npy: --columns: `eta_*` matches no column (did you mean `eta`?)"),
        "{e}"
    );
    let e = try_run("--columns u", "x.mcap");
    assert!(
        e.contains("MCAP bag holds the node's topics, not columns"),
        "{e}"
    );
    let fleet = repo().join("config/scenarios/fleet_crossing.yaml");
    let e = batch::main(&args(&format!(
        "batch {} --duration 1 --out {} --columns u",
        fleet.display(),
        dir.join("f.csv").display()
    )))
    .unwrap_err();
    assert!(e.contains("--columns: not for a fleet scenario"), "{e}");
    std::fs::remove_dir_all(&dir).ok();
}

fn sweep_text(extra: &str) -> String {
    format!(
        "scenario: {}\nseed: 9\nduration_s: 6\nevery: 10\nseeds: 2\nmetrics:\n  max_u: {{max: u}}\n  final_psi: {{final: psi}}\n{extra}",
        repo().join("config/scenarios/otter_turn_calm.yaml").display()
    )
}

#[test]
fn a_sweeps_columns_choose_its_run_tables_not_its_metrics() {
    let dir = temp("sweep");
    let full_file = dir.join("full.yaml");
    let some_file = dir.join("some.yaml");
    std::fs::write(&full_file, sweep_text("")).unwrap();
    // The metrics read u and psi, which the written tables leave out.
    std::fs::write(&some_file, sweep_text("columns: [\"*_speed\", D]\n")).unwrap();
    for (f, out) in [(&full_file, "full"), (&some_file, "some")] {
        sweep::main(&args(&format!(
            "{} --out {} --quiet --jobs 1",
            f.display(),
            dir.join(out).display()
        )))
        .unwrap();
    }
    let summary = |d: &str| std::fs::read_to_string(dir.join(d).join("summary.csv")).unwrap();
    assert_eq!(summary("full"), summary("some"));
    assert!(summary("some").lines().skip(1).all(|l| l.contains(",ok,")));
    for id in 0..2 {
        let f = format!("run-{id:06}.csv");
        let full = cells(&dir.join("full").join(&f));
        let some = cells(&dir.join("some").join(&f));
        assert_eq!(some[0], ["t", "D", "port_speed", "starboard_speed"]);
        assert_eq!(some, project(&full, &some[0]));
    }
    // Refused as the file is read: its line, the key, the list.
    let bad = sweep_text("columns: [u, thrst_N]\n");
    let e = sweep::spec::Sweep::from_yaml_str(&bad, "s.yaml", Path::new("."))
        .unwrap_err()
        .to_string();
    assert!(
        e.starts_with(
            "s.yaml:9: columns: no column `thrst_N` (did you mean `thrust_N`?); the columns are t,"
        ),
        "{e}"
    );
    std::fs::remove_dir_all(&dir).ok();
}
