//! A sweep's `random:` draws against the documented rule, implemented here on its own:
//! run `id`'s draw `k` (the k-th `random:` key in the file) is u = the top 53 bits of
//! SplitMix64's output function applied to the seed, then to that xor the run id, then
//! to that xor k, over 2^53; the value is low + (high - low) u. Five keys over 400 runs:
//! every value equal to the rule's, in the plan, in the run's scenario and in the summary
//! of a real (very short) open-loop sweep; no two keys correlated across the runs, no key
//! correlated with itself from one run to the next; each key uniform on [low, high) by a
//! Kolmogorov-Smirnov test.

use std::path::{Path, PathBuf};

use vessel_sim::io::sweep;
use vessel_sim::io::sweep::spec::Sweep;

/// SplitMix64's output function (Steele, Lea and Flood, "Fast splittable pseudorandom
/// number generators", OOPSLA 2014): one step of the generator from state x, i.e. the
/// golden-gamma increment and the variant-13 finaliser of MurmurHash3.
fn splitmix64_next(x: u64) -> u64 {
    const GOLDEN_GAMMA: u64 = 0x9e37_79b9_7f4a_7c15;
    let mut z = x.wrapping_add(GOLDEN_GAMMA);
    z ^= z >> 30;
    z = z.wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z ^= z >> 27;
    z = z.wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// The documented rule: seed, then run id, then draw index, each folded in by xor and one
/// SplitMix64 step; the top 53 bits as a fraction of 2^53.
fn reference_unit(seed: u64, run: u64, draw: u64) -> f64 {
    let a = splitmix64_next(seed);
    let b = splitmix64_next(a ^ run);
    let c = splitmix64_next(b ^ draw);
    (c >> 11) as f64 / 9_007_199_254_740_992.0
}

const SEED: u64 = 0x5eed_2026_1222_0042;
const RUNS: usize = 400;
/// (key, low, high, the batch column it shows in at t = 0, that column per unit of the key).
const KEYS: [(&str, f64, f64, &str, f64); 5] = [
    ("initial.eta.north_m", -100.0, 100.0, "N", 1.0),
    ("initial.eta.east_m", 0.0, 50.0, "E", 1.0),
    (
        "initial.eta.yaw_deg",
        -170.0,
        170.0,
        "psi",
        std::f64::consts::PI / 180.0,
    ),
    ("initial.nu.u_mps", 0.0, 2.0, "u", 1.0),
    (
        "initial.nu.r_deg_s",
        -5.0,
        5.0,
        "r",
        std::f64::consts::PI / 180.0,
    ),
];

fn temp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!(
        "vessel_sim_sweep_draws_{}_{name}",
        std::process::id()
    ));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// The sweep file (in `dir`, with its scenario): RUNS runs by a seeds axis, the five keys
/// drawn, and per key a metric reading its column at t = 0.
fn sweep_file(dir: &Path) -> PathBuf {
    std::fs::write(
        dir.join("rest.yaml"),
        "simulation: {rate_hz: 10, seed: 1}\nvessel: otter\n",
    )
    .unwrap();
    let mut text = format!(
        "scenario: rest.yaml\nseed: {SEED}\nduration_s: 0.2\nformat: none\nseeds: {RUNS}\nrandom:\n"
    );
    for (key, low, high, _, _) in KEYS {
        text += &format!("  {key}: {{uniform: [{low}, {high}]}}\n");
    }
    text += "metrics:\n";
    for (i, (_, _, _, column, _)) in KEYS.iter().enumerate() {
        text += &format!("  at_start_{i}: {{final: {column}, to_s: 0}}\n");
    }
    let file = dir.join("draws.yaml");
    std::fs::write(&file, text).unwrap();
    file
}

/// The drawn values of every run, per key, from the sweep's own plan.
fn planned(s: &Sweep) -> Vec<Vec<f64>> {
    let mut v = vec![Vec::with_capacity(RUNS); KEYS.len()];
    for id in 0..RUNS {
        let p = s.plan(id);
        // The seeds axis first, then the draws in the file's order.
        assert_eq!(p.parameters.len(), 1 + KEYS.len());
        for (k, (key, ..)) in KEYS.iter().enumerate() {
            let (column, value) = &p.parameters[1 + k];
            assert_eq!(column, key);
            v[k].push(value.as_f64().unwrap());
        }
    }
    v
}

fn pearson(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len() as f64;
    let (ma, mb) = (a.iter().sum::<f64>() / n, b.iter().sum::<f64>() / n);
    let (mut sab, mut saa, mut sbb) = (0.0, 0.0, 0.0);
    for (x, y) in a.iter().zip(b) {
        sab += (x - ma) * (y - mb);
        saa += (x - ma) * (x - ma);
        sbb += (y - mb) * (y - mb);
    }
    sab / (saa * sbb).sqrt()
}

/// Kolmogorov-Smirnov statistic of `x` against the uniform distribution on [low, high).
fn ks_uniform(x: &[f64], low: f64, high: f64) -> f64 {
    let mut s = x.to_vec();
    s.sort_by(f64::total_cmp);
    let n = s.len() as f64;
    s.iter()
        .enumerate()
        .map(|(i, v)| {
            let f = (v - low) / (high - low);
            (f - i as f64 / n).max((i + 1) as f64 / n - f)
        })
        .fold(0.0, f64::max)
}

#[test]
fn every_draw_is_the_documented_splitmix64_rule_in_plan_scenario_and_summary() {
    let dir = temp("rule");
    let file = sweep_file(&dir);
    let s = Sweep::from_file(&file).unwrap();
    assert_eq!(s.run_count(), RUNS);
    let values = planned(&s);
    for (k, (key, low, high, ..)) in KEYS.iter().enumerate() {
        for (id, v) in values[k].iter().enumerate() {
            let expected = low + (high - low) * reference_unit(SEED, id as u64, k as u64);
            assert_eq!(
                v.to_bits(),
                expected.to_bits(),
                "run {id}, {key} (draw {k}): {v}, the rule gives {expected}"
            );
        }
    }
    // The run's scenario holds the drawn values (a few runs, every key).
    for id in [0, 1, 199, RUNS - 1] {
        let (text, _) = s.scenario_for(&s.plan(id)).unwrap();
        let doc: serde_yaml::Value = serde_yaml::from_str(&text).unwrap();
        for (k, (key, ..)) in KEYS.iter().enumerate() {
            let mut node = &doc;
            for part in key.split('.') {
                node = &node[part];
            }
            assert_eq!(node.as_f64(), Some(values[k][id]), "run {id}: {key}");
        }
    }
    // A real sweep: its summary's parameter columns are the rule's values, and each metric
    // (the key's batch column at t = 0) shows the value reached the simulation.
    let out = dir.join("out");
    let args: Vec<String> = [
        file.display().to_string(),
        "--out".into(),
        out.display().to_string(),
        "--quiet".into(),
        "--jobs".into(),
        "2".into(),
    ]
    .into();
    let started = std::time::Instant::now();
    sweep::main(&args).unwrap();
    let elapsed = started.elapsed().as_secs_f64();
    let table = std::fs::read_to_string(out.join("summary.csv")).unwrap();
    let mut lines = table.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let mut rows = 0;
    let mut worst_metric: f64 = 0.0;
    for line in lines {
        let cells: Vec<&str> = line.split(',').collect();
        let id: usize = cells[col("run")].parse().unwrap();
        assert_eq!(cells[col("status")], "ok", "{line}");
        for (k, (key, low, high, column, per_unit)) in KEYS.iter().enumerate() {
            let expected = low + (high - low) * reference_unit(SEED, id as u64, k as u64);
            let v: f64 = cells[col(key)].parse().unwrap();
            assert_eq!(v, expected, "summary run {id}: {key}");
            let m: f64 = cells[col(&format!("at_start_{k}"))].parse().unwrap();
            let err = (m - expected * per_unit).abs();
            worst_metric = worst_metric.max(err / per_unit);
            assert!(
                err <= 1e-9 * (1.0 + expected.abs() * per_unit),
                "run {id}: {column} at t = 0 is {m}, {key} drawn {expected}"
            );
        }
        rows += 1;
    }
    assert_eq!(rows, RUNS);
    println!(
        "{RUNS} runs x {} keys equal to the rule; the sweep ran in {elapsed:.1} s; \
         worst t = 0 column error {worst_metric:.2e} (key units)",
        KEYS.len()
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn draws_are_uncorrelated_across_keys_and_runs_and_uniform() {
    let dir = temp("stats");
    let s = Sweep::from_file(&sweep_file(&dir)).unwrap();
    let values = planned(&s);
    let n = RUNS as f64;
    // Independent draws: a sample correlation is about N(0, 1/(n - 1)); 4 sigma (here
    // 0.20) is passed by chance with probability 6e-5 per pair, while keys drawn alike
    // give 1 and a shared draw scaled differently gives 1 too.
    let bound = 4.0 / (n - 1.0).sqrt();
    let mut worst: f64 = 0.0;
    for a in 0..KEYS.len() {
        for b in (a + 1)..KEYS.len() {
            let r = pearson(&values[a], &values[b]);
            worst = worst.max(r.abs());
            assert!(
                r.abs() < bound,
                "{} and {}: correlation {r:.4} across {RUNS} runs (bound {bound:.3})",
                KEYS[a].0,
                KEYS[b].0
            );
        }
        // Run to run (lag 1) within a key.
        let r = pearson(&values[a][..RUNS - 1], &values[a][1..]);
        assert!(
            r.abs() < bound,
            "{}: lag-1 correlation {r:.4} (bound {bound:.3})",
            KEYS[a].0
        );
    }
    // Kolmogorov-Smirnov against uniform on [low, high): the 0.1 % critical value of the
    // statistic is sqrt(ln(2 / 0.001) / 2) / sqrt(n) = 1.949 / sqrt(n) (0.097 here).
    let critical = (f64::ln(2.0 / 0.001) / 2.0).sqrt() / n.sqrt();
    let mut worst_ks: f64 = 0.0;
    for (k, (key, low, high, ..)) in KEYS.iter().enumerate() {
        assert!(values[k].iter().all(|v| (*low..*high).contains(v)), "{key}");
        let d = ks_uniform(&values[k], *low, *high);
        worst_ks = worst_ks.max(d);
        assert!(
            d < critical,
            "{key}: Kolmogorov-Smirnov D = {d:.4} over {RUNS} runs, critical {critical:.4}"
        );
    }
    println!(
        "largest |correlation| between keys {worst:.4} (bound {bound:.3}); \
         largest KS D {worst_ks:.4} (critical {critical:.4})"
    );
    // The test's own KS detects a distribution other than uniform: the squares of the
    // first key's unit draws (density 1 / (2 sqrt(u))).
    let squared: Vec<f64> = values[0]
        .iter()
        .map(|v| ((v - KEYS[0].1) / (KEYS[0].2 - KEYS[0].1)).powi(2))
        .collect();
    assert!(ks_uniform(&squared, 0.0, 1.0) > critical);
    std::fs::remove_dir_all(&dir).ok();
}
