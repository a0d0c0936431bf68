//! Fossen/MSS vessel tables as JSON (`*_mss_vessel.json`: MSS's `vessel` struct, velocity
//! index 0): already SI and in Fossen axes, beta = 0 following and pi head sea, phases in
//! radians; drift in N/m^2 (no rho g to apply).

use std::path::Path;

use serde::Deserialize;

use crate::config::ConfigError;
use crate::model::environment::rao::{Complex, RaoTable, VesselRaos, DOF};

#[derive(Deserialize)]
struct MssMain {
    rho: f64,
    g: f64,
}

#[derive(Deserialize)]
struct MssForceRao {
    w: Vec<f64>,
    /// [dof][freq][heading]
    amp: Vec<Vec<Vec<f64>>>,
    phase: Vec<Vec<Vec<f64>>>,
}

#[derive(Deserialize)]
struct MssDrift {
    #[serde(default)]
    w: Option<Vec<f64>>,
    /// [3 or 6][freq][heading]: rows 0, 1, 2 = surge, sway, yaw (MSS), others zero
    amp: Vec<Vec<Vec<f64>>>,
}

#[derive(Deserialize)]
struct MssVessel {
    main: MssMain,
    headings_rad: Vec<f64>,
    #[serde(rename = "forceRAO")]
    force_rao: MssForceRao,
    #[serde(default)]
    driftfrc: Option<MssDrift>,
}

/// The 1-based line of the first `"name"` key in JSON text (for errors after parsing).
fn json_line(text: &str, name: &str) -> Option<usize> {
    let pat = format!("\"{name}\"");
    text.find(&pat)
        .map(|pos| text[..pos].bytes().filter(|b| *b == b'\n').count() + 1)
}

/// Check a [dof][freq][heading] array's shape.
fn check_shape(
    a: &[Vec<Vec<f64>>],
    ndof: &[usize],
    nf: usize,
    nh: usize,
    path: &str,
) -> Result<(), String> {
    if !ndof.contains(&a.len()) {
        return Err(format!("{path}: {} DOF rows, expected {:?}", a.len(), ndof));
    }
    for (d, rows) in a.iter().enumerate() {
        if rows.len() != nf {
            return Err(format!(
                "{path}[{d}]: {} frequency rows, expected {nf} (one per frequency of w)",
                rows.len()
            ));
        }
        for (i, r) in rows.iter().enumerate() {
            if r.len() != nh {
                return Err(format!(
                    "{path}[{d}][{i}]: {} values, expected {nh} (one per heading of headings_rad)",
                    r.len()
                ));
            }
        }
    }
    Ok(())
}

fn table<T: crate::model::environment::rao::TableValue>(
    freqs: Vec<f64>,
    heads: Vec<f64>,
    values: Vec<[T; DOF]>,
) -> Result<RaoTable<T>, String> {
    let nh = heads.len();
    let half = heads[0].abs() < 1e-9
        && (heads[nh - 1] - std::f64::consts::PI).abs() < 1e-6
        && heads.iter().all(|b| *b <= std::f64::consts::PI + 1e-6);
    if half {
        RaoTable::mirrored_half_circle(freqs, heads, values)
    } else {
        RaoTable::new(freqs, heads, values)
    }
}

/// Read an MSS vessel JSON (forceRAO, driftfrc, main.rho/g, headings_rad).
pub fn read_mss_json(path: &Path) -> Result<VesselRaos, ConfigError> {
    let file = path.display().to_string();
    let text = crate::config::embedded::read_to_string(path)
        .map_err(|e| ConfigError::new(&file, None, "", format!("cannot read: {e}")))?;
    parse_mss_json(&text, &file)
}

/// As `read_mss_json`, from the file's `text`; `file` names it in errors and is the
/// tables' `source`.
pub fn parse_mss_json(text: &str, file: &str) -> Result<VesselRaos, ConfigError> {
    let de = &mut serde_json::Deserializer::from_str(text);
    let v: MssVessel = serde_path_to_error::deserialize(de).map_err(|e| {
        let line = e.inner().line();
        let path = e.path().to_string();
        ConfigError::new(
            file,
            (line > 0).then_some(line),
            if path == "." { "" } else { &path },
            format!(
                "{} (expected an MSS vessel JSON with main.rho, main.g, headings_rad, \
                 forceRAO.w/amp/phase and optionally driftfrc.w/amp)",
                e.inner()
            ),
        )
    })?;
    let err = |key: &str, m: String| ConfigError::new(file, json_line(text, key), key, m);
    for (k, x) in [("main.rho", v.main.rho), ("main.g", v.main.g)] {
        if !(x.is_finite() && x > 0.0) {
            return Err(err(k, format!("{x} must be a positive number")));
        }
    }
    let heads = v.headings_rad;
    if heads.is_empty() {
        return Err(err("headings_rad", "no headings".into()));
    }
    let f = &v.force_rao;
    let (nf, nh) = (f.w.len(), heads.len());
    check_shape(&f.amp, &[DOF], nf, nh, "forceRAO.amp").map_err(|m| err("forceRAO", m))?;
    check_shape(&f.phase, &[DOF], nf, nh, "forceRAO.phase").map_err(|m| err("forceRAO", m))?;
    let mut values = Vec::with_capacity(nf * nh);
    for i in 0..nf {
        for j in 0..nh {
            values.push(std::array::from_fn(|d| {
                Complex::from_polar(f.amp[d][i][j], f.phase[d][i][j])
            }));
        }
    }
    let force = table(f.w.clone(), heads.clone(), values)
        .map_err(|m| err("forceRAO", format!("forceRAO: {m}")))?;
    let drift = match &v.driftfrc {
        None => None,
        Some(d) => {
            let w = d.w.clone().unwrap_or_else(|| f.w.clone());
            check_shape(&d.amp, &[3, DOF], w.len(), nh, "driftfrc.amp")
                .map_err(|m| err("driftfrc", m))?;
            // MSS keeps surge, sway, yaw in the first three rows (veres2vessel pads six
            // rows with zeros): more non-zero rows would be ambiguous.
            if let Some(r) =
                (3..d.amp.len()).find(|r| d.amp[*r].iter().flatten().any(|v| *v != 0.0))
            {
                return Err(err(
                    "driftfrc",
                    format!(
                        "driftfrc.amp[{r}] is not zero: MSS drift tables hold surge, sway, yaw \
                         in rows 0..2 and nothing else"
                    ),
                ));
            }
            let dofs: &[usize] = &[0, 1, 5];
            let mut values = Vec::with_capacity(w.len() * nh);
            for i in 0..w.len() {
                for j in 0..nh {
                    let mut x = [0.0; DOF];
                    for (r, &dof) in dofs.iter().enumerate() {
                        x[dof] = d.amp[r][i][j];
                    }
                    values.push(x);
                }
            }
            Some(table(w, heads, values).map_err(|m| err("driftfrc", format!("driftfrc: {m}")))?)
        }
    };
    Ok(VesselRaos {
        source: file.to_string(),
        rho_kg_m3: v.main.rho,
        g_mps2: v.main.g,
        force,
        drift,
    })
}
