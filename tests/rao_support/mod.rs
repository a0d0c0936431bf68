//! Helpers shared by the RAO and wave-load tests: where the reference data is,
//! scratch files for bad-input cases.
#![allow(dead_code)]

use std::path::{Path, PathBuf};

#[path = "../reference_data/mod.rs"]
mod reference_data;
pub use reference_data::reference_dir;

pub fn raos_dir() -> PathBuf {
    reference_dir().join("raos")
}

/// The repository's own config/ folder.
pub fn repo_config() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("config")
}

/// A fresh scratch directory for one test.
pub fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("vessel_sim_rao_{}_{}", name, std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// The C33 (heave) entry of a WAMIT .hst file, nondimensional.
pub fn hst_c33(path: &Path) -> f64 {
    let text = std::fs::read_to_string(path).unwrap();
    for l in text.lines() {
        let c: Vec<f64> = l.split_whitespace().map(|f| f.parse().unwrap()).collect();
        if c.len() == 3 && c[0] == 3.0 && c[1] == 3.0 {
            return c[2];
        }
    }
    panic!("no C33 in {}", path.display());
}
