//! OWNER: environment/RAO (issue 3). First-order (23) and second-order drift loads
//! from wave components and a vessel's RAO tables.
//!
//! Contract with `Environment` (env owner calls this once per step):
//! `WaveLoadModel::new(raos, components)` precomputes what depends only on the sea
//! (frequency interpolation per component); `evaluate` gives the loads at one instant.

use std::sync::Arc;

use super::rao::VesselRaos;
use super::waves::WaveComponent;
use crate::model::Vector6;

/// Wave loads at one instant, BODY at CO, SI.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct WaveLoads {
    pub first_order: Vector6,
    /// Mean plus slowly varying (Newman) drift.
    pub drift: Vector6,
}

/// A vessel's RAOs prepared for one sea (one set of components).
#[derive(Clone, Debug)]
pub struct WaveLoadModel {
    #[allow(dead_code)]
    raos: Arc<VesselRaos>,
}

impl WaveLoadModel {
    pub fn new(raos: Arc<VesselRaos>, _components: &[WaveComponent]) -> Self {
        Self { raos }
    }

    /// Loads at `time_s` on a craft at `eta` (NED, rad) moving with `nu` (BODY).
    pub fn evaluate(
        &mut self,
        _components: &[WaveComponent],
        _time_s: f64,
        _eta: &Vector6,
        _nu: &Vector6,
    ) -> WaveLoads {
        WaveLoads::default()
    }
}
