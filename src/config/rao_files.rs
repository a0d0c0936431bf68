//! WAMIT .2/.3/.8/.9 and MSS JSON readers.
//!
//! Contract: `VesselWaveConfig` is a vessel file's `waves:` section (where its force RAO
//! and drift data are, and in which format); `load_vessel_raos` reads them into SI
//! Fossen-axes tables (`model::environment::rao::VesselRaos`).
//!
//! # The `waves:` section of a vessel file
//! Paths are relative to the vessel file. Three formats:
//!
//! ```yaml
//! # Tables computed by MSS (Fossen axes, SI, drift in N/m^2): the supply vessel.
//! waves:
//!   format: mss_json
//!   file: ../raos/supply_mss_vessel.json
//! ```
//!
//! ```yaml
//! # WAMIT numeric output (nondimensional, WAMIT axes), e.g. MSS's FPSO run.
//! waves:
//!   format: wamit
//!   stem: ../raos/fpso      # fpso.3 (else fpso.2) and fpso.9 (else fpso.8, else no drift)
//!   # or name the files:   excitation: ../raos/fpso.3   drift: ../raos/fpso.9 (optional)
//!   ulen_m: 1.0             # ULEN: first number on line 2 of the .gdf
//!   rho_kg_m3: 1025.0
//!   g_mps2: 9.81            # GRAV of the .gdf
//!   first_column: period_s  # optional: period_s (IPERIO/IPEROUT = 1, default) or omega_rad_s (2)
//! ```
//!
//! ```yaml
//! # No hydrodynamic code run: Froude-Krylov excitation of box pontoons (deep water),
//! # here Fossen's Otter USV: two pontoons, L = 2 m; each box has the pontoon's
//! # waterplane (beam = Cw B_pont = 0.75 x 0.25 m) and displacement (draft = Cb/Cw T
//! # = 0.4/0.75 x 0.195 m), centred at the flotation centre LCF = -0.2 m, y = -/+0.395 m.
//! waves:
//!   format: froude_krylov_pontoons
//!   rho_kg_m3: 1025.0
//!   g_mps2: 9.81
//!   pontoons:               # BODY axes: x forward, y starboard, from CO on the waterline
//!     - { length_m: 2.0, beam_m: 0.1875, draft_m: 0.104, x_m: -0.2, y_m: -0.395 }
//!     - { length_m: 2.0, beam_m: 0.1875, draft_m: 0.104, x_m: -0.2, y_m: 0.395 }
//!   frequencies_rad_s: { min: 0.1, max: 10.0, count: 100 }  # optional, these defaults
//!   heading_step_deg: 5.0   # optional, default 5 (whole circle)
//! ```
//!
//! Data-file errors name the data file, its line, the column and the reason, and say
//! which key of the vessel file pointed there; `waves:` key errors name the vessel file,
//! line and key path.

#[path = "rao_files/mss_json.rs"]
mod mss_json;
#[path = "rao_files/wamit.rs"]
mod wamit;

use std::path::{Path, PathBuf};

use serde::Deserialize;

use super::ConfigError;
use crate::model::environment::rao::froude_krylov::{froude_krylov_raos, BoxPontoon};
use crate::model::environment::rao::VesselRaos;

pub use mss_json::{parse_mss_json, read_mss_json};
pub use wamit::{
    parse_wamit_drift, parse_wamit_excitation, read_wamit_drift, read_wamit_excitation,
    FirstColumn, WamitScaling, WAMIT_TO_FOSSEN_SIGN,
};

/// Which kind of RAO data a vessel file points at.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum WaveDataFormat {
    Wamit,
    MssJson,
    FroudeKrylovPontoons,
}

/// One box pontoon of `froude_krylov_pontoons` (BODY axes from CO, metres).
#[derive(Clone, Copy, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct PontoonConfig {
    pub length_m: f64,
    pub beam_m: f64,
    pub draft_m: f64,
    pub x_m: f64,
    /// Positive to starboard.
    pub y_m: f64,
}

/// An evenly spaced frequency grid, rad/s.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct FrequencyGridConfig {
    pub min: f64,
    pub max: f64,
    pub count: usize,
}

impl Default for FrequencyGridConfig {
    fn default() -> Self {
        Self {
            min: 0.1,
            max: 10.0,
            count: 100,
        }
    }
}

/// A vessel file's `waves:` section (schema and examples in the module docs). Which keys
/// apply depends on `format`; a key of another format is refused.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct VesselWaveConfig {
    pub format: WaveDataFormat,
    /// mss_json: the JSON file.
    #[serde(default)]
    pub file: Option<String>,
    /// wamit: path without extension of the .3/.2 and .9/.8 files.
    #[serde(default)]
    pub stem: Option<String>,
    /// wamit: the .3 or .2 file (instead of `stem`).
    #[serde(default)]
    pub excitation: Option<String>,
    /// wamit: the .9 or .8 file (optional, with `excitation`).
    #[serde(default)]
    pub drift: Option<String>,
    #[serde(default)]
    pub ulen_m: Option<f64>,
    #[serde(default)]
    pub rho_kg_m3: Option<f64>,
    #[serde(default)]
    pub g_mps2: Option<f64>,
    #[serde(default)]
    pub first_column: Option<FirstColumn>,
    /// froude_krylov_pontoons: the boxes.
    #[serde(default)]
    pub pontoons: Option<Vec<PontoonConfig>>,
    #[serde(default)]
    pub frequencies_rad_s: Option<FrequencyGridConfig>,
    #[serde(default)]
    pub heading_step_deg: Option<f64>,
}

impl VesselWaveConfig {
    /// Parse the `waves:` section of a YAML document (a whole vessel file or just
    /// `waves: ...`; other top-level keys are ignored here, the vessel parser checks them).
    pub fn from_yaml(text: &str, origin: &str) -> Result<Self, ConfigError> {
        #[derive(Deserialize)]
        struct Doc {
            waves: VesselWaveConfig,
        }
        let de = serde_yaml::Deserializer::from_str(text);
        let doc: Doc = serde_path_to_error::deserialize(de).map_err(|e| {
            let path = e.path().to_string();
            let path = if path == "." { String::new() } else { path };
            let line = e
                .inner()
                .location()
                .map(|l| l.line())
                .or_else(|| super::error::locate_line(text, &path));
            // serde_yaml's text repeats the path and the position; keep the reason.
            let mut msg = e.inner().to_string();
            if let Some(i) = msg.find(" at line ") {
                msg.truncate(i);
            }
            let msg = match msg.split_once(": ") {
                Some((head, rest)) if !head.contains(' ') => rest.to_string(),
                _ => msg,
            };
            ConfigError::new(origin, line, &path, msg)
        })?;
        Ok(doc.waves)
    }
}

/// Read the RAO data a vessel file points at; relative paths are from `base_dir`.
/// `origin` names the vessel file; if it can be read, key errors get their line.
pub fn load_vessel_raos(
    cfg: &VesselWaveConfig,
    base_dir: &Path,
    origin: &str,
) -> Result<VesselRaos, ConfigError> {
    let text = std::fs::read_to_string(origin).unwrap_or_default();
    load_vessel_raos_with_text(cfg, base_dir, origin, &text)
}

/// As `load_vessel_raos`, with the vessel file's YAML `text` to find lines in.
pub fn load_vessel_raos_with_text(
    cfg: &VesselWaveConfig,
    base_dir: &Path,
    origin: &str,
    text: &str,
) -> Result<VesselRaos, ConfigError> {
    let at = |key: &str, msg: String| ConfigError::at(origin, text, &format!("waves.{key}"), msg);
    let fmt_name = match cfg.format {
        WaveDataFormat::Wamit => "wamit",
        WaveDataFormat::MssJson => "mss_json",
        WaveDataFormat::FroudeKrylovPontoons => "froude_krylov_pontoons",
    };
    // Keys of other formats are mistakes, not silently ignored.
    let used: &[&str] = match cfg.format {
        WaveDataFormat::Wamit => &[
            "stem",
            "excitation",
            "drift",
            "ulen_m",
            "rho_kg_m3",
            "g_mps2",
            "first_column",
        ],
        WaveDataFormat::MssJson => &["file"],
        WaveDataFormat::FroudeKrylovPontoons => &[
            "rho_kg_m3",
            "g_mps2",
            "pontoons",
            "frequencies_rad_s",
            "heading_step_deg",
        ],
    };
    let present = [
        ("file", cfg.file.is_some()),
        ("stem", cfg.stem.is_some()),
        ("excitation", cfg.excitation.is_some()),
        ("drift", cfg.drift.is_some()),
        ("ulen_m", cfg.ulen_m.is_some()),
        ("rho_kg_m3", cfg.rho_kg_m3.is_some()),
        ("g_mps2", cfg.g_mps2.is_some()),
        ("first_column", cfg.first_column.is_some()),
        ("pontoons", cfg.pontoons.is_some()),
        ("frequencies_rad_s", cfg.frequencies_rad_s.is_some()),
        ("heading_step_deg", cfg.heading_step_deg.is_some()),
    ];
    for (k, p) in present {
        if p && !used.contains(&k) {
            return Err(at(
                k,
                format!(
                    "`{k}` is not a key of format `{fmt_name}` (its keys: {})",
                    crate::config::text::flow_list(used)
                ),
            ));
        }
    }
    let positive = |key: &str, v: Option<f64>| -> Result<f64, ConfigError> {
        match v {
            None => Err(at(
                key,
                format!("`{key}` is required for format `{fmt_name}`"),
            )),
            Some(x) if x.is_finite() && x > 0.0 => Ok(x),
            Some(x) => Err(at(key, format!("{x} must be a positive number"))),
        }
    };
    let resolve = |p: &str| -> PathBuf { base_dir.join(p) };
    // Data-file errors keep the data file's line and say which key pointed there.
    let from_key = |key: &'static str| {
        move |mut e: ConfigError| {
            let col = std::mem::take(&mut e.key_path);
            e.key_path = format!("waves.{key}");
            if !col.is_empty() {
                e.message = format!("column {col}: {}", e.message);
            }
            e.message = format!("{} (file named by {origin} waves.{key})", e.message);
            e
        }
    };
    match cfg.format {
        WaveDataFormat::MssJson => {
            let Some(f) = &cfg.file else {
                return Err(at(
                    "file",
                    "`file` is required for format `mss_json`".into(),
                ));
            };
            read_mss_json(&resolve(f)).map_err(from_key("file"))
        }
        WaveDataFormat::Wamit => {
            // With a stem, the run's .cfg (if there) says what the first column holds.
            let from_cfg = match &cfg.stem {
                Some(s) => wamit_cfg_first_column(&resolve(&format!("{s}.cfg")))?,
                None => None,
            };
            let first_column = match (cfg.first_column, from_cfg) {
                (Some(a), Some((b, ref file))) if a != b => {
                    return Err(at(
                        "first_column",
                        format!(
                            "{} contradicts {file}, which says {}",
                            a.as_str(),
                            b.as_str()
                        ),
                    ))
                }
                (Some(a), _) => a,
                (None, Some((b, _))) => b,
                (None, None) => FirstColumn::PeriodS,
            };
            let scaling = WamitScaling {
                ulen_m: positive("ulen_m", cfg.ulen_m)?,
                rho_kg_m3: positive("rho_kg_m3", cfg.rho_kg_m3)?,
                g_mps2: positive("g_mps2", cfg.g_mps2)?,
                first_column,
            };
            let (exc, drift, key): (PathBuf, Option<PathBuf>, &'static str) =
                match (&cfg.stem, &cfg.excitation) {
                    (Some(_), Some(_)) => {
                        return Err(at(
                            "excitation",
                            "give either `stem` or `excitation` (+ `drift`), not both".into(),
                        ))
                    }
                    (None, None) => {
                        return Err(at(
                            "stem",
                            "format `wamit` needs `stem` or `excitation`".into(),
                        ))
                    }
                    (Some(_), None) if cfg.drift.is_some() => {
                        return Err(at(
                            "drift",
                            "`drift` goes with `excitation`; `stem` finds the .9/.8 itself".into(),
                        ))
                    }
                    (Some(s), None) => {
                        let stem = resolve(s);
                        let with = |ext: &str| PathBuf::from(format!("{}.{ext}", stem.display()));
                        let exc = [with("3"), with("2")].into_iter().find(|p| p.is_file());
                        let Some(exc) = exc else {
                            return Err(at(
                                "stem",
                                format!(
                                    "neither {} nor {} exists",
                                    with("3").display(),
                                    with("2").display()
                                ),
                            ));
                        };
                        let drift = [with("9"), with("8")].into_iter().find(|p| p.is_file());
                        (exc, drift, "stem")
                    }
                    (None, Some(e)) => {
                        (resolve(e), cfg.drift.as_deref().map(resolve), "excitation")
                    }
                };
            let force = read_wamit_excitation(&exc, &scaling).map_err(from_key(key))?;
            let drift_key = if key == "stem" { "stem" } else { "drift" };
            let drift_path = drift;
            let drift = match &drift_path {
                Some(p) => Some(read_wamit_drift(p, &scaling).map_err(from_key(drift_key))?),
                None => None,
            };
            let source = match &drift_path {
                Some(p) if drift.is_some() => format!("{} + {}", exc.display(), p.display()),
                _ => exc.display().to_string(),
            };
            Ok(VesselRaos {
                source,
                rho_kg_m3: scaling.rho_kg_m3,
                g_mps2: scaling.g_mps2,
                force,
                drift,
            })
        }
        WaveDataFormat::FroudeKrylovPontoons => {
            let rho = positive("rho_kg_m3", cfg.rho_kg_m3)?;
            let g = positive("g_mps2", cfg.g_mps2)?;
            let Some(list) = &cfg.pontoons else {
                return Err(at(
                    "pontoons",
                    "`pontoons` is required for format `froude_krylov_pontoons`".into(),
                ));
            };
            if list.is_empty() {
                return Err(at("pontoons", "at least one pontoon is needed".into()));
            }
            let mut boxes = Vec::with_capacity(list.len());
            for (i, p) in list.iter().enumerate() {
                for (k, v) in [
                    ("length_m", p.length_m),
                    ("beam_m", p.beam_m),
                    ("draft_m", p.draft_m),
                ] {
                    if !(v.is_finite() && v > 0.0) {
                        return Err(at(
                            &format!("pontoons[{i}].{k}"),
                            format!("{v} must be a positive number of metres"),
                        ));
                    }
                }
                boxes.push(BoxPontoon {
                    length_m: p.length_m,
                    beam_m: p.beam_m,
                    draft_m: p.draft_m,
                    x_m: p.x_m,
                    y_m: p.y_m,
                });
            }
            let grid = cfg.frequencies_rad_s.unwrap_or_default();
            if !(grid.min > 0.0 && grid.max > grid.min && grid.count >= 2) {
                return Err(at(
                    "frequencies_rad_s",
                    format!(
                        "min {} max {} count {}: expected 0 < min < max and count >= 2",
                        grid.min, grid.max, grid.count
                    ),
                ));
            }
            let freqs: Vec<f64> = (0..grid.count)
                .map(|i| grid.min + (grid.max - grid.min) * i as f64 / (grid.count - 1) as f64)
                .collect();
            let step = cfg.heading_step_deg.unwrap_or(5.0);
            let n = (360.0 / step).round();
            if !(step > 0.0 && step <= 45.0 && (n * step - 360.0).abs() < 1e-6) {
                return Err(at(
                    "heading_step_deg",
                    format!("{step}: expected a divisor of 360 deg, at most 45 deg"),
                ));
            }
            froude_krylov_raos(&boxes, &freqs, n as usize, rho, g).map_err(|m| at("pontoons", m))
        }
    }
}

/// What a WAMIT run's `.cfg` says the first column of its numeric files holds: IPEROUT
/// (WAMIT 7) or IPERIO (WAMIT 6); 1 = period (the default when neither is set), 2 = radian
/// frequency; 3 and 4 (nondimensional wavenumbers) are refused. `None` if there is no
/// `.cfg`.
fn wamit_cfg_first_column(path: &Path) -> Result<Option<(FirstColumn, String)>, ConfigError> {
    let Ok(text) = std::fs::read_to_string(path) else {
        return Ok(None);
    };
    let file = path.display().to_string();
    let mut found: Option<(usize, &str, i64)> = None;
    for (n, l) in text.lines().enumerate() {
        let Some((k, v)) = l.split_once('=') else {
            continue;
        };
        let k = k.trim().to_ascii_uppercase();
        if k != "IPEROUT" && k != "IPERIO" {
            continue;
        }
        let v = v.split_whitespace().next().unwrap_or("");
        let Ok(x) = v.parse::<i64>() else {
            return Err(ConfigError::new(
                &file,
                Some(n + 1),
                &k,
                format!("`{v}` is not an integer"),
            ));
        };
        // IPEROUT (what the outputs hold) wins over the older IPERIO.
        if found.is_none_or(|f| f.1 != "IPEROUT") {
            found = Some((n + 1, if k == "IPEROUT" { "IPEROUT" } else { "IPERIO" }, x));
        }
    }
    match found {
        None => Ok(Some((FirstColumn::PeriodS, file))),
        Some((_, _, 1)) => Ok(Some((FirstColumn::PeriodS, file))),
        Some((_, _, 2)) => Ok(Some((FirstColumn::OmegaRadS, file))),
        Some((line, key, x)) => Err(ConfigError::new(
            &file,
            Some(line),
            key,
            format!(
                "{key}={x}: the first column holds a nondimensional wavenumber; only \
                 1 (period, s) and 2 (radian frequency) are read"
            ),
        )),
    }
}
