//! Shared helpers of the dynamics tests: where the reference data is, JSON matrices, CSV tables.
#![allow(dead_code)]

use vessel_sim::model::{Matrix3, Matrix6, Vector6};

#[path = "../reference_data/mod.rs"]
mod reference_data;
pub use reference_data::reference_dir;

mod csv;
#[allow(unused_imports)] // not every test reads CSV tables
pub use csv::*;

pub fn fossen_json(name: &str) -> serde_json::Value {
    let path = reference_dir().join("fossen").join(name);
    let text = std::fs::read_to_string(&path)
        .unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()));
    serde_json::from_str(&text).unwrap()
}

pub fn mat6(v: &serde_json::Value) -> Matrix6 {
    let mut m = Matrix6::zeros();
    for i in 0..6 {
        for j in 0..6 {
            m[(i, j)] = v[i][j].as_f64().unwrap();
        }
    }
    m
}

pub fn mat3(v: &serde_json::Value) -> Matrix3 {
    let mut m = Matrix3::zeros();
    for i in 0..3 {
        for j in 0..3 {
            m[(i, j)] = v[i][j].as_f64().unwrap();
        }
    }
    m
}

pub fn vec6(v: &serde_json::Value) -> Vector6 {
    Vector6::from_iterator((0..6).map(|i| v[i].as_f64().unwrap()))
}

/// max |a - b| / max |b|: relative error on the scale of the reference.
pub fn rel_err<const R: usize, const C: usize>(
    a: &nalgebra::SMatrix<f64, R, C>,
    b: &nalgebra::SMatrix<f64, R, C>,
) -> f64 {
    (a - b).abs().max() / b.abs().max()
}

/// The value of `key` in `obj` whose name starts with `prefix` (keys carry long notes).
pub fn key<'a>(obj: &'a serde_json::Value, prefix: &str) -> &'a serde_json::Value {
    obj.as_object()
        .unwrap()
        .iter()
        .find(|(k, _)| k.starts_with(prefix))
        .unwrap_or_else(|| panic!("no key starting with {prefix}"))
        .1
}
