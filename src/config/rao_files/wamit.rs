//! WAMIT numeric output: `.2`/`.3` (and `.3fk`, `.3sc`) first-order excitation, `.8`/`.9`
//! mean drift. Nondimensional (rho, g, ULEN), period column, degrees, e^{+i omega t},
//! WAMIT axes (x forward, y port, z up, beta counter-clockwise from +x) -> SI Fossen axes.
//! The format as read here is described in docs/wamit-format.md.

use std::collections::HashMap;
use std::f64::consts::TAU;
use std::path::Path;

use serde::Deserialize;

use crate::config::ConfigError;
use crate::model::environment::rao::{Complex, RaoTable, TableValue, DOF, MIRROR_Y_SIGN};

/// WAMIT axes -> Fossen axes: y and z flip, so sway, heave, pitch, yaw change sign.
pub const WAMIT_TO_FOSSEN_SIGN: [f64; DOF] = [1.0, -1.0, -1.0, 1.0, -1.0, -1.0];

/// What the first column of the WAMIT files holds (WAMIT 6 IPERIO, WAMIT 7 IPEROUT).
#[derive(Clone, Copy, Debug, Default, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum FirstColumn {
    /// Wave period in seconds (IPERIO/IPEROUT = 1, WAMIT's default).
    #[default]
    PeriodS,
    /// Radian frequency in rad/s (IPEROUT = 2).
    OmegaRadS,
}

impl FirstColumn {
    /// The name used in vessel files.
    pub fn as_str(self) -> &'static str {
        match self {
            FirstColumn::PeriodS => "period_s",
            FirstColumn::OmegaRadS => "omega_rad_s",
        }
    }
}

/// How to make a WAMIT file dimensional.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WamitScaling {
    /// WAMIT's length scale ULEN (first number on line 2 of the `.gdf`), m.
    pub ulen_m: f64,
    pub rho_kg_m3: f64,
    pub g_mps2: f64,
    pub first_column: FirstColumn,
}

impl WamitScaling {
    /// rho g L^m per DOF for excitation (m = 2 forces, 3 moments).
    fn excitation(&self) -> [f64; DOF] {
        let rg = self.rho_kg_m3 * self.g_mps2;
        let l = self.ulen_m;
        [1, 1, 1, 2, 2, 2].map(|p| rg * l * l * l.powi(p - 1))
    }
    /// rho g L^k per DOF for mean drift (k = 1 forces, 2 moments).
    fn drift(&self) -> [f64; DOF] {
        let rg = self.rho_kg_m3 * self.g_mps2;
        let l = self.ulen_m;
        [1, 1, 1, 2, 2, 2].map(|p| rg * l.powi(p))
    }
    fn check(&self, file: &str) -> Result<(), ConfigError> {
        for (name, v) in [
            ("ulen_m", self.ulen_m),
            ("rho_kg_m3", self.rho_kg_m3),
            ("g_mps2", self.g_mps2),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(ConfigError::new(
                    file,
                    None,
                    name,
                    format!("{v} must be a positive number"),
                ));
            }
        }
        Ok(())
    }
}

/// What each column count means, to name the file a user gave by mistake.
fn guess_kind(columns: usize) -> &'static str {
    match columns {
        3 => "a .hst hydrostatics file (I J C)",
        4 | 5 => "a .1 added-mass/damping file (PER I J A B)",
        7 => "a .2/.3/.4 file (PER BETA I Mod Pha Re Im)",
        8 => "a .8/.9 mean-drift file (PER BETA1 BETA2 I Mod Pha Re Im)",
        _ => "no WAMIT numeric file",
    }
}

/// One numeric row: its 1-based line and its columns.
struct Row {
    line: usize,
    cols: Vec<f64>,
}

/// Read whitespace-separated numeric rows with exactly `ncols` columns. One leading
/// title line (WAMIT 7 NUMHDR = 1, it starts with "WAMIT") is skipped.
fn read_rows(
    text: &str,
    file: &str,
    ncols: usize,
    names: &[&str],
    expected: &str,
) -> Result<Vec<Row>, ConfigError> {
    let mut rows = Vec::new();
    for (n, raw) in text.lines().enumerate() {
        let line = n + 1;
        let t = raw.trim();
        if t.is_empty() {
            continue;
        }
        if rows.is_empty() && line == 1 && t.to_ascii_uppercase().starts_with("WAMIT") {
            continue;
        }
        let fields: Vec<&str> = t.split_whitespace().collect();
        let mut cols = Vec::with_capacity(fields.len());
        for (c, f) in fields.iter().enumerate() {
            // Fortran may write 1.0D+01.
            match f.replace(['D', 'd'], "E").parse::<f64>() {
                Ok(v) if v.is_finite() => cols.push(v),
                _ => {
                    let col = names.get(c).copied().unwrap_or("extra column");
                    return Err(ConfigError::new(
                        file,
                        Some(line),
                        col,
                        format!(
                            "column {} `{f}` is not a number; expected {expected} \
                             (a garbled line, or not a WAMIT numeric file)",
                            c + 1
                        ),
                    ));
                }
            }
        }
        if cols.len() != ncols {
            let hint = if cols.len() < ncols && n + 1 == text.lines().count() {
                " (the last line is cut short: truncated file?)".to_string()
            } else {
                format!(
                    "; a row of {} columns looks like {}",
                    cols.len(),
                    guess_kind(cols.len())
                )
            };
            return Err(ConfigError::new(
                file,
                Some(line),
                "",
                format!("{} columns, expected {ncols}: {expected}{hint}", cols.len()),
            ));
        }
        rows.push(Row { line, cols });
    }
    if rows.is_empty() {
        return Err(ConfigError::new(
            file,
            None,
            "",
            format!("no data rows; expected {expected}"),
        ));
    }
    Ok(rows)
}

/// The text of a data file, or an error naming it.
fn read_text(path: &Path) -> Result<(String, String), ConfigError> {
    let file = path.display().to_string();
    let text = std::fs::read_to_string(path)
        .map_err(|e| ConfigError::new(&file, None, "", format!("cannot read: {e}")))?;
    Ok((file, text))
}

/// Rows gathered on a (period, heading, mode) grid, checked complete.
struct Grid<T> {
    /// rad/s, ascending.
    freqs: Vec<f64>,
    /// WAMIT beta, deg, in [0, 360), ascending.
    headings_deg: Vec<f64>,
    /// [i_freq * n_head + i_head][mode - 1], zero where the mode is absent from the file.
    values: Vec<[T; DOF]>,
}

fn key(v: f64) -> u64 {
    // Equal text gives equal bits; -0.0 and 0.0 are one heading.
    (v + 0.0).to_bits()
}

/// Assemble rows (line, first column, beta, mode 1..6, value) into a complete grid.
fn assemble<T: TableValue>(
    file: &str,
    rows: &[(usize, f64, f64, usize, T)],
    first_column: FirstColumn,
    last_line: usize,
) -> Result<Grid<T>, ConfigError> {
    let mut pers: Vec<f64> = Vec::new();
    let mut per_idx: HashMap<u64, usize> = HashMap::new();
    let mut heads: Vec<f64> = Vec::new();
    let mut head_idx: HashMap<u64, usize> = HashMap::new();
    let mut modes = [false; DOF];
    for &(line, per, beta, mode, _) in rows {
        if per.is_nan() || per <= 0.0 {
            return Err(ConfigError::new(
                file,
                Some(line),
                "PER",
                format!(
                    "{per}: only the .1 file has the PER = -1 (omega = 0) and 0 (omega = inf) \
                     rows; expected a positive period or frequency"
                ),
            ));
        }
        per_idx.entry(key(per)).or_insert_with(|| {
            pers.push(per);
            pers.len() - 1
        });
        let b = beta.rem_euclid(360.0);
        let b = if (360.0 - b) < 1e-9 { 0.0 } else { b };
        head_idx.entry(key(b)).or_insert_with(|| {
            heads.push(b);
            heads.len() - 1
        });
        modes[mode - 1] = true;
    }
    let (np, nh) = (pers.len(), heads.len());
    let mut cells: Vec<[Option<T>; DOF]> = vec![[None; DOF]; np * nh];
    let mut last_line_of_per = vec![0usize; np];
    for &(line, per, beta, mode, v) in rows {
        let b = beta.rem_euclid(360.0);
        let b = if (360.0 - b) < 1e-9 { 0.0 } else { b };
        let (p, h) = (per_idx[&key(per)], head_idx[&key(b)]);
        last_line_of_per[p] = last_line_of_per[p].max(line);
        let cell = &mut cells[p * nh + h][mode - 1];
        if cell.is_some() {
            return Err(ConfigError::new(
                file,
                Some(line),
                "",
                format!("a second row for PER {per}, BETA {beta} deg, mode {mode}"),
            ));
        }
        *cell = Some(v);
    }
    for p in 0..np {
        for h in 0..nh {
            for m in 0..DOF {
                if modes[m] && cells[p * nh + h][m].is_none() {
                    let line = last_line_of_per[p];
                    let why = if line == last_line {
                        "the file ends before it: truncated file?"
                    } else {
                        "the heading table has gaps (every period needs every heading and mode)"
                    };
                    return Err(ConfigError::new(
                        file,
                        Some(line),
                        "BETA",
                        format!(
                            "no row for PER {}, BETA {} deg, mode {}: {why}",
                            pers[p],
                            heads[h],
                            m + 1
                        ),
                    ));
                }
            }
        }
    }
    // Frequencies ascending, headings ascending.
    let omega = |per: f64| match first_column {
        FirstColumn::PeriodS => TAU / per,
        FirstColumn::OmegaRadS => per,
    };
    let mut p_order: Vec<usize> = (0..np).collect();
    p_order.sort_by(|a, b| omega(pers[*a]).total_cmp(&omega(pers[*b])));
    let mut h_order: Vec<usize> = (0..nh).collect();
    h_order.sort_by(|a, b| heads[*a].total_cmp(&heads[*b]));
    let mut values = Vec::with_capacity(np * nh);
    for &p in &p_order {
        for &h in &h_order {
            values.push(cells[p * nh + h].map(|c| c.unwrap_or_default()));
        }
    }
    Ok(Grid {
        freqs: p_order.iter().map(|&p| omega(pers[p])).collect(),
        headings_deg: h_order.iter().map(|&h| heads[h]).collect(),
        values,
    })
}

/// WAMIT grid (WAMIT beta, WAMIT axes) -> Fossen table. A table on 0..180 deg only is
/// mirrored (port/starboard-symmetric hull, as WAMIT's ISY = 1 runs are).
fn to_fossen<T: TableValue>(
    file: &str,
    grid: Grid<T>,
    scale: [f64; DOF],
) -> Result<RaoTable<T>, ConfigError> {
    let nh = grid.headings_deg.len();
    let half = grid.headings_deg[0] == 0.0
        && (grid.headings_deg[nh - 1] - 180.0).abs() < 1e-9
        && grid.headings_deg.iter().all(|b| *b <= 180.0 + 1e-9);
    let err = |m: String| ConfigError::new(file, None, "BETA", m);
    if half {
        // Fossen beta measures the other way round: the WAMIT value at beta is the
        // Fossen value at -beta; its mirror image is the Fossen value at +beta.
        let sign: [f64; DOF] =
            std::array::from_fn(|d| WAMIT_TO_FOSSEN_SIGN[d] * MIRROR_Y_SIGN[d] * scale[d]);
        let values = grid
            .values
            .iter()
            .map(|v| std::array::from_fn(|d| v[d] * sign[d]))
            .collect();
        let heads = grid.headings_deg.iter().map(|b| b.to_radians()).collect();
        RaoTable::mirrored_half_circle(grid.freqs, heads, values).map_err(err)
    } else {
        let sign: [f64; DOF] = std::array::from_fn(|d| WAMIT_TO_FOSSEN_SIGN[d] * scale[d]);
        // Fossen beta = -WAMIT beta: reverse the order (0 stays first).
        let mut order: Vec<usize> = (0..nh).collect();
        let fossen = |b: f64| if b == 0.0 { 0.0 } else { 360.0 - b };
        order.sort_by(|a, b| {
            fossen(grid.headings_deg[*a]).total_cmp(&fossen(grid.headings_deg[*b]))
        });
        let nf = grid.freqs.len();
        let mut values = Vec::with_capacity(nf * nh);
        for i in 0..nf {
            for &h in &order {
                let v = grid.values[i * nh + h];
                values.push(std::array::from_fn(|d| v[d] * sign[d]));
            }
        }
        let heads = order
            .iter()
            .map(|&h| fossen(grid.headings_deg[h]).to_radians())
            .collect();
        RaoTable::new(grid.freqs, heads, values).map_err(err)
    }
}

fn mode_of(
    file: &str,
    line: usize,
    v: f64,
    allow_negative: bool,
) -> Result<Option<usize>, ConfigError> {
    let i = v.round() as i64;
    if (v - i as f64).abs() > 1e-9 || i == 0 || i.abs() > 6 || (i < 0 && !allow_negative) {
        return Err(ConfigError::new(
            file,
            Some(line),
            "I",
            format!("mode index {v} is not one of 1..6"),
        ));
    }
    Ok((i > 0).then_some(i as usize))
}

/// Check Mod against |Re + i Im|: a garbled digit shows up here.
fn check_mod(file: &str, line: usize, m: f64, re: f64, im: f64) -> Result<(), ConfigError> {
    let r = re.hypot(im);
    if m < 0.0 || (m - r).abs() > 1e-3 * m.max(r) + 1e-12 {
        return Err(ConfigError::new(
            file,
            Some(line),
            "Mod",
            format!("Mod {m} disagrees with |Re + i Im| = {r}: garbled line"),
        ));
    }
    Ok(())
}

/// Read a WAMIT `.2`/`.3` (or `.3fk`, `.3sc`) excitation file into a Fossen-axes SI table
/// (N/m, N m/m per metre of amplitude, phase relative to the crest over CO).
pub fn read_wamit_excitation(
    path: &Path,
    scaling: &WamitScaling,
) -> Result<RaoTable<Complex<f64>>, ConfigError> {
    scaling.check(&path.display().to_string())?;
    let (file, text) = read_text(path)?;
    parse_wamit_excitation(&text, &file, scaling)
}

/// As `read_wamit_excitation`, from the file's `text`; `file` names it in errors.
pub fn parse_wamit_excitation(
    text: &str,
    file: &str,
    scaling: &WamitScaling,
) -> Result<RaoTable<Complex<f64>>, ConfigError> {
    scaling.check(file)?;
    const EXPECTED: &str = "7 columns PER BETA I Mod Pha Re Im (a .2/.3 excitation file)";
    let names = ["PER", "BETA", "I", "Mod", "Pha", "Re", "Im"];
    let rows = read_rows(text, file, 7, &names, EXPECTED)?;
    let last_line = rows.last().map(|r| r.line).unwrap_or(0);
    let mut parsed = Vec::with_capacity(rows.len());
    for r in &rows {
        let c = &r.cols;
        let Some(mode) = mode_of(file, r.line, c[2], false)? else {
            continue;
        };
        check_mod(file, r.line, c[3], c[5], c[6])?;
        // Mod and Pha (degrees) carry the value, as MSS reads them.
        let x = Complex::from_polar(c[3], c[4].to_radians());
        parsed.push((r.line, c[0], c[1], mode, x));
    }
    let grid = assemble(file, &parsed, scaling.first_column, last_line)?;
    to_fossen(file, grid, scaling.excitation())
}

/// Read a WAMIT `.8` (momentum) or `.9` (pressure) mean-drift file into a Fossen-axes SI
/// table (N/m^2, N m/m^2). Only unidirectional rows (BETA1 = BETA2) and modes I > 0 are
/// kept (WAMIT 6's I = -4..-6 rows are body-frame moments, see WAMIT_FORMAT.md); modes
/// absent from the file (a .8 has surge, sway, yaw only) are zero. The signed real part is
/// the drift.
pub fn read_wamit_drift(path: &Path, scaling: &WamitScaling) -> Result<RaoTable<f64>, ConfigError> {
    scaling.check(&path.display().to_string())?;
    let (file, text) = read_text(path)?;
    parse_wamit_drift(&text, &file, scaling)
}

/// As `read_wamit_drift`, from the file's `text`; `file` names it in errors.
pub fn parse_wamit_drift(
    text: &str,
    file: &str,
    scaling: &WamitScaling,
) -> Result<RaoTable<f64>, ConfigError> {
    scaling.check(file)?;
    const EXPECTED: &str = "8 columns PER BETA1 BETA2 I Mod Pha Re Im (a .8/.9 mean-drift file)";
    let names = ["PER", "BETA1", "BETA2", "I", "Mod", "Pha", "Re", "Im"];
    let rows = read_rows(text, file, 8, &names, EXPECTED)?;
    let last_line = rows.last().map(|r| r.line).unwrap_or(0);
    let mut parsed = Vec::with_capacity(rows.len());
    for r in &rows {
        let c = &r.cols;
        let Some(mode) = mode_of(file, r.line, c[3], true)? else {
            continue;
        };
        check_mod(file, r.line, c[4], c[6], c[7])?;
        if c[1] != c[2] {
            continue;
        }
        parsed.push((r.line, c[0], c[1], mode, c[6]));
    }
    if parsed.is_empty() {
        return Err(ConfigError::new(
            file,
            None,
            "BETA2",
            "no unidirectional rows (BETA1 = BETA2)",
        ));
    }
    let grid = assemble(file, &parsed, scaling.first_column, last_line)?;
    to_fossen(file, grid, scaling.drift())
}
