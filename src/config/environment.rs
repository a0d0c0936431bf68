//! OWNER: environment (issue 3): wind, wave and current configuration.
//!
//! Contract (keep the names; add fields and functions freely):
//! - `EnvironmentConfig`: the scenario's `environment:` section (wind, waves, current).
//! - `VesselWindConfig`: a vessel file's `wind:` section (coefficient model, areas).
//! - `build_environment(...)`: validated config -> `model::environment::Environment`.

use std::sync::Arc;

use serde::Deserialize;

use super::ConfigError;
use crate::model::environment::rao::VesselRaos;
use crate::model::environment::Environment;

/// The scenario's `environment:` section. Empty means calm.
#[derive(Clone, Debug, Default, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct EnvironmentConfig {}

/// A vessel file's `wind:` section: how wind loads are computed for this hull.
#[derive(Clone, Debug, Default, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct VesselWindConfig {}

/// Build the environment for one vessel. `origin` names the file for errors;
/// `text` is its YAML source, to find lines (`ConfigError::at`).
pub fn build_environment(
    _cfg: &EnvironmentConfig,
    _vessel_wind: Option<&VesselWindConfig>,
    _vessel_raos: Option<Arc<VesselRaos>>,
    _seed: u64,
    _origin: &str,
    _text: &str,
) -> Result<Environment, ConfigError> {
    Ok(Environment::calm())
}
