//! OWNER: environment/RAO (issue 3): WAMIT .2/.3/.8/.9 and MSS JSON readers.
//!
//! Contract: `VesselWaveConfig` is a vessel file's `waves:` section (where its force RAO
//! and drift data are, and in which format); `load_vessel_raos` reads them into SI
//! Fossen-axes tables.

use std::path::Path;

use serde::Deserialize;

use super::ConfigError;
use crate::model::environment::rao::VesselRaos;

/// A vessel file's `waves:` section.
#[derive(Clone, Debug, Default, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct VesselWaveConfig {}

/// Read the RAO data a vessel file points at; relative paths are from `base_dir`.
pub fn load_vessel_raos(
    _cfg: &VesselWaveConfig,
    _base_dir: &Path,
    origin: &str,
) -> Result<VesselRaos, ConfigError> {
    Err(ConfigError::new(
        origin,
        None,
        "waves",
        "RAO loading not implemented yet",
    ))
}
