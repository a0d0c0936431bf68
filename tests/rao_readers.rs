//! RAO readers: WAMIT -> Fossen axes equals MSS's own conversion, every shared data set
//! loads with physically sound long-wave and drift values, bad files are refused with
//! file:line and the reason.

// DOF-indexed tables side by side read clearer with indices.
#![allow(clippy::needless_range_loop)]

mod rao_support;

use std::f64::consts::PI;
use std::path::Path;

use rao_support::{hst_c33, raos_dir, repo_config, scratch};
use vessel_sim::config::rao_files::{
    load_vessel_raos_with_text, parse_mss_json, parse_wamit_drift, parse_wamit_excitation,
    read_mss_json, read_wamit_drift, read_wamit_excitation, FirstColumn, VesselWaveConfig,
    WamitScaling,
};
use vessel_sim::config::ConfigError;
use vessel_sim::model::environment::rao::VesselRaos;

fn scaling(rho: f64, g: f64) -> WamitScaling {
    WamitScaling {
        ulen_m: 1.0,
        rho_kg_m3: rho,
        g_mps2: g,
        first_column: FirstColumn::PeriodS,
    }
}

fn load(yaml: &str, base: &Path) -> Result<VesselRaos, ConfigError> {
    let cfg = VesselWaveConfig::from_yaml(yaml, "vessel.yaml")?;
    load_vessel_raos_with_text(&cfg, base, "vessel.yaml", yaml)
}

/// Phase difference wrapped to (-pi, pi].
fn dphase(a: f64, b: f64) -> f64 {
    (a - b + PI).rem_euclid(2.0 * PI) - PI
}

#[test]
fn fpso_wamit_equals_mss_conversion() {
    let dir = raos_dir().join("mss_fpso");
    let s = scaling(1025.0, 9.81);
    let force = read_wamit_excitation(&dir.join("fpso.3"), &s).unwrap();
    let drift = read_wamit_drift(&dir.join("fpso.9"), &s).unwrap();
    // MSS's JSON, read raw here (not through our reader).
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("fpso_mss_vessel.json")).unwrap())
            .unwrap();
    let w: Vec<f64> = serde_json::from_value(json["forceRAO"]["w"].clone()).unwrap();
    let heads: Vec<f64> = serde_json::from_value(json["headings_rad"].clone()).unwrap();
    let amp: Vec<Vec<Vec<f64>>> = serde_json::from_value(json["forceRAO"]["amp"].clone()).unwrap();
    let pha: Vec<Vec<Vec<f64>>> =
        serde_json::from_value(json["forceRAO"]["phase"].clone()).unwrap();
    let damp: Vec<Vec<Vec<f64>>> = serde_json::from_value(json["driftfrc"]["amp"].clone()).unwrap();
    assert_eq!(force.freqs_rad_s.len(), w.len());
    assert_eq!(force.headings_rad.len(), heads.len());
    for (a, b) in force.freqs_rad_s.iter().zip(&w) {
        assert!((a - b).abs() <= 1e-12 * b, "frequency {a} vs {b}");
    }
    for (a, b) in force.headings_rad.iter().zip(&heads) {
        assert!((a - b).abs() <= 1e-9, "heading {a} vs {b}");
    }
    let mut worst_amp: f64 = 0.0;
    let mut worst_phase: f64 = 0.0;
    for d in 0..6 {
        let max = amp[d].iter().flatten().fold(0.0_f64, |m, v| m.max(*v));
        for i in 0..w.len() {
            for j in 0..heads.len() {
                let x = force.at(i, j)[d];
                let (a, p) = (amp[d][i][j], pha[d][i][j]);
                let rel = (x.norm() - a).abs() / a.max(1e-6 * max);
                worst_amp = worst_amp.max(rel);
                if a > 1e-6 * max {
                    worst_phase = worst_phase.max(dphase(x.arg(), p).abs());
                }
            }
        }
    }
    assert!(worst_amp <= 1e-6, "amplitude relative error {worst_amp}");
    assert!(worst_phase <= 1e-6, "phase error {worst_phase} rad");
    // Drift: MSS keeps surge, sway, yaw. Compared on 0..180 deg, the headings WAMIT
    // computed: MSS fills 190..350 deg with the values of beta - 180 deg (sway and yaw
    // negated), not with the mirror image of 360 - beta; our mirror image is checked
    // physically in `mirrored_drift_is_the_mirror_image`.
    let mut worst_drift: f64 = 0.0;
    for (r, dof) in [0usize, 1, 5].iter().enumerate() {
        let max = damp[r]
            .iter()
            .flatten()
            .fold(0.0_f64, |m, v| m.max(v.abs()));
        for i in 0..w.len() {
            for j in 0..=18 {
                let x = drift.at(i, j)[*dof];
                let b = damp[r][i][j];
                worst_drift = worst_drift.max((x - b).abs() / b.abs().max(1e-6 * max));
            }
        }
    }
    assert!(worst_drift <= 1e-6, "drift relative error {worst_drift}");
    println!(
        "FPSO vs MSS: amplitude {worst_amp:e}, phase {worst_phase:e} rad, drift {worst_drift:e}"
    );
}

/// Long waves: the heave excitation tends to the hydrostatic -rho g A_wp (z down: an
/// upward force under the crest), which the .hst gives independently.
fn assert_long_wave_heave(raos: &VesselRaos, c33_n_per_m: f64, tol: f64, name: &str) {
    let f = &raos.force;
    for j in 0..f.headings_rad.len() {
        let x = f.at(0, j)[2];
        assert!(
            (x.re + c33_n_per_m).abs() <= tol * c33_n_per_m && x.im.abs() <= tol * c33_n_per_m,
            "{name}: heave RAO {x} at omega {} beta {}, expected -C33 = {}",
            f.freqs_rad_s[0],
            f.headings_rad[j],
            -c33_n_per_m
        );
    }
}

/// Head sea mean drift pushes the hull astern: surge F2 at beta = pi is negative where it
/// matters (where |F2| is largest) and on balance.
fn assert_head_sea_drift_astern(raos: &VesselRaos, name: &str) {
    let d = raos.drift.as_ref().expect("drift");
    let j = d
        .headings_rad
        .iter()
        .position(|b| (b - PI).abs() < 1e-9)
        .expect("beta = 180 deg");
    // Wavelengths of 20 m and more: shorter ones are below what the panel meshes resolve
    // (the tanker's .9 swings by +-8000 at 1.1..1.6 s periods).
    let omega_max = (2.0 * PI * raos.g_mps2 / 20.0).sqrt();
    let surge: Vec<f64> = (0..d.freqs_rad_s.len())
        .filter(|i| d.freqs_rad_s[*i] <= omega_max)
        .map(|i| d.at(i, j)[0])
        .collect();
    let peak = surge
        .iter()
        .fold(0.0_f64, |m, v| if v.abs() > m.abs() { *v } else { m });
    assert!(
        peak < 0.0,
        "{name}: largest head-sea surge drift {peak} should be < 0"
    );
    assert!(
        surge.iter().sum::<f64>() < 0.0,
        "{name}: head-sea surge drift on balance"
    );
}

#[test]
fn every_shared_data_set_loads() {
    let raos = raos_dir();
    let rg = 1025.0 * 9.81;
    for (folder, stem, g, tol) in [
        ("mss_fpso", "fpso", 9.81, 0.02),
        ("mss_tanker", "tanker", 9.80665, 0.02),
        ("mss_semisub", "semisub", 9.81, 0.05),
    ] {
        let yaml = format!(
            "waves:\n  format: wamit\n  stem: {folder}/{stem}\n  ulen_m: 1.0\n  rho_kg_m3: 1025\n  g_mps2: {g}\n"
        );
        let r = load(&yaml, &raos).unwrap_or_else(|e| panic!("{folder}: {e}"));
        assert_eq!(
            r.force.headings_rad.len(),
            36,
            "{folder}: mirrored to the whole circle"
        );
        let c33 = hst_c33(&raos.join(folder).join(format!("{stem}.hst"))) * 1025.0 * g;
        assert_long_wave_heave(&r, c33, tol, folder);
        assert!(r.drift.is_some(), "{folder}: .9 found from the stem");
        assert_head_sea_drift_astern(&r, folder);
    }
    // The barge: total, Froude-Krylov and scattering parts, far-field drift, both .8 files.
    let c33 = hst_c33(&raos.join("capytaine_barge/barge.hst")) * rg;
    for exc in ["barge.3", "barge.3fk"] {
        for drift in ["barge.8", "barge_bidirectional.8"] {
            let yaml = format!(
                "waves:\n  format: wamit\n  excitation: capytaine_barge/{exc}\n  drift: capytaine_barge/{drift}\n  ulen_m: 1.0\n  rho_kg_m3: 1025.0\n  g_mps2: 9.81\n"
            );
            let r = load(&yaml, &raos).unwrap_or_else(|e| panic!("{exc} {drift}: {e}"));
            assert_eq!(r.force.headings_rad.len(), 12, "0..330 deg kept as is");
            // Lowest omega 0.2 rad/s: e^{-kT} = 0.988 and omega^2 A33 ~ 1 % of C33.
            assert_long_wave_heave(&r, c33, 0.05, exc);
            assert_head_sea_drift_astern(&r, drift);
        }
    }
    // Scattering part alone: small against the total in long waves.
    let sc = read_wamit_excitation(
        &raos.join("capytaine_barge/barge.3sc"),
        &scaling(1025.0, 9.81),
    )
    .unwrap();
    assert!(sc.at(0, 0)[2].norm() < 0.05 * c33);
    // MSS JSON tables (already SI): the FPSO and the supply vessel the product ships.
    for path in [
        raos.join("mss_fpso/fpso_mss_vessel.json"),
        raos.join("mss_supply_veres/supply_mss_vessel.json"),
        repo_config().join("raos/supply_mss_vessel.json"),
    ] {
        let r = read_mss_json(&path).unwrap_or_else(|e| panic!("{e}"));
        let json: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
        let c33 = json["C"][0][2][2].as_f64().unwrap();
        assert_long_wave_heave(&r, c33, 0.03, &path.display().to_string());
        assert_head_sea_drift_astern(&r, &path.display().to_string());
    }
    // Through the vessel-file path of the shipped table.
    let yaml = "waves:\n  format: mss_json\n  file: raos/supply_mss_vessel.json\n";
    let r = load(yaml, &repo_config()).unwrap();
    assert_eq!(r.rho_kg_m3, 1025.0);
}

/// Write `text` to a scratch file and return its path.
fn write(dir: &Path, name: &str, text: &str) -> std::path::PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

fn fpso(name: &str) -> String {
    std::fs::read_to_string(raos_dir().join("mss_fpso").join(name)).unwrap()
}

#[test]
fn wrong_format_files_are_refused_with_line_and_reason() {
    let dir = raos_dir();
    let s = scaling(1025.0, 9.81);
    // An added-mass file as excitation.
    let e = read_wamit_excitation(&dir.join("mss_fpso/fpso.1"), &s)
        .map(|_| ())
        .unwrap_err();
    println!("refused: {e}");
    assert_eq!(e.line, Some(1), "{e}");
    assert!(
        e.message.contains("expected 7") && e.message.contains(".1"),
        "{e}"
    );
    // A drift file as excitation and an excitation file as drift.
    let e = read_wamit_excitation(&dir.join("mss_fpso/fpso.9"), &s)
        .map(|_| ())
        .unwrap_err();
    println!("refused: {e}");
    assert_eq!(e.line, Some(1));
    assert!(e.message.contains(".8/.9"), "{e}");
    let e = read_wamit_drift(&dir.join("mss_fpso/fpso.3"), &s)
        .map(|_| ())
        .unwrap_err();
    println!("refused: {e}");
    assert!(e.line == Some(1) && e.message.contains("expected 8"), "{e}");
    // A JSON given to the WAMIT reader, a WAMIT file given to the JSON reader.
    let e = read_wamit_excitation(&dir.join("mss_fpso/fpso_mss_vessel.json"), &s)
        .map(|_| ())
        .unwrap_err();
    println!("refused: {e}");
    assert!(
        e.line == Some(1) && e.message.contains("not a number"),
        "{e}"
    );
    let e = read_mss_json(&dir.join("mss_fpso/fpso.3"))
        .map(|_| ())
        .unwrap_err();
    println!("refused: {e}");
    assert!(
        e.line == Some(1) && e.message.contains("MSS vessel JSON"),
        "{e}"
    );
    // A truncated JSON.
    let json = std::fs::read_to_string(repo_config().join("raos/supply_mss_vessel.json")).unwrap();
    let tmp = scratch("json");
    let p = write(&tmp, "cut.json", &json[..json.len() / 2]);
    let e = read_mss_json(&p).map(|_| ()).unwrap_err();
    println!("refused: {e}");
    assert!(e.line.is_some() && e.message.contains("EOF"), "{e}");
    // A JSON with the right syntax but a missing table: the key path is named.
    let p = write(
        &tmp,
        "bad.json",
        "{\n \"main\": {\"rho\": 1025, \"g\": 9.81},\n \"headings_rad\": [0]\n}\n",
    );
    let e = read_mss_json(&p).map(|_| ()).unwrap_err();
    println!("refused: {e}");
    assert!(e.message.contains("forceRAO"), "{e}");
    // Ragged JSON table.
    let p = write(
        &tmp,
        "ragged.json",
        "{\"main\": {\"rho\": 1025, \"g\": 9.81}, \"headings_rad\": [0, 1],\n\"forceRAO\": {\"w\": [0.5],\n \"amp\": [[[1, 2]], [[1, 2]], [[1, 2]], [[1]], [[1, 2]], [[1, 2]]],\n \"phase\": [[[0, 0]], [[0, 0]], [[0, 0]], [[0, 0]], [[0, 0]], [[0, 0]]]}}\n",
    );
    let e = read_mss_json(&p).map(|_| ()).unwrap_err();
    println!("refused: {e}");
    assert!(
        e.message.contains("forceRAO.amp[3][0]") && e.line == Some(2),
        "{e}"
    );
}

#[test]
fn truncated_and_garbled_files_are_refused_with_line() {
    let tmp = scratch("trunc");
    let s = scaling(1025.0, 9.81);
    let text = fpso("fpso.3");
    let lines: Vec<&str> = text.lines().collect();
    let n = lines.len();
    // Rows missing at the end.
    let p = write(&tmp, "short.3", &(lines[..n - 3].join("\n") + "\n"));
    let e = read_wamit_excitation(&p, &s).map(|_| ()).unwrap_err();
    println!("refused: {e}");
    assert_eq!(e.line, Some(n - 3), "{e}");
    assert!(e.message.contains("truncated"), "{e}");
    // The last line cut in the middle.
    let last = lines[n - 1];
    let cut = lines[..n - 1].join("\n") + "\n" + &last[..40];
    let p = write(&tmp, "cut.3", &cut);
    let e = read_wamit_excitation(&p, &s).map(|_| ()).unwrap_err();
    println!("refused: {e}");
    assert_eq!(e.line, Some(n), "{e}");
    assert!(e.message.contains("truncated"), "{e}");
    // A garbled number.
    let mut g: Vec<String> = lines.iter().map(|l| l.to_string()).collect();
    g[99] = g[99].replacen("E+", "X+", 1);
    let p = write(&tmp, "garbled.3", &(g.join("\n") + "\n"));
    let e = read_wamit_excitation(&p, &s).map(|_| ()).unwrap_err();
    println!("refused: {e}");
    assert_eq!(e.line, Some(100), "{e}");
    assert!(e.message.contains("not a number"), "{e}");
    // A digit changed: Mod no longer agrees with Re, Im.
    let mut g: Vec<String> = lines.iter().map(|l| l.to_string()).collect();
    let cols: Vec<&str> = lines[200].split_whitespace().collect();
    let changed = format!(
        "  {}  {}  {}  9.999999E+05  {}  {}  {}",
        cols[0], cols[1], cols[2], cols[4], cols[5], cols[6]
    );
    g[200] = changed;
    let p = write(&tmp, "digit.3", &(g.join("\n") + "\n"));
    let e = read_wamit_excitation(&p, &s).map(|_| ()).unwrap_err();
    println!("refused: {e}");
    assert!(e.line == Some(201) && e.key_path == "Mod", "{e}");
    // A drift file with a garbled mode index.
    let d = fpso("fpso.9");
    let mut dl: Vec<String> = d.lines().map(|l| l.to_string()).collect();
    let mut f: Vec<&str> = dl[10].split_whitespace().collect();
    f[3] = "7";
    dl[10] = f.join("  ");
    let p = write(&tmp, "mode.9", &(dl.join("\n") + "\n"));
    let e = read_wamit_drift(&p, &s).map(|_| ()).unwrap_err();
    println!("refused: {e}");
    assert!(e.line == Some(11) && e.key_path == "I", "{e}");
}

#[test]
fn heading_tables_with_gaps_are_refused() {
    let tmp = scratch("gaps");
    let s = scaling(1025.0, 9.81);
    let text = fpso("fpso.3");
    let beta = |l: &str| l.split_whitespace().nth(1).unwrap().parse::<f64>().unwrap();
    let per = |l: &str| l.split_whitespace().next().unwrap().to_string();
    let lines: Vec<&str> = text.lines().collect();
    // One heading missing for one period in the middle of the file.
    let target = per(lines[6 * 19 * 20]);
    let kept: Vec<&str> = lines
        .iter()
        .copied()
        .filter(|l| !(per(l) == target && beta(l) == 40.0))
        .collect();
    let p = write(&tmp, "hole.3", &(kept.join("\n") + "\n"));
    let e = read_wamit_excitation(&p, &s).map(|_| ()).unwrap_err();
    println!("refused: {e}");
    assert!(
        e.message.contains("gaps") && e.message.contains("40"),
        "{e}"
    );
    let line = e.line.expect("a line");
    assert_eq!(
        per(kept[line - 1]),
        target,
        "{e}: the line is in the period with the hole"
    );
    // Headings 0..90 deg only: neither a half circle nor the whole one.
    let kept: Vec<&str> = lines.iter().copied().filter(|l| beta(l) <= 90.0).collect();
    let p = write(&tmp, "quarter.3", &(kept.join("\n") + "\n"));
    let e = read_wamit_excitation(&p, &s).map(|_| ()).unwrap_err();
    println!("refused: {e}");
    assert!(e.message.contains("gap of"), "{e}");
    // Through the vessel file: the data file's line and the key that named it.
    let yaml = "waves:\n  format: wamit\n  excitation: hole.3\n  ulen_m: 1\n  rho_kg_m3: 1025\n  g_mps2: 9.81\n";
    let e = load(yaml, &tmp).map(|_| ()).unwrap_err();
    println!("refused: {e}");
    assert!(e.file.ends_with("hole.3") && e.line.is_some(), "{e}");
    assert_eq!(e.key_path, "waves.excitation");
    assert!(e.to_string().contains("vessel.yaml"), "{e}");
}

#[test]
fn bad_waves_sections_are_refused_with_line_and_key() {
    let base = raos_dir();
    // Unknown key.
    let yaml = "name: x\nwaves:\n  format: mss_json\n  fiel: a.json\n";
    let e = VesselWaveConfig::from_yaml(yaml, "v.yaml")
        .map(|_| ())
        .unwrap_err();
    println!("refused: {e}");
    assert_eq!(e.line, Some(4), "{e}");
    assert!(e.message.contains("fiel"), "{e}");
    // Unknown format.
    let yaml = "waves:\n  format: nemoh\n";
    let e = VesselWaveConfig::from_yaml(yaml, "v.yaml")
        .map(|_| ())
        .unwrap_err();
    println!("refused: {e}");
    assert_eq!(e.line, Some(2), "{e}");
    assert!(e.message.contains("nemoh"), "{e}");
    // A key of another format.
    let yaml = "waves:\n  format: mss_json\n  file: a.json\n  ulen_m: 1.0\n";
    let e = load(yaml, &base).map(|_| ()).unwrap_err();
    println!("refused: {e}");
    assert!(e.line == Some(4) && e.key_path == "waves.ulen_m", "{e}");
    // Missing rho for WAMIT.
    let yaml = "waves:\n  format: wamit\n  stem: mss_fpso/fpso\n  ulen_m: 1.0\n  g_mps2: 9.81\n";
    let e = load(yaml, &base).map(|_| ()).unwrap_err();
    println!("refused: {e}");
    assert!(
        e.key_path == "waves.rho_kg_m3" && e.message.contains("required"),
        "{e}"
    );
    // Stem and excitation both.
    let yaml = "waves:\n  format: wamit\n  stem: mss_fpso/fpso\n  excitation: mss_fpso/fpso.3\n  ulen_m: 1\n  rho_kg_m3: 1025\n  g_mps2: 9.81\n";
    let e = load(yaml, &base).map(|_| ()).unwrap_err();
    println!("refused: {e}");
    assert_eq!(e.line, Some(4), "{e}");
    // A file that does not exist.
    let yaml = "waves:\n  format: mss_json\n  file: nowhere.json\n";
    let e = load(yaml, &base).map(|_| ()).unwrap_err();
    println!("refused: {e}");
    assert!(
        e.message.contains("cannot read") && e.key_path == "waves.file",
        "{e}"
    );
    // A negative pontoon beam: its line and key path.
    let yaml = "waves:\n  format: froude_krylov_pontoons\n  rho_kg_m3: 1025\n  g_mps2: 9.81\n  pontoons:\n    - length_m: 2\n      beam_m: 0.2\n      draft_m: 0.1\n      x_m: 0\n      y_m: -0.4\n    - length_m: 2\n      beam_m: -0.2\n      draft_m: 0.1\n      x_m: 0\n      y_m: 0.4\n";
    let e = load(yaml, &base).map(|_| ()).unwrap_err();
    println!("refused: {e}");
    assert_eq!(e.key_path, "waves.pontoons[1].beam_m");
    assert_eq!(e.line, Some(12), "{e}");
    // A wrong type inside a pontoon: serde's path and line.
    let yaml = "waves:\n  format: froude_krylov_pontoons\n  pontoons:\n    - {length_m: 2, beam_m: wide, draft_m: 0.1, x_m: 0, y_m: 0}\n";
    let e = VesselWaveConfig::from_yaml(yaml, "v.yaml")
        .map(|_| ())
        .unwrap_err();
    println!("refused: {e}");
    assert!(
        e.key_path.contains("pontoons[0].beam_m") && e.line == Some(4),
        "{e}"
    );
}

/// A 0..180 deg table completed for a symmetric hull: the drift at -beta is the mirror image
/// of the drift at beta (surge equal, sway and yaw opposite), and a nearly head sea from
/// either side drifts the hull astern.
#[test]
fn mirrored_drift_is_the_mirror_image() {
    let dir = raos_dir().join("mss_fpso");
    let d = read_wamit_drift(&dir.join("fpso.9"), &scaling(1025.0, 9.81)).unwrap();
    let nh = d.headings_rad.len();
    for i in 0..d.freqs_rad_s.len() {
        for j in 1..nh / 2 {
            let (a, b) = (d.at(i, j), d.at(i, nh - j));
            for (k, s) in [
                (0usize, 1.0),
                (1, -1.0),
                (2, 1.0),
                (3, -1.0),
                (4, 1.0),
                (5, -1.0),
            ] {
                assert!((a[k] - s * b[k]).abs() <= 1e-12 * a[k].abs().max(1.0));
            }
        }
    }
    // Beam sea from port (waves travelling to starboard, beta = 90 deg): pushed to starboard.
    let w_peak = 0.6;
    let f = d.interpolate(w_peak, PI / 2.0);
    assert!(f[1] > 0.0, "beam sea sway drift {f:?}");
    let f = d.interpolate(w_peak, 1.5 * PI);
    assert!(f[1] < 0.0, "beam sea from starboard {f:?}");
    for beta_deg in [170.0_f64, 190.0] {
        let f = d.interpolate(w_peak, beta_deg.to_radians());
        assert!(f[0] < 0.0, "{beta_deg} deg: surge drift {}", f[0]);
    }
}

/// WAMIT 7 variants: a title line (NUMHDR = 1), frequency instead of period in the first
/// column (IPEROUT = 2), and ULEN != 1 (forces scale with L^2, moments L^3; drift L, L^2).
#[test]
fn header_frequency_column_and_length_scale() {
    let tmp = scratch("variants");
    let s = scaling(1025.0, 9.81);
    let base = read_wamit_excitation(&raos_dir().join("mss_fpso/fpso.3"), &s).unwrap();
    let text = fpso("fpso.3");
    // Title line.
    let p = write(
        &tmp,
        "hdr.3",
        &format!("WAMIT Numeric Output -- Filename  fpso.3   27-Mar-2025 18:00:03\n{text}"),
    );
    assert_eq!(read_wamit_excitation(&p, &s).unwrap(), base);
    // omega in the first column.
    let omega_text: String = text
        .lines()
        .map(|l| {
            let mut f: Vec<String> = l.split_whitespace().map(String::from).collect();
            f[0] = format!("{:.15e}", 2.0 * PI / f[0].parse::<f64>().unwrap());
            f.join(" ") + "\n"
        })
        .collect();
    let p = write(&tmp, "omega.3", &omega_text);
    let s_omega = WamitScaling {
        first_column: FirstColumn::OmegaRadS,
        ..s
    };
    let t = read_wamit_excitation(&p, &s_omega).unwrap();
    for (a, b) in t.freqs_rad_s.iter().zip(&base.freqs_rad_s) {
        assert!((a - b).abs() < 1e-12 * b);
    }
    assert_eq!(t.values, base.values);
    // Length scale.
    let s2 = WamitScaling { ulen_m: 2.0, ..s };
    let t = read_wamit_excitation(&raos_dir().join("mss_fpso/fpso.3"), &s2).unwrap();
    for (x2, x1) in t.values.iter().zip(&base.values) {
        for d in 0..6 {
            let f = if d < 3 { 4.0 } else { 8.0 };
            assert!((x2[d] - x1[d] * f).norm() <= 1e-12 * x2[d].norm().max(1e-9));
        }
    }
    let d1 = read_wamit_drift(&raos_dir().join("mss_fpso/fpso.9"), &s).unwrap();
    let d2 = read_wamit_drift(&raos_dir().join("mss_fpso/fpso.9"), &s2).unwrap();
    for (x2, x1) in d2.values.iter().zip(&d1.values) {
        for d in 0..6 {
            let f = if d < 3 { 2.0 } else { 4.0 };
            assert!((x2[d] - x1[d] * f).abs() <= 1e-12 * x2[d].abs().max(1e-9));
        }
    }
    // A period of zero (the omega = infinity row of a .1) is refused.
    let bad = text.replacen("0.105000E+01", "0.000000E+00", 1);
    let p = write(&tmp, "zero.3", &bad);
    let e = read_wamit_excitation(&p, &s).map(|_| ()).unwrap_err();
    println!("refused: {e}");
    assert!(e.line == Some(1) && e.key_path == "PER", "{e}");
}

/// With a stem, the run's .cfg decides the first column: IPERIO=1 (all MSS runs) is the
/// period; a nondimensional-wavenumber column is refused at its line.
#[test]
fn wamit_cfg_decides_the_first_column() {
    let tmp = scratch("cfg");
    for ext in ["3", "9"] {
        std::fs::copy(
            raos_dir().join(format!("mss_fpso/fpso.{ext}")),
            tmp.join(format!("run.{ext}")),
        )
        .unwrap();
    }
    let yaml =
        "waves:\n  format: wamit\n  stem: run\n  ulen_m: 1\n  rho_kg_m3: 1025\n  g_mps2: 9.81\n";
    write(&tmp, "run.cfg", "ILOWHI=1\nIPERIO=1\n");
    let r = load(yaml, &tmp).unwrap();
    assert!((r.force.freqs_rad_s[0] - 2.0 * PI / 163.88).abs() < 1e-9);
    write(&tmp, "run.cfg", "ILOWHI=1\nIPERIN=1\nIPEROUT=3\n");
    let e = load(yaml, &tmp).map(|_| ()).unwrap_err();
    println!("refused: {e}");
    assert!(e.line == Some(3) && e.key_path == "IPEROUT", "{e}");
    // The vessel file may not contradict the .cfg.
    write(&tmp, "run.cfg", "IPERIO=1\n");
    let yaml2 = format!("{yaml}  first_column: omega_rad_s\n");
    let e = load(&yaml2, &tmp).map(|_| ()).unwrap_err();
    println!("refused: {e}");
    assert!(
        e.key_path == "waves.first_column" && e.line == Some(7),
        "{e}"
    );
}

/// The in-memory parsers (what the fuzz targets call) read the same tables as the file
/// readers, and their errors name the file they are given, with the line.
#[test]
fn parsing_text_equals_reading_the_file() {
    let dir = raos_dir().join("mss_fpso");
    let s = scaling(1025.0, 9.81);
    let text3 = fpso("fpso.3");
    assert_eq!(
        parse_wamit_excitation(&text3, "fpso.3", &s).unwrap(),
        read_wamit_excitation(&dir.join("fpso.3"), &s).unwrap()
    );
    assert_eq!(
        parse_wamit_drift(&fpso("fpso.9"), "fpso.9", &s).unwrap(),
        read_wamit_drift(&dir.join("fpso.9"), &s).unwrap()
    );
    let json_path = dir.join("fpso_mss_vessel.json");
    let name = json_path.display().to_string();
    let from_text = parse_mss_json(&std::fs::read_to_string(&json_path).unwrap(), &name).unwrap();
    let from_file = read_mss_json(&json_path).unwrap();
    assert_eq!(from_text.force, from_file.force);
    assert_eq!(from_text.drift, from_file.drift);
    assert_eq!(from_text.source, from_file.source);
    let garbled = text3.replacen("0.105000E+01", "0.10x000E+01", 1);
    let e = parse_wamit_excitation(&garbled, "in-memory.3", &s).unwrap_err();
    assert!(e.file == "in-memory.3" && e.line == Some(1), "{e}");
    let e = parse_mss_json(
        "{\"main\": {\"rho\": 1025.0,\n \"g\": -9.81}}",
        "in-memory.json",
    )
    .unwrap_err();
    assert!(e.file == "in-memory.json" && e.line == Some(2), "{e}");
}
