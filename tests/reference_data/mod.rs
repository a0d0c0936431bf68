//! Where the read-only reference data is, for every test that reads it.
#![allow(dead_code)]

use std::path::{Path, PathBuf};

/// The shared/ folder: `VESSEL_SIM_SHARED` if set, else `<repo>/../shared` (where CI puts
/// its copy), else `/work/shared`.
pub fn shared_dir() -> PathBuf {
    if let Ok(p) = std::env::var("VESSEL_SIM_SHARED") {
        return PathBuf::from(p);
    }
    let beside = Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared");
    if beside.join("data").is_dir() {
        return beside;
    }
    PathBuf::from("/work/shared")
}
