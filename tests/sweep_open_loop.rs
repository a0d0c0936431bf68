//! `vessel-sim sweep` open loop: the sweep file's checks, the product and its run ids,
//! per-run random draws, shards merged equal to one machine's table, a rerun of one row bit
//! for bit, and metrics against a physical law.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

use vessel_sim::io::sweep::spec::{unit_draw, Sweep};
use vessel_sim::io::sweep::{self, merge};

fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn temp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("vessel_sim_sweep_{}_{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn sweep_text(extra: &str) -> String {
    format!(
        "scenario: {}\nseed: 9\nduration_s: 6\nevery: 25\nseeds: 3\naxes:\n  environment.current.speed_mps: [0.0, 0.4]\n  environment.current.direction_to_deg: 0..360 step 120\nrandom:\n  timeline[0].at_s: {{uniform: [1, 4]}}\nmetrics:\n  max_dist: {{max: \"sqrt(N^2 + E^2)\"}}\n  rms_r: {{rms: r, from_s: 1}}\n  final_psi: {{final: psi}}\n{extra}",
        repo().join("config/scenarios/otter_turn_calm.yaml").display()
    )
}

fn load(text: &str) -> Result<Sweep, String> {
    Sweep::from_yaml_str(text, "s.yaml", Path::new(".")).map_err(|e| e.to_string())
}

fn args(s: &str) -> Vec<String> {
    s.split_whitespace().map(String::from).collect()
}

#[test]
fn refuses_bad_sweep_files_with_file_line_and_key() {
    let cases = [
        (
            "environment.current.speed_mps: [0.0, 0.4]",
            "environment.current.sped_mps: [0.0, 0.4]",
            "s.yaml:7: axes.environment.current.sped_mps: the value 0.0 is refused",
            "unknown key 'sped_mps'; did you mean 'speed_mps'?",
        ),
        (
            "0..360 step 120",
            "360..0 step 120",
            "s.yaml:8: axes.environment.current.direction_to_deg:",
            "is empty",
        ),
        (
            "0..360 step 120",
            "0..360 step 0",
            "s.yaml:8: axes.environment.current.direction_to_deg:",
            "step must be > 0",
        ),
        (
            "[0.0, 0.4]",
            "[]",
            "s.yaml:7: axes.environment.current.speed_mps:",
            "list is empty",
        ),
        (
            "[0.0, 0.4]",
            "[0.0, 40]",
            "s.yaml:7: axes.environment.current.speed_mps: the value 40 is refused",
            "<= 12 m/s",
        ),
        (
            "uniform: [1, 4]",
            "uniform: [4, 1]",
            "s.yaml:10: random.timeline[0].at_s:",
            "low < high",
        ),
        (
            "timeline[0].at_s",
            "timeline[9].at_s",
            "s.yaml:10: random.timeline[9].at_s:",
            "has 2 entries",
        ),
        (
            "sqrt(N^2 + E^2)",
            "sqrt(N^2 + Q^2)",
            "s.yaml:12: metrics.max_dist:",
            "no column `Q`",
        ),
        (
            "sqrt(N^2 + E^2)",
            "sqrt(N^2 + E^2",
            "s.yaml:12: metrics.max_dist:",
            "expected `)`",
        ),
        (
            "rms: r,",
            "rmsx: r,",
            "s.yaml:13: metrics.rms_r:",
            "unknown key `rmsx`",
        ),
        ("seeds: 3", "seedz: 3", "s.yaml:5: seedz:", "unknown key"),
        ("seeds: 3", "seeds: 0", "s.yaml:5: seeds:", "count >= 1"),
        (
            "duration_s: 6",
            "duration_s: -6",
            "s.yaml:3: duration_s:",
            "time > 0",
        ),
    ];
    for (from, to, starts, contains) in cases {
        let text = sweep_text("").replacen(from, to, 1);
        let e = load(&text).expect_err(to);
        assert!(e.starts_with(starts), "{to}: {e}");
        assert!(e.contains(contains), "{to}: {e}");
    }
    load(&sweep_text("")).unwrap();
}

#[test]
fn runs_are_the_product_in_row_major_order_with_draws_fixed_by_the_run_id() {
    let s = load(&sweep_text("")).unwrap();
    assert_eq!(s.run_count(), 2 * 3 * 3);
    let columns = s.parameter_columns();
    assert_eq!(
        columns,
        [
            "environment.current.speed_mps",
            "environment.current.direction_to_deg",
            "seed",
            "timeline[0].at_s"
        ]
    );
    // The product by nested loops, the last axis (the seeds) fastest.
    let mut id = 0;
    let mut draws = BTreeSet::new();
    for speed in [0.0, 0.4] {
        for direction in [0i64, 120, 240] {
            for seed in 1u64..=3 {
                let p = s.plan(id);
                assert_eq!(p.id, id);
                assert_eq!(p.parameters[0].1.as_f64(), Some(speed));
                assert_eq!(p.parameters[1].1.as_i64(), Some(direction));
                assert_eq!(p.parameters[2].1.as_u64(), Some(seed));
                assert_eq!(p.seed, Some(seed));
                let at = p.parameters[3].1.as_f64().unwrap();
                assert!((1.0..4.0).contains(&at), "{at}");
                assert_eq!(at, 1.0 + 3.0 * unit_draw(9, id as u64, 0));
                draws.insert(at.to_bits());
                let (_, scenario) = s.scenario_for(&p).unwrap();
                assert_eq!(scenario.simulation.seed, seed);
                assert_eq!(
                    scenario.environment.current.as_ref().map(|c| c.speed_mps),
                    Some(speed)
                );
                assert_eq!(scenario.timeline[0].at_s, at);
                id += 1;
            }
        }
    }
    assert_eq!(draws.len(), 18, "every run draws its own time");
    // The same id gives the same plan whatever was asked before, and another sweep seed
    // other draws.
    let again = load(&sweep_text("")).unwrap();
    for id in [17, 3, 0, 9] {
        assert_eq!(again.plan(id), s.plan(id));
    }
    let other = load(&sweep_text("").replacen("seed: 9", "seed: 10", 1)).unwrap();
    assert_ne!(other.plan(4).parameters[3], s.plan(4).parameters[3]);
    // The draws are uniform: the mean and variance of many of them.
    let n = 100_000;
    let u: Vec<f64> = (0..n).map(|i| unit_draw(1, i, 0)).collect();
    let mean = u.iter().sum::<f64>() / n as f64;
    let var = u.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n as f64;
    assert!((mean - 0.5).abs() < 0.005, "{mean}");
    assert!((var - 1.0 / 12.0).abs() < 0.002, "{var}");
}

#[test]
fn shards_merge_to_one_machines_table_and_a_rerun_is_bit_identical() {
    let dir = temp("shards");
    let file = dir.join("s.yaml");
    std::fs::write(&file, sweep_text("")).unwrap();
    let one = dir.join("one");
    sweep::main(&args(&format!(
        "{} --out {} --quiet --jobs 2",
        file.display(),
        one.display()
    )))
    .unwrap();
    let table = std::fs::read_to_string(one.join("summary.csv")).unwrap();
    assert_eq!(table.lines().count(), 1 + 18);
    assert!(table.lines().skip(1).all(|l| l.contains(",ok,")), "{table}");
    let mut shards = Vec::new();
    for i in 1..=3 {
        let out = dir.join(format!("shard{i}"));
        sweep::main(&args(&format!(
            "{} --out {} --quiet --shard {i}/3 --jobs 1",
            file.display(),
            out.display()
        )))
        .unwrap();
        let name = format!("summary-{i}-of-3.csv");
        let t = std::fs::read_to_string(out.join(&name)).unwrap();
        assert_eq!(t.lines().count(), 1 + 6, "{name}");
        for line in t.lines().skip(1) {
            let id: usize = line.split(',').next().unwrap().parse().unwrap();
            assert_eq!(id % 3, i - 1, "{name}: {line}");
            // The shard's run files are those of the one-machine run, byte for byte.
            let f = format!("run-{id:06}.csv");
            assert_eq!(
                std::fs::read(out.join(&f)).unwrap(),
                std::fs::read(one.join(&f)).unwrap(),
                "{f}"
            );
        }
        shards.push((name, t));
    }
    // Merged in any order: the one machine's table, complete.
    shards.reverse();
    let all = merge(&shards).unwrap();
    assert_eq!((all.runs, all.missing.len()), (Some(18), 0));
    assert_eq!(all.complete().unwrap(), table);
    // The last shard missing: its runs are named (the highest id among them), the merge refused.
    let two = merge(&shards[1..]).unwrap();
    assert_eq!(two.missing, vec![2, 5, 8, 11, 14, 17]);
    let e = two.complete().unwrap_err();
    assert!(
        e.contains("6 of the sweep's 18 runs") && e.contains("14, 17") && e.contains("--shard 3/3"),
        "{e}"
    );
    // On the command line: refused, or with --partial written with what there is.
    let paths: Vec<String> = (1..=2)
        .map(|i| {
            let p = dir.join(format!("shard{i}/summary-{i}-of-3.csv"));
            p.display().to_string()
        })
        .collect();
    let merged = dir.join("merged.csv");
    let cmd = format!("merge {} {} --out {}", paths[0], paths[1], merged.display());
    let e = sweep::main(&args(&cmd)).unwrap_err();
    assert!(e.contains("--shard 3/3") && e.contains("--partial"), "{e}");
    assert!(!merged.exists());
    sweep::main(&args(&format!("{cmd} --partial"))).unwrap();
    let partial = std::fs::read_to_string(&merged).unwrap();
    assert_eq!(partial.lines().count(), 1 + 12);
    // A table of a sweep with another run count, the same columns: refused.
    let mut recount = shards[0].clone();
    recount.1 = recount
        .1
        .lines()
        .map(|l| l.replacen(",18,", ",19,", 1) + "\n")
        .collect();
    let e = merge(&[shards[1].clone(), recount]).unwrap_err();
    assert!(
        e.contains("a sweep of 19 runs") && e.contains("not the same sweep"),
        "{e}"
    );
    // Tables of another sweep are refused.
    let other = vec![
        shards[0].clone(),
        ("x.csv".into(), "run,status\n0,ok\n".into()),
    ];
    assert!(merge(&other).unwrap_err().contains("header differs"));

    // `--run 7` alone reproduces run 7's output bit for bit and its summary row.
    let rerun = dir.join("rerun");
    sweep::main(&args(&format!(
        "{} --out {} --quiet --run 7",
        file.display(),
        rerun.display()
    )))
    .unwrap();
    assert_eq!(
        std::fs::read(rerun.join("run-000007.csv")).unwrap(),
        std::fs::read(one.join("run-000007.csv")).unwrap()
    );
    let row = std::fs::read_to_string(rerun.join("summary.csv")).unwrap();
    assert_eq!(row.lines().nth(1), table.lines().nth(1 + 7));
    // The run's scenario file, run by `vessel-sim batch`, writes the same table.
    let batch_out = rerun.join("batch.csv");
    vessel_sim::io::batch::main(&args(&format!(
        "batch {} --out {} --every 25",
        rerun.join("run-000007.yaml").display(),
        batch_out.display()
    )))
    .unwrap();
    assert_eq!(
        std::fs::read(&batch_out).unwrap(),
        std::fs::read(rerun.join("run-000007.csv")).unwrap()
    );
    std::fs::remove_dir_all(&dir).ok();
}

/// The Otter at rest in calm water, engines stopped, in a uniform current of speed V toward
/// the East, from the start: after the current's load has brought it up to speed it drifts
/// with the water (otter_consistent: the load is hydro(nu_r) - hydro(nu), so the craft at
/// rest relative to the water feels none). The mean of dE/dt over the last seconds is V,
/// and the final east position is the integral of the east speed.
#[test]
fn metrics_follow_a_drift_in_current() {
    let dir = temp("drift");
    let scenario = dir.join("drift.yaml");
    std::fs::write(
        &scenario,
        "simulation: {rate_hz: 50, seed: 1, duration_s: 120}\nvessel: otter_consistent\nenvironment:\n  current: {speed_mps: 0.5, direction_to_deg: 90}\n",
    )
    .unwrap();
    let file = dir.join("s.yaml");
    std::fs::write(
        &file,
        "scenario: drift.yaml\naxes:\n  environment.current.speed_mps: [0.25, 0.5]\nmetrics:\n  final_east: {final: E}\n  east_by_integral: {integral: \"u*sin(psi) + v*cos(psi)\"}\n  late_east_speed: {mean: \"u*sin(psi) + v*cos(psi)\", from_s: 100}\n  max_north_abs: {max_abs: N}\n  settle_speed: {settle: \"u*sin(psi) + v*cos(psi)\", target: 0.5, band: 0.01}\n",
    )
    .unwrap();
    sweep::main(&args(&format!(
        "{} --out {} --quiet",
        file.display(),
        dir.join("out").display()
    )))
    .unwrap();
    let table = std::fs::read_to_string(dir.join("out/summary.csv")).unwrap();
    let header: Vec<&str> = table.lines().next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    for (line, speed) in table.lines().skip(1).zip([0.25, 0.5]) {
        let cells: Vec<&str> = line.split(',').collect();
        let v = |name: &str| cells[col(name)].parse::<f64>().unwrap();
        assert_eq!(cells[col("status")], "ok");
        // Drifting with the water: the east speed is the current's.
        assert!(
            (v("late_east_speed") - speed).abs() < 0.01 * speed,
            "{line}"
        );
        // E(T) - E(0) is the integral of dE/dt (trapezoids at 50 Hz: 1e-4 m).
        assert!(
            (v("final_east") - v("east_by_integral")).abs() < 1e-3,
            "{line}"
        );
        assert!(v("max_north_abs") < 0.05 * v("final_east"), "{line}");
        let settle = v("settle_speed");
        if speed == 0.5 {
            assert!(settle > 0.0 && settle < 100.0, "{line}");
        } else {
            // Never within 0.01 of 0.5 m/s at 0.25 m/s.
            assert!(settle.is_nan(), "{line}");
        }
    }
    std::fs::remove_dir_all(&dir).ok();
}

/// `bag: true`, `format: none`: each run's MCAP is the bag `vessel-sim batch --out x.mcap`
/// writes for the run's scenario, byte for byte, and no table is written.
#[test]
fn a_runs_bag_is_the_batch_bag_of_its_scenario() {
    let dir = temp("bag");
    let file = dir.join("s.yaml");
    std::fs::write(
        &file,
        format!(
            "scenario: {}\nduration_s: 3\nformat: none\nbag: true\nseeds: 2\nmetrics:\n  final_north: {{final: N}}\n",
            repo().join("config/scenarios/otter_turn_calm.yaml").display()
        ),
    )
    .unwrap();
    let out = dir.join("out");
    sweep::main(&args(&format!(
        "{} --out {} --quiet",
        file.display(),
        out.display()
    )))
    .unwrap();
    let batch = dir.join("batch");
    std::fs::create_dir_all(&batch).unwrap();
    for id in 0..2 {
        let name = format!("run-{id:06}.mcap");
        vessel_sim::io::batch::main(&args(&format!(
            "batch {} --out {}",
            out.join(format!("run-{id:06}.yaml")).display(),
            batch.join(&name).display()
        )))
        .unwrap();
        let bag = std::fs::read(out.join(&name)).unwrap();
        assert!(bag.starts_with(b"\x89MCAP0\r\n"), "{name}");
        assert_eq!(bag, std::fs::read(batch.join(&name)).unwrap(), "{name}");
        assert!(!out.join(format!("run-{id:06}.csv")).exists());
    }
    std::fs::remove_dir_all(&dir).ok();
}
