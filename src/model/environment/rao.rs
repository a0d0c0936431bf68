//! OWNER: environment/RAO (issue 3). Force RAO and drift tables, SI, Fossen axes.

/// One vessel's first-order force RAOs and mean-drift coefficients.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct VesselRaos {}
