//! `vessel-sim sweep` that survives: a sweep stopped part-way (SIGINT, SIGTERM, SIGKILL,
//! a row cut in the middle) and resumed gives the summary and the run tables of an
//! uninterrupted sweep to the byte, each run done once; a resume of another sweep is
//! refused; the exit status of failed runs; the end table against the summary.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::time::{Duration, Instant};

use vessel_sim::io::sweep::{self, csv_cell, csv_split};

fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn temp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("vessel_sim_resume_{}_{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn exe() -> Command {
    Command::new(env!("CARGO_BIN_EXE_vessel-sim"))
}

fn args(s: &str) -> Vec<String> {
    s.split_whitespace().map(String::from).collect()
}

/// 2 currents x 3 directions x `seeds` seeds, a random draw, a settle metric.
fn sweep_text(seeds: usize, duration_s: f64) -> String {
    format!(
        "scenario: {}\nseed: 9\nduration_s: {duration_s}\nevery: 25\nseeds: {seeds}\naxes:\n  environment.current.speed_mps: [0.0, 0.4]\n  environment.current.direction_to_deg: 0..360 step 120\nrandom:\n  timeline[0].at_s: {{uniform: [1, 4]}}\nmetrics:\n  max_dist: {{max: \"sqrt(N^2 + E^2)\"}}\n  min_u: {{min: u}}\n  final_psi: {{final: psi}}\n  settle_u: {{settle: u, target: 1.935, band: 0.01}}\n",
        repo().join("config/scenarios/otter_turn_calm.yaml").display()
    )
}

/// The progress file's rows (after the identity line and the header).
fn progress_rows(dir: &Path) -> Vec<String> {
    std::fs::read_to_string(dir.join("progress.csv"))
        .unwrap_or_default()
        .lines()
        .skip(2)
        .map(String::from)
        .collect()
}

/// Start the sweep, wait until `more` rows beyond the progress file's present ones are
/// there, send `signal`, and give its output.
fn stop_after(file: &Path, dir: &Path, extra: &str, more: usize, signal: i32) -> Output {
    let before = progress_rows(dir).len();
    let mut child: Child = exe()
        .args(args(&format!("sweep {} {extra} --jobs 2", file.display())))
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let deadline = Instant::now() + Duration::from_secs(120);
    while progress_rows(dir).len() < before + more {
        assert!(
            Instant::now() < deadline,
            "no progress in {}",
            dir.display()
        );
        assert!(
            child.try_wait().unwrap().is_none(),
            "the sweep ended before it was stopped: make it longer"
        );
        std::thread::sleep(Duration::from_millis(5));
    }
    // SAFETY: signalling the child we started.
    assert_eq!(unsafe { libc::kill(child.id() as i32, signal) }, 0);
    child.wait_with_output().unwrap()
}

fn run_files(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap())
        .filter(|e| e.file_name().to_string_lossy().starts_with("run-"))
        .map(|e| {
            (
                e.file_name().to_string_lossy().into_owned(),
                std::fs::read(e.path()).unwrap(),
            )
        })
        .collect()
}

#[test]
fn an_interrupted_sweep_resumed_is_the_uninterrupted_sweep_to_the_byte() {
    let dir = temp("interrupted");
    let file = dir.join("s.yaml");
    // 120 runs of 40 s: a few seconds on two cores, time enough to be stopped three times.
    std::fs::write(&file, sweep_text(20, 40.0)).unwrap();
    let whole = dir.join("whole");
    let code = sweep::main(&args(&format!(
        "{} --out {} --quiet --jobs 2",
        file.display(),
        whole.display()
    )))
    .unwrap();
    assert_eq!(code, 0);
    let reference = std::fs::read(whole.join("summary.csv")).unwrap();

    let out = dir.join("out");
    let out_arg = format!("--out {}", out.display());
    let resume_arg = format!("--resume {}", out.display());
    // SIGINT: exit 130, no summary, the rows so far kept, the command that resumes.
    let o = stop_after(&file, &out, &out_arg, 5, libc::SIGINT);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(130), "{err}");
    assert!(err.contains("stopped by SIGINT"), "{err}");
    assert!(
        err.contains(&format!("vessel-sim sweep {} {resume_arg}", file.display())),
        "{err}"
    );
    assert!(!out.join("summary.csv").exists());
    let first = progress_rows(&out).len();
    assert!((5..120).contains(&first), "{first}");
    assert!(err.contains(&format!("{first} of 120 runs done")), "{err}");

    // Resumed, then SIGTERM: 143; the runs done before are not run again.
    let o = stop_after(&file, &out, &resume_arg, 5, libc::SIGTERM);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(143), "{err}");
    assert!(
        err.contains(&format!("resuming: {first} of the 120 runs done already")),
        "{err}"
    );
    // Resumed, then killed outright (a crash, a node lost): the rows written stay.
    let o = stop_after(&file, &out, &resume_arg, 5, libc::SIGKILL);
    assert_eq!(o.status.code(), None);
    let rows = progress_rows(&out);
    assert!(rows.len() < 120, "{}", rows.len());
    // A row cut short by the crash (no line break): dropped, its run done again.
    let cut = rows.last().unwrap();
    let cut_id: usize = cut.split(',').next().unwrap().parse().unwrap();
    let kept = rows.len() - 1;
    let text = std::fs::read_to_string(out.join("progress.csv")).unwrap();
    let text = text.strip_suffix(&format!("{cut}\n")).unwrap().to_string();
    std::fs::write(
        out.join("progress.csv"),
        format!("{text}{}", &cut[..cut.len() / 2]),
    )
    .unwrap();

    let o = exe()
        .args(args(&format!("sweep {} {resume_arg}", file.display())))
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(0), "{err}");
    assert!(
        err.contains(&format!("resuming: {kept} of the 120 runs done already")),
        "{err}"
    );
    // The summary and every run's files: the uninterrupted sweep's, byte for byte.
    assert_eq!(std::fs::read(out.join("summary.csv")).unwrap(), reference);
    let (a, b) = (run_files(&whole), run_files(&out));
    assert_eq!(a.len(), 240);
    assert_eq!(a.keys().collect::<Vec<_>>(), b.keys().collect::<Vec<_>>());
    for (name, bytes) in &a {
        assert!(&b[name] == bytes, "{name} differs");
    }
    // Each run's row once in the progress file: none done twice, the cut one done again.
    let rows = progress_rows(&out);
    let mut ids: Vec<usize> = rows
        .iter()
        .map(|r| r.split(',').next().unwrap().parse().unwrap())
        .collect();
    assert_eq!(rows.len(), 120);
    assert!(ids.contains(&cut_id));
    ids.sort_unstable();
    assert_eq!(ids, (0..120).collect::<Vec<_>>());
    // A resume of the finished sweep runs nothing and writes the same summary.
    let code = sweep::main(&args(&format!("{} {resume_arg} --quiet", file.display()))).unwrap();
    assert_eq!(code, 0);
    assert_eq!(std::fs::read(out.join("summary.csv")).unwrap(), reference);
    assert_eq!(progress_rows(&out).len(), 120);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_resume_of_another_sweep_is_refused_and_changes_nothing() {
    let dir = temp("refused");
    let file = dir.join("s.yaml");
    std::fs::write(&file, sweep_text(2, 4.0)).unwrap();
    let out = dir.join("out");
    let base = format!("{} --out {} --quiet", file.display(), out.display());
    assert_eq!(sweep::main(&args(&base)).unwrap(), 0);
    let progress = std::fs::read(out.join("progress.csv")).unwrap();
    let resume = format!("--resume {} --quiet", out.display());
    let refused = |text: String, extra: &str, expect: &str| {
        let other = dir.join("other.yaml");
        std::fs::write(&other, text).unwrap();
        let e =
            sweep::main(&args(&format!("{} {resume} {extra}", other.display()))).expect_err(expect);
        assert!(
            e.contains("is not of this sweep") && e.contains(expect),
            "{e}"
        );
        assert_eq!(std::fs::read(out.join("progress.csv")).unwrap(), progress);
        assert!(out.join("summary.csv").exists());
    };
    let same = sweep_text(2, 4.0);
    refused(
        same.replacen("seed: 9", "seed: 10", 1),
        "",
        "its sweep seed is 9, this sweep's is 10",
    );
    refused(
        same.replacen("seeds: 2", "seeds: 3", 1),
        "",
        "a sweep of 12 runs, this one has 18",
    );
    refused(
        same.replacen("[0.0, 0.4]", "[0.0, 0.5]", 1),
        "",
        "the sweep file or its scenario differs",
    );
    refused(same.clone(), "--run 1,2", "another selection of runs");
    // Comments and layout are not content: the same sweep, resumed (nothing to run).
    let other = dir.join("commented.yaml");
    std::fs::write(&other, format!("# a comment\n\n{same}")).unwrap();
    let code = sweep::main(&args(&format!("{} {resume}", other.display()))).unwrap();
    assert_eq!(code, 0);
    // From the command line: exit 2 and the reason.
    std::fs::write(
        dir.join("other.yaml"),
        same.replacen("seed: 9", "seed: 10", 1),
    )
    .unwrap();
    let o = exe()
        .args(args(&format!(
            "sweep {} {resume}",
            dir.join("other.yaml").display()
        )))
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("its sweep seed is 9"));
    // A file that is no progress file.
    std::fs::write(out.join("progress.csv"), "run,runs\n0,1\n").unwrap();
    let e = sweep::main(&args(&format!("{} {resume}", file.display()))).unwrap_err();
    assert!(e.contains("not a sweep's progress file"), "{e}");
    std::fs::remove_dir_all(&dir).ok();
}

/// Every run fails where its scenario cannot be written (a folder in its place).
fn failing_sweep(dir: &Path, failing: &[usize]) -> (PathBuf, PathBuf) {
    let file = dir.join("s.yaml");
    std::fs::write(&file, sweep_text(1, 3.0).replacen("[0.0, 0.4]", "[0.0]", 1)).unwrap();
    let out = dir.join("out");
    for id in failing {
        std::fs::create_dir_all(out.join(format!("run-{id:06}.yaml"))).unwrap();
    }
    (file, out)
}

#[test]
fn failed_runs_give_exit_1_even_quiet_and_0_when_allowed() {
    let dir = temp("failed");
    let (file, out) = failing_sweep(&dir, &[0, 1, 2]);
    let run = |extra: &str| {
        let o = exe()
            .args(args(&format!(
                "sweep {} --out {} {extra}",
                file.display(),
                out.display()
            )))
            .output()
            .unwrap();
        (
            o.status.code(),
            String::from_utf8_lossy(&o.stderr).into_owned(),
        )
    };
    let (code, err) = run("");
    assert_eq!(code, Some(1), "{err}");
    assert!(
        err.contains("3 of 3 runs not ok (3 failed, 0 timed out)"),
        "{err}"
    );
    assert!(err.contains("run 0 failed: cannot write"), "{err}");
    let (code, err) = run("--quiet");
    assert_eq!(code, Some(1), "{err}");
    // Quiet, and still one line: what failed and where the summary is.
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(
        err.contains("3 of 3 runs not ok") && err.contains("summary.csv"),
        "{err}"
    );
    let (code, err) = run("--quiet --allow-failures");
    assert_eq!(code, Some(0), "{err}");
    let summary = std::fs::read_to_string(out.join("summary.csv")).unwrap();
    assert_eq!(summary.lines().count(), 4);
    assert!(
        summary.lines().skip(1).all(|l| l.contains(",failed,")),
        "{summary}"
    );
    // One run of three failing: 1 as well; all ok: 0.
    std::fs::remove_dir_all(out.join("run-000000.yaml")).unwrap();
    std::fs::remove_dir_all(out.join("run-000002.yaml")).unwrap();
    assert_eq!(run("--quiet").0, Some(1));
    std::fs::remove_dir_all(out.join("run-000001.yaml")).unwrap();
    let (code, err) = run("--quiet");
    assert_eq!((code, err.as_str()), (Some(0), ""));
    std::fs::remove_dir_all(&dir).ok();
}

/// Four significant digits, compared with what the table printed.
fn close(printed: &str, value: f64) -> bool {
    let p: f64 = printed.parse().unwrap_or(f64::NAN);
    (p - value).abs() <= 5e-4 * value.abs().max(1e-12)
}

#[test]
fn the_end_table_is_the_summary_grouped_by_axis_value() {
    let dir = temp("table");
    let file = dir.join("s.yaml");
    std::fs::write(&file, sweep_text(3, 20.0)).unwrap();
    let out = dir.join("out");
    std::fs::create_dir_all(out.join("run-000004.yaml")).unwrap();
    let o = exe()
        .args(args(&format!(
            "sweep {} --out {}",
            file.display(),
            out.display()
        )))
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr).into_owned();
    assert_eq!(o.status.code(), Some(1), "{err}");
    // The summary, read on its own.
    let summary = std::fs::read_to_string(out.join("summary.csv")).unwrap();
    let mut lines = summary.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |n: &str| header.iter().position(|h| *h == n).unwrap();
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    let metrics = ["max_dist", "min_u", "final_psi", "settle_u"];
    let groups: Vec<(&str, Option<(&str, &str)>)> = vec![
        ("all", None),
        ("0.0", Some(("environment.current.speed_mps", "0.0"))),
        ("0.4", Some(("environment.current.speed_mps", "0.4"))),
        ("0", Some(("environment.current.direction_to_deg", "0"))),
        ("120", Some(("environment.current.direction_to_deg", "120"))),
        ("240", Some(("environment.current.direction_to_deg", "240"))),
    ];
    let table: Vec<&str> = err
        .lines()
        .skip_while(|l| !l.starts_with("sweep: 18 runs done"))
        .take_while(|l| !l.starts_with('('))
        .collect();
    let mut never_total = 0;
    for (label, filter) in groups {
        let line = table
            .iter()
            .find(|l| l.split_whitespace().next() == Some(label))
            .unwrap_or_else(|| panic!("no row {label}:\n{err}"));
        let cells: Vec<&str> = line.split_whitespace().collect();
        let selected: Vec<&Vec<&str>> = rows
            .iter()
            .filter(|r| filter.is_none_or(|(c, v)| r[col(c)] == v))
            .collect();
        let ok: Vec<&&Vec<&str>> = selected
            .iter()
            .filter(|r| r[col("status")] == "ok")
            .collect();
        assert_eq!(cells[1], selected.len().to_string(), "{line}");
        assert_eq!(cells[2], (selected.len() - ok.len()).to_string(), "{line}");
        let mut at = 3;
        for m in metrics {
            let values: Vec<f64> = ok
                .iter()
                .map(|r| r[col(m)].parse::<f64>().unwrap())
                .filter(|v| !v.is_nan())
                .collect();
            let mean = values.iter().sum::<f64>() / values.len() as f64;
            let worst = if m == "min_u" {
                values.iter().copied().fold(f64::INFINITY, f64::min)
            } else {
                values.iter().copied().fold(f64::NEG_INFINITY, f64::max)
            };
            if values.is_empty() {
                assert_eq!((cells[at], cells[at + 1]), ("-", "-"), "{m} in {line}");
            } else {
                assert!(close(cells[at], mean), "{m} mean in {line}: {mean}");
                assert!(close(cells[at + 1], worst), "{m} worst in {line}: {worst}");
            }
            at += 2;
            if m == "settle_u" {
                let never = ok.len() - values.len();
                assert_eq!(cells[at], never.to_string(), "{m} never in {line}");
                if label == "all" {
                    never_total = never;
                }
                at += 1;
            }
        }
        assert_eq!(at, cells.len(), "{line}");
    }
    // Those in a current never settle to the calm water's speed, the others do.
    assert!(never_total > 0 && never_total < 17, "{never_total}");
    // The size printed is what the folder holds.
    let total: u64 = std::fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().metadata().unwrap())
        .filter(|m| m.is_file())
        .map(|m| m.len())
        .sum();
    let line = err.lines().find(|l| l.contains(" written in ")).unwrap();
    let (number, unit) = {
        let mut w = line.trim_start_matches("sweep: ").split_whitespace();
        (w.next().unwrap().parse::<f64>().unwrap(), w.next().unwrap())
    };
    let scale = match unit {
        "kB" => 1e3,
        "MB" => 1e6,
        other => panic!("{other}"),
    };
    assert!(
        (number * scale - total as f64).abs() <= 0.05 * scale,
        "{line}: the folder holds {total} bytes"
    );
    assert!(
        line.contains("17 run tables run-000000.csv ... run-000017.csv"),
        "{line}"
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn csv_cells_split_back_to_what_was_written() {
    let cells = ["plain", "a,b", "say \"x\"", "", "[1,2]", "\"", "t\"x"];
    let line: Vec<String> = cells.iter().map(|c| csv_cell(c)).collect();
    assert_eq!(csv_split(&line.join(",")), cells);
}
