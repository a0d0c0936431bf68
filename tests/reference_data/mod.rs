//! Where the reference data is, for every test that reads it: the repository's own copy
//! under `tests/data/reference` (each folder's README.md says where its files came from).
#![allow(dead_code)]

use std::path::{Path, PathBuf};

/// `<repo>/tests/data/reference`.
pub fn reference_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/reference")
}
